/* Fixed-point text of a double, exactly as printf's "%.Nf" writes it, without printf: the
 * trajectory's rows are tens of thousands of numbers, and formatting them through the printf
 * machinery was most of `rollsim run --out`'s time (issue 10). */
#ifndef ROLLSIM_TOOLS_FIXED_FORMAT_H
#define ROLLSIM_TOOLS_FIXED_FORMAT_H

#include <stddef.h>

/* The most decimals rs_format_fixed takes, and the longest text it writes (with the NUL). */
#define RS_FIXED_MAX_DECIMALS 9
#define RS_FIXED_MAX_CHARS 352   /* "-" + 309 integer digits of DBL_MAX + "." + 9 + NUL, rounded up */

/* Writes value with `decimals` (0..RS_FIXED_MAX_DECIMALS) digits after the point into out (at
 * least RS_FIXED_MAX_CHARS bytes), NUL-terminated, the same characters as
 * snprintf(out, size, "%.*f", decimals, value) in the default rounding mode (the exact binary
 * value rounded half to even; "-" on every negative value, -0.0 and those rounding to zero
 * included). Returns the length. Values of magnitude RS_FIXED_EXACT_LIMIT or more, infinities
 * and NaN go to snprintf itself. */
#define RS_FIXED_EXACT_LIMIT 1e9
int rs_format_fixed(char *out, double value, int decimals);

#endif
