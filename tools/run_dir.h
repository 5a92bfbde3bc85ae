/* A run directory (rollsim run --out DIR) holds one run's files. While a run writes it, it
 * holds DIR/.rollsim.lock (flock, not waiting: a second writer is refused). DIR/.rollsim-manifest
 * lists the files rollsim wrote there, one name a line; when a run has written its files, those
 * of the manifest it did not write again (the pictures of an earlier --plot, say) are removed.
 * Files rollsim did not write are never touched. */
#ifndef ROLLSIM_TOOLS_RUN_DIR_H
#define ROLLSIM_TOOLS_RUN_DIR_H

#include <stdbool.h>
#include <stdio.h>

#define RS_RUN_DIR_LOCK ".rollsim.lock"
#define RS_RUN_DIR_MANIFEST ".rollsim-manifest"

enum { RS_RUN_DIR_MAX_FILES = 64, RS_RUN_DIR_NAME_MAX = 256 };

typedef struct rs_file_names {
    int count;
    char name[RS_RUN_DIR_MAX_FILES][RS_RUN_DIR_NAME_MAX];
} rs_file_names;

typedef struct rs_run_dir {
    char path[4096];
    int lock_fd;
    rs_file_names earlier;   /* the manifest found */
    rs_file_names written;   /* by this run */
} rs_run_dir;

/* Makes the directory if it is missing, takes its lock and reads its manifest. 0, or -1 after
 * printing to err why (naming the command, the directory and the OS error). */
int rs_run_dir_open(rs_run_dir *dir, const char *path, const char *command, FILE *err);

/* Records a file written into the directory (a path in it, or a bare name). */
void rs_run_dir_wrote(rs_run_dir *dir, const char *path);

/* Writes the manifest and releases the lock. complete: this run wrote all it meant to, so the
 * manifest is its files and the earlier run's others are removed; otherwise the manifest keeps
 * both and nothing is removed. 0, or -1 after printing to err. */
int rs_run_dir_close(rs_run_dir *dir, bool complete, const char *command, FILE *err);

#endif
