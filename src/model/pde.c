/* Right-hand side of the 1D (Eqs. 7-9) and 2D (Sec. 5) models, pseudo-spectral. */
#include "afsim/pde.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/distributed.h"
#include "afsim/model.h"
#include "stress_eval.h"

struct afsim_pde {
  afsim_model_params model;
  afsim_spectral *sp;
  int dim;
  size_t npoints, nmodes;  /* held here (the local slab of a distributed grid) */
  double ntotal;          /* points of the whole grid: the transforms' 1/ntotal */
  double kappa;           /* velocity response 1 / (1 + kappa k^2) */
  double *lin;            /* diagonal of L for the 4 nmodes doubles of u */
  double *vfac;           /* Pe keep_m / ((1 + kappa k2_m) npoints) */
  double *grow_fac;       /* keep_m / npoints: growth term of N per mode */
  double *div_fac;        /* keep_m kd_d[m] / npoints for each d: divergence of the fluxes */
  double *fields;         /* A, I (batch of 2) */
  double *stress;         /* f */
  double *vel;            /* dim velocity components */
  double *flux;           /* v_d A, v_d I for each d, then R A (1 - A): batch 2 dim + 1 */
  double complex *stress_hat, *vel_hat, *flux_hat;
  double *x, *y;
  afsim_forcing_fn forcing;
  void *forcing_ctx;
  double *force;          /* gA, gI */
  double complex *force_hat;
  unsigned long rhs_count;
  int threads;            /* OpenMP threads of the pointwise passes (2D; 1 in 1D) */
  double *nu_out;         /* where assemble_pass writes N (set per evaluation) */
  afsim_system sys;
  /* resolution watch: minima of A and I at the last evaluation of N and its state */
  const double *watch_u;
  double watch_min[2];
  unsigned char *tail_code; /* per mode: bit 0/1 x/y beyond 2/3, bit 2/3 x/y beyond 1/3 of the range */
  size_t tail_m1, tail_m2;  /* 1D: first modes beyond 1/3 and beyond 2/3 */
};

/* Describe the first bad point of a state the watchdog refused. */
static afsim_status watchdog_message(const afsim_pde *p, double t, afsim_error *err) {
  const double *A = p->fields, *Iv = p->fields + p->npoints;
  int sat = p->model.stress == AFSIM_STRESS_SATURATING;
  for (size_t j = 0; j < p->npoints; j++) {
    const char *what = NULL;
    double val = 0;
    if (!isfinite(A[j])) { what = "A is not finite"; val = A[j]; }
    else if (!isfinite(Iv[j])) { what = "I is not finite"; val = Iv[j]; }
    else if (sat && !(A[j] + p->model.AS > 0)) { what = "A + AS <= 0 (stress f singular)"; val = A[j]; }
    else if (sat && !(Iv[j] + p->model.IS > 0)) { what = "I + IS <= 0 (stress f singular)"; val = Iv[j]; }
    if (what) {
      if (p->dim == 2)
        return afsim_error_set(err, AFSIM_ERR_RUN, "t = %.6g: %s (value %g) at (x, y) = (%.6g, %.6g)", t, what, val,
                               p->x[j], p->y[j]);
      return afsim_error_set(err, AFSIM_ERR_RUN, "t = %.6g: %s (value %g) at x = %.6g", t, what, val, p->x[j]);
    }
  }
  return afsim_error_set(err, AFSIM_ERR_RUN, "t = %.6g: the state is not finite", t);
}

/* Pointwise and per-mode passes of N over index ranges [j0, j1). In 2D with fftw.threads > 1
 * each pass is split into contiguous chunks, one per OpenMP thread; every index is computed
 * by the same code whatever the split, so the result does not depend on the thread count.
 * 1D (and one thread) calls the pass directly: entering an OpenMP region, even with if(0),
 * costs about as much as a whole small 1D loop. acc[0] is a running minimum and acc[1] a
 * running sum (the watchdog's reductions; their order does not matter, only finiteness). */
typedef void (*pde_pass)(afsim_pde *p, size_t j0, size_t j1, double acc[4]);

/* acc[2], acc[3]: running minima of A and of I (the resolution watch, afsim_pde_watch_mins) */
static void run_pass(afsim_pde *p, size_t n, pde_pass pass, double acc[4]) {
  if (p->threads <= 1) {
    pass(p, 0, n, acc);
    return;
  }
  double lowest = acc[0], sum = acc[1], lowA = acc[2], lowI = acc[3];
#pragma omp parallel num_threads(p->threads) reduction(min : lowest, lowA, lowI) reduction(+ : sum)
  {
    size_t t = (size_t)omp_get_thread_num(), nt = (size_t)omp_get_num_threads();
    /* chunk edges on multiples of 8 doubles (one cache line) */
    size_t j0 = (n * t / nt) & ~(size_t)7, j1 = t + 1 == nt ? n : (n * (t + 1) / nt) & ~(size_t)7;
    double part[4] = {INFINITY, 0, INFINITY, INFINITY};
    pass(p, j0, j1, part);
    lowest = part[0] < lowest ? part[0] : lowest;
    sum += part[1];
    lowA = part[2] < lowA ? part[2] : lowA;
    lowI = part[3] < lowI ? part[3] : lowI;
  }
  acc[0] = lowest;
  acc[1] = sum;
  acc[2] = lowA;
  acc[3] = lowI;
}

/* Stress f and growth R A (1 - A) at points [j0, j1). Watchdog: the smallest A + AS, I + IS
 * (saturating stress) and the sum of f, which is not finite if any value is; reductions, so
 * the loops vectorise (omp simd). */
static void stress_pass(afsim_pde *p, size_t j0, size_t j1, double acc[4]) {
  const afsim_model_params *mp = &p->model;
  const size_t np = p->npoints;
  const double *A = p->fields, *Iv = p->fields + np;
  double *f = p->stress, *growth = p->flux + 2 * (size_t)p->dim * np;
  const double R = mp->R;
  double lowest = acc[0], fsum = acc[1], lowA = acc[2], lowI = acc[3];
  if (mp->stress == AFSIM_STRESS_SATURATING) {
    /* Eq. (6) over a common denominator: one division per point */
    const double ca = 1 + mp->beta, ci = 1 - mp->beta, AS = mp->AS, IS = mp->IS;
#pragma omp simd reduction(min : lowest, lowA, lowI) reduction(+ : fsum)
    for (size_t j = j0; j < j1; j++) {
      double a = A[j], i = Iv[j], da = a + AS, di = i + IS;
      double low = da < di ? da : di;
      lowest = low < lowest ? low : lowest; /* NaN shows in fsum */
      lowA = a < lowA ? a : lowA;
      lowI = i < lowI ? i : lowI;
      f[j] = afsim_stress_saturating(ca, ci, AS, IS, a, i);
      fsum += f[j];
      growth[j] = R * a * (1 - a);
    }
  } else {
    const double ca = (1 + mp->beta) / mp->AS, ci = (1 - mp->beta) / mp->IS;
#pragma omp simd reduction(min : lowA, lowI) reduction(+ : fsum)
    for (size_t j = j0; j < j1; j++) {
      double a = A[j], i = Iv[j];
      lowA = a < lowA ? a : lowA;
      lowI = i < lowI ? i : lowI;
      f[j] = afsim_stress_linear(ca, ci, a, i);
      fsum += f[j];
      growth[j] = R * a * (1 - a);
    }
    lowest = 1;
  }
  acc[0] = lowest;
  acc[1] = fsum;
  acc[2] = lowA;
  acc[3] = lowI;
}

/* Eq. (9) (1D) and Eqs. (22)-(23) (2D) per mode m in [m0, m1): v_hat = Pe i k f_hat / (1 + kappa |k|^2);
 * complex arithmetic written out on (re, im) pairs so it vectorises without C99's
 * NaN-recovery branches (vfac holds the 1/npoints of the forward transform). */
static void velocity_pass(afsim_pde *p, size_t m0, size_t m1, double acc[4]) {
  (void)acc;
  const size_t nm = p->nmodes;
  const double *fh = (const double *)p->stress_hat;
  for (int d = 0; d < p->dim; d++) {
    const double *kd = afsim_spectral_kd(p->sp, d);
    double *vh = (double *)(p->vel_hat + (size_t)d * nm);
    for (size_t m = m0; m < m1; m++) {
      double c = kd[m] * p->vfac[m];
      vh[2 * m] = -c * fh[2 * m + 1];
      vh[2 * m + 1] = c * fh[2 * m];
    }
  }
}

/* Fluxes v_d A, v_d I at points [j0, j1). */
static void flux_pass(afsim_pde *p, size_t j0, size_t j1, double acc[4]) {
  (void)acc;
  const size_t np = p->npoints;
  const double *A = p->fields, *Iv = p->fields + np;
  for (int d = 0; d < p->dim; d++) {
    const double *v = p->vel + (size_t)d * np;
    double *fa = p->flux + (size_t)(2 * d) * np, *fi = fa + np;
    for (size_t j = j0; j < j1; j++) {
      fa[j] = v[j] * A[j];
      fi[j] = v[j] * Iv[j];
    }
  }
}

/* N_A = R A (1 - A) - i k . (v A)^,  N_I = - i k . (v I)^ for modes [m0, m1), into p->nu_out. */
static void assemble_pass(afsim_pde *p, size_t m0, size_t m1, double acc[4]) {
  (void)acc;
  const size_t nm = p->nmodes;
  const int dim = p->dim;
  const double *restrict gh = (const double *)(p->flux_hat + (size_t)(2 * dim) * nm);
  const double *restrict g = p->grow_fac;
  double *restrict na = p->nu_out, *restrict ni = p->nu_out + 2 * nm;
  if (dim == 1) {
    const double *restrict kx = p->div_fac;
    const double *restrict fah = (const double *)p->flux_hat, *restrict fih = (const double *)(p->flux_hat + nm);
    for (size_t m = m0; m < m1; m++) {
      na[2 * m] = g[m] * gh[2 * m] + kx[m] * fah[2 * m + 1];
      na[2 * m + 1] = g[m] * gh[2 * m + 1] - kx[m] * fah[2 * m];
      ni[2 * m] = kx[m] * fih[2 * m + 1];
      ni[2 * m + 1] = -kx[m] * fih[2 * m];
    }
  } else {
    /* N_A = R A (1 - A) - i (kx (u A)^ + ky (v A)^), likewise N_I */
    const double *restrict gx = p->div_fac, *restrict gy = p->div_fac + nm;
    const double *restrict fax = (const double *)p->flux_hat, *restrict fix = fax + 2 * nm,
                           *restrict fay = fix + 2 * nm, *restrict fiy = fay + 2 * nm;
    for (size_t m = m0; m < m1; m++) {
      na[2 * m] = g[m] * gh[2 * m] + gx[m] * fax[2 * m + 1] + gy[m] * fay[2 * m + 1];
      na[2 * m + 1] = g[m] * gh[2 * m + 1] - gx[m] * fax[2 * m] - gy[m] * fay[2 * m];
      ni[2 * m] = gx[m] * fix[2 * m + 1] + gy[m] * fiy[2 * m + 1];
      ni[2 * m + 1] = -gx[m] * fix[2 * m] - gy[m] * fiy[2 * m];
    }
  }
}

static afsim_status pde_nonlinear(void *ctx, double t, const double *u, double *nu, afsim_error *err) {
  afsim_pde *p = ctx;
  const size_t np = p->npoints, nm = p->nmodes;
  const int dim = p->dim;
  const double complex *uh = (const double complex *)u;

  afsim_spectral_backward(p->sp, 2, uh, p->fields);
  double acc[4] = {INFINITY, 0, INFINITY, INFINITY};
  run_pass(p, np, stress_pass, acc);
  p->watch_u = u;
  p->watch_min[0] = acc[2];
  p->watch_min[1] = acc[3];
  int bad = !(acc[0] > 0) || !isfinite(acc[1]);
  if (bad || afsim_spectral_distributed(p->sp)) {
    afsim_status st = bad ? watchdog_message(p, t, err) : AFSIM_OK;
    /* distributed: every process learns the first failing one's verdict (and stop requests) */
    st = afsim_spectral_agree(p->sp, st, err);
    if (st != AFSIM_OK) return st;
  }

  afsim_spectral_forward_unscaled(p->sp, 1, p->stress, p->stress_hat);
  run_pass(p, nm, velocity_pass, acc);
  afsim_spectral_backward_destroy(p->sp, dim, p->vel_hat, p->vel);
  run_pass(p, np, flux_pass, acc);
  afsim_spectral_forward_unscaled(p->sp, 2 * dim + 1, p->flux, p->flux_hat);
  p->nu_out = nu;
  run_pass(p, nm, assemble_pass, acc);
  if (p->forcing) {
    p->forcing(p->forcing_ctx, t, np, p->x, p->y, p->force, p->force + np);
    afsim_spectral_forward(p->sp, 2, p->force, p->force_hat);
    const double *fo = (const double *)p->force_hat;
    for (size_t m = 0; m < 4 * nm; m++) nu[m] += fo[m];
  }
  return AFSIM_OK;
}

void afsim_pde_free(afsim_pde *p) {
  if (!p) return;
  afsim_spectral_free(p->sp);
  afsim_spectral_dealloc(p->lin);
  afsim_spectral_dealloc(p->vfac);
  afsim_spectral_dealloc(p->grow_fac);
  afsim_spectral_dealloc(p->div_fac);
  afsim_spectral_dealloc(p->fields);
  afsim_spectral_dealloc(p->stress);
  afsim_spectral_dealloc(p->vel);
  afsim_spectral_dealloc(p->flux);
  afsim_spectral_dealloc(p->stress_hat);
  afsim_spectral_dealloc(p->vel_hat);
  afsim_spectral_dealloc(p->flux_hat);
  afsim_spectral_dealloc(p->x);
  afsim_spectral_dealloc(p->y);
  afsim_spectral_dealloc(p->force);
  afsim_spectral_dealloc(p->force_hat);
  free(p->tail_code);
  free(p);
}

static afsim_status pde_allreduce_sum(void *ctx, double *values, int n) {
  afsim_pde *p = ctx;
  return afsim_spectral_allreduce_sum(p->sp, values, n);
}

/* The work arrays of a model on its grid (npoints, nmodes set); AFSIM_ERR_NOMEM frees p. */
static afsim_status pde_alloc(afsim_pde *p, afsim_error *err) {
  size_t np = p->npoints, nm = p->nmodes;
  int dim = p->dim;
  p->lin = afsim_spectral_alloc(4 * nm * sizeof(double));
  p->vfac = afsim_spectral_alloc(nm * sizeof(double));
  p->grow_fac = afsim_spectral_alloc(nm * sizeof(double));
  p->div_fac = afsim_spectral_alloc((size_t)dim * nm * sizeof(double));
  p->fields = afsim_spectral_alloc(2 * np * sizeof(double));
  p->stress = afsim_spectral_alloc(np * sizeof(double));
  p->vel = afsim_spectral_alloc((size_t)dim * np * sizeof(double));
  p->flux = afsim_spectral_alloc((size_t)(2 * dim + 1) * np * sizeof(double));
  p->stress_hat = afsim_spectral_alloc(nm * sizeof(double complex));
  p->vel_hat = afsim_spectral_alloc((size_t)dim * nm * sizeof(double complex));
  p->flux_hat = afsim_spectral_alloc((size_t)(2 * dim + 1) * nm * sizeof(double complex));
  p->x = afsim_spectral_alloc(np * sizeof(double));
  p->y = dim == 2 ? afsim_spectral_alloc(np * sizeof(double)) : NULL;
  p->tail_code = malloc(nm);
  if (!p->lin || !p->vfac || !p->grow_fac || !p->div_fac || !p->fields || !p->stress || !p->vel || !p->flux || !p->stress_hat || !p->vel_hat ||
      !p->flux_hat || !p->x || (dim == 2 && !p->y) || !p->tail_code) {
    afsim_pde_free(p);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory for a %zu-point grid", np);
  }
  return AFSIM_OK;
}

/* The per-mode factors: L, the velocity response, N's growth and divergence factors. */
static void pde_factors(afsim_pde *p) {
  size_t nm = p->nmodes;
  const double *k2 = afsim_spectral_k2(p->sp);
  const double *kdx = afsim_spectral_kd(p->sp, 0), *kdy = afsim_spectral_kd(p->sp, 1);
  const unsigned char *keep = afsim_spectral_keep(p->sp);
  for (size_t m = 0; m < nm; m++) {
    /* L: diffusion, -k^2 for A and -alpha k^2 for I (re and im parts alike) */
    p->lin[2 * m] = p->lin[2 * m + 1] = -k2[m];
    p->lin[2 * nm + 2 * m] = p->lin[2 * nm + 2 * m + 1] = -p->model.alpha * k2[m];
    /* The velocity equation is discretised with the derivative wavenumbers kd in every
     * term, so the 2x2 system of Eqs. (22)-(23) has the closed-form solution
     * Pe i kd f_hat / (1 + kappa |kd|^2) on every mode, the Nyquist lines (kd = 0 there)
     * included (docs/2d.md). Off those lines |kd|^2 = k2 bit for bit; in 1D v_hat is 0 on
     * the Nyquist mode either way. */
    double kd2 = kdx[m] * kdx[m] + kdy[m] * kdy[m];
    p->vfac[m] = keep[m] ? p->model.Pe / (1 + p->kappa * kd2) / p->ntotal : 0;
    /* N's per-mode factors, with the dealiasing mask and the 1/npoints of the forward
     * transform folded in (so the assembly loop has no branches) */
    const double scale = 1.0 / p->ntotal;
    p->grow_fac[m] = keep[m] ? scale : 0;
    p->div_fac[m] = keep[m] ? scale * kdx[m] : 0;
    if (p->dim == 2) p->div_fac[nm + m] = keep[m] ? scale * kdy[m] : 0;
  }
}

/* Grid coordinates of the rows held here, and the resolution watch's code of each mode. */
static void pde_grid(afsim_pde *p) {
  size_t nm = p->nmodes;
  int dim = p->dim;
  int nx = afsim_spectral_n(p->sp, 0), ny = afsim_spectral_n(p->sp, 1);
  double dx = afsim_spectral_len(p->sp, 0) / nx, dy = afsim_spectral_len(p->sp, 1) / ny;
  /* the rows held here: all of them, or the slab of a distributed grid */
  int row0, nrows;
  afsim_spectral_rows(p->sp, &row0, &nrows);
  for (int jl = 0; jl < nrows; jl++)
    for (int i = 0; i < nx; i++) {
      int j = row0 + jl;
      p->x[(size_t)jl * nx + i] = i * dx;
      if (p->y) p->y[(size_t)jl * nx + i] = j * dy;
    }
  const unsigned char *keep = afsim_spectral_keep(p->sp);
  int dealias = 0;
  for (size_t m = 0; m < nm && !dealias; m++) dealias = !keep[m];
  double rx = dealias ? nx / 3.0 : nx / 2.0, ry = dealias ? ny / 3.0 : ny / 2.0;
  for (size_t m = 0; m < nm; m++) {
    int ix, iy;
    afsim_spectral_mode_index(p->sp, m, &ix, &iy);
    double ax = ix / rx, ay = dim == 2 ? abs(iy) / ry : 0;
    p->tail_code[m] = (unsigned char)((ax > 2.0 / 3.0) | (ay > 2.0 / 3.0) << 1 | (ax > 1.0 / 3.0) << 2 |
                                      (ay > 1.0 / 3.0) << 3);
  }
  size_t m1 = 1;
  while (m1 < nm && !(p->tail_code[m1] & 4)) m1++;
  size_t m2 = m1;
  while (m2 < nm && !(p->tail_code[m2] & 1)) m2++;
  p->tail_m1 = m1;
  p->tail_m2 = m2;
}

static afsim_status pde_create(afsim_pde **out, const afsim_pde_opts *o, int distributed, afsim_error *err) {
  *out = NULL;
  afsim_pde *p = calloc(1, sizeof *p);
  if (!p) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  p->model = o->model;
  p->dim = o->grid.dim;
  p->kappa = p->dim == 2 ? 1 + o->model.eps : 1;
  p->threads = p->dim == 2 && o->grid.threads > 1 ? o->grid.threads : 1;
  afsim_spectral_opts so = o->grid;
  so.ny = p->dim == 2 ? so.ny : 1;
  so.ly = p->dim == 2 ? so.ly : 1;
  so.max_batch = 2 * p->dim + 1;
  int wisdom = o->wisdom && o->wisdom[0];
  if (wisdom) afsim_spectral_import_wisdom(o->wisdom);
  afsim_status st = distributed ? afsim_spectral_create_distributed(&p->sp, &so, err)
                                : afsim_spectral_create(&p->sp, &so, err);
  if (st != AFSIM_OK) {
    free(p);
    return st;
  }
  if (wisdom) afsim_spectral_export_wisdom(o->wisdom);
  p->npoints = afsim_spectral_npoints(p->sp);
  p->nmodes = afsim_spectral_nmodes(p->sp);
  p->ntotal = (double)afsim_spectral_ntotal(p->sp);
  if ((st = pde_alloc(p, err)) != AFSIM_OK) return st;
  pde_factors(p);
  pde_grid(p);
  p->sys = (afsim_system){.dim = 4 * p->nmodes, .lin = p->lin, .nonlinear = pde_nonlinear, .ctx = p,
                          .rhs_count = &p->rhs_count,
                          .allreduce_sum = distributed ? pde_allreduce_sum : NULL};
  *out = p;
  return AFSIM_OK;
}

afsim_status afsim_pde_new(afsim_pde **out, const afsim_pde_opts *o, afsim_error *err) {
  return pde_create(out, o, 0, err);
}

afsim_status afsim_pde_new_distributed(afsim_pde **out, const afsim_pde_opts *o, afsim_error *err) {
  if (o->grid.dim != 2) return afsim_error_set(err, AFSIM_ERR_INPUT, "distributed runs need domain.dim = 2");
  return pde_create(out, o, 1, err);
}

void afsim_pde_rows(const afsim_pde *p, int *row0, int *nrows) {
  afsim_spectral_rows(p->sp, row0, nrows);
}

void afsim_pde_set_stop(afsim_pde *p, volatile sig_atomic_t *raw, volatile sig_atomic_t *agreed) {
  afsim_spectral_set_stop(p->sp, raw, agreed);
}

const afsim_system *afsim_pde_system(afsim_pde *p) { return &p->sys; }
size_t afsim_pde_state_len(const afsim_pde *p) { return 4 * p->nmodes; }
size_t afsim_pde_npoints(const afsim_pde *p) { return p->npoints; }
afsim_spectral *afsim_pde_spectral(afsim_pde *p) { return p->sp; }
const afsim_model_params *afsim_pde_model(const afsim_pde *p) { return &p->model; }
const double *afsim_pde_x(const afsim_pde *p) { return p->x; }
const double *afsim_pde_y(const afsim_pde *p) { return p->y; }

void afsim_pde_to_physical(afsim_pde *p, const double *u, double *A, double *Iv) {
  afsim_spectral_backward(p->sp, 1, (const double complex *)u, A);
  afsim_spectral_backward(p->sp, 1, (const double complex *)u + p->nmodes, Iv);
}

void afsim_pde_from_physical(afsim_pde *p, const double *A, const double *Iv, double *u) {
  memcpy(p->fields, A, p->npoints * sizeof(double));
  memcpy(p->fields + p->npoints, Iv, p->npoints * sizeof(double));
  afsim_spectral_forward(p->sp, 2, p->fields, (double complex *)u);
}

void afsim_pde_velocity(afsim_pde *p, const double *u, double *vel) {
  const double complex *uh = (const double complex *)u;
  afsim_spectral_backward(p->sp, 2, uh, p->fields);
  const double *A = p->fields, *Iv = p->fields + p->npoints;
  for (size_t j = 0; j < p->npoints; j++) p->stress[j] = afsim_stress(&p->model, A[j], Iv[j]);
  afsim_spectral_forward_unscaled(p->sp, 1, p->stress, p->stress_hat); /* vfac has the 1/npoints */
  for (int d = 0; d < p->dim; d++) {
    const double *kd = afsim_spectral_kd(p->sp, d);
    for (size_t m = 0; m < p->nmodes; m++)
      p->vel_hat[(size_t)d * p->nmodes + m] = I * (kd[m] * p->vfac[m]) * p->stress_hat[m];
  }
  afsim_spectral_backward(p->sp, p->dim, p->vel_hat, vel);
}

double afsim_pde_mean(const afsim_pde *p, const double *u, int field) {
  return u[2 * (size_t)field * p->nmodes]; /* real part of mode 0 */
}

double afsim_pde_tail_fraction(const afsim_pde *p, const double *u) {
  const double complex *uh = (const double complex *)u;
  const double *w = afsim_spectral_weight(p->sp);
  const unsigned char *keep = afsim_spectral_keep(p->sp);
  int nx = afsim_spectral_n(p->sp, 0), ny = afsim_spectral_n(p->sp, 1);
  /* resolved range: N/2, or N/3 under the 2/3 rule */
  int dealias = 0;
  for (size_t m = 0; m < p->nmodes && !dealias; m++) dealias = !keep[m];
  double rx = dealias ? nx / 3.0 : nx / 2.0, ry = dealias ? ny / 3.0 : ny / 2.0;
  double total = 0, tail = 0;
  for (size_t m = 1; m < p->nmodes; m++) {
    int ix, iy;
    afsim_spectral_mode_index(p->sp, m, &ix, &iy);
    double e = w[m] * (creal(uh[m] * conj(uh[m])) + creal(uh[m + p->nmodes] * conj(uh[m + p->nmodes])));
    total += e;
    double r = ix / rx;
    if (p->dim == 2 && abs(iy) / ry > r) r = abs(iy) / ry;
    if (r > 2.0 / 3.0) tail += e;
  }
  return total > 0 ? tail / total : 0;
}

void afsim_pde_set_forcing(afsim_pde *p, afsim_forcing_fn fn, void *ctx) {
  p->forcing = fn;
  p->forcing_ctx = ctx;
  if (fn && !p->force) {
    p->force = afsim_spectral_alloc(2 * p->npoints * sizeof(double));
    p->force_hat = afsim_spectral_alloc(2 * p->nmodes * sizeof(double complex));
  }
}

void afsim_pde_transforms_only(afsim_pde *p, const double *u) {
  afsim_spectral_backward(p->sp, 2, (const double complex *)u, p->fields);
  afsim_spectral_forward_unscaled(p->sp, 1, p->stress, p->stress_hat);
  afsim_spectral_backward_destroy(p->sp, p->dim, p->vel_hat, p->vel);
  afsim_spectral_forward_unscaled(p->sp, 2 * p->dim + 1, p->flux, p->flux_hat);
}

void afsim_pde_neutral_mask(const afsim_pde *p, double *mask) {
  size_t nm = p->nmodes;
  int nx = afsim_spectral_n(p->sp, 0), ny = afsim_spectral_n(p->sp, 1);
  for (size_t i = 0; i < 4 * nm; i++) mask[i] = 1;
  for (size_t m = 0; m < nm; m++) {
    int ix, iy;
    afsim_spectral_mode_index(p->sp, m, &ix, &iy);
    int self_conjugate = (ix == 0 || ix == nx / 2) && (p->dim == 1 || iy == 0 || iy == ny / 2);
    if (self_conjugate) mask[2 * m + 1] = mask[2 * (nm + m) + 1] = 0;
  }
  mask[2 * nm] = 0; /* the mean of I: Eq. (8) conserves it */
}

/* ---- resolution watch and grid transfer (domain.refine = auto; src/core/refine.c) ---- */

void afsim_pde_watch_sums(const afsim_pde *p, const double *u, double sums[AFSIM_WATCH_SUMS]) {
  const double *w = afsim_spectral_weight(p->sp);
  const unsigned char *code = p->tail_code;
  const size_t nm = p->nmodes;
  int row0, nrows;
  afsim_spectral_rows(p->sp, &row0, &nrows);
  /* the mean (mode 0 of the whole grid) is held where row 0 is: the first mode there */
  const size_t first = row0 == 0 ? 1 : 0;
  for (int f = 0; f < 2; f++) {
    const double *c = u + 2 * (size_t)f * nm;
    double total = 0, s[4] = {0, 0, 0, 0};
    if (p->dim == 1) {
      /* 1D: the regions are index ranges (codes rise with m); three plain sums */
      const size_t m1 = p->tail_m1, m2 = p->tail_m2;
      double e0 = 0, e1 = 0, e2 = 0;
      for (size_t m = 1; m < m1; m++) e0 += w[m] * (c[2 * m] * c[2 * m] + c[2 * m + 1] * c[2 * m + 1]);
      for (size_t m = m1; m < m2; m++) e1 += w[m] * (c[2 * m] * c[2 * m] + c[2 * m + 1] * c[2 * m + 1]);
      for (size_t m = m2; m < nm; m++) e2 += w[m] * (c[2 * m] * c[2 * m] + c[2 * m + 1] * c[2 * m + 1]);
      total = e0 + e1 + e2;
      s[0] = e2;
      s[2] = e1 + e2;
    } else for (size_t m = first; m < nm; m++) {
      double e = w[m] * (c[2 * m] * c[2 * m] + c[2 * m + 1] * c[2 * m + 1]);
      total += e;
      unsigned k = code[m];
      if (k) {
        if (k & 1) s[0] += e;
        if (k & 2) s[1] += e;
        if (k & 4) s[2] += e;
        if (k & 8) s[3] += e;
      }
    }
    double *o = sums + 6 * f;
    o[0] = total;
    for (int r = 0; r < 4; r++) o[1 + r] = s[r];
    o[5] = first && nm ? c[0] * c[0] : 0;
  }
}

void afsim_pde_watch_tail_of_sums(const double sums[AFSIM_WATCH_SUMS], afsim_tail *out) {
  for (int f = 0; f < 2; f++) {
    const double *o = sums + 6 * f;
    /* a perturbation at round-off level (a decayed, homogeneous state) has a flat spectrum
     * of noise: energies below 1e-18 (1 + mean^2), amplitudes of 1e-9, do not count */
    double total = o[0] + 1e-18 * (1 + o[5]);
    for (int d = 0; d < 2; d++) {
      out->tail[f][d] = o[1 + d] / total;
      out->coarse[f][d] = o[3 + d] / total;
    }
  }
}

void afsim_pde_watch_tail(const afsim_pde *p, const double *u, afsim_tail *out) {
  double sums[AFSIM_WATCH_SUMS];
  afsim_pde_watch_sums(p, u, sums);
  afsim_pde_watch_tail_of_sums(sums, out);
}

void afsim_pde_watch_reset(afsim_pde *p) { p->watch_u = NULL; }

int afsim_pde_watch_mins(const afsim_pde *p, const double *u, double *minA, double *minI) {
  if (p->watch_u != u) return 0;
  *minA = p->watch_min[0];
  *minI = p->watch_min[1];
  return 1;
}

void afsim_pde_minima(afsim_pde *p, const double *u, double *minA, size_t *jA, double *minI, size_t *jI) {
  afsim_spectral_backward(p->sp, 2, (const double complex *)u, p->fields);
  p->watch_u = NULL; /* the scratch no longer holds the last evaluation's fields */
  const double *A = p->fields, *Iv = p->fields + p->npoints;
  size_t ja = 0, ji = 0;
  if (!p->npoints) { /* a slab of no rows (a distributed grid of few rows) */
    *minA = *minI = INFINITY;
    if (jA) *jA = 0;
    if (jI) *jI = 0;
    return;
  }
  for (size_t j = 1; j < p->npoints; j++) {
    if (A[j] < A[ja] || (isnan(A[j]) && !isnan(A[ja]))) ja = j;
    if (Iv[j] < Iv[ji] || (isnan(Iv[j]) && !isnan(Iv[ji]))) ji = j;
  }
  *minA = A[ja];
  *minI = Iv[ji];
  if (jA) *jA = ja;
  if (jI) *jI = ji;
}

/* Row index of wavenumber iy on an ny-row grid. */
static size_t row_of(int iy, int ny) { return (size_t)(iy >= 0 ? iy : ny + iy); }

afsim_status afsim_pde_transfer(afsim_pde *from, const double *u, afsim_pde *to, double *v, double *scratch,
                                afsim_error *err) {
  int fx = afsim_spectral_n(from->sp, 0), fy = afsim_spectral_n(from->sp, 1);
  int tx = afsim_spectral_n(to->sp, 0), ty = afsim_spectral_n(to->sp, 1);
  if (from->dim != to->dim || afsim_spectral_distributed(from->sp) || afsim_spectral_distributed(to->sp))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "grid transfer: grids of different kinds");
  if (tx >= fx && ty >= fy) {
    if (tx % fx || ty % fy) return afsim_error_set(err, AFSIM_ERR_INPUT, "grid transfer: %dx%d is not a multiple of %dx%d", tx, ty, fx, fy);
    /* exact zero-padding; a Nyquist coefficient of the coarse grid splits evenly between +k and -k */
    const size_t nmf = from->nmodes, nmt = to->nmodes;
    const int cx = fx / 2 + 1, ctx = tx / 2 + 1;
    memset(v, 0, 4 * nmt * sizeof(double));
    for (int f = 0; f < 2; f++) {
      const double complex *a = (const double complex *)u + (size_t)f * nmf;
      double complex *b = (double complex *)v + (size_t)f * nmt;
      for (size_t m = 0; m < nmf; m++) {
        int ix, iy;
        afsim_spectral_mode_index(from->sp, m, &ix, &iy);
        double complex c = a[m];
        if (ix == fx / 2 && tx > fx) c *= 0.5;
        if (from->dim == 1) {
          b[ix] = c;
          continue;
        }
        (void)cx;
        if (iy == fy / 2 && ty > fy) {
          b[row_of(fy / 2, ty) * ctx + ix] = 0.5 * c;
          b[row_of(-fy / 2, ty) * ctx + ix] = 0.5 * c;
        } else {
          b[row_of(iy, ty) * ctx + ix] = c;
        }
      }
    }
    return AFSIM_OK;
  }
  if (tx <= fx && ty <= fy) {
    if (fx % tx || fy % ty) return afsim_error_set(err, AFSIM_ERR_INPUT, "grid transfer: %dx%d does not divide %dx%d", tx, ty, fx, fy);
    /* coarser: the fine grid's point values at the coarse points (positivity kept) */
    double *A = scratch, *Iv = scratch + from->npoints, *a = Iv + from->npoints, *iv = a + to->npoints;
    afsim_pde_to_physical(from, u, A, Iv);
    int sx = fx / tx, sy = fy / ty;
    for (int j = 0; j < ty; j++)
      for (int i = 0; i < tx; i++) {
        size_t src = (size_t)j * sy * fx + (size_t)i * sx, dst = (size_t)j * tx + i;
        a[dst] = A[src];
        iv[dst] = Iv[src];
      }
    afsim_pde_from_physical(to, a, iv, v);
    return AFSIM_OK;
  }
  return afsim_error_set(err, AFSIM_ERR_INPUT, "grid transfer: refine and coarsen one direction at a time");
}
