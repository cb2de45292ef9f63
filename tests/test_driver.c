/* The evolve layer and the driver (afsim/driver.h): a handle reused gives what a fresh
 * integrator gives, bit for bit; an integration split at a sample continues exactly; no
 * allocation after the handle is made (malloc, calloc and realloc are wrapped at link time,
 * tests/evolve.cmake); the rejected-step paths; the error norm's reduction across processes. */
#include <math.h>
#include <string.h>

#include "afsim/driver.h"
#include "afsim/stepper.h"
#include "testutil.h"

/* ---- allocation counter (ld --wrap) ---- */
static unsigned long allocations;
void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n) {
  allocations++;
  return __real_malloc(n);
}
void *__wrap_calloc(size_t n, size_t size) {
  allocations++;
  return __real_calloc(n, size);
}
void *__wrap_realloc(void *p, size_t n) {
  allocations++;
  return __real_realloc(p, n);
}

/* Logistic growth with a stiff linear part split off (as in test_steppers.c):
 *   u' = r u (1 - u) = -lambda u + [(lambda + r) u - r u^2],  u(t) = 1 / (1 + (1/u0 - 1) e^{-r t}).
 * Autonomous, so N at a time does not depend on the time it is evaluated at. */
typedef struct {
  double r, lambda[2];
  int positive; /* N fails (AFSIM_ERR_RUN) for u < 0: the model's domain */
} logistic;

static afsim_status logistic_n(void *ctx, double t, const double *u, double *nu, afsim_error *err) {
  (void)t;
  const logistic *p = ctx;
  for (int i = 0; i < 2; i++) {
    if (p->positive && !(u[i] >= 0)) return afsim_error_set(err, AFSIM_ERR_RUN, "u = %g out of range", u[i]);
    nu[i] = (p->lambda[i] + p->r) * u[i] - p->r * u[i] * u[i];
  }
  return AFSIM_OK;
}

static logistic problem = {1.0, {20.0, 2.0}, 0};
static double lin[2] = {-20.0, -2.0};

static afsim_system logistic_system(unsigned long *count) {
  afsim_system sys = {.dim = 2, .lin = lin, .nonlinear = logistic_n, .ctx = &problem, .rhs_count = count};
  return sys;
}

static afsim_driver_opts opts_for(const afsim_stepper_type *s, double t0, double T, double every) {
  afsim_driver_opts o = {.stepper = s, .t0 = t0, .T = T, .dt = s->embedded_order > 0 ? 1e-3 : 0.01,
                         .every = every, .rtol = 1e-7, .atol = 1e-12, .sample_at_start = 1,
                         .step_index0 = llround(t0 / (s->embedded_order > 0 ? 1e-3 : 0.01))};
  return o;
}

/* Samples recorded, to compare two integrations. */
typedef struct { double t[64], u[64][2]; int n; } record;
static afsim_status rec_sample(void *ctx, double t, long idx, const double *u, const afsim_stats *st,
                               afsim_error *err) {
  (void)idx;
  (void)st;
  (void)err;
  record *r = ctx;
  if (r->n < 64) {
    r->t[r->n] = t;
    memcpy(r->u[r->n], u, sizeof r->u[0]);
  }
  r->n++;
  return AFSIM_OK;
}

/* A handle used before, then reset, gives the fresh integrator's result bit for bit. */
static void test_reuse_equals_fresh(const afsim_stepper_type *s) {
  unsigned long c1 = 0, c2 = 0;
  afsim_system sys1 = logistic_system(&c1), sys2 = logistic_system(&c2);
  afsim_driver_opts o = opts_for(s, 0, 1, 0.25);
  double u1[2] = {0.1, 0.3}, u2[2] = {0.1, 0.3}, other[2] = {0.7, 0.2};
  record r1 = {.n = 0}, r2 = {.n = 0};
  afsim_observer ob1 = {.ctx = &r1, .sample = rec_sample}, ob2 = {.ctx = &r2, .sample = rec_sample};
  afsim_stats st1, st2, junk;
  afsim_error err;
  CHECK(afsim_integrate(&sys1, u1, &o, &ob1, &st1, NULL, &err) == AFSIM_OK);
  afsim_evolve *ev;
  CHECK(afsim_evolve_alloc(&ev, s, &sys2, &err) == AFSIM_OK);
  afsim_driver_opts o_other = opts_for(s, 0, 0.5, 0.5);
  o_other.rtol = 1e-4;
  CHECK(afsim_integrate_evolve(ev, &sys2, other, &o_other, NULL, &junk, NULL, &err) == AFSIM_OK);
  afsim_evolve_reset(ev);
  c2 = 0;
  CHECK(afsim_integrate_evolve(ev, &sys2, u2, &o, &ob2, &st2, NULL, &err) == AFSIM_OK);
  CHECK_MSG(memcmp(u1, u2, sizeof u1) == 0, "%s: reused handle differs from a fresh one", s->name);
  CHECK(r1.n == 5 && r2.n == 5);
  CHECK(memcmp(r1.t, r2.t, sizeof r1.t) == 0 && memcmp(r1.u, r2.u, sizeof r1.u) == 0);
  CHECK(st1.steps == st2.steps && st1.rejected == st2.rejected && c1 == c2);
  CHECK(st1.h_min == st2.h_min && st1.h_max == st2.h_max && st1.h_next == st2.h_next);
  afsim_evolve_free(ev);
}

/* One call with a sample at T/2 equals two calls on one handle (0 to T/2, T/2 to T): the
 * handle keeps the step and the controller's memory; the second call evaluates N at T/2
 * once more (no FSAL value for a state handed in), which changes no bit (N autonomous). */
static void test_split_continues(const afsim_stepper_type *s) {
  afsim_system sys = logistic_system(NULL);
  afsim_driver_opts whole = opts_for(s, 0, 1, 0.5), first = opts_for(s, 0, 0.5, 0.5), second = opts_for(s, 0.5, 1, 0.5);
  whole.sample_at_start = first.sample_at_start = second.sample_at_start = 0;
  double u1[2] = {0.1, 0.3}, u2[2] = {0.1, 0.3};
  afsim_stats st, sa, sb;
  afsim_error err;
  afsim_evolve *ev;
  CHECK(afsim_evolve_alloc(&ev, s, &sys, &err) == AFSIM_OK);
  CHECK(afsim_integrate(&sys, u1, &whole, NULL, &st, NULL, &err) == AFSIM_OK);
  CHECK(afsim_integrate_evolve(ev, &sys, u2, &first, NULL, &sa, NULL, &err) == AFSIM_OK);
  CHECK(afsim_integrate_evolve(ev, &sys, u2, &second, NULL, &sb, NULL, &err) == AFSIM_OK);
  CHECK_MSG(memcmp(u1, u2, sizeof u1) == 0, "%s: split integration differs: %.17g vs %.17g", s->name, u1[0], u2[0]);
  CHECK(sa.steps + sb.steps == st.steps && sa.rejected + sb.rejected == st.rejected);
  afsim_evolve_free(ev);
}

/* Nothing is allocated once the handle exists: not by the driver, not by any stepper. */
static void test_no_allocation(const afsim_stepper_type *s) {
  afsim_system sys = logistic_system(NULL);
  afsim_driver_opts o = opts_for(s, 0, 2, 0.25);
  double u[2] = {0.1, 0.3};
  record r = {.n = 0};
  afsim_observer ob = {.ctx = &r, .sample = rec_sample};
  afsim_stats st;
  afsim_error err;
  afsim_evolve *ev;
  unsigned long before = allocations;
  CHECK(afsim_evolve_alloc(&ev, s, &sys, &err) == AFSIM_OK);
  CHECK_MSG(allocations > before, "the allocation counter does not count (link option --wrap missing)");
  before = allocations;
  CHECK(afsim_integrate_evolve(ev, &sys, u, &o, &ob, &st, NULL, &err) == AFSIM_OK);
  CHECK(afsim_integrate_evolve(ev, &sys, u, &o, &ob, &st, NULL, &err) == AFSIM_OK);
  CHECK_MSG(allocations == before, "%s: %lu allocations in the time loop", s->name, allocations - before);
  CHECK(r.n == 18 && st.steps > 0);
  afsim_evolve_free(ev);
}

/* Rejections: too large a first step is rejected (time and state unchanged, smaller h),
 * a step that leaves the model's domain likewise; a step that would have to fall below the
 * minimum fails with the model's message. */
static void test_rejections(void) {
  const afsim_stepper_type *s = afsim_stepper_lookup("adaptive");
  afsim_system sys = logistic_system(NULL);
  afsim_evolve *ev;
  afsim_error err;
  CHECK(afsim_evolve_alloc(&ev, s, &sys, &err) == AFSIM_OK);
  afsim_evolve_set_control(ev, 1e-10, 1e-14, 1e-12);
  const double u0[2] = {0.1, 0.3};
  afsim_evolve_set_state(ev, 0, u0, 0.9, 0);
  afsim_attempt at;
  CHECK(afsim_evolve_apply(ev, &sys, 10, &at, &err) == AFSIM_OK);
  CHECK(at.rejected && !at.accepted && !at.landed && at.h == 0.9);
  CHECK(afsim_evolve_time(ev) == 0 && memcmp(afsim_evolve_state(ev), u0, sizeof u0) == 0);
  CHECK(afsim_evolve_step_size(ev) < 0.9 && afsim_evolve_step_size(ev) >= 0.2 * 0.9);
  int n = 0;
  do CHECK(afsim_evolve_apply(ev, &sys, 10, &at, &err) == AFSIM_OK);
  while (!at.accepted && ++n < 100);
  CHECK(at.accepted && afsim_evolve_time(ev) == at.h && afsim_evolve_state(ev)[0] != u0[0]);
  /* landing: a target within reach is hit exactly */
  double t1 = afsim_evolve_time(ev) + 0.5 * afsim_evolve_step_size(ev);
  CHECK(afsim_evolve_apply(ev, &sys, t1, &at, &err) == AFSIM_OK);
  CHECK(at.accepted && at.landed && afsim_evolve_time(ev) == t1);
  /* the model's domain: N fails for u < 0, where the stages of too large a step go */
  problem.positive = 1;
  afsim_evolve_set_state(ev, 0, u0, 5, 0);
  CHECK(afsim_evolve_apply(ev, &sys, 10, &at, &err) == AFSIM_OK);
  CHECK_MSG(at.rejected && afsim_evolve_step_size(ev) == 0.25 * 5, "rejected %d, h %g", at.rejected,
            afsim_evolve_step_size(ev));
  /* ... and a state already outside fails once h is below the minimum, with N's message */
  const double outside[2] = {0.1, -0.1};
  afsim_evolve_set_state(ev, 0, outside, 1e-3, 0);
  afsim_status rc = AFSIM_OK;
  for (n = 0; n < 100 && rc == AFSIM_OK; n++) rc = afsim_evolve_apply(ev, &sys, 10, &at, &err);
  CHECK(rc == AFSIM_ERR_RUN && at.rejected);
  CHECK_MSG(strstr(err.msg, "out of range (even with step") != NULL, "%s", err.msg);
  problem.positive = 0;
  afsim_evolve_free(ev);
}

/* The error norm of a distributed system is reduced across processes: a reduction that
 * adds an identical second process (sums doubled) changes nothing; one that fails stops
 * the run with its status. */
static int reductions;
static afsim_status two_ranks(void *ctx, double *values, int n) {
  (void)ctx;
  reductions++;
  for (int i = 0; i < n; i++) values[i] *= 2;
  return AFSIM_OK;
}
static afsim_status broken_network(void *ctx, double *values, int n) {
  (void)ctx;
  (void)values;
  (void)n;
  return AFSIM_ERR_IO;
}

static void test_reduction(void) {
  const afsim_stepper_type *s = afsim_stepper_lookup("adaptive");
  afsim_system one = logistic_system(NULL), two = one;
  two.allreduce_sum = two_ranks;
  afsim_driver_opts o = opts_for(s, 0, 1, 1);
  double u1[2] = {0.1, 0.3}, u2[2] = {0.1, 0.3};
  afsim_stats st1, st2;
  afsim_error err;
  CHECK(afsim_integrate(&one, u1, &o, NULL, &st1, NULL, &err) == AFSIM_OK);
  CHECK(afsim_integrate(&two, u2, &o, NULL, &st2, NULL, &err) == AFSIM_OK);
  CHECK(memcmp(u1, u2, sizeof u1) == 0);
  CHECK(reductions == (int)(st2.steps + st2.rejected)); /* one per attempt */
  two.allreduce_sum = broken_network;
  CHECK(afsim_integrate(&two, u2, &o, NULL, &st2, NULL, &err) == AFSIM_ERR_IO);
}

/* A handle refuses another scheme or size. */
static void test_mismatch(void) {
  afsim_system sys = logistic_system(NULL), small = sys;
  small.dim = 1;
  afsim_evolve *ev;
  afsim_error err;
  CHECK(afsim_evolve_alloc(&ev, &afsim_stepper_etdrk4, &sys, &err) == AFSIM_OK);
  afsim_driver_opts o = opts_for(&afsim_stepper_etdrk4, 0, 1, 0.5);
  double u[2] = {0.1, 0.3};
  afsim_stats st;
  CHECK(afsim_integrate_evolve(ev, &small, u, &o, NULL, &st, NULL, &err) == AFSIM_ERR_INPUT);
  o.stepper = &afsim_stepper_imex_euler;
  CHECK(afsim_integrate_evolve(ev, &sys, u, &o, NULL, &st, NULL, &err) == AFSIM_ERR_INPUT);
  o.stepper = NULL;
  CHECK(afsim_integrate_evolve(ev, &sys, u, &o, NULL, &st, NULL, &err) == AFSIM_OK);
  afsim_evolve_free(ev);
}

int main(void) {
  for (int i = 0; i < afsim_stepper_count(); i++) {
    const afsim_stepper_type *s = afsim_stepper_at(i);
    test_reuse_equals_fresh(s);
    test_split_continues(s);
    test_no_allocation(s);
  }
  test_rejections();
  test_reduction();
  test_mismatch();
  return TEST_SUMMARY();
}
