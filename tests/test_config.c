/* Tests for sim/config: the YAML tree (paths, lines, files), typed getters and their messages,
 * --set overrides, includes, the unused-key check, and the refusals (syntax, duplicates,
 * aliases, empty documents, missing files). */
#include "tests/test_helpers.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sim/base/config.h"

#define SCENARIO                                                                               \
    "# a scenario\n"                     /* 1 */                                               \
    "type: dolly\n"                      /* 2 */                                               \
    "launch:\n"                          /* 3 */                                               \
    "  speed: 31 mph\n"                  /* 4 */                                               \
    "  platform_angle: 23 deg\n"         /* 5 */                                               \
    "ground:\n"                          /* 6 */                                               \
    "  friction: 0.5\n"                  /* 7 */                                               \
    "  pieces:\n"                        /* 8 */                                               \
    "    - {type: plane, normal: [0, 0, 1], offset: 0 m}\n" /* 9 */                            \
    "    - type: box\n"                  /* 10 */                                              \
    "      size: 2 m\n"                  /* 11 */

static void assert_contains(const char *haystack, const char *needle)
{
    if (haystack == NULL || strstr(haystack, needle) == NULL)
        fail_msg("'%s' does not contain '%s'", haystack ? haystack : "(null)", needle);
}

static void assert_starts_with(const char *s, const char *prefix)
{
    if (strncmp(s, prefix, strlen(prefix)) != 0)
        fail_msg("'%s' does not start with '%s'", s, prefix);
}

static rs_config *parse_ok(const char *name, const char *text)
{
    char err[512] = "";
    rs_config *c = NULL;
    if (rs_config_parse(name, text, &c, err, sizeof err) != 0)
        fail_msg("parse of %s failed: %s", name, err);
    assert_non_null(c);
    return c;
}

/* Expects the text to be refused; returns the message in err. */
static void parse_fails(const char *text, char *err, size_t errlen)
{
    rs_config *c = (rs_config *)1;
    err[0] = '\0';
    assert_int_equal(rs_config_parse("bad.yaml", text, &c, err, errlen), -1);
    assert_null(c);
    assert_true(strlen(err) > 0);
}

static void set_ok(rs_config *c, const char *assignment)
{
    char err[512] = "";
    if (rs_config_set(c, assignment, err, sizeof err) != 0)
        fail_msg("--set %s failed: %s", assignment, err);
}

static void set_fails(rs_config *c, const char *assignment, char *err, size_t errlen)
{
    err[0] = '\0';
    assert_int_equal(rs_config_set(c, assignment, err, errlen), -1);
    assert_true(strlen(err) > 0);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(fputs(text, f) >= 0, 1);
    assert_int_equal(fclose(f), 0);
}

/* ---- the tree ----------------------------------------------------------------------------- */

static void test_tree_shape_paths_lines(void **state)
{
    (void)state;
    rs_config *c = parse_ok("s.yaml", SCENARIO);
    const rs_config_node *root = rs_config_root(c);
    assert_string_equal(rs_config_name(c), "s.yaml");
    assert_int_equal(rs_config_type(root), RS_CONFIG_MAP);
    assert_string_equal(rs_config_path(root), "");
    assert_int_equal(rs_config_length(root), 3);
    assert_string_equal(rs_config_key(root, 0), "type");
    assert_string_equal(rs_config_key(root, 1), "launch");
    assert_string_equal(rs_config_key(root, 2), "ground");
    assert_null(rs_config_key(root, 3));

    const rs_config_node *type = rs_config_value(root, 0);
    assert_int_equal(rs_config_type(type), RS_CONFIG_SCALAR);
    assert_string_equal(rs_config_scalar(type), "dolly");
    assert_int_equal(rs_config_line(type), 2);
    assert_string_equal(rs_config_file(type), "s.yaml");

    const rs_config_node *launch = rs_config_value(root, 1);
    assert_int_equal(rs_config_type(launch), RS_CONFIG_MAP);
    assert_null(rs_config_scalar(launch));
    assert_int_equal(rs_config_line(launch), 3); /* the line of "launch:" */
    assert_string_equal(rs_config_key(launch, 1), "platform_angle");
    assert_string_equal(rs_config_path(rs_config_value(launch, 1)), "launch.platform_angle");
    assert_int_equal(rs_config_line(rs_config_value(launch, 1)), 5);

    const rs_config_node *pieces = rs_config_value(rs_config_value(root, 2), 1);
    assert_int_equal(rs_config_type(pieces), RS_CONFIG_SEQUENCE);
    assert_string_equal(rs_config_path(pieces), "ground.pieces");
    assert_int_equal(rs_config_length(pieces), 2);
    assert_null(rs_config_item(pieces, 2));
    assert_null(rs_config_item(pieces, -1));

    const rs_config_node *p0 = rs_config_item(pieces, 0);
    assert_string_equal(rs_config_path(p0), "ground.pieces.0");
    assert_string_equal(rs_config_path(rs_config_value(p0, 0)), "ground.pieces.0.type");
    const rs_config_node *normal = rs_config_value(p0, 1);
    assert_int_equal(rs_config_type(normal), RS_CONFIG_SEQUENCE);
    assert_int_equal(rs_config_length(normal), 3);
    assert_string_equal(rs_config_scalar(rs_config_item(normal, 2)), "1");
    assert_string_equal(rs_config_path(rs_config_item(normal, 2)), "ground.pieces.0.normal.2");
    assert_int_equal(rs_config_line(rs_config_item(normal, 2)), 9);

    const rs_config_node *p1 = rs_config_item(pieces, 1);
    assert_int_equal(rs_config_line(p1), 10);
    assert_string_equal(rs_config_key(p1, 1), "size");
    assert_int_equal(rs_config_line(rs_config_value(p1, 1)), 11);
    assert_string_equal(rs_config_path(rs_config_value(p1, 1)), "ground.pieces.1.size");

    /* Accessors on the wrong kind of node or NULL. */
    assert_int_equal(rs_config_length(type), 0);
    assert_null(rs_config_item(launch, 0));
    assert_null(rs_config_key(pieces, 0));
    assert_null(rs_config_root(NULL));
    assert_int_equal(rs_config_line(NULL), 0);
    rs_config_free(c);
    rs_config_free(NULL);
}

/* ---- getters ------------------------------------------------------------------------------ */

static void test_quantities_with_units(void **state)
{
    (void)state;
    rs_config *c = parse_ok("s.yaml", SCENARIO);
    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *launch = rs_config_get(&r, NULL, "launch", RS_CONFIG_MAP, true);
    assert_non_null(launch);
    assert_close(rs_config_quantity(&r, launch, "speed", RS_DIM_SPEED, 0, true), 31 * MPH, 1e-9);
    assert_close(rs_config_quantity(&r, launch, "speed", RS_DIM_SPEED, 0, true), 13.858, 1e-3);
    assert_close(rs_config_quantity(&r, launch, "platform_angle", RS_DIM_ANGLE, 0, true),
                 23 * DEGREE, 1e-12);
    const rs_config_node *ground = rs_config_get(&r, NULL, "ground", RS_CONFIG_MAP, true);
    assert_close(rs_config_quantity(&r, ground, "friction", RS_DIM_NONE, 0, true), 0.5, 1e-15);
    /* Absent and optional: the fallback, no error. */
    assert_close(rs_config_quantity(&r, launch, "roll_rate", RS_DIM_ANGULAR_RATE, 7.5, false),
                 7.5, 0);
    assert_string_equal(rs_config_string(&r, NULL, "type", "x", true), "dolly");
    assert_string_equal(rs_config_string(&r, NULL, "name", "unnamed", false), "unnamed");
    assert_false(r.failed);

    /* Sequence items read as quantities. */
    const rs_config_node *pieces = rs_config_get(&r, ground, "pieces", RS_CONFIG_SEQUENCE, true);
    const rs_config_node *p0 = rs_config_item(pieces, 0);
    const rs_config_node *normal = rs_config_get(&r, p0, "normal", RS_CONFIG_SEQUENCE, true);
    assert_close(rs_config_node_quantity(&r, rs_config_item(normal, 2), RS_DIM_NONE), 1.0, 0);
    assert_close(rs_config_node_quantity(&r, rs_config_item(normal, 0), RS_DIM_NONE), 0.0, 0);
    assert_false(r.failed);
    rs_config_free(c);
}

static void test_quantity_bad_unit_names_path(void **state)
{
    (void)state;
    rs_config *c = parse_ok("s.yaml", "launch:\n  speed: 3 ft\n");
    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *launch = rs_config_get(&r, NULL, "launch", RS_CONFIG_MAP, true);
    assert_close(rs_config_quantity(&r, launch, "speed", RS_DIM_SPEED, -1.0, true), -1.0, 0);
    assert_true(r.failed);
    assert_starts_with(r.error, "s.yaml:2: launch.speed: '3 ft'");
    assert_contains(r.error, "speed");
    rs_config_free(c);
}

static void test_node_quantity_error_uses_item_path(void **state)
{
    (void)state;
    rs_config *c = parse_ok("g.yaml", "v: [1 m, 2 kg]\nm: {a: 1}\n");
    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *v = rs_config_get(&r, NULL, "v", RS_CONFIG_SEQUENCE, true);
    assert_close(rs_config_node_quantity(&r, rs_config_item(v, 0), RS_DIM_LENGTH), 1.0, 0);
    assert_false(r.failed);
    assert_close(rs_config_node_quantity(&r, rs_config_item(v, 1), RS_DIM_LENGTH), 0.0, 0);
    assert_true(r.failed);
    assert_starts_with(r.error, "g.yaml:1: v.1: '2 kg'");

    rs_config_reader r2 = {0};
    r2.config = c;
    const rs_config_node *m = rs_config_get(&r2, NULL, "m", RS_CONFIG_MAP, true);
    rs_config_node_quantity(&r2, m, RS_DIM_NONE);
    assert_string_equal(r2.error, "g.yaml:2: m: expected a scalar, found a map");

    rs_config_reader r3 = {0};
    r3.config = c;
    rs_config_node_quantity(&r3, rs_config_item(v, 5), RS_DIM_NONE);
    assert_true(r3.failed);
    assert_starts_with(r3.error, "g.yaml: ");
    rs_config_free(c);
}

static void test_required_missing_key(void **state)
{
    (void)state;
    rs_config *c = parse_ok("s.yaml", SCENARIO);
    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *launch = rs_config_get(&r, NULL, "launch", RS_CONFIG_MAP, true);
    assert_close(rs_config_quantity(&r, launch, "roll_rate", RS_DIM_ANGULAR_RATE, 3.0, true), 3.0,
                 0);
    assert_true(r.failed);
    assert_string_equal(r.error, "s.yaml:3: launch: missing key 'roll_rate'");

    rs_config_reader root = {0};
    root.config = c;
    assert_null(rs_config_get(&root, NULL, "vehicle", RS_CONFIG_MAP, true));
    assert_string_equal(root.error, "s.yaml: missing key 'vehicle'");

    rs_config_reader opt = {0};
    opt.config = c;
    assert_null(rs_config_get(&opt, NULL, "vehicle", RS_CONFIG_MAP, false));
    assert_false(opt.failed);
    rs_config_free(c);
}

static void test_type_mismatch(void **state)
{
    (void)state;
    rs_config *c = parse_ok("t.yaml", "a: 1\nlaunch: 5\nlist: [1]\n");
    rs_config_reader r = {0};
    r.config = c;
    assert_null(rs_config_get(&r, NULL, "launch", RS_CONFIG_MAP, true));
    assert_string_equal(r.error, "t.yaml:2: launch: expected a map, found a scalar");

    rs_config_reader r2 = {0};
    r2.config = c;
    assert_close(rs_config_quantity(&r2, NULL, "list", RS_DIM_NONE, 4.0, true), 4.0, 0);
    assert_string_equal(r2.error, "t.yaml:3: list: expected a scalar, found a sequence");
    rs_config_free(c);
}

static void test_out_of_range(void **state)
{
    (void)state;
    rs_config *c = parse_ok("v.yaml", "vehicle:\n  mass: -5 kg\n  track: 0 m\n  mu: 1.5\n"
                                      "  tilt: 100 deg\n  ok: 0.25\n");
    const rs_config_node *veh;

    rs_config_reader r = {0};
    r.config = c;
    veh = rs_config_get(&r, NULL, "vehicle", RS_CONFIG_MAP, true);
    assert_close(rs_config_positive(&r, veh, "mass", RS_DIM_MASS, 1000.0, true), 1000.0, 0);
    assert_string_equal(r.error, "v.yaml:2: vehicle.mass: -5 kg is out of range, expected > 0");

    /* Zero is not positive. */
    rs_config_reader r2 = {0};
    r2.config = c;
    veh = rs_config_get(&r2, NULL, "vehicle", RS_CONFIG_MAP, true);
    rs_config_positive(&r2, veh, "track", RS_DIM_LENGTH, 1.0, true);
    assert_true(r2.failed);
    assert_contains(r2.error, "v.yaml:3: vehicle.track: 0 m is out of range");

    rs_config_reader r3 = {0};
    r3.config = c;
    veh = rs_config_get(&r3, NULL, "vehicle", RS_CONFIG_MAP, true);
    assert_close(rs_config_quantity_in(&r3, veh, "ok", RS_DIM_NONE, 9, true, 0, 1), 0.25, 0);
    assert_false(r3.failed);
    rs_config_quantity_in(&r3, veh, "mu", RS_DIM_NONE, 9, true, 0, 1);
    assert_string_equal(r3.error, "v.yaml:4: vehicle.mu: 1.5 is out of range, expected between "
                                  "0 and 1");

    /* An angle bound prints in degrees; an open end prints as one comparison. */
    rs_config_reader r4 = {0};
    r4.config = c;
    veh = rs_config_get(&r4, NULL, "vehicle", RS_CONFIG_MAP, true);
    rs_config_quantity_in(&r4, veh, "tilt", RS_DIM_ANGLE, 0, true, -INFINITY, 90 * DEGREE);
    assert_string_equal(r4.error, "v.yaml:5: vehicle.tilt: 100 deg is out of range, expected "
                                  "<= 90 deg");
    rs_config_free(c);
}

static void test_choice(void **state)
{
    (void)state;
    static const char *const kinds[] = {"dolly", "initial", NULL};
    rs_config *c = parse_ok("s.yaml", "type: initial\nother: rolly\n");
    rs_config_reader r = {0};
    r.config = c;
    assert_int_equal(rs_config_choice(&r, NULL, "type", kinds, 0, true), 1);
    assert_int_equal(rs_config_choice(&r, NULL, "absent", kinds, 0, false), 0);
    assert_false(r.failed);
    assert_int_equal(rs_config_choice(&r, NULL, "other", kinds, -1, true), -1);
    assert_true(r.failed);
    assert_starts_with(r.error, "s.yaml:2: other: ");
    assert_contains(r.error, "'rolly'");
    assert_contains(r.error, "expected one of: dolly, initial");
    rs_config_free(c);
}

static void test_bool(void **state)
{
    (void)state;
    rs_config *c = parse_ok("b.yaml", "a: true\nb: no\nc: Yes\nd: FALSE\ne: maybe\n");
    rs_config_reader r = {0};
    r.config = c;
    assert_true(rs_config_bool(&r, NULL, "a", false));
    assert_false(rs_config_bool(&r, NULL, "b", true));
    assert_true(rs_config_bool(&r, NULL, "c", false));
    assert_false(rs_config_bool(&r, NULL, "d", true));
    assert_true(rs_config_bool(&r, NULL, "absent", true));
    assert_false(rs_config_bool(&r, NULL, "absent", false));
    assert_false(r.failed);
    assert_true(rs_config_bool(&r, NULL, "e", true));
    assert_true(r.failed);
    assert_starts_with(r.error, "b.yaml:5: e: 'maybe'");
    rs_config_free(c);
}

static void test_integer(void **state)
{
    (void)state;
    rs_config *c = parse_ok("i.yaml", "n: 12\nneg: -4\nhalf: 2.5\nbig: 99\nexp: 1e3\nword: x\n");
    rs_config_reader r = {0};
    r.config = c;
    assert_int_equal(rs_config_integer(&r, NULL, "n", 0, true, 0, 100), 12);
    assert_int_equal(rs_config_integer(&r, NULL, "neg", 0, true, -10, 10), -4);
    assert_int_equal(rs_config_integer(&r, NULL, "absent", 7, false, 0, 10), 7);
    assert_false(r.failed);

    static const char *const bad[] = {"half", "exp", "word"};
    for (int i = 0; i < 3; i++) {
        rs_config_reader rb = {0};
        rb.config = c;
        assert_int_equal(rs_config_integer(&rb, NULL, bad[i], 5, true, 0, 1000), 5);
        assert_true(rb.failed);
        assert_contains(rb.error, "not a whole number");
    }
    rs_config_reader rr = {0};
    rr.config = c;
    assert_int_equal(rs_config_integer(&rr, NULL, "big", 1, true, 1, 10), 1);
    assert_string_equal(rr.error, "i.yaml:4: big: 99 is out of range, expected between 1 and 10");
    rs_config_free(c);
}

static void test_first_error_wins(void **state)
{
    (void)state;
    rs_config *c = parse_ok("f.yaml", "a: 1 m\nb: 2 kg\nc: fine\n");
    rs_config_reader r = {0};
    r.config = c;
    rs_config_quantity(&r, NULL, "b", RS_DIM_LENGTH, 0, true); /* first error */
    char first[sizeof r.error];
    strcpy(first, r.error);
    assert_contains(first, "f.yaml:2: b:");
    /* Later calls return fallbacks and leave the message alone. */
    assert_close(rs_config_quantity(&r, NULL, "a", RS_DIM_LENGTH, 42.0, true), 42.0, 0);
    assert_string_equal(rs_config_string(&r, NULL, "c", "fb", true), "fb");
    assert_null(rs_config_get(&r, NULL, "missing", RS_CONFIG_MAP, true));
    rs_config_fail(&r, NULL, "second error");
    assert_int_equal(rs_config_check_unused(&r), -1);
    assert_string_equal(r.error, first);
    rs_config_free(c);

    /* rs_config_fail on its own: NULL node names the document; a node names its place. */
    rs_config *d = parse_ok("doc.yaml", "x:\n  y: 1 m\n");
    rs_config_reader r2 = {0};
    r2.config = d;
    rs_config_fail(&r2, NULL, "bad %d", 3);
    assert_string_equal(r2.error, "doc.yaml: bad 3");
    rs_config_reader r3 = {0};
    r3.config = d;
    const rs_config_node *x = rs_config_get(&r3, NULL, "x", RS_CONFIG_MAP, true);
    rs_config_fail(&r3, rs_config_value(x, 0), "nope");
    assert_string_equal(r3.error, "doc.yaml:2: x.y: nope");

    /* A reader without a config, or NULL maps, is tolerated. */
    rs_config_reader empty = {0};
    assert_null(rs_config_get(&empty, NULL, "x", RS_CONFIG_MAP, true));
    assert_close(rs_config_quantity(&empty, NULL, "x", RS_DIM_NONE, 2.0, true), 2.0, 0);
    rs_config_free(d);
}

/* ---- --set -------------------------------------------------------------------------------- */

static void test_set_overrides_and_creates(void **state)
{
    (void)state;
    rs_config *c = parse_ok("s.yaml", SCENARIO);
    set_ok(c, "launch.speed=30mph");
    set_ok(c, "  launch.roll_rate = 10 deg/s ");
    set_ok(c, "vehicle.parts.roof.restitution=0.1");
    set_ok(c, "type=initial");

    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *launch = rs_config_get(&r, NULL, "launch", RS_CONFIG_MAP, true);
    assert_close(rs_config_quantity(&r, launch, "speed", RS_DIM_SPEED, 0, true), 30 * MPH, 1e-12);
    assert_close(rs_config_quantity(&r, launch, "roll_rate", RS_DIM_ANGULAR_RATE, 0, true),
                 10 * DEGREE, 1e-12);
    const rs_config_node *speed = rs_config_get(&r, launch, "speed", RS_CONFIG_SCALAR, true);
    assert_string_equal(rs_config_file(speed), "--set");
    assert_int_equal(rs_config_line(speed), 0);
    assert_string_equal(rs_config_path(speed), "launch.speed");
    /* The map it went into is still the file's. */
    assert_string_equal(rs_config_file(launch), "s.yaml");
    assert_string_equal(rs_config_key(launch, 2), "roll_rate");

    const rs_config_node *veh = rs_config_get(&r, NULL, "vehicle", RS_CONFIG_MAP, true);
    assert_string_equal(rs_config_file(veh), "--set");
    const rs_config_node *parts = rs_config_get(&r, veh, "parts", RS_CONFIG_MAP, true);
    const rs_config_node *roof = rs_config_get(&r, parts, "roof", RS_CONFIG_MAP, true);
    assert_string_equal(rs_config_path(roof), "vehicle.parts.roof");
    assert_close(rs_config_quantity(&r, roof, "restitution", RS_DIM_NONE, 0, true), 0.1, 1e-15);
    assert_string_equal(rs_config_string(&r, NULL, "type", "", true), "initial");
    assert_false(r.failed);

    /* Errors about a --set value name it as such. */
    set_ok(c, "launch.platform_angle=-5 kg");
    rs_config_quantity(&r, launch, "platform_angle", RS_DIM_ANGLE, 0, true);
    assert_true(r.failed);
    assert_starts_with(r.error, "--set launch.platform_angle: '-5 kg'");
    rs_config_free(c);
}

static void test_set_sequence_items(void **state)
{
    (void)state;
    rs_config *c = parse_ok("s.yaml", SCENARIO);
    set_ok(c, "ground.pieces.1.size=3 m");
    set_ok(c, "ground.pieces.0.normal.2=2");
    set_ok(c, "ground.pieces.0.normal=[0, 1, 0]");
    set_ok(c, "ground.extra={a: 1, b: [x]}");
    set_ok(c, "ground.name='a: b'");
    set_ok(c, "ground.note=a: b # not a comment");

    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *ground = rs_config_get(&r, NULL, "ground", RS_CONFIG_MAP, true);
    const rs_config_node *pieces = rs_config_get(&r, ground, "pieces", RS_CONFIG_SEQUENCE, true);
    assert_close(rs_config_quantity(&r, rs_config_item(pieces, 1), "size", RS_DIM_LENGTH, 0, true),
                 3.0, 0);
    const rs_config_node *normal =
        rs_config_get(&r, rs_config_item(pieces, 0), "normal", RS_CONFIG_SEQUENCE, true);
    assert_int_equal(rs_config_length(normal), 3);
    assert_string_equal(rs_config_scalar(rs_config_item(normal, 1)), "1");
    assert_string_equal(rs_config_path(rs_config_item(normal, 1)), "ground.pieces.0.normal.1");
    assert_string_equal(rs_config_file(rs_config_item(normal, 1)), "--set");
    const rs_config_node *extra = rs_config_get(&r, ground, "extra", RS_CONFIG_MAP, true);
    assert_int_equal(rs_config_length(extra), 2);
    assert_string_equal(rs_config_path(rs_config_value(extra, 1)), "ground.extra.b");
    assert_string_equal(rs_config_string(&r, ground, "name", "", true), "a: b");
    assert_string_equal(rs_config_string(&r, ground, "note", "", true), "a: b # not a comment");
    assert_false(r.failed);
    rs_config_free(c);
}

static void test_set_errors(void **state)
{
    (void)state;
    char err[512];
    rs_config *c = parse_ok("s.yaml", SCENARIO);

    set_fails(c, "launch.speed", err, sizeof err);
    assert_contains(err, "launch.speed");
    assert_contains(err, "KEY=VALUE");

    set_fails(c, "=5", err, sizeof err);
    assert_contains(err, "'=5'");
    set_fails(c, "a..b=5", err, sizeof err);
    assert_contains(err, "a..b");

    set_fails(c, "type.x=1", err, sizeof err);
    assert_starts_with(err, "--set type.x: 'type' is a scalar (s.yaml:2)");

    set_fails(c, "ground.pieces.2.type=plane", err, sizeof err);
    assert_starts_with(err, "--set ground.pieces.2.type: index 2 is out of range");
    assert_contains(err, "2 items");

    set_fails(c, "ground.pieces.first.type=plane", err, sizeof err);
    assert_contains(err, "'first'");

    set_fails(c, "ground.x=[1, 2", err, sizeof err);
    assert_starts_with(err, "--set ground.x: YAML error");

    /* Nothing was changed by the failed ones. */
    rs_config_reader r = {0};
    r.config = c;
    assert_string_equal(rs_config_string(&r, NULL, "type", "", true), "dolly");
    const rs_config_node *ground = rs_config_get(&r, NULL, "ground", RS_CONFIG_MAP, true);
    assert_int_equal(rs_config_length(ground), 2);
    assert_null(rs_config_get(&r, NULL, "a", RS_CONFIG_MAP, false));
    rs_config_free(c);
}

/* ---- unused keys -------------------------------------------------------------------------- */

static void test_unknown_key_in_file(void **state)
{
    (void)state;
    rs_config *c = parse_ok("v.yaml", "vehicle:\n  mass: 1800 kg\n  name: suv\n  trak: 1.5 m\n");
    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *veh = rs_config_get(&r, NULL, "vehicle", RS_CONFIG_MAP, true);
    rs_config_positive(&r, veh, "mass", RS_DIM_MASS, 0, true);
    rs_config_string(&r, veh, "name", "", false);
    rs_config_positive(&r, veh, "track", RS_DIM_LENGTH, 1.5, false); /* absent: still valid */
    rs_config_positive(&r, veh, "track", RS_DIM_LENGTH, 1.5, false); /* asked twice */
    assert_false(r.failed);
    assert_int_equal(rs_config_check_unused(&r), -1);
    assert_true(r.failed);
    /* Nearest first (ties in the order asked), three at most, track listed once though asked
     * twice: distances track 1, mass 4, name 4, vehicle 5. */
    assert_string_equal(r.error, "v.yaml:4: unknown key 'vehicle.trak' (nearest valid: "
                                 "vehicle.track, vehicle.mass, vehicle.name)");
    rs_config_free(c);
}

static void test_unknown_key_nested_in_sequence(void **state)
{
    (void)state;
    rs_config *c = parse_ok("g.yaml", "pieces:\n  - type: plane\n  - type: box\n    tpye: x\n");
    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *pieces = rs_config_get(&r, NULL, "pieces", RS_CONFIG_SEQUENCE, true);
    for (int i = 0; i < rs_config_length(pieces); i++)
        rs_config_string(&r, rs_config_item(pieces, i), "type", "", true);
    assert_int_equal(rs_config_check_unused(&r), -1);
    assert_starts_with(r.error, "g.yaml:4: unknown key 'pieces.1.tpye' (nearest valid: "
                                "pieces.1.type");
    rs_config_free(c);
}

static void test_unknown_set_path(void **state)
{
    (void)state;
    rs_config *c = parse_ok("s.yaml", "launch:\n  speed: 31 mph\n");
    set_ok(c, "launch.sped=30 mph");
    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *launch = rs_config_get(&r, NULL, "launch", RS_CONFIG_MAP, true);
    rs_config_quantity(&r, launch, "speed", RS_DIM_SPEED, 0, true);
    assert_int_equal(rs_config_check_unused(&r), -1);
    assert_starts_with(r.error, "--set launch.sped: unknown key");
    assert_contains(r.error, "launch.speed");
    rs_config_free(c);
}

static void test_all_used(void **state)
{
    (void)state;
    rs_config *c = parse_ok("s.yaml", SCENARIO);
    rs_config_reader r = {0};
    r.config = c;
    rs_config_string(&r, NULL, "type", "", true);
    const rs_config_node *launch = rs_config_get(&r, NULL, "launch", RS_CONFIG_MAP, true);
    rs_config_quantity(&r, launch, "speed", RS_DIM_SPEED, 0, true);
    rs_config_quantity(&r, launch, "platform_angle", RS_DIM_ANGLE, 0, true);
    const rs_config_node *ground = rs_config_get(&r, NULL, "ground", RS_CONFIG_MAP, true);
    rs_config_quantity(&r, ground, "friction", RS_DIM_NONE, 0, true);

    /* pieces is not read yet: reported. */
    rs_config_reader partial = r;
    assert_int_equal(rs_config_check_unused(&partial), -1);
    assert_contains(partial.error, "s.yaml:8: unknown key 'ground.pieces'");

    /* Marked wholesale: nothing left. */
    const rs_config_node *pieces = rs_config_get(&r, ground, "pieces", RS_CONFIG_SEQUENCE, true);
    rs_config_reader half = r;
    assert_int_equal(rs_config_check_unused(&half), -1);
    assert_contains(half.error, "s.yaml:9: unknown key 'ground.pieces.0.type'");

    rs_config_mark_used((rs_config_node *)pieces);
    assert_int_equal(rs_config_check_unused(&r), 0);
    assert_false(r.failed);
    rs_config_free(c);
}

/* ---- files and includes ------------------------------------------------------------------- */

typedef struct tmp_tree {
    char dir[256];
    char scenario[320];
    char vehicle[320];
    char scen_dir[300];
    char veh_dir[300];
} tmp_tree;

static void make_tree(tmp_tree *t)
{
    strcpy(t->dir, "/tmp/rollsim-config-XXXXXX");
    assert_non_null(mkdtemp(t->dir));
    snprintf(t->scen_dir, sizeof t->scen_dir, "%s/scenarios", t->dir);
    snprintf(t->veh_dir, sizeof t->veh_dir, "%s/vehicles", t->dir);
    assert_int_equal(mkdir(t->scen_dir, 0700), 0);
    assert_int_equal(mkdir(t->veh_dir, 0700), 0);
    snprintf(t->scenario, sizeof t->scenario, "%s/s.yaml", t->scen_dir);
    snprintf(t->vehicle, sizeof t->vehicle, "%s/suv.yaml", t->veh_dir);
    write_file(t->scenario, "type: dolly\n"
                            "vehicle: ../vehicles/suv.yaml\n"
                            "other: ../vehicles/none.yaml\n");
    write_file(t->vehicle, "# an SUV\n"
                           "mass: 1800 kg\n"
                           "track: -1.5 m\n"
                           "parts:\n"
                           "  roof: {restitution: 0.2}\n");
}

static void remove_tree(tmp_tree *t)
{
    unlink(t->scenario);
    unlink(t->vehicle);
    rmdir(t->scen_dir);
    rmdir(t->veh_dir);
    rmdir(t->dir);
}

static void test_load_and_include(void **state)
{
    (void)state;
    tmp_tree t;
    make_tree(&t);
    char err[512] = "";
    rs_config *c = NULL;
    assert_int_equal(rs_config_load(t.scenario, &c, err, sizeof err), 0);
    assert_string_equal(rs_config_name(c), t.scenario);

    /* Absent key: nothing to do. */
    assert_int_equal(rs_config_include(c, "nothing", err, sizeof err), 0);
    assert_int_equal(rs_config_include(c, "vehicle", err, sizeof err), 0);
    /* Already a map: nothing to do. */
    assert_int_equal(rs_config_include(c, "vehicle", err, sizeof err), 0);
    set_ok(c, "vehicle.parts.roof.restitution=0.1");

    rs_config_reader r = {0};
    r.config = c;
    assert_string_equal(rs_config_string(&r, NULL, "type", "", true), "dolly");
    const rs_config_node *veh = rs_config_get(&r, NULL, "vehicle", RS_CONFIG_MAP, true);
    assert_non_null(veh);
    assert_string_equal(rs_config_path(veh), "vehicle");
    char expect_file[400];
    snprintf(expect_file, sizeof expect_file, "%s/../vehicles/suv.yaml", t.scen_dir);
    assert_string_equal(rs_config_file(veh), expect_file);
    assert_close(rs_config_positive(&r, veh, "mass", RS_DIM_MASS, 0, true), 1800, 0);
    const rs_config_node *parts = rs_config_get(&r, veh, "parts", RS_CONFIG_MAP, true);
    const rs_config_node *roof = rs_config_get(&r, parts, "roof", RS_CONFIG_MAP, true);
    assert_string_equal(rs_config_path(roof), "vehicle.parts.roof");
    assert_int_equal(rs_config_line(roof), 5);
    assert_close(rs_config_quantity(&r, roof, "restitution", RS_DIM_NONE, 0, true), 0.1, 1e-15);
    assert_false(r.failed);

    /* An error in the included file names that file and its line. */
    rs_config_positive(&r, veh, "track", RS_DIM_LENGTH, 1.0, true);
    char expect[512];
    snprintf(expect, sizeof expect, "%s:3: vehicle.track: -1.5 m is out of range, expected > 0",
             expect_file);
    assert_string_equal(r.error, expect);

    /* A missing include names the file it looked for and where it was named. */
    err[0] = '\0';
    assert_int_equal(rs_config_include(c, "other", err, sizeof err), -1);
    assert_contains(err, "none.yaml");
    assert_contains(err, "cannot open");
    char where[400];
    snprintf(where, sizeof where, "%s:3: other:", t.scenario);
    assert_starts_with(err, where);
    rs_config_free(c);

    /* --set can name another file before the include. */
    assert_int_equal(rs_config_load(t.scenario, &c, err, sizeof err), 0);
    set_ok(c, "other=");
    assert_int_equal(rs_config_include(c, "other", err, sizeof err), -1);
    assert_starts_with(err, "--set other: ");
    rs_config_free(c);
    remove_tree(&t);
}

/* ---- cloning ------------------------------------------------------------------------------ */

/* a and b have the same tree: types, keys, files, lines, paths, scalars; b's own copies (its
 * strings are not a's). */
static void assert_same_tree(const rs_config_node *a, const rs_config_node *b)
{
    assert_non_null(a);
    assert_non_null(b);
    assert_true(a != b);
    assert_int_equal(rs_config_type(a), rs_config_type(b));
    assert_int_equal(rs_config_line(a), rs_config_line(b));
    assert_string_equal(rs_config_file(a), rs_config_file(b));
    if (strcmp(rs_config_file(a), "--set") != 0)
        assert_true(rs_config_file(a) != rs_config_file(b)); /* the clone's own file name */
    assert_string_equal(rs_config_path(a), rs_config_path(b));
    assert_true(rs_config_path(a) != rs_config_path(b));
    assert_int_equal(rs_config_length(a), rs_config_length(b));
    if (rs_config_type(a) == RS_CONFIG_SCALAR) {
        assert_string_equal(rs_config_scalar(a), rs_config_scalar(b));
        assert_true(rs_config_scalar(a) != rs_config_scalar(b));
    }
    for (int i = 0; i < rs_config_length(a); i++) {
        if (rs_config_type(a) == RS_CONFIG_MAP) {
            assert_string_equal(rs_config_key(a, i), rs_config_key(b, i));
            assert_true(rs_config_key(a, i) != rs_config_key(b, i));
            assert_same_tree(rs_config_value(a, i), rs_config_value(b, i));
        } else {
            assert_same_tree(rs_config_item(a, i), rs_config_item(b, i));
        }
    }
}

static void test_clone_is_deep_and_independent(void **state)
{
    (void)state;
    tmp_tree t;
    make_tree(&t);
    char err[512] = "";
    rs_config *c = NULL;
    assert_int_equal(rs_config_load(t.scenario, &c, err, sizeof err), 0);
    assert_int_equal(rs_config_include(c, "vehicle", err, sizeof err), 0);
    set_ok(c, "vehicle.parts.roof.restitution=0.1");
    set_ok(c, "launch.speed=30 mph"); /* new --set maps */
    set_ok(c, "list=[1 m, {a: 2}]");

    rs_config *k = rs_config_clone(c);
    assert_non_null(k);
    assert_string_equal(rs_config_name(k), t.scenario);
    assert_true(rs_config_name(k) != rs_config_name(c));
    assert_same_tree(rs_config_root(c), rs_config_root(k));

    /* Values, files and lines through the getters, from both files and --set. */
    char expect_file[400];
    snprintf(expect_file, sizeof expect_file, "%s/../vehicles/suv.yaml", t.scen_dir);
    rs_config_reader r = {0};
    r.config = k;
    const rs_config_node *veh = rs_config_get(&r, NULL, "vehicle", RS_CONFIG_MAP, true);
    assert_string_equal(rs_config_file(veh), expect_file);
    const rs_config_node *mass = rs_config_get(&r, veh, "mass", RS_CONFIG_SCALAR, true);
    assert_int_equal(rs_config_line(mass), 2);
    const rs_config_node *type = rs_config_get(&r, NULL, "type", RS_CONFIG_SCALAR, true);
    assert_string_equal(rs_config_file(type), t.scenario);
    assert_int_equal(rs_config_line(type), 1);
    const rs_config_node *launch = rs_config_get(&r, NULL, "launch", RS_CONFIG_MAP, true);
    assert_close(rs_config_quantity(&r, launch, "speed", RS_DIM_SPEED, 0, true), 30 * 0.44704,
                 1e-12);
    assert_string_equal(rs_config_file(launch), "--set");
    assert_false(r.failed);

    /* A value set in the clone: the source still has the old one, and the other way round. */
    set_ok(k, "vehicle.mass=2000 kg");
    set_ok(c, "type=initial");
    rs_config_reader rc = {0}, rk = {0};
    rc.config = c;
    rk.config = k;
    const rs_config_node *vc = rs_config_get(&rc, NULL, "vehicle", RS_CONFIG_MAP, true);
    const rs_config_node *vk = rs_config_get(&rk, NULL, "vehicle", RS_CONFIG_MAP, true);
    assert_close(rs_config_positive(&rc, vc, "mass", RS_DIM_MASS, 0, true), 1800, 0);
    assert_close(rs_config_positive(&rk, vk, "mass", RS_DIM_MASS, 0, true), 2000, 0);
    assert_string_equal(rs_config_string(&rc, NULL, "type", "", true), "initial");
    assert_string_equal(rs_config_string(&rk, NULL, "type", "", true), "dolly");
    assert_false(rc.failed);
    assert_false(rk.failed);

    /* Freeing the source leaves the clone whole (ASan: no use after free of names or nodes),
     * and a clone of the clone is a clone too. */
    rs_config *k2 = rs_config_clone(k);
    assert_non_null(k2);
    rs_config_free(c);
    assert_same_tree(rs_config_root(k), rs_config_root(k2));
    rs_config_reader r2 = {0};
    r2.config = k2;
    veh = rs_config_get(&r2, NULL, "vehicle", RS_CONFIG_MAP, true);
    assert_string_equal(rs_config_file(veh), expect_file);
    rs_config_positive(&r2, veh, "track", RS_DIM_LENGTH, 1.0, true);
    char expect[512];
    snprintf(expect, sizeof expect, "%s:3: vehicle.track: -1.5 m is out of range, expected > 0",
             expect_file);
    assert_string_equal(r2.error, expect);
    rs_config_free(k);
    rs_config_free(k2);

    assert_null(rs_config_clone(NULL));
    remove_tree(&t);
}

/* The used flags and the asked-for paths come along: a clone checks unused keys as the source
 * does, and what the clone reads does not count for the source. */
static void test_clone_keeps_check_unused(void **state)
{
    (void)state;
    rs_config *c = parse_ok("v.yaml", "vehicle:\n  mass: 1800 kg\n  name: suv\n  trak: 1.5 m\n");
    rs_config_reader r = {0};
    r.config = c;
    const rs_config_node *veh = rs_config_get(&r, NULL, "vehicle", RS_CONFIG_MAP, true);
    rs_config_positive(&r, veh, "mass", RS_DIM_MASS, 0, true);
    rs_config_string(&r, veh, "name", "", false);
    rs_config_positive(&r, veh, "track", RS_DIM_LENGTH, 1.5, false); /* absent: still valid */
    const char *expected = "v.yaml:4: unknown key 'vehicle.trak' (nearest valid: "
                           "vehicle.track, vehicle.mass, vehicle.name)";

    /* Cloned after reading: nothing more asked of the clone, the same verdict. */
    rs_config *k = rs_config_clone(c);
    assert_non_null(k);
    rs_config_reader rk = {0};
    rk.config = k;
    assert_int_equal(rs_config_check_unused(&rk), -1);
    assert_string_equal(rk.error, expected);

    /* The clone's path set works on: many more paths (past a rehash), track asked again is
     * still one path; reading trak in the clone leaves the source's trak unused. */
    rs_config_reader rk2 = {0};
    rk2.config = k;
    const rs_config_node *vk = rs_config_get(&rk2, NULL, "vehicle", RS_CONFIG_MAP, true);
    for (int i = 0; i < 100; i++) {
        char key[32];
        snprintf(key, sizeof key, "zz_absent_%d", i);
        rs_config_get(&rk2, vk, key, RS_CONFIG_SCALAR, false);
    }
    rs_config_positive(&rk2, vk, "track", RS_DIM_LENGTH, 1.5, false);
    rs_config_reader rk3 = rk2;
    assert_int_equal(rs_config_check_unused(&rk3), -1);
    assert_string_equal(rk3.error, expected);
    rs_config_quantity(&rk2, vk, "trak", RS_DIM_LENGTH, 0, true);
    assert_int_equal(rs_config_check_unused(&rk2), 0);

    assert_int_equal(rs_config_check_unused(&r), -1);
    assert_string_equal(r.error, expected);

    /* Cloned before reading: nothing used yet, so the first key is reported. */
    rs_config *fresh = parse_ok("v.yaml", "vehicle:\n  mass: 1800 kg\n");
    rs_config *fk = rs_config_clone(fresh);
    rs_config_reader rf = {0};
    rf.config = fk;
    assert_int_equal(rs_config_check_unused(&rf), -1);
    assert_string_equal(rf.error, "v.yaml:1: unknown key 'vehicle'");
    /* ... and what the source read before the clone was made counts in the clone. */
    rs_config_reader rs = {0};
    rs.config = fresh;
    rs_config_positive(&rs, rs_config_get(&rs, NULL, "vehicle", RS_CONFIG_MAP, true), "mass",
                       RS_DIM_MASS, 0, true);
    rs_config *fk2 = rs_config_clone(fresh);
    rs_config_reader rf2 = {0};
    rf2.config = fk2;
    assert_int_equal(rs_config_check_unused(&rf2), 0);
    /* A --set in the clone that nothing asks for is an unknown key there, not in the source. */
    set_ok(fk2, "vehicle.mas=1 kg");
    rs_config_reader rf3 = {0};
    rf3.config = fk2;
    assert_int_equal(rs_config_check_unused(&rf3), -1);
    assert_string_equal(rf3.error, "--set vehicle.mas: unknown key (nearest valid: vehicle.mass, "
                                   "vehicle)");
    rs_config_reader rs2 = {0};
    rs2.config = fresh;
    assert_int_equal(rs_config_check_unused(&rs2), 0);

    rs_config_free(fresh);
    rs_config_free(fk);
    rs_config_free(fk2);
    rs_config_free(k);
    rs_config_free(c);
}

static void test_load_failures(void **state)
{
    (void)state;
    tmp_tree t;
    make_tree(&t);
    char err[512] = "";
    rs_config *c = (rs_config *)1;
    char missing[400];
    snprintf(missing, sizeof missing, "%s/nope.yaml", t.dir);
    assert_int_equal(rs_config_load(missing, &c, err, sizeof err), -1);
    assert_null(c);
    char expect[512];
    snprintf(expect, sizeof expect, "%s: cannot open: No such file or directory", missing);
    assert_string_equal(err, expect);

    write_file(t.vehicle, "mass: 1800 kg\nparts: [1, 2\n");
    assert_int_equal(rs_config_load(t.vehicle, &c, err, sizeof err), -1);
    assert_contains(err, t.vehicle);
    assert_contains(err, "YAML error");

    /* The same error from an included file. */
    assert_int_equal(rs_config_load(t.scenario, &c, err, sizeof err), 0);
    assert_int_equal(rs_config_include(c, "vehicle", err, sizeof err), -1);
    assert_contains(err, "suv.yaml:");
    assert_contains(err, "YAML error");
    rs_config_free(c);
    remove_tree(&t);
}

/* ---- refusals ----------------------------------------------------------------------------- */

static void test_malformed_yaml(void **state)
{
    (void)state;
    char err[512];
    parse_fails("a: [1, 2\n", err, sizeof err);
    assert_starts_with(err, "bad.yaml:");
    assert_contains(err, "YAML error: ");
    parse_fails("a: 1\n b: 2\n", err, sizeof err);
    assert_starts_with(err, "bad.yaml:2: YAML error: ");
}

static void test_duplicate_key(void **state)
{
    (void)state;
    char err[512];
    parse_fails("launch:\n  speed: 1 m/s\n  angle: 2\n  speed: 3 m/s\n", err, sizeof err);
    assert_string_equal(err, "bad.yaml:4: duplicate key 'launch.speed' (first on line 2)");
}

static void test_anchor_alias_refused(void **state)
{
    (void)state;
    char err[512];
    parse_fails("a: &x 1\nb: 2\n", err, sizeof err);
    assert_contains(err, "bad.yaml:1:");
    assert_contains(err, "anchor");
    parse_fails("a: 1\nb: *x\n", err, sizeof err);
    assert_contains(err, "bad.yaml:2:");
    parse_fails("base: &b {m: 1}\nc:\n  <<: *b\n", err, sizeof err);
    assert_contains(err, "not supported");
}

static void test_document_shape_refused(void **state)
{
    (void)state;
    char err[512];
    parse_fails("", err, sizeof err);
    assert_string_equal(err, "bad.yaml: empty document");
    parse_fails("# only a comment\n\n", err, sizeof err);
    assert_string_equal(err, "bad.yaml: empty document");
    parse_fails("a: 1\n---\nb: 2\n", err, sizeof err);
    assert_starts_with(err, "bad.yaml:2: ");
    assert_contains(err, "document");
    parse_fails("- 1\n- 2\n", err, sizeof err);
    assert_contains(err, "map");
    parse_fails("just text\n", err, sizeof err);
    assert_contains(err, "found a scalar");
    parse_fails("? [a, b]\n: 1\n", err, sizeof err);
    assert_contains(err, "keys must be scalars");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tree_shape_paths_lines),
        cmocka_unit_test(test_quantities_with_units),
        cmocka_unit_test(test_quantity_bad_unit_names_path),
        cmocka_unit_test(test_node_quantity_error_uses_item_path),
        cmocka_unit_test(test_required_missing_key),
        cmocka_unit_test(test_type_mismatch),
        cmocka_unit_test(test_out_of_range),
        cmocka_unit_test(test_choice),
        cmocka_unit_test(test_bool),
        cmocka_unit_test(test_integer),
        cmocka_unit_test(test_first_error_wins),
        cmocka_unit_test(test_set_overrides_and_creates),
        cmocka_unit_test(test_set_sequence_items),
        cmocka_unit_test(test_set_errors),
        cmocka_unit_test(test_unknown_key_in_file),
        cmocka_unit_test(test_unknown_key_nested_in_sequence),
        cmocka_unit_test(test_unknown_set_path),
        cmocka_unit_test(test_all_used),
        cmocka_unit_test(test_load_and_include),
        cmocka_unit_test(test_clone_is_deep_and_independent),
        cmocka_unit_test(test_clone_keeps_check_unused),
        cmocka_unit_test(test_load_failures),
        cmocka_unit_test(test_malformed_yaml),
        cmocka_unit_test(test_duplicate_key),
        cmocka_unit_test(test_anchor_alias_refused),
        cmocka_unit_test(test_document_shape_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
