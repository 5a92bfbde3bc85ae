/* What a run reports: the printed summary, trajectory.csv, impacts.csv and summary.json. */
#ifndef ROLLSIM_TOOLS_RUN_OUTPUT_H
#define ROLLSIM_TOOLS_RUN_OUTPUT_H

#include <cjson/cJSON.h>
#include <stdio.h>

#include "sim/rollover.h"

/* summary.json: the outcome (SI), every model setting used, and the state hash. */
/* overrides: the run's --set assignments, recorded so that plot and export rebuild the same
 * scenario from scenario_file. */
cJSON *rs_summary_json(const rs_scenario *scenario, const rs_run *run,
                       const char *const *overrides, int override_count);

/* The "overrides" a summary.json records, pointing into it, at most max: how many (0 for a
 * summary of an older rollsim, which has none), or -1 when it is not a list of strings or has
 * more than max. */
int rs_summary_overrides(const cJSON *summary, const char **items, int max);

/* A run's title, what a reconstructionist's case file names it: the scenario's own name, its
 * speed phrase ("31 mph", the first speed in it) saying the run's launch speed when an override
 * set that (launch.speed, initial.velocity), in the phrase's unit, and the run's --set
 * overrides in brackets, as given: "SAE J2114 ..., 33.5 mph (launch.speed=33.5mph,
 * settings.max_time=5s)". The one name of a run: the printed report's first line,
 * summary.json's "title", the plot headings, the HTML report's title and the glTF scene. Cut
 * with "..." to fit size. */
enum { RS_RUN_TITLE_MAX = 1024 };
/* The scenario's name at the run's speed: rs_run_title without the overrides (summary.json's
 * "scenario"; "scenario_file_name" is the name as the file gives it). */
const char *rs_run_scenario_name(char *out, size_t size, const rs_scenario *scenario,
                                 const char *const *overrides, int override_count);
const char *rs_run_title(char *out, size_t size, const rs_scenario *scenario,
                         const char *const *overrides, int override_count);
/* The title of the run a summary.json describes: its "title", or for a summary of an older
 * rollsim, which has none, the same made of its "scenario", "overrides" and settings.launch's
 * speed_mps; NULL without a "scenario". */
const char *rs_summary_title(const cJSON *summary, char *out, size_t size);

/* The state hash as 16 hex digits. */
void rs_format_state_hash(uint64_t hash, char out[17]);

/* The printed report, headed by the run's title (rs_run_title). */
void rs_print_run_report(FILE *out, const rs_scenario *scenario, const rs_run *run,
                         const char *title, rs_unit_system units);

/* Write the files; -1 with err naming the file on failure. */
int rs_write_trajectory_csv(const char *path, const rs_run *run, rs_unit_system units,
                            char *err, size_t errlen);
int rs_write_impacts_csv(const char *path, const rs_scenario *scenario, const rs_run *run,
                         rs_unit_system units, char *err, size_t errlen);
int rs_write_json(const char *path, const cJSON *json, char *err, size_t errlen);

#endif
