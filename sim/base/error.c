#include "sim/base/error.h"

#include <stdio.h>

int rs_verror(char *err, size_t errlen, const char *fmt, va_list args)
{
    if (err != NULL && errlen > 0 && vsnprintf(err, errlen, fmt, args) < 0) err[0] = '\0';
    return -1;
}

int rs_error(char *err, size_t errlen, const char *fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    rs_verror(err, errlen, fmt, args);
    va_end(args);
    return -1;
}
