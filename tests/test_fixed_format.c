/* rs_format_fixed writes the same characters as printf's "%.Nf": compared with snprintf over
 * exact ties, values a hair either side of a tie, negatives and -0.0, tiny and subnormal values,
 * values at and around the limit where it hands over to snprintf, and random values of every
 * magnitude, at every number of decimals it takes. */
#include "tests/test_helpers.h"

#include <float.h>
#include <stdint.h>
#include <string.h>

#include "tools/fixed_format.h"

static int mismatches;

static void check(double value, int decimals)
{
    char expected[RS_FIXED_MAX_CHARS], actual[RS_FIXED_MAX_CHARS];
    int expected_length = snprintf(expected, sizeof expected, "%.*f", decimals, value);
    int actual_length = rs_format_fixed(actual, value, decimals);
    if (expected_length == actual_length && strcmp(expected, actual) == 0) return;
    if (mismatches++ < 10)
        print_error("%.17g with %d decimals: '%s' (%d), snprintf '%s' (%d)\n", value, decimals,
                    actual, actual_length, expected, expected_length);
}

/* value, its neighbours a few ulps either side, and their negatives, at every decimals. */
static void check_around(double value)
{
    for (int decimals = 0; decimals <= RS_FIXED_MAX_DECIMALS; decimals++) {
        double below = value, above = value;
        for (int k = 0; k < 3; k++) {
            below = nextafter(below, -INFINITY);
            above = nextafter(above, INFINITY);
            check(below, decimals), check(above, decimals);
            check(-below, decimals), check(-above, decimals);
        }
        check(value, decimals), check(-value, decimals);
    }
}

static uint64_t random_state = 0x9e3779b97f4a7c15u;

static uint64_t next_random(void)   /* xorshift64*: the same values on every machine */
{
    random_state ^= random_state >> 12;
    random_state ^= random_state << 25;
    random_state ^= random_state >> 27;
    return random_state * 0x2545f4914f6cdd1du;
}

static void test_special_values(void **state)
{
    (void)state;
    mismatches = 0;
    const double values[] = {0.0, -0.0, 1.0, 0.1, 0.5, 1.5, 2.5, 0.05, 0.005, 0.0005, 5e-7,
                             5e-10, 4.9999999e-7, 1e-300, DBL_MIN, DBL_TRUE_MIN, DBL_EPSILON,
                             123456.5, 999999999.0, 999999999.5, 999999999.9999999,
                             nextafter(RS_FIXED_EXACT_LIMIT, 0.0), RS_FIXED_EXACT_LIMIT,
                             nextafter(RS_FIXED_EXACT_LIMIT, INFINITY), 1e15, 9007199254740993.0,
                             1e300, DBL_MAX, INFINITY, -INFINITY, NAN, 13.30391, 0.689499006,
                             -74.3337, 205217.43556265879};
    for (size_t i = 0; i < sizeof values / sizeof values[0]; i++) check_around(values[i]);
    assert_int_equal(mismatches, 0);
}

/* k / 2^j with k odd is an exact tie at j decimals' precision-worth of halves: 0.125 with two
 * decimals is "0.12" (half to even), 0.375 is "0.38". */
static void test_exact_ties(void **state)
{
    (void)state;
    mismatches = 0;
    for (int j = 1; j <= 12; j++)
        for (int k = 1; k < 4096; k += 2) {
            double tie = ldexp((double)k, -j);
            for (int decimals = 0; decimals <= RS_FIXED_MAX_DECIMALS; decimals++) {
                check(tie, decimals);
                check(-tie, decimals);
                check(tie + 1000.0 * k, decimals);
            }
        }
    /* Ties of the last decimal in decimal: x.xxxx5 is inexact in binary, a hair off either way. */
    for (int i = 0; i < 20000; i++) {
        double value = ((double)i + 0.5) / 1e4;
        for (int decimals = 3; decimals <= 5; decimals++) check(value, decimals), check(-value, decimals);
    }
    assert_int_equal(mismatches, 0);
}

static void test_random_magnitudes(void **state)
{
    (void)state;
    mismatches = 0;
    for (int i = 0; i < 400000; i++) {
        uint64_t bits = next_random();
        /* Mantissa random, exponent spread over 2^-40 .. 2^35 (past the limit), sign random. */
        double mantissa = (double)(bits >> 11) / 9007199254740992.0;
        int exponent = (int)(next_random() % 76) - 40;
        double value = ldexp(mantissa, exponent);
        if (bits & 1u) value = -value;
        check(value, (int)(next_random() % (RS_FIXED_MAX_DECIMALS + 1)));
    }
    for (int i = 0; i < 200000; i++) {   /* any bit pattern: subnormals, huge, NaN */
        double value;
        uint64_t bits = next_random();
        memcpy(&value, &bits, sizeof value);
        check(value, (int)(next_random() % (RS_FIXED_MAX_DECIMALS + 1)));
    }
    assert_int_equal(mismatches, 0);
}

static void test_out_of_range_decimals(void **state)
{
    (void)state;
    mismatches = 0;
    check(3.14159, 12);   /* handed to snprintf */
    check(-2.5, 15);
    assert_int_equal(mismatches, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_special_values),
        cmocka_unit_test(test_exact_ties),
        cmocka_unit_test(test_random_magnitudes),
        cmocka_unit_test(test_out_of_range_decimals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
