/* Largest Lyapunov exponent by a renormalised twin trajectory (Benettin et al. 1980). */
#include "afsim/lyapunov.h"

#include <math.h>
#include <stdlib.h>

#include "afsim/rng.h"

/* The fixed seed of the perturbation direction: every run perturbs the same way. */
#define PERTURB_SEED 0x6c79617075ULL

static int active(const double *mask, size_t i) { return !mask || mask[i] != 0; }

void afsim_lyapunov_start(afsim_lyapunov_acc *acc, double d0) {
  acc->d0 = d0;
  acc->sum_log = 0;
  acc->time = 0;
  acc->count = 0;
}

void afsim_lyapunov_perturb_masked(const afsim_lyapunov_acc *acc, size_t n, const double *u, const double *mask,
                                   double *w) {
  afsim_rng rng;
  afsim_rng_seed(&rng, PERTURB_SEED);
  double norm2 = 0;
  for (size_t i = 0; i < n; i++) {
    double r = 2 * afsim_rng_uniform(&rng) - 1; /* drawn for every i, so the direction does not depend on mask */
    w[i] = active(mask, i) ? r : 0;
    norm2 += w[i] * w[i];
  }
  double scale = norm2 > 0 ? acc->d0 / sqrt(norm2) : 0;
  for (size_t i = 0; i < n; i++) w[i] = u[i] + scale * w[i];
}

void afsim_lyapunov_perturb(const afsim_lyapunov_acc *acc, size_t n, const double *u, double *w) {
  afsim_lyapunov_perturb_masked(acc, n, u, NULL, w);
}

double afsim_lyapunov_renormalize_masked(afsim_lyapunov_acc *acc, size_t n, const double *u, const double *mask,
                                         double *w, double dt, int accumulate) {
  double d2 = 0;
  for (size_t i = 0; i < n; i++) {
    if (!active(mask, i)) w[i] = u[i];
    double e = w[i] - u[i];
    d2 += e * e;
  }
  double d = sqrt(d2);
  if (!isfinite(d)) return NAN; /* the twin left the domain: leave w as it is, the caller decides */
  if (d == 0) {
    /* The twin fell onto the trajectory (a superstable point of a map, or rounding):
     * the interval carries no information about the growth rate. Start it again. */
    afsim_lyapunov_perturb_masked(acc, n, u, mask, w);
    return -INFINITY;
  }
  double growth = log(d / acc->d0);
  double s = acc->d0 / d;
  for (size_t i = 0; i < n; i++) w[i] = u[i] + s * (w[i] - u[i]);
  if (accumulate) {
    acc->sum_log += growth;
    acc->time += dt;
    acc->count++;
  }
  return dt > 0 ? growth / dt : NAN;
}

double afsim_lyapunov_renormalize(afsim_lyapunov_acc *acc, size_t n, const double *u, double *w, double dt,
                                  int accumulate) {
  return afsim_lyapunov_renormalize_masked(acc, n, u, NULL, w, dt, accumulate);
}

double afsim_lyapunov_estimate(const afsim_lyapunov_acc *acc) {
  return acc->time > 0 ? acc->sum_log / acc->time : NAN;
}

afsim_status afsim_lyapunov_twin_masked(afsim_flow_fn flow, void *ctx, size_t n, double *u, const double *mask,
                                        double tau, long n_transient, long n_intervals, double d0, double *lambda,
                                        double *series, afsim_error *err) {
  if (!(tau > 0)) return afsim_error_set(err, AFSIM_ERR_INPUT, "Lyapunov: interval tau = %g must be > 0", tau);
  if (!(d0 > 0)) return afsim_error_set(err, AFSIM_ERR_INPUT, "Lyapunov: separation d0 = %g must be > 0", d0);
  if (n_intervals < 1 || n_transient < 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "Lyapunov: need n_intervals >= 1 and n_transient >= 0");
  double *w = malloc(n * sizeof(double));
  if (!w) return afsim_error_set(err, AFSIM_ERR_NOMEM, "Lyapunov: out of memory");
  afsim_lyapunov_acc acc;
  afsim_lyapunov_start(&acc, d0);
  afsim_lyapunov_perturb_masked(&acc, n, u, mask, w);
  afsim_status rc = AFSIM_OK;
  for (long i = 0; i < n_transient + n_intervals; i++) {
    if ((rc = flow(ctx, u, tau, err)) != AFSIM_OK) break;
    if ((rc = flow(ctx, w, tau, err)) != AFSIM_OK) break;
    int accumulate = i >= n_transient;
    double rate = afsim_lyapunov_renormalize_masked(&acc, n, u, mask, w, tau, accumulate);
    if (isnan(rate)) {
      rc = afsim_error_set(err, AFSIM_ERR_RUN, "Lyapunov: twin separation is not finite after interval %ld", i + 1);
      break;
    }
    if (accumulate && series) series[i - n_transient] = afsim_lyapunov_estimate(&acc);
  }
  if (lambda) *lambda = afsim_lyapunov_estimate(&acc);
  free(w);
  return rc;
}

afsim_status afsim_lyapunov_twin(afsim_flow_fn flow, void *ctx, size_t n, double *u, double tau, long n_transient,
                                 long n_intervals, double d0, double *lambda, double *series, afsim_error *err) {
  return afsim_lyapunov_twin_masked(flow, ctx, n, u, NULL, tau, n_transient, n_intervals, d0, lambda, series, err);
}
