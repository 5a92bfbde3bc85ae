#include "tools/batch_stream.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tools/batch_output.h"
#include "tools/cli.h"
#include "tools/interrupts.h"

/* What a callback writes, as text (free it). */
static char *header_text(const rs_batch_table *table)
{
    char *text = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&text, &size);
    if (!f) return NULL;
    table->write_header(f, table->data);
    fclose(f);
    return text;
}

static char *inputs_text(const rs_batch_table *table, long row)
{
    char *text = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&text, &size);
    if (!f) return NULL;
    table->write_inputs(f, table->data, row);
    fclose(f);
    return text;
}

/* Row `row` of the partial file, its newline removed: this batch's inputs for it, then outcome
 * columns. */
static bool is_batch_row(const rs_batch_table *table, long row, const char *line,
                         rs_batch_result *result)
{
    char *inputs = inputs_text(table, row);
    if (!inputs) return false;
    size_t n = strlen(inputs);
    bool matches = strncmp(line, inputs, n) == 0 && rs_read_outcome_row(line + n, result) == 0;
    free(inputs);
    return matches;
}

/* As many lines as the header has (its names and its units), joined into *line: their length;
 * 0 when the file ends before them (nothing to resume), -1 out of memory. */
static ssize_t read_header_lines(FILE *f, const char *header, char **line, size_t *capacity)
{
    char *joined = NULL;
    size_t size = 0;
    FILE *out = open_memstream(&joined, &size);
    if (!out) return -1;
    bool whole = true;
    for (const char *p = header; *p && whole; p++) {
        if (*p != '\n') continue;
        ssize_t length = getline(line, capacity, f);
        whole = length > 0 && (*line)[length - 1] == '\n';
        if (whole) fwrite(*line, 1, (size_t)length, out);
    }
    fclose(out);
    free(*line);
    *line = joined;
    *capacity = size + 1;
    return whole ? (ssize_t)size : 0;
}

/* Reads the rows the partial file holds into results, counting them in s->kept, and the bytes
 * they and the header take (anything after: a row a crash cut short). 0, or -1 with
 * s->error. */
static int read_kept_rows(rs_batch_stream *s, const char *partial, rs_batch_result *results,
                          long *end_of_rows)
{
    *end_of_rows = 0;
    FILE *f = fopen(partial, "r");
    if (!f) {
        if (errno == ENOENT) return 0;   /* nothing to resume: the whole batch */
        snprintf(s->error, sizeof s->error, "%s: cannot read: %s", partial, strerror(errno));
        return -1;
    }
    char *header = header_text(s->table), *line = NULL;
    size_t capacity = 0;
    int status = 0;
    ssize_t length = header ? read_header_lines(f, header, &line, &capacity) : -1;
    int header_lines = 0;
    for (const char *p = header; p && *p; p++) header_lines += *p == '\n';
    if (length <= 0) {
        /* empty, or not even a whole header: start again */
    } else if (strcmp(line, header) != 0) {
        snprintf(s->error, sizeof s->error, "%s: its header is not this %s's (other --vary "
                 "keys or units?): run without --resume to start again", partial, s->command);
        status = -1;
    } else {
        *end_of_rows = (long)length;
        while (s->kept < s->table->rows && (length = getline(&line, &capacity, f)) > 0 &&
               line[length - 1] == '\n') {
            line[length - 1] = '\0';
            if (!is_batch_row(s->table, s->kept, line, &results[s->kept])) {
                snprintf(s->error, sizeof s->error, "%s: line %ld is not row %ld of this %s "
                         "(other values, seed or samples?): run without --resume to start "
                         "again", partial, s->kept + header_lines + 1, s->kept, s->command);
                status = -1;
                break;
            }
            s->kept++;
            *end_of_rows += (long)length;
        }
    }
    free(line);
    free(header);
    fclose(f);
    return status;
}

/* Under mpirun, a process other than the first: it writes nothing, but runs what the first
 * runs, so it reads the rows the first resumes from. */
static int open_secondary(rs_batch_stream *s, const char *path, bool resume,
                          rs_batch_result *results, FILE *err)
{
    s->rows = fopen("/dev/null", "w");
    if (!s->rows) return -1;
    s->owns_rows = true;
    char partial[RS_ATOMIC_PATH_MAX + 16];
    snprintf(partial, sizeof partial, "%s.partial", path);
    long end_of_rows;
    if (resume && read_kept_rows(s, partial, results, &end_of_rows) != 0) {
        fprintf(err, "rollsim %s: --resume: %s\n", s->command, s->error);
        return -1;
    }
    return 0;
}

/* The first process, or the only one: FILE.partial, locked, emptied or resumed. */
static int open_file(rs_batch_stream *s, const char *path, bool resume, rs_batch_result *results,
                     FILE *err)
{
    if (rs_atomic_open_partial(&s->file, path, resume, s->error, sizeof s->error) != 0) {
        fprintf(err, "rollsim %s: --out %s\n", s->command, s->error);
        return -1;
    }
    s->to_file = true;
    s->rows = s->file.stream;
    if (!resume || !s->file.temp_path[0]) return 0;   /* a device is written in place */
    long end_of_rows;
    if (read_kept_rows(s, s->file.temp_path, results, &end_of_rows) != 0) {
        fprintf(err, "rollsim %s: --resume: %s\n", s->command, s->error);
        rs_atomic_keep(&s->file, s->error, sizeof s->error);   /* left as it was */
        return -1;
    }
    if (ftruncate(fileno(s->rows), end_of_rows) != 0 || fseek(s->rows, 0, SEEK_END) != 0) {
        fprintf(err, "rollsim %s: --out %s: cannot write: %s\n", s->command,
                s->file.temp_path, strerror(errno));
        rs_atomic_keep(&s->file, s->error, sizeof s->error);
        return -1;
    }
    if (s->kept > 0)
        fprintf(err, "rollsim %s: resuming: %ld of %ld rows kept from %s\n", s->command, s->kept,
                s->table->rows, s->file.temp_path);
    return 0;
}

int rs_batch_stream_open(rs_batch_stream *s, const rs_batch_table *table, const char *command,
                         const char *path, bool resume, bool primary, FILE *out,
                         rs_batch_result *results, FILE *err)
{
    memset(s, 0, sizeof *s);
    s->table = table;
    s->command = command;
    s->rows = out;
    if (path && !primary) return open_secondary(s, path, resume, results, err);
    if (path && open_file(s, path, resume, results, err) != 0) return -1;
    s->written = s->kept;
    if (!s->rows || (s->to_file && ftell(s->rows) > 0)) return 0;   /* the header is there */
    table->write_header(s->rows, table->data);
    return 0;
}

int rs_batch_stream_row(void *data, long row, const rs_batch_result *result)
{
    rs_batch_stream *s = data;
    if (!s->rows) {   /* no output asked for */
        s->written++;
        return 0;
    }
    errno = 0;
    s->table->write_inputs(s->rows, s->table->data, row);
    rs_write_outcome_row(s->rows, result);
    fputc('\n', s->rows);
    /* Row by row, so that a kill keeps every finished row; a failed write stops the batch. */
    const char *name = s->to_file ? s->file.path : "standard output";
    if (!s->owns_rows && rs_check_stream(s->rows, name, s->error, sizeof s->error) != 0)
        return -1;
    s->written++;
    return 0;
}

int rs_batch_stream_close(rs_batch_stream *s, bool complete, FILE *err)
{
    char message[sizeof s->error];
    int status = 0;
    if (s->to_file) {
        status = complete ? rs_atomic_commit(&s->file, message, sizeof message)
                          : rs_atomic_keep(&s->file, message, sizeof message);
        if (status != 0 && err) fprintf(err, "rollsim %s: --out %s\n", s->command, message);
    } else if (s->owns_rows) {
        fclose(s->rows);
    }
    s->rows = NULL;
    return status;
}

int rs_batch_stream_run(rs_batch_stream *s, rs_batch_def *def, rs_batch_result *results,
                        FILE *err)
{
    def->first = s->kept;
    def->count = s->table->rows - s->kept;
    def->finished = rs_batch_stream_row;
    def->finished_data = s;
    def->stop = rs_interrupt_flag();
    rs_interrupts_catch();
    long done = rs_batch_run(def, results + s->kept);
    rs_interrupts_release();
    long rows = s->kept + done;
    bool complete = rows == s->table->rows;
    const char *where = s->to_file ? s->file.temp_path : s->rows ? "standard output" : NULL;
    char partial[sizeof s->file.temp_path];
    snprintf(partial, sizeof partial, "%s", where ? where : "");
    int signal_number = rs_interrupt_signal();
    if (!complete && s->error[0]) {   /* a row could not be written: that is the news */
        fprintf(err, "rollsim %s: %s\n", s->command, s->error);
        rs_batch_stream_close(s, false, NULL);
        return RS_EXIT_FAILURE;
    }
    if (rs_batch_stream_close(s, complete, err) != 0) return RS_EXIT_FAILURE;
    if (complete) return RS_EXIT_OK;
    if (s->owns_rows) return 128 + (signal_number ? signal_number : SIGINT);   /* the first
                                                         process of mpirun says it for all */
    if (where)
        fprintf(err, "rollsim %s: interrupted (%s): kept the %ld finished rows of %ld in %s",
                s->command, rs_interrupt_name(signal_number), rows, s->table->rows, partial);
    else
        fprintf(err, "rollsim %s: interrupted (%s) after %ld finished rows of %ld (no --out "
                "to keep them in)", s->command, rs_interrupt_name(signal_number), rows,
                s->table->rows);
    if (s->to_file) fprintf(err, "; the same command with --resume finishes it");
    fprintf(err, "\n");
    return 128 + (signal_number ? signal_number : SIGINT);
}
