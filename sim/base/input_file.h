/* Opening an input file safely: a regular file only (a FIFO, a device or a directory is refused
 * before anything is read, and opening never blocks), no larger than a limit known beforehand. */
#ifndef ROLLSIM_SIM_BASE_INPUT_FILE_H
#define ROLLSIM_SIM_BASE_INPUT_FILE_H

#include <stddef.h>
#include <stdio.h>

/* The file open for reading ("rb"), or NULL with err naming the path and what was wrong: it
 * cannot be opened, is not a regular file, or is larger than max_bytes (limit_name, the
 * limit's name in docs/reliability.md, is named in the message). */
FILE *rs_open_regular_file(const char *path, long long max_bytes, const char *limit_name,
                           char *err, size_t errlen);

#endif
