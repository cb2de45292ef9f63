/* The time-steppers on the 2D model (Sec. 5), as on the 1D benchmark case: imex-euler
 * order 1 and etdrk4 order 4 under dt halving; adaptive error proportional to rtol and below
 * 10 rtol. Case: Pe = 40, beta = 3, R = 1, alpha = 0.1, eps = 3, Lx = 5, Ly = 4, 48 x 40 grid,
 * Gaussian bump of amplitude 0.2 at the centre, T = 4 (nonlinear: the bump has grown into a
 * pulsating ring by then). Errors against adaptive at rtol 1e-12, relative to the size of
 * the pattern. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/driver.h"
#include "afsim/pde.h"
#include "afsim/run.h"
#include "testutil.h"

static const double T = 4;

/* A at T (npoints values) from the scheme with step dt or tolerance rtol. */
static double *solve(const char *scheme, double dt, double rtol, unsigned long *steps) {
  afsim_config cfg = test_config_of("domain.dim=2", "domain.Lx=5", "domain.Ly=4", "domain.Nx=48", "domain.Ny=40",
                                    "model.Pe=40", "init.amp=0.2", "time.T=4", NULL);
  afsim_pde *pde = test_pde_of(&cfg);
  double *u = malloc(afsim_pde_state_len(pde) * sizeof(double));
  afsim_error err;
  CHECK(afsim_initial_condition(&cfg, pde, u, &err) == AFSIM_OK);
  test_integrate(pde, u, scheme, dt, T, rtol, steps);
  double *A = test_fields_of(pde, u);
  free(u);
  afsim_pde_free(pde);
  return A;
}

/* A fixed-step scheme's solution (rtol 1e-6, unused). */
static double *solve_fixed(const char *scheme, double dt) { return solve(scheme, dt, 1e-6, NULL); }

static size_t npoints(void) { return 48 * 40; }

int main(void) {
  unsigned long steps;
  double *ref = solve("adaptive", 1e-3, 1e-12, &steps);
  double size = 0;
  for (size_t j = 0; j < npoints(); j++) size = fmax(size, fabs(ref[j] - 1));
  printf("reference: adaptive rtol 1e-12, %lu steps; pattern size max |A - 1| = %.4f\n", steps, size);
  CHECK(size > 0.1); /* nonlinear regime */
  test_check_order(solve_fixed, "imex-euler", ref, npoints(), 2e-3, 3, 1.0, 0.1);
  test_check_order(solve_fixed, "etdrk4", ref, npoints(), 0.04, 3, 4.0, 0.4);
  double prev = 0;
  for (int k = 4; k <= 9; k++) {
    double rtol = pow(10, -k);
    double *A = solve("adaptive", 1e-3, rtol, &steps);
    double e = test_rel_error(A, ref, npoints());
    free(A);
    printf("adaptive rtol %.0e: error %.3e (%.2f rtol), %lu steps\n", rtol, e, e / rtol, steps);
    CHECK_MSG(e < 10 * rtol, "adaptive rtol %g: error %g", rtol, e);
    if (k > 4) CHECK_MSG(e < prev, "adaptive: error does not fall with rtol (%g after %g)", e, prev);
    prev = e;
  }
  free(ref);
  return TEST_SUMMARY();
}
