/* Monte Carlo distributions, per-sample random numbers and outcome summaries (sim/montecarlo.h).
 *
 * The random numbers come from a counter-based stream per (seed, sample, variable) rather than
 * one generator per thread, so that no value depends on which thread or process drew it or on
 * what was drawn before it. A GSL generator type wraps the stream so the GSL samplers
 * (gsl_ran_gaussian, gsl_ran_flat) can use it; its state lives on the caller's stack. */
#include "sim/montecarlo.h"

#include <ctype.h>
#include <stdbool.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "sim/base/error.h"

#define MC_MAX_PARAMETERS 3
#define MC_PARAMETER_MAX 128
#define MC_MESSAGE_MAX 256
#define MC_EXPECTED "expected normal(mean, sd), uniform(lo, hi) or triangular(lo, mode, hi)"

typedef struct kind_info {
    const char *name;
    rs_distribution_kind kind;
    int parameter_count;
    const char *parameters[MC_MAX_PARAMETERS];
    const char *signature;
} kind_info;

static const kind_info k_kinds[] = {
    {"normal", RS_DIST_NORMAL, 2, {"mean", "sd", NULL}, "mean, sd"},
    {"uniform", RS_DIST_UNIFORM, 2, {"lo", "hi", NULL}, "lo, hi"},
    {"triangular", RS_DIST_TRIANGULAR, 3, {"lo", "mode", "hi"}, "lo, mode, hi"},
};

#define KIND_COUNT (sizeof k_kinds / sizeof k_kinds[0])

/* One parameter as typed: the dimensions it parses as and its SI value in each. A bare number is
 * dimensionless (RS_DIM_NONE alone); a bare zero is 0 in any unit, so it parses as every
 * dimension (ANY_DIMS). */
typedef struct parameter {
    char text[MC_PARAMETER_MAX];   /* trimmed */
    unsigned dims;                 /* bit d: a quantity of dimension d */
    double value[RS_DIM_COUNT];
} parameter;

#define DIM_BIT(d) (1u << (unsigned)(d))
#define ANY_DIMS (DIM_BIT(RS_DIM_COUNT) - 1u)

const char *rs_distribution_kind_name(rs_distribution_kind kind)
{
    for (size_t i = 0; i < KIND_COUNT; i++)
        if (k_kinds[i].kind == kind)
            return k_kinds[i].name;
    return "unknown";
}

static const char *skip_space(const char *s, const char *end)
{
    while (s < end && isspace((unsigned char)*s))
        s++;
    return s;
}

static const char *trim_end(const char *s, const char *end)
{
    while (end > s && isspace((unsigned char)end[-1]))
        end--;
    return end;
}

static const char *article(const char *noun)
{
    return noun[0] != '\0' && strchr("aeiou", noun[0]) != NULL ? "an" : "a";
}

/* "a mass or a force": the dimensions of a mask without RS_DIM_NONE. */
static void describe_dims(unsigned dims, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int d = RS_DIM_NONE + 1; d < RS_DIM_COUNT && used < n; d++) {
        if (!(dims & DIM_BIT(d)))
            continue;
        const char *name = rs_dimension_name((rs_dimension)d);
        int w = snprintf(buf + used, n - used, "%s%s %s", used ? " or " : "", article(name), name);
        if (w < 0)
            break;
        used += (size_t)w;
    }
}

/* Why text (trimmed, no valid quantity of any dimension) is not one; returns -1. */
static int describe_bad_parameter(const char *text, char *err, size_t errlen)
{
    char *stop = NULL;
    double number = strtod(text, &stop);

    if (stop == text)
        return rs_error(err, errlen, "'%s' is not a number", text);
    if (memchr(text, 'x', (size_t)(stop - text)) || memchr(text, 'X', (size_t)(stop - text)))
        return rs_error(err, errlen, "'%s' is not a decimal number", text);
    if (!isfinite(number))
        return rs_error(err, errlen, "'%s' is not a finite number", text);

    const char *end = text + strlen(text);
    const char *sym = skip_space(stop, end);
    const char *sym_end = sym;
    while (sym_end < end && !isspace((unsigned char)*sym_end))
        sym_end++;
    char symbol[MC_PARAMETER_MAX];
    snprintf(symbol, sizeof symbol, "%.*s", (int)(sym_end - sym), sym);
    if (isdigit((unsigned char)symbol[0]) || strchr(".+-", symbol[0]) != NULL)
        return rs_error(err, errlen, "'%s' is not a valid number", text);
    /* A known unit with something else wrong (junk after it, overflow): units.c says what. */
    for (int d = RS_DIM_NONE; d < RS_DIM_COUNT; d++)
        if (rs_unit_scale(symbol, (rs_dimension)d, NULL) == 0 &&
            rs_parse_quantity(text, (rs_dimension)d, NULL, err, errlen) != 0)
            return -1;
    return rs_error(err, errlen, "'%s': unknown unit '%s'", text, symbol);
}

/* The parameter [s, end): its dimensions and values, or a message without the parameter's name
 * ("is empty", "'abc' is not a number"). */
static int parse_parameter(const char *s, const char *end, parameter *p, char *err,
                           size_t errlen)
{
    s = skip_space(s, end);
    end = trim_end(s, end);
    if (s == end)
        return rs_error(err, errlen, "is empty");
    if ((size_t)(end - s) >= sizeof p->text)
        return rs_error(err, errlen, "'%.*s...' is too long", 20, s);
    snprintf(p->text, sizeof p->text, "%.*s", (int)(end - s), s);

    p->dims = 0;
    if (rs_parse_quantity(p->text, RS_DIM_NONE, &p->value[RS_DIM_NONE], NULL, 0) == 0) {
        p->dims = p->value[RS_DIM_NONE] == 0.0 ? ANY_DIMS : DIM_BIT(RS_DIM_NONE);
        return 0;   /* value[] is all zero for a zero */
    }
    for (int d = RS_DIM_NONE + 1; d < RS_DIM_COUNT; d++)
        if (rs_parse_quantity(p->text, (rs_dimension)d, &p->value[d], NULL, 0) == 0)
            p->dims |= DIM_BIT(d);
    return p->dims != 0 ? 0 : describe_bad_parameter(p->text, err, errlen);
}

/* The dimensions every parameter fits; an error if there are none, or if bare numbers and units
 * are mixed. A bare zero fits any (only zeros: dimensionless). */
static int common_dims(const char *text, const kind_info *k, const parameter *params,
                       unsigned *common, char *err, size_t errlen)
{
    const unsigned bare = DIM_BIT(RS_DIM_NONE);
    char have[128], before[128];
    int seen[MC_MAX_PARAMETERS], seen_count = 0;   /* the parameters that are not zeros */

    *common = ANY_DIMS;
    for (int i = 0; i < k->parameter_count; i++) {
        const parameter *p = &params[i];
        if (p->dims == ANY_DIMS)
            continue;
        if (seen_count == 0) {
            *common = p->dims;
            seen[seen_count++] = i;
            continue;
        }
        const parameter *first = &params[seen[0]];
        if ((p->dims == bare) != (*common == bare)) {
            const parameter *bare_one = p->dims == bare ? p : first;
            const parameter *unit_one = p->dims == bare ? first : p;
            int bare_index = p->dims == bare ? i : seen[0];
            int unit_index = p->dims == bare ? seen[0] : i;
            describe_dims(unit_one->dims, have, sizeof have);
            return rs_error(err, errlen,
                            "'%s': %s '%s' has no unit but %s '%s' is %s: give every parameter "
                            "a unit, or none",
                            text, k->parameters[bare_index], bare_one->text,
                            k->parameters[unit_index], unit_one->text, have);
        }
        if ((*common & p->dims) == 0) {
            describe_dims(p->dims, have, sizeof have);
            describe_dims(*common, before, sizeof before);
            if (seen_count == 1)
                return rs_error(err, errlen,
                                "'%s': %s '%s' is %s but %s '%s' is %s: every parameter needs "
                                "the same dimension",
                                text, k->parameters[i], p->text, have, k->parameters[seen[0]],
                                first->text, before);
            return rs_error(err, errlen,
                            "'%s': %s '%s' is %s but %s and %s are %s: every parameter needs "
                            "the same dimension",
                            text, k->parameters[i], p->text, have, k->parameters[seen[0]],
                            k->parameters[seen[1]], before);
        }
        *common &= p->dims;
        if (seen_count < MC_MAX_PARAMETERS)
            seen[seen_count++] = i;
    }
    if (seen_count == 0)
        *common = bare;
    return 0;
}

/* sd > 0, lo < hi, lo <= mode <= hi. */
static int check_parameters(const char *text, const rs_distribution *d, char *err, size_t errlen)
{
    switch (d->kind) {
    case RS_DIST_NORMAL:
        if (!(d->b > 0.0))
            return rs_error(err, errlen, "'%s': sd must be > 0", text);
        return 0;
    case RS_DIST_UNIFORM:
        if (!(d->a < d->b))
            return rs_error(err, errlen, "'%s': lo must be < hi", text);
        return 0;
    case RS_DIST_TRIANGULAR:
        if (!(d->a < d->c))
            return rs_error(err, errlen, "'%s': lo must be < hi", text);
        if (!(d->a <= d->b && d->b <= d->c))
            return rs_error(err, errlen, "'%s': mode must be within [lo, hi]", text);
        return 0;
    }
    return rs_error(err, errlen, "'%s': internal error: unknown distribution kind", text);
}

/* want == RS_DIM_COUNT: any dimension. */
static int parse_distribution(const char *text, rs_dimension want, rs_distribution *out,
                              char *err, size_t errlen)
{
    const char *s = text != NULL ? text : "";
    const char *end = s + strlen(s);
    const char *name = skip_space(s, end);
    const char *p = name;

    if ((int)want < 0 || (int)want > (int)RS_DIM_COUNT)
        return rs_error(err, errlen, "internal error: invalid dimension %d", (int)want);
    while (p < end && (isalpha((unsigned char)*p) || *p == '_'))
        p++;
    size_t name_len = (size_t)(p - name);
    const char *open = skip_space(p, end);
    if (name_len == 0 || open == end || *open != '(')
        return rs_error(err, errlen, "'%s' is not a distribution, " MC_EXPECTED, s);
    const char *close = trim_end(open, end) - 1;
    if (close <= open || *close != ')')
        return rs_error(err, errlen, "'%s': no ')' at the end, " MC_EXPECTED, s);

    const kind_info *k = NULL;
    for (size_t i = 0; i < KIND_COUNT; i++)
        if (strlen(k_kinds[i].name) == name_len && memcmp(k_kinds[i].name, name, name_len) == 0)
            k = &k_kinds[i];
    if (k == NULL)
        return rs_error(err, errlen, "'%s': unknown distribution '%.*s', " MC_EXPECTED, s,
                        (int)name_len, name);

    const char *inner = open + 1;
    int count = 0;
    if (skip_space(inner, close) != close) {
        count = 1;
        for (const char *c = inner; c < close; c++)
            count += *c == ',';
    }
    if (count != k->parameter_count)
        return rs_error(err, errlen, "'%s': %s takes %d parameters (%s), got %d", s, k->name,
                        k->parameter_count, k->signature, count);

    parameter params[MC_MAX_PARAMETERS];
    memset(params, 0, sizeof params);
    const char *start = inner;
    for (int i = 0; i < count; i++) {
        const char *stop = memchr(start, ',', (size_t)(close - start));
        if (stop == NULL)
            stop = close;
        char why[MC_MESSAGE_MAX];
        if (parse_parameter(start, stop, &params[i], why, sizeof why) != 0)
            return rs_error(err, errlen, "'%s': %s %s", s, k->parameters[i], why);
        start = stop + 1;
    }

    unsigned common;
    if (common_dims(s, k, params, &common, err, errlen) != 0)
        return -1;
    rs_dimension value_dim = RS_DIM_NONE;   /* the dimension the values are read in */
    if (common == DIM_BIT(RS_DIM_NONE) && want != RS_DIM_NONE && want != RS_DIM_COUNT) {
        bool all_zero = true;
        for (int i = 0; i < count; i++)
            all_zero = all_zero && params[i].value[RS_DIM_NONE] == 0.0;
        if (!all_zero)
            return rs_error(err, errlen, "'%s' has no unit, expected %s %s (%s)", s,
                            article(rs_dimension_name(want)), rs_dimension_name(want),
                            rs_dimension_units(want));
    }
    if (common != DIM_BIT(RS_DIM_NONE)) {
        char have[128];
        describe_dims(common, have, sizeof have);
        if (want == RS_DIM_NONE)
            return rs_error(err, errlen,
                            "'%s' is %s, expected bare numbers (dimensionless, no unit)", s, have);
        if (want != RS_DIM_COUNT && !(common & DIM_BIT(want)))
            return rs_error(err, errlen, "'%s' is %s, expected %s %s (%s)", s, have,
                            article(rs_dimension_name(want)), rs_dimension_name(want),
                            rs_dimension_units(want));
        int first = RS_DIM_NONE + 1;
        while (!(common & DIM_BIT(first)))
            first++;
        value_dim = want != RS_DIM_COUNT ? want : (rs_dimension)first;
    }

    rs_distribution d = {k->kind, 0.0, 0.0, 0.0, value_dim};
    double *slots[MC_MAX_PARAMETERS] = {&d.a, &d.b, &d.c};
    for (int i = 0; i < count; i++)
        *slots[i] = params[i].value[common == DIM_BIT(RS_DIM_NONE) ? RS_DIM_NONE : value_dim];
    if (want != RS_DIM_COUNT)
        d.dimension = want;
    if (check_parameters(s, &d, err, errlen) != 0)
        return -1;
    if (out != NULL)
        *out = d;
    return 0;
}

int rs_parse_distribution(const char *text, rs_distribution *d, char *err, size_t errlen)
{
    return parse_distribution(text, RS_DIM_COUNT, d, err, errlen);
}

int rs_parse_distribution_as(const char *text, rs_dimension dim, rs_distribution *d, char *err,
                             size_t errlen)
{
    if ((int)dim < 0 || (int)dim >= (int)RS_DIM_COUNT)
        return rs_error(err, errlen, "internal error: invalid dimension %d", (int)dim);
    return parse_distribution(text, dim, d, err, errlen);
}

/* ---- Random numbers: SplitMix64 (Steele, Lea & Flood 2014; Vigna's constants). ---- */

#define SPLITMIX_GAMMA UINT64_C(0x9e3779b97f4a7c15)

static uint64_t splitmix_mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
    return z ^ (z >> 31);
}

static uint64_t splitmix_hash(uint64_t z)
{
    return splitmix_mix(z + SPLITMIX_GAMMA);
}

typedef struct splitmix_state {
    uint64_t state;
} splitmix_state;

static uint64_t splitmix_next(void *vstate)
{
    splitmix_state *s = vstate;
    s->state += SPLITMIX_GAMMA;
    return splitmix_mix(s->state);
}

static void splitmix_set(void *vstate, unsigned long seed)
{
    ((splitmix_state *)vstate)->state = (uint64_t)seed;
}

static unsigned long splitmix_get(void *vstate)
{
    return (unsigned long)(splitmix_next(vstate) >> 32);
}

static double splitmix_get_double(void *vstate)
{
    return (double)(splitmix_next(vstate) >> 11) * 0x1.0p-53;
}

static const gsl_rng_type k_splitmix_type = {
    "rollsim-splitmix64", 0xffffffffUL, 0, sizeof(splitmix_state),
    splitmix_set,         splitmix_get, splitmix_get_double,
};

static double clamp(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

double rs_sample(const rs_distribution *d, unsigned long seed, long sample, int variable)
{
    if (d == NULL)
        return NAN;
    uint64_t key = splitmix_hash((uint64_t)seed);
    key = splitmix_hash(key ^ (uint64_t)sample);
    key = splitmix_hash(key ^ (uint64_t)(int64_t)variable);
    splitmix_state state = {key};
    gsl_rng rng = {&k_splitmix_type, &state};

    switch (d->kind) {
    case RS_DIST_NORMAL:
        return d->a + gsl_ran_gaussian(&rng, d->b);
    case RS_DIST_UNIFORM:
        return clamp(gsl_ran_flat(&rng, d->a, d->b), d->a, d->b);
    case RS_DIST_TRIANGULAR: {
        double lo = d->a, mode = d->b, hi = d->c;
        double u = gsl_rng_uniform(&rng);
        double x = u < (mode - lo) / (hi - lo) ? lo + sqrt(u * (hi - lo) * (mode - lo))
                                               : hi - sqrt((1.0 - u) * (hi - lo) * (hi - mode));
        return clamp(x, lo, hi);
    }
    }
    return NAN;
}

/* ---- Summaries ---- */

size_t rs_quantiles(const double *values, size_t n, const double *probabilities, size_t count,
                    double *quantiles, double *work)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (!isnan(values[i]))
            work[m++] = values[i];
    if (m > 0)
        gsl_sort(work, 1, m);
    for (size_t q = 0; q < count; q++) {
        double p = probabilities[q];
        quantiles[q] = m > 0 && p >= 0.0 && p <= 1.0
                           ? gsl_stats_quantile_from_sorted_data(work, 1, m, p)
                           : NAN;
    }
    return m;
}

size_t rs_count_values(const int *values, const bool *ok, size_t n, int max_value, size_t *counts)
{
    size_t total = 0;
    for (int v = 0; v <= max_value; v++)
        counts[v] = 0;
    for (size_t i = 0; i < n; i++) {
        if (ok != NULL && !ok[i])
            continue;
        total++;
        if (values[i] >= 0 && values[i] <= max_value)
            counts[values[i]]++;
    }
    return total;
}

/* Pearson's r of the pairs where neither value is NaN, in two passes without copying them.
 * sqrt(sxx * syy) rather than sqrt(sxx) * sqrt(syy): for identical x and y it is exactly sxy, so
 * identical ranks give a Spearman of exactly 1. */
double rs_pearson(const double *x, const double *y, size_t n)
{
    size_t m = 0;
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (isnan(x[i]) || isnan(y[i]))
            continue;
        mx += x[i];
        my += y[i];
        m++;
    }
    if (m < 2)
        return NAN;
    mx /= (double)m;
    my /= (double)m;
    double sxx = 0.0, syy = 0.0, sxy = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (isnan(x[i]) || isnan(y[i]))
            continue;
        double dx = x[i] - mx, dy = y[i] - my;
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    if (!(sxx > 0.0) || !(syy > 0.0))
        return NAN;
    double scale = sqrt(sxx * syy);
    if (!isfinite(scale) || scale == 0.0)   /* the product over- or underflowed */
        scale = sqrt(sxx) * sqrt(syy);
    return clamp(sxy / scale, -1.0, 1.0);
}

/* Replaces the sorted values a[0 .. m-1] by their ranks 1 .. m, ties by their mean rank. */
static void rank_sorted(double *a, size_t m)
{
    for (size_t i = 0; i < m;) {
        size_t j = i;
        while (j + 1 < m && a[j + 1] == a[i])
            j++;
        double rank = 0.5 * (double)(i + j) + 1.0;
        for (size_t t = i; t <= j; t++)
            a[t] = rank;
        i = j + 1;
    }
}

double rs_spearman(const double *x, const double *y, size_t n, double *work)
{
    double *rx = work, *ry = work + n;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (isnan(x[i]) || isnan(y[i]))
            continue;
        rx[m] = x[i];
        ry[m] = y[i];
        m++;
    }
    if (m < 2)
        return NAN;
    /* The order of the pairs does not matter to a correlation: sort by x carrying y, rank x,
     * then sort by y carrying x's ranks, rank y. */
    gsl_sort2(rx, 1, ry, 1, m);
    rank_sorted(rx, m);
    gsl_sort2(ry, 1, rx, 1, m);
    rank_sorted(ry, m);
    return rs_pearson(rx, ry, m);
}

/* a before b: larger |rho| first, NaN last, then the lower index. */
static bool ranks_before(const double *rho, size_t a, size_t b)
{
    bool nan_a = isnan(rho[a]), nan_b = isnan(rho[b]);
    if (nan_a != nan_b)
        return nan_b;
    if (!nan_a && fabs(rho[a]) != fabs(rho[b]))
        return fabs(rho[a]) > fabs(rho[b]);
    return a < b;
}

void rs_rank_by_spearman(const double *const *inputs, size_t input_count, const double *outcome,
                         size_t n, double *work, double *rho, size_t *order)
{
    for (size_t k = 0; k < input_count; k++) {
        rho[k] = rs_spearman(inputs[k], outcome, n, work);
        order[k] = k;
    }
    /* Insertion sort: a handful of inputs. */
    for (size_t i = 1; i < input_count; i++) {
        size_t moving = order[i], j = i;
        while (j > 0 && ranks_before(rho, moving, order[j - 1])) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = moving;
    }
}
