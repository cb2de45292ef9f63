/* Bifurcation diagrams (Fig. 1a inset): local extrema A_m at a site after a transient,
 * one simulation per parameter value, and the Hopf onset from amplitude^2 ~ (p - p_c). */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/analysis.h"
#include "afsim/io.h"
#include "afsim/lsa.h"
#include "afsim/run.h"

size_t afsim_local_extrema(const double *s, size_t n, double *value, double *where, int *kind) {
  size_t m = 0;
  for (size_t i = 1; i + 1 < n; i++) {
    int sign = 0;
    if (s[i] > s[i - 1] && s[i] >= s[i + 1]) sign = 1;
    else if (s[i] < s[i - 1] && s[i] <= s[i + 1]) sign = -1;
    if (!sign) continue;
    double v = s[i], at = (double)i;
    if (s[i] == s[i + 1]) {
      /* a flat top counts once, at its middle, with its own value; skip it if the series
       * stays level and then turns back the way it came (a shelf, not an extremum) */
      size_t j = i + 1;
      while (j + 1 < n && s[j + 1] == s[i]) j++;
      if (j + 1 >= n || (sign > 0 ? s[j + 1] > s[i] : s[j + 1] < s[i])) continue;
      at = 0.5 * (double)(i + j);
    } else {
      double den = s[i - 1] - 2 * s[i] + s[i + 1];
      double shift = den != 0 ? 0.5 * (s[i - 1] - s[i + 1]) / den : 0;
      if (fabs(shift) <= 1) {
        v = s[i] - 0.25 * (s[i - 1] - s[i + 1]) * shift;
        at += shift;
      }
    }
    value[m] = v;
    if (where) where[m] = at;
    if (kind) kind[m] = sign;
    m++;
  }
  return m;
}

afsim_status afsim_hopf_onset_fit(const double *p, const double *amplitude, const unsigned char *usable, size_t n,
                                  double amp_floor, size_t npoints, double *onset, double *slope, size_t *used,
                                  afsim_error *err) {
  /* least squares y = c0 + c1 p with y = amplitude^2; p_c = -c0 / c1 */
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  size_t m = 0;
  for (size_t i = 0; i < n && m < npoints; i++) {
    if (!(amplitude[i] > amp_floor) || (usable && !usable[i])) continue;
    double y = amplitude[i] * amplitude[i];
    sx += p[i];
    sy += y;
    sxx += p[i] * p[i];
    sxy += p[i] * y;
    m++;
  }
  *onset = NAN;
  *slope = NAN;
  if (used) *used = m;
  if (m < 2) return afsim_error_set(err, AFSIM_ERR_INPUT, "Hopf fit: %zu oscillating values, at least 2 needed", m);
  double den = (double)m * sxx - sx * sx;
  if (!(fabs(den) > 0)) return afsim_error_set(err, AFSIM_ERR_INPUT, "Hopf fit: the values are all equal");
  double c1 = ((double)m * sxy - sx * sy) / den, c0 = (sy - c1 * sx) / (double)m;
  if (!(c1 != 0)) return afsim_error_set(err, AFSIM_ERR_INPUT, "Hopf fit: the amplitude does not change");
  *slope = c1;
  *onset = -c0 / c1;
  return AFSIM_OK;
}

void afsim_bifurcation_defaults(afsim_bifurcation_opts *o) {
  memset(o, 0, sizeof *o);
  o->site = NAN;
  o->transient = NAN;
  o->amp_floor = 1e-4;
  o->fit_points = 4;
}

void afsim_bifurcation_free(afsim_bifurcation_result *res) {
  if (!res) return;
  for (size_t i = 0; i < res->npoints && res->points; i++) {
    free(res->points[i].extrema);
    free(res->points[i].extrema_t);
    free(res->points[i].envelope);
    free(res->points[i].envelope_t);
  }
  free(res->points);
  memset(res, 0, sizeof *res);
}

/* The A series at one site, and the oscillation's envelope r (RMS over x of the change of A
 * from the previous sample), collected from the run's samples. */
typedef struct site_series {
  size_t site, n, cap, np;
  double *t, *A, *r;
  double *prev; /* the previous sample of A (np values) */
} site_series;

static afsim_status collect(void *ctx, double t, const double *A, const double *Iv, size_t npoints, afsim_error *err) {
  (void)Iv;
  site_series *s = ctx;
  if (s->site >= npoints || npoints > s->np)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "site %zu outside the grid", s->site);
  if (s->n < s->cap) {
    double sum = 0;
    if (s->n > 0)
      for (size_t j = 0; j < npoints; j++) sum += (A[j] - s->prev[j]) * (A[j] - s->prev[j]);
    memcpy(s->prev, A, npoints * sizeof(double));
    s->t[s->n] = t;
    s->A[s->n] = A[s->site];
    s->r[s->n] = s->n > 0 ? sqrt(sum / (double)npoints) : NAN;
    s->n++;
  }
  return AFSIM_OK;
}

/* (mean of the maxima - mean of the minima) / 2 over extrema [a, b); 0 without both kinds. */
static double amplitude_of(const double *v, const int *kind, size_t a, size_t b) {
  double smax = 0, smin = 0;
  size_t nmax = 0, nmin = 0;
  for (size_t i = a; i < b; i++) {
    if (kind[i] > 0) {
      smax += v[i];
      nmax++;
    } else {
      smin += v[i];
      nmin++;
    }
  }
  return nmax && nmin ? 0.5 * (smax / (double)nmax - smin / (double)nmin) : 0.0;
}

/* One value: simulate, keep the extrema after the transient, measure amplitude and decay. */
static afsim_status one_point(const afsim_config *base, const afsim_bifurcation_opts *o, size_t site, double transient,
                              size_t cap, double value, afsim_bifurcation_point *pt, site_series *buf, int *kind,
                              double *where, afsim_error *err) {
  afsim_config cfg = *base;
  char text[64];
  snprintf(text, sizeof text, "%.17g", value);
  afsim_status rc = afsim_config_set_value(&cfg, o->key, text, err);
  if (rc == AFSIM_OK) rc = afsim_config_finalize(&cfg, err);
  if (rc != AFSIM_OK) return rc;
  cfg.fftw.threads = 1;
  buf->site = site;
  buf->n = 0;
  buf->cap = cap;
  afsim_run_opts ro = {.no_file = 1, .png = "", .stop = o->stop, .on_sample = collect, .sample_ctx = buf};
  afsim_run_result res;
  afsim_error run_err;
  rc = afsim_simulate(&cfg, &ro, &res, &run_err);
  pt->value = value;
  if (rc == AFSIM_ERR_RUN) {
    pt->failed = 1;
    snprintf(pt->status, sizeof pt->status, "failed: %.240s", run_err.msg);
  } else if (rc != AFSIM_OK) {
    *err = run_err;
    return rc;
  } else {
    snprintf(pt->status, sizeof pt->status, "complete");
  }
  /* extrema of the samples after the transient (a failed run keeps what it reached) */
  size_t first = 0;
  while (first < buf->n && buf->t[first] < transient) first++;
  size_t n = buf->n - first;
  double *val = malloc((n ? n : 1) * sizeof(double)), *tt = malloc((n ? n : 1) * sizeof(double));
  if (!val || !tt) {
    free(val);
    free(tt);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "bifurcation: out of memory");
  }
  size_t m = afsim_local_extrema(buf->A + first, n, val, where, kind);
  double dt = n > 1 ? buf->t[first + 1] - buf->t[first] : 0;
  for (size_t i = 0; i < m; i++) tt[i] = buf->t[first] + where[i] * dt;
  pt->extrema = val;
  pt->extrema_t = tt;
  pt->nextrema = m;
  pt->envelope = malloc((buf->n ? buf->n : 1) * sizeof(double));
  pt->envelope_t = malloc((buf->n ? buf->n : 1) * sizeof(double));
  if (!pt->envelope || !pt->envelope_t) return afsim_error_set(err, AFSIM_ERR_NOMEM, "bifurcation: out of memory");
  memcpy(pt->envelope, buf->r, buf->n * sizeof(double));
  memcpy(pt->envelope_t, buf->t, buf->n * sizeof(double));
  pt->nenvelope = buf->n;
  pt->amplitude = amplitude_of(val, kind, m / 2, m);
  if (m >= 8) {
    double a0 = amplitude_of(val, kind, 0, m / 4), a1 = amplitude_of(val, kind, m - m / 4, m);
    pt->decay = a0 > 0 ? a1 / a0 : NAN;
  } else {
    pt->decay = NAN;
  }
  return AFSIM_OK;
}

/* Least squares y = a + b x over n points: b, a, their standard errors and covariance from the
 * residuals (0 with n = 2). Returns 0 if n < 2 or the x are all equal. */
static int line_fit(const double *x, const double *y, size_t n, double *a, double *b, double *var_a, double *var_b,
                    double *cov_ab) {
  if (n < 2) return 0;
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; i++) {
    mx += x[i];
    my += y[i];
  }
  mx /= (double)n;
  my /= (double)n;
  double sxx = 0, sxy = 0;
  for (size_t i = 0; i < n; i++) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0)) return 0;
  *b = sxy / sxx;
  *a = my - *b * mx;
  double ssr = 0;
  for (size_t i = 0; i < n; i++) {
    double e = y[i] - *a - *b * x[i];
    ssr += e * e;
  }
  double s2 = n > 2 ? ssr / (double)(n - 2) : 0;
  *var_b = s2 / sxx;
  *var_a = s2 * (1.0 / (double)n + mx * mx / sxx);
  *cov_ab = -mx * s2 / sxx;
  return 1;
}

/* The envelope's exponential rate sigma: least squares of ln r + gamma ln t = c + sigma t over the
 * samples t0 <= t < t1 (t1: the first sample after t0 with r > theta, else the end). gamma = 1/4
 * for a band of modes in a long box: sum_n |c_n|^2 exp(2 Re lambda_n t) over modes spaced more
 * closely than the band's width ~ (t |d2 Re lambda / dk2|)^(-1/2) is ~ exp(2 sigma t) t^(-1/2); gamma = 0
 * for one mode alone. second_half: over the later half of the window only. At least 8 samples,
 * else NAN. */
static void envelope_rate(const afsim_bifurcation_point *pt, double t0, double theta, double gamma, int second_half,
                          double *rate, double *se, double *w0, double *w1) {
  *rate = *se = NAN;
  size_t n = pt->nenvelope, first = 0, end = n;
  while (first < n && pt->envelope_t[first] < t0) first++;
  for (size_t k = first; k < n; k++)
    if (pt->envelope[k] > theta) {
      end = k;
      break;
    }
  if (end <= first) return;
  if (second_half) {
    double mid = 0.5 * (pt->envelope_t[first] + pt->envelope_t[end - 1]);
    while (first < end && pt->envelope_t[first] < mid) first++;
  }
  double *x = malloc((end - first + 1) * sizeof(double)), *y = malloc((end - first + 1) * sizeof(double));
  size_t m = 0;
  if (x && y)
    for (size_t k = first; k < end; k++)
      if (pt->envelope[k] > 0 && isfinite(pt->envelope[k])) {
        x[m] = pt->envelope_t[k];
        y[m] = log(pt->envelope[k]) + gamma * log(pt->envelope_t[k]);
        m++;
      }
  double a, b, va, vb, cab;
  if (m >= 8 && line_fit(x, y, m, &a, &b, &va, &vb, &cab)) {
    *rate = b;
    *se = sqrt(vb);
    *w0 = x[0];
    *w1 = x[m - 1];
  }
  free(x);
  free(y);
}

/* Where the growth rates g (finite ones) of the npoints values nearest the sign change cross
 * zero, with the slope and the standard error from the fit's residuals (NAN with 2 points). */
static double onset_from_rates(const double *p, const double *g, size_t n, size_t npoints, double *slope, double *se,
                               size_t *used) {
  *slope = *se = NAN;
  *used = 0;
  size_t idx[256], m = 0;
  for (size_t i = 0; i < n && m < 256; i++)
    if (isfinite(g[i])) idx[m++] = i;
  if (m < 2) return NAN;
  /* the crossing, first guess: between the last negative and the next value, else an end */
  double px = g[idx[0]] >= 0 ? p[idx[0]] : p[idx[m - 1]];
  for (size_t j = 0; j + 1 < m; j++)
    if (g[idx[j]] < 0 && g[idx[j + 1]] >= 0) {
      double a = p[idx[j]], b = p[idx[j + 1]], ga = g[idx[j]], gb = g[idx[j + 1]];
      px = a + (b - a) * (-ga) / (gb - ga);
      break;
    }
  /* the npoints values nearest px (p ascending: a window of consecutive finite ones) */
  size_t k = npoints < m ? npoints : m, lo = 0;
  for (size_t j = 0; j + k <= m; j++) {
    double dj = fmax(fabs(p[idx[j]] - px), fabs(p[idx[j + k - 1]] - px));
    double dl = fmax(fabs(p[idx[lo]] - px), fabs(p[idx[lo + k - 1]] - px));
    if (dj < dl) lo = j;
  }
  double x[256], y[256];
  for (size_t j = 0; j < k; j++) {
    x[j] = p[idx[lo + j]];
    y[j] = g[idx[lo + j]];
  }
  double a, b, va, vb, cab;
  if (!line_fit(x, y, k, &a, &b, &va, &vb, &cab) || !(b != 0)) return NAN;
  double pc = -a / b;
  *slope = b;
  *used = k;
  /* delta method: pc = -a / b */
  double var = (va + pc * pc * vb + 2 * pc * cab) / (b * b);
  *se = k > 2 && var >= 0 ? sqrt(var) : NAN;
  return pc;
}

/* The amplitude^2 = a (p - p_c) fit through npoints usable values starting at the first-th
 * of them, with the delta-method standard error of p_c (NAN with fewer than 3 points). */
static double amplitude_onset(const double *p, const double *amp, const unsigned char *usable, size_t n, double floor,
                              size_t first, size_t npoints, double *se) {
  double x[256], y[256];
  size_t m = 0, seen = 0;
  *se = NAN;
  for (size_t i = 0; i < n && m < npoints && m < 256; i++) {
    if (!(amp[i] > floor) || !usable[i]) continue;
    if (seen++ < first) continue;
    x[m] = p[i];
    y[m] = amp[i] * amp[i];
    m++;
  }
  double a, b, va, vb, cab;
  if (m < 3 || !line_fit(x, y, m, &a, &b, &va, &vb, &cab) || !(b != 0)) return NAN;
  double pc = -a / b, var = (va + pc * pc * vb + 2 * pc * cab) / (b * b);
  *se = var >= 0 ? sqrt(var) : NAN;
  return pc;
}

/* The linear-stability threshold and the mode just above it (afsim/lsa.h): for Pe the
 * exact onset over all modes (Tr and Det are linear in Pe); for another parameter the
 * first stable/unstable crossing in [lo - span, hi + span], span = hi - lo. */
static void linear_threshold(const afsim_config *base, const char *key, double lo, double hi,
                             afsim_bifurcation_result *res) {
  res->linear_threshold = res->linear_k = res->linear_frequency = NAN;
  res->linear_class[0] = 0;
  afsim_lsa_problem pb;
  afsim_lsa_param param;
  afsim_error e;
  afsim_lsa_problem_from_config(&pb, base);
  if (afsim_lsa_param_lookup(key, &param, NULL, &e) != AFSIM_OK || !(lo < hi)) return;
  double threshold = NAN;
  int unstable_above = 1;
  if (param == AFSIM_LSA_PE) {
    threshold = afsim_lsa_pe_onset(&pb, NULL, NULL, NULL);
    if (!isfinite(threshold)) return;
  } else {
    double span = hi - lo;
    afsim_lsa_search s = {.param = param, .from = lo - span, .to = hi + span, .scan = 600, .tol = 1e-10};
    afsim_lsa_boundary b;
    if (afsim_lsa_find_boundary(&pb, &s, &b, &e) != AFSIM_OK || !isfinite(b.stable_to_unstable)) return;
    threshold = b.stable_to_unstable;
    unstable_above = b.unstable_above;
  }
  res->linear_threshold = threshold;
  afsim_lsa_problem above = pb;
  double eps = 1e-7 * fmax(1.0, fabs(threshold));
  afsim_lsa_set(&above, param, threshold + (unstable_above ? eps : -eps));
  afsim_lsa_point pt;
  afsim_lsa_classify(&above, &pt);
  res->linear_k = pt.k;
  res->linear_frequency = pt.frequency / (2 * M_PI);
  snprintf(res->linear_class, sizeof res->linear_class, "%s", afsim_lsa_class_name(pt.cls));
}

/* The run's inputs (1D, a known key, increasing values, the transient inside the run); fills the
 * site (nearest output grid point) and the transient. */
static afsim_status check_bifurcation_input(const afsim_config *base, const afsim_bifurcation_opts *o,
                                            afsim_bifurcation_result *res, afsim_error *err) {
  if (base->domain.dim != 1) return afsim_error_set(err, AFSIM_ERR_INPUT, "bifurcation: 1D runs only (domain.dim = 1)");
  if (!o->key || afsim_config_find_key(o->key, err) < 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "bifurcation: unknown parameter '%s'", o->key ? o->key : "");
  if (o->nvalues < 1) return afsim_error_set(err, AFSIM_ERR_INPUT, "bifurcation: no values");
  for (size_t i = 1; i < o->nvalues; i++)
    if (!(o->values[i] > o->values[i - 1]))
      return afsim_error_set(err, AFSIM_ERR_INPUT, "bifurcation: values must increase");
  const double L = base->domain.L, T = base->time.T;
  double x = isnan(o->site) ? 0.5 * L : o->site;
  const int n_out = afsim_config_output_n(base, 0); /* samples are on the output grid */
  afsim_status rc = afsim_nearest_site((size_t)n_out, L, x, &res->site, err);
  if (rc != AFSIM_OK) return rc;
  res->site_x = (double)res->site * L / n_out;
  res->transient = isnan(o->transient) ? 0.5 * T : o->transient;
  if (!(res->transient >= 0 && res->transient < T))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "bifurcation: transient %g must be in [0, time.T = %g)",
                           res->transient, T);
  return AFSIM_OK;
}

/* One simulation per value into res->points, in parallel; the first failure's status and message. */
static afsim_status run_points(const afsim_config *base, const afsim_bifurcation_opts *o,
                               afsim_bifurcation_result *res, afsim_error *err) {
  const size_t n = res->npoints;
  size_t cap = (size_t)ceil(base->time.T / base->output.every) + 3;
  int threads = o->threads > 0 ? o->threads : omp_get_max_threads();
  if ((size_t)threads > n) threads = (int)n;
  afsim_status first_rc = AFSIM_OK;
  afsim_error first_err;
  afsim_error_clear(&first_err);
  size_t done = 0;
#pragma omp parallel num_threads(threads)
  {
    /* per-thread buffers, allocated once for all of this thread's runs */
    site_series buf = {.t = malloc(cap * sizeof(double)), .A = malloc(cap * sizeof(double)),
                       .r = malloc(cap * sizeof(double)), .prev = malloc((size_t)base->domain.N * sizeof(double)),
                       .np = (size_t)base->domain.N};
    int *kind = malloc(cap * sizeof(int));
    double *where = malloc(cap * sizeof(double));
    int ok = buf.t && buf.A && buf.r && buf.prev && kind && where;
#pragma omp for schedule(dynamic, 1)
    for (size_t i = 0; i < n; i++) {
      afsim_error e;
      afsim_status prc;
      int skip;
#pragma omp atomic read
      skip = first_rc;
      if (skip) continue;
      if (!ok) prc = afsim_error_set(&e, AFSIM_ERR_NOMEM, "bifurcation: out of memory");
      else prc = one_point(base, o, res->site, res->transient, cap, o->values[i], &res->points[i], &buf, kind, where, &e);
#pragma omp critical(afsim_bifurcation)
      {
        if (prc != AFSIM_OK && first_rc == AFSIM_OK) {
          first_rc = prc;
          first_err = e;
        }
        done++;
        if (o->progress) o->progress(o->ctx, done, n);
      }
    }
    free(buf.t);
    free(buf.A);
    free(buf.r);
    free(buf.prev);
    free(kind);
    free(where);
  }
  if (first_rc != AFSIM_OK && err) *err = first_err;
  return first_rc;
}

/* Per-value work arrays of the onset estimates. */
typedef struct onset_work {
  double *p, *amp;        /* the parameter values and the saturated amplitudes */
  unsigned char *usable;  /* saturated points, those the amplitude fit may use */
  double *g, *g2, *g0;    /* envelope rates: the estimate, later half windows, no band correction */
} onset_work;

/* Frees the work arrays (any of them may be NULL). */
static void onset_work_free(onset_work *w) {
  free(w->g);
  free(w->g2);
  free(w->g0);
  free(w->p);
  free(w->amp);
  free(w->usable);
}

/* Marks the saturated points (a steady oscillation above amp_floor) and fills p, amp, usable. */
static void mark_saturated(const afsim_bifurcation_opts *o, afsim_bifurcation_result *res, onset_work *w) {
  for (size_t i = 0; i < res->npoints; i++) {
    afsim_bifurcation_point *pt = &res->points[i];
    w->p[i] = pt->value;
    w->amp[i] = pt->amplitude;
    pt->saturated = !pt->failed && pt->decay >= 0.9 && pt->decay <= 1.1 && pt->amplitude > o->amp_floor;
    w->usable[i] = (unsigned char)pt->saturated;
  }
}

/* Each point's envelope growth rate (and its two variants in g2, g0) and its regime label. */
static void envelope_growth_rates(afsim_bifurcation_result *res, double T, onset_work *w) {
  const size_t n = res->npoints;
  /* the envelope rates over the linear regime: r below 1/10 of the largest envelope of all the
   * runs after t0 (the saturated level far above the onset) */
  double t0 = fmin(20.0, 0.1 * T), rmax = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t k = 0; k < res->points[i].nenvelope; k++)
      if (res->points[i].envelope_t[k] >= t0 && res->points[i].envelope[k] > rmax) rmax = res->points[i].envelope[k];
  for (size_t i = 0; i < n; i++) {
    afsim_bifurcation_point *pt = &res->points[i];
    double se2, w0, w1;
    pt->growth_t0 = pt->growth_t1 = NAN;
    envelope_rate(pt, t0, 0.1 * rmax, 0.25, 0, &pt->growth, &pt->growth_se, &pt->growth_t0, &pt->growth_t1);
    envelope_rate(pt, t0, 0.1 * rmax, 0.25, 1, &w->g2[i], &se2, &w0, &w1);
    envelope_rate(pt, t0, 0.1 * rmax, 0.0, 0, &w->g0[i], &se2, &w0, &w1);
    w->g[i] = pt->failed ? NAN : pt->growth;
    if (pt->failed) w->g2[i] = w->g0[i] = NAN;
    const char *regime = pt->failed ? "failed"
                         : pt->saturated ? "saturated"
                         : (isfinite(pt->growth) ? pt->growth > 0 : pt->decay > 1) ? "growing"
                                                                                    : "decaying";
    snprintf(pt->regime, sizeof pt->regime, "%s", regime);
  }
}

/* The onset where the growth rates cross zero (res->onset_growth, its slope and points used);
 * returns its uncertainty. */
static double growth_onset(afsim_bifurcation_result *res, const onset_work *w, size_t npts) {
  const size_t n = res->npoints;
  double slope2, se2;
  size_t used2;
  res->onset_growth = onset_from_rates(w->p, w->g, n, npts, &res->onset_growth_slope, &se2, &res->onset_used);
  double se_fit = se2;
  double onset_half = onset_from_rates(w->p, w->g2, n, npts, &slope2, &se2, &used2);
  double onset_one_mode = onset_from_rates(w->p, w->g0, n, npts, &slope2, &se2, &used2);
  /* the envelope estimate; uncertainty: the fit's standard error, the change when every window
   * is halved (its later half: transients not yet gone) and the change without the band's
   * t^(-1/4) (a box between one mode and a continuum) */
  double u_growth = NAN;
  if (isfinite(res->onset_growth)) {
    double terms[3] = {se_fit, res->onset_growth - onset_half, res->onset_growth - onset_one_mode}, sum = 0;
    int known = 0;
    for (int q = 0; q < 3; q++)
      if (isfinite(terms[q])) {
        sum += terms[q] * terms[q];
        known++;
      }
    u_growth = known ? sqrt(sum) : NAN;
  }
  return u_growth;
}

/* res->onset from the growth-rate estimate and the saturated amplitudes' pc_amp (uncertainties
 * u_growth, u_amp), or from whichever of them exists; amp_used: the points of the Hopf fit. */
static void combine_onsets(afsim_bifurcation_result *res, double u_growth, double pc_amp, double u_amp,
                           size_t amp_used) {
  /* combined: inverse-variance mean of the two, its uncertainty scaled up by sqrt(chi^2) when
   * they disagree by more than their uncertainties (the Birge ratio) */
  int have_g = isfinite(res->onset_growth) && isfinite(u_growth) && u_growth > 0;
  int have_a = isfinite(pc_amp) && isfinite(u_amp) && u_amp > 0;
  if (have_g && have_a) {
    double w1 = 1 / (u_growth * u_growth), w2 = 1 / (u_amp * u_amp);
    res->onset = (w1 * res->onset_growth + w2 * pc_amp) / (w1 + w2);
    double chi2 = w1 * pow(res->onset_growth - res->onset, 2) + w2 * pow(pc_amp - res->onset, 2);
    res->onset_uncertainty = sqrt(1 / (w1 + w2)) * fmax(1.0, sqrt(chi2));
    res->onset_method = "growth-rate+amplitude";
  } else if (isfinite(res->onset_growth)) {
    res->onset = res->onset_growth;
    res->onset_uncertainty = u_growth;
    res->onset_method = "growth-rate";
  } else {
    res->onset = res->onset_amplitude;
    res->onset_method = "amplitude";
    res->onset_used = amp_used;
    res->onset_uncertainty = u_amp;
  }
}

/* The Hopf onset of the simulated points: from the saturated amplitudes, from the envelope
 * growth rates, and the two combined (T: the runs' length). */
static afsim_status estimate_onset(const afsim_bifurcation_opts *o, double T, afsim_bifurcation_result *res,
                                   afsim_error *err) {
  const size_t n = res->npoints;
  onset_work w = {.p = calloc(n, sizeof(double)), .amp = calloc(n, sizeof(double)), .usable = calloc(n, 1),
                  .g = malloc(n * sizeof(double)), .g2 = malloc(n * sizeof(double)), .g0 = malloc(n * sizeof(double))};
  if (!w.p || !w.amp || !w.usable || !w.g || !w.g2 || !w.g0) {
    onset_work_free(&w);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "bifurcation: out of memory");
  }
  mark_saturated(o, res, &w);
  size_t npts = o->fit_points ? o->fit_points : 4;
  afsim_error fit_err;
  afsim_hopf_onset_fit(w.p, w.amp, w.usable, n, o->amp_floor, npts, &res->onset_amplitude, &res->onset_slope,
                       &res->onset_used, &fit_err);
  size_t amp_used = res->onset_used;
  envelope_growth_rates(res, T, &w);
  double u_growth = growth_onset(res, &w, npts);
  /* the saturated amplitudes' estimate; uncertainty: its standard error and the change when the
   * fit moves one saturated value up (curvature: amplitude^2 is linear only near the onset) */
  double se_amp, se_amp2, u_amp = NAN;
  double pc_amp = amplitude_onset(w.p, w.amp, w.usable, n, o->amp_floor, 0, npts, &se_amp);
  double pc_amp2 = amplitude_onset(w.p, w.amp, w.usable, n, o->amp_floor, 1, npts, &se_amp2);
  if (isfinite(pc_amp) && isfinite(se_amp) && isfinite(pc_amp2)) u_amp = hypot(se_amp, pc_amp - pc_amp2);
  combine_onsets(res, u_growth, pc_amp, u_amp, amp_used);
  onset_work_free(&w);
  return AFSIM_OK;
}

afsim_status afsim_bifurcation_run(const afsim_config *base, const afsim_bifurcation_opts *o,
                                   afsim_bifurcation_result *res, afsim_error *err) {
  memset(res, 0, sizeof *res);
  res->onset = res->onset_slope = res->onset_growth = res->onset_growth_slope = res->onset_amplitude = NAN;
  res->onset_uncertainty = NAN;
  res->onset_method = "none";
  afsim_status rc = check_bifurcation_input(base, o, res, err);
  if (rc != AFSIM_OK) return rc;
  size_t n = o->nvalues;
  res->points = calloc(n, sizeof *res->points);
  if (!res->points) return afsim_error_set(err, AFSIM_ERR_NOMEM, "bifurcation: out of memory");
  res->npoints = n;
  if ((rc = run_points(base, o, res, err)) != AFSIM_OK || (rc = estimate_onset(o, base->time.T, res, err)) != AFSIM_OK) {
    afsim_bifurcation_free(res);
    return rc;
  }
  linear_threshold(base, o->key, o->values[0], o->values[n - 1], res);
  res->onset_disagrees = isfinite(res->onset) && isfinite(res->linear_threshold) &&
                         !(fabs(res->onset - res->linear_threshold) <= res->onset_uncertainty);
  return AFSIM_OK;
}

afsim_status afsim_bifurcation_write(const afsim_bifurcation_result *res, const afsim_config *base, const char *key,
                                     const char *path, afsim_error *err) {
  size_t n = res->npoints, total = 0;
  for (size_t i = 0; i < n; i++) total += res->points[i].nextrema;
  double *v = malloc((n ? n : 1) * sizeof(double)), *ext = malloc((3 * total + 1) * sizeof(double));
  signed char *failed = malloc(n ? n : 1);
  const char **status = malloc((n ? n : 1) * sizeof(char *));
  if (!v || !ext || !failed || !status) {
    free(v);
    free(ext);
    free(failed);
    free(status);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  afsim_h5out *h = NULL;
  char *ini = afsim_config_to_ini(base);
  afsim_status rc = afsim_h5out_create(&h, path, base, ini, err);
  free(ini);
  if (rc != AFSIM_OK) goto out;
  size_t dims[2] = {n, 3};
#define PUT1(name, expr)                                                                                               \
  do {                                                                                                                 \
    for (size_t i = 0; i < n; i++) v[i] = (expr);                                                                      \
    if (rc == AFSIM_OK) rc = afsim_h5out_doubles(h, name, 1, dims, v, err);                                            \
  } while (0)
  PUT1("value", res->points[i].value);
  PUT1("amplitude", res->points[i].amplitude);
  PUT1("decay", res->points[i].decay);
  PUT1("extrema_count", (double)res->points[i].nextrema);
  PUT1("growth_rate", res->points[i].growth);
  PUT1("growth_rate_se", res->points[i].growth_se);
  PUT1("saturated", (double)res->points[i].saturated);
#undef PUT1
  size_t m = 0;
  for (size_t i = 0; i < n; i++) {
    failed[i] = (signed char)res->points[i].failed;
    status[i] = res->points[i].status;
    for (size_t e = 0; e < res->points[i].nextrema; e++, m++) {
      ext[3 * m] = res->points[i].value;
      ext[3 * m + 1] = res->points[i].extrema_t[e];
      ext[3 * m + 2] = res->points[i].extrema[e];
    }
  }
  if (rc == AFSIM_OK) rc = afsim_h5out_int8(h, "failed", 1, dims, failed, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_strings(h, "status", n, status, err);
  for (size_t i = 0; i < n; i++) status[i] = res->points[i].regime;
  if (rc == AFSIM_OK) rc = afsim_h5out_strings(h, "regime", n, status, err);
  dims[0] = total;
  if (rc == AFSIM_OK && total) rc = afsim_h5out_doubles(h, "extrema", 2, dims, ext, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_string(h, "key", key, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "site_x", res->site_x, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "site_index", (double)res->site, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "transient", res->transient, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "onset_estimate", res->onset, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "onset_slope", res->onset_slope, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "onset_points", (double)res->onset_used, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "onset_uncertainty", res->onset_uncertainty, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_string(h, "onset_method", res->onset_method, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "onset_growth_rate", res->onset_growth, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "onset_growth_slope", res->onset_growth_slope, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "onset_amplitude_fit", res->onset_amplitude, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "linear_threshold", res->linear_threshold, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "linear_k", res->linear_k, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_double(h, "linear_frequency", res->linear_frequency, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_attr_string(h, "linear_class", res->linear_class, err);
  if (rc == AFSIM_OK) rc = afsim_h5out_close(h, err);
  else afsim_h5out_discard(h);
out:
  free(v);
  free(ext);
  free(failed);
  free(status);
  return rc;
}
