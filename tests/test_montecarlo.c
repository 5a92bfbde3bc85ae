/* Monte Carlo (sim/montecarlo.h): distributions as typed, per-sample random values that depend on
 * (seed, sample, variable) alone, their statistics, and the outcome summaries against hand-computed
 * values. */
#include "sim/montecarlo.h"

#include <pthread.h>
#include <string.h>

#include <gsl/gsl_statistics_double.h>

#include "sim/base/units.h"
#include "tests/test_helpers.h"

#define STAT_SAMPLES 20000

static rs_distribution parse_ok(const char *text)
{
    rs_distribution d;
    char err[256] = "";
    if (rs_parse_distribution(text, &d, err, sizeof err) != 0) {
        print_error("rs_parse_distribution(\"%s\"): %s\n", text, err);
        fail();
    }
    return d;
}

static rs_distribution parse_as_ok(const char *text, rs_dimension dim)
{
    rs_distribution d;
    char err[256] = "";
    if (rs_parse_distribution_as(text, dim, &d, err, sizeof err) != 0) {
        print_error("rs_parse_distribution_as(\"%s\"): %s\n", text, err);
        fail();
    }
    return d;
}

/* The text fails to parse, *d is left alone, and the message quotes the text and holds every
 * fragment given (NULL-terminated). */
static void assert_parse_error(const char *text, rs_dimension dim, const char *fragment, ...)
{
    rs_distribution d = {RS_DIST_UNIFORM, -7.0, -7.0, -7.0, RS_DIM_TIME};
    char err[512] = "";
    int rc = dim == RS_DIM_COUNT ? rs_parse_distribution(text, &d, err, sizeof err)
                                 : rs_parse_distribution_as(text, dim, &d, err, sizeof err);
    if (rc != -1) {
        print_error("\"%s\" parsed, expected an error\n", text);
        fail();
    }
    assert_true(d.kind == RS_DIST_UNIFORM && d.a == -7.0 && d.b == -7.0 && d.c == -7.0 &&
                d.dimension == RS_DIM_TIME);
    char quoted[256];
    snprintf(quoted, sizeof quoted, "'%s'", text);
    if (strstr(err, quoted) == NULL) {
        print_error("message \"%s\" does not quote %s\n", err, quoted);
        fail();
    }
    va_list args;
    va_start(args, fragment);
    for (const char *f = fragment; f != NULL; f = va_arg(args, const char *)) {
        if (strstr(err, f) == NULL) {
            print_error("message \"%s\" lacks \"%s\"\n", err, f);
            va_end(args);
            fail();
        }
    }
    va_end(args);
}

static void test_parse_converts_to_si(void **state)
{
    (void)state;
    rs_distribution d = parse_ok("normal(30mph, 1mph)");
    assert_int_equal(d.kind, RS_DIST_NORMAL);
    assert_close(d.a, 13.4112, 1e-12);
    assert_close(d.b, 0.44704, 1e-12);
    assert_true(d.c == 0.0);
    assert_int_equal(d.dimension, RS_DIM_SPEED);

    d = parse_ok("uniform(0.1,0.3)");
    assert_int_equal(d.kind, RS_DIST_UNIFORM);
    assert_close(d.a, 0.1, 1e-15);
    assert_close(d.b, 0.3, 1e-15);
    assert_int_equal(d.dimension, RS_DIM_NONE);

    d = parse_ok("triangular(20deg,23deg,26deg)");
    assert_int_equal(d.kind, RS_DIST_TRIANGULAR);
    assert_close(d.a, 20.0 * DEGREE, 1e-15);
    assert_close(d.b, 23.0 * DEGREE, 1e-15);
    assert_close(d.c, 26.0 * DEGREE, 1e-15);
    assert_int_equal(d.dimension, RS_DIM_ANGLE);

    /* Spaces anywhere between tokens; different units of one dimension. */
    d = parse_ok("  normal ( 30 mph ,  1 mph )  ");
    assert_close(d.a, 30.0 * MPH, 1e-12);
    assert_close(d.b, 1.0 * MPH, 1e-12);
    d = parse_ok("uniform(30mph, 50km/h)");
    assert_int_equal(d.dimension, RS_DIM_SPEED);
    assert_close(d.a, 30.0 * MPH, 1e-12);
    assert_close(d.b, 50.0 / 3.6, 1e-12);
    d = parse_ok("triangular(-1, 0, 2.5e-1)");
    assert_close(d.a, -1.0, 0.0);
    assert_close(d.c, 0.25, 0.0);
    assert_int_equal(d.dimension, RS_DIM_NONE);

    /* The mode may sit at either end (a right triangle). */
    d = parse_ok("triangular(0in, 0in, 10in)");
    assert_close(d.b, 0.0, 0.0);
    assert_close(d.c, 10.0 * INCH, 1e-15);
    d = parse_ok("triangular(1ft, 2ft, 2ft)");
    assert_close(d.b, 2.0 * FOOT, 1e-15);
}

static void test_parse_units_of_two_dimensions(void **state)
{
    (void)state;
    /* lb is a mass and a force: on its own the first dimension wins; a key's dimension decides. */
    rs_distribution d = parse_ok("normal(4000lb, 100lb)");
    assert_int_equal(d.dimension, RS_DIM_MASS);
    assert_close(d.a, 4000.0 * POUND, 1e-9);
    d = parse_as_ok("normal(4000lb, 100lb)", RS_DIM_FORCE);
    assert_int_equal(d.dimension, RS_DIM_FORCE);
    assert_close(d.a, 4000.0 * POUND * RS_STANDARD_GRAVITY, 1e-9);
    assert_close(d.b, 100.0 * POUND * RS_STANDARD_GRAVITY, 1e-9);
    /* g is a mass and an acceleration; m/s^2 only an acceleration. */
    d = parse_ok("uniform(1g, 20m/s^2)");
    assert_int_equal(d.dimension, RS_DIM_ACCELERATION);
    assert_close(d.a, RS_STANDARD_GRAVITY, 1e-12);
    assert_close(d.b, 20.0, 0.0);
    d = parse_ok("uniform(1g, 2kg)");
    assert_int_equal(d.dimension, RS_DIM_MASS);
    assert_close(d.a, 0.001, 1e-15);
}

static void test_parse_as_a_key_dimension(void **state)
{
    (void)state;
    rs_distribution d = parse_as_ok("normal(30mph, 1mph)", RS_DIM_SPEED);
    assert_int_equal(d.dimension, RS_DIM_SPEED);
    assert_close(d.a, 13.4112, 1e-12);
    /* A dimensional key's numbers need a unit; a zero may stand bare. */
    assert_parse_error("uniform(12, 14)", RS_DIM_SPEED, "has no unit",
                       "expected a speed (m/s, km/h, kph, mph, ft/s)", NULL);
    d = parse_as_ok("uniform(0, 14 m/s)", RS_DIM_SPEED);
    assert_int_equal(d.dimension, RS_DIM_SPEED);
    assert_close(d.a, 0.0, 0.0);
    assert_close(d.b, 14.0, 0.0);
    d = parse_as_ok("triangular(-2mph, 0, 2mph)", RS_DIM_SPEED);
    assert_close(d.b, 0.0, 0.0);
    assert_close(d.c, 0.89408, 1e-12);
    d = parse_as_ok("uniform(0, 1)", RS_DIM_NONE);
    assert_close(d.b, 1.0, 0.0);
    d = parse_as_ok("uniform(0.1, 0.3)", RS_DIM_NONE);
    assert_int_equal(d.dimension, RS_DIM_NONE);

    assert_parse_error("normal(30mph, 1mph)", RS_DIM_LENGTH, "is a speed",
                       "expected a length (m, cm, mm, km, in, ft)", NULL);
    assert_parse_error("uniform(88deg, 109deg)", RS_DIM_NONE, "is an angle",
                       "expected bare numbers", NULL);
    assert_parse_error("normal(4000lb, 100lb)", RS_DIM_SPEED, "is a mass or a force",
                       "expected a speed", NULL);
}

static void test_parse_errors(void **state)
{
    (void)state;
    const rs_dimension any = RS_DIM_COUNT;
    /* Not a distribution at all, or an unknown one: the message lists the three. */
    assert_parse_error("gauss(1, 2)", any, "unknown distribution 'gauss'", "normal(mean, sd)",
                       "uniform(lo, hi)", "triangular(lo, mode, hi)", NULL);
    assert_parse_error("Normal(1, 2)", any, "unknown distribution 'Normal'", NULL);
    assert_parse_error("normal 1, 2", any, "is not a distribution", "normal(mean, sd)",
                       "uniform(lo, hi)", "triangular(lo, mode, hi)", NULL);
    assert_parse_error("", any, "is not a distribution", NULL);
    assert_parse_error("30mph", any, "is not a distribution", NULL);
    assert_parse_error("(1, 2)", any, "is not a distribution", NULL);
    assert_parse_error("normal(1, 2", any, "no ')' at the end", NULL);
    assert_parse_error("normal(1, 2) junk", any, "no ')' at the end", NULL);

    /* Parameter counts. */
    assert_parse_error("normal(1)", any, "normal takes 2 parameters (mean, sd), got 1", NULL);
    assert_parse_error("normal( )", any, "normal takes 2 parameters (mean, sd), got 0", NULL);
    assert_parse_error("uniform(1, 2, 3)", any, "uniform takes 2 parameters (lo, hi), got 3",
                       NULL);
    assert_parse_error("triangular(1, 2)", any,
                       "triangular takes 3 parameters (lo, mode, hi), got 2", NULL);
    assert_parse_error("triangular(1, 2, 3, 4)", any, "got 4", NULL);

    /* Parameters that are no quantity. */
    assert_parse_error("normal(, 1)", any, "mean is empty", NULL);
    assert_parse_error("normal(1, )", any, "sd is empty", NULL);
    assert_parse_error("normal(abc, 1)", any, "mean 'abc' is not a number", NULL);
    assert_parse_error("normal(nan, 1)", any, "mean 'nan' is not a finite number", NULL);
    assert_parse_error("uniform(0, inf)", any, "hi 'inf' is not a finite number", NULL);
    assert_parse_error("uniform(0mph, NaN mph)", any, "hi 'NaN mph' is not a finite number",
                       NULL);
    assert_parse_error("normal(1 furlong, 1)", any, "mean '1 furlong': unknown unit 'furlong'",
                       NULL);
    assert_parse_error("normal(30mph x, 1mph)", any, "mean '30mph x'", "unexpected 'x'", NULL);
    assert_parse_error("normal(0x10, 1)", any, "mean '0x10' is not a decimal number", NULL);
    assert_parse_error("normal(1.5.3, 1)", any, "mean '1.5.3' is not a valid number", NULL);
    assert_parse_error("normal(1e308km, 1km)", any, "mean '1e308km'", "out of range", NULL);

    /* Dimensions. */
    assert_parse_error("normal(30mph, 1m)", any,
                       "sd '1m' is a length but mean '30mph' is a speed",
                       "the same dimension", NULL);
    assert_parse_error("normal(30mph, 1)", any, "sd '1' has no unit but mean '30mph' is a speed",
                       "a unit, or none", NULL);
    assert_parse_error("normal(1, 1mph)", any, "mean '1' has no unit but sd '1mph' is a speed",
                       NULL);
    assert_parse_error("triangular(1lb, 2g, 3N)", any,
                       "hi '3N' is a force but lo and mode are a mass", NULL);

    /* Invalid parameters; a zero width is refused too. */
    assert_parse_error("normal(1, 0)", any, "sd must be > 0", NULL);
    assert_parse_error("normal(30mph, -1mph)", any, "sd must be > 0", NULL);
    assert_parse_error("uniform(2, 1)", any, "lo must be < hi", NULL);
    assert_parse_error("uniform(30mph, 30mph)", any, "lo must be < hi", NULL);
    assert_parse_error("uniform(1m, 99cm)", any, "lo must be < hi", NULL);
    assert_parse_error("triangular(1, 0, 2)", any, "mode must be within [lo, hi]", NULL);
    assert_parse_error("triangular(1, 3, 2)", any, "mode must be within [lo, hi]", NULL);
    assert_parse_error("triangular(2, 2, 1)", any, "lo must be < hi", NULL);
    assert_parse_error("triangular(1deg, 1deg, 1deg)", any, "lo must be < hi", NULL);
}

static void test_parse_error_buffers(void **state)
{
    (void)state;
    rs_distribution d;
    char err[12];
    memset(err, 'x', sizeof err);
    assert_int_equal(rs_parse_distribution("gauss(1, 2)", &d, err, sizeof err), -1);
    assert_true(memchr(err, '\0', sizeof err) != NULL);   /* truncated, terminated */
    assert_int_equal(rs_parse_distribution("gauss(1, 2)", &d, NULL, 0), -1);
    char msg[256] = "";
    assert_int_equal(rs_parse_distribution(NULL, &d, msg, sizeof msg), -1);
    assert_non_null(strstr(msg, "is not a distribution"));
    assert_int_equal(rs_parse_distribution_as("normal(1, 1)", RS_DIM_COUNT, &d, msg, sizeof msg),
                     -1);
    assert_non_null(strstr(msg, "invalid dimension"));
    assert_string_equal(rs_distribution_kind_name(RS_DIST_NORMAL), "normal");
    assert_string_equal(rs_distribution_kind_name(RS_DIST_UNIFORM), "uniform");
    assert_string_equal(rs_distribution_kind_name(RS_DIST_TRIANGULAR), "triangular");
}

/* ---- Sampling ---- */

static void test_sample_depends_on_its_arguments_alone(void **state)
{
    (void)state;
    rs_distribution d = parse_ok("normal(30mph, 1mph)");
    double v = rs_sample(&d, 42, 7, 1);
    assert_true(isfinite(v));
    assert_true(rs_sample(&d, 42, 7, 1) == v);
    assert_true(rs_sample(&d, 42, 8, 1) != v);    /* another sample */
    assert_true(rs_sample(&d, 42, 7, 0) != v);    /* another variable */
    assert_true(rs_sample(&d, 43, 7, 1) != v);    /* another seed */
    assert_true(rs_sample(&d, 42, 7, 2) != v);

    /* The first 100 samples of a 100-sample run are those of a 1000-sample run, and the order
     * the samples are drawn in (backwards, or interleaved as over 7 threads) does not matter. */
    double run100[100][3], run1000[1000][3], backwards[1000][3], strided[1000][3];
    for (long i = 0; i < 100; i++)
        for (int k = 0; k < 3; k++)
            run100[i][k] = rs_sample(&d, 2024, i, k);
    for (long i = 0; i < 1000; i++)
        for (int k = 0; k < 3; k++)
            run1000[i][k] = rs_sample(&d, 2024, i, k);
    for (long i = 999; i >= 0; i--)
        for (int k = 2; k >= 0; k--)
            backwards[i][k] = rs_sample(&d, 2024, i, k);
    for (long worker = 0; worker < 7; worker++)
        for (long i = worker; i < 1000; i += 7)
            for (int k = 0; k < 3; k++)
                strided[i][k] = rs_sample(&d, 2024, i, k);
    assert_memory_equal(run100, run1000, sizeof run100);
    assert_memory_equal(run1000, backwards, sizeof run1000);
    assert_memory_equal(run1000, strided, sizeof run1000);

    /* No two values of the run are equal (a shared or badly mixed stream would repeat). */
    for (long i = 1; i < 1000; i++)
        for (int k = 0; k < 3; k++)
            assert_true(run1000[i][k] != run1000[i - 1][k] &&
                        run1000[i][k] != run1000[i][(k + 1) % 3]);

    rs_distribution bad = d;
    bad.kind = (rs_distribution_kind)99;
    assert_true(isnan(rs_sample(&bad, 1, 1, 1)));
    assert_true(isnan(rs_sample(NULL, 1, 1, 1)));
}

/* The scheme of sim/montecarlo.h, written out again from the header's description. */
static uint64_t doc_mix(uint64_t z)
{
    z ^= z >> 30;
    z *= 0xbf58476d1ce4e5b9u;
    z ^= z >> 27;
    z *= 0x94d049bb133111ebu;
    z ^= z >> 31;
    return z;
}

static uint64_t doc_h(uint64_t z)
{
    return doc_mix(z + 0x9e3779b97f4a7c15u);
}

typedef struct doc_stream {
    uint64_t key;
    uint64_t j;
} doc_stream;

static doc_stream doc_stream_of(uint64_t seed, uint64_t sample, uint64_t variable)
{
    return (doc_stream){doc_h(doc_h(doc_h(seed) ^ sample) ^ variable), 0};
}

static double doc_uniform(doc_stream *s)
{
    s->j++;
    uint64_t w = doc_mix(s->key + s->j * 0x9e3779b97f4a7c15u);
    return (double)(w >> 11) * 0x1.0p-53;
}

static void test_sample_follows_the_documented_scheme(void **state)
{
    (void)state;
    rs_distribution unit = parse_ok("uniform(0, 1)");
    rs_distribution flat = parse_ok("uniform(2, 5)");
    rs_distribution tri = parse_ok("triangular(1, 2, 5)");
    rs_distribution normal = parse_ok("normal(3, 0.5)");
    const unsigned long seeds[] = {0, 1, 42, 0xffffffffUL, 123456789012UL};
    for (size_t s = 0; s < sizeof seeds / sizeof seeds[0]; s++) {
        for (long i = 0; i < 200; i++) {
            for (int k = 0; k < 3; k++) {
                doc_stream st = doc_stream_of(seeds[s], (uint64_t)i, (uint64_t)k);
                double u = doc_uniform(&st);
                assert_true(rs_sample(&unit, seeds[s], i, k) == u);
                assert_true(rs_sample(&flat, seeds[s], i, k) == 2.0 * (1.0 - u) + 5.0 * u);
                double t = u < (2.0 - 1.0) / (5.0 - 1.0) ? 1.0 + sqrt(u * 4.0 * 1.0)
                                                         : 5.0 - sqrt((1.0 - u) * 4.0 * 3.0);
                assert_true(rs_sample(&tri, seeds[s], i, k) == t);

                st = doc_stream_of(seeds[s], (uint64_t)i, (uint64_t)k);
                double x, y, r2;
                do {
                    x = -1 + 2 * doc_uniform(&st);
                    y = -1 + 2 * doc_uniform(&st);
                    r2 = x * x + y * y;
                } while (r2 > 1.0 || r2 == 0);
                assert_true(rs_sample(&normal, seeds[s], i, k) ==
                            3.0 + 0.5 * y * sqrt(-2.0 * log(r2) / r2));
            }
        }
    }
}

typedef struct thread_job {
    const rs_distribution *d;
    int worker, workers;
    double *values;   /* [1000][3] */
} thread_job;

static void *sample_share(void *arg)
{
    thread_job *job = arg;
    for (long i = 999 - job->worker; i >= 0; i -= job->workers)
        for (int k = 0; k < 3; k++)
            job->values[i * 3 + k] = rs_sample(job->d, 77, i, k);
    return NULL;
}

static void test_sample_on_threads(void **state)
{
    (void)state;
    rs_distribution d = parse_ok("triangular(20deg, 23deg, 26deg)");
    static double serial[1000 * 3], threaded[1000 * 3];
    for (long i = 0; i < 1000; i++)
        for (int k = 0; k < 3; k++)
            serial[i * 3 + k] = rs_sample(&d, 77, i, k);
    enum { WORKERS = 4 };
    pthread_t threads[WORKERS];
    thread_job jobs[WORKERS];
    for (int w = 0; w < WORKERS; w++) {
        jobs[w] = (thread_job){&d, w, WORKERS, threaded};
        assert_int_equal(pthread_create(&threads[w], NULL, sample_share, &jobs[w]), 0);
    }
    for (int w = 0; w < WORKERS; w++)
        assert_int_equal(pthread_join(threads[w], NULL), 0);
    assert_memory_equal(serial, threaded, sizeof serial);
}

/* STAT_SAMPLES values of variable k of d. */
static void draw(const rs_distribution *d, unsigned long seed, int k, double *out)
{
    for (long i = 0; i < STAT_SAMPLES; i++)
        out[i] = rs_sample(d, seed, i, k);
}

static double fraction_below(const double *v, size_t n, double limit)
{
    size_t below = 0;
    for (size_t i = 0; i < n; i++)
        below += v[i] < limit;
    return (double)below / (double)n;
}

/* A fraction of STAT_SAMPLES within 3 binomial standard errors of p. */
static void assert_fraction(double fraction, double p)
{
    assert_close(fraction, p, 3.0 * sqrt(p * (1.0 - p) / STAT_SAMPLES));
}

static void test_normal_statistics(void **state)
{
    (void)state;
    static double v[STAT_SAMPLES];
    rs_distribution d = parse_ok("normal(30mph, 1mph)");
    draw(&d, 1, 0, v);
    double mean = gsl_stats_mean(v, 1, STAT_SAMPLES);
    double sd = gsl_stats_sd(v, 1, STAT_SAMPLES);
    assert_close(mean, d.a, 3.0 * d.b / sqrt(STAT_SAMPLES));
    assert_close(sd, d.b, 3.0 * d.b / sqrt(2.0 * (STAT_SAMPLES - 1)));
    /* The shape: 68.27 % within one sd, 15.87 % below mean - sd. */
    assert_fraction(fraction_below(v, STAT_SAMPLES, d.a + d.b) -
                        fraction_below(v, STAT_SAMPLES, d.a - d.b), 0.682689);
    assert_fraction(fraction_below(v, STAT_SAMPLES, d.a - d.b), 0.158655);
}

static void test_uniform_statistics(void **state)
{
    (void)state;
    static double v[STAT_SAMPLES];
    rs_distribution d = parse_ok("uniform(0.1, 0.3)");
    draw(&d, 2, 3, v);
    for (size_t i = 0; i < STAT_SAMPLES; i++)
        assert_true(v[i] >= 0.1 && v[i] <= 0.3);
    double width = 0.3 - 0.1;
    assert_close(gsl_stats_mean(v, 1, STAT_SAMPLES), 0.2, 3.0 * width / sqrt(12.0 * STAT_SAMPLES));
    assert_fraction(fraction_below(v, STAT_SAMPLES, 0.15), 0.25);
    assert_fraction(fraction_below(v, STAT_SAMPLES, 0.29), 0.95);
}

static void check_triangular(const char *text, unsigned long seed)
{
    static double v[STAT_SAMPLES];
    rs_distribution d = parse_ok(text);
    double lo = d.a, mode = d.b, hi = d.c;
    draw(&d, seed, 0, v);
    for (size_t i = 0; i < STAT_SAMPLES; i++)
        assert_true(v[i] >= lo && v[i] <= hi);
    double var = (lo * lo + mode * mode + hi * hi - lo * mode - lo * hi - mode * hi) / 18.0;
    assert_close(gsl_stats_mean(v, 1, STAT_SAMPLES), (lo + mode + hi) / 3.0,
                 3.0 * sqrt(var / STAT_SAMPLES));
    assert_close(gsl_stats_variance(v, 1, STAT_SAMPLES), var, 0.05 * var);
    /* The CDF at the mode is (mode - lo) / (hi - lo); at the midpoint of [lo, mode] a quarter of
     * that. */
    double at_mode = (mode - lo) / (hi - lo);
    assert_fraction(fraction_below(v, STAT_SAMPLES, mode), at_mode);
    assert_fraction(fraction_below(v, STAT_SAMPLES, 0.5 * (lo + mode)), 0.25 * at_mode);
}

static void test_triangular_statistics(void **state)
{
    (void)state;
    check_triangular("triangular(20deg, 23deg, 26deg)", 3);
    check_triangular("triangular(0, 1, 4)", 4);
    check_triangular("triangular(0, 0, 1)", 5);   /* mode at lo */
    check_triangular("triangular(0, 1, 1)", 6);   /* mode at hi */
}

/* ---- Summaries ---- */

static void test_quantiles(void **state)
{
    (void)state;
    /* Type 7 on the ok values sorted {1, 2, 4, 9, 16, 25} (m = 6, h = 5 p):
     * p = 0.05: h = 0.25, 1 + 0.25 * (2 - 1) = 1.25      p = 0.25: h = 1.25, 2 + 0.25 * 2 = 2.5
     * p = 0.50: h = 2.5, 4 + 0.5 * 5 = 6.5               p = 0.75: h = 3.75, 9 + 0.75 * 7 = 14.25
     * p = 0.95: h = 4.75, 16 + 0.75 * 9 = 22.75          p = 0 and 1: 1 and 25. */
    const double values[] = {16, NAN, 4, 1, 25, NAN, 9, 2};
    const double p[] = {0.05, 0.25, 0.5, 0.75, 0.95, 0.0, 1.0, -0.1, 1.5, NAN};
    const double expected[] = {1.25, 2.5, 6.5, 14.25, 22.75, 1, 25};
    double q[10], work[8];
    assert_int_equal(rs_quantiles(values, 8, p, 10, q, work), 6);
    for (int i = 0; i < 7; i++)
        assert_close(q[i], expected[i], 1e-12);
    for (int i = 7; i < 10; i++)
        assert_true(isnan(q[i]));
    const double sorted[] = {1, 2, 4, 9, 16, 25};
    assert_memory_equal(work, sorted, sizeof sorted);

    /* One ok value is every quantile; none gives NaN. */
    const double one[] = {NAN, 3.5, NAN};
    assert_int_equal(rs_quantiles(one, 3, p, 5, q, work), 1);
    for (int i = 0; i < 5; i++)
        assert_close(q[i], 3.5, 0.0);
    const double none[] = {NAN, NAN};
    assert_int_equal(rs_quantiles(none, 2, p, 5, q, work), 0);
    for (int i = 0; i < 5; i++)
        assert_true(isnan(q[i]));
    assert_int_equal(rs_quantiles(none, 0, p, 5, q, work), 0);
}

static void test_count_values(void **state)
{
    (void)state;
    /* quarter_turns of 8 samples, the third failed; 7 and -1 lie outside 0..4. */
    const int turns[] = {0, 2, 2, 4, 1, 2, 7, -1};
    const bool ok[] = {true, true, false, true, true, true, true, true};
    size_t counts[5];
    assert_int_equal(rs_count_values(turns, ok, 8, 4, counts), 7);
    const size_t expected[] = {1, 1, 2, 0, 1};
    assert_memory_equal(counts, expected, sizeof expected);
    assert_close((double)counts[2] / 7.0, 2.0 / 7.0, 0.0);

    assert_int_equal(rs_count_values(turns, NULL, 8, 4, counts), 8);
    const size_t all[] = {1, 1, 3, 0, 1};
    assert_memory_equal(counts, all, sizeof all);

    /* Rest orientations as small ints, a wider range than occurs. */
    const int rest[] = {1, 1, 3, 0};
    size_t rest_counts[6];
    assert_int_equal(rs_count_values(rest, NULL, 4, 5, rest_counts), 4);
    const size_t rest_expected[] = {1, 2, 0, 1, 0, 0};
    assert_memory_equal(rest_counts, rest_expected, sizeof rest_expected);

    const bool none_ok[] = {false, false, false, false};
    assert_int_equal(rs_count_values(rest, none_ok, 4, 5, rest_counts), 0);
    for (int v = 0; v <= 5; v++)
        assert_int_equal(rest_counts[v], 0);
}

static void test_pearson(void **state)
{
    (void)state;
    static double x[STAT_SAMPLES], y[STAT_SAMPLES];
    rs_distribution d = parse_ok("normal(0, 1)");
    draw(&d, 9, 0, x);
    draw(&d, 9, 1, y);   /* another variable of the same samples: independent */
    assert_close(rs_pearson(x, y, STAT_SAMPLES), 0.0, 0.05);

    for (size_t i = 0; i < STAT_SAMPLES; i++)
        y[i] = 2.0 * x[i] + 1.0;
    assert_close(rs_pearson(x, y, STAT_SAMPLES), 1.0, 1e-12);
    for (size_t i = 0; i < STAT_SAMPLES; i++)
        y[i] = -0.5 * x[i] + 3.0;
    assert_close(rs_pearson(x, y, STAT_SAMPLES), -1.0, 1e-12);

    /* NaN pairs are left out: the pairs (1,2) (2,4) (3,5) (4,4), by hand: means 2.5 and 3.75,
     * sxy = 3.5, sxx = 5, syy = 4.75, r = 3.5 / sqrt(23.75). */
    const double hx[] = {1, 2, NAN, 3, 4, 100};
    const double hy[] = {2, 4, 100, 5, 4, NAN};
    assert_close(rs_pearson(hx, hy, 6), 3.5 / sqrt(23.75), 1e-14);
    /* Undefined: fewer than two pairs, or no variation. */
    assert_true(isnan(rs_pearson(hx, hy, 1)));
    const double flat[] = {5, 5, 5, 5, 5, 5};
    assert_true(isnan(rs_pearson(flat, hy, 6)));
    assert_true(isnan(rs_pearson(hx, hy, 0)));
}

static void test_spearman(void **state)
{
    (void)state;
    static double x[STAT_SAMPLES], y[STAT_SAMPLES], work[2 * STAT_SAMPLES], gsl_work[2 * 8];
    rs_distribution d = parse_ok("normal(0, 1)");
    draw(&d, 11, 0, x);
    for (size_t i = 0; i < STAT_SAMPLES; i++)
        y[i] = x[i] * x[i] * x[i];
    assert_true(rs_spearman(x, y, STAT_SAMPLES, work) == 1.0);   /* monotone: exactly 1 */
    double pearson = rs_pearson(x, y, STAT_SAMPLES);
    assert_true(pearson < 0.95 && pearson > 0.5);
    for (size_t i = 0; i < STAT_SAMPLES; i++)
        y[i] = -exp(x[i]);
    assert_true(rs_spearman(x, y, STAT_SAMPLES, work) == -1.0);

    /* Ties share the mean rank: x = {1, 2, 2, 3} ranks {1, 2.5, 2.5, 4}, y = {1, 3, 2, 4} ranks
     * {1, 3, 2, 4}; deviations {-1.5, 0, 0, 1.5} and {-1.5, 0.5, -0.5, 1.5}: sxy = 4.5,
     * sxx = 4.5, syy = 5, rho = 4.5 / sqrt(22.5) = sqrt(0.9). (Ranking ties 2, 3 would give 0.8
     * or 1.) */
    const double tx[] = {1, 2, 2, 3}, ty[] = {1, 3, 2, 4};
    double small_work[2 * 6];
    assert_close(rs_spearman(tx, ty, 4, small_work), sqrt(0.9), 1e-14);
    assert_close(rs_spearman(ty, tx, 4, small_work), sqrt(0.9), 1e-14);
    /* The same pairs shuffled among NaN pairs. */
    const double nx[] = {3, NAN, 2, 1, 2, 5};
    const double ny[] = {4, 7, 2, 1, 3, NAN};
    assert_close(rs_spearman(nx, ny, 6, small_work), sqrt(0.9), 1e-14);
    /* Ties on both sides agree with GSL's own Spearman. */
    const double bx[] = {3, 1, 4, 1, 5, 9, 2, 6}, by[] = {2, 7, 1, 8, 2, 8, 1, 8};
    assert_close(rs_spearman(bx, by, 8, work),
                 gsl_stats_spearman(bx, 1, by, 1, 8, gsl_work), 1e-14);
    assert_true(isnan(rs_spearman(nx, ny, 1, small_work)));
    const double flat[] = {2, 2, 2, 2};
    assert_true(isnan(rs_spearman(flat, ty, 4, small_work)));
}

static void test_rank_by_spearman(void **state)
{
    (void)state;
    enum { N = 5000 };
    static double a[N], b[N], c[N], constant[N], outcome[N], work[2 * N];
    rs_distribution d = parse_ok("normal(0, 1)");
    for (long i = 0; i < N; i++) {
        a[i] = rs_sample(&d, 5, i, 0);
        b[i] = rs_sample(&d, 5, i, 1);
        c[i] = rs_sample(&d, 5, i, 2);
        constant[i] = 1.0;
        outcome[i] = a[i] - 5.0 * b[i];   /* b dominates (negatively), a matters, c does not */
    }
    outcome[17] = NAN;   /* a failed sample */
    const double *inputs[] = {constant, a, c, b};
    double rho[4];
    size_t order[4];
    rs_rank_by_spearman(inputs, 4, outcome, N, work, rho, order);
    assert_int_equal(order[0], 3);
    assert_int_equal(order[1], 1);
    assert_int_equal(order[2], 2);
    assert_int_equal(order[3], 0);
    assert_true(rho[3] < -0.9);
    assert_close(rho[1], 0.19, 0.05);
    assert_close(rho[2], 0.0, 0.05);
    assert_true(isnan(rho[0]));
    assert_close(rho[3], rs_spearman(b, outcome, N, work), 0.0);

    rs_rank_by_spearman(inputs, 0, outcome, N, work, rho, order);   /* nothing to rank */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_converts_to_si),
        cmocka_unit_test(test_parse_units_of_two_dimensions),
        cmocka_unit_test(test_parse_as_a_key_dimension),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_parse_error_buffers),
        cmocka_unit_test(test_sample_depends_on_its_arguments_alone),
        cmocka_unit_test(test_sample_follows_the_documented_scheme),
        cmocka_unit_test(test_sample_on_threads),
        cmocka_unit_test(test_normal_statistics),
        cmocka_unit_test(test_uniform_statistics),
        cmocka_unit_test(test_triangular_statistics),
        cmocka_unit_test(test_quantiles),
        cmocka_unit_test(test_count_values),
        cmocka_unit_test(test_pearson),
        cmocka_unit_test(test_spearman),
        cmocka_unit_test(test_rank_by_spearman),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
