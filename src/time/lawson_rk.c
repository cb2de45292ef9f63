/* Lawson (integrating-factor) explicit Runge-Kutta methods, one engine for every table.
 *
 * Writing u = e^{(t - t_n) L} w turns du/dt = L u + N into dw/dt = e^{-(t-t_n)L} N(e^{(t-t_n)L} w),
 * which an explicit RK method integrates; back in u (Lawson, SIAM J. Numer. Anal. 4 (1967) 372):
 *   U_i     = E(c_i) u_n + h sum_j a_ij E(c_i - c_j) K_j,   K_j = N(t_n + c_j h, U_j)
 *   u_{n+1} = E(1)   u_n + h sum_j b_j  E(1 - c_j)   K_j,    E(c) = exp(c h L)
 * with only non-negative exponents (c is non-decreasing), so nothing overflows however
 * stiff L is. The diffusion is integrated exactly; the step is limited by accuracy and
 * the non-stiff N only. With L = 0 (ODEs) this is the plain explicit RK method.
 * The embedded weights bhat give the error estimate h sum_j (b_j - bhat_j) E(1 - c_j) K_j.
 * E(d) for the distinct exponents d are cached for the last two step sizes (the regular
 * step and the one that lands on an output time). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/stepper.h"

#define MAXS 7
#define MAXD 24

typedef struct rk_table {
  int s;                 /* stages */
  double c[MAXS];
  double a[MAXS][MAXS];  /* strictly lower triangular */
  double b[MAXS];
  double bhat[MAXS];     /* embedded weights (unused when embedded_order == 0) */
  int fsal;              /* last stage is evaluated at the solution (c = 1, a_s = b) */
} rk_table;

/* Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19: RK5(4)7M, FSAL. */
static const rk_table dp54 = {
    .s = 7,
    .c = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1},
    .a = {{0},
          {1.0 / 5},
          {3.0 / 40, 9.0 / 40},
          {44.0 / 45, -56.0 / 15, 32.0 / 9},
          {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
          {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
          {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}},
    .b = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0},
    .bhat = {5179.0 / 57600, 0, 7571.0 / 16695, 393.0 / 640, -92097.0 / 339200, 187.0 / 2100, 1.0 / 40},
    .fsal = 1,
};

/* Bogacki & Shampine, Appl. Math. Lett. 2 (1989) 321: RK3(2), FSAL. */
static const rk_table bs32 = {
    .s = 4,
    .c = {0, 1.0 / 2, 3.0 / 4, 1},
    .a = {{0}, {1.0 / 2}, {0, 3.0 / 4}, {2.0 / 9, 1.0 / 3, 4.0 / 9}},
    .b = {2.0 / 9, 1.0 / 3, 4.0 / 9, 0},
    .bhat = {7.0 / 24, 1.0 / 4, 1.0 / 3, 1.0 / 8},
    .fsal = 1,
};

/* The classical fourth-order Runge-Kutta method (Kutta 1901). */
static const rk_table rk4 = {
    .s = 4,
    .c = {0, 0.5, 0.5, 1},
    .a = {{0}, {0.5}, {0, 0.5}, {0, 0, 1}},
    .b = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6},
    .fsal = 0,
};

typedef struct exp_cache {
  double h;      /* NAN when empty */
  double *E;     /* ndist arrays of dim */
  unsigned long last_use;
} exp_cache;

typedef struct lawson_state {
  int embedded;
  size_t dim;
  int ndist;
  double dist[MAXD];       /* distinct positive exponents */
  int idx_u[MAXS + 1];     /* exponent index of E(c_i) for the u_n term (row s = solution) */
  int idx[MAXS + 1][MAXS]; /* exponent index of E(c_i - c_j); -1 for exponent 0 */
  exp_cache cache[2];
  unsigned long clock;
  double *K[MAXS];
  double *U;
} lawson_state;

static int dist_index(lawson_state *s, double d) {
  if (d == 0) return -1; /* E(0) = 1 */
  for (int q = 0; q < s->ndist; q++)
    if (fabs(s->dist[q] - d) < 1e-14) return q;
  s->dist[s->ndist] = d;
  return s->ndist++;
}

static void lawson_free(void *state) {
  lawson_state *s = state;
  if (!s) return;
  for (int i = 0; i < MAXS; i++) free(s->K[i]);
  free(s->U);
  free(s->cache[0].E);
  free(s->cache[1].E);
  free(s);
}

/* Embedded weights present: the table gives an error estimate. */
static int has_embedded(const rk_table *tab) {
  for (int j = 0; j < tab->s; j++)
    if (tab->bhat[j] != 0) return 1;
  return 0;
}

static afsim_status lawson_alloc(void **state, const void *data, const afsim_system *sys, afsim_error *err) {
  const rk_table *tab = data;
  lawson_state *s = calloc(1, sizeof *s);
  if (!s) return afsim_error_set(err, AFSIM_ERR_NOMEM, "lawson: out of memory");
  s->embedded = has_embedded(tab);
  s->dim = sys->dim;
  /* the exponents the table needs: rows 0..s-1 are stages, row s is the solution */
  for (int i = 0; i <= tab->s; i++) {
    double ci = i < tab->s ? tab->c[i] : 1;
    s->idx_u[i] = dist_index(s, ci);
    /* stage i uses K_j for j < i; the solution row uses every stage */
    for (int j = 0; j < tab->s; j++) s->idx[i][j] = (j < i) ? dist_index(s, ci - tab->c[j]) : -1;
  }
  int ok = 1;
  for (int i = 0; i < tab->s; i++) ok &= (s->K[i] = malloc(s->dim * sizeof(double))) != NULL;
  ok &= (s->U = malloc(s->dim * sizeof(double))) != NULL;
  for (int q = 0; q < 2 && sys->lin; q++) {
    s->cache[q].h = NAN;
    ok &= (s->cache[q].E = malloc((size_t)s->ndist * s->dim * sizeof(double))) != NULL;
  }
  if (!ok) {
    lawson_free(s);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "lawson: out of memory for %zu unknowns", sys->dim);
  }
  *state = s;
  return AFSIM_OK;
}

/* E(d) for every distinct exponent at step h (NULL when L = 0). */
static const double *exponentials(lawson_state *s, const afsim_system *sys, double h) {
  if (!sys->lin) return NULL;
  s->clock++;
  for (int q = 0; q < 2; q++)
    if (s->cache[q].h == h) {
      s->cache[q].last_use = s->clock;
      return s->cache[q].E;
    }
  exp_cache *c = s->cache[0].last_use <= s->cache[1].last_use ? &s->cache[0] : &s->cache[1];
  for (int q = 0; q < s->ndist; q++) {
    double *E = c->E + (size_t)q * s->dim, a = s->dist[q] * h;
    /* complex coefficients store re and im with the same entry of L: one exp per value */
    for (size_t i = 0; i < s->dim; i++)
      E[i] = (i > 0 && sys->lin[i] == sys->lin[i - 1]) ? E[i - 1] : exp(a * sys->lin[i]);
  }
  c->h = h;
  c->last_use = s->clock;
  return c->E;
}

/* out = E(idx_u) u + h sum_j w_j E(idx_j) K_j over stages j < jend */
static void combine(const lawson_state *s, const double *E, int iu, const int *idx, const double *w, int jend,
                    double h, const double *u, double *out) {
  const size_t n = s->dim;
  if (u) {
    if (E && iu >= 0) {
      const double *Eu = E + (size_t)iu * n;
      for (size_t i = 0; i < n; i++) out[i] = Eu[i] * u[i];
    } else {
      memcpy(out, u, n * sizeof(double));
    }
  } else {
    memset(out, 0, n * sizeof(double));
  }
  for (int j = 0; j < jend; j++) {
    double hw = h * w[j];
    if (hw == 0) continue;
    const double *K = s->K[j];
    if (E && idx[j] >= 0) {
      const double *Ej = E + (size_t)idx[j] * n;
      for (size_t i = 0; i < n; i++) out[i] += hw * Ej[i] * K[i];
    } else {
      for (size_t i = 0; i < n; i++) out[i] += hw * K[i];
    }
  }
}

static afsim_status lawson_apply(void *state, const void *data, const afsim_system *sys, double t, double h,
                                 afsim_step_io *io, afsim_error *err) {
  lawson_state *s = state;
  const rk_table *tab = data;
  const double *E = exponentials(s, sys, h);
  afsim_status st;
  if (io->nu) memcpy(s->K[0], io->nu, s->dim * sizeof(double));
  else if ((st = afsim_system_eval(sys, t, io->u, s->K[0], err)) != AFSIM_OK) return st;
  int last = tab->fsal ? tab->s - 1 : tab->s; /* FSAL: the last stage is the solution */
  for (int i = 1; i < last; i++) {
    combine(s, E, s->idx_u[i], s->idx[i], tab->a[i], i, h, io->u, s->U);
    if ((st = afsim_system_eval(sys, t + tab->c[i] * h, s->U, s->K[i], err)) != AFSIM_OK) return st;
  }
  combine(s, E, s->idx_u[tab->s], s->idx[tab->s], tab->b, last, h, io->u, io->u_new);
  io->nu_new_valid = 0;
  if (tab->fsal) {
    if ((st = afsim_system_eval(sys, t + h, io->u_new, s->K[tab->s - 1], err)) != AFSIM_OK) return st;
    if (io->nu_new) {
      memcpy(io->nu_new, s->K[tab->s - 1], s->dim * sizeof(double));
      io->nu_new_valid = 1;
    }
  }
  if (s->embedded && io->err_est) {
    double w[MAXS];
    for (int j = 0; j < tab->s; j++) w[j] = tab->b[j] - tab->bhat[j];
    combine(s, E, -1, s->idx[tab->s], w, tab->s, h, NULL, io->err_est);
  }
  return AFSIM_OK;
}

const afsim_stepper_type afsim_stepper_lawson_dp54 = {
    .name = "adaptive",
    .summary = "Lawson (integrating-factor) Dormand-Prince 5(4): diffusion exact, error-controlled dt (alias lawson-dp54)",
    .reference = "Lawson, SIAM J. Numer. Anal. 4 (1967) 372; Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19",
    .order = 5,
    .embedded_order = 4,
    .default_dt = 1e-3,
    .data = &dp54,
    .alloc = lawson_alloc,
    .apply = lawson_apply,
    .free = lawson_free,
};

const afsim_stepper_type afsim_stepper_lawson_rk4 = {
    .name = "lawson-rk4",
    .summary = "Lawson (integrating-factor) classical RK4 (order 4, fixed dt)",
    .reference = "Lawson, SIAM J. Numer. Anal. 4 (1967) 372; Kutta (1901)",
    .order = 4,
    .embedded_order = 0,
    .default_dt = 1e-2,
    .data = &rk4,
    .alloc = lawson_alloc,
    .apply = lawson_apply,
    .free = lawson_free,
};

const afsim_stepper_type afsim_stepper_lawson_bs32 = {
    .name = "lawson-bs32",
    .summary = "Lawson (integrating-factor) Bogacki-Shampine 3(2): error-controlled dt, 3 evaluations a step",
    .reference = "Lawson, SIAM J. Numer. Anal. 4 (1967) 372; Bogacki & Shampine, Appl. Math. Lett. 2 (1989) 321",
    .order = 3,
    .embedded_order = 2,
    .default_dt = 1e-3,
    .data = &bs32,
    .alloc = lawson_alloc,
    .apply = lawson_apply,
    .free = lawson_free,
};
