/* Regime of a sampled trajectory: steady, periodic or aperiodic (criterion in
 * include/afsim/galerkin.h and docs/galerkin.md). One pass for the ranges, one for the
 * maxima of the chosen component; the periodicity test keeps a ring of the last
 * max_period maxima, so nothing is allocated. */
#include <math.h>

#include "afsim/galerkin.h"

/* A crossing of the mid-range level counts only after the signal fell this fraction of
 * its range below the level (hysteresis of the Poincare section). */
#define PEAK_HYSTERESIS 0.05
#define MAX_PERIOD_CAP 32

const char *afsim_regime_name(afsim_regime r) {
  switch (r) {
    case AFSIM_REGIME_STEADY: return "steady";
    case AFSIM_REGIME_PERIODIC: return "periodic";
    case AFSIM_REGIME_APERIODIC: return "aperiodic";
    case AFSIM_REGIME_UNRESOLVED: return "unresolved";
    case AFSIM_REGIME_DIVERGED: return "diverged";
  }
  return "?";
}

void afsim_regime_default_opts(afsim_regime_opts *o) {
  *o = (afsim_regime_opts){.scale = 0, .steady_tol = 1e-6, .periodic_tol = 1e-2, .max_period = 8,
                           .min_cycles = 4, .decay_factor = 2};
}

/* Vertex of the parabola through (t[i-1..i+1], x[i-1..i+1]): the refined peak. */
static void refine_peak(const double *t, const double *x, size_t stride, size_t i, double *tp, double *xp) {
  double h1 = t[i] - t[i - 1], h2 = t[i + 1] - t[i];
  double d1 = x[(i - 1) * stride] - x[i * stride], d2 = x[(i + 1) * stride] - x[i * stride];
  /* p(s) = x_i + b s + c s^2 with p(-h1) = x_{i-1}, p(h2) = x_{i+1} */
  double c = (d1 * h2 + d2 * h1) / (h1 * h2 * (h1 + h2));
  double b = (d2 - c * h2 * h2) / h2;
  double s = c < 0 ? -b / (2 * c) : 0;
  if (s < -h1) s = -h1;
  if (s > h2) s = h2;
  *tp = t[i] + s;
  *xp = x[i * stride] + b * s + c * s * s;
}

/* Statistics of the differences between peak k and peak k - p. */
typedef struct lag_stats {
  long pairs;
  double sum_dt, min_dt, max_dt, max_dx;
} lag_stats;

/* The classifier's inputs: enough finite samples at increasing times, and options in range. */
static afsim_status check_regime_input(size_t nt, const double *t, size_t ncomp, const double *x,
                                       const afsim_regime_opts *o, afsim_error *err) {
  if (nt < 9) return afsim_error_set(err, AFSIM_ERR_INPUT, "regime: %zu samples, need at least 9", nt);
  if (ncomp < 1) return afsim_error_set(err, AFSIM_ERR_INPUT, "regime: no components");
  if (o->max_period < 1 || o->max_period > MAX_PERIOD_CAP)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "regime: max_period %d must be 1..%d", o->max_period, MAX_PERIOD_CAP);
  if (o->min_cycles < 1) return afsim_error_set(err, AFSIM_ERR_INPUT, "regime: min_cycles must be >= 1");
  for (size_t i = 0; i < nt; i++) {
    if (!isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1])))
      return afsim_error_set(err, AFSIM_ERR_INPUT, "regime: sample times must increase (t[%zu] = %g)", i, t[i]);
    for (size_t c = 0; c < ncomp; c++)
      if (!isfinite(x[i * ncomp + c]))
        return afsim_error_set(err, AFSIM_ERR_INPUT, "regime: sample %zu, component %zu is not finite", i, c);
  }
  return AFSIM_OK;
}

/* Ranges over the whole window (the component with the largest, and its range) and the largest
 * range of any component in each third; *scale grows to the largest |x| seen. */
static void window_ranges(size_t nt, size_t ncomp, const double *x, double third_range[3], double *scale, int *best,
                          double *best_range) {
  const size_t cut[4] = {0, nt / 3, 2 * nt / 3, nt};
  for (size_t c = 0; c < ncomp; c++) {
    double lo = INFINITY, hi = -INFINITY;
    for (int q = 0; q < 3; q++) {
      double ql = INFINITY, qh = -INFINITY;
      for (size_t i = cut[q]; i < cut[q + 1]; i++) {
        double v = x[i * ncomp + c];
        if (v < ql) ql = v;
        if (v > qh) qh = v;
        if (fabs(v) > *scale) *scale = fabs(v);
      }
      if (qh - ql > third_range[q]) third_range[q] = qh - ql;
      if (ql < lo) lo = ql;
      if (qh > hi) hi = qh;
    }
    if (hi - lo > *best_range) {
      *best_range = hi - lo;
      *best = (int)c;
    }
  }
}

/* Poincare section of component best: upward crossings of its mid-range level c (linearly
 * interpolated; a crossing counts only after the signal was below c - hysteresis, so noise at
 * the level is not a crossing). Each cycle between two crossings is described by the crossing
 * time and the largest value in it; lag[p] collects the differences between cycles p apart.
 * Returns the number of complete cycles. */
static long section_lags(size_t nt, const double *t, size_t ncomp, const double *x, int best, double best_range,
                         int max_period, lag_stats *lag) {
  const double *xc = x + best;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < nt; i++) {
    lo = fmin(lo, xc[i * ncomp]);
    hi = fmax(hi, xc[i * ncomp]);
  }
  const double level = 0.5 * (lo + hi), hyst = PEAK_HYSTERESIS * best_range;
  double ring_t[MAX_PERIOD_CAP + 1], ring_x[MAX_PERIOD_CAP + 1];
  for (int p = 1; p <= max_period; p++) lag[p] = (lag_stats){0, 0, INFINITY, -INFINITY, 0};
  long K = 0;               /* complete cycles */
  int armed = 0, started = 0;
  double t_cross = 0, cyc_max = -INFINITY;
  size_t cyc_max_i = 0;
  for (size_t i = 1; i < nt; i++) {
    double v = xc[i * ncomp], v0 = xc[(i - 1) * ncomp];
    if (v < level - hyst) armed = 1;
    if (!(armed && v0 < level && v >= level)) {
      if (started && v > cyc_max) {
        cyc_max = v;
        cyc_max_i = i;
      }
      continue;
    }
    double tc = t[i - 1] + (level - v0) / (v - v0) * (t[i] - t[i - 1]);
    if (started) {
      /* the cycle [t_cross, tc) is complete: its maximum is an interior sample, refine it */
      double tp, xp;
      refine_peak(t, x + best, ncomp, cyc_max_i, &tp, &xp);
      int slot = (int)(K % (MAX_PERIOD_CAP + 1));
      ring_t[slot] = t_cross;
      ring_x[slot] = xp;
      for (int p = 1; p <= max_period && p <= K; p++) {
        int prev = (int)((K - p) % (MAX_PERIOD_CAP + 1));
        double dt = t_cross - ring_t[prev], dx = fabs(xp - ring_x[prev]);
        lag_stats *L = &lag[p];
        L->pairs++;
        L->sum_dt += dt;
        if (dt < L->min_dt) L->min_dt = dt;
        if (dt > L->max_dt) L->max_dt = dt;
        if (dx > L->max_dx) L->max_dx = dx;
      }
      K++;
    }
    started = 1;
    armed = 0;
    t_cross = tc;
    cyc_max = v;
    cyc_max_i = i;
  }
  return K;
}

/* The shortest period p (in cycles) whose lag statistics match within periodic_tol: fills
 * res->period_peaks, res->period and returns 1; res->mismatch gets the smallest mismatch tried. */
static int find_period(const afsim_regime_opts *o, const lag_stats *lag, long K, double best_range,
                       afsim_regime_result *res) {
  for (int p = 1; p <= o->max_period; p++) {
    if (K < (long)(o->min_cycles + 1) * p) break; /* compare at least min_cycles periods with earlier ones */
    const lag_stats *L = &lag[p];
    double T = L->sum_dt / (double)L->pairs;
    double mis_t = fmax(T - L->min_dt, L->max_dt - T) / T;
    double mis_x = best_range > 0 ? L->max_dx / best_range : 0;
    double mis = fmax(mis_t, mis_x);
    if (isnan(res->mismatch) || mis < res->mismatch) res->mismatch = mis;
    if (mis <= o->periodic_tol) {
      res->period_peaks = p;
      res->period = T;
      return 1;
    }
  }
  return 0;
}

afsim_status afsim_regime_classify(size_t nt, const double *t, size_t ncomp, const double *x,
                                   const afsim_regime_opts *opts, afsim_regime_result *res, afsim_error *err) {
  afsim_regime_opts o;
  if (opts) o = *opts;
  else afsim_regime_default_opts(&o);
  *res = (afsim_regime_result){.period = NAN, .mismatch = NAN};
  afsim_status st = check_regime_input(nt, t, ncomp, x, &o, err);
  if (st != AFSIM_OK) return st;

  /* ranges: whole window and its three thirds */
  double third_range[3] = {0, 0, 0}, scale = o.scale > 0 ? o.scale : 0;
  int best = 0;
  double best_range = -1;
  window_ranges(nt, ncomp, x, third_range, &scale, &best, &best_range);
  res->range = best_range;
  res->last_range = third_range[2];
  res->component = best;

  /* 1. at rest */
  if (third_range[2] <= o.steady_tol * scale) {
    res->regime = AFSIM_REGIME_STEADY;
    return AFSIM_OK;
  }

  /* 2. periodic: the Poincare section of the component with the largest range repeats */
  lag_stats lag[MAX_PERIOD_CAP + 1];
  long K = section_lags(nt, t, ncomp, x, best, best_range, o.max_period, lag);
  res->peaks = K;
  if (find_period(&o, lag, K, best_range, res)) {
    res->regime = AFSIM_REGIME_PERIODIC;
    return AFSIM_OK;
  }

  /* 3. a damped approach to a fixed point: the range shrinks third by third */
  if (third_range[0] >= o.decay_factor * third_range[1] && third_range[1] >= o.decay_factor * third_range[2]) {
    res->regime = AFSIM_REGIME_STEADY;
    return AFSIM_OK;
  }
  /* 4. too few oscillations, or still growing: the window cannot tell */
  int growing = third_range[2] >= o.decay_factor * third_range[1] && third_range[1] >= o.decay_factor * third_range[0];
  if (K < (long)o.min_cycles + 1 || growing) {
    res->regime = AFSIM_REGIME_UNRESOLVED;
    return AFSIM_OK;
  }
  res->regime = AFSIM_REGIME_APERIODIC;
  return AFSIM_OK;
}
