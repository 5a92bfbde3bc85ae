/* A batch run as a child process, to be interrupted once its FILE.partial holds a row
 * (tests/test_outputs.c with threads, tests/test_batch.c under mpirun). */
#ifndef ROLLSIM_TESTS_BATCH_CHILD_H
#define ROLLSIM_TESTS_BATCH_CHILD_H

#include <stdio.h>
#include <sys/types.h>
#include <time.h>

#include "tests/test_helpers.h"

#include <sys/wait.h>   /* after the test headers: it defines macros with common names */

/* Lines in a file (0 when it is missing). */
static inline long count_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    long lines = 0;
    for (int c; (c = fgetc(f)) != EOF;) lines += c == '\n';
    fclose(f);
    return lines;
}

/* Waits until `partial` holds the header (the names and the units) and a row: no sleeping for a
 * guessed time. Fails if the child ends first or no row comes within a minute. */
static inline void wait_for_a_row(pid_t child, const char *partial)
{
    const struct timespec tick = {0, 2000000};
    int status;
    for (int waited = 0; count_lines(partial) < 3; waited++) {
        if (waitpid(child, &status, WNOHANG) == child)
            fail_msg("the batch ended (status %d) before it wrote a row to %s", status, partial);
        if (waited > 60 * 500) fail_msg("no row in %s after a minute", partial);
        nanosleep(&tick, NULL);
    }
}

#endif
