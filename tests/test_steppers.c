/* Time-steppers on ODEs with known solutions: convergence orders, phi-functions,
 * error control, landing on output times. */
#include <math.h>
#include <string.h>

#include "afsim/driver.h"
#include "afsim/stepper.h"
#include "testutil.h"

/* Logistic growth split as a stiff linear part and the rest:
 *   u' = r u (1 - u) = L u + N(u),  L = -lambda,  N(u) = (lambda + r) u - r u^2
 * exact: u(t) = 1 / (1 + (1/u0 - 1) e^{-r t}). Two components with different lambda. */
typedef struct { double r; double lambda[2]; } logistic;

static afsim_status logistic_n(void *ctx, double t, const double *u, double *nu, afsim_error *err) {
  (void)t;
  (void)err;
  const logistic *p = ctx;
  for (int i = 0; i < 2; i++) nu[i] = (p->lambda[i] + p->r) * u[i] - p->r * u[i] * u[i];
  return AFSIM_OK;
}

static double logistic_exact(double r, double u0, double t) { return 1 / (1 + (1 / u0 - 1) * exp(-r * t)); }

/* Every registered scheme, stepped with fixed steps h (adaptive ones too: their solution
 * weights), on a Bernoulli equation split as a stiff linear part and a nonlinear rest,
 *   u' = -lambda u + u^2,  u(t) = lambda / (1 + (lambda / u0 - 1) e^{lambda t}),
 * two components with lambda = 2 and 10. Returns the max error at t = 1. */
static const double bern_lambda[2] = {2, 10}, bern_u0[2] = {0.5, 1.5};

static afsim_status bernoulli_n(void *ctx, double t, const double *u, double *nu, afsim_error *err) {
  (void)ctx;
  (void)t;
  (void)err;
  for (int i = 0; i < 2; i++) nu[i] = u[i] * u[i];
  return AFSIM_OK;
}

static double bernoulli_exact(int i, double t) {
  double l = bern_lambda[i];
  return l / (1 + (l / bern_u0[i] - 1) * exp(l * t));
}

static double fixed_step_error(const afsim_stepper_type *s, int nsteps) {
  const double lin[2] = {-bern_lambda[0], -bern_lambda[1]}, h = 1.0 / nsteps;
  afsim_system sys = {.dim = 2, .lin = lin, .nonlinear = bernoulli_n};
  void *state;
  afsim_error err;
  CHECK(s->alloc(&state, s->data, &sys, &err) == AFSIM_OK);
  double u[2] = {bern_u0[0], bern_u0[1]}, un[2], est[2];
  for (int n = 0; n < nsteps; n++) {
    afsim_step_io io = {u, NULL, un, NULL, 0, s->embedded_order > 0 ? est : NULL};
    CHECK(s->apply(state, s->data, &sys, n * h, h, &io, &err) == AFSIM_OK);
    memcpy(u, un, sizeof u);
  }
  s->free(state);
  return fmax(fabs(u[0] - bernoulli_exact(0, 1)), fabs(u[1] - bernoulli_exact(1, 1)));
}

/* Least-squares slope of log e against log h, h = 1/8 to 1/512, over at most 4 errors above
 * round-off (1e-13). */
static double fitted_order(const afsim_stepper_type *s, int *npoints) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (int k = 0; k < 7 && m < 4; k++) {
    int nsteps = 8 << k;
    double e = fixed_step_error(s, nsteps);
    if (!(e > 1e-13)) break;
    double x = log(1.0 / nsteps), y = log(e);
    sx += x, sy += y, sxx += x * x, sxy += x * y, m++;
  }
  *npoints = m;
  return m >= 2 ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : NAN;
}

/* The registry: each scheme's measured order is the order it declares. */
static void test_orders(void) {
  for (int i = 0; i < afsim_stepper_count(); i++) {
    const afsim_stepper_type *s = afsim_stepper_at(i);
    int m;
    double p = fitted_order(s, &m);
    printf("%-12s declared order %d, measured %.3f (%d step sizes)\n", s->name, s->order, p, m);
    CHECK_MSG(m >= 3, "%s: fewer than 3 step sizes above round-off", s->name);
    CHECK_MSG(fabs(p - s->order) < 0.2, "%s: measured order %.3f, declared %d", s->name, p, s->order);
  }
}

/* Adaptive schemes: the error estimate of one step shrinks like h^(embedded_order + 1). */
static void test_embedded_orders(void) {
  const double lin[2] = {-bern_lambda[0], -bern_lambda[1]};
  afsim_system sys = {.dim = 2, .lin = lin, .nonlinear = bernoulli_n};
  for (int i = 0; i < afsim_stepper_count(); i++) {
    const afsim_stepper_type *s = afsim_stepper_at(i);
    if (s->embedded_order <= 0) continue;
    void *state;
    afsim_error err;
    CHECK(s->alloc(&state, s->data, &sys, &err) == AFSIM_OK);
    double e[2];
    for (int q = 0; q < 2; q++) {
      double h = 0.01 / (1 << q), u[2] = {bern_u0[0], bern_u0[1]}, un[2], est[2];
      afsim_step_io io = {u, NULL, un, NULL, 0, est};
      CHECK(s->apply(state, s->data, &sys, 0, h, &io, &err) == AFSIM_OK);
      e[q] = fmax(fabs(est[0]), fabs(est[1]));
    }
    double p = log2(e[0] / e[1]);
    printf("%-12s embedded order %d: local error estimate ~ h^%.2f\n", s->name, s->embedded_order, p);
    CHECK_MSG(fabs(p - (s->embedded_order + 1)) < 0.3, "%s: estimate ~ h^%.2f", s->name, p);
    s->free(state);
  }
}

static void test_phi(void) {
  /* against long-double series / closed forms at several magnitudes */
  const double zs[] = {-1e-12, -1e-6, -0.3, -0.999, -1.0, -3.5, -40, -800, 0.5, 2.0};
  for (size_t q = 0; q < sizeof zs / sizeof zs[0]; q++) {
    double z = zs[q], phi[5];
    afsim_phi_functions(z, 4, phi);
    /* reference: phi_j from the series in long double for |z| <= 4, closed form otherwise */
    long double ref[5];
    if (fabs(z) <= 4) {
      for (int j = 0; j <= 4; j++) {
        long double fact = 1, sum = 0, term;
        for (int k = 2; k <= j; k++) fact *= k;
        term = 1.0L / fact;
        for (int k = 0; k < 60; k++) {
          sum += term;
          term *= (long double)z / (k + 1 + j);
        }
        ref[j] = sum;
      }
    } else {
      long double e = expl((long double)z), zz = z;
      ref[0] = e;
      ref[1] = (e - 1) / zz;
      ref[2] = (e - 1 - zz) / (zz * zz);
      ref[3] = (e - 1 - zz - zz * zz / 2) / (zz * zz * zz);
      ref[4] = (e - 1 - zz - zz * zz / 2 - zz * zz * zz / 6) / (zz * zz * zz * zz);
    }
    for (int j = 0; j <= 4; j++)
      CHECK_MSG(fabs(phi[j] - (double)ref[j]) <= 1e-13 * fabs((double)ref[j]) + 1e-300,
                "phi_%d(%g) = %.17g, expected %.17Lg", j, z, phi[j], ref[j]);
  }
}

/* Adaptive on the stiff logistic problem: error proportional to rtol, lands on outputs. */
typedef struct { double times[64]; int n; } sample_log;
static afsim_status log_sample(void *ctx, double t, long idx, const double *u, const afsim_stats *st,
                               afsim_error *err) {
  (void)u;
  (void)st;
  (void)err;
  sample_log *s = ctx;
  if (s->n < 64) s->times[s->n] = t;
  CHECK(idx == s->n);
  s->n++;
  return AFSIM_OK;
}

static void test_adaptive(void) {
  const afsim_stepper_type *s = afsim_stepper_lookup("adaptive");
  CHECK(s && s->embedded_order == 4);
  logistic p = {1.0, {200.0, 2.0}};
  double lin[2] = {-p.lambda[0], -p.lambda[1]};
  double prev = 0;
  for (int q = 0; q < 5; q++) {
    double rtol = pow(10, -4 - q);
    unsigned long count = 0;
    afsim_system sys = {.dim = 2, .lin = lin, .nonlinear = logistic_n, .ctx = &p, .rhs_count = &count};
    double u[2] = {0.1, 0.3};
    afsim_driver_opts o = {.stepper = s, .t0 = 0, .T = 3, .dt = 1e-3, .every = 0.25, .rtol = rtol, .atol = 1e-14,
                           .sample_at_start = 1};
    sample_log log = {.n = 0};
    afsim_observer obs = {.ctx = &log, .sample = log_sample};
    afsim_stats st;
    afsim_error err;
    CHECK(afsim_integrate(&sys, u, &o, &obs, &st, NULL, &err) == AFSIM_OK);
    double e = fmax(fabs(u[0] - logistic_exact(1, 0.1, 3)) / logistic_exact(1, 0.1, 3),
                    fabs(u[1] - logistic_exact(1, 0.3, 3)) / logistic_exact(1, 0.3, 3));
    printf("adaptive rtol %.0e: rel error %.3e, %lu steps, %lu rejected, %lu rhs\n", rtol, e, st.steps, st.rejected,
           count);
    CHECK_MSG(e < 10 * rtol, "error %.3e not below 10 rtol", e);
    CHECK(log.n == 13);
    for (int k = 0; k < 13 && k < log.n; k++) CHECK(log.times[k] == 0.25 * k); /* exactly on the output times */
    CHECK(st.rhs_evals == count);
    if (q > 0) CHECK(e < prev);
    prev = e;
  }
}

/* Dormand-Prince on an ODE with L = 0: order 5 by fixed steps is checked through
 * the error estimate shrinking like h^5. */
static afsim_status harmonic(void *ctx, double t, const double *u, double *nu, afsim_error *err) {
  (void)ctx;
  (void)t;
  (void)err;
  nu[0] = u[1];
  nu[1] = -u[0];
  return AFSIM_OK;
}

static void test_dp54_order(void) {
  const afsim_stepper_type *s = afsim_stepper_lookup("adaptive");
  afsim_system sys = {.dim = 2, .lin = NULL, .nonlinear = harmonic};
  void *state;
  afsim_error err;
  CHECK(s->alloc(&state, s->data, &sys, &err) == AFSIM_OK);
  double e[2];
  for (int q = 0; q < 2; q++) {
    double h = 0.1 / (1 << q), u[2] = {1, 0}, un[2], ee[2];
    afsim_step_io io = {u, NULL, un, NULL, 0, ee};
    CHECK(s->apply(state, s->data, &sys, 0, h, &io, &err) == AFSIM_OK);
    e[q] = fabs(un[0] - cos(h)) + fabs(un[1] + sin(h));
  }
  /* local error of an order-5 method ~ h^6 */
  CHECK_MSG(log2(e[0] / e[1]) > 5.5, "local order %.2f", log2(e[0] / e[1]));
  s->free(state);
}

static void test_registry(void) {
  CHECK(afsim_stepper_lookup("imex-euler") == &afsim_stepper_imex_euler);
  CHECK(afsim_stepper_lookup("lawson-dp54") == &afsim_stepper_lawson_dp54);
  CHECK(afsim_stepper_lookup("nope") == NULL);
  CHECK(afsim_stepper_count() >= 3);
}

static void test_fixed_step_validation(void) {
  logistic p = {1.0, {20.0, 2.0}};
  double lin[2] = {-20, -2}, u[2] = {0.1, 0.3};
  afsim_system sys = {.dim = 2, .lin = lin, .nonlinear = logistic_n, .ctx = &p};
  afsim_driver_opts o = {.stepper = &afsim_stepper_etdrk4, .t0 = 0, .T = 1, .dt = 0.3, .every = 0.5};
  afsim_stats st;
  afsim_error err;
  CHECK(afsim_integrate(&sys, u, &o, NULL, &st, NULL, &err) == AFSIM_ERR_INPUT);
}

/* u' = -exp(10 t) u: the decay rate grows without bound, the solution is smooth and tiny,
 * so every step is accepted while the explicit stability limit shrinks the steps; the
 * driver must stop at h_min instead of taking ever smaller accepted steps. */
static afsim_status runaway(void *ctx, double t, const double *u, double *nu, afsim_error *err) {
  (void)ctx;
  (void)err;
  nu[0] = -exp(10 * t) * u[0];
  return AFSIM_OK;
}

static void test_accepted_steps_below_minimum(void) {
  afsim_system sys = {.dim = 1, .lin = NULL, .nonlinear = runaway};
  double u[1] = {1};
  afsim_driver_opts o = {.stepper = afsim_stepper_lookup("adaptive"), .t0 = 0, .T = 3, .dt = 1e-3, .every = 3,
                         .rtol = 1e-6, .atol = 1e-12, .h_min = 1e-6};
  afsim_stats st;
  afsim_error err;
  afsim_status rc = afsim_integrate(&sys, u, &o, NULL, &st, NULL, &err);
  CHECK(rc == AFSIM_ERR_RUN);
  CHECK_MSG(strstr(err.msg, "below the minimum") != NULL, "%s", err.msg);
  CHECK(st.steps < 1000000);
  CHECK(st.t_end > 0.5 && st.t_end < 3);
}

int main(void) {
  test_accepted_steps_below_minimum();
  test_registry();
  test_phi();
  test_orders();
  test_embedded_orders();
  test_dp54_order();
  test_adaptive();
  test_fixed_step_validation();
  return TEST_SUMMARY();
}
