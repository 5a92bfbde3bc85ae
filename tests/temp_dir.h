/* A temporary directory for the files a test writes, made by a cmocka setup and removed, with
 * its files, by the teardown: cmocka_unit_test_setup_teardown(test, make_temp_dir,
 * remove_temp_dir), the directory then being *state. */
#ifndef ROLLSIM_TESTS_TEMP_DIR_H
#define ROLLSIM_TESTS_TEMP_DIR_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tests/test_helpers.h"

enum { TEMP_DIR_FILES = 8 };

typedef struct temp_dir {
    char path[64];
    char files[TEMP_DIR_FILES][192];
    int count;
} temp_dir;

static inline int make_temp_dir(void **state)
{
    temp_dir *dir = calloc(1, sizeof *dir);
    if (!dir) return -1;
    snprintf(dir->path, sizeof dir->path, "/tmp/rollsim-test-XXXXXX");
    if (!mkdtemp(dir->path)) {
        free(dir);
        return -1;
    }
    *state = dir;
    return 0;
}

static inline int remove_temp_dir(void **state)
{
    temp_dir *dir = *state;
    for (int i = 0; i < dir->count; i++) unlink(dir->files[i]);
    /* What rollsim keeps in a run directory (tools/run_dir.h), when the directory was one. */
    static const char *const run_dir_files[] = {".rollsim.lock", ".rollsim-manifest"};
    for (size_t i = 0; i < sizeof run_dir_files / sizeof *run_dir_files; i++) {
        char path[sizeof dir->path + 32];
        snprintf(path, sizeof path, "%s/%s", dir->path, run_dir_files[i]);
        unlink(path);
    }
    int status = rmdir(dir->path);
    free(dir);
    return status;
}

/* Writes `text` to `name` in the directory; returns its path. */
static inline const char *write_temp_file(temp_dir *dir, const char *name, const char *text)
{
    assert_true(dir->count < TEMP_DIR_FILES);
    char *path = dir->files[dir->count++];
    char joined[sizeof dir->files[0]];   /* not straight into dir: -Werror=restrict */
    snprintf(joined, sizeof joined, "%s/%s", dir->path, name);
    memcpy(path, joined, sizeof joined);
    FILE *file = fopen(path, "w");
    assert_non_null(file);
    fputs(text, file);
    fclose(file);
    return path;
}

#endif
