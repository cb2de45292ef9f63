/* The driver: integrate from t0 to T for any stepper, sampling at fixed output times.
 * One loop over the output times serves fixed and adaptive schemes; each attempt is one
 * afsim_evolve_apply (src/time/evolve.c). */
#include "afsim/driver.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


/* Whole number of steps of length dt in span, or -1 if span is not such a multiple. */
static long long whole_steps(double span, double dt) {
  double q = span / dt;
  long long n = llround(q);
  if (fabs(q - (double)n) > 1e-6 * fmax(1.0, fabs(q))) return -1;
  return n;
}

/* The output times after t0. Fixed steps count steps (a sample every per_sample steps,
 * shifted by phase, and at step nsteps = T), so that every output time is a step time
 * (step_index0 + k) dt exactly; adaptive steps land on origin + k every and on T. */
typedef struct schedule {
  int fixed;
  long long nsteps, per_sample, phase, k; /* fixed: k = step of the last output */
  double dt;
  long long step_index0;
  double origin, every, T;               /* adaptive */
  long k_out;
} schedule;

static afsim_status schedule_fixed(schedule *s, const afsim_driver_opts *o, afsim_error *err) {
  s->nsteps = whole_steps(o->T - o->t0, o->dt);
  s->per_sample = whole_steps(o->every, o->dt);
  /* the steps between sample_origin and t0 (a segment restarted between samples) */
  if (o->use_sample_origin && o->sample_origin < o->t0 && s->per_sample > 0) {
    long long since = whole_steps(o->t0 - o->sample_origin, o->dt);
    s->phase = since < 0 ? 0 : since % s->per_sample;
  }
  if (s->nsteps < 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "time.T - t0 = %g is not a whole number of steps time.dt = %g",
                           o->T - o->t0, o->dt);
  if (s->per_sample <= 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "output.every = %g is not a whole number of steps time.dt = %g",
                           o->every, o->dt);
  return AFSIM_OK;
}

static afsim_status schedule_init(schedule *s, const afsim_driver_opts *o, int adaptive, afsim_error *err) {
  memset(s, 0, sizeof *s);
  s->fixed = !adaptive;
  s->dt = o->dt;
  s->step_index0 = o->step_index0;
  s->origin = o->t0;
  s->every = o->every;
  s->T = o->T;
  s->k_out = 1;
  if (s->fixed) return schedule_fixed(s, o, err);
  if (o->use_sample_origin && o->sample_origin < o->t0) {
    /* restarted between samples: the next sample is the first origin + k every after t0 */
    s->origin = o->sample_origin;
    s->k_out = (long)floor((o->t0 - s->origin) / o->every) + 1;
    while (s->origin + (double)(s->k_out - 1) * o->every > o->t0) s->k_out--;
    while (!(s->origin + (double)s->k_out * o->every > o->t0 + 1e-12 * fmax(1.0, fabs(o->t0)))) s->k_out++;
  }
  return AFSIM_OK;
}

/* The next output time after t into *target; 0 when T is reached. */
static int schedule_next(schedule *s, double t, double *target) {
  if (s->fixed) {
    if (s->k >= s->nsteps) return 0;
    long long k = s->k + s->per_sample - (s->k + s->phase) % s->per_sample;
    s->k = k < s->nsteps ? k : s->nsteps;
    *target = (double)(s->step_index0 + s->k) * s->dt;
    return 1;
  }
  if (!(t < s->T)) return 0;
  *target = s->origin + (double)s->k_out++ * s->every;
  if (*target > s->T - 1e-12 * fmax(1.0, fabs(s->T))) *target = s->T;
  return 1;
}

/* What the loop keeps between attempts. */
typedef struct loop {
  const afsim_system *sys;
  afsim_evolve *ev;
  const afsim_driver_opts *o;
  const afsim_observer *obs;
  afsim_stats st;
  unsigned long rhs0;
  double wall0, last_progress;
  long sample_index;
  unsigned long attempts;
  int adaptive;
  double *h_inout;
} loop;

static void stats_update(loop *l) {
  l->st.rhs_evals = l->sys->rhs_count ? *l->sys->rhs_count - l->rhs0 : 0;
  l->st.wall_s = afsim_wall_time() - l->wall0;
  l->st.t_end = afsim_evolve_time(l->ev);
  l->st.h_next = afsim_evolve_step_size(l->ev);
}

static void count_attempt(afsim_stats *st, const afsim_attempt *at) {
  if (at->rejected) st->rejected++;
  if (!at->accepted) return;
  st->steps++;
  if (st->steps == 1 || at->h < st->h_min) st->h_min = at->h;
  if (st->steps == 1 || at->h > st->h_max) st->h_max = at->h;
}

static afsim_status take_sample(loop *l, afsim_error *err) {
  afsim_status rc = AFSIM_OK;
  if (l->obs && l->obs->sample) {
    stats_update(l);
    const afsim_evolve *ev = l->ev;
    rc = l->obs->sample(l->obs->ctx, afsim_evolve_time(ev), l->sample_index, afsim_evolve_state(ev), &l->st, err);
  }
  l->sample_index++;
  return rc;
}

/* After an accepted step: the step observer, then the sample if the step landed on one. */
static afsim_status after_step(loop *l, int landed, afsim_error *err) {
  const afsim_observer *obs = l->obs;
  if (obs && obs->step) {
    stats_update(l);
    afsim_status rc = obs->step(obs->ctx, afsim_evolve_time(l->ev), afsim_evolve_state(l->ev), landed, &l->st, err);
    if (rc != AFSIM_OK) {
      if (l->adaptive && l->h_inout) *l->h_inout = afsim_evolve_step_size(l->ev);
      return rc;
    }
  }
  return landed ? take_sample(l, err) : AFSIM_OK;
}

/* The stop flag, and the progress callback about every 0.2 s (the clock read every
 * attempt of an adaptive scheme, every 64 steps of a fixed one). */
static afsim_status after_attempt(loop *l) {
  if (l->o->stop && *l->o->stop) return AFSIM_INTERRUPTED;
  l->attempts++;
  if (l->obs && l->obs->progress && (l->adaptive || (l->attempts & 63) == 0)) {
    double now = afsim_wall_time();
    if (now - l->last_progress > 0.2) {
      l->last_progress = now;
      stats_update(l);
      l->obs->progress(l->obs->ctx, afsim_evolve_time(l->ev), l->o->T, &l->st);
    }
  }
  return AFSIM_OK;
}

/* The one loop: to every output time in turn, attempt by attempt. */
static afsim_status run_loop(loop *l, schedule *s, afsim_error *err) {
  afsim_status rc;
  if (l->o->sample_at_start && l->obs && l->obs->sample) {
    if ((rc = take_sample(l, err)) != AFSIM_OK) return rc;
  } else {
    l->sample_index++;
  }
  double target;
  while (schedule_next(s, afsim_evolve_time(l->ev), &target)) {
    afsim_attempt at = {0, 0, 0, 0};
    while (!at.landed) {
      rc = afsim_evolve_apply(l->ev, l->sys, target, &at, err);
      count_attempt(&l->st, &at);
      if (rc != AFSIM_OK) return rc;
      if (at.accepted && (rc = after_step(l, at.landed, err)) != AFSIM_OK) return rc;
      if ((rc = after_attempt(l)) != AFSIM_OK) return rc;
    }
  }
  if (l->adaptive && l->h_inout) *l->h_inout = afsim_evolve_step_size(l->ev);
  return AFSIM_OK;
}

static afsim_status check_opts(const afsim_evolve *ev, const afsim_system *sys, const afsim_driver_opts *o,
                               afsim_error *err) {
  if (!(o->T >= o->t0)) return afsim_error_set(err, AFSIM_ERR_INPUT, "final time %g is before the start %g", o->T, o->t0);
  if (!(o->every > 0)) return afsim_error_set(err, AFSIM_ERR_INPUT, "output interval must be > 0");
  if (!(o->dt > 0)) return afsim_error_set(err, AFSIM_ERR_INPUT, "time step must be > 0");
  if (o->stepper && o->stepper != afsim_evolve_type(ev))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "driver: the integrator was made for scheme %s, not %s",
                           afsim_evolve_type(ev)->name, o->stepper->name);
  if (sys->dim != afsim_evolve_dim(ev))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "driver: the integrator was made for %zu unknowns, not %zu",
                           afsim_evolve_dim(ev), sys->dim);
  return AFSIM_OK;
}

afsim_status afsim_integrate_evolve(afsim_evolve *ev, const afsim_system *sys, double *u,
                                    const afsim_driver_opts *o, const afsim_observer *obs, afsim_stats *stats,
                                    double *h_inout, afsim_error *err) {
  loop l = {.sys = sys, .ev = ev, .o = o, .obs = obs, .sample_index = o->first_sample_index, .h_inout = h_inout};
  l.adaptive = afsim_evolve_type(ev)->embedded_order > 0;
  schedule s;
  afsim_status rc = check_opts(ev, sys, o, err);
  if (rc == AFSIM_OK) rc = schedule_init(&s, o, l.adaptive, err);
  if (rc != AFSIM_OK) {
    if (stats) memset(stats, 0, sizeof *stats);
    return rc;
  }
  /* collapse threshold: 1e-12 of the run's span, but the span counted at most 1e3 (a run
   * to T = 1e12 must not demand steps of 1), and at least 16 ulps of t (evolve.c) */
  double h_min = o->h_min > 0 ? o->h_min : 1e-12 * fmin(fmax(o->T - o->t0, 1.0), 1e3);
  afsim_evolve_set_control(ev, o->rtol, o->atol, h_min);
  /* the first step: *h_inout, else the handle's own (a handle used before), else dt */
  double h = !l.adaptive ? o->dt : (h_inout && *h_inout > 0) ? *h_inout
                                 : afsim_evolve_step_size(ev) > 0 ? afsim_evolve_step_size(ev) : o->dt;
  afsim_evolve_set_state(ev, o->t0, u, h, o->step_index0);
  l.rhs0 = sys->rhs_count ? *sys->rhs_count : 0;
  l.wall0 = l.last_progress = afsim_wall_time();
  rc = run_loop(&l, &s, err);
  memcpy(u, afsim_evolve_state(ev), sys->dim * sizeof(double));
  stats_update(&l);
  if (stats) *stats = l.st;
  return rc;
}

afsim_status afsim_integrate(const afsim_system *sys, double *u, const afsim_driver_opts *o,
                             const afsim_observer *obs, afsim_stats *stats, double *h_inout, afsim_error *err) {
  afsim_evolve *ev;
  afsim_status rc = afsim_evolve_alloc(&ev, o->stepper, sys, err);
  if (rc != AFSIM_OK) {
    if (stats) memset(stats, 0, sizeof *stats);
    return rc;
  }
  rc = afsim_integrate_evolve(ev, sys, u, o, obs, stats, h_inout, err);
  afsim_evolve_free(ev);
  return rc;
}
