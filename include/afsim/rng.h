/* afsim/rng.h - portable random numbers (xoshiro256**, seeded by splitmix64): the same
 * sequence on every machine, for initial conditions, perturbations and tests. */
#ifndef AFSIM_RNG_H
#define AFSIM_RNG_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct afsim_rng { unsigned long long s[4]; } afsim_rng;

/* Seed r from one 64-bit number (splitmix64 fills the four words of state). */
void afsim_rng_seed(afsim_rng *r, unsigned long long seed);

/* The next double in [0, 1): the top 53 bits of xoshiro256**, exact on every machine. */
double afsim_rng_uniform(afsim_rng *r);

#ifdef __cplusplus
}
#endif
#endif
