/* Measure "peaks": peaks of every row above a prominence, tracked from row to row: merging,
 * emerging, splitting and vanishing events (Fig. 9). */
#include <stdlib.h>

#include "measure_impl.h"

#define MAX_EVENTS_KEPT 100000

static afsim_status check(const afsim_analysis_opts *o, const afsim_analysis *a, afsim_error *err) {
  (void)o;
  if (a->np < 3) return afsim_error_set(err, AFSIM_ERR_INPUT, "--peaks: rows of %zu points are too short", a->np);
  return AFSIM_OK;
}

static afsim_status compute(const afsim_analysis_opts *o, afsim_analysis *a, afsim_error *err) {
  size_t keep = o->scalars_only ? 0 : MAX_EVENTS_KEPT;
  if (!o->scalars_only) {
    a->peak_counts = malloc(a->nt * sizeof(long));
    a->events = malloc(MAX_EVENTS_KEPT * sizeof(afsim_peak_event));
    if (!a->peak_counts || !a->events) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  afsim_status rc = afsim_track_peaks(a->kymo, a->nt, a->np, a->length, &o->peaks, &a->peaks, a->peak_counts,
                                      a->events, keep, &a->n_events, err);
  a->n_events_kept = a->n_events < keep ? a->n_events : keep;
  return rc;
}

static void release(afsim_analysis *a) {
  free(a->peak_counts);
  free(a->events);
  a->peak_counts = NULL;
  a->events = NULL;
}

static double mean_count(const afsim_analysis *a) { return a->peaks.mean_count; }
static double merging(const afsim_analysis *a) { return (double)a->peaks.merging; }
static double emerging(const afsim_analysis *a) { return (double)a->peaks.emerging; }
static double splitting(const afsim_analysis *a) { return (double)a->peaks.splitting; }
static double vanishing(const afsim_analysis *a) { return (double)a->peaks.vanishing; }

static const afsim_measure_column columns[] = {
    {"peaks_mean_count", mean_count}, {"peaks_merging", merging},     {"peaks_emerging", emerging},
    {"peaks_splitting", splitting},   {"peaks_vanishing", vanishing},
};

static afsim_status write_h5(const afsim_analysis *a, afsim_h5out *h, afsim_error *err) {
  double *v = malloc((a->nt > 3 * a->n_events_kept ? a->nt : 3 * a->n_events_kept + 1) * sizeof(double));
  if (!v) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  for (size_t i = 0; i < a->nt; i++) v[i] = (double)a->peak_counts[i];
  afsim_status rc = afsim_measure_put1(h, "peaks/count", a->nt, v, err);
  for (size_t e = 0; rc == AFSIM_OK && e < a->n_events_kept; e++) {
    v[3 * e] = a->t[a->events[e].sample];
    v[3 * e + 1] = a->events[e].x;
    v[3 * e + 2] = (double)a->events[e].kind;
  }
  if (rc == AFSIM_OK && a->n_events_kept) rc = afsim_measure_put2(h, "peaks/events", a->n_events_kept, 3, v, err);
  free(v);
  AFSIM_TRY(rc, afsim_h5out_attr_double(h, "peaks_mean_count", a->peaks.mean_count, err));
  AFSIM_TRY(rc, afsim_h5out_attr_double(h, "peaks_merging", (double)a->peaks.merging, err));
  AFSIM_TRY(rc, afsim_h5out_attr_double(h, "peaks_emerging", (double)a->peaks.emerging, err));
  AFSIM_TRY(rc, afsim_h5out_attr_double(h, "peaks_splitting", (double)a->peaks.splitting, err));
  AFSIM_TRY(rc, afsim_h5out_attr_double(h, "peaks_vanishing", (double)a->peaks.vanishing, err));
  return rc;
}

static void report(const afsim_analysis *a, const afsim_report_sink *s) {
  s->begin(s->ctx, "peaks");
  s->number(s->ctx, "mean_count", a->peaks.mean_count);
  s->integer(s->ctx, "min_count", a->peaks.min_count);
  s->integer(s->ctx, "max_count", a->peaks.max_count);
  s->integer(s->ctx, "merging", a->peaks.merging);
  s->integer(s->ctx, "emerging", a->peaks.emerging);
  s->integer(s->ctx, "splitting", a->peaks.splitting);
  s->integer(s->ctx, "vanishing", a->peaks.vanishing);
  s->end(s->ctx);
}

const afsim_measure afsim_measure_peaks = {
    .name = "peaks",
    .flag = AFSIM_ANALYZE_PEAKS,
    .needs_kymograph = 1,
    .help = "peaks above a prominence, tracked: merging and emerging events",
    .check = check,
    .compute = compute,
    .release = release,
    AFSIM_MEASURE_COLUMNS(columns),
    .write_h5 = write_h5,
    .report = report,
    .figure = afsim_figure_peaks,
};
