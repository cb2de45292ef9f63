/* The paper's semi-implicit scheme (Sec. 4): diffusion implicit, the rest explicit,
 *   u_{n+1} = (u_n + h N(t_n, u_n)) / (1 - h L).
 * First order; unconditionally stable for the diffusion, explicit limit for advection. */
#include <stdlib.h>

#include "afsim/stepper.h"

typedef struct {
  size_t dim;
  double h;      /* step the factors were made for */
  double *inv;   /* 1 / (1 - h L) */
  double *nu;    /* N(t, u) when the caller does not pass it */
} imex_state;

static afsim_status imex_alloc(void **state, const void *data, const afsim_system *sys, afsim_error *err) {
  (void)data;
  imex_state *s = calloc(1, sizeof *s);
  if (s) {
    s->dim = sys->dim;
    s->inv = malloc(sys->dim * sizeof(double));
    s->nu = malloc(sys->dim * sizeof(double));
  }
  if (!s || !s->inv || !s->nu) {
    if (s) { free(s->inv); free(s->nu); free(s); }
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "imex-euler: out of memory");
  }
  *state = s;
  return AFSIM_OK;
}

static afsim_status imex_apply(void *state, const void *data, const afsim_system *sys, double t, double h,
                               afsim_step_io *io, afsim_error *err) {
  (void)data;
  imex_state *s = state;
  if (h != s->h) {
    for (size_t i = 0; i < s->dim; i++) s->inv[i] = 1 / (1 - h * (sys->lin ? sys->lin[i] : 0));
    s->h = h;
  }
  const double *nu = io->nu;
  if (!nu) {
    afsim_status st = afsim_system_eval(sys, t, io->u, s->nu, err);
    if (st != AFSIM_OK) return st;
    nu = s->nu;
  }
  for (size_t i = 0; i < s->dim; i++) io->u_new[i] = (io->u[i] + h * nu[i]) * s->inv[i];
  io->nu_new_valid = 0;
  return AFSIM_OK;
}

static void imex_free(void *state) {
  imex_state *s = state;
  if (!s) return;
  free(s->inv);
  free(s->nu);
  free(s);
}

const afsim_stepper_type afsim_stepper_imex_euler = {
    .name = "imex-euler",
    .summary = "the paper's semi-implicit Euler: diffusion implicit, the rest explicit (order 1, fixed dt)",
    .reference = "Das, Chaudhuri, Sinha, Sec. 4; Ascher, Ruuth, Wetton, SIAM J. Numer. Anal. 32 (1995) 797",
    .order = 1,
    .embedded_order = 0,
    .default_dt = 1e-4,
    .alloc = imex_alloc,
    .apply = imex_apply,
    .free = imex_free,
};
