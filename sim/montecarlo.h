/* Monte Carlo: the distributions `--vary KEY=DIST` samples a scenario input from, the random
 * values of each sample, and the summaries of many outcomes.
 *
 * Pure functions on plain structs: no I/O, no allocation, no global or static mutable state, so
 * every function may run on any number of threads at once. Values are SI (sim/base/units.h).
 *
 * Distributions, as typed (spaces anywhere between the tokens; every parameter a quantity with an
 * unit, all of one dimension, or all bare numbers for a dimensionless key; a zero may stand bare,
 * "uniform(0, 2 m/s)"):
 *   normal(mean, sd)           sd > 0                     "normal(30mph, 1mph)"
 *   uniform(lo, hi)            lo < hi                    "uniform(0.1, 0.3)"
 *   triangular(lo, mode, hi)   lo < hi, lo <= mode <= hi  "triangular(20deg, 23deg, 26deg)"
 * A zero-width distribution (sd = 0, lo = hi) is refused, not taken as a fixed value: it is
 * almost always a typo, a fixed value belongs in the scenario or a --set, and an input that never
 * varies has no correlation with anything (rs_spearman would give NaN).
 *
 * Random numbers. Value k (the k-th varied input, from 0) of sample i (from 0) of a run with seed
 * S depends on (d, S, i, k) alone: not on the sample count, the thread count, the order samples
 * are run in or how they are split over MPI processes. With SplitMix64's constants, all
 * arithmetic on uint64_t (mod 2^64):
 *     mix(z) = z ^= z >> 30, z *= 0xbf58476d1ce4e5b9, z ^= z >> 27, z *= 0x94d049bb133111eb,
 *              z ^= z >> 31, giving z
 *     h(z)   = mix(z + 0x9e3779b97f4a7c15)
 *     key    = h(h(h(S) ^ i) ^ k)                   (S, i, k converted to uint64_t)
 *     w_j    = mix(key + j * 0x9e3779b97f4a7c15),  j = 1, 2, 3, ...
 * i.e. the words of SplitMix64 started at state `key`: a counter-based stream, 2^64 keys, no
 * state carried from one sample to the next. A GSL generator of type "rollsim-splitmix64" (on
 * the stack of rs_sample, nothing shared) hands them out in order: gsl_rng_uniform gives
 * u_j = (w_j >> 11) * 2^-53 in [0, 1), gsl_rng_get gives w_j >> 32. Then
 *   normal:     mean + gsl_ran_gaussian(r, sd): GSL's polar Box-Muller, x = 2 u_1 - 1,
 *               y = 2 u_2 - 1, redrawn (u_3, u_4, ...) while x^2 + y^2 > 1 or == 0, value
 *               mean + sd * y * sqrt(-2 ln(x^2 + y^2) / (x^2 + y^2))
 *   uniform:    gsl_ran_flat(r, lo, hi) = lo (1 - u_1) + hi u_1
 *   triangular: the inverse CDF at u = u_1: lo + sqrt(u (hi - lo)(mode - lo)) when
 *               u < (mode - lo) / (hi - lo), else hi - sqrt((1 - u)(hi - lo)(hi - mode))
 * uniform and triangular values are clamped to [lo, hi] against rounding.
 *
 * Summaries. A failed sample is NaN in a double array, or false in an `ok` mask beside an int
 * array (quarter_turns, rest orientations as small ints). Quantiles, probabilities and
 * correlations use only the ok samples (pairs where both values are ok). */
#ifndef ROLLSIM_SIM_MONTECARLO_H
#define ROLLSIM_SIM_MONTECARLO_H

#include <stdbool.h>
#include <stddef.h>

#include "sim/base/units.h"

typedef enum rs_distribution_kind {
    RS_DIST_NORMAL = 0,
    RS_DIST_UNIFORM,
    RS_DIST_TRIANGULAR
} rs_distribution_kind;

/* The parameters in SI: normal a = mean, b = sd; uniform a = lo, b = hi; triangular a = lo,
 * b = mode, c = hi. Unused parameters are 0. dimension is what the units said (RS_DIM_NONE when
 * all parameters are bare numbers: a dimensionless value). */
typedef struct rs_distribution {
    rs_distribution_kind kind;
    double a, b, c;
    rs_dimension dimension;
} rs_distribution;

/* "normal", "uniform", "triangular" ("unknown" for anything else). */
const char *rs_distribution_kind_name(rs_distribution_kind kind);

/* Parses a distribution of any dimension. 0, or -1 with a message in err that quotes the text
 * (unknown distribution, wrong parameter count, a parameter that is no quantity, NaN or
 * infinity, parameters of different dimensions, a bare number beside a unit, sd <= 0, lo >= hi,
 * mode outside [lo, hi]). *d is written only on success.
 * A unit of two dimensions takes the first that every parameter fits, in rs_dimension order:
 * "normal(4000lb, 100lb)" is a mass, "uniform(1g, 2m/s^2)" an acceleration. A caller that knows
 * the key's dimension should use rs_parse_distribution_as, which resolves lb and g by it. */
int rs_parse_distribution(const char *text, rs_distribution *d, char *err, size_t errlen);

/* The same for a key of dimension dim: units of another dimension are an error ("... is a
 * speed, expected a length (m, cm, mm, km, in, ft)"), and so are bare non-zero numbers for a
 * dimensional dim ("'normal(30, 1)' has no unit, expected a speed (...)"). On success
 * d->dimension is dim. */
int rs_parse_distribution_as(const char *text, rs_dimension dim, rs_distribution *d, char *err,
                             size_t errlen);

/* Value `variable` of sample `sample` of the run with `seed`, in SI (the scheme above). NaN if d
 * is NULL or of no known kind. */
double rs_sample(const rs_distribution *d, unsigned long seed, long sample, int variable);

/* Quantiles of the values that are not NaN, by linear interpolation between order statistics
 * (Hyndman & Fan type 7, R's default, gsl_stats_quantile_from_sorted_data): with the m ok values
 * sorted x_0 <= ... <= x_{m-1}, h = (m - 1) p, j = floor(h):
 *     Q(p) = x_j + (h - j) (x_{j+1} - x_j)     (Q(1) = x_{m-1}).
 * quantiles[q] is Q(probabilities[q]); NaN when no value is ok or the probability is outside
 * [0, 1]. work: room for n doubles, holding the sorted ok values afterwards. Returns m. */
size_t rs_quantiles(const double *values, size_t n, const double *probabilities, size_t count,
                    double *quantiles, double *work);

/* counts[v], v = 0 .. max_value: how many ok samples have the value v (ok NULL: every sample is
 * ok). Returns the number of ok samples, the denominator of each probability counts[v] / total.
 * An ok value outside 0 .. max_value is in the total but in no count. */
size_t rs_count_values(const int *values, const bool *ok, size_t n, int max_value, size_t *counts);

/* Pearson's correlation of the pairs (x[i], y[i]) where neither is NaN. NaN when fewer than two
 * such pairs or when x or y does not vary over them. */
double rs_pearson(const double *x, const double *y, size_t n);

/* Spearman's rank correlation of the same pairs: Pearson's of their ranks, tied values sharing
 * the mean of the ranks they span. NaN as rs_pearson. work: room for 2 n doubles. */
double rs_spearman(const double *x, const double *y, size_t n, double *work);

/* Sensitivity: rho[k] = rs_spearman(inputs[k], outcome) for the input_count inputs (each n
 * values), and order[0 .. input_count-1] the input indices by |rho| descending (a NaN rho last,
 * equal |rho| by index). work: room for 2 n doubles. */
void rs_rank_by_spearman(const double *const *inputs, size_t input_count, const double *outcome,
                         size_t n, double *work, double *rho, size_t *order);

#endif
