/* The plan view of a run: the CG path seen from above, the vehicle's outline at release, at each
 * impact and at rest, the ground pieces and surface zones, and the release-to-rest and
 * trip-to-rest distances, as SVG written directly (no PLplot: the picture is lines and polygons,
 * and its text stays text, searchable in a report). Seen from above: world x to the right,
 * world y (left of the travel) up. */
#include "tools/plot_internal.h"

#include "tools/atomic_file.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PLAN_WIDTH 1000.0          /* SVG user units across the drawing */
#define PLAN_MARGIN 40.0           /* around the drawing, for labels */
#define PLAN_MAX_OUTLINE (RS_HULL_MAX_VERTICES + 2 * RS_CYLINDER_RIM_POINTS)
#define PLAN_MAX_IMPACTS 200        /* outlines drawn: the run's max_impacts default */
#define PLAN_MAX_POSES (PLAN_MAX_IMPACTS + 2)

/* Where the world lands on the page: svg = (x - x0) * scale, (y1 - y) * scale. */
typedef struct plan_frame {
    double x0, y1, scale;
    double width, height;         /* of the drawing, user units */
} plan_frame;

/* One vehicle outline to draw: the sample and what it marks. */
typedef struct plan_pose {
    const rs_plot_sample *sample;
    char label[32];
} plan_pose;

static double page_x(const plan_frame *f, double x) { return PLAN_MARGIN + (x - f->x0) * f->scale; }
static double page_y(const plan_frame *f, double y) { return PLAN_MARGIN + (f->y1 - y) * f->scale; }

/* A part's footprint seen from above in a pose: the hull of its outline points' (x, y). */
static int part_footprint(const rs_part *part, const rs_plot_sample *s, double (*hull)[2])
{
    double points[PLAN_MAX_OUTLINE][3], R[9], flat[PLAN_MAX_OUTLINE][2];
    int n = rs_part_points(part, points, PLAN_MAX_OUTLINE);
    rs_plot_world_from_vehicle(s, R);
    for (int i = 0; i < n; i++)
        for (int r = 0; r < 2; r++)
            flat[i][r] = s->position[r] + R[3 * r] * points[i][0] + R[3 * r + 1] * points[i][1] +
                         R[3 * r + 2] * points[i][2];
    return rs_plot_convex_hull(flat, n, hull);
}

static int nearest_sample_at(const rs_plot_run *run, double time)
{
    int best = 0;
    for (int i = 1; i < run->sample_count; i++)
        if (fabs(run->samples[i].t - time) < fabs(run->samples[best].t - time) ||
            (run->samples[i].impact && fabs(run->samples[i].t - time) < 1e-6))
            best = i;
    return best;
}

/* Release, every impact, and rest. */
static int choose_poses(const rs_plot_run *run, plan_pose *poses)
{
    int n = 0;
    poses[n].sample = &run->samples[0];
    snprintf(poses[n++].label, sizeof poses[0].label, "release");
    for (int k = 0; k < run->impact_count && k < PLAN_MAX_IMPACTS; k++) {
        poses[n].sample = &run->samples[nearest_sample_at(run, run->impacts[k].time)];
        snprintf(poses[n++].label, sizeof poses[0].label, "%d", k + 1);
    }
    poses[n].sample = &run->samples[run->sample_count - 1];
    snprintf(poses[n++].label, sizeof poses[0].label, "%s",
             strcmp(run->end, "rest") == 0 ? "rest" : "end (not at rest)");
    return n;
}

static void grow_box(double box[4], double x, double y)
{
    box[0] = fmin(box[0], x);
    box[1] = fmin(box[1], y);
    box[2] = fmax(box[2], x);
    box[3] = fmax(box[3], y);
}

/* The world box the drawing shows: the path and every outline, with a margin. */
static plan_frame frame_for(const rs_plot_run *run, const plan_pose *poses, int pose_count)
{
    double box[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < run->sample_count; i++)
        grow_box(box, run->samples[i].position[0], run->samples[i].position[1]);
    const rs_vehicle *v = run->geometry ? &run->geometry->vehicle : NULL;
    for (int p = 0; v && p < pose_count; p++)
        for (int k = 0; k < v->part_count; k++) {
            double hull[PLAN_MAX_OUTLINE + 1][2];
            int m = part_footprint(&v->parts[k], poses[p].sample, hull);
            for (int i = 0; i < m; i++) grow_box(box, hull[i][0], hull[i][1]);
        }
    double pad = 0.08 * fmax(box[2] - box[0], box[3] - box[1]) + 1.0;
    plan_frame f = {.x0 = box[0] - pad, .y1 = box[3] + pad};
    double span_x = box[2] - box[0] + 2.0 * pad, span_y = box[3] - box[1] + 2.0 * pad;
    f.scale = PLAN_WIDTH / span_x;
    f.width = PLAN_WIDTH;
    f.height = span_y * f.scale;
    return f;
}

/* Text for SVG (and HTML): & < > " escaped. */
static void put_escaped(FILE *out, const char *text)
{
    for (const char *p = text; *p; p++) {
        switch (*p) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        default: fputc(*p, out);
        }
    }
}

static const char *kind_fill(rs_part_kind kind)
{
    switch (kind) {
    case RS_PART_WHEEL: return "#2d2d2d";
    case RS_PART_HOOD: return "#6e96cd";
    case RS_PART_GREENHOUSE: return "#b4d2eb";
    case RS_PART_ROOF: return "#233769";
    default: return "#466eaa";
    }
}

static void draw_polygon(FILE *out, const plan_frame *f, const double (*pts)[2], int n,
                         const char *style)
{
    fprintf(out, "<polygon points=\"");
    for (int i = 0; i < n; i++)
        fprintf(out, "%s%.1f,%.1f", i ? " " : "", page_x(f, pts[i][0]), page_y(f, pts[i][1]));
    fprintf(out, "\" style=\"%s\"/>\n", style);
}

/* World x range of the drawing, and y: for clipping ground lines and zones to it. */
static void visible_world(const plan_frame *f, double *x_lo, double *x_hi, double *y_lo,
                          double *y_hi)
{
    *x_lo = f->x0;
    *x_hi = f->x0 + f->width / f->scale;
    *y_hi = f->y1;
    *y_lo = f->y1 - f->height / f->scale;
}

static void draw_zones(FILE *out, const plan_frame *f, const rs_ground *g)
{
    double x_lo, x_hi, y_lo, y_hi;
    visible_world(f, &x_lo, &x_hi, &y_lo, &y_hi);
    for (int i = 0; i < g->zone_count; i++) {
        const rs_zone *z = &g->zones[i];
        double a = fmax(z->x_min, x_lo), b = fmin(z->x_max, x_hi);
        double c = fmax(z->y_min, y_lo), d = fmin(z->y_max, y_hi);
        if (!(a < b && c < d)) continue;
        const double corners[4][2] = {{a, c}, {b, c}, {b, d}, {a, d}};
        draw_polygon(out, f, corners, 4, "fill:#8cbe78;fill-opacity:0.25;stroke:#5a8c46;"
                                         "stroke-dasharray:6 4");
        fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" class=\"zone\">zone: ", page_x(f, a) + 4,
                page_y(f, d) + 14);
        put_escaped(out, g->surfaces[z->surface].name);
        fprintf(out, "</text>\n");
    }
}

/* A plane that is not the flat ground shows as the line where it meets z = 0. */
static void draw_plane_trace(FILE *out, const plan_frame *f, const rs_ground_piece *p)
{
    double nx = p->normal[0], ny = p->normal[1];
    if (hypot(nx, ny) < 1e-9) return;
    double x_lo, x_hi, y_lo, y_hi;
    visible_world(f, &x_lo, &x_hi, &y_lo, &y_hi);
    double a[2], b[2];
    if (fabs(ny) > fabs(nx)) {
        a[0] = x_lo, a[1] = (p->offset - nx * x_lo) / ny;
        b[0] = x_hi, b[1] = (p->offset - nx * x_hi) / ny;
    } else {
        a[1] = y_lo, a[0] = (p->offset - ny * y_lo) / nx;
        b[1] = y_hi, b[0] = (p->offset - ny * y_hi) / nx;
    }
    fprintf(out, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                 "style=\"stroke:#6e5a3c;stroke-width:2;stroke-dasharray:10 5\"/>\n",
            page_x(f, a[0]), page_y(f, a[1]), page_x(f, b[0]), page_y(f, b[1]));
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" class=\"ground\">", 0.5 * (page_x(f, a[0]) +
            page_x(f, b[0])), 0.5 * (page_y(f, a[1]) + page_y(f, b[1])) - 6);
    put_escaped(out, p->name);
    fprintf(out, " (plane meets z = 0)</text>\n");
}

static void draw_ground_piece(FILE *out, const plan_frame *f, const rs_ground_piece *p)
{
    double pts[RS_HULL_MAX_VERTICES + 1][2], hull[RS_HULL_MAX_VERTICES + 1][2];
    int n = 0;
    if (p->shape == RS_GROUND_PLANE) {
        draw_plane_trace(out, f, p);
        return;
    }
    if (p->shape == RS_GROUND_BOX) {
        double c = cos(p->yaw), s = sin(p->yaw);
        static const double signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (int i = 0; i < 4; i++) {
            double u = signs[i][0] * p->half_extents[0], w = signs[i][1] * p->half_extents[1];
            pts[n][0] = p->center[0] + c * u - s * w;
            pts[n++][1] = p->center[1] + s * u + c * w;
        }
    } else {
        for (int i = 0; i < p->vertex_count; i++) {
            pts[n][0] = p->vertices[i][0];
            pts[n++][1] = p->vertices[i][1];
        }
    }
    int m = rs_plot_convex_hull(pts, n, hull);
    draw_polygon(out, f, (const double(*)[2])hull, m,
                 "fill:#cdbea0;fill-opacity:0.7;stroke:#6e5a3c;stroke-width:1.5");
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" class=\"ground\">", page_x(f, p->bound_center[0]),
            page_y(f, p->bound_center[1]));
    put_escaped(out, p->name);
    fprintf(out, "</text>\n");
}

static void draw_vehicle_pose(FILE *out, const plan_frame *f, const rs_vehicle *v,
                              const plan_pose *pose, bool last)
{
    fprintf(out, "<g class=\"pose\"><title>");
    put_escaped(out, pose->label);
    fprintf(out, " at %.3f s</title>\n", pose->sample->t);
    for (int k = 0; v && k < v->part_count; k++) {
        double hull[PLAN_MAX_OUTLINE + 1][2];
        int m = part_footprint(&v->parts[k], pose->sample, hull);
        char style[160];
        snprintf(style, sizeof style, "fill:%s;fill-opacity:%s;stroke:#111;stroke-width:0.6",
                 kind_fill(v->parts[k].kind), last ? "0.75" : "0.3");
        draw_polygon(out, f, (const double(*)[2])hull, m, style);
    }
    const double *p = pose->sample->position;
    fprintf(out, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" style=\"fill:#c81e1e\"/>\n",
            page_x(f, p[0]), page_y(f, p[1]));
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" class=\"pose\">", page_x(f, p[0]) + 6,
            page_y(f, p[1]) - 8);
    put_escaped(out, pose->label);
    fprintf(out, "</text></g>\n");
}

static void draw_path(FILE *out, const plan_frame *f, const rs_plot_run *run)
{
    fprintf(out, "<polyline style=\"fill:none;stroke:#c81e1e;stroke-width:2\" points=\"");
    for (int i = 0; i < run->sample_count; i++)
        fprintf(out, "%s%.1f,%.1f", i ? " " : "", page_x(f, run->samples[i].position[0]),
                page_y(f, run->samples[i].position[1]));
    fprintf(out, "\"/>\n");
}

/* A dimension line from a to b, drawn `offset` user units to the side of the straight line
 * between them (below it for a line along x), with its text. */
static void draw_distance(FILE *out, const plan_frame *f, const double *a, const double *b,
                          double offset, const char *name, rs_unit_system units)
{
    double distance = hypot(b[0] - a[0], b[1] - a[1]);
    double x1 = page_x(f, a[0]), y1 = page_y(f, a[1]), x2 = page_x(f, b[0]), y2 = page_y(f, b[1]);
    double length = hypot(x2 - x1, y2 - y1);
    if (length < 1.0) return;
    /* The page's normal to the line, turned to point down the page (or right when vertical). */
    double nx = -(y2 - y1) / length, ny = (x2 - x1) / length;
    if (ny < 0.0 || (ny == 0.0 && nx < 0.0)) nx = -nx, ny = -ny;
    x1 += offset * nx, y1 += offset * ny, x2 += offset * nx, y2 += offset * ny;
    bool steep = fabs(y2 - y1) > fabs(x2 - x1);
    fprintf(out, "<g class=\"distance\"><line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                 "style=\"stroke:#1e50b4;stroke-width:1.5\" marker-start=\"url(#plan-tick)\" "
                 "marker-end=\"url(#plan-tick)\"/>\n", x1, y1, x2, y2);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" class=\"distance\"%s>%s %.2f %s</text></g>\n",
            0.5 * (x1 + x2) + (steep ? 6.0 : 0.0), 0.5 * (y1 + y2) + (steep ? 0.0 : 16.0),
            steep ? " style=\"text-anchor:start\"" : "", name,
            rs_plot_value(distance, RS_PQ_DISTANCE, units), rs_plot_unit(RS_PQ_DISTANCE, units));
}

/* A scale bar of a round length near a fifth of the drawing, bottom left. */
static void draw_scale_bar(FILE *out, const plan_frame *f, rs_unit_system units)
{
    double unit_si = rs_plot_value(1.0, RS_PQ_DISTANCE, units);   /* output units per metre */
    double wanted = 0.2 * f->width / f->scale * unit_si;
    double step = rs_plot_nice_step(0.0, wanted, 1);
    double length = step / unit_si * f->scale;
    double x = PLAN_MARGIN, y = PLAN_MARGIN + f->height + 22;
    fprintf(out, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                 "style=\"stroke:#000;stroke-width:3\"/>\n", x, y, x + length, y);
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" class=\"scale\">%g %s</text>\n", x + length + 8,
            y + 5, step, rs_plot_unit(RS_PQ_DISTANCE, units));
    fprintf(out, "<text x=\"%.1f\" y=\"%.1f\" class=\"scale\" text-anchor=\"end\">seen from "
                 "above: world x to the right, y up</text>\n",
            PLAN_MARGIN + f->width, y + 5);
}

int rs_plan_view_svg(FILE *out, const rs_plot_run *run, rs_unit_system units, bool document)
{
    if (run->sample_count < 1) return -1;
    plan_pose poses[PLAN_MAX_POSES];
    int pose_count = choose_poses(run, poses);
    plan_frame f = frame_for(run, poses, pose_count);
    double total_width = f.width + 2 * PLAN_MARGIN, total_height = f.height + 2 * PLAN_MARGIN + 20;
    if (document) fprintf(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    fprintf(out, "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plan-view\" "
                 "viewBox=\"0 0 %.0f %.0f\" width=\"%.0f\" height=\"%.0f\">\n",
            total_width, total_height, total_width, total_height);
    fprintf(out, "<style>text{font-family:sans-serif;font-size:13px}text.distance{fill:#1e50b4;"
                 "text-anchor:middle}text.ground,text.zone{fill:#6e5a3c}text.pose{font-weight:"
                 "bold}</style>\n"
                 "<defs><marker id=\"plan-tick\" viewBox=\"-1 -6 2 12\" markerWidth=\"2\" "
                 "markerHeight=\"12\" markerUnits=\"userSpaceOnUse\" orient=\"auto\">"
                 "<line x1=\"0\" y1=\"-6\" x2=\"0\" y2=\"6\" style=\"stroke:#1e50b4;"
                 "stroke-width:1.5\"/></marker></defs>\n");
    fprintf(out, "<rect x=\"0\" y=\"0\" width=\"%.0f\" height=\"%.0f\" style=\"fill:#fbfaf6\"/>\n",
            total_width, total_height);
    const rs_scenario *sc = run->geometry;
    if (sc) {
        draw_zones(out, &f, &sc->ground);
        for (int i = 0; i < sc->ground.piece_count; i++)
            draw_ground_piece(out, &f, &sc->ground.pieces[i]);
    }
    for (int p = 0; p < pose_count; p++)
        draw_vehicle_pose(out, &f, sc ? &sc->vehicle : NULL, &poses[p], p == pose_count - 1);
    draw_path(out, &f, run);
    const double *release = run->samples[0].position;
    const double *rest = run->samples[run->sample_count - 1].position;
    draw_distance(out, &f, release, rest, 34, "travel (release to rest)", units);
    if (run->impact_count > 0) {
        const double *trip = poses[1].sample->position;
        draw_distance(out, &f, trip, rest, 70, "roll distance (trip to rest)", units);
    }
    draw_scale_bar(out, &f, units);
    fprintf(out, "</svg>\n");
    return ferror(out) ? -1 : 0;
}

int rs_plot_plan(const rs_plot_run *run, const rs_plot_settings *s, FILE *err)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/%splan.svg", s->out_dir, s->prefix);
    rs_atomic_file file;
    char message[4600];
    if (rs_atomic_open(&file, path, message, sizeof message) != 0) {
        fprintf(err, "rollsim plot: %s\n", message);
        return -1;
    }
    if (rs_plan_view_svg(file.stream, run, s->units, true) != 0) {
        rs_atomic_abandon(&file);
        fprintf(err, "rollsim plot: %s: write failed\n", path);
        return -1;
    }
    if (rs_atomic_commit(&file, message, sizeof message) != 0) {
        fprintf(err, "rollsim plot: %s\n", message);
        return -1;
    }
    if (s->wrote) s->wrote(s->wrote_data, path);
    if (s->out) fprintf(s->out, "wrote %s\n", path);
    return 0;
}
