#include "tools/vary.h"

#include <ctype.h>
#include <stdbool.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/base/error.h"
#include "sim/base/units.h"

/* "25.5mph" or " 0.3 " into a number and the unit text after it (trimmed). */
static int split_value(const char *text, const char *end, double *number, char *unit,
                       size_t unit_size)
{
    while (text < end && isspace((unsigned char)*text)) text++;
    while (end > text && isspace((unsigned char)end[-1])) end--;
    char buf[64];
    size_t n = (size_t)(end - text);
    if (n == 0 || n >= sizeof buf) return -1;
    memcpy(buf, text, n);
    buf[n] = '\0';
    char *rest;
    errno = 0;
    *number = strtod(buf, &rest);
    if (rest == buf || errno != 0 || !isfinite(*number)) return -1;
    while (isspace((unsigned char)*rest)) rest++;
    if (strlen(rest) >= unit_size) return -1;
    snprintf(unit, unit_size, "%s", rest);
    return 0;
}

double rs_round_decimal(double x)
{
    char text[32];
    snprintf(text, sizeof text, "%.12g", x);
    return strtod(text, NULL);
}

static int parse_range(rs_vary *v, const char *values, char *err, size_t errlen)
{
    const char *c1 = strchr(values, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    double lo, hi;
    char lo_unit[RS_VARY_UNIT_MAX], hi_unit[RS_VARY_UNIT_MAX];
    char *end;
    long n = c2 ? strtol(c2 + 1, &end, 10) : 0;
    if (!c2 || *end != '\0' || split_value(values, c1, &lo, lo_unit, sizeof lo_unit) != 0 ||
        split_value(c1 + 1, c2, &hi, hi_unit, sizeof hi_unit) != 0)
        return rs_error(err, errlen, "--vary %s: '%s' is not LO:HI:N (e.g. 20mph:40mph:5)",
                        v->key, values);
    if (lo_unit[0] && hi_unit[0] && strcmp(lo_unit, hi_unit) != 0)
        return rs_error(err, errlen, "--vary %s: LO and HI have different units (%s, %s)",
                        v->key, lo_unit, hi_unit);
    if (lo > hi)
        return rs_error(err, errlen, "--vary %s: LO %g > HI %g", v->key, lo, hi);
    if (n < 1 || n > RS_VARY_MAX_VALUES || (n == 1 && lo != hi))
        return rs_error(err, errlen, "--vary %s: N must be 2 to %d (or 1 with LO = HI), got %ld",
                        v->key, RS_VARY_MAX_VALUES, n);
    snprintf(v->unit, sizeof v->unit, "%s", hi_unit[0] ? hi_unit : lo_unit);
    v->values = malloc((size_t)n * sizeof *v->values);
    if (!v->values) return rs_error(err, errlen, "out of memory");
    v->count = (int)n;
    for (long i = 0; i < n; i++)
        v->values[i] = rs_round_decimal(n == 1 ? lo : lo + (hi - lo) * (double)i / (double)(n - 1));
    return 0;
}

static int parse_list(rs_vary *v, const char *values, char *err, size_t errlen)
{
    int n = 1;
    for (const char *p = values; *p; p++) n += *p == ',';
    if (n > RS_VARY_MAX_VALUES)
        return rs_error(err, errlen, "--vary %s: more than %d values", v->key, RS_VARY_MAX_VALUES);
    v->values = malloc((size_t)n * sizeof *v->values);
    if (!v->values) return rs_error(err, errlen, "out of memory");
    const char *start = values;
    bool bare = false;   /* a bare non-zero value (a bare zero is 0 in any unit) */
    for (int i = 0; i < n; i++) {
        const char *comma = strchr(start, ',');
        const char *end = comma ? comma : start + strlen(start);
        char unit[RS_VARY_UNIT_MAX];
        if (split_value(start, end, &v->values[i], unit, sizeof unit) != 0)
            return rs_error(err, errlen, "--vary %s: value %d '%.*s' is not a number with an "
                            "optional unit", v->key, i + 1, (int)(end - start), start);
        if (!unit[0]) bare |= v->values[i] != 0.0;
        else if (!v->unit[0]) snprintf(v->unit, sizeof v->unit, "%s", unit);
        else if (strcmp(unit, v->unit) != 0)
            return rs_error(err, errlen, "--vary %s: values in different units ('%s', '%s'): "
                            "give all in one", v->key, v->unit, unit);
        if (bare && v->unit[0])
            return rs_error(err, errlen, "--vary %s: values with and without a unit (%s): give "
                            "all in one (a zero may stand bare)", v->key, v->unit);
        v->count = i + 1;
        start = end + 1;
    }
    return 0;
}

int rs_vary_parse(const char *text, rs_vary *v, char *err, size_t errlen)
{
    memset(v, 0, sizeof *v);
    const char *equals = strchr(text, '=');
    if (!equals || equals == text || equals[1] == '\0')
        return rs_error(err, errlen, "--vary '%s': expected KEY=LO:HI:N or KEY=v1,v2,...", text);
    size_t key_length = (size_t)(equals - text);
    if (key_length >= sizeof v->key)
        return rs_error(err, errlen, "--vary '%s': the key is too long", text);
    memcpy(v->key, text, key_length);
    v->key[key_length] = '\0';
    const char *values = equals + 1;
    int status = strchr(values, ':') ? parse_range(v, values, err, errlen)
                                      : parse_list(v, values, err, errlen);
    if (status != 0) rs_vary_free(v);
    return status;
}

void rs_vary_free(rs_vary *v)
{
    free(v->values);
    v->values = NULL;
    v->count = 0;
}

int rs_vary_check_units(const rs_vary *v, const rs_scenario_source *source, char *err,
                        size_t errlen)
{
    rs_dimension dim;
    if (rs_scenario_path_dimension(source, v->key, &dim) != 0) return 0;
    for (int i = 0; i < v->count; i++) {
        char text[RS_VARY_UNIT_MAX + 32];
        double si;
        snprintf(text, sizeof text, "%.12g%s", v->values[i], v->unit);
        if (rs_parse_quantity(text, dim, &si, err, errlen) != 0) return -1;
    }
    return 0;
}

void rs_vary_assignment(const rs_vary *v, int i, char *out, size_t size)
{
    snprintf(out, size, "%s=%.17g%s", v->key, v->values[i], v->unit);
}
