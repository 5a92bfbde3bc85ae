/* --set and --vary parsing: the input's first line is a --set assignment applied to the J2114
 * scenario (its vehicle included), the rest a --vary text and a Monte Carlo distribution.
 *
 * An assignment to a path the scenario reads is built into the scenario and validated like the
 * file's own (the vehicle and scenario builders); any other is set on the scenario's tree as
 * read once at start (its asked-for paths and used keys) and refused by the unknown-key check,
 * whose answer (the nearest valid paths) is the one a build would end with. So only the inputs
 * a build would read past the assignment pay for a build (the scenario target fuzzes the
 * builders themselves, from YAML). */
#include "tests/fuzz/fuzz_input.h"

#include <stdio.h>

#include "sim/base/config.h"
#include "sim/montecarlo.h"
#include "sim/scenario.h"
#include "tools/vary.h"

static rs_scenario_source *g_source;
static rs_config *g_read;          /* the source's tree after one read */
static rs_scenario *g_scenario;    /* one buffer for every build (70 kB) */

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    char err[512];
    g_scenario = malloc(sizeof *g_scenario);
    if (g_scenario == NULL ||
        rs_scenario_source_load(ROLLSIM_CONFIGS "/scenarios/j2114-ford-suv.yaml", NULL, 0,
                                &g_source, err, sizeof err) != 0 ||
        (g_read = rs_config_clone(rs_scenario_source_config(g_source))) == NULL ||
        rs_scenario_read(g_read, g_scenario, err, sizeof err) != 0)
        abort();   /* the fuzzer's own setup: not an input */
    return 0;
}

static void set_one(const char *assignment)
{
    char err[512], key[256];
    size_t key_length = strcspn(assignment, "=");
    snprintf(key, sizeof key, "%.*s", (int)key_length, assignment);
    rs_dimension dim;
    if (key_length < sizeof key && rs_config_path_dimension(g_read, key, &dim) >= 0) {
        rs_scenario_build(g_source, &assignment, 1, g_scenario, err, sizeof err);
        return;
    }
    rs_config *config = rs_config_clone(g_read);
    if (config != NULL && rs_config_set(config, assignment, err, sizeof err) == 0) {
        rs_config_reader reader = {.config = config};
        rs_config_check_unused(&reader);
    }
    rs_config_free(config);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (text == NULL) return 0;
    char *rest = strchr(text, '\n');
    if (rest != NULL) *rest++ = '\0';
    set_one(text);
    if (rest != NULL) {
        char err[512];
        rs_vary vary = {0};
        if (rs_vary_parse(rest, &vary, err, sizeof err) == 0) {
            char out[256];
            for (int i = 0; i < vary.count && i < 4; i++)
                rs_vary_assignment(&vary, i, out, sizeof out);
            rs_vary_free(&vary);
        }
        rs_distribution distribution;
        rs_parse_distribution(rest, &distribution, err, sizeof err);
        rs_parse_distribution_as(rest, RS_DIM_FORCE, &distribution, err, sizeof err);
    }
    free(text);
    return 0;
}
