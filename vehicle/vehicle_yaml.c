/* Reading a vehicle from its YAML map (configs/vehicles/ *.yaml), through sim/base/config.h so that
 * every key is checked, unit-converted and located in messages.
 *
 *   name: ...
 *   mass: 2038 kg            or   weight: 4494 lb   (a force: mass = W / standard gravity)
 *   gyration: {roll: 2.12 ft, pitch: ..., yaw: ...}       radii of gyration about the CG
 *     or inertia: {ixx: ..., iyy: ..., izz: ..., ixy: 0, ixz: 0, iyz: 0}
 *                 elements of the inertia tensor, bare numbers in kg m^2 (there is no unit
 *                 dimension for them); ixz is the tensor element I[0][2] (= -integral of x z dm)
 *   cg_height: ...           CG above the ground on the wheels
 *   cg_behind_front_axle: ...  (template only)
 *   template: {track: ..., wheelbase: ..., ...}            rs_vehicle_dimensions without cg_*
 *     or parts: [{name, kind, shape: box|cylinder|hull, center, half_extents |
 *                 radius + half_width | vertices: [[x, y, z], ...], restitution, ...}, ...]
 *                 (a hull's center is optional and added to every vertex; without cg_height the
 *                 vehicle rests on its lowest point, cg_height = -lowest z)
 *   contact: {roof: {restitution, friction, duration, sliding_friction, crush_depth}, wheel: {...}}
 *   parts: {roof: {restitution: 0.05}, wheel_fl: {...}}    (with a template: per-part overrides)
 *
 * Contact parameters: the kind's default, then contact.<kind>, then the part's own. */
#include "vehicle/vehicle.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/base/config.h"
#include "sim/base/domain.h"
#include "sim/base/units.h"
#include "vehicle/vehicle_internal.h"

typedef struct template_key {
    const char *name;
    size_t offset;
    bool zero_ok;
} template_key;

/* The template's keys: the dimensions but the two cg_* (read at the vehicle level). */
#define TEMPLATE_KEY(f, z) {#f, offsetof(rs_vehicle_dimensions, f), z}
static const template_key k_template_keys[] = {
    TEMPLATE_KEY(track, false),
    TEMPLATE_KEY(wheelbase, false),
    TEMPLATE_KEY(tire_radius, false),
    TEMPLATE_KEY(tire_width, false),
    TEMPLATE_KEY(overall_length, false),
    TEMPLATE_KEY(overall_width, false),
    TEMPLATE_KEY(overall_height, false),
    TEMPLATE_KEY(ground_clearance, false),
    TEMPLATE_KEY(beltline_height, false),
    TEMPLATE_KEY(roof_width, false),
    TEMPLATE_KEY(roof_length, false),
    TEMPLATE_KEY(roof_rail_radius, true),
    TEMPLATE_KEY(front_overhang, false),
    TEMPLATE_KEY(hood_height, false),
};

static const char *const k_shape_choices[] = {"box", "cylinder", "hull", NULL};
static const char *const k_kind_choices[] = {"wheel", "body", "hood", "trunk", "greenhouse",
                                             "roof", NULL};

/* The value under key without asking for it: to choose how to read a section. */
static const rs_config_node *peek(const rs_config_node *map, const char *key)
{
    if (map == NULL || rs_config_type(map) != RS_CONFIG_MAP)
        return NULL;
    for (int i = 0; i < rs_config_length(map); i++)
        if (strcmp(rs_config_key(map, i), key) == 0)
            return rs_config_value(map, i);
    return NULL;
}

static const char *type_article(const rs_config_node *node)
{
    switch (rs_config_type(node)) {
    case RS_CONFIG_SCALAR:
        return "a scalar";
    case RS_CONFIG_MAP:
        return "a map";
    case RS_CONFIG_SEQUENCE:
        return "a sequence";
    }
    return "something else";
}

/* A required dimension of the vehicle: > 0 and at most RS_MAX_VEHICLE_SIZE. */
static double vehicle_length(rs_config_reader *reader, const rs_config_node *map, const char *key)
{
    return rs_config_quantity_in(reader, map, key, RS_DIM_LENGTH, 0.0, true, 1e-4,
                                 RS_MAX_VEHICLE_SIZE);
}

static void read_contact(rs_config_reader *reader, const rs_config_node *map,
                         rs_contact_params *contact)
{
    contact->restitution = rs_config_quantity_in(reader, map, "restitution", RS_DIM_NONE,
                                                 contact->restitution, false, 0.0, 1.0);
    contact->friction = rs_config_quantity_in(reader, map, "friction", RS_DIM_NONE,
                                              contact->friction, false, 0.0, RS_MAX_FRICTION);
    contact->duration = rs_config_quantity_in(reader, map, "duration", RS_DIM_TIME,
                                              contact->duration, false, 1e-4,
                                              RS_MAX_CONTACT_DURATION);
    contact->sliding_friction = rs_config_quantity_in(reader, map, "sliding_friction",
                                                      RS_DIM_NONE, contact->sliding_friction,
                                                      false, 0.0, RS_MAX_FRICTION);
    contact->crush_depth = rs_config_quantity_in(reader, map, "crush_depth", RS_DIM_LENGTH,
                                                 contact->crush_depth, false, 0.0, 10.0);
}

/* A [x, y, z] of lengths under key: its node, or NULL if absent or wrong. */
static const rs_config_node *read_vector(rs_config_reader *reader, const rs_config_node *map,
                                         const char *key, bool required, double out[3])
{
    const rs_config_node *seq = rs_config_get(reader, map, key, RS_CONFIG_SEQUENCE, required);
    if (seq == NULL)
        return NULL;
    if (rs_config_length(seq) != 3) {
        rs_config_fail(reader, seq, "expected [x, y, z], found %d items", rs_config_length(seq));
        return NULL;
    }
    for (int i = 0; i < 3; i++)
        out[i] = rs_config_node_quantity(reader, rs_config_item(seq, i), RS_DIM_LENGTH);
    return reader->failed ? NULL : seq;
}

static void read_mass(rs_config_reader *reader, const rs_config_node *node, rs_vehicle *vehicle)
{
    const rs_config_node *mass = rs_config_get(reader, node, "mass", RS_CONFIG_SCALAR, false);
    const rs_config_node *weight = rs_config_get(reader, node, "weight", RS_CONFIG_SCALAR, false);
    if (mass != NULL && weight != NULL)
        rs_config_fail(reader, weight, "give mass or weight, not both");
    else if (weight != NULL)
        vehicle->mass = rs_config_quantity_in(reader, node, "weight", RS_DIM_FORCE, NAN, true,
                                              RS_MIN_VEHICLE_MASS * RS_STANDARD_GRAVITY,
                                              RS_MAX_VEHICLE_MASS * RS_STANDARD_GRAVITY) /
                        RS_STANDARD_GRAVITY;
    else if (mass != NULL)
        vehicle->mass = rs_config_quantity_in(reader, node, "mass", RS_DIM_MASS, NAN, true,
                                              RS_MIN_VEHICLE_MASS, RS_MAX_VEHICLE_MASS);
    else
        rs_config_fail(reader, node, "missing key 'mass' (or 'weight', a force)");
}

static void read_inertia(rs_config_reader *reader, const rs_config_node *node,
                         rs_vehicle *vehicle)
{
    const rs_config_node *gyration = rs_config_get(reader, node, "gyration", RS_CONFIG_MAP, false);
    const rs_config_node *tensor = rs_config_get(reader, node, "inertia", RS_CONFIG_MAP, false);
    double (*inertia)[3] = vehicle->inertia;
    memset(vehicle->inertia, 0, sizeof vehicle->inertia);
    if (gyration != NULL && tensor != NULL) {
        rs_config_fail(reader, tensor, "give gyration or inertia, not both");
        return;
    }
    if (gyration != NULL) {
        static const char *const axes[3] = {"roll", "pitch", "yaw"};
        for (int i = 0; i < 3; i++) {
            double k = rs_config_quantity_in(reader, gyration, axes[i], RS_DIM_LENGTH, NAN, true,
                                             RS_MIN_GYRATION, RS_MAX_GYRATION);
            inertia[i][i] = vehicle->mass * k * k;
        }
    } else if (tensor != NULL) {
        static const char *const diagonal[3] = {"ixx", "iyy", "izz"};
        static const struct {
            const char *key;
            int i, j;
        } products[3] = {{"ixy", 0, 1}, {"ixz", 0, 2}, {"iyz", 1, 2}};
        for (int i = 0; i < 3; i++)
            inertia[i][i] = rs_config_quantity_in(reader, tensor, diagonal[i], RS_DIM_NONE, NAN,
                                                  true, 1e-6, RS_MAX_INERTIA);
        for (int p = 0; p < 3; p++) {
            double value = rs_config_quantity_in(reader, tensor, products[p].key, RS_DIM_NONE,
                                                 0.0, false, -RS_MAX_INERTIA, RS_MAX_INERTIA);
            inertia[products[p].i][products[p].j] = value;
            inertia[products[p].j][products[p].i] = value;
        }
    } else {
        rs_config_fail(reader, node, "missing key 'gyration' (radii of gyration roll, pitch, "
                       "yaw) or 'inertia' (tensor ixx ... iyz in kg m^2)");
        return;
    }
    char why[400];
    if (!reader->failed && rs_vehicle_check_inertia(vehicle->inertia, why, sizeof why) != 0)
        rs_config_fail(reader, gyration != NULL ? gyration : tensor, "%s", why);
}

/* The per-kind overrides under contact, applied to the defaults. */
static void read_kind_contacts(rs_config_reader *reader, const rs_config_node *node,
                               rs_contact_params kinds[RS_PART_KIND_COUNT])
{
    for (int k = 0; k < RS_PART_KIND_COUNT; k++)
        kinds[k] = rs_default_contact((rs_part_kind)k);
    const rs_config_node *contact = rs_config_get(reader, node, "contact", RS_CONFIG_MAP, false);
    if (contact == NULL)
        return;
    for (int k = 0; k < RS_PART_KIND_COUNT; k++) {
        const rs_config_node *kind =
            rs_config_get(reader, contact, rs_part_kind_name((rs_part_kind)k), RS_CONFIG_MAP,
                          false);
        if (kind != NULL)
            read_contact(reader, kind, &kinds[k]);
    }
}

static void read_template(rs_config_reader *reader, const rs_config_node *node,
                          const rs_config_node *tmpl, const rs_contact_params *kinds,
                          rs_vehicle *vehicle)
{
    rs_vehicle_dimensions dims;
    memset(&dims, 0, sizeof dims);
    for (size_t i = 0; i < sizeof k_template_keys / sizeof *k_template_keys; i++) {
        const template_key *key = &k_template_keys[i];
        double value = key->zero_ok
                           ? rs_config_quantity_in(reader, tmpl, key->name, RS_DIM_LENGTH, 0.0,
                                                   true, 0.0, RS_MAX_VEHICLE_SIZE)
                           : vehicle_length(reader, tmpl, key->name);
        memcpy((char *)&dims + key->offset, &value, sizeof value);
    }
    dims.rocker_height = rs_config_quantity_in(reader, tmpl, "rocker_height", RS_DIM_LENGTH, 0.0,
                                               false, 0.0, RS_MAX_VEHICLE_SIZE);
    dims.cg_height = vehicle_length(reader, node, "cg_height");
    dims.cg_behind_front_axle = vehicle_length(reader, node, "cg_behind_front_axle");
    /* Under a template, parts is a map from generated part name to contact overrides. */
    const rs_config_node *overrides = rs_config_get(reader, node, "parts", RS_CONFIG_MAP, false);
    if (reader->failed)
        return;

    char why[400];
    const char *bad = NULL;
    if (rs_vehicle_template_build(&dims, vehicle, why, sizeof why, &bad) != 0) {
        const rs_config_node *at = bad != NULL ? peek(tmpl, bad) : NULL;
        if (at == NULL && bad != NULL)
            at = peek(node, bad);   /* cg_height, cg_behind_front_axle */
        rs_config_fail(reader, at != NULL ? at : tmpl, "%s", why);
        return;
    }
    for (int i = 0; i < vehicle->part_count; i++) {
        rs_part *part = &vehicle->parts[i];
        part->contact = kinds[part->kind];
        if (overrides == NULL)
            continue;
        const rs_config_node *own = rs_config_get(reader, overrides, part->name, RS_CONFIG_MAP,
                                                  false);
        if (own != NULL)
            read_contact(reader, own, &part->contact);
    }
}

/* One item of an explicit parts list. */
static void read_part(rs_config_reader *reader, const rs_config_node *item,
                      const rs_contact_params *kinds, const rs_vehicle *vehicle, rs_part *part)
{
    memset(part, 0, sizeof *part);
    if (rs_config_type(item) != RS_CONFIG_MAP) {
        rs_config_fail(reader, item, "a part is a map (name, kind, shape, ...), found %s",
                       type_article(item));
        return;
    }
    const rs_config_node *name = rs_config_get(reader, item, "name", RS_CONFIG_SCALAR, true);
    if (name != NULL) {
        const char *text = rs_config_scalar(name);
        if (text[0] == '\0' || strlen(text) >= sizeof part->name)
            rs_config_fail(reader, name, "a part name needs 1 to %zu characters",
                           sizeof part->name - 1);
        else
            snprintf(part->name, sizeof part->name, "%s", text);
        for (int j = 0; j < vehicle->part_count && !reader->failed; j++)
            if (strcmp(vehicle->parts[j].name, part->name) == 0)
                rs_config_fail(reader, name, "a part named '%s' is already defined (part %d); "
                               "names must be unique", part->name, j);
    }
    part->kind = (rs_part_kind)rs_config_choice(reader, item, "kind", k_kind_choices, 0, true);
    part->shape = (rs_shape_type)rs_config_choice(reader, item, "shape", k_shape_choices, 0, true);
    if (reader->failed)
        return;
    read_vector(reader, item, "center", part->shape != RS_SHAPE_HULL, part->center);
    switch (part->shape) {
    case RS_SHAPE_BOX: {
        const rs_config_node *half =
            read_vector(reader, item, "half_extents", true, part->half_extents);
        for (int i = 0; i < 3 && half != NULL; i++)
            if (!(part->half_extents[i] > 0.0))
                rs_config_fail(reader, rs_config_item(half, i), "%s must be > 0",
                               rs_config_scalar(rs_config_item(half, i)));
        break;
    }
    case RS_SHAPE_CYLINDER:
        part->radius = vehicle_length(reader, item, "radius");
        part->half_width = vehicle_length(reader, item, "half_width");
        break;
    case RS_SHAPE_HULL: {
        const rs_config_node *vertices =
            rs_config_get(reader, item, "vertices", RS_CONFIG_SEQUENCE, true);
        if (vertices == NULL)
            break;
        int n = rs_config_length(vertices);
        if (n < 4 || n > RS_HULL_MAX_VERTICES) {
            rs_config_fail(reader, vertices, "a hull needs 4 to %d vertices, found %d",
                           RS_HULL_MAX_VERTICES, n);
            break;
        }
        for (int i = 0; i < n && !reader->failed; i++) {
            const rs_config_node *vertex = rs_config_item(vertices, i);
            if (rs_config_type(vertex) != RS_CONFIG_SEQUENCE || rs_config_length(vertex) != 3) {
                rs_config_fail(reader, vertex, "a vertex is [x, y, z]");
                break;
            }
            for (int a = 0; a < 3; a++)
                part->vertices[i][a] =
                    part->center[a] +
                    rs_config_node_quantity(reader, rs_config_item(vertex, a), RS_DIM_LENGTH);
        }
        part->vertex_count = n;
        break;
    }
    }
    part->contact = kinds[part->kind];
    read_contact(reader, item, &part->contact);
    if (reader->failed)
        return;
    part->bound_radius = rs_part_bound_radius(part);
    char why[400];
    if (rs_vehicle_check_part(part, why, sizeof why) != 0)
        rs_config_fail(reader, item, "%s", why);
}

static void read_parts(rs_config_reader *reader, const rs_config_node *node,
                       const rs_config_node *list, const rs_contact_params *kinds,
                       rs_vehicle *vehicle)
{
    int n = rs_config_length(list);
    if (n < 1 || n > RS_VEHICLE_MAX_PARTS) {
        rs_config_fail(reader, list, "a vehicle needs 1 to %d parts, found %d",
                       RS_VEHICLE_MAX_PARTS, n);
        return;
    }
    vehicle->part_count = 0;
    for (int i = 0; i < n && !reader->failed; i++) {
        read_part(reader, rs_config_item(list, i), kinds, vehicle, &vehicle->parts[i]);
        vehicle->part_count = i + 1;
    }
    if (reader->failed)
        return;
    rs_vehicle_update_bounds(vehicle);
    /* Without a given cg_height the vehicle rests on its lowest point. */
    double lowest = INFINITY;
    for (int i = 0; i < vehicle->part_count; i++) {
        double point[3];
        rs_part_support(&vehicle->parts[i], (const double[3]){0.0, 0.0, -1.0}, point);
        lowest = fmin(lowest, point[2]);
    }
    if (lowest < 0.0) {
        vehicle->cg_height = rs_config_positive(reader, node, "cg_height", RS_DIM_LENGTH,
                                                -lowest, false);
    } else {
        vehicle->cg_height = rs_config_positive(reader, node, "cg_height", RS_DIM_LENGTH, NAN,
                                                false);
        if (!reader->failed && isnan(vehicle->cg_height))
            rs_config_fail(reader, list, "no part reaches below the CG (z < 0), so the ground "
                           "is unknown: give cg_height");
    }
}

int rs_vehicle_read(rs_config_reader *reader, const rs_config_node *vehicle_node,
                    rs_vehicle *vehicle)
{
    const rs_config_node *node = vehicle_node != NULL ? vehicle_node
                                                      : rs_config_root(reader->config);
    memset(vehicle, 0, sizeof *vehicle);
    if (node == NULL) {
        rs_config_fail(reader, NULL, "the vehicle document is empty");
        return -1;
    }
    if (rs_config_type(node) != RS_CONFIG_MAP) {
        rs_config_fail(reader, node, "a vehicle is a map (name, mass, gyration, template, ...), "
                       "found %s", type_article(node));
        return -1;
    }

    const rs_config_node *name = rs_config_get(reader, node, "name", RS_CONFIG_SCALAR, true);
    if (name != NULL) {
        if (strlen(rs_config_scalar(name)) >= sizeof vehicle->name)
            rs_config_fail(reader, name, "a vehicle name has at most %zu characters",
                           sizeof vehicle->name - 1);
        else
            snprintf(vehicle->name, sizeof vehicle->name, "%s", rs_config_scalar(name));
    }
    read_mass(reader, node, vehicle);
    read_inertia(reader, node, vehicle);
    rs_contact_params kinds[RS_PART_KIND_COUNT];
    read_kind_contacts(reader, node, kinds);

    const rs_config_node *tmpl = rs_config_get(reader, node, "template", RS_CONFIG_MAP, false);
    const rs_config_node *parts = peek(node, "parts");
    if (tmpl != NULL) {
        if (parts != NULL && rs_config_type(parts) != RS_CONFIG_MAP)
            rs_config_fail(reader, parts, "with a template, parts is a map from part name to "
                           "contact overrides (parts: {roof: {restitution: 0.1}}), found %s",
                           type_article(parts));
        else
            read_template(reader, node, tmpl, kinds, vehicle);
    } else if (parts != NULL && rs_config_type(parts) == RS_CONFIG_SEQUENCE) {
        read_parts(reader, node,
                   rs_config_get(reader, node, "parts", RS_CONFIG_SEQUENCE, true), kinds, vehicle);
    } else if (parts != NULL) {
        rs_config_fail(reader, parts, "without a template, parts is the list of parts "
                       "([{name, kind, shape, ...}, ...]), found %s", type_article(parts));
    } else if (!reader->failed) {
        rs_config_fail(reader, node, "missing key 'template' (the dimensions) or 'parts' (a "
                       "list of parts)");
    }

    char why[400];
    if (!reader->failed && rs_vehicle_validate(vehicle, why, sizeof why) != 0)
        rs_config_fail(reader, node, "%s", why);
    return reader->failed ? -1 : 0;
}

int rs_vehicle_load(const char *path, rs_vehicle *vehicle, char *err, size_t errlen)
{
    rs_config *config = NULL;
    char why[512];
    if (rs_config_load(path, &config, why, sizeof why) != 0) {
        if (err != NULL && errlen > 0)
            snprintf(err, errlen, "%s", why);
        return -1;
    }
    rs_config_reader reader;
    memset(&reader, 0, sizeof reader);
    reader.config = config;
    int status = rs_vehicle_read(&reader, NULL, vehicle);
    if (status == 0)
        status = rs_config_check_unused(&reader);
    if (status != 0 && err != NULL && errlen > 0)
        snprintf(err, errlen, "%s", reader.error);
    rs_config_free(config);
    return status != 0 ? -1 : 0;
}
