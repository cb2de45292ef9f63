/* Real runs near the onset of the oscillatory instability (R = 1, beta = 3, alpha = 0.1):
 *  1. the dominant temporal frequency at a site matches Im lambda / (2 pi) of the linear
 *     mode the pattern selected (its dominant spatial wavenumber) within 5 %;
 *  2. the Hopf onset estimated from a bifurcation diagram (envelope rates; amplitude^2 ~ Pe - Pe_c) is
 *     within 2 % of the linear-stability threshold, which for L = 8 pi (k = 1 is mode 4)
 *     is the paper's Eq. (13) exactly: Pe_c = (16/3)(1.1 + R) = 11.2.
 * Sizes: (1) the paper's L = 150 with N = 256 (the pattern near onset has k ~ 1, resolved
 * with 40 points per wavelength), T = 800; (2) L = 8 pi, N = 64, T = 1200. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/analysis.h"
#include "afsim/lsa.h"
#include "afsim/run.h"
#include "testutil.h"

static void test_frequency(void) {
  const char *sets[] = {"Pe=11.5", "beta=3", "R=1", "alpha=0.1", "L=150", "N=256", "T=800", "output.every=0.25"};
  afsim_config cfg;
  CHECK(test_config_from(&cfg, sets, sizeof sets / sizeof sets[0]));
  const size_t np = 256;
  test_collector c = {.tmin = 500, .cap = 1300};
  c.kymo = malloc(c.cap * np * sizeof(double));
  afsim_run_opts ro = {.no_file = 1, .png = "", .on_sample = test_collect, .sample_ctx = &c};
  afsim_run_result res;
  afsim_error err;
  afsim_status rc = afsim_simulate(&cfg, &ro, &res, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s", err.msg);
  CHECK(c.nt == 1201);
  if (rc != AFSIM_OK || c.nt < 1024) {
    free(c.kymo);
    return;
  }
  /* spatial: the selected mode n (an exact k_n = 2 pi n / L) */
  size_t nk = np / 2 + 1;
  double *k = malloc(nk * sizeof(double)), *pk = malloc(nk * sizeof(double));
  CHECK(afsim_psd_spatial(c.kymo, c.nt, np, cfg.domain.L, k, pk, &err) == AFSIM_OK);
  double kpeak, ppeak;
  size_t n = afsim_psd_peak(k, pk, nk, 1, &kpeak, &ppeak);
  /* temporal: Welch PSD at the centre */
  size_t site;
  CHECK(afsim_nearest_site(np, cfg.domain.L, 75, &site, &err) == AFSIM_OK);
  double *s = malloc(c.nt * sizeof(double));
  afsim_kymograph_column(c.kymo, c.nt, np, site, s);
  afsim_welch_opts wo;
  afsim_welch_defaults(&wo);
  wo.segment = 512;
  size_t nf = afsim_welch_nfreq(c.nt, &wo);
  double *f = malloc(nf * sizeof(double)), *p = malloc(nf * sizeof(double));
  CHECK(afsim_psd_welch(s, c.nt, cfg.output.every, &wo, f, p, NULL, &err) == AFSIM_OK);
  double fpeak, fp;
  afsim_psd_peak(f, p, nf, 1, &fpeak, &fp);
  /* linear: Im lambda / 2 pi of mode n, and the spread over the unstable band */
  double re[2], im[2], kn = 2 * M_PI * (double)n / cfg.domain.L;
  afsim_lsa_eigenvalues(&cfg.model, kn * kn, 1, re, im);
  double f_lin = im[0] / (2 * M_PI), fmin = INFINITY, fmax = -INFINITY;
  for (int m = 1; m <= cfg.domain.N / 2; m++) {
    double km = 2 * M_PI * m / cfg.domain.L, r2[2], i2[2];
    afsim_lsa_eigenvalues(&cfg.model, km * km, 1, r2, i2);
    if (r2[0] > 0) {
      fmin = fmin < i2[0] / (2 * M_PI) ? fmin : i2[0] / (2 * M_PI);
      fmax = fmax > i2[0] / (2 * M_PI) ? fmax : i2[0] / (2 * M_PI);
    }
  }
  printf("Pe = 11.5, L = 150: selected mode n = %zu (k = %.4f); peak frequency %.5f, Im lambda / 2 pi = %.5f "
         "(%.2f %%); unstable band f in [%.4f, %.4f]\n",
         n, kn, fpeak, f_lin, 100 * (fpeak - f_lin) / f_lin, fmin, fmax);
  CHECK(re[0] > 0); /* the selected mode is a growing one */
  CHECK_REL(fpeak, f_lin, 0.05);
  free(k);
  free(pk);
  free(s);
  free(f);
  free(p);
  free(c.kymo);
}

static void test_onset(void) {
  const char *sets[] = {"beta=3", "R=1", "alpha=0.1", "L=25.132741228718345", "N=64", "T=1200", "output.every=0.25"};
  afsim_config cfg;
  CHECK(test_config_from(&cfg, sets, sizeof sets / sizeof sets[0]));
  const double values[] = {11.3, 11.4, 11.5, 11.6, 11.7};
  afsim_bifurcation_opts o = test_vary_pe(values, 5);
  o.transient = 800;
  afsim_bifurcation_result res;
  afsim_error err;
  afsim_status rc = afsim_bifurcation_run(&cfg, &o, &res, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s", err.msg);
  if (rc != AFSIM_OK) return;
  CHECK_CLOSE(res.linear_threshold, 16.0 / 3.0 * (1.1 + 1.0), 1e-6); /* Eq. (13) with k = 1 a mode of the box */
  CHECK(strcmp(res.linear_class, "oscillatory") == 0);
  CHECK_CLOSE(res.linear_k, 1.0, 1e-12);
  CHECK(res.onset_used == 4);
  CHECK_REL(res.onset, res.linear_threshold, 0.02);
  for (size_t i = 0; i < res.npoints; i++) CHECK(res.points[i].amplitude > 0.05 && !res.points[i].failed);
  printf("bifurcation L = 8 pi: onset estimate %.5f +- %.4f (%s), linear threshold %.5f (%.3f %%); amplitude^2 fit "
         "%.5f\n",
         res.onset, res.onset_uncertainty, res.onset_method, res.linear_threshold,
         100 * (res.onset - res.linear_threshold) / res.linear_threshold, res.onset_amplitude);
  CHECK_REL(res.onset_amplitude, res.linear_threshold, 0.02);
  afsim_bifurcation_free(&res);
}

int main(void) {
  test_frequency();
  test_onset();
  return TEST_SUMMARY();
}
