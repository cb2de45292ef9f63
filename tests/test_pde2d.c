/* The 2D model of Sec. 5 against answers known independently:
 *  - the velocity: the full 2x2 force balance of Eqs. (22)-(23), solved per Fourier mode by
 *    Cramer's rule, against afsim's closed form v_hat = i k Pe f_hat / (1 + kappa |k|^2)
 *    (docs/2d.md derives the reduction), for a random f; and a plane-wave stress in closed form;
 *  - y-independent (and x-independent) data with eps = 0 reproduce the 1D solver's run;
 *  - oriented plane waves (n, m), n, m != 0, follow exp(J t) with the 2D Jacobian (Eq. 10
 *    with |k|^2 and kappa = 1 + eps);
 *  - a manufactured solution (linear stress, two oblique waves): the whole 2D right-hand side;
 *  - conservation of the integral of I, and d/dt int A = R int A (1 - A);
 *  - the x <-> y and reflection symmetries of a centred bump on a square;
 *  - two FFTW/OpenMP threads give the one-thread result;
 *  - the watchdog names (x, y) of a singular point. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/driver.h"
#include "afsim/lsa.h"
#include "afsim/model.h"
#include "afsim/pde.h"
#include "afsim/run.h"
#include "expm2.h"
#include "testutil.h"

/* Eqs. (22)-(23) for the mode with derivative wavenumbers (kx, ky):
 *   -(kappa kx^2 + ky^2) U - eps kx ky V + i kx Pe F = U
 *   -(kx^2 + kappa ky^2) V - eps kx ky U + i ky Pe F = V
 * residuals of a candidate (U, V), and the exact solution by Cramer's rule. */
static void force_balance(double kx, double ky, double eps, double Pe, double complex F, double complex U,
                          double complex V, double complex res[2]) {
  double kappa = 1 + eps;
  res[0] = -(kappa * kx * kx + ky * ky) * U - eps * kx * ky * V + I * kx * Pe * F - U;
  res[1] = -(kx * kx + kappa * ky * ky) * V - eps * kx * ky * U + I * ky * Pe * F - V;
}

static void solve_2x2(double kx, double ky, double eps, double Pe, double complex F, double complex *U,
                      double complex *V) {
  double kappa = 1 + eps;
  double m11 = 1 + kappa * kx * kx + ky * ky, m12 = eps * kx * ky, m22 = 1 + kx * kx + kappa * ky * ky;
  double complex r1 = I * kx * Pe * F, r2 = I * ky * Pe * F;
  double det = m11 * m22 - m12 * m12;
  *U = (r1 * m22 - m12 * r2) / det;
  *V = (m11 * r2 - m12 * r1) / det;
}

/* The velocity afsim computes satisfies both force balances for a random f, equals the
 * Cramer solution of the 2x2 system, and that solution equals the closed form. */
static void test_velocity_2x2(void) {
  afsim_config cfg = test_config_of("domain.dim=2", "domain.Nx=32", "domain.Ny=24", "domain.Lx=5", "domain.Ly=7",
                               "model.Pe=40", "model.eps=3", NULL);
  afsim_pde *pde = test_pde_of(&cfg);
  afsim_spectral *sp = afsim_pde_spectral(pde);
  size_t np = afsim_pde_npoints(pde), nm = afsim_spectral_nmodes(sp), len = afsim_pde_state_len(pde);
  double *A = malloc(2 * np * sizeof(double)), *Iv = A + np, *u = malloc(len * sizeof(double));
  double *f = malloc(np * sizeof(double)), *vel = malloc(2 * np * sizeof(double));
  double complex *fh = malloc(nm * sizeof *fh), *vh = malloc(2 * nm * sizeof *vh);
  afsim_rng rng;
  afsim_rng_seed(&rng, 7);
  for (size_t j = 0; j < np; j++) {
    A[j] = 1 + 0.8 * (2 * afsim_rng_uniform(&rng) - 1);
    Iv[j] = 1 + 0.8 * (2 * afsim_rng_uniform(&rng) - 1);
  }
  afsim_pde_from_physical(pde, A, Iv, u);
  afsim_pde_to_physical(pde, u, A, Iv); /* the fields the state represents */
  for (size_t j = 0; j < np; j++) f[j] = afsim_stress(&cfg.model, A[j], Iv[j]);
  afsim_pde_velocity(pde, u, vel);
  afsim_spectral_forward(sp, 1, f, fh);
  afsim_spectral_forward(sp, 2, vel, vh);
  const double *kx = afsim_spectral_kd(sp, 0), *ky = afsim_spectral_kd(sp, 1);
  double eps = cfg.model.eps, Pe = cfg.model.Pe, kappa = 1 + eps;
  double res_max = 0, diff_max = 0, closed_max = 0, scale = 0;
  for (size_t m = 0; m < nm; m++) {
    double complex res[2], U, V;
    force_balance(kx[m], ky[m], eps, Pe, fh[m], vh[m], vh[nm + m], res);
    solve_2x2(kx[m], ky[m], eps, Pe, fh[m], &U, &V);
    double complex Uc = I * kx[m] * Pe * fh[m] / (1 + kappa * (kx[m] * kx[m] + ky[m] * ky[m]));
    double complex Vc = I * ky[m] * Pe * fh[m] / (1 + kappa * (kx[m] * kx[m] + ky[m] * ky[m]));
    double s = Pe * hypot(kx[m], ky[m]) * cabs(fh[m]); /* size of the forcing of this mode */
    scale = fmax(scale, s);
    res_max = fmax(res_max, fmax(cabs(res[0]), cabs(res[1])));
    diff_max = fmax(diff_max, fmax(cabs(U - vh[m]), cabs(V - vh[nm + m])));
    closed_max = fmax(closed_max, fmax(cabs(U - Uc), cabs(V - Vc)));
  }
  printf("velocity 2x2: residual %.3e, |afsim - Cramer| %.3e, |Cramer - closed form| %.3e (forcing scale %.3e)\n",
         res_max, diff_max, closed_max, scale);
  CHECK(scale > 1e-2); /* random f: every mode is forced */
  CHECK(res_max <= 1e-12 * scale);
  CHECK(diff_max <= 1e-12 * scale);
  CHECK(closed_max <= 1e-12 * scale);
  free(A);
  free(u);
  free(f);
  free(vel);
  free(fh);
  free(vh);
  afsim_pde_free(pde);
}

/* Linear stress and A = 1 + e cos(theta), theta = kx x + ky y: f = ca A + ci I and
 * v = -Pe ca e k sin(theta) / (1 + kappa |k|^2) in closed form (physical space). */
static void test_velocity_plane_wave(void) {
  afsim_config cfg = test_config_of("domain.dim=2", "domain.Nx=32", "domain.Ny=16", "domain.Lx=6", "domain.Ly=4",
                               "model.Pe=25", "model.eps=3", "model.stress=linear", NULL);
  afsim_pde *pde = test_pde_of(&cfg);
  size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde);
  double *A = malloc(2 * np * sizeof(double)), *Iv = A + np, *u = malloc(len * sizeof(double));
  double *vel = malloc(2 * np * sizeof(double));
  const double *x = afsim_pde_x(pde), *y = afsim_pde_y(pde);
  double kx = 2 * M_PI * 3 / 6.0, ky = -2 * M_PI * 2 / 4.0, e = 0.3, e2 = 0.2;
  double ca = (1 + cfg.model.beta) / cfg.model.AS, ci = (1 - cfg.model.beta) / cfg.model.IS;
  double kappa = 1 + cfg.model.eps, k2 = kx * kx + ky * ky;
  double kx2 = 2 * M_PI / 6.0, k22 = kx2 * kx2; /* I varies along x only */
  for (size_t j = 0; j < np; j++) {
    A[j] = 1 + e * cos(kx * x[j] + ky * y[j]);
    Iv[j] = 1 + e2 * sin(kx2 * x[j]);
  }
  afsim_pde_from_physical(pde, A, Iv, u);
  afsim_pde_velocity(pde, u, vel);
  double err_max = 0, vmax = 0;
  for (size_t j = 0; j < np; j++) {
    double th = kx * x[j] + ky * y[j];
    double a = -cfg.model.Pe * ca * e * sin(th) / (1 + kappa * k2);
    double b = cfg.model.Pe * ci * e2 * cos(kx2 * x[j]) / (1 + kappa * k22);
    double ue = a * kx + b * kx2, ve = a * ky;
    err_max = fmax(err_max, fmax(fabs(vel[j] - ue), fabs(vel[np + j] - ve)));
    vmax = fmax(vmax, fmax(fabs(ue), fabs(ve)));
  }
  printf("velocity plane wave: max error %.3e (max |v| %.3f)\n", err_max, vmax);
  CHECK(vmax > 0.1);
  CHECK(err_max <= 1e-12 * vmax);
  free(A);
  free(u);
  free(vel);
  afsim_pde_free(pde);
}

/* Manufactured solution with the linear stress f = ca A + ci I, two oblique plane waves:
 *   A_e = 1 + e1 cos(th1), th1 = k1 . x + w1 t;   I_e = 1 + e2 cos(th2), th2 = k2 . x - w2 t,
 * v_e = -Pe [ca e1 sin(th1) k1 / (1 + kappa |k1|^2) + ci e2 sin(th2) k2 / (1 + kappa |k2|^2)]
 * solves Eqs. (22)-(23); the forcing that makes (A_e, I_e) exact is added to N. */
typedef struct mms2 { double k1[2], k2[2], e1, e2, w1, w2, Pe, ca, ci, R, alpha, kappa; } mms2;

static void mms2_forcing(void *ctx, double t, size_t np, const double *x, const double *y, double *gA, double *gI) {
  const mms2 *m = ctx;
  double q1 = m->k1[0] * m->k1[0] + m->k1[1] * m->k1[1], q2 = m->k2[0] * m->k2[0] + m->k2[1] * m->k2[1];
  double c1 = m->Pe * m->ca * m->e1 / (1 + m->kappa * q1), c2 = m->Pe * m->ci * m->e2 / (1 + m->kappa * q2);
  for (size_t j = 0; j < np; j++) {
    double th1 = m->k1[0] * x[j] + m->k1[1] * y[j] + m->w1 * t, th2 = m->k2[0] * x[j] + m->k2[1] * y[j] - m->w2 * t;
    double s1 = sin(th1), s2 = sin(th2), co1 = cos(th1), co2 = cos(th2);
    double A = 1 + m->e1 * co1, Iv = 1 + m->e2 * co2;
    double vx = -(c1 * s1 * m->k1[0] + c2 * s2 * m->k2[0]), vy = -(c1 * s1 * m->k1[1] + c2 * s2 * m->k2[1]);
    double divv = -(c1 * co1 * q1 + c2 * co2 * q2);
    double Ax = -m->e1 * s1 * m->k1[0], Ay = -m->e1 * s1 * m->k1[1];
    double Ix = -m->e2 * s2 * m->k2[0], Iy = -m->e2 * s2 * m->k2[1];
    double At = -m->e1 * m->w1 * s1, It = m->e2 * m->w2 * s2;
    gA[j] = At + (A * divv + vx * Ax + vy * Ay) + m->e1 * q1 * co1 - m->R * A * (1 - A);
    gI[j] = It + (Iv * divv + vx * Ix + vy * Iy) + m->alpha * m->e2 * q2 * co2;
  }
}

static void test_manufactured(void) {
  afsim_config cfg = test_config_of("domain.dim=2", "domain.Nx=32", "domain.Ny=32", "domain.Lx=6", "domain.Ly=5",
                               "model.Pe=30", "model.eps=3", "model.stress=linear", NULL);
  double Lx = 6, Ly = 5;
  mms2 m = {.k1 = {2 * M_PI * 2 / Lx, 2 * M_PI * 1 / Ly}, .k2 = {2 * M_PI * 1 / Lx, -2 * M_PI * 2 / Ly},
            .e1 = 0.2, .e2 = 0.15, .w1 = 0.7, .w2 = 1.3, .Pe = cfg.model.Pe,
            .ca = (1 + cfg.model.beta) / cfg.model.AS, .ci = (1 - cfg.model.beta) / cfg.model.IS, .R = cfg.model.R,
            .alpha = cfg.model.alpha, .kappa = 1 + cfg.model.eps};
  afsim_pde *pde = test_pde_of(&cfg);
  afsim_pde_set_forcing(pde, mms2_forcing, &m);
  size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde);
  double *A = malloc(2 * np * sizeof(double)), *u = malloc(len * sizeof(double));
  const double *x = afsim_pde_x(pde), *y = afsim_pde_y(pde);
  for (size_t j = 0; j < np; j++) {
    A[j] = 1 + m.e1 * cos(m.k1[0] * x[j] + m.k1[1] * y[j]);
    A[np + j] = 1 + m.e2 * cos(m.k2[0] * x[j] + m.k2[1] * y[j]);
  }
  afsim_pde_from_physical(pde, A, A + np, u);
  const double T = 2;
  test_integrate(pde, u, "adaptive", 1e-3, T, 1e-10, NULL);
  afsim_pde_to_physical(pde, u, A, A + np);
  double emax = 0;
  for (size_t j = 0; j < np; j++) {
    double ae = 1 + m.e1 * cos(m.k1[0] * x[j] + m.k1[1] * y[j] + m.w1 * T);
    double ie = 1 + m.e2 * cos(m.k2[0] * x[j] + m.k2[1] * y[j] - m.w2 * T);
    emax = fmax(emax, fmax(fabs(A[j] - ae), fabs(A[np + j] - ie)));
  }
  printf("2D manufactured solution (adaptive, rtol 1e-10): max error %.3e\n", emax);
  CHECK_MSG(emax < 1e-10, "max error %.3e", emax);
  free(A);
  free(u);
  afsim_pde_free(pde);
}

/* A bump A(s) = 1 + 0.2 exp(-(s - L/2)^2) along s: x (axis 0) or y (axis 1) of the 2D grid
 * (the other direction constant), against the 1D run with the same scheme and dt. */
static void test_reduces_to_1d(const char *scheme, double dt, int axis) {
  const double L = 20, T = 2;
  const int N = 64;
  char lbuf[64], nbuf[64], dtbuf[64], sbuf[64];
  snprintf(lbuf, sizeof lbuf, "domain.L=%g", L);
  snprintf(nbuf, sizeof nbuf, "domain.N=%d", N);
  snprintf(dtbuf, sizeof dtbuf, "time.dt=%g", dt);
  snprintf(sbuf, sizeof sbuf, "time.scheme=%s", scheme);
  afsim_config c1 = test_config_of(lbuf, nbuf, dtbuf, sbuf, "model.Pe=18", NULL);
  char lx[64], ly[64], nx[64], ny[64];
  snprintf(lx, sizeof lx, "domain.Lx=%g", axis == 0 ? L : 3.0);
  snprintf(ly, sizeof ly, "domain.Ly=%g", axis == 0 ? 3.0 : L);
  snprintf(nx, sizeof nx, "domain.Nx=%d", axis == 0 ? N : 8);
  snprintf(ny, sizeof ny, "domain.Ny=%d", axis == 0 ? 8 : N);
  afsim_config c2 = test_config_of("domain.dim=2", lx, ly, nx, ny, dtbuf, sbuf, "model.Pe=18", "model.eps=0", NULL);
  afsim_pde *p1 = test_pde_of(&c1), *p2 = test_pde_of(&c2);
  size_t n1 = afsim_pde_npoints(p1), n2 = afsim_pde_npoints(p2);
  double *a1 = malloc(2 * n1 * sizeof(double)), *a2 = malloc(2 * n2 * sizeof(double));
  double *u1 = malloc(afsim_pde_state_len(p1) * sizeof(double)), *u2 = malloc(afsim_pde_state_len(p2) * sizeof(double));
  for (size_t j = 0; j < n1; j++) {
    double d = afsim_pde_x(p1)[j] - L / 2;
    a1[j] = 1 + 0.2 * exp(-d * d);
    a1[n1 + j] = 1;
  }
  for (size_t j = 0; j < n2; j++) {
    double s = axis == 0 ? afsim_pde_x(p2)[j] : afsim_pde_y(p2)[j], d = s - L / 2;
    a2[j] = 1 + 0.2 * exp(-d * d);
    a2[n2 + j] = 1;
  }
  afsim_pde_from_physical(p1, a1, a1 + n1, u1);
  afsim_pde_from_physical(p2, a2, a2 + n2, u2);
  test_integrate(p1, u1, scheme, dt, T, 1e-8, NULL);
  test_integrate(p2, u2, scheme, dt, T, 1e-8, NULL);
  afsim_pde_to_physical(p1, u1, a1, a1 + n1);
  afsim_pde_to_physical(p2, u2, a2, a2 + n2);
  double diff = 0, dev = 0;
  int nx2 = axis == 0 ? N : 8;
  for (size_t j = 0; j < n2; j++) {
    size_t s = axis == 0 ? j % (size_t)nx2 : j / (size_t)nx2; /* index along the varying axis */
    diff = fmax(diff, fmax(fabs(a2[j] - a1[s]), fabs(a2[n2 + j] - a1[n1 + s])));
  }
  for (size_t j = 0; j < n1; j++) dev = fmax(dev, fabs(a1[j] - 1));
  printf("2D (%s-independent, eps = 0) vs 1D, %s dt %g: max difference %.3e (pattern size %.3f)\n",
         axis == 0 ? "y" : "x", scheme, dt, diff, dev);
  CHECK(dev > 0.01);
  CHECK(diff <= 1e-12);
  free(a1);
  free(a2);
  free(u1);
  free(u2);
  afsim_pde_free(p1);
  afsim_pde_free(p2);
}

/* A = A0 + amp cos(2 pi (n x / Lx + m y / Ly)): the coefficient amp/2 of mode (n, m) follows
 * exp(J t), J the Jacobian at |k|^2 with kappa = 1 + eps; expect_im says whether the leading
 * eigenvalue is complex (oscillatory) and it must be growing. */
static void test_plane_wave(double Pe, double beta, double Lx, double Ly, int n, int m, int expect_im) {
  char b1[64], b2[64], b3[64], b4[64];
  snprintf(b1, sizeof b1, "model.Pe=%g", Pe);
  snprintf(b4, sizeof b4, "model.beta=%g", beta);
  snprintf(b2, sizeof b2, "domain.Lx=%g", Lx);
  snprintf(b3, sizeof b3, "domain.Ly=%g", Ly);
  afsim_config cfg = test_config_of("domain.dim=2", "domain.Nx=16", "domain.Ny=16", b1, b2, b3, b4, "model.eps=3", NULL);
  double kx = 2 * M_PI * n / Lx, ky = 2 * M_PI * m / Ly, k2 = kx * kx + ky * ky, J[2][2], re[2], im[2];
  afsim_model_jacobian(&cfg.model, k2, 1 + cfg.model.eps, J);
  afsim_eig2(J, re, im);
  CHECK_MSG(re[0] > 0.05 && (im[0] != 0) == expect_im, "mode (%d, %d): eigenvalue %g%+gi", n, m, re[0], im[0]);
  /* the linear stability analysis (afsim/lsa.h) gives the same pair for this oriented mode */
  double lre[2], lim[2];
  afsim_lsa_mode2d(&cfg.model, Lx, Ly, n, m, lre, lim);
  CHECK_CLOSE(lre[0], re[0], 1e-14 * fabs(re[0]));
  CHECK_CLOSE(fabs(lim[0]), fabs(im[0]), 1e-14 * fmax(fabs(im[0]), 1));
  afsim_pde *pde = test_pde_of(&cfg);
  size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde), nm = len / 4;
  double *A = malloc(2 * np * sizeof(double)), *u = malloc(len * sizeof(double));
  const double amp = 1e-7;
  for (size_t j = 0; j < np; j++) {
    A[j] = 1 + amp * cos(kx * afsim_pde_x(pde)[j] + ky * afsim_pde_y(pde)[j]);
    A[np + j] = 1;
  }
  afsim_pde_from_physical(pde, A, A + np, u);
  const double T = 5;
  test_integrate(pde, u, "adaptive", 1e-3, T, 1e-11, NULL);
  double E[2][2];
  expm2(J, T, E);
  /* r2c layout: column n >= 0, row m mod Ny; for n < 0 the conjugate (-n, -m) is stored */
  int nn = n, mm = m;
  if (nn < 0) { nn = -nn; mm = -mm; }
  size_t idx = (size_t)((mm + 16) % 16) * (16 / 2 + 1) + (size_t)nn;
  double complex a = u[2 * idx] + I * u[2 * idx + 1], b = u[2 * (nm + idx)] + I * u[2 * (nm + idx) + 1];
  double ea = E[0][0] * amp / 2, eb = E[1][0] * amp / 2, scale = fmax(fabs(ea), fabs(eb));
  printf("plane wave (%d, %d) on %g x %g, Pe %g: eigenvalue %.5f%+.5fi; A_nm %.8e (exact %.8e), I_nm %.8e (exact %.8e)\n",
         n, m, Lx, Ly, Pe, re[0], im[0], creal(a), ea, creal(b), eb);
  CHECK(scale > 2 * amp / 2); /* it grew */
  CHECK_CLOSE(creal(a), ea, 1e-5 * scale);
  CHECK_CLOSE(creal(b), eb, 1e-5 * scale);
  CHECK(fabs(cimag(a)) <= 1e-5 * scale && fabs(cimag(b)) <= 1e-5 * scale);
  free(A);
  free(u);
  afsim_pde_free(pde);
}

/* Conservation in a nonlinear 2D run: int I constant; d/dt int A = R int A (1 - A). */
static void test_conservation(void) {
  afsim_config cfg = test_config_of("domain.dim=2", "domain.Nx=32", "domain.Ny=32", "model.Pe=40", "init.amp=0.3", NULL);
  afsim_pde *pde = test_pde_of(&cfg);
  double *u = malloc(afsim_pde_state_len(pde) * sizeof(double));
  afsim_error err;
  CHECK(afsim_initial_condition(&cfg, pde, u, &err) == AFSIM_OK);
  test_check_conservation(pde, u, cfg.model.R, 2, 101, "2D conservation");
  free(u);
  afsim_pde_free(pde);
}

/* Two results that agree to round-off (diff <= 1e-12) on a nonlinear pattern (size max |A - 1| > 0.05). */
static void check_round_off(const char *what, double diff, double dev) {
  printf("%s %.3e (pattern size %.3f)\n", what, diff, dev);
  CHECK_MSG(dev > 0.05, "%s: pattern size %.3f", what, dev);
  CHECK_MSG(diff <= 1e-12, "%s %.3e", what, diff);
}

/* A centred bump on a square grid: A(i, j) = A(j, i) = A(-i, j) = A(i, -j) (indices about the
 * centre N/2) after a nonlinear run, to round-off. */
static void test_symmetry(void) {
  const int N = 32;
  afsim_config cfg = test_config_of("domain.dim=2", "domain.Nx=32", "domain.Ny=32", "domain.Lx=8", "domain.Ly=8",
                               "model.Pe=40", "init.amp=0.3", "init.width=0.8", NULL);
  afsim_pde *pde = test_pde_of(&cfg);
  size_t np = afsim_pde_npoints(pde);
  double *u = malloc(afsim_pde_state_len(pde) * sizeof(double)), *A = malloc(2 * np * sizeof(double));
  afsim_error err;
  CHECK(afsim_initial_condition(&cfg, pde, u, &err) == AFSIM_OK);
  test_integrate(pde, u, "etdrk4", 2e-2, 5, 0, NULL);
  afsim_pde_to_physical(pde, u, A, A + np);
  double asym = 0, dev = 0;
  for (int f = 0; f < 2; f++) {
    const double *a = A + (size_t)f * np;
    for (int j = 0; j < N; j++)
      for (int i = 0; i < N; i++) {
        double v = a[j * N + i];
        int ri = (N - i) % N, rj = (N - j) % N; /* reflections about x = Lx/2, y = Ly/2 (grid point N/2) */
        asym = fmax(asym, fabs(v - a[i * N + j]));
        asym = fmax(asym, fabs(v - a[j * N + ri]));
        asym = fmax(asym, fabs(v - a[rj * N + i]));
        if (f == 0) dev = fmax(dev, fabs(v - 1));
      }
  }
  check_round_off("symmetry of a centred bump: max asymmetry", asym, dev);
  free(u);
  free(A);
  afsim_pde_free(pde);
}

/* The fields after a short etdrk4 run of cfg on the given FFTW/OpenMP threads (malloc'd, A then I). */
static double *fields_with_threads(afsim_config cfg, int threads) {
  cfg.fftw.threads = threads;
  afsim_pde *pde = test_pde_of(&cfg);
  double *u = malloc(afsim_pde_state_len(pde) * sizeof(double));
  afsim_error err;
  CHECK(afsim_initial_condition(&cfg, pde, u, &err) == AFSIM_OK);
  /* few evaluations (each has 4 OpenMP regions): the test stays fast on a loaded machine */
  test_integrate(pde, u, "etdrk4", 0.02, 0.4, 0, NULL);
  double *a = test_fields_of(pde, u);
  free(u);
  afsim_pde_free(pde);
  return a;
}

/* Two FFTW/OpenMP threads against one. */
static void test_threads(void) {
  afsim_config cfg = test_config_of("domain.dim=2", "domain.Nx=64", "domain.Ny=48", "domain.Lx=5", "domain.Ly=4",
                                    "model.Pe=40", "init.type=gauss2", "init.amp=0.3", "fftw.threads=1", NULL);
  size_t np = (size_t)afsim_config_npoints(&cfg);
  double *a1 = fields_with_threads(cfg, 1), *a2 = fields_with_threads(cfg, 2);
  double diff = 0, dev = 0;
  for (size_t j = 0; j < 2 * np; j++) diff = fmax(diff, fabs(a1[j] - a2[j]));
  for (size_t j = 0; j < np; j++) dev = fmax(dev, fabs(a1[j] - 1));
  check_round_off("threads: 2 vs 1 max difference", diff, dev);
  free(a1);
  free(a2);
}

/* The watchdog refuses a singular stress and names the point (x, y). */
static void test_watchdog(void) {
  afsim_config cfg = test_config_of("domain.dim=2", "domain.Nx=16", "domain.Ny=8", "domain.Lx=4", "domain.Ly=2", NULL);
  afsim_pde *pde = test_pde_of(&cfg);
  size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde);
  double *A = malloc(2 * np * sizeof(double)), *u = malloc(len * sizeof(double)), *nu = malloc(len * sizeof(double));
  for (size_t j = 0; j < 2 * np; j++) A[j] = 1;
  A[5 * 16 + 3] = -4; /* A + AS < 0 at x = 3 * 4/16 = 0.75, y = 5 * 2/8 = 1.25 */
  afsim_pde_from_physical(pde, A, A + np, u);
  afsim_error err;
  afsim_status rc = afsim_system_eval(afsim_pde_system(pde), 0.5, u, nu, &err);
  printf("watchdog: %s\n", err.msg);
  CHECK(rc == AFSIM_ERR_RUN);
  CHECK(strstr(err.msg, "A + AS <= 0") != NULL);
  CHECK(strstr(err.msg, "(0.75, 1.25)") != NULL);
  free(A);
  free(u);
  free(nu);
  afsim_pde_free(pde);
}

int main(void) {
  test_velocity_2x2();
  test_velocity_plane_wave();
  test_manufactured();
  test_reduces_to_1d("imex-euler", 1e-3, 0);
  test_reduces_to_1d("etdrk4", 1e-2, 0);
  test_reduces_to_1d("lawson-rk4", 1e-2, 0);
  test_reduces_to_1d("etdrk4", 1e-2, 1);
  test_plane_wave(40, 3, 10, 10, 1, 1, 1);  /* square, diagonal wave vector: oscillatory */
  test_plane_wave(40, 3, 12, 9, 2, -1, 1);  /* rectangle, oblique (2, -1) */
  test_plane_wave(30, 0.5, 10, 10, 1, 1, 0); /* beta < 1: a real (stationary) growing eigenvalue */
  test_conservation();
  test_symmetry();
  test_threads();
  test_watchdog();
  return TEST_SUMMARY();
}
