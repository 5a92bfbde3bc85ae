/* --set and --vary parsing: the input's first line is a --set assignment applied to the J2114
 * scenario (its vehicle included) and built; the rest is a --vary text and a Monte Carlo
 * distribution. Every value they reach is validated like the file's own. */
#include "tests/fuzz/fuzz_input.h"

#include "sim/montecarlo.h"
#include "sim/scenario.h"
#include "tools/vary.h"

static rs_scenario_source *g_source;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    char err[512];
    if (rs_scenario_source_load(ROLLSIM_CONFIGS "/scenarios/j2114-ford-suv.yaml", NULL, 0,
                                &g_source, err, sizeof err) != 0)
        abort();   /* the fuzzer's own setup: not an input */
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (text == NULL) return 0;
    char *rest = strchr(text, '\n');
    if (rest != NULL) *rest++ = '\0';
    char err[512];
    rs_scenario *scenario = malloc(sizeof *scenario);
    const char *assignment = text;
    if (scenario != NULL)
        rs_scenario_build(g_source, &assignment, 1, scenario, err, sizeof err);
    free(scenario);
    if (rest != NULL) {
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
