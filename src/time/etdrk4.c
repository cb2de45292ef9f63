/* ETDRK4 of Cox & Matthews, J. Comput. Phys. 176 (2002) 430, in the form of Kassam &
 * Trefethen, SIAM J. Sci. Comput. 26 (2005) 1214, Eq. (2.5). The coefficients use
 * afsim_phi_functions(), which has no cancellation for small |h L| (Taylor series),
 * instead of the contour integrals of Kassam & Trefethen: L is real here. */
#include <stdlib.h>

#include "afsim/stepper.h"

typedef struct {
  size_t dim;
  double h;
  double *E, *E2, *Q, *f1, *f2, *f3; /* per unknown */
  double *nu, *a, *na, *b, *nb, *c, *nc;
} etd_state;

static void etd_free(void *state) {
  etd_state *s = state;
  if (!s) return;
  double **arrs[] = {&s->E, &s->E2, &s->Q, &s->f1, &s->f2, &s->f3, &s->nu, &s->a, &s->na, &s->b, &s->nb, &s->c, &s->nc};
  for (size_t i = 0; i < sizeof arrs / sizeof arrs[0]; i++) free(*arrs[i]);
  free(s);
}

static afsim_status etd_alloc(void **state, const void *data, const afsim_system *sys, afsim_error *err) {
  (void)data;
  etd_state *s = calloc(1, sizeof *s);
  if (!s) return afsim_error_set(err, AFSIM_ERR_NOMEM, "etdrk4: out of memory");
  s->dim = sys->dim;
  double **arrs[] = {&s->E, &s->E2, &s->Q, &s->f1, &s->f2, &s->f3, &s->nu, &s->a, &s->na, &s->b, &s->nb, &s->c, &s->nc};
  for (size_t i = 0; i < sizeof arrs / sizeof arrs[0]; i++) {
    *arrs[i] = malloc(sys->dim * sizeof(double));
    if (!*arrs[i]) {
      etd_free(s);
      return afsim_error_set(err, AFSIM_ERR_NOMEM, "etdrk4: out of memory");
    }
  }
  *state = s;
  return AFSIM_OK;
}

static void etd_coefficients(etd_state *s, const afsim_system *sys, double h) {
  for (size_t i = 0; i < s->dim; i++) {
    double l = sys->lin ? sys->lin[i] : 0, phi[4], phi_half[2];
    afsim_phi_functions(h * l, 3, phi);
    afsim_phi_functions(0.5 * h * l, 1, phi_half);
    s->E[i] = phi[0];
    s->E2[i] = phi_half[0];
    s->Q[i] = 0.5 * h * phi_half[1];                      /* (e^{hL/2} - 1) / L */
    s->f1[i] = h * (phi[1] - 3 * phi[2] + 4 * phi[3]);  /* h^{-2} L^{-3} [-4 - hL + e^{hL}(4 - 3hL + h^2L^2)] */
    s->f2[i] = h * (phi[2] - 2 * phi[3]);               /* h^{-2} L^{-3} [2 + hL + e^{hL}(-2 + hL)] */
    s->f3[i] = h * (4 * phi[3] - phi[2]);               /* h^{-2} L^{-3} [-4 - 3hL - h^2L^2 + e^{hL}(4 - hL)] */
  }
  s->h = h;
}

static afsim_status etd_apply(void *state, const void *data, const afsim_system *sys, double t, double h,
                              afsim_step_io *io, afsim_error *err) {
  (void)data;
  etd_state *s = state;
  afsim_status st;
  if (h != s->h) etd_coefficients(s, sys, h);
  const size_t n = s->dim;
  const double *u = io->u, *nu = io->nu;
  if (!nu) {
    if ((st = afsim_system_eval(sys, t, u, s->nu, err)) != AFSIM_OK) return st;
    nu = s->nu;
  }
  for (size_t i = 0; i < n; i++) s->a[i] = s->E2[i] * u[i] + s->Q[i] * nu[i];
  if ((st = afsim_system_eval(sys, t + 0.5 * h, s->a, s->na, err)) != AFSIM_OK) return st;
  for (size_t i = 0; i < n; i++) s->b[i] = s->E2[i] * u[i] + s->Q[i] * s->na[i];
  if ((st = afsim_system_eval(sys, t + 0.5 * h, s->b, s->nb, err)) != AFSIM_OK) return st;
  for (size_t i = 0; i < n; i++) s->c[i] = s->E2[i] * s->a[i] + s->Q[i] * (2 * s->nb[i] - nu[i]);
  if ((st = afsim_system_eval(sys, t + h, s->c, s->nc, err)) != AFSIM_OK) return st;
  for (size_t i = 0; i < n; i++)
    io->u_new[i] = s->E[i] * u[i] + s->f1[i] * nu[i] + 2 * s->f2[i] * (s->na[i] + s->nb[i]) + s->f3[i] * s->nc[i];
  io->nu_new_valid = 0;
  return AFSIM_OK;
}

const afsim_stepper_type afsim_stepper_etdrk4 = {
    .name = "etdrk4",
    .summary = "Cox-Matthews exponential time differencing RK4 (order 4, fixed dt)",
    .reference = "Cox & Matthews, J. Comput. Phys. 176 (2002) 430; Kassam & Trefethen, SIAM J. Sci. Comput. 26 (2005) 1214",
    .order = 4,
    .embedded_order = 0,
    .default_dt = 1e-2,
    .alloc = etd_alloc,
    .apply = etd_apply,
    .free = etd_free,
};
