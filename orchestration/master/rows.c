/* Rows of doubles as the lines of the results CSV (recorder.py): each value as "%.17g", comma
 * separated, a newline after each row; the text Python's "%.17g" % x gives, byte for byte.
 *
 * A double x = m 2^e (m < 2^53) in [1e-11, 1e17) is rounded to its 17 significant digits
 * D = round(x 10^k), k = 16 - floor(log10 x), exactly in 128-bit integers (x 10^k =
 * m 5^k 2^(e+k), 5^k < 2^64 for k <= 27), ties to even, as Python's and C's conversions
 * round; zero is "0" or "-0"; any other value (subnormal, tiny, huge, non-finite) goes
 * through snprintf. */

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#ifdef _WIN32
#define EXPORT __declspec(dllexport)
#else
#define EXPORT __attribute__((visibility("default")))
#endif

/* the longest "%.17g" of a double: -1.2345678901234567e-308 */
#define MAX_TEXT 24
/* bytes a value may write past its text (the fast path's fixed-size copies) */
#define SLACK 16

static int slow(double x, char *out)
{
    if (x != x) {                              /* Python writes every NaN "nan" */
        memcpy(out, "nan", 3);
        return 3;
    }
    char tmp[40];
    int n = snprintf(tmp, sizeof tmp, "%.17g", x);
    memcpy(out, tmp, (size_t)n);
    return n;
}

#ifdef __SIZEOF_INT128__
__extension__ typedef unsigned __int128 u128;

static const uint64_t POW5[28] = {
    1ULL, 5ULL, 25ULL, 125ULL, 625ULL, 3125ULL, 15625ULL, 78125ULL, 390625ULL, 1953125ULL,
    9765625ULL, 48828125ULL, 244140625ULL, 1220703125ULL, 6103515625ULL, 30517578125ULL,
    152587890625ULL, 762939453125ULL, 3814697265625ULL, 19073486328125ULL,
    95367431640625ULL, 476837158203125ULL, 2384185791015625ULL, 11920928955078125ULL,
    59604644775390625ULL, 298023223876953125ULL, 1490116119384765625ULL,
    7450580596923828125ULL};

static const char PAIRS[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

#define E16 10000000000000000ULL
#define E17 100000000000000000ULL

/* T = floor(x 10^k), x = m 2^e, with the fraction left over: *half_cmp < 0, 0 or > 0 as it
 * is below, at or above one half, *exact when it is zero; T = 0: out of the exact range */
static uint64_t scaled(uint64_t m, int e, int k, int *half_cmp, int *exact)
{
    *half_cmp = -1;
    *exact = 1;
    if (k < 0 || k > 27)
        return 0;
    u128 p = (u128)m * POW5[k];
    int s = e + k;
    if (s >= 0)
        return s > 10 ? 0 : (uint64_t)(p << s);
    int sh = -s;
    if (sh >= 127)
        return 0;
    u128 d = p >> sh;
    u128 rem = p - (d << sh);
    u128 half = (u128)1 << (sh - 1);
    *half_cmp = rem > half ? 1 : (rem == half ? 0 : -1);
    *exact = rem == 0;
    return (uint64_t)d;
}

static int fast(double x, char *out)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    int neg = (int)(bits >> 63);
    int be = (int)((bits >> 52) & 0x7ff);
    uint64_t frac = bits & ((1ULL << 52) - 1);
    if (be == 0 && frac == 0) {                /* zero: "0", "-0" */
        out[0] = '-';
        out[neg] = '0';
        return 1 + neg;
    }
    if (be == 0 || be == 0x7ff)                /* subnormal, inf, nan */
        return -1;
    uint64_t m = frac | (1ULL << 52);
    int e = be - 1075;
    /* x in [2^(e+52), 2^(e+53)): floor(log10 x) is X or X + 1 (floor(n log10 2) =
     * (n 78913) >> 18 for |n| < 1200) */
    int X = ((e + 52) * 78913) >> 18;
    int cmp, exact;
    uint64_t T = scaled(m, e, 16 - X, &cmp, &exact);
    if (T >= E17) {                            /* X + 1: a tenth of it */
        uint64_t r = T % 10;
        T /= 10;
        X += 1;
        cmp = r > 5 ? 1 : (r < 5 ? -1 : (exact ? 0 : 1));
    }
    if (T < E16 || T >= E17)                   /* out of the exact range */
        return -1;
    uint64_t D = T + (uint64_t)(cmp > 0 || (cmp == 0 && (T & 1)));
    if (D == E17) {                            /* rounded up to the next power of ten */
        D = E16;
        X += 1;
    }
    char dig[17];
    uint32_t hi = (uint32_t)(D / 100000000U), lo = (uint32_t)(D % 100000000U);
    for (int i = 15; i >= 9; i -= 2) {          /* two digits at a time */
        memcpy(dig + i, PAIRS + 2 * (lo % 100), 2);
        lo /= 100;
    }
    for (int i = 7; i >= 1; i -= 2) {
        memcpy(dig + i, PAIRS + 2 * (hi % 100), 2);
        hi /= 100;
    }
    dig[0] = (char)('0' + hi);
    int nd = 17;                               /* significant digits kept */
    while (nd > 1 && dig[nd - 1] == '0')
        nd--;
    /* the digits are copied 17 and 16 at a time (fixed sizes, inlined): up to SLACK bytes
     * past the text are written over */
    char *p = out;
    if (neg)
        *p++ = '-';
    if (X < -4 || X >= 17) {                   /* d.ddde+XX */
        p[0] = dig[0];
        p[1] = '.';
        memcpy(p + 2, dig + 1, 16);
        p += nd > 1 ? nd + 1 : 1;
        *p++ = 'e';
        int ax = X < 0 ? -X : X;
        *p++ = X < 0 ? '-' : '+';
        if (ax >= 100)
            *p++ = (char)('0' + ax / 100);
        *p++ = (char)('0' + ax / 10 % 10);
        *p++ = (char)('0' + ax % 10);
    } else if (X >= 0) {                       /* ddd.ddd */
        int ni = X + 1;
        memcpy(p, dig, 17);
        p[ni] = '.';
        memcpy(p + ni + 1, dig + ni, 16);
        p += nd > ni ? nd + 1 : ni;
    } else {                                   /* 0.000ddd */
        memcpy(p, "0.000", 5);
        p += 1 - X;
        memcpy(p, dig, 17);
        p += nd;
    }
    return (int)(p - out);
}
#else
static int fast(double x, char *out)
{
    (void)x;
    (void)out;
    return -1;
}
#endif

/* "%.17g" of x into out (at least MAX_TEXT + SLACK bytes), no terminator: its length */
EXPORT int dl_format(double x, char *out)
{
    int n = fast(x, out);
    return n >= 0 ? n : slow(x, out);
}

/* n_rows rows of width doubles as CSV lines into out (cap bytes): the bytes written, or -1
 * when cap is too small (it never is at (MAX_TEXT + 1) bytes per value and SLACK more) */
EXPORT int64_t dl_csv(const double *rows, int64_t n_rows, int64_t width, char *out, int64_t cap)
{
    char *p = out, *end = out + cap;
    for (int64_t r = 0; r < n_rows; r++) {
        const double *v = rows + r * width;
        for (int64_t c = 0; c < width; c++) {
            if (end - p < MAX_TEXT + 1 + SLACK)
                return -1;
            p += dl_format(v[c], p);
            *p++ = c + 1 < width ? ',' : '\n';
        }
    }
    return (int64_t)(p - out);
}
