/* What the fuzz targets share: the input as a NUL-terminated string, and sinks for output. */
#ifndef ROLLSIM_TESTS_FUZZ_INPUT_H
#define ROLLSIM_TESTS_FUZZ_INPUT_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Inputs larger than this are skipped: the readers' own limits are tested by
 * tests/test_reliability.c, and a fuzzer's time is better spent on small inputs. */
#define FUZZ_MAX_INPUT (64 * 1024)

/* A malloc'ed copy of data with a NUL after it (NULL if too large or out of memory). */
static inline char *fuzz_text(const uint8_t *data, size_t size)
{
    if (size > FUZZ_MAX_INPUT) return NULL;
    char *text = malloc(size + 1);
    if (text == NULL) return NULL;
    memcpy(text, data, size);
    text[size] = '\0';
    return text;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerInitialize(int *argc, char ***argv);

#endif
