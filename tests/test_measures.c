/* The table of measures (afsim/measures.h): its entries are consistent, afsim_analyze_window
 * computes on a window in memory with answers known in closed form, the sweep's
 * scalars-only form gives the same scalars bit for bit, and the one rule for Gopal's bin. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/measures.h"
#include "afsim/sweep.h"
#include "testutil.h"

/* Names, bits and columns are unique; every bit is one bit; find and of_flag invert at. */
static void test_table(void) {
  size_t n = afsim_measure_count();
  CHECK(n >= 6 && n <= AFSIM_MEASURES_MAX);
  unsigned all = 0;
  for (size_t i = 0; i < n; i++) {
    const afsim_measure *m = afsim_measure_at(i);
    CHECK(m->flag && (m->flag & (m->flag - 1)) == 0);
    CHECK_MSG(!(all & m->flag), "%s: bit %u used twice", m->name, m->flag);
    all |= m->flag;
    CHECK(afsim_measure_find(m->name) == m && afsim_measure_of_flag(m->flag) == m);
    CHECK(m->ncolumns > 0 && m->report && m->write_h5);
    CHECK(!m->needs_kymograph || m->compute);
    for (size_t c = 0; c < m->ncolumns; c++)
      for (size_t j = 0; j <= i; j++) {
        const afsim_measure *o = afsim_measure_at(j);
        for (size_t d = 0; d < (j == i ? c : o->ncolumns); d++)
          CHECK_MSG(strcmp(m->columns[c].name, o->columns[d].name) != 0, "column %s twice", m->columns[c].name);
      }
  }
  CHECK((all & AFSIM_ANALYZE_ALL) == AFSIM_ANALYZE_ALL);
  CHECK(afsim_measure_at(n) == NULL && afsim_measure_find("nosuch") == NULL);
  /* the bits of afsim analyze since the first version (the Python module's numbering too) */
  CHECK(afsim_measure_find("psd")->flag == 1 && afsim_measure_find("svd")->flag == 2 &&
        afsim_measure_find("incoherence")->flag == 4 && afsim_measure_find("peaks")->flag == 8 &&
        afsim_measure_find("classify")->flag == 16);
  /* the sweep order: the columns (and fingerprint bits) of every sweep file so far, then the rest */
  static const char *const order[] = {"incoherence", "classify", "psd", "lyapunov", "svd"};
  for (size_t i = 0; i < 5; i++) CHECK(strcmp(afsim_sweep_measure(i)->name, order[i]) == 0);
  unsigned seen = 0;
  for (size_t i = 0; i < n; i++) seen |= afsim_sweep_measure(i)->flag;
  CHECK(seen == all && afsim_sweep_measure(n) == NULL);
  CHECK(!afsim_measures_need_kymograph(AFSIM_ANALYZE_LYAPUNOV));
  CHECK(afsim_measures_need_kymograph(AFSIM_ANALYZE_LYAPUNOV | AFSIM_ANALYZE_SVD));
}

static void test_parse(void) {
  unsigned m;
  afsim_error err;
  CHECK(afsim_measure_parse_list(" psd , svd,peaks", "--analyze", &m, &err) == AFSIM_OK);
  CHECK(m == (AFSIM_ANALYZE_PSD | AFSIM_ANALYZE_SVD | AFSIM_ANALYZE_PEAKS));
  CHECK(afsim_measure_parse_list("none", "--analyze", &m, &err) == AFSIM_OK && m == 0);
  CHECK(afsim_measure_parse_list("", "--analyze", &m, &err) == AFSIM_OK && m == 0);
  CHECK(afsim_measure_parse_list("psd,chaos", "--analyze", &m, &err) == AFSIM_ERR_INPUT);
  CHECK(strstr(err.msg, "chaos") && strstr(err.msg, "incoherence") && strstr(err.msg, "lyapunov"));
}

/* A = 1 + eps cos(k x) cos(w t) on np sites and nt samples covering whole periods. */
static double *standing_wave(size_t nt, size_t np, int mode, double dt, double f, double eps) {
  double *k = malloc(nt * np * sizeof(double));
  for (size_t i = 0; i < nt; i++)
    for (size_t j = 0; j < np; j++)
      k[i * np + j] = 1 + eps * cos(2 * M_PI * mode * (double)j / (double)np) * cos(2 * M_PI * f * (double)i * dt);
  return k;
}

static void window(afsim_analysis *a, double *kymo, size_t nt, size_t np, double dt, double L, double *series) {
  afsim_kymograph_column(kymo, nt, np, 0, series);
  *a = (afsim_analysis){.borrowed = 1, .kymo = kymo, .nt = nt, .np = np, .dt = dt, .length = L, .lyapunov = NAN,
                        .site = 0, .series_A = series};
}

static void test_window(void) {
  const size_t nt = 512, np = 64;
  const double L = 32, dt = 0.125, f = 0.5, eps = 0.1; /* 32 periods of 16 samples */
  double *kymo = standing_wave(nt, np, 3, dt, f, eps), *series = malloc(nt * sizeof(double));
  afsim_analysis_opts o;
  afsim_analysis_defaults(&o);
  o.measures = AFSIM_ANALYZE_ALL & ~AFSIM_ANALYZE_LYAPUNOV;
  afsim_analysis a, s;
  afsim_error err;
  window(&a, kymo, nt, np, dt, L, series);
  CHECK(afsim_analyze_window(&o, &a, &err) == AFSIM_OK);
  /* spectra: the frequency and wavenumber of the wave */
  CHECK_CLOSE(a.peak_frequency, f, 0.02 * f);
  CHECK_CLOSE(a.peak_wavenumber, 2 * M_PI * 3 / L, 1e-9);
  /* SVD (raw): the mean and one product mode; sigma_1^2 = nt np, sigma_2^2 = eps^2 nt np / 4 */
  CHECK_CLOSE(a.svd[0].energy[0], 1 / (1 + eps * eps / 4), 1e-12);
  CHECK_CLOSE(a.svd[0].energy[1], (eps * eps / 4) / (1 + eps * eps / 4), 1e-12);
  CHECK(a.svd[0].modes_97 == 1 && a.svd[0].modes_99 == 1);
  CHECK(a.svd[1].rank > 0 && a.svd[1].modes_99 == 1); /* centred: eps cos(k x) cos(w t) alone */
  /* every site oscillates about 1: one band of local means, S = 0 */
  CHECK(a.S_paper == 0 && a.ncoherent == np);
  CHECK(a.gopal.bins == np / 16); /* the default bin, 16 sites */

  /* the sweep's form (scalars only) gives the same columns, bit for bit */
  o.scalars_only = 1;
  window(&s, kymo, nt, np, dt, L, series);
  CHECK(afsim_analyze_window(&o, &s, &err) == AFSIM_OK);
  CHECK(s.svd[1].rank == 0 && s.svd[0].nmodes == 0);
  for (size_t i = 0; i < afsim_measure_count(); i++) {
    const afsim_measure *m = afsim_measure_at(i);
    if (!(o.measures & m->flag)) continue;
    for (size_t c = 0; c < m->ncolumns; c++) {
      double x = m->columns[c].get(&a), y = m->columns[c].get(&s);
      CHECK_MSG(memcmp(&x, &y, sizeof x) == 0, "%s: %.17g != %.17g", m->columns[c].name, x, y);
    }
  }
  afsim_analysis_free(&a);
  afsim_analysis_free(&s);
  CHECK(kymo[0] == 1 + eps); /* borrowed: left alone */
  free(kymo);
  free(series);
}

/* Gopal's bin: 0 is 16 or the row when shorter; a bin larger than the row is refused. */
static void test_gopal_bin(void) {
  const size_t nt = 64, np = 8;
  double *kymo = standing_wave(nt, np, 1, 0.25, 0.25, 0.1), *series = malloc(nt * sizeof(double));
  afsim_analysis_opts o;
  afsim_analysis_defaults(&o);
  o.measures = AFSIM_ANALYZE_INCOHERENCE;
  afsim_analysis a;
  afsim_error err;
  window(&a, kymo, nt, np, 0.25, 8, series);
  CHECK(afsim_analyze_window(&o, &a, &err) == AFSIM_OK && a.gopal.bins == 1);
  afsim_analysis_free(&a);
  o.gopal_bin = 4;
  window(&a, kymo, nt, np, 0.25, 8, series);
  CHECK(afsim_analyze_window(&o, &a, &err) == AFSIM_OK && a.gopal.bins == 2);
  afsim_analysis_free(&a);
  o.gopal_bin = 9;
  window(&a, kymo, nt, np, 0.25, 8, series);
  CHECK(afsim_analyze_window(&o, &a, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "--bin 9"));
  afsim_analysis_free(&a);
  free(kymo);
  free(series);
}

/* The measure added by the recipe of docs/architecture.md (measure_moments.c): closed-form
 * moments of the standing wave, its slot freed with the analysis. */
static void test_moments(void) {
  const size_t nt = 512, np = 64;
  const double dt = 0.125, f = 0.5, eps = 0.1;
  double *kymo = standing_wave(nt, np, 3, dt, f, eps), *series = malloc(nt * sizeof(double));
  const afsim_measure *m = afsim_measure_find("moments");
  CHECK(m && !(m->flag & AFSIM_ANALYZE_ALL));
  if (!m) return;
  afsim_analysis_opts o;
  afsim_analysis_defaults(&o);
  o.measures = m->flag;
  afsim_analysis a;
  afsim_error err;
  window(&a, kymo, nt, np, dt, 32, series);
  CHECK(afsim_analyze_window(&o, &a, &err) == AFSIM_OK);
  CHECK(m->ncolumns == 3);
  CHECK_CLOSE(m->columns[0].get(&a), 1, 1e-14);                /* mean */
  CHECK_CLOSE(m->columns[1].get(&a), eps / 2, 1e-14);          /* sqrt(eps^2 / 4) */
  CHECK_CLOSE(m->columns[2].get(&a), 0, 1e-14);                /* sum_x cos(k x) = 0 */
  afsim_analysis_free(&a);
  for (size_t i = 0; i < AFSIM_MEASURES_MAX; i++) CHECK(a.result[i] == NULL);
  free(kymo);
  free(series);
}

/* Sweeps walk the same table: a measure's columns, and the bin rule checked per point. */
static void test_sweep_plan(void) {
  afsim_config base;
  afsim_config_defaults(&base);
  afsim_error err;
  CHECK(afsim_config_set_value(&base, "domain.N", "32", &err) == AFSIM_OK);
  CHECK(afsim_config_set_value(&base, "domain.L", "20", &err) == AFSIM_OK);
  CHECK(afsim_config_set_value(&base, "time.T", "40", &err) == AFSIM_OK);
  const char *vary[] = {"model.Pe=10,12"};
  afsim_sweep_analysis_opts ao;
  afsim_sweep_analysis_defaults(&ao);
  afsim_sweep_spec spec = {.base = &base, .vary = vary, .nvary = 1, .analyze = "peaks,moments,incoherence",
                           .aopts = &ao};
  afsim_sweep_plan *plan = NULL;
  CHECK(afsim_sweep_plan_create(&plan, &spec, &err) == AFSIM_OK);
  if (plan) {
    /* the sweep order: incoherence, then peaks and moments in table order */
    int s = afsim_sweep_column(plan, "S"), p = afsim_sweep_column(plan, "peaks_merging"),
        m = afsim_sweep_column(plan, "A_std");
    CHECK(s > 0 && p > s && m > p && afsim_sweep_column(plan, "class") < 0);
    /* Pe = 10 is below the threshold: the bump decays, so A ends near homogeneous (mean 1 on
     * the default model with A0 = 1 is the fixed point of R A (1 - A)) */
    afsim_sweep_record rec;
    CHECK(afsim_sweep_run_one(plan, 0, NULL, NULL, &rec, &err) == AFSIM_OK && rec.status == AFSIM_OK);
    CHECK_CLOSE(rec.values[m - 1], 1, 0.05);
    CHECK(isfinite(rec.values[p]) && isfinite(rec.values[s]));
    afsim_sweep_plan_free(plan);
  }
  ao.gopal_bin = 33;
  CHECK(afsim_sweep_plan_create(&plan, &spec, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "Gopal"));
  ao.gopal_bin = 32;
  CHECK(afsim_sweep_plan_create(&plan, &spec, &err) == AFSIM_OK);
  afsim_sweep_plan_free(plan);
}

int main(void) {
  test_table();
  test_parse();
  test_window();
  test_gopal_bin();
  test_moments();
  test_sweep_plan();
  return TEST_SUMMARY();
}
