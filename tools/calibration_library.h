/* Calibration libraries (rollsim calibrate --library): several tests, each a scenario and the
 * outcomes measured in it, that one parameter set is fitted to together. The file:
 *
 *   tests:
 *     - name: sae-2008-01-0178-ford-31mph
 *       scenario: sae-2008-01-0178-ford-31mph.yaml         # relative to the library file
 *       targets: sae-2008-01-0178-ford-31mph.targets.yaml  # as calibrate --targets (YAML or CSV)
 *       role: calibration                                  # calibration or held_out
 *       source: "SAE 2008-01-0178, test 1"                 # free text, optional
 *
 * Read with the configuration reader (sim/base/config.h), so a mistake is refused with the file,
 * the line and the key, an unknown key with the nearest valid ones. */
#ifndef ROLLSIM_TOOLS_CALIBRATION_LIBRARY_H
#define ROLLSIM_TOOLS_CALIBRATION_LIBRARY_H

#include <stdbool.h>
#include <stddef.h>

typedef enum rs_library_role { RS_LIBRARY_CALIBRATION = 0, RS_LIBRARY_HELD_OUT } rs_library_role;

typedef struct rs_library_test {
    char *name;
    char *scenario;        /* resolved against the library file's directory */
    char *targets;         /* likewise */
    char *source;          /* "" when not given */
    rs_library_role role;
} rs_library_test;

typedef struct rs_library {
    int count;
    rs_library_test *tests;   /* in the file's order */
} rs_library;

/* Reads the library at path: every test with a unique name, a readable scenario and targets file
 * and a role, at least one of them calibration. 0, or -1 with err "FILE:LINE: KEY: what" (and
 * *library empty). */
int rs_library_read(const char *path, rs_library *library, char *err, size_t errlen);
void rs_library_free(rs_library *library);

/* "calibration" or "held_out", as written in the file. */
const char *rs_library_role_name(rs_library_role role);

#endif
