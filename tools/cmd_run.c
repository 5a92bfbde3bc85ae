/* rollsim run: one rollover from launch to rest. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sim/rollover.h"
#include "tools/cli.h"
#include "tools/plot.h"
#include "tools/run_dir.h"
#include "tools/run_output.h"

static const rs_option_spec run_options[] = {
    {"out", RS_OPTION_TEXT, RS_DIM_NONE,
     "write trajectory.csv, impacts.csv and summary.json into this directory"},
    {"set", RS_OPTION_LIST, RS_DIM_NONE,
     "override a scenario value by its path (vehicle.track=1.55m); repeatable"},
    {"units", RS_OPTION_TEXT, RS_DIM_NONE, "output units: si (default) or us"},
    {"json", RS_OPTION_FLAG, RS_DIM_NONE, "print summary.json to standard output"},
    {"plot", RS_OPTION_FLAG, RS_DIM_NONE,
     "with --out: also draw the pictures of 'rollsim plot DIR' (PNG) into DIR"},
    {"report", RS_OPTION_FLAG, RS_DIM_NONE,
     "with --out: also write DIR/report.html, as 'rollsim report DIR' does"},
};
enum { RUN_OPTION_COUNT = sizeof run_options / sizeof run_options[0] };

void rs_help_run(FILE *out)
{
    fprintf(out,
            "usage: rollsim run SCENARIO.yaml [--out DIR] [--set KEY=VALUE ...] [--units si|us]\n"
            "                   [--json] [--plot] [--report]\n\n"
            "Simulates a rollover from its launch (a SAE J2114 dolly, or an initial state) to rest\n"
            "as a chain of ground impacts, each resolved by the planar impact model of SAE\n"
            "2008-01-0178. Prints the impact table and the outcome: quarter-turns, rest\n"
            "orientation, distances, times, decelerations, peak roll rate, energy.\n\n");
    rs_option_value values[RUN_OPTION_COUNT];
    rs_option_set set = {"run", run_options, RUN_OPTION_COUNT, values, {0}, 0};
    rs_print_option_help(&set, out);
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
    rs_scenario *scenario;
    if (rs_load_scenario_option(&set, &scenario, err) != 0) return RS_EXIT_FAILURE;
    const char *dir = rs_option_is_set(&set, "out") ? rs_option(&set, "out")->text : NULL;
    rs_run_dir out_dir;   /* locked from here until its files are written */
    if (dir && rs_run_dir_open(&out_dir, dir, "run", err) != 0) {
        free(scenario);
        return RS_EXIT_FAILURE;
    }

    rs_sim_init();
    rs_sim_thread_init();
    rs_run run = {.record_trajectory = dir != NULL};
    int status = RS_EXIT_OK;
    if (rs_simulate(scenario, &run) != 0) {
        fprintf(err, "rollsim run: %s: %s\n", scenario->source, run.error);
        status = RS_EXIT_FAILURE;
    } else {
        const rs_option_value *sets = rs_option(&set, "set");
        cJSON *summary = rs_summary_json(scenario, &run, sets ? sets->items : NULL,
                                         sets ? sets->item_count : 0);
        if (dir && write_outputs(&out_dir, scenario, &run, units, summary, err) != 0)
            status = RS_EXIT_FAILURE;
        else if (rs_option_is_set(&set, "plot") &&
                 rs_plot_run_dir(dir, scenario, units, picture_written, &out_dir, err) != 0)
            status = RS_EXIT_FAILURE;
        else if (rs_option_is_set(&set, "report") &&
                 rs_report_run_dir(dir, NULL, units, false, &out_dir, NULL, err) != RS_EXIT_OK)
            status = RS_EXIT_FAILURE;
        else if (rs_option_is_set(&set, "json")) {
            char *text = cJSON_Print(summary);
            fprintf(out, "%s\n", text);
            free(text);
        } else {
            rs_print_run_report(out, scenario, &run, units);
        }
        cJSON_Delete(summary);
    }
    if (dir && rs_run_dir_close(&out_dir, status == RS_EXIT_OK, "run", err) != 0)
        status = RS_EXIT_FAILURE;
    rs_run_free(&run);
    free(scenario);
    return status;
}
