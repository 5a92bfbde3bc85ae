/* --vary KEY=LO:HI:N and --vary KEY=v1,v2,v3: the values a sweep gives a scenario path. Values
 * keep their unit as typed ("20mph:40mph:5" gives 20mph, 25mph, ...), so the scenario reads each
 * in the key's own dimension. */
#ifndef ROLLSIM_TOOLS_VARY_H
#define ROLLSIM_TOOLS_VARY_H

#include <stddef.h>

#include "sim/scenario.h"

#define RS_VARY_KEY_MAX 96
#define RS_VARY_UNIT_MAX 16
#define RS_VARY_MAX_VALUES 10000

typedef struct rs_vary {
    char key[RS_VARY_KEY_MAX];
    char unit[RS_VARY_UNIT_MAX];   /* as typed, "" for bare numbers */
    int count;
    double *values;                /* in `unit` */
} rs_vary;

/* Parses one --vary. All values of one key must share a unit. 0, or -1 with err naming it. */
int rs_vary_parse(const char *text, rs_vary *vary, char *err, size_t errlen);
void rs_vary_free(rs_vary *vary);

/* x as its 12-digit decimal (0.24, not 0.24000000000000002): a batch value as its CSV shows
 * it, so that `rollsim run --set` with it repeats the row (sweeps, robustness). */
double rs_round_decimal(double x);

/* Checks every value of vary in the dimension the scenario reads its key in (for a key it
 * reads as a number, sim/scenario.h rs_scenario_path_dimension): 0, or -1 with err quoting the
 * first value refused, "'28' has no unit, expected a speed (m/s, km/h, kph, mph, ft/s)" or
 * "'28kg' is a mass, expected a speed (...)", so that a batch can refuse the --vary before any
 * run instead of failing every run alike. Ranges are not checked here: each run's are. */
int rs_vary_check_units(const rs_vary *vary, const rs_scenario_source *source, char *err,
                        size_t errlen);

/* "KEY=VALUEUNIT" for value index i, into out. */
void rs_vary_assignment(const rs_vary *vary, int i, char *out, size_t size);

#endif
