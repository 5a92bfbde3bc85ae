/* The vehicle, ground and scenario builders (sim/scenario.c, vehicle/, ground/) from a fuzzed
 * YAML scenario whose vehicle is written inline; a scenario that builds is run for a few steps,
 * so that ODE and libccd only ever see values of the domain (sim/base/domain.h). */
#include "tests/fuzz/fuzz_input.h"

#include "sim/base/config.h"
#include "sim/rollover.h"
#include "sim/scenario.h"

enum { FUZZ_RUN_STEPS = 24 };   /* enough to reach ODE and the ground; cheap enough to fuzz */

/* One buffer for every input: a fresh 70 kB allocation each time costs the fuzzer more (page
 * faults under ASan's quarantine) than reading the scenario does. */
static rs_scenario *g_scenario;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    rs_sim_init();
    g_scenario = malloc(sizeof *g_scenario);
    if (g_scenario == NULL) abort();   /* the fuzzer's own setup */
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (text == NULL) return 0;
    rs_config *config = NULL;
    char err[512];
    rs_scenario *scenario = g_scenario;
    if (rs_config_parse("fuzz.yaml", text, &config, err, sizeof err) == 0 &&
        rs_scenario_read(config, scenario, err, sizeof err) == 0) {
        if (scenario->settings.max_steps > FUZZ_RUN_STEPS)
            scenario->settings.max_steps = FUZZ_RUN_STEPS;
        rs_run run = {.record_trajectory = true};
        rs_simulate(scenario, &run);
        rs_run_free(&run);
    }
    rs_config_free(config);
    free(text);
    return 0;
}
