/* The evolve layer (GSL gsl_odeiv2_evolve): one integrator handle, allocated once, that
 * makes one controlled attempt at a time. It owns the stepper's state (cached exponentials,
 * stage vectors), the two state buffers it swaps between (no copy per step), the FSAL
 * derivative, the step size and the controller's memory. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/driver.h"

/* The smallest step allowed at time t: h_min, or 16 ulps of t if larger (a smaller step
 * would not advance t). */
#define STEP_FLOOR(h_min, t) fmax((h_min), 16 * DBL_EPSILON * fabs(t))

struct afsim_evolve {
  const afsim_stepper_type *type;
  void *state;            /* the stepper's */
  size_t dim;
  int adaptive;
  double *y, *y_new;      /* current state, and where an attempt writes (swapped on acceptance) */
  double *nu, *nu_new;    /* N(t, y) when nu_valid (FSAL), and where an attempt leaves N at the end */
  double *errv;           /* the local error estimate (adaptive) */
  int nu_valid;
  double t;
  double h;               /* adaptive: the step to try next (0: none yet); fixed: dt */
  double err_prev;        /* error norm of the last accepted step (0: none) */
  long long step;         /* fixed: t = step * h */
  double rtol, atol, h_min;
};

afsim_status afsim_evolve_alloc(afsim_evolve **out, const afsim_stepper_type *type, const afsim_system *sys,
                                afsim_error *err) {
  *out = NULL;
  afsim_evolve *ev = calloc(1, sizeof *ev);
  if (!ev) return afsim_error_set(err, AFSIM_ERR_NOMEM, "evolve: out of memory");
  ev->type = type;
  ev->dim = sys->dim;
  ev->adaptive = type->embedded_order > 0;
  const size_t bytes = (sys->dim ? sys->dim : 1) * sizeof(double);
  ev->y = malloc(bytes);
  ev->y_new = malloc(bytes);
  ev->nu = malloc(bytes);
  ev->nu_new = malloc(bytes);
  ev->errv = ev->adaptive ? malloc(bytes) : NULL;
  if (!ev->y || !ev->y_new || !ev->nu || !ev->nu_new || (ev->adaptive && !ev->errv)) {
    afsim_evolve_free(ev);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "evolve: out of memory for %zu unknowns", sys->dim);
  }
  afsim_status rc = type->alloc(&ev->state, type->data, sys, err);
  if (rc != AFSIM_OK) {
    ev->state = NULL;
    afsim_evolve_free(ev);
    return rc;
  }
  *out = ev;
  return AFSIM_OK;
}

void afsim_evolve_free(afsim_evolve *ev) {
  if (!ev) return;
  if (ev->state) ev->type->free(ev->state);
  free(ev->y);
  free(ev->y_new);
  free(ev->nu);
  free(ev->nu_new);
  free(ev->errv);
  free(ev);
}

void afsim_evolve_reset(afsim_evolve *ev) {
  ev->nu_valid = 0;
  ev->h = 0;
  ev->err_prev = 0;
}

void afsim_evolve_set_control(afsim_evolve *ev, double rtol, double atol, double h_min) {
  ev->rtol = rtol;
  ev->atol = atol;
  ev->h_min = h_min;
}

void afsim_evolve_set_state(afsim_evolve *ev, double t, const double *u, double h, long long step_index) {
  if (u != ev->y) memcpy(ev->y, u, ev->dim * sizeof(double));
  ev->nu_valid = 0; /* u is new to the handle: its N is not known */
  ev->t = t;
  if (h > 0) ev->h = h;
  ev->step = step_index;
}

const afsim_stepper_type *afsim_evolve_type(const afsim_evolve *ev) { return ev->type; }
size_t afsim_evolve_dim(const afsim_evolve *ev) { return ev->dim; }
const double *afsim_evolve_state(const afsim_evolve *ev) { return ev->y; }
double afsim_evolve_time(const afsim_evolve *ev) { return ev->t; }
double afsim_evolve_step_size(const afsim_evolve *ev) { return ev->h; }

/* The attempt's state and FSAL derivative become the current ones (pointers swapped). */
static void accept_state(afsim_evolve *ev, int nu_new_valid) {
  double *tmp = ev->y;
  ev->y = ev->y_new;
  ev->y_new = tmp;
  tmp = ev->nu;
  ev->nu = ev->nu_new;
  ev->nu_new = tmp;
  ev->nu_valid = nu_new_valid;
}

/* Fixed step: one step of h; t = step * h, so no round-off accumulates in t. */
static afsim_status apply_fixed(afsim_evolve *ev, const afsim_system *sys, double t1, afsim_attempt *at,
                                afsim_error *err) {
  afsim_step_io io = {ev->y, ev->nu_valid ? ev->nu : NULL, ev->y_new, ev->nu_new, 0, NULL};
  afsim_status rc = ev->type->apply(ev->state, ev->type->data, sys, ev->t, ev->h, &io, err);
  if (rc != AFSIM_OK) return rc;
  accept_state(ev, io.nu_new_valid);
  ev->t = (double)(++ev->step) * ev->h;
  at->accepted = 1;
  at->h = ev->h;
  at->landed = ev->t >= t1;
  return AFSIM_OK;
}

/* The step to try from t toward t1: h, or shortened to land on t1 exactly (*landing), or
 * to half the rest when a full step would leave a sliver of less than 5% of h. */
static double step_toward(double t, double t1, double h, int *landing) {
  double span = t1 - t, h_try = h;
  *landing = 0;
  if (h_try >= span * (1 - 1e-10) || t + 1.05 * h_try > t1) {
    if (h_try > span) h_try = span;
    else if (h_try < span) h_try = span < 2 * h_try ? 0.5 * span : h_try;
    *landing = h_try == span;
  }
  return h_try;
}

/* Weighted RMS norm of the attempt's error estimate, summed over every process for a
 * distributed system (sys->allreduce_sum), so that all of them accept or reject alike. */
static afsim_status attempt_norm(const afsim_evolve *ev, const afsim_system *sys, double *en) {
  const size_t n = ev->dim;
  if (!sys->allreduce_sum) {
    *en = afsim_error_norm(n, ev->errv, ev->y, ev->y_new, ev->rtol, ev->atol);
    return AFSIM_OK;
  }
  double sums[2] = {afsim_error_sumsq(n, ev->errv, ev->y, ev->y_new, ev->rtol, ev->atol), (double)n};
  afsim_status rc = sys->allreduce_sum(sys->ctx, sums, 2);
  if (rc != AFSIM_OK) return rc;
  *en = sqrt(sums[0] / sums[1]);
  if (!isfinite(*en)) *en = INFINITY;
  return AFSIM_OK;
}

/* An accepted attempt of h_try (error norm en): advance, and the next step size. A step
 * shortened to land keeps the regular h unless the controller asks for more. */
static afsim_status accept_adaptive(afsim_evolve *ev, double t1, double h_try, int landing, double en,
                                    int nu_new_valid, afsim_error *err) {
  accept_state(ev, nu_new_valid);
  ev->t = landing ? t1 : ev->t + h_try;
  double h_next = afsim_control_next_h(h_try, en, ev->err_prev, ev->type->embedded_order, 1);
  if (!(landing && h_try < ev->h)) ev->h = h_next;
  else if (h_next > ev->h) ev->h = h_next;
  ev->err_prev = fmax(en, 1e-4);
  /* a run whose accepted steps collapse (a stiff runaway held at the explicit stability
   * limit) fails like one whose rejected steps do */
  double floor = STEP_FLOOR(ev->h_min, ev->t);
  if (!landing && h_try < floor)
    return afsim_error_set(err, AFSIM_ERR_RUN, "t = %.6g: accepted step size %.3g is below the minimum %.3g", ev->t,
                           h_try, floor);
  return AFSIM_OK;
}

/* A rejected attempt: a smaller step, or failure below the minimum step. */
static afsim_status reject_adaptive(afsim_evolve *ev, double h_try, double en, afsim_status s1,
                                    const afsim_error *step_err, afsim_error *err) {
  ev->h = afsim_control_next_h(h_try, en, ev->err_prev, ev->type->embedded_order, 0);
  double floor = STEP_FLOOR(ev->h_min, ev->t);
  if (!(ev->h < floor)) return AFSIM_OK;
  if (s1 == AFSIM_ERR_RUN) {
    *err = *step_err;
    return afsim_error_set(err, AFSIM_ERR_RUN, "%s (even with step %.3g)", step_err->msg, h_try);
  }
  return afsim_error_set(err, AFSIM_ERR_RUN, "t = %.6g: step size %.3g fell below the minimum %.3g", ev->t, ev->h,
                         floor);
}

static afsim_status apply_adaptive(afsim_evolve *ev, const afsim_system *sys, double t1, afsim_attempt *at,
                                   afsim_error *err) {
  int landing;
  double h_try = step_toward(ev->t, t1, ev->h, &landing);
  afsim_step_io io = {ev->y, ev->nu_valid ? ev->nu : NULL, ev->y_new, ev->nu_new, 0, ev->errv};
  afsim_error step_err;
  afsim_status s1 = ev->type->apply(ev->state, ev->type->data, sys, ev->t, h_try, &io, &step_err), rc;
  double en;
  if (s1 == AFSIM_ERR_RUN) en = INFINITY; /* outside the model's domain: retry smaller */
  else if (s1 != AFSIM_OK) {
    *err = step_err;
    return s1;
  } else if ((rc = attempt_norm(ev, sys, &en)) != AFSIM_OK) return rc;
  at->h = h_try;
  if (en <= 1) {
    at->accepted = 1;
    at->landed = landing;
    return accept_adaptive(ev, t1, h_try, landing, en, io.nu_new_valid, err);
  }
  at->rejected = 1;
  return reject_adaptive(ev, h_try, en, s1, &step_err, err);
}

afsim_status afsim_evolve_apply(afsim_evolve *ev, const afsim_system *sys, double t1, afsim_attempt *at,
                                afsim_error *err) {
  memset(at, 0, sizeof *at);
  return ev->adaptive ? apply_adaptive(ev, sys, t1, at, err) : apply_fixed(ev, sys, t1, at, err);
}
