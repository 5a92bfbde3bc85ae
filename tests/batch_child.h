/* A batch run as a child process, to be interrupted once its FILE.partial holds a row
 * (tests/test_outputs.c with threads, tests/test_batch.c under mpirun). */
#ifndef ROLLSIM_TESTS_BATCH_CHILD_H
#define ROLLSIM_TESTS_BATCH_CHILD_H

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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

/* The parent of process `pid` from /proc/PID/stat ("pid (comm) state ppid ..."; comm may hold
 * spaces and parentheses, so the fields are read after its last ')'), or -1. */
static inline pid_t parent_of(pid_t pid)
{
    char path[64], line[512];
    snprintf(path, sizeof path, "/proc/%ld/stat", (long)pid);
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    size_t n = fread(line, 1, sizeof line - 1, f);
    fclose(f);
    line[n] = '\0';
    const char *close = strrchr(line, ')');
    char state;
    long ppid;
    if (!close || sscanf(close + 1, " %c %ld", &state, &ppid) != 2) return -1;
    return (pid_t)ppid;
}

/* Sends `sig` to every child of `parent` (as mpirun forwards a signal to its ranks) and returns
 * how many there were. Signalling the ranks rather than mpirun leaves mpirun alive to relay what
 * they print on the way out; mpirun itself, once signalled, may exit before it has. */
static inline int signal_children(pid_t parent, int sig)
{
    DIR *proc = opendir("/proc");
    if (!proc) return 0;
    int signalled = 0;
    for (struct dirent *e; (e = readdir(proc));) {
        char *end;
        long pid = strtol(e->d_name, &end, 10);
        if (*end || pid <= 0 || parent_of((pid_t)pid) != parent) continue;
        signalled += kill((pid_t)pid, sig) == 0;
    }
    closedir(proc);
    return signalled;
}

#endif
