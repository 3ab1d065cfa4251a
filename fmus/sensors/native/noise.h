/* SensorsNative: the noise of a sample, numpy's draws in C.
 *
 * fmus/sensors/model.py noise(seed, k) is numpy.random.default_rng([seed, k])
 * .standard_normal(6): numpy's SeedSequence hashes the entropy words of the pair into a
 * pool, the pool seeds a PCG64 generator (128-bit LCG, XSL-RR output), and the ziggurat of
 * Generator.standard_normal turns its 64-bit draws into normals. noise.c is each of these
 * steps as numpy's C and Cython sources write them (numpy/random/bit_generator.pyx,
 * src/pcg64/pcg64.h, src/distributions/distributions.c), with integer arithmetic only but
 * for the ziggurat's rare wedge and tail (exp, log1p of the C library, as numpy calls them):
 * the same numbers bit for bit (tests/native/test_sensors_native.py).
 */
#ifndef SENSORS_NATIVE_NOISE_H
#define SENSORS_NATIVE_NOISE_H

#include <stdint.h>

/* an unsigned 128-bit number as two 64-bit halves (numpy's emulated pcg128_t: the same
 * code on every compiler) */
typedef struct {
    uint64_t high, low;
} NoiseU128;

/* PCG64's state: the LCG's state and its increment (odd) */
typedef struct {
    NoiseU128 state, inc;
} NoisePcg64;

/* the most entropy words a seed gives (a double below 2^1024: 32 words) and the sample
 * index (2 words) */
#define NOISE_MAX_WORDS 34

/* numpy's _int_to_uint32_array of the integer value v (finite, >= 0, integral): its 32-bit
 * words, lowest first ([0] for 0); the number of words */
int noise_int_words(double v, uint32_t w[32]);

/* SeedSequence(entropy).generate_state(4, uint64), as the 8 32-bit words before numpy
 * views them as 4 little-endian 64-bit ones */
void noise_seed_state(const uint32_t *entropy, int n, uint32_t out[8]);

/* PCG64 seeded from those words (numpy's PCG64.__init__: pcg64_set_seed) */
void noise_pcg64_seed(NoisePcg64 *g, const uint32_t words[8]);
/* the next 64-bit draw (pcg64_next64) and the next double in [0, 1) (pcg64_double) */
uint64_t noise_pcg64_next(NoisePcg64 *g);
double noise_pcg64_double(NoisePcg64 *g);

/* one standard normal (random_standard_normal: the ziggurat) */
double noise_standard_normal(NoisePcg64 *g);

/* numpy.random.default_rng([seed, k]).standard_normal(n) into z: seed a non-negative
 * integral double, k >= 0 */
void noise_normals(double seed, long long k, int n, double *z);

#endif
