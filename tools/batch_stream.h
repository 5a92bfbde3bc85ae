/* The CSV of a sweep or a Monte Carlo, written as the batch goes: a row once it and every
 * earlier row are done (the same bytes for any thread count), into FILE.partial, flushed row by
 * row. A batch that completes renames FILE.partial to FILE; one interrupted leaves its finished
 * rows in FILE.partial (FILE, if there was one, untouched), and --resume continues from them: the
 * header and every kept row's inputs are checked against the batch, the rows kept as they are
 * and the rest run, so the final FILE is byte for byte an uninterrupted run's. Without --out
 * the rows go to standard output as they finish. */
#ifndef ROLLSIM_TOOLS_BATCH_STREAM_H
#define ROLLSIM_TOOLS_BATCH_STREAM_H

#include <stdbool.h>
#include <stdio.h>

#include "sim/batch.h"
#include "tools/atomic_file.h"

/* What the rows of a batch are: its header line (with the newline) and the input columns of
 * row i (without the outcome columns that follow them, nor a newline). */
typedef struct rs_batch_table {
    void (*write_header)(FILE *out, const void *data);
    void (*write_inputs)(FILE *out, const void *data, long row);
    const void *data;
    long rows;
} rs_batch_table;

typedef struct rs_batch_stream {
    const rs_batch_table *table;
    const char *command;             /* "sweep", for messages */
    rs_atomic_file file;             /* --out */
    bool to_file;
    FILE *rows;                      /* where the rows go */
    bool owns_rows;                  /* /dev/null of a secondary process */
    long kept;                       /* rows found in FILE.partial (--resume) */
    long written;                    /* rows in the output so far */
    char error[RS_ATOMIC_PATH_MAX + 128];   /* why a row could not be written */
} rs_batch_stream;

/* Opens the output: path (NULL: out, standard output, or no rows at all when out is NULL) with FILE.partial, refusing a second
 * writer; with resume, reads the rows FILE.partial has into results[0 .. kept - 1]. Under
 * mpirun a secondary process (!primary) reads but writes nothing. 0, or -1 after printing the
 * reason to err. */
int rs_batch_stream_open(rs_batch_stream *stream, const rs_batch_table *table,
                         const char *command, const char *path, bool resume, bool primary,
                         FILE *out, rs_batch_result *results, FILE *err);

/* An rs_batch_finished_fn (data: the stream): writes the row and flushes it; -1 when it cannot
 * (stream->error says why). */
int rs_batch_stream_row(void *stream, long row, const rs_batch_result *result);

/* Done writing. complete: every row is there, FILE.partial becomes FILE; otherwise FILE.partial
 * is kept with the rows written. 0, or -1 after printing the reason to err (unless NULL). */
int rs_batch_stream_close(rs_batch_stream *stream, bool complete, FILE *err);

/* Runs the batch of def (its source, job, threads and progress; the rows from stream->kept on)
 * into the stream, SIGINT and SIGTERM caught, results being the whole batch's, and closes the
 * stream. RS_EXIT_OK when every row is written; RS_EXIT_FAILURE when the output failed; 128 +
 * the signal when interrupted, after saying on err how many rows were kept and where. */
int rs_batch_stream_run(rs_batch_stream *stream, rs_batch_def *def, rs_batch_result *results,
                        FILE *err);

#endif
