/* A sweep file: a YAML description of a sweep that stands for its command line, so that a study
 * can be kept, reviewed and run again.
 *
 *   scenario: ../scenarios/j2114-ford-suv.yaml   # relative to this file
 *   vary:                                        # each a --vary, in this order
 *     launch.speed: 27 mph:33 mph:13             #   LO:HI:N
 *     launch.trip_friction: [0.7, 0.8, 0.9]      #   or a list of values
 *   set:                                         # each a --set (optional)
 *     settings.max_time: 20 s
 *   out: speed-friction.csv                      # --out (optional), as on the command line
 *   threads: 2                                   # --threads (optional)
 *
 * A file is a sweep file when its top level has `vary`. */
#ifndef ROLLSIM_TOOLS_SWEEP_FILE_H
#define ROLLSIM_TOOLS_SWEEP_FILE_H

#include <stddef.h>

#define RS_SWEEP_FILE_MAX_ARGS 160

typedef struct rs_sweep_args {
    int argc;
    char *argv[RS_SWEEP_FILE_MAX_ARGS];   /* owned */
} rs_sweep_args;

/* Whether `path` is a YAML file whose top level has `vary`: 1, 0 (not one: a scenario, or not
 * readable as YAML, which the scenario reader then reports), never an error. */
int rs_is_sweep_file(const char *path);

/* The command line a sweep file stands for: the scenario, then the file's --vary and --set, its
 * --out and --threads unless `argv` (the command line, with the sweep file among its positional
 * arguments) gives them, then every argument of `argv` but the sweep file. 0, or -1 with err
 * naming the file, the line and the key. */
int rs_sweep_file_args(const char *path, int argc, char **argv, rs_sweep_args *args, char *err,
                       size_t errlen);
void rs_sweep_args_free(rs_sweep_args *args);

#endif
