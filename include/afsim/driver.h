/* afsim/driver.h - error control, controlled steps, and the driver that integrates to T.
 *
 * Layers (GSL ode-initval2 style):
 *   step:     afsim_stepper_type (afsim/stepper.h): one step of one method;
 *   control:  afsim_error_norm() and afsim_control_next_h(): accept/reject and the next h;
 *   evolve:   afsim_evolve: the integrator handle, allocated once and stepped many times;
 *             afsim_evolve_apply() makes one controlled attempt;
 *   driver:   afsim_integrate(): from t0 to T, landing exactly on every output time,
 *             calling the observer at each sample, counting statistics, honouring a stop
 *             flag. One driver serves every stepper, 1D, 2D and the reduced models. */
#ifndef AFSIM_DRIVER_H
#define AFSIM_DRIVER_H

#include <signal.h>
#include <stddef.h>

#include "afsim/stepper.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Run statistics, the numbers a numerical person asks for first. */
typedef struct afsim_stats {
  unsigned long steps;      /* accepted steps */
  unsigned long rejected;   /* rejected attempts (adaptive) */
  unsigned long rhs_evals;  /* evaluations of N */
  double wall_s;            /* wall-clock seconds in the driver */
  double h_min, h_max;      /* smallest / largest accepted step */
  double t_end;             /* time reached */
  double h_next;            /* step the driver would try next (adaptive; = dt for fixed steps) */
} afsim_stats;

/* Weighted RMS norm of an error estimate: sqrt(mean((e_i / (atol + rtol max(|u_i|,|v_i|)))^2)).
 * u and v are the states before and after the step. */
double afsim_error_norm(size_t n, const double *e, const double *u, const double *v, double rtol, double atol);

/* The sum of squares inside afsim_error_norm (for norms reduced across processes). */
double afsim_error_sumsq(size_t n, const double *e, const double *u, const double *v, double rtol, double atol);

/* PI step-size controller (Gustafsson / Hairer-Wanner II.4): next h from the current
 * error norm, the previous accepted norm and the order of the estimate, with safety
 * factor 0.9 and growth limited to [0.2, 5]. */
double afsim_control_next_h(double h, double errnorm, double errnorm_prev, int embedded_order, int accepted);

/* ---- evolve: the integrator handle ----
 *
 * An afsim_evolve holds everything one integration carries from step to step: the
 * stepper's state (its cached h-dependent coefficients, e.g. the exponentials of Lawson
 * methods), the state vector and the buffer an attempt writes into (swapped on
 * acceptance, never copied), the FSAL derivative, the current step size and the
 * controller's memory (the error norm of the last accepted step). It is made once for a
 * system of a given size and scheme and stepped many times; nothing is allocated after
 * afsim_evolve_alloc. */
typedef struct afsim_evolve afsim_evolve;

/* What one attempt did. */
typedef struct afsim_attempt {
  int accepted;  /* the step was taken: time and state advanced */
  int rejected;  /* adaptive: the error test failed; time and state unchanged, smaller h */
  int landed;    /* accepted and the time is now t1 exactly */
  double h;      /* the step attempted */
} afsim_attempt;

/* Allocate an integrator for sys (its dim) with scheme type: AFSIM_OK or AFSIM_ERR_NOMEM.
 * The handle starts without a step size or controller memory (as after afsim_evolve_reset). */
afsim_status afsim_evolve_alloc(afsim_evolve **ev, const afsim_stepper_type *type, const afsim_system *sys,
                                afsim_error *err);
void afsim_evolve_free(afsim_evolve *ev);

/* Forget the step size, the controller's memory and the FSAL derivative: the next
 * integration behaves as with a fresh handle (the stepper's cached coefficients, which
 * depend on h only, are kept). */
void afsim_evolve_reset(afsim_evolve *ev);

/* Error control of adaptive schemes: relative and absolute tolerance of the weighted RMS
 * norm, and the smallest step allowed (the run fails below it, or below 16 ulps of t). */
void afsim_evolve_set_control(afsim_evolve *ev, double rtol, double atol, double h_min);

/* Put the handle at (t, u) (u copied; its N is evaluated by the next attempt). h > 0 sets
 * the step: fixed schemes step by h with t = step_index * h after each step (no
 * accumulated round-off), adaptive ones try h first; h <= 0 keeps the handle's step. */
void afsim_evolve_set_state(afsim_evolve *ev, double t, const double *u, double h, long long step_index);

/* One controlled attempt from the handle's time t toward t1 > t. Fixed schemes take one
 * step of h (landed when t reaches t1, which must be a step time). Adaptive schemes try
 * h, shortened to land on t1 exactly when t1 is near; compute the error norm (summed over
 * processes through sys->allreduce_sum when the system is distributed), accept or reject,
 * and choose the next step (PI controller, afsim_control_next_h). A step that leaves the
 * model's domain (N returns AFSIM_ERR_RUN) is rejected like one that is too inaccurate.
 * *at says what happened. Returns AFSIM_OK; AFSIM_ERR_RUN when the step size falls below
 * the minimum (rejected: state unchanged; accepted: the state is the accepted one); or the
 * stepper's or the reduction's failure (state unchanged). */
afsim_status afsim_evolve_apply(afsim_evolve *ev, const afsim_system *sys, double t1, afsim_attempt *at,
                                afsim_error *err);

/* The handle's scheme, number of unknowns, current state (valid until the next call),
 * time, and step size (the step to try next; 0 before any). */
const afsim_stepper_type *afsim_evolve_type(const afsim_evolve *ev);
size_t afsim_evolve_dim(const afsim_evolve *ev);
const double *afsim_evolve_state(const afsim_evolve *ev);
double afsim_evolve_time(const afsim_evolve *ev);
double afsim_evolve_step_size(const afsim_evolve *ev);

/* ---- driver ---- */

/* What the driver reports back while it runs. Any callback may be NULL. */
typedef struct afsim_observer {
  void *ctx;
  /* A sample at time t (t0 first, then every `every`, then T). Returning non-OK stops the run. */
  afsim_status (*sample)(void *ctx, double t, long sample_index, const double *u, const afsim_stats *st,
                         afsim_error *err);
  /* Called about every 0.2 s of wall time, for progress bars. */
  void (*progress)(void *ctx, double t, double T, const afsim_stats *st);
  /* After every accepted step, before the sample at t if there is one (sampling = 1):
   * the resolution watch of refining runs (src/core/refine.c). Returning non-OK stops the
   * run with u = this state. */
  afsim_status (*step)(void *ctx, double t, const double *u, int sampling, const afsim_stats *st, afsim_error *err);
} afsim_observer;

typedef struct afsim_driver_opts {
  const afsim_stepper_type *stepper;
  double t0, T;               /* integrate from t0 to T */
  double dt;                  /* fixed step, or first trial step for adaptive methods */
  double every;               /* sample interval; samples at t0 + k*every and at T */
  long first_sample_index;    /* index given to the sample at t0 */
  int sample_at_start;        /* call observer->sample at t0 (0 when resuming) */
  double rtol, atol;          /* adaptive only */
  double h_min;               /* adaptive: fail below this step (default 1e-12 min(T - t0, 1e3), >= 16 ulp(T)) */
  volatile sig_atomic_t *stop;/* set asynchronously to ask for a clean stop */
  long step_index0;           /* fixed step: index of the step at t0, so t = (step_index0 + n) dt */
  int use_sample_origin;      /* 1: samples at sample_origin + k every after t0 (a refining run
                               * restarting between samples); 0: at t0 + k every */
  double sample_origin;
} afsim_driver_opts;

/* Integrate sys from opts->t0 to opts->T, u in place (u holds the state at the time
 * reached, also after a failure: the last good state). Returns AFSIM_OK, AFSIM_ERR_RUN
 * (failure, message says when and why), AFSIM_INTERRUPTED (stop flag) or the status an
 * observer returned. Fixed-step methods need every and T - t0 to be whole multiples of
 * dt (AFSIM_ERR_INPUT otherwise). *h_inout (may be NULL) gives and receives the adaptive
 * step to try next, so a resumed run continues with the same step. */
afsim_status afsim_integrate(const afsim_system *sys, double *u, const afsim_driver_opts *opts,
                             const afsim_observer *obs, afsim_stats *stats, double *h_inout, afsim_error *err);

/* afsim_integrate with an integrator the caller holds (made by afsim_evolve_alloc for the
 * same scheme and sys->dim; opts->stepper may be NULL), so that repeated integrations
 * (the Lyapunov twin, one per sample interval) allocate nothing and keep the stepper's
 * cached coefficients, the step size and the controller's memory. The first step tried
 * is *h_inout if given and > 0, else the handle's step if it has one, else opts->dt;
 * after afsim_evolve_reset the result is bit for bit that of afsim_integrate. */
afsim_status afsim_integrate_evolve(afsim_evolve *ev, const afsim_system *sys, double *u,
                                    const afsim_driver_opts *opts, const afsim_observer *obs, afsim_stats *stats,
                                    double *h_inout, afsim_error *err);

#ifdef __cplusplus
}
#endif
#endif
