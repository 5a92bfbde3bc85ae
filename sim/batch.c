#include "sim/batch.h"

#include "sim/error.h"

#include <limits.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef ROLLSIM_WITH_MPI
#include <mpi.h>
#endif

int rs_batch_threads(int threads)
{
    return threads > 0 ? threads : omp_get_num_procs();
}

static void keep_run(const rs_run *run, rs_batch_result *result)
{
    result->ok = true;
    result->outcome = run->outcome;
    result->impact_count = run->impact_count;
    result->kept_impacts = run->impact_count < RS_BATCH_MAX_IMPACTS ? run->impact_count
                                                                   : RS_BATCH_MAX_IMPACTS;
    memcpy(result->impacts, run->impacts, (size_t)result->kept_impacts * sizeof run->impacts[0]);
}

/* Builds and runs one job with the thread's scenario and run buffers. */
static void run_job(const rs_scenario_source *source, const rs_batch_assignments *a,
                    rs_scenario *scenario, rs_run *run, rs_batch_result *result)
{
    const char *texts[RS_BATCH_MAX_ASSIGNMENTS];
    for (int k = 0; k < a->count; k++) texts[k] = a->text[k];
    memset(result, 0, sizeof *result);
    if (rs_scenario_build(source, texts, a->count, scenario, result->error,
                          sizeof result->error) != 0)
        return;
    if (rs_simulate(scenario, run) != 0) {
        snprintf(result->error, sizeof result->error, "%.*s", (int)sizeof result->error - 1,
                 run->error);
        return;
    }
    keep_run(run, result);
}

void rs_batch_run_one(const rs_scenario_source *source, const rs_batch_assignments *assignments,
                      rs_batch_result *result)
{
    rs_scenario *scenario = malloc(sizeof *scenario);
    rs_run run = {0};
    if (!scenario) {
        memset(result, 0, sizeof *result);
        snprintf(result->error, sizeof result->error, "out of memory");
        return;
    }
    run_job(source, assignments, scenario, &run, result);
    rs_run_free(&run);
    free(scenario);
}

int rs_batch_check_paths(const rs_batch_def *def, char *err, size_t errlen)
{
    if (def->count < 1) return 0;
    rs_batch_assignments a;
    memset(&a, 0, sizeof a);
    if (def->job(def->job_data, def->first, &a) != 0) return 0;   /* the job reports it */
    rs_scenario *scenario = malloc(sizeof *scenario);
    if (!scenario) return 0;
    const char *texts[RS_BATCH_MAX_ASSIGNMENTS];
    for (int k = 0; k < a.count; k++) texts[k] = a.text[k];
    char message[RS_BATCH_ERROR_MAX] = "";
    int status = rs_scenario_build(def->source, texts, a.count, scenario, message, sizeof message);
    free(scenario);
    /* The configuration reader's own words for a path nothing reads (sim/config.c). */
    if (status != 0 && strstr(message, ": unknown key")) {
        snprintf(err, errlen, "%s", message);
        return -1;
    }
    return 0;
}

/* This process's jobs, on its threads. */
static void run_local(const rs_batch_def *def, long first, long count, rs_batch_result *results)
{
    long done = 0;
    int threads = rs_batch_threads(def->threads);
#pragma omp parallel num_threads(threads)
    {
        rs_sim_thread_init();
        rs_scenario *scenario = malloc(sizeof *scenario);
        rs_run run = {0};
        rs_batch_assignments assignments;
#pragma omp for schedule(dynamic, 1)
        for (long j = 0; j < count; j++) {
            rs_batch_result *result = &results[j];
            memset(&assignments, 0, sizeof assignments);
            if (!scenario) {
                memset(result, 0, sizeof *result);
                snprintf(result->error, sizeof result->error, "out of memory");
            } else if (def->job(def->job_data, first + j, &assignments) != 0) {
                memset(result, 0, sizeof *result);
                snprintf(result->error, sizeof result->error, "%s", assignments.text[0]);
            } else {
                run_job(def->source, &assignments, scenario, &run, result);
            }
            long finished;
#pragma omp atomic capture
            finished = ++done;
            if (def->progress && omp_get_thread_num() == 0)
                def->progress(def->progress_data, finished, count);
        }
        rs_run_free(&run);
        free(scenario);
    }
    if (def->progress) def->progress(def->progress_data, count, count);
}

#ifdef ROLLSIM_WITH_MPI
/* Under mpirun: the jobs in contiguous blocks, one per process, then every process gets every
 * result (all take the same decisions afterwards, as calibration needs). A job's result does not
 * depend on which process ran it, so the output is the single process's, byte for byte. */
static bool mpi_running(int *rank, int *size)
{
    int initialized = 0, finalized = 0;
    MPI_Initialized(&initialized);
    MPI_Finalized(&finalized);
    if (!initialized || finalized) return false;
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
    return *size > 1;
}

static long block_start(long count, int rank, int size)
{
    return (long)((double)count * rank / size);
}

static bool run_distributed(const rs_batch_def *def, rs_batch_result *results)
{
    int rank, size;
    if (!mpi_running(&rank, &size)) return false;
    long lo = block_start(def->count, rank, size), hi = block_start(def->count, rank + 1, size);
    rs_batch_def mine = *def;
    if (rank != 0) mine.progress = NULL;
    run_local(&mine, def->first + lo, hi - lo, results + lo);
    int *counts = malloc((size_t)size * sizeof *counts), *offsets = malloc((size_t)size * sizeof *offsets);
    for (int r = 0; r < size; r++) {
        long a = block_start(def->count, r, size), b = block_start(def->count, r + 1, size);
        counts[r] = (int)((b - a) * (long)sizeof *results);
        offsets[r] = (int)(a * (long)sizeof *results);
    }
    MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, results, counts, offsets, MPI_BYTE,
                   MPI_COMM_WORLD);
    free(counts);
    free(offsets);
    return true;
}
#endif

void rs_batch_run(const rs_batch_def *def, rs_batch_result *results)
{
#ifdef ROLLSIM_WITH_MPI
    if ((double)def->count * sizeof *results < (double)INT_MAX && run_distributed(def, results))
        return;
#endif
    run_local(def, def->first, def->count, results);
}

int rs_batch_memory_check(long jobs, char *err, size_t errlen)
{
    long long largest = RS_MAX_BATCH_RESULT_BYTES / (long long)sizeof(rs_batch_result);
    if (jobs >= 0 && jobs <= largest) return 0;
    return rs_error(err, errlen, "%ld runs need %.1f GiB for their results, more than "
                    "RS_MAX_BATCH_RESULT_BYTES (%.0f GiB: docs/reliability.md); at most %lld runs",
                    jobs, (double)jobs * (double)sizeof(rs_batch_result) / (1 << 30),
                    (double)RS_MAX_BATCH_RESULT_BYTES / (1 << 30), largest);
}
