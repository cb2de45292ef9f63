/* The helpers several C tests share (declared in testutil.h). */
#include "testutil.h"

#include <stdarg.h>
#include <string.h>

#include "afsim/driver.h"

int test_passed_count = 0, test_failed_count = 0;

afsim_config test_config_of(const char *first, ...) {
  afsim_config cfg;
  afsim_config_defaults(&cfg);
  afsim_error err;
  va_list ap;
  va_start(ap, first);
  for (const char *s = first; s; s = va_arg(ap, const char *))
    CHECK_MSG(afsim_config_set(&cfg, s, &err) == AFSIM_OK, "%s", err.msg);
  va_end(ap);
  CHECK_MSG(afsim_config_finalize(&cfg, &err) == AFSIM_OK, "%s", err.msg);
  return cfg;
}

int test_config_from(afsim_config *cfg, const char *const *sets, size_t n) {
  afsim_error err;
  afsim_config_defaults(cfg);
  int ok = 1;
  for (size_t i = 0; i < n; i++) {
    afsim_status rc = afsim_config_set(cfg, sets[i], &err);
    CHECK_MSG(rc == AFSIM_OK, "%s: %s", sets[i], err.msg);
    if (rc != AFSIM_OK) ok = 0;
  }
  if (!ok) return 0;
  afsim_status rc = afsim_config_finalize(cfg, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s", err.msg);
  return rc == AFSIM_OK;
}

afsim_pde *test_pde_of(const afsim_config *cfg) {
  afsim_pde *pde = NULL;
  afsim_error err;
  afsim_status rc = afsim_pde_create(&pde, cfg, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s", err.msg);
  if (rc != AFSIM_OK) exit(1);
  return pde;
}

afsim_status test_integrate(afsim_pde *pde, double *u, const char *scheme, double dt, double T, double rtol,
                            unsigned long *steps) {
  afsim_driver_opts o = {.stepper = afsim_stepper_lookup(scheme), .t0 = 0, .T = T, .dt = dt, .every = T,
                         .rtol = rtol, .atol = 1e-3 * rtol};
  afsim_stats st;
  afsim_error err;
  afsim_status rc = afsim_integrate(afsim_pde_system(pde), u, &o, NULL, &st, NULL, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s: %s", scheme, err.msg);
  if (steps) *steps = st.steps;
  return rc;
}

double *test_fields_of(afsim_pde *pde, const double *u) {
  size_t np = afsim_pde_npoints(pde);
  double *A = malloc(2 * np * sizeof(double));
  afsim_pde_to_physical(pde, u, A, A + np);
  return A;
}

double test_rel_error(const double *a, const double *b, size_t n) {
  double e = 0, s = 0;
  for (size_t j = 0; j < n; j++) {
    e = fmax(e, fabs(a[j] - b[j]));
    s = fmax(s, fabs(b[j] - 1));
  }
  return e / s;
}

enum { CONS_MAX = 512 };

typedef struct cons_log {
  double t[CONS_MAX], mA[CONS_MAX], mI[CONS_MAX], mg[CONS_MAX];
  int n;
  afsim_pde *pde;
  double R, *work;
} cons_log;

static afsim_status cons_sample(void *ctx, double t, long idx, const double *u, const afsim_stats *st,
                                afsim_error *err) {
  (void)idx;
  (void)st;
  (void)err;
  cons_log *c = ctx;
  size_t np = afsim_pde_npoints(c->pde);
  afsim_pde_to_physical(c->pde, u, c->work, c->work + np);
  double g = 0;
  for (size_t j = 0; j < np; j++) g += c->R * c->work[j] * (1 - c->work[j]);
  if (c->n < CONS_MAX) {
    c->t[c->n] = t;
    c->mA[c->n] = afsim_pde_mean(c->pde, u, 0);
    c->mI[c->n] = afsim_pde_mean(c->pde, u, 1);
    c->mg[c->n] = g / (double)np;
    c->n++;
  }
  return AFSIM_OK;
}

void test_check_conservation(afsim_pde *pde, double *u, double R, double T, int nsamples, const char *label) {
  cons_log *c = calloc(1, sizeof *c);
  c->pde = pde;
  c->R = R;
  c->work = malloc(2 * afsim_pde_npoints(pde) * sizeof(double));
  afsim_driver_opts o = {.stepper = afsim_stepper_lookup("adaptive"), .t0 = 0, .T = T, .dt = 1e-3, .every = 0.02,
                         .rtol = 1e-10, .atol = 1e-14, .sample_at_start = 1};
  afsim_observer obs = {.ctx = c, .sample = cons_sample};
  afsim_stats st;
  afsim_error err;
  CHECK_MSG(afsim_integrate(afsim_pde_system(pde), u, &o, &obs, &st, NULL, &err) == AFSIM_OK, "%s: %s", label,
            err.msg);
  CHECK_MSG(c->n == nsamples, "%s: %d samples", label, c->n);
  double drift = 0;
  for (int k = 0; k < c->n; k++) drift = fmax(drift, fabs(c->mI[k] - c->mI[0]) / c->mI[0]);
  /* d/dt mean A = mean R A (1 - A): Simpson's rule over the samples */
  double integral = 0;
  for (int k = 0; k + 2 < c->n; k += 2)
    integral += (c->t[k + 2] - c->t[k]) / 6 * (c->mg[k] + 4 * c->mg[k + 1] + c->mg[k + 2]);
  double change = c->mA[c->n - 1] - c->mA[0];
  printf("%s: I drift %.3e; mean A change %.9e vs integral of growth %.9e\n", label, drift, change, integral);
  CHECK(drift < 1e-12);
  CHECK(fabs(change) > 1e-4); /* the test is not vacuous */
  CHECK_CLOSE(change, integral, 1e-8);
  free(c->work);
  free(c);
}

void test_check_order(test_solve_fn solve, const char *scheme, const double *ref, size_t n, double dt0, int steps,
                      double order, double tol) {
  double e_prev = 0;
  for (int k = 0; k < steps; k++) {
    double dt = dt0 / (1 << k);
    double *A = solve(scheme, dt);
    double e = test_rel_error(A, ref, n);
    free(A);
    printf("%s dt %.5g: error %.4e", scheme, dt, e);
    if (k) {
      double p = log2(e_prev / e);
      printf("  observed order %.3f", p);
      CHECK_MSG(fabs(p - order) < tol, "%s: order %.3f, expected %.1f +- %.2f", scheme, p, order, tol);
    }
    printf("\n");
    e_prev = e;
  }
}

afsim_bifurcation_opts test_vary_pe(const double *values, size_t n) {
  afsim_bifurcation_opts o;
  afsim_bifurcation_defaults(&o);
  o.key = "Pe";
  o.values = values;
  o.nvalues = n;
  o.threads = 2;
  return o;
}

afsim_status test_collect(void *ctx, double t, const double *A, const double *Iv, size_t np, afsim_error *err) {
  (void)Iv;
  (void)err;
  test_collector *c = ctx;
  if (t < c->tmin - 1e-9 || c->nt >= c->cap) return AFSIM_OK;
  memcpy(c->kymo + c->nt * np, A, np * sizeof(double));
  c->nt++;
  return AFSIM_OK;
}
