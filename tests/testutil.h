/* Minimal assertions for afsim's C tests, and the helpers several tests share (tests/testutil.c,
 * linked into every test of the glob in tests/CMakeLists.txt). Each CHECK counts; main returns
 * TEST_SUMMARY(), which prints "N passed, N failed" and fails the test if any failed. */
#ifndef AFSIM_TESTUTIL_H
#define AFSIM_TESTUTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "afsim/analysis.h"
#include "afsim/config.h"
#include "afsim/pde.h"

/* The counts of the test's checks, the helpers' included (defined in testutil.c). */
extern int test_passed_count, test_failed_count;

#define CHECK(cond)                                                                       \
  do {                                                                                    \
    if (cond) test_passed_count++;                                                        \
    else {                                                                                \
      test_failed_count++;                                                                \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);            \
    }                                                                                     \
  } while (0)

#define CHECK_MSG(cond, ...)                                                              \
  do {                                                                                    \
    if (cond) test_passed_count++;                                                        \
    else {                                                                                \
      test_failed_count++;                                                                \
      fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond);            \
      fprintf(stderr, __VA_ARGS__);                                                       \
      fputc('\n', stderr);                                                                \
    }                                                                                     \
  } while (0)

/* |a - b| <= tol (absolute) */
#define CHECK_CLOSE(a, b, tol)                                                            \
  do {                                                                                    \
    double ca_ = (a), cb_ = (b), ct_ = (tol);                                             \
    if (fabs(ca_ - cb_) <= ct_) test_passed_count++;                                      \
    else {                                                                                \
      test_failed_count++;                                                                \
      fprintf(stderr, "%s:%d: CHECK_CLOSE failed: %s = %.17g, %s = %.17g, |diff| = %.3g > %.3g\n", \
              __FILE__, __LINE__, #a, ca_, #b, cb_, fabs(ca_ - cb_), ct_);                \
    }                                                                                     \
  } while (0)

/* |a - b| <= tol |b| (relative) */
#define CHECK_REL(a, b, tol) CHECK_CLOSE(a, b, (tol) * fabs((double)(b)))

#define TEST_SUMMARY()                                                                    \
  (printf("%d passed, %d failed\n", test_passed_count, test_failed_count),               \
   test_failed_count ? 1 : 0)

/* Directory for temporary files (AFSIM_TEST_TMP or /tmp). */
static inline const char *test_tmpdir(void) {
  const char *d = getenv("AFSIM_TEST_TMP");
  return d && *d ? d : "/tmp";
}

/* A finalized configuration from "key=value" assignments (NULL-terminated); each failure is a
 * failed check naming the assignment. */
afsim_config test_config_of(const char *first, ...);
/* The same from an array of n assignments, into *cfg; 1 if every one applied and it finalized. */
int test_config_from(afsim_config *cfg, const char *const *sets, size_t n);

/* The model of cfg; a failure is a failed check and ends the test (exit 1). */
afsim_pde *test_pde_of(const afsim_config *cfg);
/* Integrates u from t = 0 to T with scheme (step dt; adaptive: rtol and atol = 1e-3 rtol), no
 * samples; a failure is a failed check naming the scheme. steps (may be NULL) gets the step count. */
afsim_status test_integrate(afsim_pde *pde, double *u, const char *scheme, double dt, double T, double rtol,
                            unsigned long *steps);
/* Physical fields (A then I, npoints values each, malloc'd) of the spectral state u. */
double *test_fields_of(afsim_pde *pde, const double *u);
/* max |a - b| / max |b - 1| over n values: an error relative to the size of the pattern b. */
double test_rel_error(const double *a, const double *b, size_t n);

/* Conservation in a nonlinear run of pde from u (adaptive, rtol 1e-10, samples every 0.02 up to
 * T, expecting nsamples of them): the mean of I stays constant (relative drift < 1e-12) and the
 * change of the mean of A is the time integral of mean R A (1 - A) (Simpson's rule, to 1e-8),
 * a change above 1e-4 (the check is not vacuous). label starts the line printed. */
void test_check_conservation(afsim_pde *pde, double *u, double R, double T, int nsamples, const char *label);

/* Convergence order under dt halving: solve(scheme, dt) returns the field at the end (malloc'd,
 * n values) for dt = dt0, dt0 / 2, ... (steps values); each observed order log2(e_k-1 / e_k)
 * of the error against ref must be within tol of order. */
typedef double *(*test_solve_fn)(const char *scheme, double dt);
void test_check_order(test_solve_fn solve, const char *scheme, const double *ref, size_t n, double dt0, int steps,
                      double order, double tol);

/* Bifurcation options (afsim_bifurcation_defaults) varying Pe over n values, two runs in parallel. */
afsim_bifurcation_opts test_vary_pe(const double *values, size_t n);

/* A run's samples of A from t >= tmin (afsim_run_opts.on_sample with sample_ctx = the collector),
 * rows of np values into kymo (cap rows; those beyond are dropped); nt counts the rows kept. */
typedef struct test_collector {
  double tmin;
  size_t nt, cap;
  double *kymo;
} test_collector;
afsim_status test_collect(void *ctx, double t, const double *A, const double *Iv, size_t np, afsim_error *err);

#endif
