/* SensorsNative: numpy's SeedSequence, PCG64 and standard normal (noise.h says what and
 * where from). Each function names the numpy function it is. */
#include "fpcontract.h"

#include <math.h>

#include "noise.h"
#include "ziggurat.h"

/* ------------------------------------------------------------------ SeedSequence
 * (numpy/random/bit_generator.pyx: the constants, hashmix, mix, mix_entropy,
 * generate_state; a pool of DEFAULT_POOL_SIZE = 4 words, no spawn key) */

#define POOL 4
#define INIT_A 0x43b0d7e5u
#define MULT_A 0x931e8875u
#define INIT_B 0x8b51f9ddu
#define MULT_B 0x58f38dedu
#define MIX_MULT_L 0xca01f9ddu
#define MIX_MULT_R 0x4973f715u
#define XSHIFT 16

static uint32_t hashmix(uint32_t value, uint32_t *hash_const)
{
    value ^= *hash_const;
    *hash_const = (uint32_t)(*hash_const * MULT_A);
    value = (uint32_t)(value * *hash_const);
    value ^= value >> XSHIFT;
    return value;
}

static uint32_t mix(uint32_t x, uint32_t y)
{
    uint32_t result = (uint32_t)((uint32_t)(MIX_MULT_L * x) - (uint32_t)(MIX_MULT_R * y));
    result ^= result >> XSHIFT;
    return result;
}

int noise_int_words(double v, uint32_t w[32])
{
    const double base = 4294967296.0;       /* 2^32 */
    int n = 0;
    if (v == 0.0) {
        w[0] = 0;
        return 1;
    }
    while (v > 0.0 && n < 32) {             /* exact: v and its remainders are integers */
        double r = fmod(v, base);
        w[n++] = (uint32_t)r;
        v = (v - r) / base;
    }
    return n;
}

void noise_seed_state(const uint32_t *entropy, int n, uint32_t out[8])
{
    uint32_t pool[POOL], hc = INIT_A;
    int i, src, dst;
    /* mix_entropy: the entropy up to the pool size, then every word into every other */
    for (i = 0; i < POOL; i++) pool[i] = hashmix(i < n ? entropy[i] : 0u, &hc);
    for (src = 0; src < POOL; src++)
        for (dst = 0; dst < POOL; dst++)
            if (src != dst) pool[dst] = mix(pool[dst], hashmix(pool[src], &hc));
    for (src = POOL; src < n; src++)
        for (dst = 0; dst < POOL; dst++) pool[dst] = mix(pool[dst], hashmix(entropy[src], &hc));
    /* generate_state(4, uint64): 8 words from the pool, cycled */
    hc = INIT_B;
    for (i = 0; i < 8; i++) {
        uint32_t d = pool[i % POOL];
        d ^= hc;
        hc = (uint32_t)(hc * MULT_B);
        d = (uint32_t)(d * hc);
        d ^= d >> XSHIFT;
        out[i] = d;
    }
}

/* ------------------------------------------------------------------ PCG64
 * (numpy/random/src/pcg64/pcg64.h, its PCG_EMULATED_128BIT_MATH branch: XSL-RR 128/64) */

static const NoiseU128 MULTIPLIER = {2549297995355413924ULL, 4865540595714422341ULL};

static NoiseU128 add128(NoiseU128 a, NoiseU128 b)
{
    NoiseU128 r;
    r.low = a.low + b.low;
    r.high = a.high + b.high + (r.low < b.low);
    return r;
}

/* _pcg_mult64: the 128-bit product of two 64-bit numbers, *hi and *lo */
static void mult64(uint64_t x, uint64_t y, uint64_t *hi, uint64_t *lo)
{
    uint64_t x0 = x & 0xFFFFFFFFULL, x1 = x >> 32, y0 = y & 0xFFFFFFFFULL, y1 = y >> 32;
    uint64_t w0, w1, w2, t;
    *lo = x * y;
    w0 = x0 * y0;
    t = x1 * y0 + (w0 >> 32);
    w1 = t & 0xFFFFFFFFULL;
    w2 = t >> 32;
    w1 += x0 * y1;
    *hi = x1 * y1 + w2 + (w1 >> 32);
}

/* pcg128_mult: a b mod 2^128 */
static NoiseU128 mult128(NoiseU128 a, NoiseU128 b)
{
    NoiseU128 r;
    uint64_t h1 = a.high * b.low + a.low * b.high;
    mult64(a.low, b.low, &r.high, &r.low);
    r.high += h1;
    return r;
}

/* pcg_setseq_128_step_r */
static void step(NoisePcg64 *g)
{
    g->state = add128(mult128(g->state, MULTIPLIER), g->inc);
}

void noise_pcg64_seed(NoisePcg64 *g, const uint32_t words[8])
{
    uint64_t v[4];
    NoiseU128 initstate, initseq;
    int i;
    for (i = 0; i < 4; i++)                 /* the little-endian view as uint64 */
        v[i] = (uint64_t)words[2 * i] | ((uint64_t)words[2 * i + 1] << 32);
    /* pcg64_set_seed(state, seed = v[0..1], inc = v[2..3]): high word first */
    initstate.high = v[0];
    initstate.low = v[1];
    initseq.high = v[2];
    initseq.low = v[3];
    /* pcg_setseq_128_srandom_r */
    g->state.high = g->state.low = 0;
    g->inc.high = (initseq.high << 1u) | (initseq.low >> 63u);
    g->inc.low = (initseq.low << 1u) | 1u;
    step(g);
    g->state = add128(g->state, initstate);
    step(g);
}

uint64_t noise_pcg64_next(NoisePcg64 *g)
{
    uint64_t x;
    unsigned rot;
    step(g);
    /* pcg_output_xsl_rr_128_64 */
    x = g->state.high ^ g->state.low;
    rot = (unsigned)(g->state.high >> 58u);
    return (x >> rot) | (x << ((-rot) & 63u));
}

/* uint64_to_double (numpy/random/_common.pxd) */
double noise_pcg64_double(NoisePcg64 *g)
{
    return (double)(noise_pcg64_next(g) >> 11) * (1.0 / 9007199254740992.0);
}

/* ------------------------------------------------------------------ the ziggurat
 * (numpy/random/src/distributions/distributions.c random_standard_normal) */

double noise_standard_normal(NoisePcg64 *g)
{
    for (;;) {
        uint64_t r = noise_pcg64_next(g), rabs;
        int idx = (int)(r & 0xff), sign;
        double x, xx, yy;
        r >>= 8;
        sign = (int)(r & 0x1);
        rabs = (r >> 1) & 0x000fffffffffffffULL;
        x = (double)rabs * wi_double[idx];
        if (sign & 0x1) x = -x;
        if (rabs < ki_double[idx]) return x;        /* 99.3 % of the draws */
        if (idx == 0) {                             /* the tail beyond r */
            for (;;) {
                xx = -ziggurat_nor_inv_r * log1p(-noise_pcg64_double(g));
                yy = -log1p(-noise_pcg64_double(g));
                if (yy + yy > xx * xx)
                    return ((rabs >> 8) & 0x1) ? -(ziggurat_nor_r + xx) : ziggurat_nor_r + xx;
            }
        } else {                                    /* the wedge of layer idx */
            if (((fi_double[idx - 1] - fi_double[idx]) * noise_pcg64_double(g) + fi_double[idx])
                < exp(-0.5 * x * x))
                return x;
        }
    }
}

/* ------------------------------------------------------------------ a sample's draws */

void noise_normals(double seed, long long k, int n, double *z)
{
    uint32_t words[NOISE_MAX_WORDS], state[8];
    unsigned long long kk = (unsigned long long)k;
    NoisePcg64 g;
    int m = noise_int_words(seed, words), i;
    /* _coerce_to_uint32_array([seed, k]): the words of each, concatenated */
    if (kk == 0) words[m++] = 0;
    while (kk > 0) {
        words[m++] = (uint32_t)(kk & 0xFFFFFFFFULL);
        kk >>= 32;
    }
    noise_seed_state(words, m, state);
    noise_pcg64_seed(&g, state);
    for (i = 0; i < n; i++) z[i] = noise_standard_normal(&g);
}
