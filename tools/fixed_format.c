#include "tools/fixed_format.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const uint64_t powers_of_ten[RS_FIXED_MAX_DECIMALS + 1] = {
    1u, 10u, 100u, 1000u, 10000u, 100000u, 1000000u, 10000000u, 100000000u, 1000000000u};

/* |value| = mantissa 2^exponent exactly (mantissa < 2^53, from the IEEE 754 bits), so |value| 10^decimals is the integer
 * mantissa 10^decimals (< 2^83) shifted right by -exponent: the shifted-out bits are the exact
 * remainder that printf rounds on, half to even. */
static uint64_t scaled_round_half_even(double magnitude, int decimals)
{
    uint64_t bits;
    memcpy(&bits, &magnitude, sizeof bits);
    int biased = (int)(bits >> 52);   /* magnitude is positive: no sign bit */
    uint64_t mantissa = bits & ((UINT64_C(1) << 52) - 1);
    int exponent = -1074;   /* subnormal */
    if (biased > 0) {
        mantissa |= UINT64_C(1) << 52;
        exponent = biased - 1075;
    }
    unsigned __int128 scaled = (unsigned __int128)mantissa * powers_of_ten[decimals];
    if (exponent >= 0) return (uint64_t)(scaled << exponent);   /* an integer: nothing to round */
    int shift = -exponent;
    if (shift >= 127) return 0;   /* below 2^-74 after scaling: under half of the last digit */
    unsigned __int128 one = 1;
    unsigned __int128 quotient = scaled >> shift, remainder = scaled & ((one << shift) - 1);
    unsigned __int128 half = one << (shift - 1);
    if (remainder > half || (remainder == half && (quotient & 1))) quotient++;
    return (uint64_t)quotient;
}

static int write_digits(char *out, uint64_t value, int min_digits)
{
    char digits[24];
    int n = 0;
    do {
        digits[n++] = (char)('0' + value % 10);
        value /= 10;
    } while (value > 0 || n < min_digits);
    for (int i = 0; i < n; i++) out[i] = digits[n - 1 - i];
    return n;
}

int rs_format_fixed(char *out, double value, int decimals)
{
    if (decimals < 0 || decimals > RS_FIXED_MAX_DECIMALS || !(fabs(value) < RS_FIXED_EXACT_LIMIT))
        return snprintf(out, RS_FIXED_MAX_CHARS, "%.*f", decimals, value);
    int length = 0;
    if (signbit(value)) out[length++] = '-';
    uint64_t scaled = value == 0.0 ? 0 : scaled_round_half_even(fabs(value), decimals);
    uint64_t unit = powers_of_ten[decimals];
    length += write_digits(out + length, scaled / unit, 1);
    if (decimals > 0) {
        out[length++] = '.';
        length += write_digits(out + length, scaled % unit, decimals);
    }
    out[length] = '\0';
    return length;
}
