/* The unit parser (sim/base/units.c): a quantity, a range and a unit system in every dimension. */
#include "tests/fuzz/fuzz_input.h"

#include <math.h>

#include "sim/base/units.h"

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fuzz_text(data, size);
    if (text == NULL) return 0;
    char err[300];
    for (int d = 0; d < RS_DIM_COUNT; d++) {
        double value, lo, hi, scale;
        /* A parsed value is finite: what every caller relies on. */
        if (rs_parse_quantity(text, (rs_dimension)d, &value, err, sizeof err) == 0 &&
            !isfinite(value))
            abort();
        if (rs_parse_range(text, (rs_dimension)d, &lo, &hi, err, sizeof err) == 0 &&
            !(isfinite(lo) && isfinite(hi)))
            abort();
        rs_unit_scale(text, (rs_dimension)d, &scale);
    }
    rs_unit_system system;
    rs_parse_unit_system(text, &system, err, sizeof err);
    free(text);
    return 0;
}
