/* rollsim run: one rollover from launch to rest. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sim/batch.h"
#include "sim/rollover.h"
#include "tools/cli.h"
#include "tools/plot.h"
#include "tools/run_dir.h"
#include "tools/robustness.h"
#include "tools/run_output.h"

static const rs_option_spec run_options[] = {
    {"out", RS_OPTION_TEXT, RS_DIM_NONE,
     "write trajectory.csv, impacts.csv and summary.json into this directory"},
    {"set", RS_OPTION_LIST, RS_DIM_NONE,
     "override a scenario value by its path (vehicle.template.track=1.55m); repeatable"},
    {"units", RS_OPTION_TEXT, RS_DIM_NONE, "output units: si (default) or us"},
    {"json", RS_OPTION_FLAG, RS_DIM_NONE, "print summary.json to standard output"},
    {"plot", RS_OPTION_FLAG, RS_DIM_NONE,
     "with --out: also draw the pictures of 'rollsim plot DIR' (PNG) into DIR"},
    {"report", RS_OPTION_FLAG, RS_DIM_NONE,
     "with --out: also write DIR/report.html, as 'rollsim report DIR' does"},
    {"robustness", RS_OPTION_INTEGER, RS_DIM_NONE,
     "also run N neighbours (1 to 10000) at neighbouring settings and say how the outcome holds"},
    {"threads", RS_OPTION_INTEGER, RS_DIM_NONE,
     "threads for the --robustness neighbours (default: all cores); the same output for any"},
};
enum { RUN_OPTION_COUNT = sizeof run_options / sizeof run_options[0] };

void rs_help_run(FILE *out)
{
    fprintf(out,
            "usage: rollsim run SCENARIO.yaml [--out DIR] [--set KEY=VALUE ...] [--units si|us]\n"
            "                   [--json] [--plot] [--report] [--robustness N [--threads T]]\n\n"
            "Simulates a rollover from its launch (a SAE J2114 dolly, or an initial state) to rest\n"
            "as a chain of ground impacts, each resolved by the planar impact model of SAE\n"
            "2008-01-0178. Prints the impact table and the outcome: quarter-turns, rest\n"
            "orientation, distances, times, decelerations, peak roll rate, energy.\n\n"
            "--robustness N (1 to %d) also runs N neighbours of the run, in parallel: the\n"
            "launch speed +-0.5 mph (a type: initial scenario: each moving component of its\n"
            "velocity) and each contact parameter (restitution, friction, duration,\n"
            "sliding_friction) of each part kind the vehicle has +-10 %%, each uniform over its\n"
            "range; or the ranges of the scenario's own block\n"
            "    uncertainty: {launch.speed: 0.5 mph, vehicle.contact.roof.friction: 10 %%}\n"
            "(any --set path the scenario gives a value, +- a quantity or a share of the value).\n"
            "The neighbours are drawn with a seed from the scenario's name, so they are the same\n"
            "every time and for any --threads; the run itself is run as without the option. It\n"
            "prints how many neighbours gave the most common quarter-turn count and rest\n"
            "orientation, the 5-95 %% range and median of their roll distance and deceleration,\n"
            "and every quarter-turn count; failed neighbours are counted and the first reason\n"
            "given. With --out: DIR/robustness.csv (each neighbour's settings, in the unit it\n"
            "ran in, and outcomes: give a row back with --set to repeat it) and\n"
            "DIR/robustness.json (the summary, SI), which 'rollsim report DIR' shows.\n\n",
            RS_ROBUSTNESS_MAX_NEIGHBOURS);
    rs_option_value values[RUN_OPTION_COUNT];
    rs_option_set set = {"run", run_options, RUN_OPTION_COUNT, values, {0}, 0};
    rs_print_option_help(&set, out);
    static const char *const examples[] = {
        "rollsim run configs/scenarios/j2114-ford-suv.yaml --units us",
        "rollsim run configs/scenarios/j2114-ford-suv.yaml --set launch.speed=33.5mph \\",
        "    --set vehicle.template.track=1.55m --out out --plot --report",
        "rollsim run configs/scenarios/j2114-ford-suv.yaml --robustness 50 --threads 2 --units us",
        "rollsim run configs/scenarios/curb-trip-sedan.yaml --json",
        NULL};
    rs_print_examples(out, examples);
}

static void picture_written(void *data, const char *path)
{
    rs_run_dir_wrote(data, path);
}

/* The run's files, each whole or not at all, recorded in the directory's manifest. */
static int write_outputs(rs_run_dir *dir, const rs_scenario *sc, const rs_run *run,
                         rs_unit_system units, const cJSON *summary, FILE *err)
{
    char path[4200], message[4400];
    snprintf(path, sizeof path, "%s/trajectory.csv", dir->path);
    int status = rs_write_trajectory_csv(path, run, units, message, sizeof message);
    if (status == 0) {
        rs_run_dir_wrote(dir, path);
        snprintf(path, sizeof path, "%s/impacts.csv", dir->path);
        status = rs_write_impacts_csv(path, sc, run, units, message, sizeof message);
    }
    if (status == 0) {
        rs_run_dir_wrote(dir, path);
        snprintf(path, sizeof path, "%s/summary.json", dir->path);
        status = rs_write_json(path, summary, message, sizeof message);
    }
    if (status == 0) rs_run_dir_wrote(dir, path);
    else fprintf(err, "rollsim run: %s\n", message);
    return status;
}

/* Loads the scenario named on the command line with its --set overrides. */
int rs_load_scenario_option(const rs_option_set *set, rs_scenario **scenario, FILE *err)
{
    if (set->positional_count != 1) {
        fprintf(err, "rollsim %s: give one scenario file; see 'rollsim help %s'\n", set->command,
                set->command);
        return -1;
    }
    *scenario = malloc(sizeof **scenario);
    if (!*scenario) {
        fprintf(err, "rollsim %s: out of memory\n", set->command);
        return -1;
    }
    const rs_option_value *sets = rs_option(set, "set");
    char message[1024];
    if (rs_scenario_load(set->positional[0], sets ? sets->items : NULL, sets ? sets->item_count : 0,
                         *scenario, message, sizeof message) != 0) {
        fprintf(err, "rollsim %s: %s\n", set->command, message);
        free(*scenario);
        *scenario = NULL;
        return -1;
    }
    return 0;
}

int rs_load_scenario_source(const rs_option_set *set, rs_scenario_source **source, FILE *err)
{
    if (set->positional_count != 1) {
        fprintf(err, "rollsim %s: give one scenario file; see 'rollsim help %s'\n", set->command,
                set->command);
        return -1;
    }
    const rs_option_value *sets = rs_option(set, "set");
    char message[1024];
    if (rs_scenario_source_load(set->positional[0], sets ? sets->items : NULL,
                                sets ? sets->item_count : 0, source, message,
                                sizeof message) != 0) {
        fprintf(err, "rollsim %s: %s\n", set->command, message);
        *source = NULL;
        return -1;
    }
    return 0;
}

/* The neighbourhood of the run (tools/robustness.h), made before the run so that a wrong
 * uncertainty: block (a half-range without its unit, of another dimension, a path the scenario
 * lacks) is an error before anything runs or is written. An exit status; on success *source and
 * *hood are the caller's to free. */
static int make_neighbours(const rs_option_set *set, const rs_scenario *scenario, long count,
                           int threads, rs_scenario_source **source, rs_neighbourhood **hood,
                           FILE *err)
{
    *hood = NULL;
    if (rs_load_scenario_source(set, source, err) != 0) return RS_EXIT_FAILURE;
    char message[4400];
    int status = RS_EXIT_OK;
    if (!(*hood = malloc(sizeof **hood))) {
        fprintf(err, "rollsim run: --robustness: out of memory\n");
        status = RS_EXIT_FAILURE;
    } else if (rs_neighbourhood_make(*source, scenario, *hood, message, sizeof message) != 0) {
        fprintf(err, "rollsim run: --robustness: %s\n", message);
        status = RS_EXIT_USAGE;
    }
    rs_batch_def def = {.source = *source, .job = rs_neighbour_job, .job_data = *hood,
                        .count = count, .threads = threads};
    if (status == RS_EXIT_OK && rs_batch_check_paths(&def, message, sizeof message) != 0) {
        fprintf(err, "rollsim run: --robustness: %s\n", message);
        status = RS_EXIT_USAGE;
    }
    if (status != RS_EXIT_OK) {
        free(*hood);
        *hood = NULL;
        rs_scenario_source_free(*source);
        *source = NULL;
    }
    return status;
}

/* The neighbours of the run, their summary into *summary, and with a directory their files.
 * An exit status. */
static int run_neighbours(const rs_scenario_source *source, const rs_neighbourhood *hood,
                          const rs_run *run, long count, int threads, rs_run_dir *dir,
                          rs_robustness_summary *summary, FILE *err)
{
    rs_batch_result *results = calloc((size_t)count, sizeof *results);
    char message[4400];
    int status = RS_EXIT_OK;
    if (!results) {
        fprintf(err, "rollsim run: --robustness: out of memory for %ld neighbours\n", count);
        status = RS_EXIT_FAILURE;
    }
    rs_batch_def def = {.source = source, .job = rs_neighbour_job, .job_data = hood,
                        .count = count, .threads = threads};
    if (status == RS_EXIT_OK) {
        rs_batch_run(&def, results);
        if (rs_robustness_summarise(hood, run, results, count, summary) != 0) {
            fprintf(err, "rollsim run: --robustness: out of memory for the summary\n");
            status = RS_EXIT_FAILURE;
        } else if (summary->ran == 0) {
            fprintf(err, "rollsim run: --robustness: every one of the %ld neighbours failed; "
                         "the first: %s\n", count, summary->first_failure);
            status = RS_EXIT_FAILURE;
        }
    }
    if (status == RS_EXIT_OK && dir && rs_cli_primary()) {
        char path[4200];
        snprintf(path, sizeof path, "%s/robustness.csv", dir->path);
        int written = rs_write_robustness_csv(path, hood, results, count, message, sizeof message);
        if (written == 0) {
            rs_run_dir_wrote(dir, path);
            snprintf(path, sizeof path, "%s/robustness.json", dir->path);
            cJSON *json = rs_robustness_json(summary);
            written = rs_write_json(path, json, message, sizeof message);
            cJSON_Delete(json);
        }
        if (written == 0) rs_run_dir_wrote(dir, path);
        else {
            fprintf(err, "rollsim run: %s\n", message);
            status = RS_EXIT_FAILURE;
        }
    }
    free(results);
    return status;
}

int rs_cmd_run(int argc, char **argv, FILE *out, FILE *err)
{
    rs_option_value values[RUN_OPTION_COUNT];
    rs_option_set set = {"run", run_options, RUN_OPTION_COUNT, values, {0}, 0};
    rs_unit_system units;
    if (rs_parse_options(&set, argc, argv, err) != 0) return RS_EXIT_USAGE;
    if (rs_read_unit_system(&set, &units, err) != 0) return RS_EXIT_USAGE;
    if (set.positional_count != 1) {
        fprintf(err, "rollsim run: give one scenario file; see 'rollsim help run'\n");
        return RS_EXIT_USAGE;
    }
    if (rs_option_is_set(&set, "plot") && !rs_option_is_set(&set, "out")) {
        fprintf(err, "rollsim run: --plot draws into the --out directory: give --out DIR\n");
        return RS_EXIT_USAGE;
    }
    if (rs_option_is_set(&set, "report") && !rs_option_is_set(&set, "out")) {
        fprintf(err, "rollsim run: --report writes into the --out directory: give --out DIR\n");
        return RS_EXIT_USAGE;
    }
    long neighbours, threads;
    if (rs_option_whole(&set, "robustness", 0, 1, RS_ROBUSTNESS_MAX_NEIGHBOURS, &neighbours,
                        err) != 0 ||
        rs_option_whole(&set, "threads", 0, 0, RS_MAX_THREADS, &threads, err) != 0)
        return RS_EXIT_USAGE;
    if (rs_option_is_set(&set, "threads") && !neighbours) {
        fprintf(err, "rollsim run: --threads runs the --robustness neighbours: give "
                     "--robustness N\n");
        return RS_EXIT_USAGE;
    }
    rs_scenario *scenario;
    if (rs_load_scenario_option(&set, &scenario, err) != 0) return RS_EXIT_FAILURE;
    rs_scenario_source *source = NULL;
    rs_neighbourhood *hood = NULL;
    int made = neighbours ? make_neighbours(&set, scenario, neighbours, (int)threads, &source,
                                            &hood, err)
                          : RS_EXIT_OK;
    if (made != RS_EXIT_OK) {
        free(scenario);
        return made;
    }
    const char *dir = rs_option_is_set(&set, "out") ? rs_option(&set, "out")->text : NULL;
    rs_run_dir out_dir;   /* locked from here until its files are written */
    if (dir && rs_run_dir_open(&out_dir, dir, "run", err) != 0) {
        free(hood);
        rs_scenario_source_free(source);
        free(scenario);
        return RS_EXIT_FAILURE;
    }

    rs_sim_init();
    rs_sim_thread_init();
    rs_run run = {.record_trajectory = dir != NULL};
    rs_robustness_summary *robustness = NULL;
    int status = RS_EXIT_OK;
    if (rs_simulate(scenario, &run) != 0) {
        fprintf(err, "rollsim run: %s: %s\n", scenario->source, run.error);
        status = RS_EXIT_FAILURE;
    } else {
        const rs_option_value *sets = rs_option(&set, "set");
        cJSON *summary = rs_summary_json(scenario, &run, sets ? sets->items : NULL,
                                         sets ? sets->item_count : 0);
        if (neighbours && !(robustness = malloc(sizeof *robustness))) {
            fprintf(err, "rollsim run: out of memory\n");
            status = RS_EXIT_FAILURE;
        }
        if (status != RS_EXIT_OK)
            ;
        else if (dir && write_outputs(&out_dir, scenario, &run, units, summary, err) != 0)
            status = RS_EXIT_FAILURE;
        else if (robustness &&
                 run_neighbours(source, hood, &run, neighbours, (int)threads,
                                dir ? &out_dir : NULL, robustness, err) != RS_EXIT_OK)
            status = RS_EXIT_FAILURE;
        else if (rs_option_is_set(&set, "plot") &&
                 rs_plot_run_dir(dir, scenario, units, picture_written, &out_dir, err) != 0)
            status = RS_EXIT_FAILURE;
        else if (rs_option_is_set(&set, "report") &&
                 rs_report_run_dir(dir, NULL, units, false, &out_dir, NULL, err) != RS_EXIT_OK)
            status = RS_EXIT_FAILURE;
        else if (rs_option_is_set(&set, "json")) {
            if (robustness) cJSON_AddItemToObject(summary, "robustness",
                                                  rs_robustness_json(robustness));
            char *text = cJSON_Print(summary);
            fprintf(out, "%s\n", text);
            free(text);
        } else {
            char title[RS_RUN_TITLE_MAX];
            rs_print_run_report(out, scenario, &run,
                                rs_run_title(title, sizeof title, scenario,
                                             sets ? sets->items : NULL,
                                             sets ? sets->item_count : 0), units);
            if (robustness) rs_print_robustness(out, robustness, units);
        }
        cJSON_Delete(summary);
    }
    free(robustness);
    free(hood);
    rs_scenario_source_free(source);
    if (dir && rs_run_dir_close(&out_dir, status == RS_EXIT_OK, "run", err) != 0)
        status = RS_EXIT_FAILURE;
    rs_run_free(&run);
    free(scenario);
    return status;
}
