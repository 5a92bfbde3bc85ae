#include "sim/batch.h"

#include "sim/base/error.h"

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
    /* The configuration reader's own words for a path nothing reads (sim/base/config.c). */
    if (status != 0 && strstr(message, ": unknown key")) {
        snprintf(err, errlen, "%s", message);
        return -1;
    }
    return 0;
}

static bool stop_asked(const rs_batch_def *def)
{
    return def->stop && *def->stop;
}

/* The jobs done so far and how many of them, from the first, have been handed on in order. */
typedef struct batch_order {
    unsigned char *done;     /* done[j]: job first + j has its result */
    long next;               /* jobs 0 .. next - 1 handed to `finished` */
    int refused;             /* `finished` asked to stop */
} batch_order;

/* Job j is done: hands on every result that now follows the ones handed on. One thread at a
 * time (the caller's critical section). */
static void hand_on_in_order(const rs_batch_def *def, long first, long count,
                             const rs_batch_result *results, batch_order *order, long j)
{
    order->done[j] = 1;
    while (!order->refused && order->next < count && order->done[order->next]) {
        if (def->finished &&
            def->finished(def->finished_data, first + order->next, &results[order->next]) != 0) {
#pragma omp atomic write
            order->refused = 1;
            break;
        }
        order->next++;
    }
}

/* This process's jobs, on its threads; how many, from the first, are done. `hand_on`: give them
 * to def->finished as they complete (not under MPI, which hands on after the gather). */
static long run_local(const rs_batch_def *def, long first, long count, rs_batch_result *results,
                      bool hand_on)
{
    long done = 0;
    batch_order order = {calloc((size_t)count + 1, 1), 0, 0};
    if (!order.done) {   /* no memory for the order: every job fails alike, in order */
        for (long j = 0; j < count; j++) {
            memset(&results[j], 0, sizeof results[j]);
            snprintf(results[j].error, sizeof results[j].error, "out of memory");
            if (hand_on && def->finished && def->finished(def->finished_data, first + j, &results[j]) != 0)
                return j;
        }
        return count;
    }
    int threads = rs_batch_threads(def->threads);
#pragma omp parallel num_threads(threads)
    {
        rs_sim_thread_init();
        rs_scenario *scenario = malloc(sizeof *scenario);
        rs_run run = {0};
        rs_batch_assignments assignments;
#pragma omp for schedule(dynamic, 1)
        for (long j = 0; j < count; j++) {
            int refused;
#pragma omp atomic read
            refused = order.refused;
            if (refused || stop_asked(def)) continue;   /* a loop of OpenMP cannot break */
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
#pragma omp critical(rs_batch_order)
            {
                if (hand_on) hand_on_in_order(def, first, count, results, &order, j);
                else order.done[j] = 1;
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
    long in_order = order.next;
    if (!hand_on)
        while (in_order < count && order.done[in_order]) in_order++;
    free(order.done);
    if (def->progress) def->progress(def->progress_data, in_order, count);
    return in_order;
}

#ifdef ROLLSIM_WITH_MPI
/* Results[0 .. n - 1], jobs def->first + offset on, to def->finished in order; how many it
 * took. */
static long hand_on_all(const rs_batch_def *def, long offset, const rs_batch_result *results,
                        long n)
{
    for (long j = 0; j < n; j++)
        if (def->finished &&
            def->finished(def->finished_data, def->first + offset + j, &results[j]) != 0)
            return j;
    return n;
}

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

/* The jobs done from the first of a round of `count`, over every process: the blocks done
 * whole, and the start of the first that is not. dones: room for `size`. */
static long done_over_processes(long count, int size, long mine, long *dones)
{
    MPI_Allgather(&mine, 1, MPI_LONG, dones, 1, MPI_LONG, MPI_COMM_WORLD);
    long done = 0;
    for (int r = 0; r < size; r++) {
        long a = block_start(count, r, size), b = block_start(count, r + 1, size);
        done = a + dones[r];
        if (dones[r] < b - a) break;
    }
    return done;
}

/* Under mpirun: the jobs in rounds, a few per process and thread each; a round's jobs in
 * contiguous blocks, one per process, run, then gathered by every process (all take the same
 * decisions afterwards, as calibration needs) and handed on in order. So the rows stream out
 * round by round as they do from threads, and whether to stop (a signal on any process, a row
 * that could not be written) is agreed on between rounds: every process stops after the same
 * row. A job's result does not depend on which process ran it, so the output is the single
 * process's, byte for byte. */
static bool run_distributed(const rs_batch_def *def, rs_batch_result *results, long *done)
{
    int rank, size;
    if (!mpi_running(&rank, &size)) return false;
    int per_process = 2 * rs_batch_threads(def->threads);
    MPI_Allreduce(MPI_IN_PLACE, &per_process, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    long round = (long)per_process * size;
    int *counts = malloc((size_t)size * sizeof *counts);
    int *offsets = malloc((size_t)size * sizeof *offsets);
    long *dones = malloc((size_t)size * sizeof *dones);
    rs_batch_def mine = *def;   /* progress and rows once a round is gathered, not per job */
    mine.progress = NULL;
    mine.finished = NULL;
    *done = 0;
    int stop = !counts || !offsets || !dones;   /* agreed on: no process left waiting */
    MPI_Allreduce(MPI_IN_PLACE, &stop, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    for (long start = 0; !stop && start < def->count; start += round) {
        long n = def->count - start < round ? def->count - start : round;
        long lo = block_start(n, rank, size), hi = block_start(n, rank + 1, size);
        long mine_done = run_local(&mine, def->first + start + lo, hi - lo,
                                   results + start + lo, false);
        long round_done = done_over_processes(n, size, mine_done, dones);
        for (int r = 0; r < size; r++) {
            long a = block_start(n, r, size), b = block_start(n, r + 1, size);
            counts[r] = (int)((b - a) * (long)sizeof *results);
            offsets[r] = (int)(a * (long)sizeof *results);
        }
        MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, results + start, counts, offsets,
                       MPI_BYTE, MPI_COMM_WORLD);
        long handed = hand_on_all(def, start, results + start, round_done);
        MPI_Allreduce(MPI_IN_PLACE, &handed, 1, MPI_LONG, MPI_MIN, MPI_COMM_WORLD);
        *done = start + handed;
        stop = handed < n || stop_asked(def);
        MPI_Allreduce(MPI_IN_PLACE, &stop, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        if (rank == 0 && def->progress) def->progress(def->progress_data, *done, def->count);
    }
    free(counts);
    free(offsets);
    free(dones);
    return true;
}
#endif

long rs_batch_run(const rs_batch_def *def, rs_batch_result *results)
{
#ifdef ROLLSIM_WITH_MPI
    long done;
    if (run_distributed(def, results, &done)) return done;
#endif
    return run_local(def, def->first, def->count, results, true);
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
