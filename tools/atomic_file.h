/* An output file that is whole or absent: written to a temporary file beside it, flushed to the
 * disk, checked, and renamed over the old one only when complete. Every file rollsim writes
 * goes through here (docs/reliability.md, "Outputs and interrupts").
 *
 *   rs_atomic_file f;
 *   if (rs_atomic_open(&f, path, err, errlen) != 0) return -1;   (err names the file)
 *   fprintf(f.stream, ...);
 *   return rs_atomic_commit(&f, err, errlen);   (or rs_atomic_abandon(&f) on a failure)
 *
 * A path that exists and is not a regular file (/dev/null, /dev/stdout, a FIFO) is written in
 * place: there is nothing to rename over, and a device must never be replaced by a file. */
#ifndef ROLLSIM_TOOLS_ATOMIC_FILE_H
#define ROLLSIM_TOOLS_ATOMIC_FILE_H

#include <stdbool.h>
#include <stdio.h>

enum { RS_ATOMIC_PATH_MAX = 4096 };

typedef struct rs_atomic_file {
    FILE *stream;                        /* where to write; NULL after rs_atomic_open_path */
    char path[RS_ATOMIC_PATH_MAX];       /* the file being replaced */
    char temp_path[RS_ATOMIC_PATH_MAX];  /* beside it; "" when written in place */
} rs_atomic_file;

/* Creates a uniquely named temporary file beside path (".NAME.tmp-XXXXXX"), open for writing.
 * 0, or -1 with err naming path and the OS error. */
int rs_atomic_open(rs_atomic_file *file, const char *path, char *err, size_t errlen);

/* The same, for a writer that opens the file by its name (PLplot): the temporary file is made
 * and closed; write to file->temp_path (or to file->path when it is written in place). */
int rs_atomic_open_path(rs_atomic_file *file, const char *path, char *err, size_t errlen);

/* The temporary file of a batch that keeps its work: PATH.partial, locked against a second
 * writer (flock, not waiting), emptied unless `keep` (--resume), and positioned at its end.
 * -1 with err when it cannot be made or another process is writing it. */
int rs_atomic_open_partial(rs_atomic_file *file, const char *path, bool keep, char *err,
                           size_t errlen);

/* Flushes, fsyncs and closes the temporary file, checking every step, and renames it over
 * path. 0, or -1 with err naming the file and the OS error (the temporary file is removed and
 * the old file left as it was). */
int rs_atomic_commit(rs_atomic_file *file, char *err, size_t errlen);

/* Flushes, fsyncs and closes the temporary file and leaves it where it is (PATH.partial of an
 * interrupted batch). 0, or -1 with err. */
int rs_atomic_keep(rs_atomic_file *file, char *err, size_t errlen);

/* Closes and removes the temporary file: the old file is untouched. */
void rs_atomic_abandon(rs_atomic_file *file);

/* Flushes and checks a stream that is not a file of ours (standard output): 0, or -1 with err
 * naming it ("standard output") and the OS error (the flush's, or else errno as it was: clear
 * errno before the writes being checked). */
int rs_check_stream(FILE *stream, const char *name, char *err, size_t errlen);

#endif
