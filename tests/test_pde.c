/* The 1D model's right-hand side against answers known independently:
 * the linear regime (exp(J t) with the paper's Jacobian, Eq. 10), conservation laws,
 * a manufactured solution (linear stress: everything in closed form), and the velocity
 * equation (Eq. 9) checked with finite differences for the saturating stress. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/driver.h"
#include "afsim/model.h"
#include "afsim/pde.h"
#include "expm2.h"
#include "testutil.h"

static afsim_config base_config(double Pe, double beta, double L, int N) {
  afsim_config cfg;
  afsim_config_defaults(&cfg);
  char buf[64];
  afsim_error err;
  snprintf(buf, sizeof buf, "model.Pe=%.17g", Pe);
  afsim_config_set(&cfg, buf, &err);
  snprintf(buf, sizeof buf, "model.beta=%.17g", beta);
  afsim_config_set(&cfg, buf, &err);
  snprintf(buf, sizeof buf, "domain.L=%.17g", L);
  afsim_config_set(&cfg, buf, &err);
  snprintf(buf, sizeof buf, "domain.N=%d", N);
  afsim_config_set(&cfg, buf, &err);
  CHECK(afsim_config_finalize(&cfg, &err) == AFSIM_OK);
  return cfg;
}

static int classify(const double J[2][2]) {
  double re[2], im[2];
  afsim_eig2(J, re, im);
  if (re[0] <= 0) return 0;
  return im[0] != 0 ? 1 : 2;
}

static void integrate(afsim_pde *pde, double *u, double T, const char *scheme, double rtol) {
  afsim_driver_opts o = {.stepper = afsim_stepper_lookup(scheme), .t0 = 0, .T = T, .dt = 1e-3, .every = T,
                         .rtol = rtol, .atol = 1e-18};
  afsim_stats st;
  afsim_error err;
  afsim_status rc = afsim_integrate(afsim_pde_system(pde), u, &o, NULL, &st, NULL, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s", err.msg);
}

static void test_linear_regime(double Pe, double beta, int expected_class) {
  const int n = 4, N = 64;
  double L = 2 * M_PI * n / 1.0; /* k_4 = 1: near the most unstable band */
  afsim_config cfg = base_config(Pe, beta, L, N);
  double k = 2 * M_PI * n / L, J[2][2];
  afsim_model_jacobian(&cfg.model, k * k, 1, J);
  CHECK_MSG(classify(J) == expected_class, "Pe %g beta %g: class %d expected %d", Pe, beta, classify(J),
            expected_class);
  afsim_pde *pde;
  afsim_error err;
  CHECK(afsim_pde_create(&pde, &cfg, &err) == AFSIM_OK);
  size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde);
  double *A = malloc(np * sizeof(double)), *Iv = malloc(np * sizeof(double)), *u = malloc(len * sizeof(double));
  const double amp = 1e-7;
  for (size_t j = 0; j < np; j++) {
    A[j] = 1 + amp * cos(k * afsim_pde_x(pde)[j]);
    Iv[j] = 1;
  }
  afsim_pde_from_physical(pde, A, Iv, u);
  const double T = 6;
  integrate(pde, u, T, "adaptive", 1e-10);
  double E[2][2];
  expm2(J, T, E);
  /* cos(kx) has coefficient amp/2 at mode n */
  double complex a = u[2 * n] + I * u[2 * n + 1];
  size_t nm = len / 4;
  double complex b = u[2 * (nm + n)] + I * u[2 * (nm + n) + 1];
  double ea = E[0][0] * amp / 2, eb = E[1][0] * amp / 2;
  double scale = fmax(fabs(ea), fabs(eb));
  printf("linear regime Pe %g beta %g (class %d): A_n %.6e (exact %.6e), I_n %.6e (exact %.6e)\n", Pe, beta,
         expected_class, creal(a), ea, creal(b), eb);
  CHECK_CLOSE(creal(a), ea, 1e-5 * scale);
  CHECK_CLOSE(creal(b), eb, 1e-5 * scale);
  CHECK(fabs(cimag(a)) < 1e-5 * scale && fabs(cimag(b)) < 1e-5 * scale);
  free(A);
  free(Iv);
  free(u);
  afsim_pde_free(pde);
}

/* Manufactured solution with the linear stress f = ca A + ci I:
 *   A_e = 1 + e1 cos(th1), th1 = k x + w1 t;   I_e = 1 + e2 cos(th2), th2 = 2 k x - w2 t
 * v_e = -Pe [ca e1 k sin th1 / (1 + k^2) + ci e2 2k sin th2 / (1 + 4k^2)] solves v'' - v = -Pe f'. */
typedef struct mms { double k, e1, e2, w1, w2, Pe, ca, ci, R, alpha; } mms;

static void mms_fields(const mms *m, double x, double t, double *A, double *Iv) {
  *A = 1 + m->e1 * cos(m->k * x + m->w1 * t);
  *Iv = 1 + m->e2 * cos(2 * m->k * x - m->w2 * t);
}

static void mms_forcing(void *ctx, double t, size_t np, const double *x, const double *y, double *gA, double *gI) {
  (void)y;
  const mms *m = ctx;
  double k = m->k;
  for (size_t j = 0; j < np; j++) {
    double th1 = k * x[j] + m->w1 * t, th2 = 2 * k * x[j] - m->w2 * t;
    double A = 1 + m->e1 * cos(th1), Iv = 1 + m->e2 * cos(th2);
    double At = -m->e1 * m->w1 * sin(th1), Ax = -m->e1 * k * sin(th1), Axx = -m->e1 * k * k * cos(th1);
    double It = m->e2 * m->w2 * sin(th2), Ix = -m->e2 * 2 * k * sin(th2), Ixx = -m->e2 * 4 * k * k * cos(th2);
    double c1 = m->Pe * m->ca * m->e1 * k / (1 + k * k), c2 = m->Pe * m->ci * m->e2 * 2 * k / (1 + 4 * k * k);
    double v = -(c1 * sin(th1) + c2 * sin(th2));
    double vx = -(c1 * k * cos(th1) + c2 * 2 * k * cos(th2));
    gA[j] = At + (vx * A + v * Ax) - Axx - m->R * A * (1 - A);
    gI[j] = It + (vx * Iv + v * Ix) - m->alpha * Ixx;
  }
}

static void test_manufactured(const char *scheme, double rtol_or_dt, double tol) {
  afsim_config cfg = base_config(18, 3, 2 * M_PI * 3, 32);
  cfg.model.stress = AFSIM_STRESS_LINEAR;
  mms m = {.k = 1.0, .e1 = 0.2, .e2 = 0.15, .w1 = 0.7, .w2 = 1.3, .Pe = cfg.model.Pe,
           .ca = (1 + cfg.model.beta) / cfg.model.AS, .ci = (1 - cfg.model.beta) / cfg.model.IS, .R = cfg.model.R,
           .alpha = cfg.model.alpha};
  m.k = 2 * M_PI * 3 / cfg.domain.L;
  afsim_pde *pde;
  afsim_error err;
  CHECK(afsim_pde_create(&pde, &cfg, &err) == AFSIM_OK);
  afsim_pde_set_forcing(pde, mms_forcing, &m);
  size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde);
  double *A = malloc(np * sizeof(double)), *Iv = malloc(np * sizeof(double)), *u = malloc(len * sizeof(double));
  const double *x = afsim_pde_x(pde);
  for (size_t j = 0; j < np; j++) mms_fields(&m, x[j], 0, &A[j], &Iv[j]);
  afsim_pde_from_physical(pde, A, Iv, u);
  double T = 2;
  afsim_driver_opts o = {.stepper = afsim_stepper_lookup(scheme), .t0 = 0, .T = T, .dt = rtol_or_dt, .every = T,
                         .rtol = rtol_or_dt, .atol = 1e-14};
  afsim_stats st;
  CHECK(afsim_integrate(afsim_pde_system(pde), u, &o, NULL, &st, NULL, &err) == AFSIM_OK);
  afsim_pde_to_physical(pde, u, A, Iv);
  double emax = 0;
  for (size_t j = 0; j < np; j++) {
    double ae, ie;
    mms_fields(&m, x[j], T, &ae, &ie);
    emax = fmax(emax, fmax(fabs(A[j] - ae), fabs(Iv[j] - ie)));
  }
  printf("manufactured solution (%s): max error %.3e after %lu steps\n", scheme, emax, st.steps);
  CHECK_MSG(emax < tol, "max error %.3e", emax);
  free(A);
  free(Iv);
  free(u);
  afsim_pde_free(pde);
}

/* Eq. (9), v'' - v = -Pe f', for the saturating stress: residual by 8th-order finite differences. */
static void test_velocity_equation(void) {
  afsim_config cfg = base_config(18, 3, 20, 256);
  afsim_pde *pde;
  afsim_error err;
  CHECK(afsim_pde_create(&pde, &cfg, &err) == AFSIM_OK);
  size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde);
  double *A = malloc(np * sizeof(double)), *Iv = malloc(np * sizeof(double)), *u = malloc(len * sizeof(double));
  double *v = malloc(np * sizeof(double)), *f = malloc(np * sizeof(double));
  const double *x = afsim_pde_x(pde);
  double kk = 2 * M_PI / cfg.domain.L;
  for (size_t j = 0; j < np; j++) {
    A[j] = 1 + 0.5 * cos(kk * x[j]) + 0.2 * sin(2 * kk * x[j]);
    Iv[j] = 1 + 0.3 * sin(kk * x[j] + 1);
    f[j] = afsim_stress(&cfg.model, A[j], Iv[j]);
  }
  afsim_pde_from_physical(pde, A, Iv, u);
  afsim_pde_velocity(pde, u, v);
  double h = cfg.domain.L / np, rmax = 0, vmax = 0;
  /* 8th-order central differences */
  static const double d1[5] = {0, 4.0 / 5, -1.0 / 5, 4.0 / 105, -1.0 / 280};
  static const double d2[5] = {-205.0 / 72, 8.0 / 5, -1.0 / 5, 8.0 / 315, -1.0 / 560};
  for (size_t j = 0; j < np; j++) {
    double vxx = d2[0] * v[j], fx = 0;
    for (int q = 1; q <= 4; q++) {
      size_t jp = (j + q) % np, jm = (j + np - q) % np;
      vxx += d2[q] * (v[jp] + v[jm]);
      fx += d1[q] * (f[jp] - f[jm]);
    }
    vxx /= h * h;
    fx /= h;
    rmax = fmax(rmax, fabs(vxx - v[j] + cfg.model.Pe * fx));
    vmax = fmax(vmax, fabs(v[j]));
  }
  printf("velocity equation residual %.3e (max |v| %.3f)\n", rmax, vmax);
  CHECK(vmax > 0.1);
  CHECK(rmax < 1e-6 * vmax);
  free(A);
  free(Iv);
  free(u);
  free(v);
  free(f);
  afsim_pde_free(pde);
}

/* Conservation: the integral of I is constant; d/dt int A = R int A (1 - A). */
static void test_conservation(void) {
  afsim_config cfg = base_config(18, 3, 30, 128);
  afsim_pde *pde;
  afsim_error err;
  CHECK(afsim_pde_create(&pde, &cfg, &err) == AFSIM_OK);
  size_t len = afsim_pde_state_len(pde);
  double *u = malloc(len * sizeof(double));
  size_t np = afsim_pde_npoints(pde);
  double *A = malloc(2 * np * sizeof(double));
  for (size_t j = 0; j < np; j++) {
    double d = afsim_pde_x(pde)[j] - 15;
    A[j] = 1 + 0.3 * exp(-d * d / 4);
    A[np + j] = 1;
  }
  afsim_pde_from_physical(pde, A, A + np, u);
  free(A);
  test_check_conservation(pde, u, cfg.model.R, 4, 201, "conservation");
  free(u);
  afsim_pde_free(pde);
}

int main(void) {
  test_linear_regime(5, 3, 0);    /* stable */
  test_linear_regime(13, 3, 1);   /* oscillatory */
  test_linear_regime(8, 0.5, 2);  /* stationary */
  test_manufactured("adaptive", 1e-11, 1e-10);
  test_manufactured("etdrk4", 2e-3, 1e-10);
  test_velocity_equation();
  test_conservation();
  return TEST_SUMMARY();
}
