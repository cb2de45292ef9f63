/* Bifurcation-diagram pieces: local extrema of sampled series, the Hopf fit, and the
 * bookkeeping of afsim_bifurcation_run on tiny runs (the linear threshold against the
 * paper's Eq. (13), which is exact when k = 1 is a mode of the box). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/analysis.h"
#include "testutil.h"

static void test_extrema(void) {
  /* 3 + 2 sin(2 pi t / 10) sampled every 0.7: maxima 5, minima 1, refined by the parabola */
  enum { N = 200 };
  double s[N], v[N], w[N];
  int kind[N];
  for (int i = 0; i < N; i++) s[i] = 3 + 2 * sin(2 * M_PI * 0.07 * i);
  size_t m = afsim_local_extrema(s, N, v, w, kind);
  CHECK(m == 28); /* at i = (1/4 + q/2) / 0.07, q = 0..27, inside [1, 198] */
  for (size_t e = 0; e < m; e++) {
    double expected = kind[e] > 0 ? 5 : 1;
    CHECK_CLOSE(v[e], expected, 2 * 0.25 * pow(2 * M_PI * 0.07, 2) * 0.25); /* parabola error < h^2 |f''| / 8 */
    /* vertex position: t = 10 (q + 1/4) for maxima, 10 (q + 3/4) for minima */
    double t = w[e] * 0.7, phase = fmod(t / 10, 1.0);
    CHECK_CLOSE(phase, kind[e] > 0 ? 0.25 : 0.75, 0.01);
  }
  /* a flat top counts once; monotone series have none */
  double flat[7] = {0, 1, 2, 2, 2, 1, 0}, up[5] = {0, 1, 2, 3, 4};
  m = afsim_local_extrema(flat, 7, v, w, kind);
  CHECK(m == 1 && kind[0] == 1 && v[0] == 2 && w[0] == 3);
  CHECK(afsim_local_extrema(up, 5, v, NULL, NULL) == 0);
  double shelf[6] = {0, 1, 1, 2, 3, 4}; /* a level step on the way up is not an extremum */
  CHECK(afsim_local_extrema(shelf, 6, v, NULL, NULL) == 0);
}

static void test_fit(void) {
  /* amplitude = sqrt(a (p - p_c)) above p_c = 11.2, 0 below: the fit recovers p_c and a */
  double p[8], amp[8];
  unsigned char usable[8];
  for (int i = 0; i < 8; i++) {
    p[i] = 11 + 0.1 * i;
    amp[i] = p[i] > 11.2 ? sqrt(0.08 * (p[i] - 11.2)) : 0;
    usable[i] = 1;
  }
  double onset, slope;
  size_t used;
  afsim_error err;
  CHECK(afsim_hopf_onset_fit(p, amp, usable, 8, 1e-4, 4, &onset, &slope, &used, &err) == AFSIM_OK);
  CHECK(used == 4);
  CHECK_CLOSE(onset, 11.2, 1e-10);
  CHECK_CLOSE(slope, 0.08, 1e-10);
  /* unusable points are skipped: a wrong value at 11.3 marked unusable does not matter */
  amp[3] = 5;
  usable[3] = 0;
  CHECK(afsim_hopf_onset_fit(p, amp, usable, 8, 1e-4, 4, &onset, &slope, &used, &err) == AFSIM_OK);
  CHECK_CLOSE(onset, 11.2, 1e-10);
  /* fewer than two oscillating values */
  for (int i = 0; i < 8; i++) amp[i] = 0;
  amp[7] = 1;
  CHECK(afsim_hopf_onset_fit(p, amp, NULL, 8, 1e-4, 4, &onset, &slope, &used, &err) == AFSIM_ERR_INPUT);
  CHECK(isnan(onset) && used == 1);
}

static void test_run(void) {
  afsim_config cfg;
  afsim_error err;
  const char *sets[] = {"beta=3", "R=1", "alpha=0.1", "L=25.132741228718345", "N=32", "T=20", "output.every=0.5"};
  CHECK(test_config_from(&cfg, sets, sizeof sets / sizeof sets[0]));
  const double values[3] = {10, 11.5, 12};
  afsim_bifurcation_opts o = test_vary_pe(values, 3);
  afsim_bifurcation_result res;
  CHECK(afsim_bifurcation_run(&cfg, &o, &res, &err) == AFSIM_OK);
  CHECK(res.npoints == 3 && res.points[1].value == 11.5);
  CHECK_CLOSE(res.transient, 10, 0);            /* default T / 2 */
  CHECK(res.site == 16);                         /* L / 2 */
  CHECK_CLOSE(res.linear_threshold, 11.2, 1e-9); /* Eq. (13): (16/3)(1.1 + R), k = 1 is mode 4 */
  CHECK_CLOSE(res.linear_k, 1, 1e-12);
  CHECK(strcmp(res.linear_class, "oscillatory") == 0);
  for (size_t i = 0; i < 3; i++) {
    CHECK_MSG(!res.points[i].failed, "%g: %s", res.points[i].value, res.points[i].status);
    for (size_t e = 0; e < res.points[i].nextrema; e++) CHECK(res.points[i].extrema_t[e] >= 10);
  }
  afsim_bifurcation_free(&res);
  /* another parameter: the threshold in R at Pe = 12 (Eq. 13 solved for R: 3 Pe / 16 - 1.1 = 1.15) */
  cfg.model.Pe = 12;
  const double rv[3] = {0.9, 1.0, 1.1};
  o.key = "R";
  o.values = rv;
  CHECK(afsim_bifurcation_run(&cfg, &o, &res, &err) == AFSIM_OK);
  CHECK_CLOSE(res.linear_threshold, 1.15, 1e-8);
  afsim_bifurcation_free(&res);
  /* bad input */
  o.key = "Pq";
  CHECK(afsim_bifurcation_run(&cfg, &o, &res, &err) == AFSIM_ERR_INPUT);
  o.key = "Pe";
  o.values = values;
  o.site = 100;
  CHECK(afsim_bifurcation_run(&cfg, &o, &res, &err) == AFSIM_ERR_INPUT);
  o.site = NAN;
  o.transient = 30;
  CHECK(afsim_bifurcation_run(&cfg, &o, &res, &err) == AFSIM_ERR_INPUT);
  const double down[3] = {12, 11.5, 10};
  o.transient = NAN;
  o.values = down;
  CHECK(afsim_bifurcation_run(&cfg, &o, &res, &err) == AFSIM_ERR_INPUT);
}

int main(void) {
  test_extrema();
  test_fit();
  test_run();
  return TEST_SUMMARY();
}
