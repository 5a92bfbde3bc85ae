/* Sweep files (tools/sweep_file.h): read with the configuration reader, so that errors name the
 * file, the line and the key, and an unknown key is refused with the nearest valid ones. */
#include "tools/sweep_file.h"

#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/base/config.h"
#include "tools/options.h"

int rs_is_sweep_file(const char *path)
{
    rs_config *config;
    char err[512];
    if (rs_config_load(path, &config, err, sizeof err) != 0) return 0;
    const rs_config_node *root = rs_config_root(config);
    int found = 0;
    if (root && rs_config_type(root) == RS_CONFIG_MAP)
        for (int i = 0; i < rs_config_length(root) && !found; i++)
            found = strcmp(rs_config_key(root, i), "vary") == 0;
    rs_config_free(config);
    return found;
}

void rs_sweep_args_free(rs_sweep_args *args)
{
    for (int i = 0; i < args->argc; i++) free(args->argv[i]);
    args->argc = 0;
}

/* Appends a formatted argument; false (with the reader's error) when full or out of memory. */
static bool add_arg(rs_sweep_args *args, rs_config_reader *rd, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static bool add_arg(rs_sweep_args *args, rs_config_reader *rd, const char *fmt, ...)
{
    if (args->argc == RS_SWEEP_FILE_MAX_ARGS) {
        rs_config_fail(rd, NULL, "more than %d arguments", RS_SWEEP_FILE_MAX_ARGS);
        return false;
    }
    va_list ap;
    va_start(ap, fmt);
    int length = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *text = length >= 0 ? malloc((size_t)length + 1) : NULL;
    if (!text) {
        rs_config_fail(rd, NULL, "out of memory");
        return false;
    }
    va_start(ap, fmt);
    vsnprintf(text, (size_t)length + 1, fmt, ap);
    va_end(ap);
    args->argv[args->argc++] = text;
    return true;
}

/* Whether the command line gives --name (as "--name VALUE" or "--name=VALUE"). */
static bool given(int argc, char **argv, const char *name)
{
    size_t n = strlen(name);
    for (int i = 0; i < argc; i++)
        if (strncmp(argv[i], "--", 2) == 0 && strncmp(argv[i] + 2, name, n) == 0 &&
            (argv[i][2 + n] == '\0' || argv[i][2 + n] == '='))
            return true;
    return false;
}

/* A --vary value: "LO:HI:N" as written, or a list's items joined by commas. */
static bool vary_arg(rs_sweep_args *args, rs_config_reader *rd, const char *key,
                     const rs_config_node *value)
{
    if (rs_config_type(value) == RS_CONFIG_SCALAR)
        return add_arg(args, rd, "--vary") && add_arg(args, rd, "%s=%s", key,
                                                      rs_config_scalar(value));
    if (rs_config_type(value) != RS_CONFIG_SEQUENCE || rs_config_length(value) == 0) {
        rs_config_fail(rd, value, "expected LO:HI:N or a list of values");
        return false;
    }
    size_t size = strlen(key) + 2;
    for (int i = 0; i < rs_config_length(value); i++) {
        const rs_config_node *item = rs_config_item(value, i);
        if (rs_config_type(item) != RS_CONFIG_SCALAR) {
            rs_config_fail(rd, item, "expected a value (a number with its unit, or a name)");
            return false;
        }
        size += strlen(rs_config_scalar(item)) + 1;
    }
    char *joined = malloc(size);
    if (!joined) {
        rs_config_fail(rd, NULL, "out of memory");
        return false;
    }
    size_t used = (size_t)snprintf(joined, size, "%s=", key);
    for (int i = 0; i < rs_config_length(value); i++)
        used += (size_t)snprintf(joined + used, size - used, "%s%s", i ? "," : "",
                                 rs_config_scalar(rs_config_item(value, i)));
    bool ok = add_arg(args, rd, "--vary") && add_arg(args, rd, "%s", joined);
    free(joined);
    return ok;
}

static void read_file(const char *path, rs_config_reader *rd, int argc, char **argv,
                      rs_sweep_args *args)
{
    const char *scenario = rs_config_string(rd, NULL, "scenario", NULL, true);
    const rs_config_node *vary = rs_config_get(rd, NULL, "vary", RS_CONFIG_MAP, true);
    const rs_config_node *set = rs_config_get(rd, NULL, "set", RS_CONFIG_MAP, false);
    const char *out = rs_config_string(rd, NULL, "out", NULL, false);
    int threads = rs_config_integer(rd, NULL, "threads", -1, false, 0, RS_MAX_THREADS);
    if (rd->failed) return;
    if (rs_config_length(vary) == 0) {
        rs_config_fail(rd, vary, "expected at least one KEY: LO:HI:N or KEY: [values]");
        return;
    }
    /* The scenario, relative to the sweep file's directory. */
    const char *slash = strrchr(path, '/');
    if (scenario[0] == '/' || !slash) {
        if (!add_arg(args, rd, "%s", scenario)) return;
    } else if (!add_arg(args, rd, "%.*s/%s", (int)(slash - path), path, scenario)) {
        return;
    }
    for (int i = 0; i < rs_config_length(vary); i++)
        if (!vary_arg(args, rd, rs_config_key(vary, i), rs_config_value(vary, i))) return;
    for (int i = 0; set && i < rs_config_length(set); i++) {
        const rs_config_node *value = rs_config_value(set, i);
        if (rs_config_type(value) != RS_CONFIG_SCALAR) {
            rs_config_fail(rd, value, "expected a value, as for --set KEY=VALUE");
            return;
        }
        if (!add_arg(args, rd, "--set") ||
            !add_arg(args, rd, "%s=%s", rs_config_key(set, i), rs_config_scalar(value)))
            return;
    }
    if (out && !given(argc, argv, "out") &&
        !(add_arg(args, rd, "--out") && add_arg(args, rd, "%s", out)))
        return;
    if (threads >= 0 && !given(argc, argv, "threads") &&
        !(add_arg(args, rd, "--threads") && add_arg(args, rd, "%d", threads)))
        return;
    for (int i = 0; i < argc; i++)
        if (strcmp(argv[i], path) != 0 && !add_arg(args, rd, "%s", argv[i])) return;
}

int rs_sweep_file_args(const char *path, int argc, char **argv, rs_sweep_args *args, char *err,
                       size_t errlen)
{
    args->argc = 0;
    rs_config *config;
    if (rs_config_load(path, &config, err, errlen) != 0) return -1;
    rs_config_reader rd = {.config = config};
    read_file(path, &rd, argc, argv, args);
    /* The keys under vary and set are paths of the scenario, checked when it is built. */
    if (!rd.failed) {
        rs_config_mark_used((rs_config_node *)rs_config_get(&rd, NULL, "vary", RS_CONFIG_MAP,
                                                            false));
        const rs_config_node *set = rs_config_get(&rd, NULL, "set", RS_CONFIG_MAP, false);
        if (set) rs_config_mark_used((rs_config_node *)set);
        rs_config_check_unused(&rd);
    }
    int status = rd.failed ? -1 : 0;
    if (status != 0) {
        snprintf(err, errlen, "%s", rd.error);
        rs_sweep_args_free(args);
    }
    rs_config_free(config);
    return status;
}
