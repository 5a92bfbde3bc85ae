/* Calibration libraries (tools/calibration_library.h), read with the configuration reader. */
#include "tools/calibration_library.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim/base/config.h"

static const char *const role_names[] = {"calibration", "held_out", NULL};

const char *rs_library_role_name(rs_library_role role)
{
    return role_names[role == RS_LIBRARY_HELD_OUT ? 1 : 0];
}

void rs_library_free(rs_library *library)
{
    for (int i = 0; library->tests && i < library->count; i++) {
        rs_library_test *t = &library->tests[i];
        free(t->name);
        free(t->scenario);
        free(t->targets);
        free(t->source);
    }
    free(library->tests);
    library->tests = NULL;
    library->count = 0;
}

static char *copy_text(rs_config_reader *rd, const char *text)
{
    char *copy = strdup(text);
    if (!copy) rs_config_fail(rd, NULL, "out of memory");
    return copy;
}

/* The file a test names, relative to the library's directory (absolute paths as they are), which
 * must be readable: a missing scenario found now, not after the other tests' runs. */
static char *test_file(rs_config_reader *rd, const char *library_path, const rs_config_node *test,
                       const char *key)
{
    const rs_config_node *node = rs_config_get(rd, test, key, RS_CONFIG_SCALAR, true);
    if (!node) return NULL;
    const char *name = rs_config_scalar(node);
    if (name[0] == '\0') {
        rs_config_fail(rd, node, "expected a file name");
        return NULL;
    }
    const char *slash = strrchr(library_path, '/');
    int dir = name[0] == '/' || !slash ? 0 : (int)(slash - library_path) + 1;   /* with its '/' */
    size_t size = (size_t)dir + strlen(name) + 1;
    char *path = malloc(size);
    if (!path) {
        rs_config_fail(rd, NULL, "out of memory");
        return NULL;
    }
    snprintf(path, size, "%.*s%s", dir, library_path, name);
    if (access(path, R_OK) != 0) {
        rs_config_fail(rd, node, "cannot read %s: %s", path, strerror(errno));
        free(path);
        return NULL;
    }
    return path;
}

static void read_test(rs_config_reader *rd, const char *path, const rs_config_node *node,
                      rs_library_test *test)
{
    if (rs_config_type(node) != RS_CONFIG_MAP) {
        rs_config_fail(rd, node, "expected a test: a map of name, scenario, targets, role "
                                 "and source");
        return;
    }
    const char *name = rs_config_string(rd, node, "name", NULL, true);
    if (name && name[0] == '\0')
        rs_config_fail(rd, rs_config_get(rd, node, "name", RS_CONFIG_SCALAR, true),
                       "expected a name");
    if (rd->failed) return;
    test->name = copy_text(rd, name);
    test->scenario = test_file(rd, path, node, "scenario");
    test->targets = test_file(rd, path, node, "targets");
    test->role = (rs_library_role)rs_config_choice(rd, node, "role", role_names, 0, true);
    const char *source = rs_config_string(rd, node, "source", "", false);
    if (!rd->failed) test->source = copy_text(rd, source);
}

static void read_library(rs_config_reader *rd, const char *path, rs_library *library)
{
    const rs_config_node *tests = rs_config_get(rd, NULL, "tests", RS_CONFIG_SEQUENCE, true);
    if (!tests) return;
    int count = rs_config_length(tests);
    if (count == 0) {
        rs_config_fail(rd, tests, "expected at least one test (- name: ..., scenario: ..., "
                                  "targets: ..., role: calibration)");
        return;
    }
    library->tests = calloc((size_t)count, sizeof *library->tests);
    if (!library->tests) {
        rs_config_fail(rd, NULL, "out of memory");
        return;
    }
    int calibration = 0;
    for (int i = 0; i < count && !rd->failed; i++) {
        const rs_config_node *node = rs_config_item(tests, i);
        read_test(rd, path, node, &library->tests[i]);
        library->count = i + 1;   /* what rs_library_free frees */
        if (rd->failed) break;
        for (int j = 0; j < i; j++)
            if (strcmp(library->tests[j].name, library->tests[i].name) == 0)
                rs_config_fail(rd, rs_config_get(rd, node, "name", RS_CONFIG_SCALAR, true),
                               "'%s' names test %d too: names must be unique",
                               library->tests[i].name, j + 1);
        calibration += library->tests[i].role == RS_LIBRARY_CALIBRATION;
    }
    if (!rd->failed && calibration == 0)
        rs_config_fail(rd, tests, "no test has role: calibration, so nothing would be fitted");
}

int rs_library_read(const char *path, rs_library *library, char *err, size_t errlen)
{
    library->count = 0;
    library->tests = NULL;
    rs_config *config;
    if (rs_config_load(path, &config, err, errlen) != 0) return -1;
    rs_config_reader rd = {.config = config};
    const rs_config_node *root = rs_config_root(config);
    if (!root || rs_config_type(root) != RS_CONFIG_MAP)
        rs_config_fail(&rd, NULL, "expected a map with a 'tests' list");
    else
        read_library(&rd, path, library);
    rs_config_check_unused(&rd);
    int status = rd.failed ? -1 : 0;
    if (status != 0) {
        snprintf(err, errlen, "%s", rd.error);
        rs_library_free(library);
    }
    rs_config_free(config);
    return status;
}
