/* Automatic classification of a run into the paper's pattern classes, by a documented
 * decision list over measured features (docs/analysis.md). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/analysis.h"
#include "afsim/spectral.h"

static const char *const class_names[AFSIM_NCLASSES] = {"homogeneous", "stationary", "pulsatory",
                                                        "chimera", "merging-emerging", "chaotic"};

const char *afsim_class_name(afsim_pattern_class c) {
  return (unsigned)c < AFSIM_NCLASSES ? class_names[c] : "unknown";
}

int afsim_class_lookup(const char *name) {
  for (int c = 0; c < AFSIM_NCLASSES; c++)
    if (strcmp(name, class_names[c]) == 0) return c;
  return -1;
}

void afsim_classify_defaults(afsim_classify_opts *o) {
  o->homogeneous_tol = 1e-3;
  o->stationary_tol = 1e-3;
  o->periodic_min = 0.7;
  o->lyapunov_regular = 0.01;
  o->delta = 0.05;
  o->subwindows = 4;
  o->chimera_S_min = 0.1;
  o->chimera_S_max = 0.9;
  o->domain_min = 0.1;
  o->persist_min = 0.5;
  o->quiet_tol = 0.05;
  o->quiet_domain_min = 0.02;
  o->quiet_fraction_max = 0.9;
  afsim_peak_defaults(&o->peaks);
  o->events_min = 2;
  o->event_rate_max = 0.25;
}

void afsim_autocorrelation(const double *kymo, size_t nt, size_t np, size_t max_lag, double *c) {
  if (max_lag >= nt) max_lag = nt - 1;
  /* r(l) = sum_j sum_i a(i, j) a(i + l, j) by FFT: each site's fluctuation, zero-padded to
   * M = 2 nt, has |F|^2 summed over sites; the inverse transform is the linear autocorrelation. */
  size_t M = 2 * nt, nf = M / 2 + 1;
  afsim_spectral_opts so = {.dim = 1, .nx = (int)M, .lx = 1.0, .threads = 1, .max_batch = 1};
  so.planner = afsim_spectral_planner_flags("estimate");
  afsim_spectral *sp = NULL;
  afsim_error err;
  double *mu = malloc(np * sizeof(double)), *e = malloc(nt * sizeof(double));
  double *buf = afsim_spectral_alloc(M * sizeof(double));
  double complex *spec = afsim_spectral_alloc(nf * sizeof(double complex));
  double complex *acc = afsim_spectral_alloc(nf * sizeof(double complex));
  if (!mu || !e || !buf || !spec || !acc || afsim_spectral_create(&sp, &so, &err) != AFSIM_OK) {
    for (size_t l = 0; l <= max_lag; l++) c[l] = NAN;
    goto out;
  }
  afsim_local_mean(kymo, nt, np, mu);
  for (size_t i = 0; i < nt; i++) {
    e[i] = 0;
    for (size_t j = 0; j < np; j++) {
      double a = kymo[i * np + j] - mu[j];
      e[i] += a * a;
    }
  }
  for (size_t f = 0; f < nf; f++) acc[f] = 0;
  for (size_t j = 0; j < np; j++) {
    for (size_t i = 0; i < nt; i++) buf[i] = kymo[i * np + j] - mu[j];
    for (size_t i = nt; i < M; i++) buf[i] = 0;
    afsim_spectral_forward(sp, 1, buf, spec);
    for (size_t f = 0; f < nf; f++) acc[f] += creal(spec[f]) * creal(spec[f]) + cimag(spec[f]) * cimag(spec[f]);
  }
  afsim_spectral_backward(sp, 1, acc, buf); /* = r(l) / M (forward normalised by 1 / M) */
  double head = 0, tail = 0;
  for (size_t i = 0; i < nt; i++) head += e[i];
  tail = head;
  for (size_t l = 0; l <= max_lag; l++) {
    /* head = sum_{i < nt - l} e_i, tail = sum_{i >= l} e_i */
    if (l > 0) {
      head -= e[nt - l];
      tail -= e[l - 1];
    }
    double den = sqrt(fmax(head, 0) * fmax(tail, 0));
    c[l] = den > 0 ? (double)M * buf[l] / den : 0.0;
  }
out:
  afsim_spectral_free(sp);
  afsim_spectral_dealloc(buf);
  afsim_spectral_dealloc(spec);
  afsim_spectral_dealloc(acc);
  free(mu);
  free(e);
}

/* |a and b| / |a or b| of two sets of n sites (1 for two empty sets). */
static double jaccard(const unsigned char *a, const unsigned char *b, size_t n) {
  size_t inter = 0, uni = 0;
  for (size_t j = 0; j < n; j++) {
    inter += (size_t)(a[j] && b[j]);
    uni += (size_t)(a[j] || b[j]);
  }
  return uni ? (double)inter / (double)uni : 1.0;
}

/* Longest run of set entries on a ring of n, as a count. */
static size_t longest_run(const unsigned char *set, size_t n) {
  size_t best = 0, run = 0;
  for (size_t j = 0; j < 2 * n; j++) {
    if (set[j % n]) {
      if (++run > best) best = run;
    } else {
      run = 0;
    }
  }
  return best > n ? n : best;
}

/* The work buffers of one classification: np values (sites) each, c max_lag + 1. */
typedef struct work {
  double *mu, *sd, *c;
  unsigned char *coh, *prev, *quiet, *prev_quiet;
} work;

static void work_free(work *w) {
  free(w->mu);
  free(w->sd);
  free(w->c);
  free(w->coh);
  free(w->prev);
  free(w->quiet);
  free(w->prev_quiet);
}

static int work_alloc(work *w, size_t np, size_t max_lag) {
  w->mu = malloc(np * sizeof(double));
  w->sd = malloc(np * sizeof(double));
  w->c = malloc((max_lag + 1) * sizeof(double));
  w->coh = malloc(np);
  w->prev = malloc(np);
  w->quiet = malloc(np);
  w->prev_quiet = malloc(np);
  if (w->mu && w->sd && w->c && w->coh && w->prev && w->quiet && w->prev_quiet) return 1;
  work_free(w);
  return 0;
}

/* Amplitudes in space (the largest spatial std of a sample) and in time (the largest temporal std
 * of a site, about its local mean mu). */
static void amplitudes(const double *kymo, size_t nt, size_t np, work *w, afsim_classification *out) {
  double *mu = w->mu, *sd = w->sd;
  afsim_local_mean(kymo, nt, np, mu);
  for (size_t i = 0; i < nt; i++) {
    const double *row = kymo + i * np;
    double m = 0, v = 0;
    for (size_t j = 0; j < np; j++) m += row[j];
    m /= (double)np;
    for (size_t j = 0; j < np; j++) v += (row[j] - m) * (row[j] - m);
    v = sqrt(v / (double)np);
    if (v > out->spatial_std) out->spatial_std = v;
  }
  for (size_t j = 0; j < np; j++) sd[j] = 0;
  for (size_t i = 0; i < nt; i++)
    for (size_t j = 0; j < np; j++) sd[j] += (kymo[i * np + j] - mu[j]) * (kymo[i * np + j] - mu[j]);
  for (size_t j = 0; j < np; j++) {
    sd[j] = sqrt(sd[j] / (double)nt);
    if (sd[j] > out->temporal_std) out->temporal_std = sd[j];
  }
}

/* Periodicity: the best return of the space-time autocorrelation (c, lags 0..max_lag) after its
 * first zero, and its period. */
static void periodicity(const double *kymo, size_t nt, size_t np, size_t max_lag, double dt, double *c,
                        afsim_classification *out) {
  afsim_autocorrelation(kymo, nt, np, max_lag, c);
  out->recurrence = -1;
  size_t l = 1;
  while (l <= max_lag && c[l] > 0) l++;
  for (; l < max_lag; l++) {
    if (!(c[l] >= c[l - 1] && c[l] > c[l + 1])) continue;
    /* a local maximum, refined by the vertex of the parabola through its neighbours: the
     * period is rarely a whole number of samples */
    double den = c[l - 1] - 2 * c[l] + c[l + 1], shift = 0, peak = c[l];
    if (den < 0) {
      shift = 0.5 * (c[l - 1] - c[l + 1]) / den;
      peak = c[l] - 0.25 * (c[l - 1] - c[l + 1]) * shift;
    }
    if (peak > out->recurrence) {
      out->recurrence = fmin(peak, 1.0);
      out->period = ((double)l + shift) * dt;
    }
  }
}

/* The quiet sites of a part of sub samples (temporal std about mu <= tol) into quiet; their count. */
static size_t quiet_sites(const double *part, size_t sub, size_t np, const double *mu, double tol, double *sd,
                          unsigned char *quiet) {
  for (size_t j = 0; j < np; j++) sd[j] = 0;
  for (size_t i = 0; i < sub; i++)
    for (size_t j = 0; j < np; j++) sd[j] += (part[i * np + j] - mu[j]) * (part[i * np + j] - mu[j]);
  size_t nquiet = 0;
  for (size_t j = 0; j < np; j++) {
    quiet[j] = (unsigned char)(sqrt(sd[j] / (double)sub) <= tol);
    nquiet += quiet[j];
  }
  return nquiet;
}

/* The paper's S over the window and over its K parts of sub samples, with the coherent domain
 * (route a), and the quiet domain: sites whose temporal std over the part is <= quiet_tol (route b). */
static afsim_status domains(const double *kymo, size_t np, size_t K, size_t sub, const afsim_classify_opts *o,
                            work *w, afsim_classification *out, afsim_error *err) {
  afsim_status rc = afsim_incoherence_paper(w->mu, np, o->delta, &out->S_paper, NULL, NULL, NULL, err);
  if (rc != AFSIM_OK) return rc;
  out->S_min = INFINITY;
  out->S_max = -INFINITY;
  out->domain_fraction = INFINITY;
  out->persistence = INFINITY;
  out->quiet_min = INFINITY;
  out->quiet_max = -INFINITY;
  out->quiet_domain = INFINITY;
  out->quiet_persistence = INFINITY;
  for (size_t k = 0; k < K; k++) {
    const double *part = kymo + k * sub * np;
    double S;
    afsim_local_mean(part, sub, np, w->mu);
    if ((rc = afsim_incoherence_paper(w->mu, np, o->delta, &S, NULL, NULL, w->coh, err)) != AFSIM_OK) return rc;
    out->S_min = fmin(out->S_min, S);
    out->S_max = fmax(out->S_max, S);
    out->domain_fraction = fmin(out->domain_fraction, (double)longest_run(w->coh, np) / (double)np);
    size_t nquiet = quiet_sites(part, sub, np, w->mu, o->quiet_tol, w->sd, w->quiet);
    out->quiet_min = fmin(out->quiet_min, (double)nquiet / (double)np);
    out->quiet_max = fmax(out->quiet_max, (double)nquiet / (double)np);
    out->quiet_domain = fmin(out->quiet_domain, (double)longest_run(w->quiet, np) / (double)np);
    if (k > 0) {
      out->persistence = fmin(out->persistence, jaccard(w->coh, w->prev, np));
      out->quiet_persistence = fmin(out->quiet_persistence, jaccard(w->quiet, w->prev_quiet, np));
    }
    memcpy(w->prev, w->coh, np);
    memcpy(w->prev_quiet, w->quiet, np);
  }
  if (K == 1) out->persistence = out->quiet_persistence = 1;
  return AFSIM_OK;
}

/* Peaks: merging and emerging events, and all events' rate per peak and unit time. */
static afsim_status peak_events(const double *kymo, size_t nt, size_t np, double dt, double length,
                                const afsim_peak_opts *po, afsim_classification *out, afsim_error *err) {
  afsim_peak_stats ps;
  afsim_status rc = afsim_track_peaks(kymo, nt, np, length, po, &ps, NULL, NULL, 0, NULL, err);
  if (rc != AFSIM_OK) return rc;
  out->merging = ps.merging;
  out->emerging = ps.emerging;
  out->mean_peaks = ps.mean_count;
  double span = (double)(nt - 1) * dt;
  long events = ps.merging + ps.emerging + ps.splitting + ps.vanishing;
  out->event_rate = ps.mean_count > 0 && span > 0 ? (double)events / (ps.mean_count * span) : 0.0;
  return AFSIM_OK;
}

/* The decision list over the measured features: out->cls and out->reason. */
static void decide(const afsim_classify_opts *op, size_t K, double lyapunov, afsim_classification *out) {
  const afsim_classify_opts o = *op;
  if (out->spatial_std <= o.homogeneous_tol) {
    out->cls = AFSIM_CLASS_HOMOGENEOUS;
    snprintf(out->reason, sizeof out->reason, "spatial std %.3g <= %.3g", out->spatial_std, o.homogeneous_tol);
  } else if (out->temporal_std <= o.stationary_tol) {
    out->cls = AFSIM_CLASS_STATIONARY;
    snprintf(out->reason, sizeof out->reason, "temporal std %.3g <= %.3g", out->temporal_std, o.stationary_tol);
  } else if (out->S_min >= o.chimera_S_min && out->S_max <= o.chimera_S_max &&
             ((out->domain_fraction >= o.domain_min && out->persistence >= o.persist_min) ||
              (out->quiet_domain >= o.quiet_domain_min && out->quiet_max <= o.quiet_fraction_max &&
               out->quiet_persistence >= o.persist_min))) {
    out->cls = AFSIM_CLASS_CHIMERA;
    if (out->domain_fraction >= o.domain_min && out->persistence >= o.persist_min)
      snprintf(out->reason, sizeof out->reason,
               "S_paper in [%.3g, %.3g] in all %zu parts; coherent domain >= %.3g L, persistence %.2f", out->S_min,
               out->S_max, K, out->domain_fraction, out->persistence);
    else
      snprintf(out->reason, sizeof out->reason,
               "S_paper in [%.3g, %.3g] in all %zu parts; quiet domain (temporal std <= %.3g) >= %.3g L, "
               "persistence %.2f",
               out->S_min, out->S_max, K, o.quiet_tol, out->quiet_domain, out->quiet_persistence);
  } else if (out->recurrence >= o.periodic_min) {
    out->cls = AFSIM_CLASS_PULSATORY;
    snprintf(out->reason, sizeof out->reason, "periodic: autocorrelation %.3f at tau = %.4g >= %.3g", out->recurrence,
             out->period, o.periodic_min);
  } else if (isfinite(lyapunov) && lyapunov <= o.lyapunov_regular) {
    out->cls = AFSIM_CLASS_PULSATORY;
    snprintf(out->reason, sizeof out->reason, "regular: lambda_max = %.3g <= %.3g (autocorrelation %.3f)", lyapunov,
             o.lyapunov_regular, out->recurrence);
  } else if ((double)out->merging >= o.events_min && (double)out->emerging >= o.events_min &&
             out->event_rate <= o.event_rate_max) {
    out->cls = AFSIM_CLASS_MERGING_EMERGING;
    snprintf(out->reason, sizeof out->reason,
             "%ld merging and %ld emerging events of long-lived peaks (%.3g events per peak per unit time <= %.3g)",
             out->merging, out->emerging, out->event_rate, o.event_rate_max);
  } else {
    out->cls = AFSIM_CLASS_CHAOTIC;
    if (isfinite(lyapunov))
      snprintf(out->reason, sizeof out->reason,
               "aperiodic (autocorrelation %.3f < %.3g), no persistent coherent domain, lambda_max = %.3g",
               out->recurrence, o.periodic_min, lyapunov);
    else
      snprintf(out->reason, sizeof out->reason,
               "aperiodic (autocorrelation %.3f < %.3g), no persistent coherent domain, peak events %.3g per peak "
               "per unit time",
               out->recurrence, o.periodic_min, out->event_rate);
  }
}

afsim_status afsim_classify(const double *kymo, size_t nt, size_t np, double dt, double length, double lyapunov,
                            const afsim_classify_opts *o_in, afsim_classification *out, afsim_error *err) {
  afsim_classify_opts o;
  if (o_in) o = *o_in;
  else afsim_classify_defaults(&o);
  *out = (afsim_classification){.lyapunov = lyapunov, .period = NAN};
  if (o.subwindows < 1) o.subwindows = 1;
  if (nt < (size_t)(8 * o.subwindows) || np < 8)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "classify: %zu samples of %zu points are too few (need %d x 8 samples)",
                           nt, np, o.subwindows);
  if (!(dt > 0) || !(length > 0)) return afsim_error_set(err, AFSIM_ERR_INPUT, "classify: dt and L must be > 0");
  size_t K = (size_t)o.subwindows, sub = nt / K;
  size_t max_lag = nt / 2;
  work w;
  if (!work_alloc(&w, np, max_lag)) return afsim_error_set(err, AFSIM_ERR_NOMEM, "classify: out of memory");
  amplitudes(kymo, nt, np, &w, out);
  periodicity(kymo, nt, np, max_lag, dt, w.c, out);
  afsim_status rc = domains(kymo, np, K, sub, &o, &w, out, err);
  if (rc == AFSIM_OK) rc = peak_events(kymo, nt, np, dt, length, &o.peaks, out, err);
  if (rc == AFSIM_OK) decide(&o, K, lyapunov, out);
  work_free(&w);
  return rc;
}
