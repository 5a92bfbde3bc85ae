/* rollsim plot: pictures of a run directory (time histories, a filmstrip of the roll, roll and
 * speed against distance) and of sweep and Monte Carlo CSVs, drawn with PLplot's cairo driver.
 * tools/cmd_plot.c is the command; this is what `rollsim run --plot` calls. */
#ifndef ROLLSIM_TOOLS_PLOT_H
#define ROLLSIM_TOOLS_PLOT_H

#include <stdio.h>

#include "sim/base/units.h"

struct rs_scenario;

/* Draws the pictures of the run directory `dir` (trajectory.csv, impacts.csv, summary.json as
 * `rollsim run --out` writes them) into the same directory, as PNG at the default sizes, in
 * `units`. The filmstrip takes the geometry of `scenario` (the run's own, with its --set
 * overrides); NULL: that of the scenario file that summary.json names. 0, or -1 after printing
 * the reason to err. */
/* wrote (may be NULL) is told the path of each picture written. */
int rs_plot_run_dir(const char *dir, const struct rs_scenario *scenario, rs_unit_system units,
                    void (*wrote)(void *data, const char *path), void *wrote_data, FILE *err);

#endif
