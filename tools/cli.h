/* The rollsim command line: one executable, subcommands. Each subcommand reads its own
 * options and writes to the streams it is given, so the tests drive it in-process.
 * Exit status: 0 done, 1 the physics or the data refused (message printed), 2 bad usage. */
#ifndef ROLLSIM_TOOLS_CLI_H
#define ROLLSIM_TOOLS_CLI_H

#include <stdbool.h>
#include <stdio.h>

#include "sim/impact.h"
#include "tools/options.h"

enum { RS_EXIT_OK = 0, RS_EXIT_FAILURE = 1, RS_EXIT_USAGE = 2 };

int rs_cli_main(int argc, char **argv, FILE *out, FILE *err);

/* Under mpirun only the first process writes files; main marks the others. */
void rs_cli_set_secondary(void);
bool rs_cli_primary(void);

int rs_cmd_impact(int argc, char **argv, FILE *out, FILE *err);
/* The "Examples" section that ends a command's help: a heading line "Examples ...:" and the
 * lines, each "  rollsim ..." (a trailing " \\" continues it on the next). Every one runs
 * as it is from the top of a clone: tests/test_examples.c runs them all. */
void rs_print_examples(FILE *out, const char *const *lines);

void rs_help_impact(FILE *out);
int rs_cmd_fit_impact(int argc, char **argv, FILE *out, FILE *err);
void rs_help_fit_impact(FILE *out);
int rs_cmd_analyze(int argc, char **argv, FILE *out, FILE *err);
void rs_help_analyze(FILE *out);
struct rs_pose_sample;
/* The poses of a trajectory CSV as analyze reads it (t, x, y, z, roll, pitch, yaw with the unit
 * in each name; trajectory.csv's impact rows left out), roll and yaw unwrapped: *samples
 * (free it) and *count. 0, or -1 with err naming the file, the line and the column. */
int rs_read_tracked_trajectory(const char *path, struct rs_pose_sample **samples, int *count,
                               char *err, size_t errlen);
int rs_cmd_compare(int argc, char **argv, FILE *out, FILE *err);
void rs_help_compare(FILE *out);

int rs_cmd_run(int argc, char **argv, FILE *out, FILE *err);
void rs_help_run(FILE *out);
int rs_cmd_bench(int argc, char **argv, FILE *out, FILE *err);
void rs_help_bench(FILE *out);

int rs_cmd_sweep(int argc, char **argv, FILE *out, FILE *err);
void rs_help_sweep(FILE *out);
int rs_cmd_montecarlo(int argc, char **argv, FILE *out, FILE *err);
void rs_help_montecarlo(FILE *out);
int rs_cmd_calibrate(int argc, char **argv, FILE *out, FILE *err);
void rs_help_calibrate(FILE *out);

int rs_cmd_export(int argc, char **argv, FILE *out, FILE *err);
void rs_help_export(FILE *out);
int rs_cmd_plot(int argc, char **argv, FILE *out, FILE *err);
void rs_help_plot(FILE *out);
int rs_cmd_report(int argc, char **argv, FILE *out, FILE *err);
void rs_help_report(FILE *out);

/* What 'rollsim export DIR --out FILE' writes (the glTF of the run directory dir, its vehicle and
 * ground from summary.json), silently: an exit status, errors printed to err. */
int rs_export_run_gltf(const char *dir, const char *file, FILE *err);

struct rs_run_dir;
/* The report page of run directory dir into file (NULL: dir/report.html), and with pdf its
 * print (FILE.pdf) by headless chromium; "wrote" lines to out (may be NULL). The files written
 * join run_dir's manifest (may be NULL: a file outside the run directory). An exit status; on
 * failure nothing is left behind and err says why. */
int rs_report_run_dir(const char *dir, const char *file, rs_unit_system units, bool pdf,
                      struct rs_run_dir *run_dir, FILE *out, FILE *err);

struct rs_scenario;
struct rs_scenario_source;
/* The same, read once as a source for many runs (sweeps, Monte Carlo, calibration). */
int rs_load_scenario_source(const rs_option_set *set, struct rs_scenario_source **source,
                            FILE *err);
/* The one positional scenario file with the --set overrides of `set`; prints the error. */
int rs_load_scenario_option(const rs_option_set *set, struct rs_scenario **scenario, FILE *err);

/* Shared by impact and fit-impact: --weight or --mass, and --k. */
int rs_read_impact_body(const rs_option_set *set, rs_impact_body *body, FILE *err);
/* --vy, --vz, --omega. */
int rs_read_velocity_before(const rs_option_set *set, rs_roll_plane_velocity *v, FILE *err);
/* --units si|us (SI when absent). */
int rs_read_unit_system(const rs_option_set *set, rs_unit_system *units, FILE *err);
/* Every option in names[] (NULL-terminated) must be given. */
int rs_require_options(const rs_option_set *set, const char *const *names, FILE *err);

#endif
