/* Many runs of one scenario, each with its own --set assignments, on many threads: what sweeps,
 * Monte Carlo and calibration are made of.
 *
 * Job i's assignments come from a callback of i alone, and its result lands in results[i], so
 * the results do not depend on the thread count, the order the threads take the jobs in, or (with
 * MPI, tools/mpi.c) on how the jobs are split over processes. The scenario source is shared
 * read-only; every run builds its own scenario and owns its ODE world. */
#ifndef ROLLSIM_SIM_BATCH_H
#define ROLLSIM_SIM_BATCH_H

#include <signal.h>
#include <stdbool.h>

#include "sim/rollover.h"
#include "sim/scenario.h"

#define RS_BATCH_MAX_ASSIGNMENTS 32   /* run --robustness: launch speed and 4 per part kind */
#define RS_BATCH_ASSIGNMENT_MAX 160

typedef struct rs_batch_assignments {
    int count;
    char text[RS_BATCH_MAX_ASSIGNMENTS][RS_BATCH_ASSIGNMENT_MAX];   /* "launch.speed=13.5" */
} rs_batch_assignments;

/* Fills job `index`'s assignments; 0, or -1 with a message in out->text[0]. Called from many
 * threads at once: it must depend on index and data alone. */
typedef int (*rs_batch_job_fn)(const void *data, long index, rs_batch_assignments *out);

#define RS_BATCH_ERROR_MAX 256
#define RS_BATCH_MAX_IMPACTS 8

/* What a batch keeps of a run: the outcome and the first impacts (for calibration targets). */
/* The most memory a batch's results may take (one rs_batch_result, about 6 kB, per run or
 * sample): sweep, montecarlo and calibrate refuse a larger batch before allocating it. */
#define RS_MAX_BATCH_RESULT_BYTES (4LL * 1024 * 1024 * 1024)

typedef struct rs_batch_result {
    bool ok;
    char error[RS_BATCH_ERROR_MAX];      /* why not, when !ok (a bad sampled value, say) */
    rs_outcome outcome;
    int impact_count;
    int kept_impacts;
    rs_impact_record impacts[RS_BATCH_MAX_IMPACTS];
} rs_batch_result;

/* Called now and then from one thread with the number of jobs finished. */
typedef void (*rs_batch_progress_fn)(void *data, long done, long total);

/* Called with each result once it and every earlier one are done: one at a time, in job order,
 * whatever the thread count (so what it writes is the same for any). index is the job's. 0, or
 * -1 to stop the batch (its output failed). */
typedef int (*rs_batch_finished_fn)(void *data, long index, const rs_batch_result *result);

typedef struct rs_batch_def {
    const rs_scenario_source *source;
    rs_batch_job_fn job;
    const void *job_data;
    long first, count;                   /* jobs first .. first + count - 1 */
    int threads;                         /* 0: all cores */
    rs_batch_progress_fn progress;       /* may be NULL */
    void *progress_data;
    rs_batch_finished_fn finished;       /* may be NULL */
    void *finished_data;
    /* May be NULL. Once *stop is non-zero (a signal handler sets it) no job is started; those
     * running finish. Under MPI the results reach `finished` round by round, once every
     * process has done its share of the round (sim/batch.c). */
    const volatile sig_atomic_t *stop;
} rs_batch_def;

/* Runs the jobs; results[j] is job first + j. A job that fails (its assignments or scenario are
 * refused, or the run is) is a result with ok false and its reason; the batch goes on. Returns
 * how many jobs, from the first, are done (and were given to `finished`): def->count, unless
 * *stop was set or `finished` refused. */
long rs_batch_run(const rs_batch_def *def, rs_batch_result *results);

/* One job, as rs_batch_run runs it (for calibration's sequential stage). */
void rs_batch_run_one(const rs_scenario_source *source, const rs_batch_assignments *assignments,
                      rs_batch_result *result);

/* Builds the first job's scenario: -1 with the message in err when one of its assignments names
 * a path the scenario does not have (a misspelt --vary or --free key), which every job would
 * fail the same way; 0 otherwise (a value that some jobs' scenarios refuse is theirs to report,
 * as failed results). */
int rs_batch_check_paths(const rs_batch_def *def, char *err, size_t errlen);

/* The threads rs_batch_run will use for `threads` (0: all cores). */
int rs_batch_threads(int threads);

/* 0 when the results of `jobs` runs fit RS_MAX_BATCH_RESULT_BYTES; else -1 with err saying how
 * much they would take and the largest count that fits. */
int rs_batch_memory_check(long jobs, char *err, size_t errlen);

#endif
