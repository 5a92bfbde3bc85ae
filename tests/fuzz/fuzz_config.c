/* The YAML config reader (sim/base/config.c): parse, clone, read a few keys, check for unknown
 * keys, apply a --set; whatever the text, an error or a config, never a crash or a leak. */
#include "tests/fuzz/fuzz_input.h"

#include "sim/base/config.h"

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
    rs_config *config = NULL;
    char err[512];
    if (rs_config_parse("fuzz.yaml", text, &config, err, sizeof err) == 0) {
        rs_config *copy = rs_config_clone(config);
        if (copy != NULL) {
            rs_config_set(copy, "settings.max_time=5s", err, sizeof err);
            rs_config_reader reader = {.config = copy};
            rs_config_string(&reader, NULL, "name", NULL, false);
            rs_config_quantity(&reader, NULL, "speed", RS_DIM_SPEED, 0.0, false);
            rs_config_integer(&reader, NULL, "count", 0, false, 0, 100);
            const rs_config_node *list = rs_config_get(&reader, NULL, "pieces",
                                                       RS_CONFIG_SEQUENCE, false);
            for (int i = 0; list != NULL && i < rs_config_length(list); i++)
                rs_config_node_quantity(&reader, rs_config_item(list, i), RS_DIM_LENGTH);
            rs_config_check_unused(&reader);
            rs_config_free(copy);
        }
        rs_config_free(config);
    }
    free(text);
    return 0;
}
