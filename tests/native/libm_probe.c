/* The arithmetic of a platform, as the native FMUs use it: the tests compile this for each
 * platform (as the FMUs are compiled: C99, no fused multiply-add), run it there and compare
 * the results with this machine's, bit for bit.
 *
 *   libm_probe [N]
 *
 * For N (default 2000) pseudo-random arguments (xorshift64, a fixed seed: the same
 * arguments everywhere) prints one line per operation and argument: NAME INDEX BITS (the
 * result's IEEE 754 bits in hex). IEEE 754's basic operations (+ - * / sqrt, a * b + c
 * rounded twice, conversions) are exactly rounded: they must agree everywhere. The C
 * library's functions (sin, exp, pow ...) need not: each library rounds its own way. The
 * "text" lines are a result printed with %.17g and read back with strtod (printf's digits
 * and strtod's rounding), as the hosts of the tests print their values. */
#include "fpcontract.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static uint64_t state = 88172645463325252ULL;

/* a double in [0, 1) */
static double uniform(void)
{
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return (double)(state >> 11) / 9007199254740992.0;
}

static void put(const char *name, long i, double r)
{
    uint64_t u;
    memcpy(&u, &r, sizeof u);
    printf("%s %ld %016llx\n", name, i, (unsigned long long)u);
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 2000, i;
    char text[64];
    for (i = 0; i < n; i++) {
        /* a: [-10, 10), b: [0, 4), c: a wide magnitude */
        double a = (uniform() - 0.5) * 20.0, b = uniform() * 4.0;
        double c = ldexp(uniform() + 0.5, (int)(uniform() * 80.0) - 40);
        put("add", i, a + c);
        put("sub", i, b - c);
        put("mul", i, a * c);
        put("div", i, a / (b + 1e-3));
        put("sqrt", i, sqrt(b));
        put("muladd", i, a * b + c);
        put("i2d", i, (double)(long)(a * 1e6));
        put("floor", i, floor(a * c));
        put("ceil", i, ceil(a * c));
        put("frexp_ldexp", i, ldexp(frexp(a * c, &(int){0}), 3));
        snprintf(text, sizeof text, "%.17g", a * c);
        put("text", i, strtod(text, NULL));
        put("sin", i, sin(a));
        put("cos", i, cos(a));
        put("exp", i, exp(a));
        put("expm1", i, expm1(a / 4.0));
        put("log", i, log(b + 1e-3));
        put("log2", i, log2(b + 1e-3));
        put("pow", i, pow(b, a / 4.0));
        put("atan2", i, atan2(a, b - 2.0));
        put("acos", i, acos(a / 10.0));
        put("cosh", i, cosh(a));
        put("tanh", i, tanh(a / 4.0));
        put("hypot", i, hypot(a, c));
    }
    return 0;
}
