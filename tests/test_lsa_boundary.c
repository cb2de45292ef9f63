/* Linear stability over the modes of a box: mode sets, classification and its two rules,
 * boundaries by bisection against the exact per-mode Pe onsets, the paper's beta claims,
 * continuation, least-squares fits, and bad input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/lsa.h"
#include "testutil.h"

/* The paper's 1D setting: L = 150, every mode up to k = 6 */
static afsim_lsa_problem paper_problem(double Pe, double R, double beta) {
  afsim_config cfg;
  afsim_error err;
  afsim_config_defaults(&cfg);
  afsim_config_finalize(&cfg, &err);
  afsim_lsa_problem pb;
  afsim_lsa_problem_from_config(&pb, &cfg);
  afsim_lsa_problem_set_modes(&pb, 0, 6, 0, &err);
  pb.model.Pe = Pe;
  pb.model.R = R;
  pb.model.beta = beta;
  return pb;
}

static void test_modes(void) {
  afsim_config cfg;
  afsim_error err;
  afsim_config_defaults(&cfg);
  CHECK(afsim_config_finalize(&cfg, &err) == AFSIM_OK);
  afsim_lsa_problem pb;
  afsim_lsa_problem_from_config(&pb, &cfg);
  CHECK(pb.nmax == 256 && pb.dim == 1 && pb.L == 150 && pb.as_follows_a0 && pb.is_follows_i0);
  CHECK(afsim_lsa_mode_count(&pb) == 256);
  CHECK(afsim_lsa_problem_set_modes(&pb, 0, 6, 0, &err) == AFSIM_OK);
  CHECK(afsim_lsa_mode_count(&pb) == (size_t)floor(6 * 150 / (2 * M_PI))); /* 143 */
  afsim_lsa_mode *m = malloc(afsim_lsa_mode_count(&pb) * sizeof *m);
  afsim_lsa_dispersion(&pb, m);
  CHECK(m[0].n == 1 && m[142].n == 143 && m[142].k <= 6 && 2 * M_PI * 144 / 150 > 6);
  CHECK_CLOSE(m[9].k, 2 * M_PI * 10 / 150, 1e-15);
  free(m);
  /* k exactly on a mode: 2 pi 10 / 150 is included */
  CHECK(afsim_lsa_problem_set_modes(&pb, 0, 2 * M_PI * 10 / 150, 0, &err) == AFSIM_OK);
  CHECK(afsim_lsa_mode_count(&pb) == 10);
  CHECK(afsim_lsa_problem_set_modes(&pb, 7, 0, 0, &err) == AFSIM_OK && afsim_lsa_mode_count(&pb) == 7);
  CHECK(afsim_lsa_problem_set_modes(&pb, 0, 0, 50, &err) == AFSIM_OK && pb.continuous);
  CHECK(afsim_lsa_mode_count(&pb) == 50);
  CHECK_CLOSE(pb.kmax, 2 * M_PI * 7 / 150, 1e-15);
  CHECK(afsim_lsa_problem_set_modes(&pb, 3, 2, 0, &err) == AFSIM_ERR_INPUT);
  CHECK(afsim_lsa_problem_set_modes(&pb, 3, 0, 10, &err) == AFSIM_ERR_INPUT);
  /* 2D: (n, m) with 0 <= n <= Nx/2, 0 <= m <= Ny/2, not (0, 0); |k| <= kmax by brute force */
  afsim_config_set(&cfg, "domain.dim=2", &err);
  afsim_config_set(&cfg, "Lx=5", &err);
  afsim_config_set(&cfg, "Ly=7", &err);
  afsim_config_set(&cfg, "Nx=16", &err);
  afsim_config_set(&cfg, "Ny=8", &err);
  CHECK(afsim_config_finalize(&cfg, &err) == AFSIM_OK);
  afsim_lsa_problem_from_config(&pb, &cfg);
  CHECK(afsim_lsa_mode_count(&pb) == 9 * 5 - 1);
  CHECK(afsim_lsa_problem_set_modes(&pb, 0, 4.2, 0, &err) == AFSIM_OK);
  size_t brute = 0;
  for (int n = 0; n < 50; n++)
    for (int mm = 0; mm < 50; mm++) {
      double kx = 2 * M_PI * n / 5, ky = 2 * M_PI * mm / 7;
      if ((n || mm) && kx * kx + ky * ky <= 4.2 * 4.2) brute++;
    }
  CHECK(afsim_lsa_mode_count(&pb) == brute);
  m = malloc(brute * sizeof *m);
  afsim_lsa_dispersion(&pb, m);
  for (size_t i = 0; i < brute; i++) {
    double re[2], im[2];
    afsim_lsa_mode2d(&pb.model, 5, 7, m[i].n, m[i].m, re, im);
    CHECK(re[0] == m[i].re[0] && im[0] == m[i].im[0] && m[i].k <= 4.2);
  }
  free(m);
  CHECK(afsim_lsa_problem_check(&pb, &err) == AFSIM_OK);
  CHECK(afsim_lsa_problem_set_modes(&pb, 0, 0.5, 0, &err) == AFSIM_OK);
  CHECK(afsim_lsa_problem_check(&pb, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "no mode"));
}

/* classify by hand from the dispersion relation */
static void classify_by_hand(const afsim_lsa_problem *pb, int *leading, int *any, int *mixed) {
  size_t nm = afsim_lsa_mode_count(pb);
  afsim_lsa_mode *m = malloc(nm * sizeof *m);
  afsim_lsa_dispersion(pb, m);
  size_t best = 0;
  int grow_real = 0, grow_cplx = 0;
  for (size_t i = 0; i < nm; i++) {
    if (m[i].re[0] > m[best].re[0]) best = i;
    if (m[i].re[0] > 0 && m[i].im[0] != 0) grow_cplx++;
    else if (m[i].re[0] > 0) grow_real++;
  }
  *leading = m[best].re[0] <= 0 ? 0 : m[best].im[0] != 0 ? 1 : 2;
  *any = grow_real + grow_cplx == 0 ? 0 : grow_cplx ? 1 : 2;
  *mixed = *leading == 1 && grow_real > 0;
  free(m);
}

static void test_classify(void) {
  /* the paper's Fig. 3 points (alpha = 0.1, R = 1) */
  struct { double Pe, beta; afsim_lsa_class expect; } pts[] = {
      {9, 1.2, AFSIM_LSA_STABLE}, {15, 1.2, AFSIM_LSA_OSCILLATORY}, {6, 1.1, AFSIM_LSA_STABLE},
      {6, 0.7, AFSIM_LSA_STATIONARY}, {5, 0.5, AFSIM_LSA_STATIONARY}, {14, 1.75, AFSIM_LSA_OSCILLATORY}};
  for (size_t i = 0; i < sizeof pts / sizeof pts[0]; i++) {
    afsim_lsa_problem pb = paper_problem(pts[i].Pe, 1, pts[i].beta);
    afsim_lsa_point pt;
    afsim_lsa_classify(&pb, &pt);
    CHECK_MSG(pt.cls == pts[i].expect, "Pe %g beta %g: %s", pts[i].Pe, pts[i].beta, afsim_lsa_class_name(pt.cls));
  }
  /* both rules and the flags, against classification by hand, over a range of points */
  int mixed_seen = 0, rules_differ = 0;
  for (double pe = 2; pe < 120; pe += 7.3)
    for (double beta = 0.3; beta < 3.2; beta += 0.45) {
      afsim_lsa_problem pb = paper_problem(pe, 1, beta);
      afsim_lsa_point pt;
      afsim_lsa_classify(&pb, &pt);
      int lead, any, mixed;
      classify_by_hand(&pb, &lead, &any, &mixed);
      CHECK((int)pt.cls_leading == lead && (int)pt.cls_any == any && pt.mixed == mixed);
      CHECK(pt.cls == pt.cls_leading);
      pb.rule = AFSIM_LSA_RULE_ANY_OSCILLATORY;
      afsim_lsa_point pt2;
      afsim_lsa_classify(&pb, &pt2);
      CHECK(pt2.cls == pt2.cls_any);
      mixed_seen += mixed;
      rules_differ += lead != any;
      CHECK(pt.growing == pt.growing_real + pt.growing_complex);
    }
  CHECK(rules_differ > 0);
  /* Pe = 70, R = 1, beta = 3: the leading mode is real, but complex modes grow too */
  afsim_lsa_problem pb = paper_problem(70, 1, 3);
  afsim_lsa_point pt;
  afsim_lsa_classify(&pb, &pt);
  CHECK(pt.cls_leading == AFSIM_LSA_STATIONARY && pt.cls_any == AFSIM_LSA_OSCILLATORY && pt.growing_complex > 0);
  /* a point where a real mode grows under a complex leading one exists near the
   * oscillatory/stationary boundary (R = 1, beta = 3: Pe = 61.9) */
  int found = 0;
  for (double pe = 50; pe < 62 && !found; pe += 0.05) {
    pb = paper_problem(pe, 1, 3);
    afsim_lsa_classify(&pb, &pt);
    found = pt.mixed;
  }
  CHECK(found);
  (void)mixed_seen;
}

/* 1 if pb with param just below (value - 1e-8) is of class below and just above (value + 1e-8) of class above. */
static int classes_across(const afsim_lsa_problem *pb, afsim_lsa_param param, double value, afsim_lsa_class below,
                          afsim_lsa_class above) {
  afsim_lsa_problem w = *pb;
  afsim_lsa_point lo, hi;
  afsim_lsa_set(&w, param, value - 1e-8);
  afsim_lsa_classify(&w, &lo);
  afsim_lsa_set(&w, param, value + 1e-8);
  afsim_lsa_classify(&w, &hi);
  return lo.cls == below && hi.cls == above;
}

static void test_onset_and_boundary(void) {
  /* the bisection boundary from Pe = 0 is the exact onset min over modes of the per-mode onsets */
  const double betas[] = {0.3, 0.5, 0.7, 0.9, 0.99, 1.1, 1.5, 2, 3, 5};
  double pe_beta_gt1 = NAN;
  for (int b = 0; b < 10; b++) {
    afsim_lsa_problem pb = paper_problem(0, 1, betas[b]);
    afsim_lsa_class oc;
    double onset = afsim_lsa_pe_onset(&pb, &oc, NULL, NULL);
    afsim_lsa_search s = {.param = AFSIM_LSA_PE, .from = 0, .to = 200};
    afsim_lsa_boundary bd;
    afsim_error err;
    CHECK(afsim_lsa_find_boundary(&pb, &s, &bd, &err) == AFSIM_OK);
    CHECK_MSG(fabs(bd.stable_to_unstable - onset) <= 5e-9, "beta %g: %.12g vs %.12g", betas[b], bd.stable_to_unstable,
              onset);
    CHECK(bd.first_unstable_class == oc && bd.unstable_above);
    CHECK(bd.evaluations > 200 && bd.evaluations < 400);
    /* paper Sec. 3: beta > 1 -> the threshold does not depend on beta and the first
     * instability is oscillatory; beta < 1 -> stationary */
    if (betas[b] > 1) {
      CHECK(bd.first_unstable_class == AFSIM_LSA_OSCILLATORY);
      if (isnan(pe_beta_gt1)) pe_beta_gt1 = bd.stable_to_unstable;
      CHECK_CLOSE(bd.stable_to_unstable, pe_beta_gt1, 1e-8);
    } else {
      CHECK(bd.first_unstable_class == AFSIM_LSA_STATIONARY);
      CHECK(bd.stable_to_unstable < pe_beta_gt1 || isnan(pe_beta_gt1));
    }
    /* the continuous-k closed form is the L -> infinity limit: close to the discrete one for L = 150 */
    afsim_lsa_analytic an;
    afsim_lsa_analytic_eval(&pb.model, 1, &an);
    CHECK(an.pe_c <= onset + 1e-12 && onset - an.pe_c < 0.01 * an.pe_c + 1e-3);
    CHECK(an.first_class == oc);
  }
  /* the beta < 1 thresholds do depend on beta */
  afsim_lsa_problem p1 = paper_problem(0, 1, 0.5), p2 = paper_problem(0, 1, 0.9);
  CHECK(afsim_lsa_pe_onset(&p1, NULL, NULL, NULL) < afsim_lsa_pe_onset(&p2, NULL, NULL, NULL) - 1);

  /* refine: the result is within tol/2 of the exact onset, whichever end is stable */
  afsim_lsa_problem pb = paper_problem(0, 1, 3);
  double onset = afsim_lsa_pe_onset(&pb, NULL, NULL, NULL);
  afsim_lsa_class ca, cb;
  long evals = 0;
  double x = afsim_lsa_refine(&pb, AFSIM_LSA_PE, AFSIM_LSA_STABLE_UNSTABLE, 30, 5, 1e-6, &ca, &cb, &evals);
  CHECK(fabs(x - onset) <= 5e-7 && ca == AFSIM_LSA_OSCILLATORY && cb == AFSIM_LSA_STABLE && evals > 20);
  x = afsim_lsa_refine(&pb, AFSIM_LSA_PE, AFSIM_LSA_STABLE_UNSTABLE, 5, 30, 1e-12, NULL, NULL, NULL);
  CHECK(fabs(x - onset) <= 1e-11);

  /* oscillatory -> stationary (R = 1, beta = 3): the classes on both sides of the result */
  afsim_lsa_search s = {.param = AFSIM_LSA_PE, .from = 0, .to = 200};
  afsim_lsa_boundary bd;
  afsim_error err;
  CHECK(afsim_lsa_find_boundary(&pb, &s, &bd, &err) == AFSIM_OK);
  CHECK(bd.stationary_above && bd.oscillatory_to_stationary > 55 && bd.oscillatory_to_stationary < 70);
  CHECK(classes_across(&pb, AFSIM_LSA_PE, bd.oscillatory_to_stationary, AFSIM_LSA_OSCILLATORY, AFSIM_LSA_STATIONARY));
  /* the same boundary when scanning down (from > to is refused; a reversed variable is not needed):
   * varying beta downward at Pe = 6: stable at 1.1, stationary at 0.7 (Fig. 3, middle row) */
  afsim_lsa_problem pbb = paper_problem(6, 1, 1);
  afsim_lsa_search sb = {.param = AFSIM_LSA_BETA, .from = 0.7, .to = 1.1};
  CHECK(afsim_lsa_find_boundary(&pbb, &sb, &bd, &err) == AFSIM_OK);
  CHECK(!bd.unstable_above && bd.first_unstable_class == AFSIM_LSA_STATIONARY);
  CHECK(classes_across(&pbb, AFSIM_LSA_BETA, bd.stable_to_unstable, AFSIM_LSA_STATIONARY, AFSIM_LSA_STABLE));
  /* a coarse scan whose one interval holds stable -> oscillatory -> stationary still finds both */
  s.scan = 1;
  CHECK(afsim_lsa_find_boundary(&pb, &s, &bd, &err) == AFSIM_OK);
  CHECK(fabs(bd.stable_to_unstable - onset) <= 5e-9 && isfinite(bd.oscillatory_to_stationary));
  CHECK(classes_across(&pb, AFSIM_LSA_PE, bd.oscillatory_to_stationary, AFSIM_LSA_OSCILLATORY, AFSIM_LSA_STATIONARY));
}

static void test_fit_and_continuation(void) {
  double x[6] = {0, 1, 2, 3, 4, 5}, y[6];
  for (int i = 0; i < 6; i++) y[i] = 2.5 + 34 * x[i];
  afsim_lsa_fit f;
  afsim_lsa_linear_fit(6, x, y, &f);
  CHECK(f.points == 6);
  CHECK_CLOSE(f.slope, 34, 1e-12);
  CHECK_CLOSE(f.intercept, 2.5, 1e-12);
  CHECK_CLOSE(f.rms, 0, 1e-12);
  /* through the origin: slope sum(x y) / sum(x^2) */
  double sxy = 0, sxx = 0;
  for (int i = 0; i < 6; i++) sxy += x[i] * y[i], sxx += x[i] * x[i];
  CHECK_CLOSE(f.slope_origin, sxy / sxx, 1e-12);
  /* points without a boundary (NAN) are skipped */
  y[2] = NAN;
  afsim_lsa_linear_fit(6, x, y, &f);
  CHECK(f.points == 5);
  CHECK_CLOSE(f.slope, 34, 1e-12);
  /* residuals of a known parabola y = x^2 on 0..5: line -10/3 + 5 x */
  for (int i = 0; i < 6; i++) y[i] = x[i] * x[i];
  afsim_lsa_linear_fit(6, x, y, &f);
  CHECK_CLOSE(f.slope, 5, 1e-12);
  CHECK_CLOSE(f.intercept, -10.0 / 3, 1e-12);

  /* continuation of Pe_c along R against the exact onsets */
  afsim_lsa_problem pb = paper_problem(0, 1, 3);
  double R[5] = {0.5, 1, 2, 3, 4};
  afsim_lsa_boundary b[5];
  afsim_lsa_fit fs, fo;
  afsim_lsa_search s = {.param = AFSIM_LSA_PE, .from = 0, .to = 200};
  afsim_error err;
  CHECK(afsim_lsa_continue_boundary(&pb, &s, AFSIM_LSA_R, 5, R, b, &fs, &fo, &err) == AFSIM_OK);
  double su[5];
  for (int i = 0; i < 5; i++) {
    afsim_lsa_problem w = pb;
    w.model.R = R[i];
    CHECK_CLOSE(b[i].stable_to_unstable, afsim_lsa_pe_onset(&w, NULL, NULL, NULL), 5e-9);
    su[i] = b[i].stable_to_unstable;
  }
  afsim_lsa_fit check;
  afsim_lsa_linear_fit(5, R, su, &check);
  CHECK(fs.points == 5 && fs.slope == check.slope && fs.intercept == check.intercept);
  CHECK(fo.points == 5 && fo.slope > 20 && fo.slope < 40);
  CHECK(afsim_lsa_continue_boundary(&pb, &s, AFSIM_LSA_PE, 5, R, b, &fs, &fo, &err) == AFSIM_ERR_INPUT);
}

static void test_bad_input(void) {
  afsim_lsa_problem pb = paper_problem(10, 1, 3);
  afsim_error err;
  afsim_lsa_boundary bd;
  afsim_lsa_search s = {.param = AFSIM_LSA_PE, .from = 5, .to = 5};
  CHECK(afsim_lsa_find_boundary(&pb, &s, &bd, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "from < to"));
  s = (afsim_lsa_search){.param = AFSIM_LSA_ALPHA, .from = -1, .to = 1};
  CHECK(afsim_lsa_find_boundary(&pb, &s, &bd, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "alpha"));
  s = (afsim_lsa_search){.param = AFSIM_LSA_A0, .from = 0.5, .to = 2};
  CHECK(afsim_lsa_find_boundary(&pb, &s, &bd, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "A0"));
  s = (afsim_lsa_search){.param = AFSIM_LSA_PE, .from = 0, .to = 5, .scan = -3};
  CHECK(afsim_lsa_find_boundary(&pb, &s, &bd, &err) == AFSIM_ERR_INPUT);
  /* A0 may vary freely when R = 0 (AS follows as 3 A0) */
  pb.model.R = 0;
  s = (afsim_lsa_search){.param = AFSIM_LSA_A0, .from = 0.5, .to = 2};
  CHECK(afsim_lsa_find_boundary(&pb, &s, &bd, &err) == AFSIM_OK);
  afsim_lsa_set(&pb, AFSIM_LSA_A0, 2);
  CHECK(pb.model.AS == 6 && afsim_lsa_get(&pb, AFSIM_LSA_A0) == 2);
  afsim_lsa_set(&pb, AFSIM_LSA_AS, 1);
  afsim_lsa_set(&pb, AFSIM_LSA_A0, 3);
  CHECK(pb.model.AS == 1);

  afsim_lsa_param param;
  const char *name;
  CHECK(afsim_lsa_param_lookup("Pe", &param, &name, &err) == AFSIM_OK && param == AFSIM_LSA_PE && !strcmp(name, "Pe"));
  CHECK(afsim_lsa_param_lookup("domain.L", &param, &name, &err) == AFSIM_OK && param == AFSIM_LSA_L);
  CHECK(afsim_lsa_param_lookup("model.beta", &param, NULL, &err) == AFSIM_OK && param == AFSIM_LSA_BETA);
  CHECK(afsim_lsa_param_lookup("Pee", &param, NULL, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "Pee"));
  CHECK(afsim_lsa_param_lookup("time.T", &param, NULL, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "does not enter"));

  afsim_lsa_axis ax;
  CHECK(afsim_lsa_axis_parse("Pe:0:40:321", &ax, &err) == AFSIM_OK && ax.param == AFSIM_LSA_PE && ax.start == 0 &&
        ax.stop == 40 && ax.count == 321);
  CHECK(afsim_lsa_axis_parse("beta:0:3:1", &ax, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "count"));
  CHECK(afsim_lsa_axis_parse("beta:3:3:10", &ax, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "start < stop"));
  CHECK(afsim_lsa_axis_parse("beta:0:3", &ax, &err) == AFSIM_ERR_INPUT);
  CHECK(afsim_lsa_axis_parse("bogus:0:3:4", &ax, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "bogus"));
  CHECK(afsim_lsa_axis_parse("R:0:x:4", &ax, &err) == AFSIM_ERR_INPUT);

  afsim_lsa_rule r;
  CHECK(afsim_lsa_rule_parse("any-oscillatory", &r, &err) == AFSIM_OK && r == AFSIM_LSA_RULE_ANY_OSCILLATORY);
  CHECK(afsim_lsa_rule_parse("majority", &r, &err) == AFSIM_ERR_INPUT);

  pb = paper_problem(10, 1, 3);
  CHECK(afsim_lsa_problem_check(&pb, &err) == AFSIM_OK);
  pb.model.A0 = 2;
  CHECK(afsim_lsa_problem_check(&pb, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "A0"));
  pb = paper_problem(10, -1, 3);
  CHECK(afsim_lsa_problem_check(&pb, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "model.R"));
}

int main(void) {
  test_modes();
  test_classify();
  test_onset_and_boundary();
  test_fit_and_continuation();
  test_bad_input();
  return TEST_SUMMARY();
}
