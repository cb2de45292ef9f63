/* The linear stability analysis against the solver: at one point of each class (the
 * paper's Fig. 3 points, R = 1, alpha = 0.1) a small-amplitude run started on the
 * leading eigenvector grows or decays at the rate, and turns at the frequency, of the
 * leading eigenvalue. The Fourier amplitude of the mode is read from the spectral state
 * at every sample; log |a(t)| and arg a(t) are fitted by least squares. Also the 2D model
 * (Sec. 5, kappa = 1 + eps) for a wave vector (n, m) = (1, 1). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/driver.h"
#include "afsim/lsa.h"
#include "afsim/model.h"
#include "afsim/pde.h"
#include "testutil.h"

#define MAX_SAMPLES 256

typedef struct probe {
  size_t index;              /* spectral index of the mode */
  long n;
  double t[MAX_SAMPLES];
  double complex a[MAX_SAMPLES];
} probe;

static afsim_status on_sample(void *ctx, double t, long k, const double *u, const afsim_stats *st, afsim_error *err) {
  (void)k, (void)st, (void)err;
  probe *p = ctx;
  if (p->n < MAX_SAMPLES) {
    p->t[p->n] = t;
    p->a[p->n] = u[2 * p->index] + I * u[2 * p->index + 1]; /* A_hat of the mode */
    p->n++;
  }
  return AFSIM_OK;
}

/* least-squares slope of y against t, and the largest residual */
static double slope(long n, const double *t, const double *y, double *resid) {
  double mt = 0, my = 0, stt = 0, sty = 0;
  for (long i = 0; i < n; i++) mt += t[i], my += y[i];
  mt /= n, my /= n;
  for (long i = 0; i < n; i++) stt += (t[i] - mt) * (t[i] - mt), sty += (t[i] - mt) * (y[i] - my);
  double s = sty / stt, r = 0;
  for (long i = 0; i < n; i++) r = fmax(r, fabs(y[i] - (my + s * (t[i] - mt))));
  *resid = r;
  return s;
}

/* Run the model of cfg from A0 + eps Re(vA e^{i k.x}), I0 + eps Re(vI e^{i k.x}), with (vA, vI)
 * the eigenvector of the leading eigenvalue of mode (nx, ny), and compare. */
static void cross_check(const char *what, const afsim_config *cfg, int nx, int ny, const char *scheme,
                        afsim_lsa_class expect) {
  afsim_error err;
  /* the analysis: the class of the box, and the leading eigenvalue is that of (nx, ny) */
  afsim_lsa_problem pb;
  afsim_lsa_problem_from_config(&pb, cfg);
  CHECK(afsim_lsa_problem_check(&pb, &err) == AFSIM_OK);
  afsim_lsa_point pt;
  afsim_lsa_classify(&pb, &pt);
  CHECK_MSG(pt.cls == expect, "%s: class %s", what, afsim_lsa_class_name(pt.cls));
  CHECK_MSG(pt.n == nx && pt.m == ny, "%s: leading mode (%d, %d)", what, pt.n, pt.m);
  int dim = cfg->domain.dim;
  double kappa = afsim_lsa_kappa(&pb);
  double kx = 2 * M_PI * nx / (dim == 2 ? cfg->domain.Lx : cfg->domain.L);
  double ky = dim == 2 ? 2 * M_PI * ny / cfg->domain.Ly : 0;
  double re[2], im[2], J[2][2];
  if (dim == 2) afsim_lsa_mode2d(&cfg->model, cfg->domain.Lx, cfg->domain.Ly, nx, ny, re, im);
  else afsim_lsa_eigenvalues(&cfg->model, kx * kx, kappa, re, im);
  CHECK(re[0] == pt.growth && fabs(im[0]) == pt.frequency);
  afsim_model_jacobian(&cfg->model, kx * kx + ky * ky, kappa, J);
  double complex lambda = re[0] + I * im[0];
  double complex vA = J[0][1], vI = lambda - J[0][0]; /* (J - lambda) v = 0, first row */
  double norm = sqrt(creal(vA * conj(vA) + vI * conj(vI)));
  vA /= norm, vI /= norm;

  afsim_pde *pde;
  CHECK(afsim_pde_create(&pde, cfg, &err) == AFSIM_OK);
  size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde);
  const double *x = afsim_pde_x(pde), *y = afsim_pde_y(pde);
  double *fields = malloc(2 * np * sizeof *fields), *u = malloc(len * sizeof *u);
  const double amp = 1e-8; /* nonlinear corrections ~ (amp e^{growth T})^2 stay below 1e-9 */
  for (size_t j = 0; j < np; j++) {
    double complex e = cexp(I * (kx * x[j] + ky * (y ? y[j] : 0)));
    fields[j] = cfg->model.A0 + amp * creal(vA * e);
    fields[np + j] = cfg->model.I0 + amp * creal(vI * e);
  }
  afsim_pde_from_physical(pde, fields, fields + np, u);
  probe pr = {0};
  afsim_spectral *sp = afsim_pde_spectral(pde);
  for (size_t m = 0; m < afsim_spectral_nmodes(sp); m++) {
    int ix, iy;
    afsim_spectral_mode_index(sp, m, &ix, &iy);
    if (ix == nx && iy == ny) pr.index = m;
  }
  CHECK(cabs(u[2 * pr.index] + I * u[2 * pr.index + 1] - amp * vA / 2) < 1e-6 * amp);

  const double T = 4;
  afsim_driver_opts o = {.stepper = afsim_stepper_lookup(scheme), .t0 = 0, .T = T, .dt = 0.005, .every = 0.25,
                         .sample_at_start = 1, .rtol = 1e-11, .atol = 1e-18};
  afsim_observer obs = {.ctx = &pr, .sample = on_sample};
  afsim_stats st;
  CHECK_MSG(afsim_integrate(afsim_pde_system(pde), u, &o, &obs, &st, NULL, &err) == AFSIM_OK, "%s: %s", what, err.msg);
  CHECK(pr.n == 17);
  double lg[MAX_SAMPLES], ph[MAX_SAMPLES];
  for (long i = 0; i < pr.n; i++) {
    lg[i] = log(cabs(pr.a[i]));
    ph[i] = carg(pr.a[i]);
    if (i > 0) /* unwrap */
      while (ph[i] - ph[i - 1] > M_PI) ph[i] -= 2 * M_PI;
    if (i > 0)
      while (ph[i] - ph[i - 1] < -M_PI) ph[i] += 2 * M_PI;
  }
  double rg, rf;
  double growth = slope(pr.n, pr.t, lg, &rg), freq = slope(pr.n, pr.t, ph, &rf);
  printf("%-34s %-7s lambda = %+.9f %+.9f i   run: %+.9f %+.9f i   (residuals %.1e, %.1e; %lu steps)\n", what,
         scheme, re[0], im[0], growth, freq, rg, rf, st.steps);
  CHECK_MSG(fabs(growth - re[0]) < 1e-6, "%s: growth %.9f vs %.9f", what, growth, re[0]);
  CHECK_MSG(fabs(freq - im[0]) < 1e-6, "%s: frequency %.9f vs %.9f", what, freq, im[0]);
  /* a single exponential: the eigenvector is right and the run is linear */
  CHECK(rg < 1e-6 && rf < 1e-6);
  free(fields);
  free(u);
  afsim_pde_free(pde);
}

/* "key=value" into buf (holds 64). */
static const char *assign(char *buf, const char *key, double value) {
  snprintf(buf, 64, "%s=%.17g", key, value);
  return buf;
}

int main(void) {
  char L[64], Ly[64];
  /* stable (Fig. 3 top left): Pe = 9, beta = 1.2; L = 2 pi, so k_1 = 1 (a decaying oscillation) */
  afsim_config cfg = test_config_of("Pe=9", "beta=1.2", assign(L, "L", 2 * M_PI), "N=64", NULL);
  cross_check("stable (Pe 9, beta 1.2)", &cfg, 1, 0, "etdrk4", AFSIM_LSA_STABLE);
  /* oscillatory (Fig. 3 top right): Pe = 15, beta = 1.2; L = 2 pi / 1.123 puts the most
   * unstable wavenumber of the continuous analysis on mode 1 */
  cfg = test_config_of("Pe=15", "beta=1.2", assign(L, "L", 2 * M_PI / 1.123), "N=64", NULL);
  cross_check("oscillatory (Pe 15, beta 1.2)", &cfg, 1, 0, "etdrk4", AFSIM_LSA_OSCILLATORY);
  /* stationary (Fig. 3 middle right): Pe = 6, beta = 0.7, most unstable k = 1.129 */
  cfg = test_config_of("Pe=6", "beta=0.7", assign(L, "L", 2 * M_PI / 1.129), "N=64", NULL);
  cross_check("stationary (Pe 6, beta 0.7)", &cfg, 1, 0, "adaptive", AFSIM_LSA_STATIONARY);
  /* 2D (Sec. 5, the paper's Pe = 80, beta = 3, eps = 3 so kappa = 4): Lx = Ly = 2 pi sqrt(2) / 1.027
   * puts the most unstable |k| on the wave vector (1, 1) */
  cfg = test_config_of("domain.dim=2", "Pe=80", assign(L, "Lx", 2 * M_PI * sqrt(2) / 1.027),
                       assign(Ly, "Ly", 2 * M_PI * sqrt(2) / 1.027), "Nx=16", "Ny=16", NULL);
  cross_check("2D (Pe 80, beta 3, eps 3) (1, 1)", &cfg, 1, 1, "etdrk4", AFSIM_LSA_OSCILLATORY);
  return TEST_SUMMARY();
}
