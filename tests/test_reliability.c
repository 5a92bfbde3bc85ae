/* The negative suite of issue 11 (docs/reliability.md, "Input domains, limits and fuzzing"):
 * inputs that used to abort now give a clear error and a non-zero exit (run as a child, so an
 * abort would show as a signal, not kill the suite), impossible vehicles are refused, the step
 * budget ends a run as step_limit, non-regular and oversized inputs are refused before reading,
 * a YAML of 100,000 keys loads, and the impact commands never print inf or nan. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sim/analysis.h"
#include "sim/base/config.h"
#include "sim/base/domain.h"
#include "sim/rollover.h"
#include "sim/scenario.h"
#include "tests/cli_run.h"
#include "tests/read_file.h"
#include "tests/scenario_helpers.h"
#include "tests/temp_dir.h"
#include "tests/test_helpers.h"

#define CURB_SCENARIO ROLLSIM_CONFIGS "/scenarios/curb-trip-sedan.yaml"

/* ---- the binary as a child ------------------------------------------------------------------ */

typedef struct child_result {
    int exit_code;     /* -1 when it did not exit normally */
    int signal;        /* the signal that ended it, or 0 */
    char *err;         /* its standard error */
} child_result;

/* Runs ROLLSIM_BINARY with args (NULL-terminated), standard output discarded. */
static child_result run_child(temp_dir *dir, const char *const *args)
{
    char err_path[128];
    snprintf(err_path, sizeof err_path, "%s/child-stderr", dir->path);
    char *argv[CLI_RUN_MAX_ARGS];
    int argc = 0;
    argv[argc++] = (char *)ROLLSIM_BINARY;
    for (const char *const *a = args; *a && argc < CLI_RUN_MAX_ARGS - 1; a++)
        argv[argc++] = (char *)*a;
    argv[argc] = NULL;
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int err_fd = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        int null_fd = open("/dev/null", O_WRONLY);
        if (err_fd < 0 || null_fd < 0) _exit(126);
        dup2(null_fd, STDOUT_FILENO);
        dup2(err_fd, STDERR_FILENO);
        execv(ROLLSIM_BINARY, argv);
        _exit(127);
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    child_result r = {.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                      .signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0};
    size_t size = 0;
    r.err = (char *)read_file(err_path, &size);
    unlink(err_path);
    return r;
}

/* The child exited by itself with a non-zero status and an error containing `needle`. */
static void assert_clear_error(temp_dir *dir, const char *const *args, const char *needle)
{
    child_result r = run_child(dir, args);
    if (r.signal != 0) fail_msg("ended by signal %d; stderr: %s", r.signal, r.err ? r.err : "");
    assert_true(r.exit_code > 0);
    assert_contains(r.err, needle);
    free(r.err);
}

/* ---- the aborts of issue 11 ------------------------------------------------------------------ */

static void test_huge_launch_speed_is_refused(void **state)
{
    assert_clear_error(*state, (const char *const[]){"run", DEFAULT_SCENARIO, "--set",
                                                     "launch.speed=1e300mph", NULL},
                       "launch.speed: 1e300mph is out of range");
}

static void test_tiny_vehicle_weight_is_refused(void **state)
{
    assert_clear_error(*state, (const char *const[]){"run", DEFAULT_SCENARIO, "--set",
                                                     "vehicle.weight=1e-30lb", NULL},
                       "vehicle.weight: 1e-30lb is out of range");
}

static void test_huge_body_rates_are_refused(void **state)
{
    assert_clear_error(*state, (const char *const[]){"run", CURB_SCENARIO, "--set",
                                                     "initial.body_rates=[1e300 rad/s, 0, 0]",
                                                     NULL},
                       "initial.body_rates");
}

static void test_huge_initial_velocity_is_refused(void **state)
{
    assert_clear_error(*state, (const char *const[]){"run", CURB_SCENARIO, "--set",
                                                     "initial.velocity=[0, 1e300 mph, 0]", NULL},
                       "initial.velocity");
}

static void test_montecarlo_samples_outside_the_domain_fail_as_runs(void **state)
{
    assert_clear_error(*state, (const char *const[]){"montecarlo", DEFAULT_SCENARIO,
                                                     "--samples", "3", "--seed", "1", "--quiet",
                                                     "--vary",
                                                     "launch.speed=normal(1e300mph,1e300mph)",
                                                     NULL},
                       "samples failed");
}

/* A batch whose every sample failed prints no table of nan. */
static void test_montecarlo_of_failed_samples_prints_no_nan(void **state)
{
    (void)state;
    cli_run r = run_cli((const char *const[]){"montecarlo", DEFAULT_SCENARIO, "--samples", "2",
                                              "--seed", "1", "--quiet", "--vary",
                                              "launch.speed=normal(1e300mph,1e300mph)", NULL});
    assert_int_equal(r.status, 1);
    assert_contains(r.out, "0 ran, 2 failed");
    assert_null(strstr(r.out, "nan"));
    free_run(&r);
}

static void test_sweep_values_outside_the_domain_fail_as_runs(void **state)
{
    assert_clear_error(*state, (const char *const[]){"sweep", DEFAULT_SCENARIO, "--quiet",
                                                     "--vary",
                                                     "launch.speed=1e300mph:1e301mph:2", NULL},
                       "runs failed");
}

static void test_batches_beyond_their_memory_are_refused_before_running(void **state)
{
    (void)state;
    cli_run mc = run_cli((const char *const[]){"montecarlo", DEFAULT_SCENARIO, "--samples",
                                               "10000000", "--vary",
                                               "launch.speed=normal(31mph,1mph)", NULL});
    assert_int_equal(mc.status, 2);
    assert_contains(mc.err, "RS_MAX_BATCH_RESULT_BYTES");
    free_run(&mc);
    cli_run sweep = run_cli((const char *const[]){"sweep", DEFAULT_SCENARIO, "--vary",
                                                  "launch.speed=20mph:40mph:10000", "--vary",
                                                  "launch.trip_friction=0.5:1:100", NULL});
    assert_int_equal(sweep.status, 2);
    assert_contains(sweep.err, "RS_MAX_BATCH_RESULT_BYTES");
    free_run(&sweep);
}

/* ---- a --vary no run could take: refused once, before any run ------------------------------ */

/* The child (its arguments, then --out DIR/NAME when name is not NULL) exits 2 with an error
 * naming `argument` and containing `expected`, and writes neither NAME nor NAME.partial. */
static void assert_usage_error_before_any_run(temp_dir *dir, const char *const *args,
                                              const char *name, const char *argument,
                                              const char *expected)
{
    const char *argv[CLI_RUN_MAX_ARGS];
    int argc = 0;
    for (const char *const *a = args; *a && argc < CLI_RUN_MAX_ARGS - 3; a++) argv[argc++] = *a;
    char out[160], partial[180];
    snprintf(out, sizeof out, "%s/%s", dir->path, name ? name : "none");
    snprintf(partial, sizeof partial, "%s.partial", out);
    if (name) {
        argv[argc++] = "--out";
        argv[argc++] = out;
    }
    argv[argc] = NULL;
    child_result r = run_child(dir, argv);
    if (r.signal != 0) fail_msg("ended by signal %d; stderr: %s", r.signal, r.err ? r.err : "");
    assert_int_equal(r.exit_code, 2);
    assert_contains(r.err, argument);
    assert_contains(r.err, expected);
    assert_null(strstr(r.err, "failed"));   /* no run was tried */
    free(r.err);
    assert_int_equal(access(out, F_OK), -1);
    assert_int_equal(access(partial, F_OK), -1);
}

#define SPEED_UNITS "expected a speed (m/s, km/h, kph, mph, ft/s)"

static void test_a_distribution_without_units_is_a_usage_error(void **state)
{
    assert_usage_error_before_any_run(
        *state, (const char *const[]){"montecarlo", DEFAULT_SCENARIO, "--samples", "3", "--quiet",
                                      "--vary", "launch.speed=normal(30,1)", NULL},
        "mc.csv", "--vary launch.speed=normal(30,1)", "has no unit, " SPEED_UNITS);
}

static void test_a_distribution_of_another_dimension_is_a_usage_error(void **state)
{
    assert_usage_error_before_any_run(
        *state, (const char *const[]){"montecarlo", DEFAULT_SCENARIO, "--samples", "3", "--quiet",
                                      "--vary", "launch.speed=normal(31kg,1kg)", NULL},
        "mc.csv", "--vary launch.speed=normal(31kg,1kg)", "is a mass, " SPEED_UNITS);
    /* a unit on a dimensionless key the vehicle file does not even write */
    assert_usage_error_before_any_run(
        *state, (const char *const[]){"montecarlo", DEFAULT_SCENARIO, "--samples", "3", "--quiet",
                                      "--vary", "vehicle.contact.roof.friction=uniform(0.1m,0.2m)",
                                      NULL},
        "mc.csv", "--vary vehicle.contact.roof.friction=", "expected bare numbers");
}

static void test_a_sweep_of_bare_values_is_a_usage_error(void **state)
{
    assert_usage_error_before_any_run(
        *state, (const char *const[]){"sweep", DEFAULT_SCENARIO, "--quiet", "--vary",
                                      "launch.speed=28:34:7", NULL},
        "sweep.csv", "--vary launch.speed=28:34:7", "'28' has no unit, " SPEED_UNITS);
    /* a bare zero first (a value of any unit) does not hide the bare values after it */
    assert_usage_error_before_any_run(
        *state, (const char *const[]){"sweep", DEFAULT_SCENARIO, "--quiet", "--vary",
                                      "launch.speed=0:34:3", NULL},
        "sweep.csv", "--vary launch.speed=0:34:3", "'17' has no unit, " SPEED_UNITS);
    assert_usage_error_before_any_run(
        *state, (const char *const[]){"sweep", DEFAULT_SCENARIO, "--quiet", "--vary",
                                      "launch.speed=30mph:32mph:3", "--vary",
                                      "vehicle.template.track=1.5,1.6", NULL},
        "sweep.csv", "--vary vehicle.template.track=1.5,1.6",
        "'1.5' has no unit, expected a length (m, cm, mm, km, in, ft)");
}

static void test_a_sweep_of_another_dimension_is_a_usage_error(void **state)
{
    assert_usage_error_before_any_run(
        *state, (const char *const[]){"sweep", DEFAULT_SCENARIO, "--quiet", "--vary",
                                      "launch.speed=30kg,31kg", NULL},
        "sweep.csv", "--vary launch.speed=30kg,31kg", "'30kg' is a mass, " SPEED_UNITS);
}

static void test_a_calibration_range_without_units_is_a_usage_error(void **state)
{
    const char *targets = ROLLSIM_CONFIGS "/targets/j2114-ford-suv-paper.yaml";
    assert_usage_error_before_any_run(
        *state, (const char *const[]){"calibrate", DEFAULT_SCENARIO, "--targets", targets,
                                      "--free", "launch.speed=28:34", NULL},
        NULL, "--free launch.speed=28:34", "'28' has no unit, " SPEED_UNITS);
    assert_usage_error_before_any_run(
        *state, (const char *const[]){"calibrate", DEFAULT_SCENARIO, "--targets", targets,
                                      "--free", "launch.speed=28kg:34kg", NULL},
        NULL, "--free launch.speed=28kg:34kg", "'28kg' is a mass, " SPEED_UNITS);
}

/* run --robustness: a wrong uncertainty: block is refused before the run itself, so its --out
 * directory is not even made. */
static void test_a_robustness_range_of_another_dimension_is_refused_before_the_run(void **state)
{
    temp_dir *dir = *state;
    static const char *const spreads[][2] = {
        {"launch.speed: 0.5", "+-'0.5' has no unit, " SPEED_UNITS},
        {"vehicle.weight: 50 kg", "'50 kg' is a mass, expected a force (N, kN, lbf, lb)"},
    };
    for (size_t i = 0; i < sizeof spreads / sizeof spreads[0]; i++) {
        char text[512], name[32], out[128];
        snprintf(text, sizeof text, "name: spread\ntype: dolly\nvehicle: %s\nlaunch: {speed: 31 "
                 "mph, platform_angle: 23 deg, flange_height: 9 in, deceleration: 20 g}\n"
                 "uncertainty:\n  %s\n", FORD_SUV, spreads[i][0]);
        snprintf(name, sizeof name, "spread%zu.yaml", i);
        snprintf(out, sizeof out, "%s/run%zu", dir->path, i);
        const char *scenario = write_temp_file(dir, name, text);
        child_result r = run_child(dir, (const char *const[]){"run", scenario, "--robustness",
                                                               "3", "--out", out, NULL});
        assert_int_equal(r.signal, 0);
        assert_int_equal(r.exit_code, 2);
        assert_contains(r.err, "uncertainty");
        assert_contains(r.err, spreads[i][1]);
        free(r.err);
        assert_int_equal(access(out, F_OK), -1);
    }
}

/* What the checks above rest on: the dimension the scenario reads a path in. */
static void test_the_scenario_says_the_dimension_of_a_path(void **state)
{
    (void)state;
    rs_scenario_source *source;
    char err[512];
    assert_int_equal(rs_scenario_source_load(DEFAULT_SCENARIO, NULL, 0, &source, err, sizeof err),
                     0);
    rs_dimension dim = RS_DIM_COUNT;
    assert_int_equal(rs_scenario_path_dimension(source, "launch.speed", &dim), 0);
    assert_int_equal(dim, RS_DIM_SPEED);
    assert_int_equal(rs_scenario_path_dimension(source, "vehicle.weight", &dim), 0);
    assert_int_equal(dim, RS_DIM_FORCE);
    /* absent from the files, read all the same (a kind's contact, a default setting) */
    assert_int_equal(rs_scenario_path_dimension(source, "vehicle.contact.roof.duration", &dim), 0);
    assert_int_equal(dim, RS_DIM_TIME);
    assert_int_equal(rs_scenario_path_dimension(source, "vehicle.contact.roof.friction", &dim), 0);
    assert_int_equal(dim, RS_DIM_NONE);
    assert_int_equal(rs_scenario_path_dimension(source, "settings.max_steps", &dim), 0);
    assert_int_equal(dim, RS_DIM_NONE);
    /* text, a misspelt path, a path a dolly does not read */
    assert_int_equal(rs_scenario_path_dimension(source, "ground.surface", &dim), -1);
    assert_int_equal(rs_scenario_path_dimension(source, "launch.sped", &dim), -1);
    assert_int_equal(rs_scenario_path_dimension(source, "initial.roll", &dim), -1);
    rs_scenario_source_free(source);
}

/* ---- impossible vehicles, grounds and settings ---------------------------------------------- */

/* rs_scenario_load of the default scenario with one --set fails naming `needle`. */
static void assert_refused(const char *scenario, const char *assignment, const char *needle)
{
    char err[512] = "";
    rs_scenario *sc = load_scenario(scenario, &assignment, 1, err, sizeof err);
    if (sc != NULL) {
        free(sc);
        fail_msg("--set %s was accepted", assignment);
    }
    assert_contains(err, needle);
}

static void test_impossible_vehicles_are_refused(void **state)
{
    (void)state;
    assert_refused(DEFAULT_SCENARIO, "vehicle.template.track=3m", "wider than overall_width");
    assert_refused(DEFAULT_SCENARIO, "vehicle.template.tire_radius=2m", "tire_radius");
    assert_refused(DEFAULT_SCENARIO, "vehicle.weight=0lb", "vehicle.weight");
    assert_refused(DEFAULT_SCENARIO, "vehicle.weight=1e9lb", "vehicle.weight");
    assert_refused(DEFAULT_SCENARIO, "vehicle.gyration.roll=100m", "vehicle.gyration.roll");
    assert_refused(DEFAULT_SCENARIO, "vehicle.template.wheelbase=1e300m", "wheelbase");
    assert_refused(DEFAULT_SCENARIO, "vehicle.cg_height=1e-30m", "cg_height");
    assert_refused(DEFAULT_SCENARIO, "vehicle.contact.roof.duration=1e300s", "duration");
}

/* A J2114 scenario of the vehicle file `yaml` (written as `name` in dir) is refused, its message
 * containing `expected`. */
static void assert_vehicle_refused(temp_dir *dir, const char *name, const char *yaml,
                                   const char *expected)
{
    const char *vehicle = write_temp_file(dir, name, yaml);
    char text[512];
    snprintf(text, sizeof text, "type: dolly\nvehicle: %s\nlaunch: {speed: 30 mph}\n", vehicle);
    char err[512] = "";
    rs_scenario *sc = scenario_from_text(text, NULL, 0, err, sizeof err);
    free(sc);
    assert_null(sc);
    assert_contains(err, expected);
}

static void test_inertia_against_the_triangle_inequality_is_refused(void **state)
{
    assert_vehicle_refused(*state, "thin.yaml",
        "name: thin\nmass: 1000 kg\ninertia: {ixx: 100, iyy: 100, izz: 1000}\n"
        "cg_height: 0.5 m\nparts:\n"
        "  - {name: body, kind: body, shape: box, center: [0, 0, 0], half_extents: [2 m, 1 m,"
        " 0.5 m]}\n", "triangle inequality");
}

static void test_a_cg_outside_every_part_is_refused(void **state)
{
    assert_vehicle_refused(*state, "floating.yaml",
        "name: floating\nmass: 1000 kg\ngyration: {roll: 0.6 m, pitch: 1.2 m, yaw: 1.2 m}\n"
        "cg_height: 0.5 m\nparts:\n"
        "  - {name: body, kind: body, shape: box, center: [0, 0, 3 m], half_extents: [2 m, 1 m,"
        " 0.4 m]}\n", "outside every part");
}

static void test_a_ground_beyond_its_extent_is_refused(void **state)
{
    (void)state;
    assert_refused(DEFAULT_SCENARIO,
                   "ground.pieces=[{type: box, center: [0, 0, -1 m], "
                   "half_extents: [1e6 m, 1e6 m, 1 m]}]",
                   "RS_MAX_GROUND_EXTENT");
    assert_refused(DEFAULT_SCENARIO,
                   "ground.pieces=[{type: plane, normal: [0, 0, 1], offset: -1e7 m}]",
                   "RS_MAX_GROUND_EXTENT");
}

static void test_settings_outside_their_domain_are_refused(void **state)
{
    (void)state;
    assert_refused(DEFAULT_SCENARIO, "settings.trajectory_rate=1e6", "trajectory_rate");
    assert_refused(DEFAULT_SCENARIO, "settings.rest_speed=1e-300 m/s", "rest_speed");
    assert_refused(DEFAULT_SCENARIO, "settings.rest_rate=0.0 rad/s", "rest_rate");
    assert_refused(DEFAULT_SCENARIO, "settings.max_time=1e9 s", "max_time");
    assert_refused(DEFAULT_SCENARIO, "settings.max_steps=0", "max_steps");
    assert_refused(DEFAULT_SCENARIO, "settings.contact_stiffness=1e300", "contact_stiffness");
    assert_refused(DEFAULT_SCENARIO, "launch.deceleration=1e300 g", "deceleration");
}

/* ---- the step budget ------------------------------------------------------------------------ */

static void test_the_step_budget_ends_a_run_as_step_limit(void **state)
{
    (void)state;
    char err[512] = "";
    rs_scenario *sc = load_scenario(DEFAULT_SCENARIO, NULL, 0, err, sizeof err);
    assert_non_null(sc);
    assert_int_equal(sc->settings.max_steps, RS_DEFAULT_MAX_STEPS);
    free(sc);

    const char *budget = "settings.max_steps=100";
    sc = load_scenario(DEFAULT_SCENARIO, &budget, 1, err, sizeof err);
    assert_non_null(sc);
    rs_run run = {0};
    assert_int_equal(rs_simulate(sc, &run), 0);
    assert_int_equal(run.outcome.end, RS_END_STEP_LIMIT);
    assert_string_equal(rs_run_end_name(run.outcome.end), "step_limit");
    assert_int_equal(run.outcome.steps, 100);
    rs_run_free(&run);
    free(sc);

    cli_run cli = run_cli((const char *const[]){"run", DEFAULT_SCENARIO, "--set", budget, NULL});
    assert_int_equal(cli.status, 0);
    assert_contains(cli.out, "outcome (step_limit)");
    assert_contains(cli.out, "NOT AT REST");
    free_run(&cli);
}

/* A scenario built in code skips the readers; the run's own check still keeps the state out of
 * ODE: the release state is checked before ODE sees it, and every state after a step. */
static void test_a_state_outside_its_domain_ends_the_run_with_an_error(void **state)
{
    (void)state;
    char err[512] = "";
    rs_scenario *sc = load_scenario(CURB_SCENARIO, NULL, 0, err, sizeof err);
    assert_non_null(sc);
    sc->initial.velocity[1] = 2.0 * RS_MAX_STATE_SPEED;
    rs_run run = {0};
    assert_int_equal(rs_simulate(sc, &run), -1);
    assert_contains(run.error, "the state left its domain at t = 0 s");
    assert_contains(run.error, "velocity [0, 2000, 0] m/s");
    assert_contains(run.error, "suspect settings.flight_step");
    rs_run_free(&run);
    free(sc);
}

/* ---- input files ------------------------------------------------------------------------------ */

static void test_a_fifo_config_is_refused_without_blocking(void **state)
{
    temp_dir *dir = *state;
    char fifo[128];
    snprintf(fifo, sizeof fifo, "%s/scenario.yaml", dir->path);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    char err[512] = "";
    rs_scenario sc;
    assert_int_equal(rs_scenario_load(fifo, NULL, 0, &sc, err, sizeof err), -1);
    assert_contains(err, "is a FIFO; expected a regular file");
    cli_run cli = run_cli((const char *const[]){"analyze", fifo, NULL});
    assert_int_not_equal(cli.status, 0);
    assert_contains(cli.err, "is a FIFO");
    free_run(&cli);
    unlink(fifo);
}

static void test_a_device_is_refused(void **state)
{
    (void)state;
    char err[512] = "";
    rs_scenario sc;
    assert_int_equal(rs_scenario_load("/dev/zero", NULL, 0, &sc, err, sizeof err), -1);
    assert_contains(err, "character device");
    cli_run cli = run_cli((const char *const[]){"analyze", "/dev/zero", NULL});
    assert_int_not_equal(cli.status, 0);
    assert_contains(cli.err, "/dev/zero: is a character device");
    free_run(&cli);
}

static void test_an_oversized_config_is_refused_before_reading(void **state)
{
    temp_dir *dir = *state;
    const char *path = write_temp_file(dir, "big.yaml", "name: big\n");
    assert_int_equal(truncate(path, (off_t)RS_MAX_CONFIG_BYTES + 1), 0);
    char err[512] = "";
    rs_scenario sc;
    assert_int_equal(rs_scenario_load(path, NULL, 0, &sc, err, sizeof err), -1);
    assert_contains(err, "RS_MAX_CONFIG_BYTES");
}

static void test_an_oversized_csv_is_refused_before_reading(void **state)
{
    temp_dir *dir = *state;
    const char *path = write_temp_file(dir, "big.csv", "t_s,x_m\n");
    assert_int_equal(truncate(path, (off_t)RS_MAX_CSV_BYTES + 1), 0);
    cli_run cli = run_cli((const char *const[]){"analyze", path, NULL});
    assert_int_not_equal(cli.status, 0);
    assert_contains(cli.err, "RS_MAX_CSV_BYTES");
    free_run(&cli);
}

static void test_a_yaml_of_100000_keys_loads(void **state)
{
    (void)state;
    enum { KEYS = 100000 };
    size_t size = (size_t)KEYS * 16 + 64, used = 0;
    char *text = malloc(size);
    assert_non_null(text);
    for (int i = 0; i < KEYS; i++)
        used += (size_t)snprintf(text + used, size - used, "key%d: %d\n", i, i);
    rs_config *config = NULL;
    char err[512] = "";
    assert_int_equal(rs_config_parse("many.yaml", text, &config, err, sizeof err), 0);
    assert_int_equal(rs_config_length(rs_config_root(config)), KEYS);
    rs_config_reader reader = {.config = config};
    assert_int_equal(rs_config_integer(&reader, NULL, "key99999", -1, true, 0, KEYS), 99999);
    assert_int_equal(rs_config_check_unused(&reader), -1);
    assert_contains(reader.error, "many.yaml:1: unknown key 'key0'");
    rs_config_free(config);
    /* The same keys with one repeated at the end: the duplicate is still found. */
    snprintf(text + used, size - used, "key12345: 0\n");
    assert_int_equal(rs_config_parse("many.yaml", text, &config, err, sizeof err), -1);
    assert_contains(err, "duplicate key 'key12345' (first on line 12346)");
    free(text);
}

/* The fuzzer's finding (tests/fuzz csv): a roll of 77,777,726,666 deg overflowed the count of
 * unwrapped turns (undefined behaviour). Now the row is refused by its domain, and the
 * unwrapping counts turns of any size without overflow. */
static void test_a_trajectory_angle_outside_its_domain_is_refused(void **state)
{
    temp_dir *dir = *state;
    const char *path = write_temp_file(dir, "huge-roll.csv",
        "t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n0,0,0,0.7,077777726666,0,0\n"
        "0.04,1,0,0.7,1.5,0,0\n0.08,2,0,0.7,3,0,0\n");
    cli_run r = run_cli((const char *const[]){"analyze", path, "--step", "40ms", NULL});
    assert_int_equal(r.status, 1);
    assert_contains(r.err, "line 2: column 'roll_deg': 077777726666 is out of range");
    free_run(&r);
    rs_pose_sample samples[3] = {{.roll = 0.0}, {.roll = 1e300}, {.roll = -1e300}};
    int first = -1;
    assert_int_equal(rs_unwrap_roll(samples, 3, &first), INT_MAX);
    assert_int_equal(first, 1);
}

/* ---- no inf or nan from impact and fit-impact ------------------------------------------------ */

static bool prints_non_finite(const char *text)
{
    return text != NULL && (strstr(text, "inf") != NULL || strstr(text, "nan") != NULL ||
                            strstr(text, "NaN") != NULL);
}

#define IMPACT_ARGS "--weight", "4494lb", "--vz", "-3.4mph", "--omega", "-62deg/s", \
                    "--phi", "100deg", "--r", "37.6in", "--e", "0.5", "--mu", "-0.4"

static void test_impact_never_prints_inf_or_nan(void **state)
{
    (void)state;
    const char *const cases[][7] = {
        {"--k", "1e300ft", "--vy", "29.5mph", "--dt", "0.225s", "--k"},
        {"--k", "2.12ft", "--vy", "1e300mph", "--dt", "0.225s", "--vy"},
        {"--k", "2.12ft", "--vy", "29.5mph", "--dt", "1e300s", "--dt"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cli_run r = run_cli((const char *const[]){"impact", IMPACT_ARGS, cases[i][0],
                                                  cases[i][1], cases[i][2], cases[i][3],
                                                  cases[i][4], cases[i][5], NULL});
        assert_int_equal(r.status, 1);
        assert_false(prints_non_finite(r.out));
        assert_contains(r.err, cases[i][6]);
        assert_contains(r.err, "out of range");
        free_run(&r);
    }
    cli_run ok = run_cli((const char *const[]){"impact", IMPACT_ARGS, "--k", "2.12ft", "--vy",
                                               "29.5mph", "--dt", "0.225s", NULL});
    assert_int_equal(ok.status, 0);
    assert_false(prints_non_finite(ok.out));
    free_run(&ok);
    /* No finite impulse ratio stops this slip: the critical ratio is infinite, printed none. */
    cli_run slip = run_cli((const char *const[]){
        "impact", "--weight", "4494lb", "--k", "0.2ft", "--vy", "29.5mph", "--vz", "-3.4mph",
        "--omega", "-62deg/s", "--phi", "10deg", "--r", "37.6in", "--e", "0.5", "--mu", "5",
        "--dt", "0.225s", NULL});
    assert_int_equal(slip.status, 0);
    assert_false(prints_non_finite(slip.out));
    assert_contains(slip.out, "none");
    free_run(&slip);
}

/* fit-impact of the paper's first impact with one option's value replaced (or added). */
static cli_run fit_with(const char *option, const char *value)
{
    const char *args[CLI_RUN_MAX_ARGS] = {
        "fit-impact", "--weight", "4494lb", "--k", "2.12ft", "--vy", "29.5mph", "--vz",
        "-3.4mph", "--omega", "-62deg/s", "--dt", "0.225s", "--e-range", "0:1", "--mu-range",
        "-1:1", "--phi-range", "88:109deg", "--r-range", "36.3:37.9in", "--dvy", "-2mph",
        "--unc-dvy", "0.5mph", "--dvz", "5mph", "--unc-dvz", "0.5mph", NULL};
    int count = 0;
    while (args[count] != NULL) count++;
    bool replaced = false;
    for (int i = 1; i + 1 < count; i += 2)
        if (strcmp(args[i], option) == 0) {
            args[i + 1] = value;
            replaced = true;
        }
    if (!replaced) {
        args[count++] = option;
        args[count++] = value;
        args[count] = NULL;
    }
    return run_cli(args);
}

static void test_fit_impact_never_prints_inf_or_nan(void **state)
{
    (void)state;
    const char *const cases[][3] = {
        {"--k", "1e300ft", "--k"}, {"--dt", "1e300s", "--dt"}, {"--vy", "1e300mph", "--vy"},
        {"--dvz", "1e300mph", "--dvz"}, {"--starts", "1000000000", "RS_MAX_FIT_STARTS"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cli_run r = fit_with(cases[i][0], cases[i][1]);
        assert_int_not_equal(r.status, 0);
        assert_false(prints_non_finite(r.out));
        assert_contains(r.err, cases[i][2]);
        free_run(&r);
    }
    cli_run ok = fit_with("--starts", "4");
    assert_int_equal(ok.status, 0);
    assert_false(prints_non_finite(ok.out));
    free_run(&ok);
}

/* ---- plot under the sanitizers ------------------------------------------------------------- */

/* In the sanitizer build LeakSanitizer used to fail every plot on fontconfig's caches; with
 * tools/lsan.supp (set by tools/check and ctest) the program itself exits 0. */
static void test_plot_of_a_run_exits_zero(void **state)
{
    temp_dir *dir = *state;
    char out[160], command[400];
    snprintf(out, sizeof out, "%s/run", dir->path);
    child_result run = run_child(dir, (const char *const[]){"run", DEFAULT_SCENARIO, "--out", out,
                                                            NULL});
    assert_int_equal(run.exit_code, 0);
    free(run.err);
    child_result plot = run_child(dir, (const char *const[]){"plot", out, NULL});
    if (plot.exit_code != 0) fail_msg("plot exit %d: %s", plot.exit_code, plot.err);
    free(plot.err);
    snprintf(command, sizeof command, "rm -rf '%s'", out);
    assert_int_equal(system(command), 0);
}

int main(void)
{
    rs_sim_init();
    rs_sim_thread_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_huge_launch_speed_is_refused, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_tiny_vehicle_weight_is_refused, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_huge_body_rates_are_refused, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_huge_initial_velocity_is_refused, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_montecarlo_samples_outside_the_domain_fail_as_runs,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test(test_montecarlo_of_failed_samples_prints_no_nan),
        cmocka_unit_test_setup_teardown(test_sweep_values_outside_the_domain_fail_as_runs,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test(test_batches_beyond_their_memory_are_refused_before_running),
        cmocka_unit_test_setup_teardown(test_a_distribution_without_units_is_a_usage_error,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test_setup_teardown(
            test_a_distribution_of_another_dimension_is_a_usage_error, make_temp_dir,
            remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_a_sweep_of_bare_values_is_a_usage_error,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_a_sweep_of_another_dimension_is_a_usage_error,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_a_calibration_range_without_units_is_a_usage_error,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test_setup_teardown(
            test_a_robustness_range_of_another_dimension_is_refused_before_the_run,
            make_temp_dir, remove_temp_dir),
        cmocka_unit_test(test_the_scenario_says_the_dimension_of_a_path),
        cmocka_unit_test(test_impossible_vehicles_are_refused),
        cmocka_unit_test_setup_teardown(test_inertia_against_the_triangle_inequality_is_refused,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_a_cg_outside_every_part_is_refused, make_temp_dir,
                                        remove_temp_dir),
        cmocka_unit_test(test_a_ground_beyond_its_extent_is_refused),
        cmocka_unit_test(test_settings_outside_their_domain_are_refused),
        cmocka_unit_test(test_the_step_budget_ends_a_run_as_step_limit),
        cmocka_unit_test(test_a_state_outside_its_domain_ends_the_run_with_an_error),
        cmocka_unit_test_setup_teardown(test_a_fifo_config_is_refused_without_blocking,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test(test_a_device_is_refused),
        cmocka_unit_test_setup_teardown(test_an_oversized_config_is_refused_before_reading,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test_setup_teardown(test_an_oversized_csv_is_refused_before_reading,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test(test_a_yaml_of_100000_keys_loads),
        cmocka_unit_test_setup_teardown(test_a_trajectory_angle_outside_its_domain_is_refused,
                                        make_temp_dir, remove_temp_dir),
        cmocka_unit_test(test_impact_never_prints_inf_or_nan),
        cmocka_unit_test(test_fit_impact_never_prints_inf_or_nan),
        cmocka_unit_test_setup_teardown(test_plot_of_a_run_exits_zero, make_temp_dir,
                                        remove_temp_dir),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
