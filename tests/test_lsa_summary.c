/* What the commands and the Python module report of a stability problem (afsim/lsa_summary.h):
 * the summary's closed forms against the paper's Eq. (13) and the trace's critical wavenumber
 * in closed form, its onset over the modes against the classification just below and above it,
 * axis values, and boundary scans (alone and continued along R) against the exact onsets. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "afsim/lsa_summary.h"
#include "testutil.h"

/* The paper's 1D setting (alpha = 0.1, beta = 3, L = 150), modes up to k = 6 (set by main). */
static afsim_lsa_problem paper;
static afsim_lsa_problem paper_at(double Pe, double R) {
  afsim_lsa_problem pb = paper;
  pb.model.Pe = Pe, pb.model.R = R;
  return pb;
}

static void test_summary(void) {
  const double Rs[] = {0.25, 1, 2.5};
  for (size_t i = 0; i < 3; i++) {
    afsim_lsa_problem pb = paper_at(20, Rs[i]);
    afsim_lsa_summary s;
    afsim_lsa_summarize(&pb, &s);
    CHECK(s.kappa == 1);
    CHECK_REL(s.pe_eq13, 16.0 / 3 * (1.1 + Rs[i]), 1e-13);        /* the paper's Eq. (13) for alpha 0.1, beta 3 */
    CHECK_REL(s.k_c_trace, pow(Rs[i] / 1.1, 0.25), 1e-13);        /* k^4 = g / (kappa (1 + alpha)), g = R */
    CHECK(s.kmax_trace == sqrt(s.k2max_trace));
    CHECK(s.pe_c == fmin(s.pe_c_trace, s.pe_c_det) && s.pe_c_class == AFSIM_LSA_OSCILLATORY);
    CHECK(isfinite(s.pe_onset_modes) && s.pe_onset_modes >= s.pe_c * (1 - 1e-12));
    /* stable just below the onset over the modes; just above, one mode grows: that of the summary */
    afsim_lsa_point pt;
    pb.model.Pe = s.pe_onset_modes * (1 - 1e-9);
    afsim_lsa_classify(&pb, &pt);
    CHECK(pt.cls == AFSIM_LSA_STABLE);
    pb.model.Pe = s.pe_onset_modes * (1 + 1e-9);
    afsim_lsa_classify(&pb, &pt);
    CHECK_MSG(pt.cls == s.pe_onset_class && pt.n == s.pe_onset_n && pt.growing >= 1, "R = %g: class %d mode %d",
              Rs[i], (int)pt.cls, pt.n);
  }
}

static void test_axis(void) {
  afsim_lsa_axis a;
  afsim_error err;
  CHECK(afsim_lsa_axis_parse("R:0:4:9", &a, &err) == AFSIM_OK);
  for (size_t i = 0; i < 9; i++) CHECK(afsim_lsa_axis_value(&a, i) == 0.5 * (double)i); /* exact in binary */
  CHECK(afsim_lsa_axis_parse("Pe:0.1:0.7:3", &a, &err) == AFSIM_OK);
  CHECK(afsim_lsa_axis_value(&a, 0) == 0.1 && afsim_lsa_axis_value(&a, 2) == 0.7); /* ends exact */
}

static void test_scans(void) {
  afsim_lsa_problem pb = paper_at(0, 1);
  afsim_lsa_search s = {.param = AFSIM_LSA_PE, .from = 0, .to = 200, .scan = 200, .tol = 1e-10};
  afsim_lsa_boundary_scan sc;
  afsim_error err;
  afsim_lsa_summary sum;
  afsim_lsa_summarize(&pb, &sum);
  CHECK(afsim_lsa_boundary_scan_run(&pb, &s, NULL, &sc, &err) == AFSIM_OK);
  CHECK(sc.along == -1 && sc.count == 1 && isnan(sc.values[0]) && sc.wall_s >= 0);
  CHECK_CLOSE(sc.b[0].stable_to_unstable, sum.pe_onset_modes, 1e-8);
  CHECK(sc.b[0].first_unstable_class == AFSIM_LSA_OSCILLATORY && sc.evaluations == sc.b[0].evaluations);
  afsim_lsa_boundary_scan_free(&sc);
  /* continued along R: the exact onset at every R, and the evaluations summed over the records */
  afsim_lsa_axis along;
  CHECK(afsim_lsa_axis_parse("R:0.5:2.5:5", &along, &err) == AFSIM_OK);
  CHECK(afsim_lsa_boundary_scan_run(&pb, &s, &along, &sc, &err) == AFSIM_OK);
  CHECK(sc.along == (int)AFSIM_LSA_R && sc.count == 5 && sc.fit_stable.points == 5);
  long evals = 0;
  for (size_t i = 0; i < sc.count; i++) {
    afsim_lsa_problem at = paper_at(0, afsim_lsa_axis_value(&along, i));
    CHECK(sc.values[i] == afsim_lsa_axis_value(&along, i));
    CHECK_CLOSE(sc.b[i].stable_to_unstable, afsim_lsa_pe_onset(&at, NULL, NULL, NULL), 1e-8);
    evals += sc.b[i].evaluations;
  }
  CHECK(sc.evaluations == evals && evals > 0);
  afsim_lsa_boundary_scan_free(&sc);
  afsim_lsa_boundary_scan_free(&sc); /* twice: nothing left to free */
  /* along the varied parameter, or an empty range: input errors, and free is still safe */
  CHECK(afsim_lsa_axis_parse("Pe:0:4:3", &along, &err) == AFSIM_OK);
  CHECK(afsim_lsa_boundary_scan_run(&pb, &s, &along, &sc, &err) == AFSIM_ERR_INPUT);
  afsim_lsa_boundary_scan_free(&sc);
  s.to = s.from;
  CHECK(afsim_lsa_boundary_scan_run(&pb, &s, NULL, &sc, &err) == AFSIM_ERR_INPUT);
  afsim_lsa_boundary_scan_free(&sc);
}

int main(void) {
  afsim_config cfg;
  afsim_error err;
  afsim_config_defaults(&cfg);
  CHECK(afsim_config_finalize(&cfg, &err) == AFSIM_OK);
  afsim_lsa_problem_from_config(&paper, &cfg);
  CHECK(afsim_lsa_problem_set_modes(&paper, 0, 6, 0, &err) == AFSIM_OK);
  CHECK(paper.model.alpha == 0.1 && paper.model.beta == 3 && paper.L == 150);
  test_summary();
  test_axis();
  test_scans();
  return TEST_SUMMARY();
}
