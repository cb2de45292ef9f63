/* Measure "moments": mean and standard deviation of A over the window (all sites and
 * samples), and the standard deviation in time of its spatial mean <A>_x(t) (the
 * homogeneous part of an oscillation). Written as the recipe of docs/architecture.md says:
 * this file and one line in the table of measures.c; the results live in the analysis's
 * slot for this measure (a->result), so no header changes. */
#include <math.h>
#include <stdlib.h>

#include "measure_impl.h"

typedef struct moments {
  double mean, std, mean_std;
  double *spatial_mean; /* nt: <A>_x(t_i) */
} moments;

static moments *slot(const afsim_analysis *a) { return a->result[afsim_measure_index(&afsim_measure_moments)]; }

static afsim_status compute(const afsim_analysis_opts *o, afsim_analysis *a, afsim_error *err) {
  (void)o;
  moments *m = calloc(1, sizeof *m);
  if (m) m->spatial_mean = malloc((a->nt + 1) * sizeof(double));
  if (!m || !m->spatial_mean) {
    free(m);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  a->result[afsim_measure_index(&afsim_measure_moments)] = m;
  double sum = 0, sum_bar = 0;
  for (size_t i = 0; i < a->nt; i++) {
    double s = 0;
    for (size_t j = 0; j < a->np; j++) s += a->kymo[i * a->np + j];
    m->spatial_mean[i] = s / (double)a->np;
    sum += s;
    sum_bar += m->spatial_mean[i];
  }
  m->mean = sum / (double)(a->nt * a->np);
  double mean_bar = sum_bar / (double)a->nt, var = 0, var_bar = 0;
  for (size_t i = 0; i < a->nt; i++) {
    for (size_t j = 0; j < a->np; j++) var += pow(a->kymo[i * a->np + j] - m->mean, 2);
    var_bar += pow(m->spatial_mean[i] - mean_bar, 2);
  }
  m->std = sqrt(var / (double)(a->nt * a->np));
  m->mean_std = sqrt(var_bar / (double)a->nt);
  return AFSIM_OK;
}

static void release(afsim_analysis *a) {
  moments *m = slot(a);
  if (m) free(m->spatial_mean);
  free(m);
  a->result[afsim_measure_index(&afsim_measure_moments)] = NULL;
}

static double mean(const afsim_analysis *a) { return slot(a)->mean; }
static double std(const afsim_analysis *a) { return slot(a)->std; }
static double mean_std(const afsim_analysis *a) { return slot(a)->mean_std; }

static const afsim_measure_column columns[] = {{"A_mean", mean}, {"A_std", std}, {"A_spatial_mean_std", mean_std}};

static afsim_status write_h5(const afsim_analysis *a, afsim_h5out *h, afsim_error *err) {
  const moments *m = slot(a);
  afsim_status rc = afsim_measure_put1(h, "moments/spatial_mean", a->nt, m->spatial_mean, err);
  AFSIM_TRY(rc, afsim_h5out_attr_double(h, "A_mean", m->mean, err));
  AFSIM_TRY(rc, afsim_h5out_attr_double(h, "A_std", m->std, err));
  AFSIM_TRY(rc, afsim_h5out_attr_double(h, "A_spatial_mean_std", m->mean_std, err));
  return rc;
}

static void report(const afsim_analysis *a, const afsim_report_sink *s) {
  const moments *m = slot(a);
  s->begin(s->ctx, "moments");
  s->number(s->ctx, "mean", m->mean);
  s->number(s->ctx, "std", m->std);
  s->number(s->ctx, "spatial_mean_std", m->mean_std);
  s->end(s->ctx);
}

const afsim_measure afsim_measure_moments = {
    .name = "moments",
    .flag = 1u << 6,
    .needs_kymograph = 1,
    .help = "mean and standard deviation of A over the window, and of its spatial mean in time",
    .compute = compute,
    .release = release,
    AFSIM_MEASURE_COLUMNS(columns),
    .write_h5 = write_h5,
    .report = report,
};
