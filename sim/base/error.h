/* Error messages into a caller's buffer: the one way rollsim's functions report bad input. */
#ifndef ROLLSIM_SIM_BASE_ERROR_H
#define ROLLSIM_SIM_BASE_ERROR_H

#include <stdarg.h>
#include <stddef.h>

/* Formats into err (nothing when err is NULL or errlen 0) and returns -1, so a failing function
 * can end with `return rs_error(err, errlen, "...", ...);`. */
int rs_error(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
int rs_verror(char *err, size_t errlen, const char *fmt, va_list args)
    __attribute__((format(printf, 3, 0)));

#endif
