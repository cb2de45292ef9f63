/* Convergence on the benchmark case of the core issue (Pe = 18, R = 1, alpha = 0.1,
 * beta = 3, L = 150, N = 512, gauss initial condition, T = 20): imex-euler order 1,
 * etdrk4 order 4 under dt halving; adaptive error proportional to rtol and below 10 rtol. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/driver.h"
#include "afsim/pde.h"
#include "afsim/run.h"
#include "testutil.h"

static const double T = 20;

/* Gaussian bump of the default initial condition (A0 + 0.01 exp(-((x - L/2)/1)^2), I0). */
static void initial(afsim_pde *pde, double L, double *u) {
  size_t np = afsim_pde_npoints(pde);
  double *A = malloc(2 * np * sizeof(double));
  for (size_t j = 0; j < np; j++) {
    double d = afsim_pde_x(pde)[j] - L / 2;
    A[j] = 1 + 0.01 * exp(-d * d);
    A[np + j] = 1;
  }
  afsim_pde_from_physical(pde, A, A + np, u);
  free(A);
}

/* Solve and return A at T (npoints values). */
static double *solve(const char *scheme, double dt, double rtol, unsigned long *steps) {
  afsim_config cfg = test_config_of("time.T=20", NULL);
  afsim_pde *pde = test_pde_of(&cfg);
  double *u = malloc(afsim_pde_state_len(pde) * sizeof(double));
  initial(pde, cfg.domain.L, u);
  test_integrate(pde, u, scheme, dt, T, rtol, steps);
  double *A = test_fields_of(pde, u);
  free(u);
  afsim_pde_free(pde);
  return A;
}

/* A fixed-step scheme's solution (rtol unused). */
static double *solve_fixed(const char *scheme, double dt) { return solve(scheme, dt, 0, NULL); }

int main(void) {
  const size_t np = 512;
  unsigned long steps;
  double *ref = solve("adaptive", 1e-3, 1e-13, &steps);
  printf("reference: adaptive rtol 1e-13, %lu steps\n", steps);
  double *check = solve("etdrk4", 2.5e-3, 0, NULL);
  double ref_err = test_rel_error(check, ref, np);
  printf("etdrk4 dt 2.5e-3 vs reference: %.3e (consistent with the etdrk4 error constant below)\n", ref_err);
  CHECK(ref_err < 1e-7);
  free(check);

  /* imex-euler and etdrk4, dt halving */
  test_check_order(solve_fixed, "imex-euler", ref, np, 1e-3, 3, 1.0, 0.1);
  test_check_order(solve_fixed, "etdrk4", ref, np, 0.04, 3, 4.0, 0.4);
  /* adaptive: tolerance proportionality */
  double prev = 0;
  for (int q = 4; q <= 9; q++) {
    double rtol = pow(10, -q);
    double *a = solve("adaptive", 1e-3, rtol, &steps);
    double e = test_rel_error(a, ref, np);
    printf("adaptive rtol %.0e: error %.3e (%.2f rtol), %lu steps\n", rtol, e, e / rtol, steps);
    CHECK_MSG(e < 10 * rtol, "adaptive rtol %g: error %.3e", rtol, e);
    if (prev > 0) CHECK_MSG(prev / e > 3 && prev / e < 30, "error ratio per decade of rtol %.2f", prev / e);
    prev = e;
    free(a);
  }
  free(ref);
  return TEST_SUMMARY();
}
