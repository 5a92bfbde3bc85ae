/* The outcome columns that sweep and Monte Carlo CSVs share, and the per-run status. */
#ifndef ROLLSIM_TOOLS_BATCH_OUTPUT_H
#define ROLLSIM_TOOLS_BATCH_OUTPUT_H

#include <stdio.h>

#include "sim/batch.h"
#include "tools/csv_cells.h"

/* A batch CSV's input column: a --vary or --set key and the unit its values are in ("1" for
 * none). */
rs_csv_heading rs_batch_input_heading(const char *key, const char *unit);
/* The two header rows (csv_cells.h) of a batch CSV: the input columns ("sample", the keys),
 * then status, quarter_turns, rest_orientation, roll_distance, ... with their units (SI). */
void rs_write_batch_header(FILE *out, const rs_csv_heading *inputs, int input_count);
/* The same columns for one run; a failed run has status "failed" and its reason at the end. */
void rs_write_outcome_row(FILE *out, const rs_batch_result *result);
/* The columns back (text from the comma that starts them to the end of the row, without its
 * newline), as the row has them: to 6 decimals, the peak roll rate to 3. 0, or -1 when they are
 * not outcome columns. */
int rs_read_outcome_row(const char *text, rs_batch_result *result);

#endif
