/* The outcome columns that sweep and Monte Carlo CSVs share, and the per-run status. */
#ifndef ROLLSIM_TOOLS_BATCH_OUTPUT_H
#define ROLLSIM_TOOLS_BATCH_OUTPUT_H

#include <stdio.h>

#include "sim/batch.h"

/* ",status,quarter_turns,rest_orientation,roll_distance_m,..." (with the leading comma). */
void rs_write_outcome_header(FILE *out);
/* The same columns for one run; a failed run has status "failed" and its reason at the end. */
void rs_write_outcome_row(FILE *out, const rs_batch_result *result);
/* The columns back (text from the comma that starts them to the end of the row, without its
 * newline), as the row has them: to 6 decimals, the peak roll rate to 3. 0, or -1 when they are
 * not outcome columns. */
int rs_read_outcome_row(const char *text, rs_batch_result *result);

#endif
