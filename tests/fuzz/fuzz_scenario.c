/* The vehicle, ground and scenario builders (sim/scenario.c, vehicle/, ground/) from a fuzzed
 * YAML scenario whose vehicle is written inline; a scenario that builds is run for a few steps,
 * so that ODE and libccd only ever see values of the domain (sim/base/domain.h). */
#include "tests/fuzz/fuzz_input.h"

#include "sim/base/config.h"
#include "sim/rollover.h"
#include "sim/scenario.h"

enum { FUZZ_RUN_STEPS = 24 };   /* enough to reach ODE and the ground; cheap enough to fuzz */

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    rs_sim_init();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (text == NULL) return 0;
    rs_config *config = NULL;
    char err[512];
    rs_scenario *scenario = malloc(sizeof *scenario);
    if (scenario != NULL && rs_config_parse("fuzz.yaml", text, &config, err, sizeof err) == 0 &&
        rs_scenario_read(config, scenario, err, sizeof err) == 0) {
        if (scenario->settings.max_steps > FUZZ_RUN_STEPS)
            scenario->settings.max_steps = FUZZ_RUN_STEPS;
        rs_run run = {.record_trajectory = true};
        rs_simulate(scenario, &run);
        rs_run_free(&run);
    }
    rs_config_free(config);
    free(scenario);
    free(text);
    return 0;
}
