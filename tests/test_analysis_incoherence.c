/* Local mean and strength of incoherence in both definitions, on fields whose answer is
 * known by construction: uniform (S = 0), uniformly oscillating (S = 0), one coherent and
 * one incoherent half (S = 1/2). */
#include <math.h>
#include <stdlib.h>

#include "afsim/analysis.h"
#include "afsim/run.h"
#include "testutil.h"

enum { NT = 400, NP = 512, BIN = 16 };

static void fill(double *k, int kind) {
  afsim_rng r;
  afsim_rng_seed(&r, 99);
  double offset[NP];
  for (int j = 0; j < NP; j++) offset[j] = 1.5 + 1.5 * afsim_rng_uniform(&r);
  for (int i = 0; i < NT; i++)
    for (int j = 0; j < NP; j++) {
      double osc = 1 + 0.5 * sin(0.37 * i);
      double v = 1.0;
      if (kind == 1) v = osc;
      if (kind == 2) v = j < NP / 2 ? osc : offset[j] + (afsim_rng_uniform(&r) - 0.5);
      k[i * NP + j] = v;
    }
}

static void test_local_mean(void) {
  double k[6] = {1, 2, 3, 5, 5, 7}, mu[2];
  afsim_local_mean(k, 3, 2, mu);
  CHECK_CLOSE(mu[0], 3, 1e-15);
  CHECK_CLOSE(mu[1], 14.0 / 3, 1e-15);
}

static void test_fields(void) {
  double *k = malloc((size_t)NT * NP * sizeof(double)), mu[NP], sigma[NP / BIN];
  unsigned char coh[NP];
  afsim_error err;
  afsim_gopal_result g;
  double S, Ac;
  size_t nc;
  for (int kind = 0; kind < 3; kind++) {
    fill(k, kind);
    afsim_local_mean(k, NT, NP, mu);
    CHECK(afsim_incoherence_paper(mu, NP, 0.05, &S, &Ac, &nc, coh, &err) == AFSIM_OK);
    CHECK(afsim_incoherence_gopal(k, NT, NP, BIN, 0.05, &g, sigma, &err) == AFSIM_OK);
    CHECK(g.bins == NP / BIN);
    if (kind < 2) {
      CHECK_CLOSE(S, 0, 0);
      CHECK(nc == NP);
      CHECK_CLOSE(g.S, 0, 0);
      CHECK_CLOSE(g.DM, 0, 0);
    } else {
      /* the coherent half's sites all have mu = <1 + 0.5 sin>; the other half's local means are
       * spread over [1.5, 3]: exactly half the sites are in the densest band */
      CHECK_CLOSE(S, 0.5, 1e-12);
      CHECK(nc == NP / 2);
      CHECK(coh[0] && coh[NP / 2 - 1] && !coh[NP / 2] && !coh[NP - 1]);
      CHECK_CLOSE(Ac, mu[0], 1e-12);
      /* Gopal: 16 coherent bins of 32; the bin at the border sees one jump, z = A_255 - A_256 */
      CHECK_CLOSE(g.S, 0.5, 1.0 / g.bins + 1e-12);
      CHECK(sigma[0] < 1e-12 && sigma[NP / BIN - 1] > 0.05);
      CHECK_CLOSE(g.DM, 1, 0);
      printf("half coherent / half incoherent: S_paper = %.4f, S_gopal = %.4f (M = %zu), DM = %g\n", S, g.S, g.bins,
             g.DM);
    }
  }
  /* relative delta: |delta| x (max - min) */
  fill(k, 2);
  CHECK(afsim_incoherence_gopal(k, NT, NP, BIN, -0.01, &g, NULL, &err) == AFSIM_OK);
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < (size_t)NT * NP; i++) {
    lo = fmin(lo, k[i]);
    hi = fmax(hi, k[i]);
  }
  CHECK_CLOSE(g.delta, 0.01 * (hi - lo), 1e-14);
  /* bad input */
  CHECK(afsim_incoherence_gopal(k, NT, NP, 0, 0.05, &g, NULL, &err) == AFSIM_ERR_INPUT);
  CHECK(afsim_incoherence_gopal(k, NT, NP, NP + 1, 0.05, &g, NULL, &err) == AFSIM_ERR_INPUT);
  CHECK(afsim_incoherence_paper(mu, NP, -1, &S, &Ac, &nc, NULL, &err) == AFSIM_ERR_INPUT);
  free(k);
}

/* The densest band: four sites near 1, three near 2 (delta 0.1): S = 3/7, centre 1.05. */
static void test_band(void) {
  double mu[7] = {2.0, 1.0, 1.1, 2.05, 0.95, 1.12, 2.1};
  double S, Ac;
  size_t nc;
  unsigned char coh[7];
  afsim_error err;
  CHECK(afsim_incoherence_paper(mu, 7, 0.1, &S, &Ac, &nc, coh, &err) == AFSIM_OK);
  CHECK(nc == 4);
  CHECK_CLOSE(S, 3.0 / 7.0, 1e-15);
  CHECK_CLOSE(Ac, 0.5 * (0.95 + 1.12), 1e-15);
  CHECK(!coh[0] && coh[1] && coh[2] && !coh[3] && coh[4] && coh[5] && !coh[6]);
  /* delta = 0: only equal means are coherent */
  double eq[4] = {1, 1, 2, 3};
  CHECK(afsim_incoherence_paper(eq, 4, 0, &S, &Ac, &nc, NULL, &err) == AFSIM_OK);
  CHECK(nc == 2 && Ac == 1);
}

/* A perfectly periodic standing wave, the pulsatory patterns of Fig. 9 (docs/analysis.md,
 * "S at R = 0.25"): A = 1 + b cos(2kx) + a cos(kx) cos(wt) + c cos(2kx) cos(2wt), k the mode
 * M_K = 17 of NP, w 7 periods over NT samples, so mu(x) = 1 + b cos(2kx) exactly (to rounding).
 * With b = 0 (a linear standing wave, or a uniform oscillation) S = 0 at any amplitude a. With
 * b > 0 the local means spread over [1 - b, 1 + b]: 2kx takes the 256 phases 2 pi r / 256 twice
 * each, and the densest band of width 2 delta is at an end of the range (the arcsine density of
 * cos peaks there; both ends tie, the lower is kept), holding the sites with
 * cos(2 pi r / 256) <= -(1 - 2 delta / b): 2 (2 R0 + 1) sites, R0 = floor(256 acos(1 - 2 delta / b)
 * / (2 pi)). So S = 1 - (2 R0 + 1) / 256 when b > delta (-> 1 - acos(1 - 2 delta / b) / pi as the
 * grid refines) and S = 0 when b <= delta: a coherent, exactly periodic pattern has S > 0 once
 * its local-mean modulation exceeds delta. */
enum { M_K = 17 };

static void standing_wave(double *k, double a, double b, double c) {
  const double pi = acos(-1.0);
  for (int i = 0; i < NT; i++)
    for (int j = 0; j < NP; j++) {
      double kx = 2 * pi * M_K * j / NP, wt = 2 * pi * 7.0 * i / NT;
      k[i * NP + j] = 1 + b * cos(2 * kx) + a * cos(kx) * cos(wt) + c * cos(2 * kx) * cos(2 * wt);
    }
}

static void test_standing_wave(void) {
  const double pi = acos(-1.0);
  double *k = malloc((size_t)NT * NP * sizeof(double)), mu[NP], S, Ac;
  size_t nc;
  afsim_error err;
  afsim_gopal_result g;
  /* b = 0: uniform local mean whatever the amplitude, standing wave or uniform oscillation */
  const double amps[3] = {0.01, 0.5, 5};
  for (int n = 0; n < 3; n++) {
    standing_wave(k, amps[n], 0, 0);
    afsim_local_mean(k, NT, NP, mu);
    CHECK(afsim_incoherence_paper(mu, NP, 0.05, &S, &Ac, &nc, NULL, &err) == AFSIM_OK);
    CHECK_CLOSE(S, 0, 0);
    CHECK_CLOSE(Ac, 1, 1e-12);
    for (int i = 0; i < NT; i++)
      for (int j = 0; j < NP; j++) k[i * NP + j] = 1 + amps[n] * sin(0.37 * i);
    afsim_local_mean(k, NT, NP, mu);
    CHECK(afsim_incoherence_paper(mu, NP, 0.05, &S, &Ac, &nc, NULL, &err) == AFSIM_OK);
    CHECK_CLOSE(S, 0, 0);
    CHECK(afsim_incoherence_gopal(k, NT, NP, BIN, -0.05, &g, NULL, &err) == AFSIM_OK);
    CHECK_CLOSE(g.S, 0, 0);
  }
  /* b > 0: the closed form above; b = 0.04 (R = 1, Pe = 14 measures 0.042) stays at S = 0,
   * b = 0.16, 0.23, 0.28 (R = 0.25, Pe = 12, 14, 17) do not */
  const double bs[5] = {0.04, 0.16, 0.23, 0.28, 0.23}, deltas[5] = {0.05, 0.05, 0.05, 0.05, 0.1};
  for (int n = 0; n < 5; n++) {
    double b = bs[n], d = deltas[n];
    standing_wave(k, 0.8, b, 0.3);
    afsim_local_mean(k, NT, NP, mu);
    CHECK(afsim_incoherence_paper(mu, NP, d, &S, &Ac, &nc, NULL, &err) == AFSIM_OK);
    double want = 0;
    if (b > d) want = 1 - (2 * floor(256 * acos(1 - 2 * d / b) / (2 * pi)) + 1) / 256;
    CHECK_CLOSE(S, want, 1e-15);
    CHECK_MSG(b <= d || (Ac < 1 - b + d && Ac > 1 - b), "b = %g: the band is not the lower end (A_c = %g)", b, Ac);
    printf("standing wave, mu = 1 + %.2f cos 2kx, delta = %.2f: S_paper = %.6f (closed form %.6f, continuum %.6f)\n",
           b, d, S, want, b > d ? 1 - acos(1 - 2 * d / b) / pi : 0.0);
  }
  free(k);
}

int main(void) {
  test_local_mean();
  test_fields();
  test_band();
  test_standing_wave();
  return TEST_SUMMARY();
}
