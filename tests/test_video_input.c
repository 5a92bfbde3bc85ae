/* rollsim analyze on what video-tracking tools write: Tracker-style exports (a title line, the
 * header, a row of units), semicolons with decimal commas, tabs, times rounded to the
 * millisecond at 30 fps (--fps), planar data (t, y, z, roll only). The files are made here from
 * a motion whose every velocity is known: free flight, one impact of constant force, free
 * flight. */
#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>

#include "sim/analysis.h"
#include "sim/rollover.h"
#include "tests/cli_run.h"
#include "tests/temp_dir.h"
#include "tests/test_helpers.h"

#define G RS_STANDARD_GRAVITY
#define FPS 30.0
#define FRAMES 37                 /* 0 to 1.2 s */

static int setup(void **state)
{
    (void)state;
    rs_sim_init();
    rs_sim_thread_init();
    return 0;
}

/* ---- the generator ------------------------------------------------------------------------ */

/* Planar motion in the roll plane (world y, z up, roll): from y0, z0, roll0 at v0, flight under
 * gravity, and an impact from impact_start over impact_duration that changes v_y, v_z and w by
 * impulse[] at a constant rate (gravity acts on top of it, as it does through a real impact). */
typedef struct planar_motion {
    double start[3];              /* y, z (m), roll (rad) at t = 0 */
    double velocity[3];           /* v_y, v_z (m/s), w (rad/s) at t = 0 */
    double impulse[3];            /* the impact's change of v_y, v_z, w, gravity apart */
    double impact_start, impact_duration;
} planar_motion;

static const planar_motion k_motion = {
    .start = {0.0, 1.0, 0.0},
    .velocity = {8.0, 1.0, -3.0},
    .impulse = {-2.0, 6.0, -2.0},
    .impact_start = 0.5,          /* frame 15 */
    .impact_duration = 0.1,       /* 3 frames */
};

/* How much of the impact has happened by t (0 to 1), and its integral over time. */
static double impact_share(const planar_motion *m, double t)
{
    return fmin(fmax((t - m->impact_start) / m->impact_duration, 0.0), 1.0);
}

static double impact_share_integral(const planar_motion *m, double t)
{
    double s = t - m->impact_start, d = m->impact_duration;
    if (s <= 0.0) return 0.0;
    if (s <= d) return s * s / (2.0 * d);
    return d / 2.0 + (s - d);
}

static double known_velocity(const planar_motion *m, int q, double t)
{
    return m->velocity[q] - (q == 1 ? G * t : 0.0) + m->impulse[q] * impact_share(m, t);
}

static double known_position(const planar_motion *m, int q, double t)
{
    return m->start[q] + m->velocity[q] * t - (q == 1 ? 0.5 * G * t * t : 0.0) +
           m->impulse[q] * impact_share_integral(m, t);
}

/* The energy E = m/2 (v_y^2 + v_z^2 + k^2 w^2) of the known motion at t. */
static double known_energy(const planar_motion *m, double mass, double k, double t)
{
    double vy = known_velocity(m, 0, t), vz = known_velocity(m, 1, t);
    double w = known_velocity(m, 2, t);
    return 0.5 * mass * (vy * vy + vz * vz + k * k * w * w);
}

/* How a file is written. */
typedef struct video_format {
    const char *title;            /* the line above the header, or NULL */
    const char *header;           /* the column names, separated */
    const char *units;            /* the units row, or NULL */
    char delimiter;
    bool decimal_comma;
} video_format;

/* "0.0333" with a decimal comma where the format has one. */
static void put_number(char *buffer, size_t size, double value, int decimals,
                       const video_format *f)
{
    snprintf(buffer, size, "%.*f", decimals, value);
    char *point = strchr(buffer, '.');
    if (point && f->decimal_comma) *point = ',';
}

/* Frames at 30 fps with their times rounded to 1 ms, positions to 0.1 mm, roll to 0.001 deg:
 * what Tracker writes. */
static const char *write_video_csv(temp_dir *dir, const char *name, const video_format *f)
{
    static char text[8192];
    size_t used = 0;
    if (f->title) used += (size_t)snprintf(text + used, sizeof text - used, "%s\n", f->title);
    used += (size_t)snprintf(text + used, sizeof text - used, "%s\n", f->header);
    if (f->units) used += (size_t)snprintf(text + used, sizeof text - used, "%s\n", f->units);
    for (int frame = 0; frame < FRAMES; frame++) {
        double t = frame / FPS;
        double value[4] = {t, known_position(&k_motion, 0, t), known_position(&k_motion, 1, t),
                           known_position(&k_motion, 2, t) / DEGREE};
        static const int decimals[4] = {3, 4, 4, 3};
        for (int c = 0; c < 4; c++) {
            char cell[32];
            put_number(cell, sizeof cell, value[c], decimals[c], f);
            used += (size_t)snprintf(text + used, sizeof text - used, "%s%c", cell,
                                     c < 3 ? f->delimiter : '\n');
        }
    }
    assert_true(used < sizeof text);
    return write_temp_file(dir, name, text);
}

static const video_format k_tracker = {"mass A", "t,y,z,roll", "s,m,m,deg", ',', false};
static const video_format k_semicolons = {"mass A", "time;y;z;roll", "s;m;m;deg", ';', true};
static const video_format k_tabs = {NULL, "t\ty\tz\troll", "[s]\t[mm]\t[mm]\t[deg]", '\t', false};

/* ---- what analyze must find ---------------------------------------------------------------- */

static double number(const cJSON *o, const char *key)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsNumber(item)) fail_msg("no number '%s'", key);
    return item->valuedouble;
}

/* |measured - known| within 3 of the uncertainty analyze gives, and that uncertainty the
 * formula's (help analyze: dv = sqrt(2) DX / 2dt; a change sqrt(2) times that). */
static void expect_measured(const cJSON *impact, const char *key, double known, double unc)
{
    char unc_key[32];
    snprintf(unc_key, sizeof unc_key, "%s_unc", key);
    double value = number(impact, key), given = number(impact, unc_key);
    assert_close(given, unc, 1e-9 + 1e-6 * unc);
    if (!(fabs(value - known) <= 3.0 * unc))
        fail_msg("%s = %.6g, known %.6g: more than 3 x %.3g apart", key, value, known, unc);
}

static const double k_position_uncertainty = 0.001;     /* 1 mm */
static const double k_angle_uncertainty = 0.1 * DEGREE;
static const double k_mass = 4494.0 * POUND, k_roll_gyration = 2.12 * FOOT;

static void expect_known_impact(const cJSON *json)
{
    const cJSON *sampling = cJSON_GetObjectItemCaseSensitive(json, "sampling");
    assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(sampling, "planar")));
    assert_int_equal((int)number(sampling, "uneven_intervals"), 0);
    assert_int_equal((int)number(sampling, "samples"), FRAMES);
    assert_close(number(sampling, "period"), 1.0 / FPS, 1e-12);
    const cJSON *impacts = cJSON_GetObjectItemCaseSensitive(json, "impacts");
    assert_int_equal(cJSON_GetArraySize(impacts), 1);
    const cJSON *m = cJSON_GetArrayItem(impacts, 0);
    double pre = number(m, "pre_time"), post = number(m, "post_time"), h = 1.0 / FPS;
    /* The window holds the impact, and the pre- and post-impact stencils lie outside it. */
    assert_true(pre + h <= k_motion.impact_start + 1e-9);
    assert_true(post - h >= k_motion.impact_start + k_motion.impact_duration - 1e-9);
    double dv = sqrt(2.0) * k_position_uncertainty / (2.0 * h);
    double dw = sqrt(2.0) * k_angle_uncertainty / (2.0 * h);
    static const char *const before[3] = {"vy_i", "vz_i", "w_i"};
    static const char *const change[3] = {"dvy", "dvz", "dw"};
    for (int q = 0; q < 3; q++) {
        double unc = q < 2 ? dv : dw;
        double v_pre = known_velocity(&k_motion, q, pre), v_post = known_velocity(&k_motion, q, post);
        expect_measured(m, before[q], v_pre, unc);
        expect_measured(m, change[q], v_post - v_pre, sqrt(2.0) * unc);
    }
    /* dVz holds gravity over the span: the impulse less g (post - pre). */
    assert_close(number(m, "dvz"), k_motion.impulse[1] - G * (post - pre), 3.0 * sqrt(2.0) * dv);
    double e_pre = known_energy(&k_motion, k_mass, k_roll_gyration, pre);
    double e_post = known_energy(&k_motion, k_mass, k_roll_gyration, post);
    double de = number(m, "de"), de_unc = number(m, "de_unc");
    assert_true(de_unc > 0.0);
    if (!(fabs(de - (e_pre - e_post)) <= 3.0 * de_unc))
        fail_msg("dE %.6g J, known %.6g J, uncertainty %.3g J", de, e_pre - e_post, de_unc);
}

static cJSON *analyze_json(const char *path, const char *const *more)
{
    const char *args[CLI_RUN_MAX_ARGS] = {"analyze", path, "--position-uncertainty", "1mm",
                                          "--angle-uncertainty", "0.1deg", "--weight", "4494lb",
                                          "--k", "2.12ft", "--json"};
    int n = 11;
    for (; more && *more; more++) args[n++] = *more;
    args[n] = NULL;
    cli_run run = run_cli(args);
    if (run.status != RS_EXIT_OK) fail_msg("%s: status %d: %s", path, run.status, run.err);
    cJSON *json = cJSON_Parse(run.out);
    assert_non_null(json);
    free_run(&run);
    return json;
}

/* ---- the tests ----------------------------------------------------------------------------- */

/* Rounded times, read as they are, are uneven: no impact found, and analyze says why. */
static void test_rounded_times_without_fps_are_uneven(void **state)
{
    const char *path = write_video_csv(*state, "tracker.csv", &k_tracker);
    cli_run run = run_cli((const char *const[]){"analyze", path, NULL});
    if (run.status != RS_EXIT_OK) fail_msg("status %d: %s", run.status, run.err);
    assert_contains(run.out, "line 1 (a title) left out; the header is line 2");
    assert_contains(run.out, "units from the row under the header (line 3)");
    assert_contains(run.out, "planar data (t, y, z, roll)");
    assert_contains(run.out, "uneven interval");
    assert_contains(run.out, "--fps N puts each sample on its frame");
    free_run(&run);
}

static void test_tracker_export_with_fps_finds_the_impact(void **state)
{
    const char *path = write_video_csv(*state, "tracker.csv", &k_tracker);
    cJSON *json = analyze_json(path, (const char *const[]){"--fps", "30", NULL});
    expect_known_impact(json);
    const cJSON *sampling = cJSON_GetObjectItemCaseSensitive(json, "sampling");
    assert_close(number(sampling, "fps"), 30.0, 0.0);
    assert_true(number(sampling, "frame_shift") <= 0.0005 + 1e-12);
    cJSON_Delete(json);

    cli_run run = run_cli((const char *const[]){"analyze", path, "--fps", "30", "--k", "2.12ft",
                                                "--weight", "4494lb", "--units", "us", NULL});
    if (run.status != RS_EXIT_OK) fail_msg("status %d: %s", run.status, run.err);
    assert_contains(run.out, "times put on the frames of 30 fps (--fps)");
    assert_contains(run.out, "37 samples every 33.33 ms");
    assert_contains(run.out, "even sampling");
    assert_contains(run.out, "impacts: 1 where F_vertical/W > 1.5");
    free_run(&run);
}

static void test_semicolons_and_decimal_commas(void **state)
{
    const char *path = write_video_csv(*state, "semicolons.csv", &k_semicolons);
    cJSON *json = analyze_json(path, (const char *const[]){"--fps", "30", NULL});
    expect_known_impact(json);
    cJSON_Delete(json);
    cli_run run = run_cli((const char *const[]){"analyze", path, "--fps", "30", NULL});
    assert_int_equal(run.status, RS_EXIT_OK);
    assert_contains(run.out, "cells separated by semicolons, decimal commas");
    free_run(&run);
}

static void test_tabs_and_bracketed_units(void **state)
{
    /* The units row says [mm] over positions written in m: read as mm, the velocities come
     * out 1000 times smaller, which shows the row is obeyed. */
    const char *path = write_video_csv(*state, "tabs.csv", &k_tabs);
    cli_run run = run_cli((const char *const[]){"analyze", path, "--fps", "30", "--impact",
                                                "0.5:0.6 s", "--json", NULL});
    if (run.status != RS_EXIT_OK) fail_msg("status %d: %s", run.status, run.err);
    cJSON *json = cJSON_Parse(run.out);
    assert_non_null(json);
    const cJSON *m = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(json, "impacts"), 0);
    assert_close(number(m, "vy_i"), 8.0e-3, 1e-6);
    cJSON_Delete(json);
    free_run(&run);
}

/* Planar columns named by --columns (t,y,z,roll), their units by --input-units. */
static void test_planar_columns_by_option(void **state)
{
    static const video_format named = {NULL, "frame_time,ground,height,angle", NULL, ',', false};
    const char *path = write_video_csv(*state, "named.csv", &named);
    cJSON *json = analyze_json(path, (const char *const[]){"--fps", "30", "--columns",
                                                           "frame_time,ground,height,angle",
                                                           "--input-units", "s,m,deg", NULL});
    expect_known_impact(json);
    cJSON_Delete(json);
}

static void expect_error(const char *const *args, int status, const char *needle)
{
    cli_run run = run_cli(args);
    if (run.status != status) fail_msg("status %d, expected %d: %s", run.status, status, run.err);
    assert_contains(run.err, needle);
    free_run(&run);
}

static void test_bad_video_input_is_named(void **state)
{
    temp_dir *dir = *state;
    const char *path = write_video_csv(dir, "tracker.csv", &k_tracker);
    expect_error((const char *const[]){"analyze", path, "--fps", "0", NULL}, RS_EXIT_USAGE,
                 "--fps 0: the video's frame rate must be > 0");
    /* 25 fps on 30 fps times: 0.067 s is 1.68 frames. */
    expect_error((const char *const[]){"analyze", path, "--fps", "25", NULL}, RS_EXIT_FAILURE,
                 "tracker.csv: --fps: line 6: time 0.067 s is 1.68 frames from the first");
    const char *wrong_unit = write_temp_file(dir, "wrong-unit.csv",
                                             "t,y,z,roll\ns,m,deg,deg\n0,0,1,0\n0.1,0,1,0\n");
    expect_error((const char *const[]){"analyze", wrong_unit, NULL}, RS_EXIT_FAILURE,
                 "wrong-unit.csv: line 2: column 'z': unit 'deg' is not a length unit");
    expect_error((const char *const[]){"analyze", path, "--input-units", "s,m,ft", NULL},
                 RS_EXIT_USAGE, "'ft' is not an angle unit");
    const char *no_roll = write_temp_file(dir, "no-roll.csv", "t,y,z\ns,m,m\n0,0,1\n0.1,0,1\n");
    expect_error((const char *const[]){"analyze", no_roll, NULL}, RS_EXIT_FAILURE,
                 "no-roll.csv: line 1: no column 'x_UNIT'");
}

/* The file of `rollsim help analyze`'s example, Tracker's export of the J2114 run at 30 fps
 * (a title line, t,y,z,roll over s,m,m,deg, times rounded to the millisecond): with --fps it
 * shows the run's impacts, as many as the run had; without, 30 uneven intervals and none. */
static void test_shipped_tracker_example(void **state)
{
    (void)state;
    const char *path = ROLLSIM_TEST_DATA "/tracker-j2114-30fps.csv";
    cli_run run = run_cli((const char *const[]){"run", ROLLSIM_CONFIGS
                                                "/scenarios/j2114-ford-suv.yaml", "--json", NULL});
    assert_int_equal(run.status, RS_EXIT_OK);
    cJSON *summary = cJSON_Parse(run.out);
    assert_non_null(summary);
    char impacts[64];
    snprintf(impacts, sizeof impacts, "impacts: %d where F_vertical/W > 1.5",
             cJSON_GetObjectItem(summary, "impact_count")->valueint);
    cJSON_Delete(summary);
    free_run(&run);
    run = run_cli((const char *const[]){"analyze", path, "--fps", "30", "--step", "67ms",
                                        "--weight", "4494lb", "--k", "2.12ft", NULL});
    assert_int_equal(run.status, RS_EXIT_OK);
    assert_contains(run.out, "line 1 (a title) left out");
    assert_contains(run.out, "units from the row under the header (line 3)");
    assert_contains(run.out, "planar data (t, y, z, roll)");
    assert_contains(run.out, "even sampling: no gaps, no uneven intervals");
    assert_contains(run.out, impacts);
    free_run(&run);
    run = run_cli((const char *const[]){"analyze", path, "--step", "67ms", NULL});
    assert_int_equal(run.status, RS_EXIT_OK);
    assert_contains(run.out, "30 uneven intervals");
    assert_contains(run.out, "impacts: 0 where");
    free_run(&run);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_rounded_times_without_fps_are_uneven, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_tracker_export_with_fps_finds_the_impact,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_semicolons_and_decimal_commas, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_tabs_and_bracketed_units, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_planar_columns_by_option, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_bad_video_input_is_named, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test(test_shipped_tracker_example),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
