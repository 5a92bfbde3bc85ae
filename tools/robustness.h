/* rollsim run --robustness N: how far the run's outcome holds at neighbouring settings.
 *
 * The neighbourhood: the launch speed +-0.5 mph and each contact parameter (restitution,
 * friction, duration, sliding_friction) of each part kind the vehicle has +-10 %, or the
 * scenario's own `uncertainty:` block (docs/batch.md, "Robustness of one run"):
 *
 *   uncertainty:                             # each a path of --set and its half-range
 *     launch.speed: 0.5 mph                  #   +- a quantity, with its unit
 *     vehicle.contact.roof.friction: 10 %    #   or +- a share of the run's own value
 *
 * Neighbour i's value of input k is uniform over [nominal - h, nominal + h], drawn by
 * rs_sample (sim/montecarlo.h) with a seed derived from the scenario's name, rounded to 12
 * significant digits in the unit it is handed on in, so the row of robustness.csv given back
 * with --set repeats the neighbour. The neighbours run as one batch (sim/batch.h): the same
 * results for any thread or process count. */
#ifndef ROLLSIM_TOOLS_ROBUSTNESS_H
#define ROLLSIM_TOOLS_ROBUSTNESS_H

#include <cjson/cJSON.h>
#include <stdbool.h>
#include <stdio.h>

#include "sim/base/units.h"
#include "sim/batch.h"
#include "sim/rollover.h"
#include "sim/scenario.h"

#define RS_ROBUSTNESS_MAX_NEIGHBOURS 10000
#define RS_ROBUSTNESS_MAX_INPUTS RS_BATCH_MAX_ASSIGNMENTS
#define RS_ROBUSTNESS_MAX_QUARTER_TURNS 64   /* counts above go into the last bin */
#define RS_ROBUSTNESS_SPEED_SPREAD "0.5 mph"
#define RS_ROBUSTNESS_CONTACT_SPREAD "10 %"

/* One varied setting. */
typedef struct rs_neighbour_input {
    char key[96];                /* the --set path: "launch.speed" */
    char unit[16];               /* the unit its values are handed on in; "": dimensionless */
    double nominal;              /* the run's own value, in unit */
    double half_width;           /* in unit, > 0 */
    char spread[32];             /* as stated: "0.5 mph", "10 %" */
} rs_neighbour_input;

typedef struct rs_neighbourhood {
    rs_neighbour_input input[RS_ROBUSTNESS_MAX_INPUTS];
    int count;
    unsigned long seed;
    bool from_scenario;          /* the scenario's uncertainty: block, not the default */
} rs_neighbourhood;

/* The neighbourhood of the scenario that `source` builds (its --set overrides applied):
 * its uncertainty: block, else the default. 0, or -1 with err naming the scenario file and the
 * key that is wrong (not a map, a half-range that is no quantity or share, a path the scenario
 * gives no value, a zero range, more inputs than RS_ROBUSTNESS_MAX_INPUTS). */
int rs_neighbourhood_make(const rs_scenario_source *source, const rs_scenario *scenario,
                          rs_neighbourhood *hood, char *err, size_t errlen);

/* Neighbour i's value of input k, in the input's unit (12 significant digits). */
double rs_neighbour_value(const rs_neighbourhood *hood, long neighbour, int input);

/* The batch job of the neighbours: data is the rs_neighbourhood. */
int rs_neighbour_job(const void *data, long index, rs_batch_assignments *out);

/* What the neighbours did, beside the run itself. */
typedef struct rs_robustness_summary {
    long neighbours, ran, failed, not_at_rest;
    unsigned long seed;
    bool from_scenario;
    int input_count;
    rs_neighbour_input input[RS_ROBUSTNESS_MAX_INPUTS];
    char first_failure[RS_BATCH_ERROR_MAX];   /* the first failed neighbour's reason */
    long first_failed;                        /* its index, -1 when none failed */
    int run_quarter_turns;
    rs_rest_orientation run_rest;
    int max_quarter_turns;                    /* the largest bin with a count */
    long quarter_turns[RS_ROBUSTNESS_MAX_QUARTER_TURNS + 1];   /* neighbours with each count */
    long rest[RS_REST_NONE + 1];              /* neighbours at each rest orientation */
    double roll_distance[3];                  /* 5, 50, 95 % of those that ran, m */
    long decelerated;                         /* those at rest: the deceleration's sample */
    double deceleration[3];                   /* 5, 50, 95 %, g (speed / time) */
} rs_robustness_summary;

/* Counts and quantiles of the n results; -1 when out of memory. */
int rs_robustness_summarise(const rs_neighbourhood *hood, const rs_run *run,
                            const rs_batch_result *results, long n,
                            rs_robustness_summary *summary);

/* The quarter-turn count most neighbours gave (the lower on a tie), and its neighbours. */
int rs_robustness_modal_quarter_turns(const rs_robustness_summary *s, long *count);

/* The sentence ("robustness (N = 50 neighbours: ...): 4 quarter-turns in 62 % of neighbours
 * (the run itself: 4); ...") and the quarter-turn distribution, in the units given. */
void rs_robustness_sentence(char *out, size_t size, const rs_robustness_summary *s,
                            rs_unit_system units);
void rs_robustness_distribution(char *out, size_t size, const rs_robustness_summary *s);
void rs_print_robustness(FILE *out, const rs_robustness_summary *s, rs_unit_system units);

/* robustness.json (SI) and back. from_json: 0, or -1 with err saying what is missing. */
cJSON *rs_robustness_json(const rs_robustness_summary *s);
int rs_robustness_from_json(const cJSON *json, rs_robustness_summary *s, char *err,
                            size_t errlen);

/* robustness.csv: one row per neighbour, its settings (header key[unit]) then the outcome
 * columns of a sweep (SI). Written whole (tools/atomic_file.h); -1 with err naming the file. */
int rs_write_robustness_csv(const char *path, const rs_neighbourhood *hood,
                            const rs_batch_result *results, long n, char *err, size_t errlen);

#endif
