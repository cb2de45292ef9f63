/* The portable random generator (afsim/rng.h). */
#include "afsim/rng.h"

/* splitmix64 (Steele, Lea, Flood 2014) to seed xoshiro256** (Blackman & Vigna 2018). */
static unsigned long long splitmix64(unsigned long long *x) {
  unsigned long long z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void afsim_rng_seed(afsim_rng *r, unsigned long long seed) {
  unsigned long long x = seed;
  for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&x);
}

static unsigned long long rotl(unsigned long long x, int k) { return (x << k) | (x >> (64 - k)); }

double afsim_rng_uniform(afsim_rng *r) {
  unsigned long long *s = r->s;
  unsigned long long result = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return (double)(result >> 11) * 0x1.0p-53; /* 53 random bits: exact, machine-independent */
}
