/* The representative contact geometry of an impact: the roll plane (n, l, t) from the first
 * touch, and the contact point C and the CG from the pose that settings.pose_rule and point_rule
 * choose (the ballistic pose a share of the impact's duration later, the middle or the centre of
 * pressure of the region where the vehicle cuts the ground). */
#include "sim/rollover_internal.h"

#include <string.h>

#include "sim/base/vec3.h"

/* The pose `delay` after s if nothing touched: CG on its parabola, rotation at the constant
 * angular velocity of s. Cheap, and exact for rotation about a principal axis. */
static void ballistic_pose(const run_context *c, const rs_body_state *s, double delay,
                           rs_part_pose *pose)
{
    double R[9], turn[9], axis[3];
    rs_quat_to_matrix(s->orientation, R);
    memcpy(axis, s->angular_velocity, sizeof axis);
    double rate = rs_norm(axis);
    if (rate > 0.0 && delay > 0.0) {
        rs_normalize(axis);
        rs_axis_angle_matrix(axis, rate * delay, turn);
        rs_matmul(turn, R, R);
    }
    memcpy(pose->rotation, R, sizeof R);
    for (int i = 0; i < 3; i++) pose->position[i] = s->position[i] + s->velocity[i] * delay;
    pose->position[2] -= 0.5 * c->gravity * delay * delay;
}

/* The region where the vehicle cuts a ground plane, along the roll plane's t direction: a convex
 * part's section spans its points below the plane and every crossing of the plane by a segment
 * between two of its points (the part holds all such segments). */
typedef struct penetration_extent {
    double t_min, t_max, l_sum;
    int inside;
    double depth_sum, depth_t_sum;   /* for the centre of pressure */
    unsigned parts;                  /* bit i: part i cuts the plane */
} penetration_extent;

/* The ground surface an impact's region is measured against: the plane of the face touched,
 * and, for a face of a box or hull, that solid (solid >= 0), inside which a point must lie to
 * count (a curb's face plane runs on above the curb). */
typedef struct face_surface {
    const rs_ground_piece *plane;
    const rs_ground *ground;
    int solid;                       /* the piece, or -1 for a plane */
} face_surface;

static void add_part_penetration(const rs_vehicle *v, int index, const rs_part_pose *pose,
                                 const face_surface *face, const double l[3],
                                 const double t[3], penetration_extent *ext)
{
    const rs_ground_piece *plane = face->plane;
    const rs_part *part = &v->parts[index];
    double local[MAX_OUTLINE][3], world[MAX_OUTLINE][3], depth[MAX_OUTLINE];
    int n = rs_part_points(part, local, MAX_OUTLINE), inside = 0;
    for (int i = 0; i < n; i++) {
        double w[3];
        rs_rotate(pose->rotation, local[i], w);
        rs_scale_add(pose->position, 1.0, w, world[i]);
        depth[i] = plane->offset - rs_dot(plane->normal, world[i]);
        if (depth[i] > 0.0 && face->solid >= 0 &&
            !(rs_ground_point_depth(face->ground, face->solid, world[i]) > 0.0))
            depth[i] = 0.0;   /* beside the solid: not in its contact */
        if (depth[i] <= 0.0) continue;
        double tc = rs_dot(world[i], t);
        ext->t_min = rs_min(ext->t_min, tc);
        ext->t_max = rs_max(ext->t_max, tc);
        ext->l_sum += rs_dot(world[i], l);
        ext->depth_sum += depth[i];
        ext->depth_t_sum += depth[i] * tc;
        inside++;
    }
    ext->inside += inside;
    if (inside > 0) ext->parts |= 1u << index;
    for (int i = 0; inside > 0 && i < n; i++) {
        if (depth[i] <= 0.0) continue;
        for (int j = 0; j < n; j++) {
            if (depth[j] > 0.0) continue;
            double f = depth[i] / (depth[i] - depth[j]), crossing[3], d[3];
            rs_sub(world[j], world[i], d);
            rs_scale_add(world[i], f, d, crossing);
            double tc = rs_dot(crossing, t);
            ext->t_min = rs_min(ext->t_min, tc);
            ext->t_max = rs_max(ext->t_max, tc);
        }
    }
}

/* The middle of the region where the whole vehicle cuts the plane in this pose, on the plane:
 * one side's parts in a rolling impact, both sides' in a flat landing. */
static bool middle_of_penetration(const rs_vehicle *v, const rs_part_pose *pose,
                                  const face_surface *face, const double l[3],
                                  const double t[3], rs_point_rule rule, double point[3],
                                  unsigned *parts)
{
    const rs_ground_piece *plane = face->plane;
    penetration_extent ext = {INFINITY, -INFINITY, 0.0, 0, 0.0, 0.0, 0u};
    for (int i = 0; i < v->part_count; i++)
        add_part_penetration(v, i, pose, face, l, t, &ext);
    if (ext.inside == 0) return false;
    *parts = ext.parts;
    double tm = rule == RS_POINT_PRESSURE ? ext.depth_t_sum / ext.depth_sum
                                          : 0.5 * (ext.t_min + ext.t_max);
    double lm = ext.l_sum / ext.inside;
    for (int i = 0; i < 3; i++)
        point[i] = tm * t[i] + lm * l[i] + plane->offset * plane->normal[i];
    return true;
}

/* n, l, t from the first touch; C and the CG from the pose the settings choose. */
int seq_representative_geometry(const run_context *c, int part, const rs_body_state *s,
                                const rs_ground_contact *touch, double duration,
                                contact_geometry *g)
{
    double R[9];
    rs_quat_to_matrix(s->orientation, R);
    memcpy(g->normal, touch->normal, sizeof g->normal);
    if (seq_roll_plane(R, g->normal, g->roll_axis, g->direction) != 0) return -1;

    double delay = c->set->pose_rule == RS_POSE_DELAYED ? c->set->pose_fraction * duration : 0.0;
    double rate = rs_norm(s->angular_velocity), limit = c->set->pose_roll_limit;
    if (limit > 0.0 && rate * delay > limit) delay = limit / rate;
    rs_part_pose pose;
    ballistic_pose(c, s, delay, &pose);
    memcpy(g->cg, pose.position, sizeof g->cg);
    const rs_part *p = &c->sc->vehicle.parts[part];
    /* The plane of the face touched: the piece itself for a plane, so that a flat face of a box
     * or hull gives the geometry a plane there would. */
    rs_ground_piece face;
    rs_ground_face_plane(&c->sc->ground, touch->piece, touch->normal, &face);
    if (face.shape == RS_GROUND_PLANE) memcpy(g->normal, face.normal, sizeof g->normal);
    if (seq_roll_plane(R, g->normal, g->roll_axis, g->direction) != 0) return -1;
    g->parts = 1u << part;
    unsigned region = 0u;
    const rs_ground_piece *piece = &c->sc->ground.pieces[touch->piece];
    face_surface surface = {&face, &c->sc->ground,
                            piece->shape == RS_GROUND_PLANE ? -1 : touch->piece};
    if (c->set->point_rule != RS_POINT_DEEPEST && face.shape == RS_GROUND_PLANE &&
        middle_of_penetration(&c->sc->vehicle, &pose, &surface, g->roll_axis, g->direction,
                              c->set->point_rule, g->point, &region)) {
        g->parts |= region;
        return 0;
    }
    rs_ground_contact later;
    if (delay > 0.0 && rs_ground_part_contact(&c->sc->ground, p, &pose, &later)) {
        memcpy(g->point, later.point, sizeof g->point);
        return 0;
    }
    memcpy(g->point, touch->point, sizeof g->point);   /* first touch: the deepest point */
    memcpy(g->cg, s->position, sizeof g->cg);
    return 0;
}
