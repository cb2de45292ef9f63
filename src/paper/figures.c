/* The figures of `afsim paper`: one entry per figure environment of the paper's source, in
 * its order, with the paper's caption, the runs it needs and the function that draws its
 * panels (with the library's figure calls) and measures the values its claims judge. Each
 * draw function runs in its own child process once its runs are cached. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "afsim/analysis.h"
#include "afsim/figures2d.h"
#include "afsim/galerkin.h"
#include "afsim/io.h"
#include "afsim/lsa.h"
#include "afsim/plot.h"
#include "afsim/sweep.h"
#include "paper_internal.h"

const char *paper_run_base(const char *id);

/* ---- helpers ---- */

static void put(paper_fig_out *o, const char *name, double x) { paper_values_put(&o->values, name, x, NULL); }
static void put_text(paper_fig_out *o, const char *name, double x, const char *t) {
  paper_values_put(&o->values, name, x, t);
}

static int exists(const char *p) {
  struct stat s;
  return stat(p, &s) == 0 && s.st_size > 0;
}

/* Copy a file (a figure the library wrote into the cache) to a panel of the figure. */
static afsim_status copy_panel(paper_fig_out *o, const char *src, const char *name, const char *alt,
                               afsim_error *err) {
  FILE *in = fopen(src, "rb");
  if (!in) return afsim_error_set(err, AFSIM_ERR_IO, "%s: missing", src);
  const char *dst = paper_panel_path(o, name, alt);
  char tmp[AFSIM_PATH_LEN + 256];
  snprintf(tmp, sizeof tmp, "%s.tmp", dst);
  FILE *out = fopen(tmp, "wb");
  if (!out) {
    fclose(in);
    return afsim_error_set(err, AFSIM_ERR_IO, "%s: cannot write", tmp);
  }
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, in)) > 0) fwrite(buf, 1, n, out);
  fclose(in);
  if (fclose(out) != 0 || rename(tmp, dst) != 0) return afsim_error_set(err, AFSIM_ERR_IO, "%s: cannot write", dst);
  return AFSIM_OK;
}

/* Analyse the window [tmin, tmax] of a run (NAN: the second half). */
static afsim_status analyze(const char *id, double tmin, double tmax, double site, unsigned measures,
                            afsim_analysis *a, afsim_error *err) {
  const char *file = paper_run_file(id);
  if (!file) return afsim_error_set(err, AFSIM_ERR_INPUT, "run %s is not part of this figure", id);
  const paper_values *m = paper_run_meta(id, 0);
  if (m && paper_val(m, "failed") != 0) {
    const paper_value *v = paper_values_get(m, "failed");
    return afsim_error_set(err, AFSIM_ERR_RUN, "run %s failed: %s", id, v ? v->text : "");
  }
  afsim_analysis_opts ao;
  afsim_analysis_defaults(&ao);
  ao.measures = measures;
  ao.tmin = tmin;
  ao.tmax = tmax;
  ao.site = site;
  afsim_status st = afsim_analyze_run(file, &ao, a, err);
  if (st != AFSIM_OK) {
    char msg[AFSIM_MSG_LEN];
    snprintf(msg, sizeof msg, "%s", err->msg);
    afsim_error_set(err, st, "analysis of run %s: %.900s", id, msg);
  }
  return st;
}

static const char *class_name(int c) { return c >= 0 && c < AFSIM_NCLASSES ? afsim_class_name((afsim_pattern_class)c) : "?"; }

/* Kymograph of a window of an analysed run, grey over the data's range (scale shown), with
 * symbols at marked sites along the top, titled in the paper's words. */
static afsim_status kymo_panel(paper_fig_out *o, const afsim_analysis *a, const char *name, const char *title,
                               const double *marks, size_t nmarks, afsim_error *err) {
  char alt[PAPER_TEXT_LEN];
  snprintf(alt, sizeof alt, "Kymograph of A (x across, t up, t from %.4g to %.4g): %s", a->t[0], a->t[a->nt - 1],
           title);
  afsim_figure *fig;
  afsim_status st = afsim_figure_open(&fig, paper_panel_path(o, name, alt), 760, 640, 1, 1, err);
  if (st != AFSIM_OK) return st;
  double t0 = a->t[0], t1 = a->t[a->nt - 1];
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < a->nt * a->np; i++)
    if (isfinite(a->kymo[i])) lo = fmin(lo, a->kymo[i]), hi = fmax(hi, a->kymo[i]);
  if (!(hi > lo)) hi = lo + 1e-6;
  afsim_figure_panel(fig, 0, 0, 0, a->length, t0, t1, "x", "t", title, 0);
  afsim_figure_image(fig, a->np, a->nt, a->kymo, 0, a->length, t0, t1, lo, hi, AFSIM_CMAP_GREY, "A");
  static const afsim_symbol syms[] = {AFSIM_SYM_CIRCLE, AFSIM_SYM_SQUARE, AFSIM_SYM_TRIANGLE, AFSIM_SYM_DIAMOND};
  static const afsim_rgb cols[] = {{214, 39, 40}, {31, 119, 180}, {44, 160, 44}, {255, 127, 14}};
  for (size_t k = 0; k < nmarks && k < 4; k++) {
    double xs[2] = {marks[k], marks[k]}, ys[2] = {t0, t1};
    afsim_figure_line(fig, 2, xs, ys, cols[k], AFSIM_DASHED, 1.5);
    double px = marks[k], py = t1 - 0.03 * (t1 - t0);
    afsim_figure_points(fig, 1, &px, &py, cols[k], syms[k], 2.0);
  }
  return afsim_figure_close(fig, err);
}

/* Time series of A at sites (one panel each, stacked), the symbols of the kymograph. */
static afsim_status series_panel(paper_fig_out *o, const afsim_analysis *a, const char *name, const double *sites,
                                 size_t n, int with_psd, afsim_error *err) {
  char alt[PAPER_TEXT_LEN];
  snprintf(alt, sizeof alt, "Time series of A%s at %zu marked sites (x = %.4g%s%.4g%s%.4g)",
           with_psd ? " and their power spectra" : "", n, sites[0], n > 1 ? ", " : "", n > 1 ? sites[1] : 0,
           n > 2 ? ", " : "", n > 2 ? sites[2] : 0);
  afsim_figure *fig;
  afsim_status st = afsim_figure_open(&fig, paper_panel_path(o, name, alt), with_psd ? 1100 : 700, 260 * (int)n,
                                      with_psd ? 2 : 1, (int)n, err);
  if (st != AFSIM_OK) return st;
  static const afsim_rgb cols[] = {{214, 39, 40}, {31, 119, 180}, {44, 160, 44}, {255, 127, 14}};
  static const char *const symname[] = {"circle", "square", "triangle", "diamond"};
  double *s = malloc(a->nt * sizeof *s);
  size_t nf = a->nt / 2 + 1;
  double *fr = malloc(nf * sizeof *fr), *ps = malloc(nf * sizeof *ps);
  if (!s || !fr || !ps) {
    free(s), free(fr), free(ps);
    afsim_figure_close(fig, NULL);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  for (size_t k = 0; k < n; k++) {
    size_t site;
    if ((st = afsim_nearest_site(a->np, a->length, sites[k], &site, err)) != AFSIM_OK) break;
    afsim_kymograph_column(a->kymo, a->nt, a->np, site, s);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < a->nt; i++) lo = fmin(lo, s[i]), hi = fmax(hi, s[i]);
    double pad = hi > lo ? 0.05 * (hi - lo) : 0.01;
    char title[128];
    snprintf(title, sizeof title, "A at x = %.4g (%s)", sites[k], symname[k % 4]);
    afsim_figure_panel(fig, 0, (int)k, a->t[0], a->t[a->nt - 1], lo - pad, hi + pad, "t", "A", title, 0);
    afsim_figure_line(fig, a->nt, a->t, s, cols[k % 4], AFSIM_SOLID, 1.2);
    if (with_psd) {
      afsim_welch_opts w;
      afsim_welch_defaults(&w);
      afsim_welch_info info;
      if (afsim_psd_welch(s, a->nt, a->dt, &w, fr, ps, &info, err) == AFSIM_OK && info.nfreq > 2) {
        double pmax = 0, pmin = INFINITY;
        for (size_t i = 1; i < info.nfreq; i++)
          if (ps[i] > 0) pmax = fmax(pmax, ps[i]), pmin = fmin(pmin, ps[i]);
        if (!(pmax > 0)) pmax = 1, pmin = 1e-12;
        pmin = fmax(pmin, pmax * 1e-12);
        snprintf(title, sizeof title, "power spectrum at x = %.4g", sites[k]);
        afsim_figure_panel(fig, 1, (int)k, fr[1], fr[info.nfreq - 1], pmin / 2, pmax * 2, "frequency", "PSD",
                           title, AFSIM_AXIS_LOGY);
        afsim_figure_line(fig, info.nfreq - 1, fr + 1, ps + 1, cols[k % 4], AFSIM_SOLID, 1.2);
        char nm[32];
        double peak = 0, pf = NAN;
        for (size_t i = 1; i < info.nfreq; i++)
          if (ps[i] > peak) peak = ps[i], pf = fr[i];
        snprintf(nm, sizeof nm, "site%zu_f_peak", k);
        put(o, nm, pf);
      } else {
        afsim_error_clear(err);
      }
    }
    /* temporal standard deviation at the site (how much it oscillates) */
    double mean = 0, var = 0;
    for (size_t i = 0; i < a->nt; i++) mean += s[i];
    mean /= (double)a->nt;
    for (size_t i = 0; i < a->nt; i++) var += (s[i] - mean) * (s[i] - mean);
    char nm[32];
    snprintf(nm, sizeof nm, "site%zu_std", k);
    put(o, nm, sqrt(var / (double)a->nt));
    snprintf(nm, sizeof nm, "site%zu_mean", k);
    put(o, nm, mean);
  }
  free(s), free(fr), free(ps);
  afsim_status st2 = afsim_figure_close(fig, err);
  return st != AFSIM_OK ? st : st2;
}

/* Sites where A oscillates most and least over the window, and a third oscillating one at least
 * L/6 from the first (the marked sites). */
static void pick_sites(const afsim_analysis *a, double *sites, size_t n) {
  double *sd = calloc(a->np, sizeof *sd);
  if (!sd) return;
  for (size_t j = 0; j < a->np; j++) {
    /* total variation in time: high where A oscillates, low where it is quiet or only drifts */
    double v = 0;
    for (size_t i = 1; i < a->nt; i++) v += fabs(a->kymo[i * a->np + j] - a->kymo[(i - 1) * a->np + j]);
    sd[j] = v;
  }
  size_t jmax = 0, jmin = 0;
  for (size_t j = 1; j < a->np; j++) {
    if (sd[j] > sd[jmax]) jmax = j;
    if (sd[j] < sd[jmin]) jmin = j;
  }
  sites[0] = a->x[jmax];
  if (n > 1) sites[1] = a->x[jmin];
  if (n > 2) {
    /* the most varying site at least L/6 away from the first */
    size_t best = jmax;
    double bv = -1;
    for (size_t j = 0; j < a->np; j++) {
      double d = fabs(a->x[j] - a->x[jmax]);
      d = fmin(d, a->length - d);
      if (d > a->length / 6 && sd[j] > bv) bv = sd[j], best = j;
    }
    sites[2] = a->x[best];
  }
  free(sd);
}

static void put_class(paper_fig_out *o, const char *name, const afsim_analysis *a) {
  put_text(o, name, a->cls.cls, class_name(a->cls.cls));
  char nm[PAPER_NAME_LEN + 16];
  snprintf(nm, sizeof nm, "%.48s_S", name);
  put(o, nm, a->cls.S_paper);
  snprintf(nm, sizeof nm, "%.48s_recurrence", name);
  put(o, nm, a->cls.recurrence);
}

/* A kymograph of a run with its class over a window; the common 1D panel. */
static afsim_status kymo_class(paper_fig_out *o, const char *id, const char *panel, const char *title, double tmin,
                               double tmax, const char *value, afsim_error *err) {
  afsim_analysis a;
  afsim_status st = analyze(id, tmin, tmax, NAN, AFSIM_ANALYZE_CLASSIFY, &a, err);
  if (st != AFSIM_OK) return st;
  put_class(o, value, &a);
  /* draw the whole run, not only the window */
  afsim_analysis w;
  st = analyze(id, 0, INFINITY, NAN, 0, &w, err);
  if (st == AFSIM_OK) {
    char t[256];
    snprintf(t, sizeof t, "%s (afsim: %s)", title, class_name(a.cls.cls));
    st = kymo_panel(o, &w, panel, t, NULL, 0, err);
    afsim_analysis_free(&w);
  }
  afsim_analysis_free(&a);
  return st;
}

static double run_T(const char *id) {
  afsim_config cfg;
  afsim_error e;
  const paper_run_def *r = paper_run_lookup(id);
  return r && paper_run_config(r, 0, &cfg, &e) == AFSIM_OK ? cfg.time.T : NAN;
}

/* the final time this invocation used (quick or not) */
static double used_T(const paper_fig_out *o, const char *id) {
  afsim_config cfg;
  afsim_error e;
  const paper_run_def *r = paper_run_lookup(id);
  return r && paper_run_config(r, o->quick, &cfg, &e) == AFSIM_OK ? cfg.time.T : NAN;
}

/* ---- linear stability ---- */

static void lsa_problem(afsim_lsa_problem *pb, double R, double beta, double Pe) {
  afsim_config cfg;
  afsim_error e;
  afsim_config_defaults(&cfg);
  cfg.model.R = R, cfg.model.beta = beta, cfg.model.Pe = Pe, cfg.model.alpha = 0.1;
  cfg.domain.L = 150;
  afsim_config_finalize(&cfg, &e);
  afsim_lsa_problem_from_config(pb, &cfg);
  afsim_lsa_problem_set_modes(pb, 0, 6, 0, &e);
}

static void draw_boundary(afsim_figure *fig, size_t n, const double *along, const double *at, int transpose) {
  double *bx = malloc(n * sizeof *bx), *by = malloc(n * sizeof *by);
  if (!bx || !by) {
    free(bx), free(by);
    return;
  }
  size_t m = 0;
  for (size_t i = 0; i <= n; i++) {
    if (i < n && isfinite(at[i])) {
      bx[m] = transpose ? at[i] : along[i];
      by[m] = transpose ? along[i] : at[i];
      m++;
    } else {
      if (m >= 2) afsim_figure_line(fig, m, bx, by, AFSIM_BLACK, AFSIM_SOLID, 2);
      m = 0;
    }
  }
  free(bx), free(by);
}

/* Phase diagram panel with the computed boundaries, Eq. 13 (dashed) and optionally Pe = slope R. */
static afsim_status phase_panel(paper_fig_out *o, afsim_lsa_param xp, double x0, double x1, int nx,
                                afsim_lsa_param yp, double y0, double y1, int ny, double R, double beta,
                                double fit_slope, const char *name, const char *title, afsim_lsa_phase **keep,
                                afsim_error *err) {
  afsim_lsa_problem pb;
  lsa_problem(&pb, R, beta, 10);
  afsim_lsa_axis xa = {xp, x0, x1, nx}, ya = {yp, y0, y1, ny};
  afsim_lsa_phase *ph;
  afsim_status st = afsim_lsa_phase_compute(&pb, &xa, &ya, 1, 0, &ph, err);
  if (st != AFSIM_OK) return st;
  char alt[PAPER_TEXT_LEN];
  snprintf(alt, sizeof alt,
           "Phase diagram from linear stability: brown stable, pale blue oscillatory, yellow stationary; %s", title);
  afsim_figure *fig;
  st = afsim_figure_open(&fig, paper_panel_path(o, name, alt), 900, 700, 1, 1, err);
  if (st != AFSIM_OK) {
    afsim_lsa_phase_free(ph);
    return st;
  }
  const char *xl = xp == AFSIM_LSA_R ? "R" : "Pe", *yl = yp == AFSIM_LSA_PE ? "Pe" : "#gb";
  afsim_figure_panel(fig, 0, 0, x0, x1, y0, y1, xl, yl, title, 0);
  double dx = (x1 - x0) / (nx - 1), dy = (y1 - y0) / (ny - 1);
  const afsim_rgb colours[3] = {AFSIM_BROWN, AFSIM_PALEBLUE, AFSIM_YELLOW};
  afsim_figure_classes(fig, ph->nx, ph->ny, ph->cls, x0 - dx / 2, x1 + dx / 2, y0 - dy / 2, y1 + dy / 2, 3, colours);
  draw_boundary(fig, ph->nx, ph->x, ph->col_stable, 0);
  draw_boundary(fig, ph->nx, ph->x, ph->col_oscillatory, 0);
  /* Eq. 13: Pe_c = (16/3)(1.1 + R) (only where Pe is an axis against R) */
  int nl = 4;
  const char *labels[6] = {"stable", "oscillatory", "stationary", "computed boundaries", NULL, NULL};
  afsim_rgb lc[6] = {AFSIM_BROWN, AFSIM_PALEBLUE, AFSIM_YELLOW, AFSIM_BLACK, AFSIM_BLACK, AFSIM_BLACK};
  int ls[6] = {-1, -1, -1, AFSIM_SOLID, AFSIM_DASHED, AFSIM_DOTTED};
  int sym[6] = {AFSIM_SYM_SQUARE, AFSIM_SYM_SQUARE, AFSIM_SYM_SQUARE, -1, -1, -1};
  if (xp == AFSIM_LSA_R && yp == AFSIM_LSA_PE) {
    double ex[2] = {x0, x1}, ey[2] = {16.0 / 3.0 * (1.1 + x0), 16.0 / 3.0 * (1.1 + x1)};
    afsim_figure_line(fig, 2, ex, ey, AFSIM_BLACK, AFSIM_DASHED, 2);
    labels[nl++] = "Eq. (13): Pe_c = (16/3)(1.1 + R)";
    if (isfinite(fit_slope)) {
      double fx[2] = {x0, x1}, fy[2] = {fit_slope * x0, fit_slope * x1};
      afsim_figure_line(fig, 2, fx, fy, AFSIM_BLACK, AFSIM_DOTTED, 2);
      static char lab[64];
      snprintf(lab, sizeof lab, "best fit Pe = %.3g R", fit_slope);
      labels[nl++] = lab;
    }
  }
  afsim_figure_legend_styled(fig, (size_t)nl, labels, lc, sym, ls, AFSIM_LEGEND_AUTO);
  st = afsim_figure_close(fig, err);
  if (keep && st == AFSIM_OK)
    *keep = ph;
  else
    afsim_lsa_phase_free(ph);
  return st;
}

/* ---- Fig. 1 (Pe_R) ---- */

/* The exact boundaries along R (root-finding continuation) with their least-squares lines,
 * Eq. 13 against them over R in [1, 4], and their values at R = 1, 2, 4. fo: the fit of the
 * oscillatory-stationary boundary. */
static afsim_status pe_r_boundaries(paper_fig_out *o, afsim_lsa_fit *fo, afsim_error *err) {
  afsim_lsa_problem pb;
  lsa_problem(&pb, 1, 3, 10);
  afsim_lsa_search s = {AFSIM_LSA_PE, 0, 400, 400, 1e-8};
  size_t nr = o->quick ? 17 : 41;
  double Rv[64];
  afsim_lsa_boundary b[64];
  for (size_t i = 0; i < nr; i++) Rv[i] = 4.0 * (double)i / (double)(nr - 1);
  afsim_lsa_fit fs;
  afsim_status st = afsim_lsa_continue_boundary(&pb, &s, AFSIM_LSA_R, nr, Rv, b, &fs, fo, err);
  if (st != AFSIM_OK) return st;
  put(o, "fit_os_slope_origin", fo->slope_origin);
  {
    double R6[64];
    afsim_lsa_boundary b6[64];
    afsim_lsa_fit fs6, fo6;
    size_t n6 = o->quick ? 25 : 61;
    for (size_t i = 0; i < n6; i++) R6[i] = 6.0 * (double)i / (double)(n6 - 1);
    if (afsim_lsa_continue_boundary(&pb, &s, AFSIM_LSA_R, n6, R6, b6, &fs6, &fo6, err) == AFSIM_OK)
      put(o, "fit_os_slope_origin_R0_6", fo6.slope_origin);
  }
  put(o, "fit_os_slope", fo->slope);
  put(o, "fit_os_intercept", fo->intercept);
  put(o, "fit_su_slope", fs.slope);
  put(o, "fit_su_intercept", fs.intercept);
  /* the exact threshold against Eq. 13 over R in [1, 4]; monotonic growth; oscillatory width */
  double dev = 0, prev = -INFINITY, wprev = -INFINITY;
  int mono = 1, wider = 1;
  for (size_t i = 0; i < nr; i++) {
    double pc = b[i].stable_to_unstable, eq = 16.0 / 3.0 * (1.1 + Rv[i]);
    if (Rv[i] >= 1 - 1e-12) dev = fmax(dev, fabs(pc - eq) / pc);
    if (!(pc > prev)) mono = Rv[i] > 0 ? 0 : mono;
    prev = pc;
    double w = b[i].oscillatory_to_stationary - pc;
    if (Rv[i] > 0.2 && !(w > wprev)) wider = 0;
    if (Rv[i] > 0.2) wprev = w;
  }
  put(o, "eq13_max_rel_dev_R1_4", dev);
  put(o, "pe_c_monotone_in_R", mono);
  put(o, "osc_width_grows_with_R", wider);
  for (size_t i = 0; i < nr; i++)
    if (fabs(Rv[i] - 1) < 1e-9 || fabs(Rv[i] - 4) < 1e-9 || fabs(Rv[i] - 2) < 1e-9) {
      char nm[48];
      snprintf(nm, sizeof nm, "pe_c_R%g", Rv[i]);
      put(o, nm, b[i].stable_to_unstable);
      snprintf(nm, sizeof nm, "pe_os_R%g", Rv[i]);
      put(o, nm, b[i].oscillatory_to_stationary);
      snprintf(nm, sizeof nm, "class_R%g", Rv[i]);
      put(o, nm, b[i].first_unstable_class);
    }
  return AFSIM_OK;
}

/* R -> 0: the exact threshold (discrete modes and continuous k) against Eq. 13 at R = 0 and
 * 8(1+alpha)/3; k_max at Pe = 11.7 from the closed form and from a dense scan of Tr(J(k)). */
static void pe_r_limits(paper_fig_out *o) {
  afsim_lsa_problem p0;
  lsa_problem(&p0, 1e-6, 3, 10);
  afsim_lsa_class c0;
  put(o, "pe_c_R0_discrete", afsim_lsa_pe_onset(&p0, &c0, NULL, NULL));
  afsim_lsa_analytic an;
  afsim_lsa_analytic_eval(&p0.model, 1, &an);
  put(o, "pe_c_R0_continuous", an.pe_trace);
  put(o, "eq13_R0", 16.0 / 3.0 * 1.1);
  afsim_lsa_problem pk;
  lsa_problem(&pk, 1, 3, 11.7);
  afsim_lsa_analytic_eval(&pk.model, 1, &an);
  put(o, "kmax_pe11_7_closed", sqrt(an.k2max));
  double best = -INFINITY, kbest = NAN;
  for (int i = 1; i <= 30000; i++) {
    double k = 3.0 * i / 30000;
    double tr = afsim_lsa_trace(&pk.model, k * k, 1);
    if (tr > best) best = tr, kbest = k;
  }
  put(o, "kmax_pe11_7_numeric", kbest);
  put(o, "trace_f_sum_beta3", an.s);
}

/* The bifurcation diagram's points from the per-value runs of "bif" (nb of them); p, amp and
 * usable (amplitude of a run that oscillates steadily) per point. */
static void bif_points(size_t nb, afsim_bifurcation_result *br, double *p, double *amp, unsigned char *usable) {
  for (size_t i = 0; i < nb; i++) {
    const paper_values *m = paper_run_meta("bif", i);
    afsim_bifurcation_point *q = &br->points[i];
    if (!m) continue;
    q->value = paper_val(m, "value");
    q->amplitude = paper_val(m, "amplitude");
    q->decay = paper_val(m, "decay");
    q->failed = paper_val(m, "run_failed") != 0;
    q->nextrema = (size_t)paper_val(m, "nextrema");
    q->extrema = calloc(q->nextrema + 1, sizeof *q->extrema);
    q->extrema_t = calloc(q->nextrema + 1, sizeof *q->extrema_t);
    for (size_t k = 0; q->extrema && k < q->nextrema; k++) {
      char nm[32];
      snprintf(nm, sizeof nm, "e%zu", k);
      q->extrema[k] = paper_val(m, nm);
    }
    br->site_x = paper_val(m, "site_x");
    br->transient = paper_val(m, "transient");
    p[i] = q->value;
    amp[i] = q->amplitude;
    usable[i] = (unsigned char)(!q->failed && q->decay >= 0.9 && q->decay <= 1.1);
  }
}

/* The Hopf onset (amplitude^2 fit) and the linear threshold; supercritical: amplitude^2 grows
 * linearly from the onset, no oscillating run below it. */
static void hopf_values(paper_fig_out *o, afsim_bifurcation_result *br, size_t nb, const double *p,
                        const double *amp, const unsigned char *usable) {
  afsim_error fit_err;
  br->onset = br->onset_slope = NAN;
  afsim_hopf_onset_fit(p, amp, usable, nb, 1e-4, 4, &br->onset, &br->onset_slope, &br->onset_used, &fit_err);
  afsim_lsa_problem bp;
  afsim_config bc;
  paper_run_config(paper_run_lookup("bif"), o->quick, &bc, &fit_err);
  afsim_lsa_problem_from_config(&bp, &bc);
  afsim_lsa_class lc;
  br->linear_threshold = afsim_lsa_pe_onset(&bp, &lc, NULL, NULL);
  snprintf(br->linear_class, sizeof br->linear_class, "%s", afsim_lsa_class_name(lc));
  br->linear_k = br->linear_frequency = NAN;
  put(o, "hopf_onset", br->onset);
  put(o, "hopf_linear", br->linear_threshold);
  put_text(o, "hopf_linear_class", lc, afsim_lsa_class_name(lc));
  put(o, "hopf_points", (double)br->onset_used);
  double amax = 0;
  size_t nosc = 0, nbelow_osc = 0;
  for (size_t i = 0; i < nb; i++) {
    if (usable[i] && amp[i] > 1e-4) {
      nosc++;
      if (p[i] < br->linear_threshold - 0.05) nbelow_osc++;
    }
    amax = fmax(amax, amp[i]);
  }
  put(o, "hopf_oscillating_values", (double)nosc);
  put(o, "hopf_oscillating_below_linear", (double)nbelow_osc);
  put(o, "hopf_amp_max", amax);
}

/* Inset: the bifurcation diagram from the per-value runs. */
static afsim_status pe_r_inset(paper_fig_out *o, afsim_error *err) {
  size_t nb = paper_run_jobs("bif");
  afsim_bifurcation_result br;
  memset(&br, 0, sizeof br);
  br.points = calloc(nb, sizeof *br.points);
  double *p = malloc(nb * sizeof *p), *amp = malloc(nb * sizeof *amp);
  unsigned char *usable = malloc(nb);
  if (!br.points || !p || !amp || !usable) {
    free(br.points), free(p), free(amp), free(usable);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  br.npoints = nb;
  bif_points(nb, &br, p, amp, usable);
  hopf_values(o, &br, nb, p, amp, usable);
  afsim_status st =
      afsim_bifurcation_plot(&br, "Pe",
                             paper_panel_path(o, "inset_bifurcation",
                                              "Inset: bifurcation diagram, local extrema A_m at the centre against "
                                              "Pe from 11 to 14 (beta = 3, alpha = 0.1, R = 1), with the linear "
                                              "threshold and the Hopf onset fit"),
                             err);
  for (size_t i = 0; i < nb; i++) free(br.points[i].extrema), free(br.points[i].extrema_t);
  free(br.points), free(p), free(amp), free(usable);
  return st;
}

static afsim_status fig_pe_r(paper_fig_out *o, afsim_error *err) {
  afsim_lsa_fit fo;
  afsim_status st = pe_r_boundaries(o, &fo, err);
  if (st != AFSIM_OK) return st;
  pe_r_limits(o);
  /* panel (a) */
  st = phase_panel(o, AFSIM_LSA_R, 0, 4, o->quick ? 41 : 161, AFSIM_LSA_PE, 0, 160, o->quick ? 81 : 321, 1, 3,
                   fo.slope_origin, "a_phase_diagram",
                   "(a) phase diagram in (R, Pe), #ga = 0.1, #gb = 3: stable, oscillatory, stationary", NULL, err);
  if (st != AFSIM_OK || (st = pe_r_inset(o, err)) != AFSIM_OK) return st;
  /* (b-d) kymographs */
  if ((st = kymo_class(o, "pe18", "b_pe18", "(b) Pe = 18: regular pulsatory state", NAN, NAN, "class_pe18", err)))
    return st;
  if ((st = kymo_class(o, "pe35", "c_pe35", "(c) Pe = 35: chimera state", 20, fmin(100, used_T(o, "pe35")),
                       "class_pe35", err)))
    return st;
  if ((st = kymo_class(o, "pe48", "d_pe48", "(d) Pe = 48: spatiotemporal chaos", NAN, NAN, "class_pe48", err)))
    return st;
  paper_note(o, "Exact boundaries: Pe_c(R=1) = %.4g, Pe_os(R=1) = %.4g; least squares through the origin of the "
                "oscillatory-stationary boundary: Pe = %.4g R.",
             paper_val(&o->values, "pe_c_R1"), paper_val(&o->values, "pe_os_R1"), fo.slope_origin);
  return AFSIM_OK;
}

/* ---- Fig. 2 (Pe_beta) ---- */

static afsim_status sweep_points(const char *id, int quick, afsim_sweep_plan **plan, double **table,
                                 afsim_sweep_points *pts, afsim_error *err);

/* A sweep's results aggregated per point and drawn (S against the axes, the classes over the
 * stability diagram) into DIR/cache/TAG*.png; plot_st: how the drawing went. */
typedef struct sweep_fig {
  afsim_sweep_plan *plan;
  double *table;
  afsim_sweep_points pts;
  char prefix[AFSIM_PATH_LEN + 64];
  afsim_status plot_st;
} sweep_fig;

/* The index of a sweep's axis by its key (-1: not an axis). */
static int axis_of(const afsim_sweep_plan *plan, const char *key) {
  for (size_t a = 0; a < plan->naxes; a++)
    if (strcmp(plan->axes[a].name, key) == 0) return (int)a;
  return -1;
}

static afsim_status sweep_fig_open(paper_fig_out *o, const char *id, const char *tag, sweep_fig *sf,
                                   afsim_error *err) {
  afsim_status st = sweep_points(id, o->quick, &sf->plan, &sf->table, &sf->pts, err);
  if (st != AFSIM_OK) return st;
  snprintf(sf->prefix, sizeof sf->prefix, "%s/cache/%s", o->outdir, tag);
  const char *plot[1] = {"S"};
  int written = 0;
  sf->plot_st = afsim_sweep_plot(sf->plan, &sf->pts, sf->prefix, plot, 1, &written, err);
  return AFSIM_OK;
}

/* Free the sweep; if it was drawn, its figure PREFIX<file> becomes the panel `name`. */
static afsim_status sweep_fig_close(paper_fig_out *o, sweep_fig *sf, const char *file, const char *name,
                                    const char *alt, afsim_error *err) {
  afsim_sweep_points_free(&sf->pts);
  free(sf->table);
  afsim_sweep_plan_free(sf->plan);
  if (sf->plot_st != AFSIM_OK) return sf->plot_st;
  char src[AFSIM_PATH_LEN + 96];
  snprintf(src, sizeof src, "%s%s", sf->prefix, file);
  return copy_panel(o, src, name, alt, err);
}


/* (a) the stability diagrams in (Pe, beta) for R = 0.25, 1, 4: oscillatory points with
 * beta < 1, and whether all three classes occur with beta > 1. */
static afsim_status pe_beta_phases(paper_fig_out *o, afsim_error *err) {
  static const double Rs[3] = {0.25, 1, 4};
  static const char *const names[3] = {"a_phase_R0.25", "a_phase_R1", "a_phase_R4"};
  for (int r = 0; r < 3; r++) {
    char title[160];
    snprintf(title, sizeof title, "(a) phase diagram in (Pe, #gb), #ga = 0.1, R = %g", Rs[r]);
    afsim_lsa_phase *ph;
    afsim_status st = phase_panel(o, AFSIM_LSA_PE, 0, 40, o->quick ? 81 : 321, AFSIM_LSA_BETA, 0, 3,
                                  o->quick ? 61 : 161, Rs[r], 3, NAN, names[r], title, &ph, err);
    if (st != AFSIM_OK) return st;
    long osc_low = 0, cls_hi[3] = {0, 0, 0};
    for (size_t j = 0; j < ph->ny; j++)
      for (size_t i = 0; i < ph->nx; i++) {
        int c = ph->cls[j * ph->nx + i];
        if (ph->y[j] < 1 - 1e-9 && c == AFSIM_LSA_OSCILLATORY) osc_low++;
        if (ph->y[j] > 1 + 1e-9 && c >= 0 && c < 3) cls_hi[c]++;
      }
    char nm[48];
    snprintf(nm, sizeof nm, "osc_points_beta_below1_R%g", Rs[r]);
    put(o, nm, (double)osc_low);
    snprintf(nm, sizeof nm, "three_phases_beta_above1_R%g", Rs[r]);
    put(o, nm, cls_hi[0] > 0 && cls_hi[1] > 0 && cls_hi[2] > 0);
    afsim_lsa_phase_free(ph);
  }
  return AFSIM_OK;
}

/* The oscillatory threshold against beta >= 1.3 (R = 1, exact onsets) and f_A + f_I (the
 * trace's only beta dependence) over beta in [0, 3]. */
static void pe_beta_thresholds(paper_fig_out *o) {
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i <= 34; i++) {
    double beta = 1.3 + 1.7 * i / 34;
    afsim_lsa_problem pb;
    lsa_problem(&pb, 1, beta, 10);
    afsim_lsa_class c;
    double pe = afsim_lsa_pe_onset(&pb, &c, NULL, NULL);
    lo = fmin(lo, pe), hi = fmax(hi, pe);
  }
  put(o, "onset_beta1.3_3_min", lo);
  put(o, "onset_beta1.3_3_max", hi);
  double smin = INFINITY, smax = -INFINITY;
  for (double beta = 0; beta <= 3.001; beta += 0.25) {
    afsim_lsa_problem pb;
    lsa_problem(&pb, 1, beta, 10);
    afsim_lsa_analytic an;
    afsim_lsa_analytic_eval(&pb.model, 1, &an);
    smin = fmin(smin, an.s), smax = fmax(smax, an.s);
  }
  put(o, "trace_s_min", smin);
  put(o, "trace_s_max", smax);
}

/* The simulated classes over the phase diagram (the sweep "symbols"): its figure, chimera
 * points (with beta <= 1) and failed runs. */
static afsim_status pe_beta_symbols(paper_fig_out *o, afsim_error *err) {
  sweep_fig sf;
  afsim_status st = sweep_fig_open(o, "symbols", "fig02_symbols_", &sf, err);
  if (st != AFSIM_OK) return st;
  long chim_low = 0, chim = 0, failed = 0;
  int cbeta = axis_of(sf.plan, "model.beta");
  for (size_t pnt = 0; pnt < sf.pts.npoints; pnt++) {
    size_t idx[AFSIM_SWEEP_MAX_AXES];
    long seed;
    afsim_sweep_run_coords(sf.plan, pnt * (size_t)sf.plan->seeds, idx, &seed);
    double beta = cbeta >= 0 ? sf.plan->axes[cbeta].values[idx[cbeta]] : NAN;
    if (sf.pts.class_mode[pnt] == AFSIM_CLASS_CHIMERA) {
      chim++;
      if (beta <= 1) chim_low++;
    }
    failed += sf.pts.failed[pnt];
  }
  put(o, "sim_chimera_points", (double)chim);
  put(o, "sim_chimera_points_beta_le1", (double)chim_low);
  put(o, "sim_failed_runs", (double)failed);
  return sweep_fig_close(o, &sf, "classes.png", "a_symbols",
                         "(a) simulated patterns over the (Pe, beta) phase diagram, R = 1: circle homogeneous, square "
                         "stationary, triangle pulsatory, diamond chimera, star merging-emerging, cross chaotic; grey "
                         "dots failed runs",
                         err);
}

static afsim_status fig_pe_beta(paper_fig_out *o, afsim_error *err) {
  afsim_status st = pe_beta_phases(o, err);
  if (st != AFSIM_OK) return st;
  pe_beta_thresholds(o);
  if ((st = pe_beta_symbols(o, err)) != AFSIM_OK) return st;
  if ((st = kymo_class(o, "b05pe5", "b_beta0.5_pe5", "(b) #gb = 0.5, Pe = 5: stationary patterns", NAN, NAN,
                       "class_b05pe5", err)))
    return st;
  if ((st = kymo_class(o, "b175pe14", "c_beta1.75_pe14", "(c) #gb = 1.75, Pe = 14: pulsatory pattern", NAN, NAN,
                       "class_b175pe14", err)))
    return st;
  if ((st = kymo_class(o, "b175pe17", "d_beta1.75_pe17", "(d) #gb = 1.75, Pe = 17", NAN, NAN, "class_b175pe17",
                       err)))
    return st;
  paper_note(o, "The stability diagrams are drawn for R = 0.25, 1 and 4 (the text: 'for different values of R'); "
                "the symbols come from %s simulations.",
             o->quick ? "the quick sweep's" : "54");
  return AFSIM_OK;
}

/* ---- Fig. 3 (dispersion) ---- */

static afsim_status fig_dispersion(paper_fig_out *o, afsim_error *err) {
  static const double pe[9] = {9, 12, 15, 6, 6, 6, 13, 17, 20};
  static const double be[9] = {1.2, 1.2, 1.2, 1.1, 0.9, 0.7, 1.2, 1.2, 1.2};
  afsim_lsa_problem pbs[9];
  char titles[9][64];
  const char *tp[9];
  for (int i = 0; i < 9; i++) {
    lsa_problem(&pbs[i], 1, be[i], pe[i]);
    afsim_error e;
    afsim_lsa_problem_set_modes(&pbs[i], 0, 3, 0, &e);
    afsim_lsa_point pt;
    afsim_lsa_classify(&pbs[i], &pt);
    snprintf(titles[i], sizeof titles[i], "Pe = %g, #gb = %g: %s", pe[i], be[i], afsim_lsa_class_name(pt.cls));
    tp[i] = titles[i];
    char nm[32];
    snprintf(nm, sizeof nm, "class_%d", i);
    put_text(o, nm, pt.cls, afsim_lsa_class_name(pt.cls));
  }
  return afsim_lsa_dispersion_plot(9, pbs, tp, 3,
                                   paper_panel_path(o, "dispersion",
                                                    "Dispersion curves: real (blue) and imaginary (red) part of the "
                                                    "leading eigenvalue against k; rows: Pe = 9, 12, 15 at beta = 1.2; "
                                                    "beta = 1.1, 0.9, 0.7 at Pe = 6; Pe = 13, 17, 20 at beta = 1.2"),
                                   err);
}

/* ---- Fig. 4 (attractors) ---- */

static afsim_status analysis_panels(paper_fig_out *o, const char *id, double tmin, const char *tag, const char *rowname,
                                    unsigned extra, afsim_error *err) {
  afsim_analysis a;
  afsim_status st = analyze(id, tmin, NAN, NAN, AFSIM_ANALYZE_CLASSIFY | AFSIM_ANALYZE_PSD | extra, &a, err);
  if (st != AFSIM_OK) return st;
  char prefix[AFSIM_PATH_LEN + 64];
  snprintf(prefix, sizeof prefix, "%s/cache/fig%02d_%s", o->outdir, o->number, tag);
  st = afsim_analysis_plot(&a, prefix, err);
  char nm[64];
  snprintf(nm, sizeof nm, "class_%s", tag);
  put_class(o, nm, &a);
  snprintf(nm, sizeof nm, "psd_f_peak_%s", tag);
  put(o, nm, a.peak_frequency);
  afsim_analysis_free(&a);
  if (st != AFSIM_OK) return st;
  static const char *const parts[][2] = {{"kymograph", "kymograph of A"},
                                         {"attractor", "attractor in the A-I plane at a site"},
                                         {"snapshot", "spatial profile (snapshot) of A and I"},
                                         {"psd", "power spectrum of A at a site, and the spatial spectrum"}};
  for (size_t k = 0; k < 4; k++) {
    char src[AFSIM_PATH_LEN + 128], name[64], alt[PAPER_TEXT_LEN];
    snprintf(src, sizeof src, "%s_%s.png", prefix, parts[k][0]);
    snprintf(name, sizeof name, "%s_%s", tag, parts[k][0]);
    snprintf(alt, sizeof alt, "%s: %s", rowname, parts[k][1]);
    if (exists(src) && (st = copy_panel(o, src, name, alt, err)) != AFSIM_OK) return st;
  }
  return AFSIM_OK;
}

static afsim_status fig_attractors(paper_fig_out *o, afsim_error *err) {
  afsim_status st = analysis_panels(o, "b15pe13", NAN, "top", "(a-d) Pe = 13, beta = 1.5", 0, err);
  if (st == AFSIM_OK) st = analysis_panels(o, "pe48", NAN, "bottom", "(e-h) Pe = 48, beta = 3", 0, err);
  return st;
}

/* ---- Fig. 5 (pe_increasing) ---- */

static afsim_status fig_pe_increasing(paper_fig_out *o, afsim_error *err) {
  static const char *const ids[4] = {"pe27", "pe35", "pe39", "pe48"};
  static const char *const tt[4] = {"(a) Pe = 27", "(b) Pe = 35", "(c) Pe = 39", "(d) Pe = 48"};
  for (int i = 0; i < 4; i++) {
    char panel[32], val[32];
    snprintf(panel, sizeof panel, "%c_%s", 'a' + i, ids[i]);
    snprintf(val, sizeof val, "class_%s", ids[i]);
    afsim_status st = kymo_class(o, ids[i], panel, tt[i], NAN, NAN, val, err);
    if (st != AFSIM_OK) return st;
    /* early window (the transient chimera) */
    afsim_analysis a;
    double T = used_T(o, ids[i]);
    if ((st = analyze(ids[i], fmin(20, T / 4), fmin(100, T), NAN, AFSIM_ANALYZE_CLASSIFY, &a, err)) != AFSIM_OK)
      return st;
    snprintf(val, sizeof val, "early_class_%s", ids[i]);
    put_class(o, val, &a);
    afsim_analysis_free(&a);
  }
  /* the paper's grid dx = L/512 at Pe = 35 (no dealiasing): does the run stay resolved? */
  const paper_values *m = paper_run_meta("pe35_n512", 0);
  if (m) {
    const paper_value *fv = paper_values_get(m, "failed");
    put_text(o, "n512_failed", fv ? fv->x : NAN, fv ? fv->text : "");
    put(o, "n512_tail", paper_val(m, "tail_fraction_max"));
    put(o, "n512_t_end", paper_val(m, "t_end"));
  }
  const paper_values *m2 = paper_run_meta("pe35", 0);
  if (m2) put(o, "n1024_tail", paper_val(m2, "tail_fraction_max"));
  return AFSIM_OK;
}

/* ---- Fig. 6 (2regime) ---- */

static afsim_status fig_2regime(paper_fig_out *o, afsim_error *err) {
  afsim_analysis a;
  double T = used_T(o, "b12pe13");
  afsim_status st = analyze("b12pe13", T / 2, NAN, NAN, AFSIM_ANALYZE_CLASSIFY | AFSIM_ANALYZE_INCOHERENCE, &a, err);
  if (st != AFSIM_OK) return st;
  put_class(o, "class", &a);
  double sites[2];
  pick_sites(&a, sites, 2);
  double mlo = INFINITY, mhi = -INFINITY;
  for (size_t j = 0; j < a.np; j++) mlo = fmin(mlo, a.mu[j]), mhi = fmax(mhi, a.mu[j]);
  put(o, "mu_min", mlo);
  put(o, "mu_max", mhi);
  put(o, "S_paper", a.S_paper);
  if ((st = kymo_panel(o, &a, "a_kymograph", "(a) #gb = 1.2, Pe = 13: two-regime chimera", sites, 2, err)) ||
      (st = series_panel(o, &a, "bc_series", sites, 2, 0, err))) {
    afsim_analysis_free(&a);
    return st;
  }
  /* (d) local mean */
  afsim_figure *fig;
  st = afsim_figure_open(&fig,
                         paper_panel_path(o, "d_local_mean",
                                          "(d) local mean mu of A at each site: distinct values in the two domains"),
                         760, 420, 1, 1, err);
  if (st == AFSIM_OK) {
    double pad = mhi > mlo ? 0.05 * (mhi - mlo) : 0.01;
    afsim_figure_panel(fig, 0, 0, 0, a.length, mlo - pad, mhi + pad, "x", "#gm", "(d) local mean #gm(x)", 0);
    afsim_figure_line(fig, a.np, a.x, a.mu, AFSIM_BLUE, AFSIM_SOLID, 1.5);
    st = afsim_figure_close(fig, err);
  }
  afsim_analysis_free(&a);
  return st;
}

/* ---- Fig. 7 (3_regime_chimera) ---- */

static afsim_status fig_3regime(paper_fig_out *o, afsim_error *err) {
  double T = used_T(o, "pe32");
  afsim_analysis a;
  afsim_status st = analyze("pe32", 0, T, NAN, AFSIM_ANALYZE_CLASSIFY, &a, err);
  if (st != AFSIM_OK) return st;
  put_class(o, "class_whole", &a);
  double sites[3];
  pick_sites(&a, sites, 3);
  char title[160];
  snprintf(title, sizeof title, "Pe = 32, #gb = 3: three-regime transient chimera, t from 0 to %.4g", T);
  if ((st = kymo_panel(o, &a, "kymograph", title, sites, 3, err)) ||
      (st = series_panel(o, &a, "sides_series_psd", sites, 3, 1, err))) {
    afsim_analysis_free(&a);
    return st;
  }
  afsim_analysis_free(&a);
  /* the asymptotic state: the last fifth */
  if ((st = analyze("pe32", 0.8 * T, T, NAN, AFSIM_ANALYZE_CLASSIFY, &a, err)) != AFSIM_OK) return st;
  put_class(o, "class_late", &a);
  afsim_analysis_free(&a);
  if ((st = analyze("pe32", 0.1 * T, 0.6 * T, NAN, AFSIM_ANALYZE_CLASSIFY, &a, err)) != AFSIM_OK) return st;
  put_class(o, "class_early", &a);
  afsim_analysis_free(&a);
  return AFSIM_OK;
}

/* ---- Fig. 8 (robust_chimera) ---- */

static afsim_status fig_robust(paper_fig_out *o, afsim_error *err) {
  double T = used_T(o, "b2pe21"), t0 = T * 400.0 / 1100.0;
  int chimera_all = 1;
  for (int w = 0; w < 4; w++) {
    double a0 = t0 + (T - t0) * w / 4, a1 = t0 + (T - t0) * (w + 1) / 4;
    afsim_analysis a;
    afsim_status st = analyze("b2pe21", a0, a1, NAN, AFSIM_ANALYZE_CLASSIFY, &a, err);
    if (st != AFSIM_OK) return st;
    char nm[32], title[160];
    snprintf(nm, sizeof nm, "class_w%d", w);
    put_class(o, nm, &a);
    if (a.cls.cls != AFSIM_CLASS_CHIMERA) chimera_all = 0;
    snprintf(nm, sizeof nm, "window%d", w + 1);
    snprintf(title, sizeof title, "Pe = 21, #gb = 2: t from %.4g to %.4g (afsim: %s)", a0, a1, class_name(a.cls.cls));
    st = kymo_panel(o, &a, nm, title, NULL, 0, err);
    afsim_analysis_free(&a);
    if (st != AFSIM_OK) return st;
  }
  put(o, "chimera_all_windows", chimera_all);
  return AFSIM_OK;
}

/* ---- sweeps ---- */

static afsim_status sweep_points(const char *id, int quick, afsim_sweep_plan **plan, double **table,
                                 afsim_sweep_points *pts, afsim_error *err) {
  size_t n = paper_run_jobs(id);
  /* the plan again (as the runs were executed) */
  afsim_status st = paper_run_sweep_plan(paper_run_lookup(id), quick, plan, err);
  if (st != AFSIM_OK) return st;
  if ((*plan)->nruns != n) {
    size_t planned = (*plan)->nruns;
    afsim_sweep_plan_free(*plan);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "sweep %s: %zu runs, %zu cached", id, planned, n);
  }
  *table = malloc(n * (*plan)->ncols * sizeof **table);
  if (!*table) {
    afsim_sweep_plan_free(*plan);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  for (size_t i = 0; i < n; i++) {
    const paper_values *m = paper_run_meta(id, i);
    for (size_t c = 0; c < (*plan)->ncols; c++) (*table)[i * (*plan)->ncols + c] = m ? paper_val(m, (*plan)->columns[c]) : NAN;
  }
  st = afsim_sweep_aggregate(*plan, *table, pts, err);
  if (st != AFSIM_OK) {
    free(*table);
    afsim_sweep_plan_free(*plan);
  }
  return st;
}

/* ---- Fig. 9 (incoherence) ---- */

static afsim_status fig_incoherence(paper_fig_out *o, afsim_error *err) {
  sweep_fig sf;
  afsim_status st = sweep_fig_open(o, "s_vs_pe", "fig09_", &sf, err);
  if (st != AFSIM_OK) return st;
  const afsim_sweep_plan *plan = sf.plan;
  const afsim_sweep_points pts = sf.pts;
  /* S per (R, Pe): the claims' numbers */
  int cs = -1;
  for (size_t k = 0; k < pts.nstats; k++)
    if (strcmp(plan->columns[pts.stat_col[k]], "S") == 0) cs = (int)k;
  int ar = axis_of(plan, "model.R"), ap = axis_of(plan, "model.Pe");
  double s_r025_max = 0, s_r1_below11 = 0, s_r1_12_15 = 0, s_r1_above15_min = INFINITY, s_r1_above15_max = 0;
  long n_above = 0, n_chim_above = 0;
  for (size_t pnt = 0; pnt < pts.npoints && cs >= 0 && ar >= 0 && ap >= 0; pnt++) {
    size_t idx[AFSIM_SWEEP_MAX_AXES];
    long seed;
    afsim_sweep_run_coords(plan, pnt * (size_t)plan->seeds, idx, &seed);
    double R = plan->axes[ar].values[idx[ar]], Pe = plan->axes[ap].values[idx[ap]];
    double S = pts.mean[pnt * pts.nstats + (size_t)cs];
    char nm[48];
    snprintf(nm, sizeof nm, "S_R%g_Pe%g", R, Pe);
    put(o, nm, S);
    if (!isfinite(S)) continue;
    if (fabs(R - 0.25) < 1e-9) s_r025_max = fmax(s_r025_max, S);
    if (fabs(R - 1) < 1e-9) {
      if (Pe <= 11) s_r1_below11 = fmax(s_r1_below11, S);
      else if (Pe <= 15) s_r1_12_15 = fmax(s_r1_12_15, S);
      else {
        s_r1_above15_min = fmin(s_r1_above15_min, S), s_r1_above15_max = fmax(s_r1_above15_max, S);
        n_above++;
        if (S > 0 && S < 1) n_chim_above++;
      }
    }
  }
  put(o, "S_R0.25_max", s_r025_max);
  put(o, "S_R1_Pe_le11_max", s_r1_below11);
  put(o, "S_R1_Pe12_15_max", s_r1_12_15);
  put(o, "S_R1_Pe_gt15_min", s_r1_above15_min);
  put(o, "S_R1_Pe_gt15_max", s_r1_above15_max);
  put(o, "S_R1_Pe_gt15_fraction_in_0_1", n_above ? (double)n_chim_above / (double)n_above : NAN);
  long failed = 0;
  for (size_t pnt = 0; pnt < pts.npoints; pnt++) failed += pts.failed[pnt];
  put(o, "failed_runs", (double)failed);
  return sweep_fig_close(o, &sf, "S.png", "S_vs_Pe",
                         "Strength of incoherence S against Pe, beta = 2, alpha = 0.1, for R = 1 and R = 0.25 (mean "
                         "over seeds, one standard deviation as bars)",
                         err);
}

/* ---- Fig. 10 (merge) ---- */

static afsim_status fig_merge(paper_fig_out *o, afsim_error *err) {
  double T = used_T(o, "b12pe20");
  double ta = o->quick ? T - 8 : 190, tb = o->quick ? T - 4 : 194;
  afsim_analysis a;
  afsim_status st = analyze("b12pe20", T / 2, T, NAN, AFSIM_ANALYZE_CLASSIFY | AFSIM_ANALYZE_PEAKS, &a, err);
  if (st != AFSIM_OK) return st;
  put_class(o, "class", &a);
  put(o, "merging", (double)a.peaks.merging);
  put(o, "emerging", (double)a.peaks.emerging);
  afsim_analysis_free(&a);
  afsim_analysis w;
  if ((st = analyze("b12pe20", 0, INFINITY, NAN, 0, &w, err)) != AFSIM_OK) return st;
  st = kymo_panel(o, &w, "a_kymograph", "(a) Pe = 20, #gb = 1.2: merging-emerging dynamics", NULL, 0, err);
  for (int k = 0; k < 2 && st == AFSIM_OK; k++) {
    double tt = k ? tb : ta;
    size_t row = 0;
    for (size_t i = 0; i < w.nt; i++)
      if (fabs(w.t[i] - tt) < fabs(w.t[row] - tt)) row = i;
    char name[32], alt[160], title[96];
    snprintf(name, sizeof name, "%c_profile", k ? 'c' : 'b');
    snprintf(alt, sizeof alt, "(%c) spatial profile of A at t = %.4g", k ? 'c' : 'b', w.t[row]);
    snprintf(title, sizeof title, "(%c) A(x) at t = %.4g", k ? 'c' : 'b', w.t[row]);
    afsim_figure *fig;
    if ((st = afsim_figure_open(&fig, paper_panel_path(o, name, alt), 760, 380, 1, 1, err)) != AFSIM_OK) break;
    const double *z = w.kymo + row * w.np;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t j = 0; j < w.np; j++) lo = fmin(lo, z[j]), hi = fmax(hi, z[j]);
    double pad = hi > lo ? 0.05 * (hi - lo) : 0.01;
    afsim_figure_panel(fig, 0, 0, 0, w.length, lo - pad, hi + pad, "x", "A", title, 0);
    afsim_figure_line(fig, w.np, w.x, z, AFSIM_BLUE, AFSIM_SOLID, 1.5);
    st = afsim_figure_close(fig, err);
  }
  afsim_analysis_free(&w);
  afsim_lsa_problem pb;
  lsa_problem(&pb, 1, 1.2, 20);
  afsim_lsa_point pt;
  afsim_lsa_classify(&pb, &pt);
  put_text(o, "lsa_class", pt.cls, afsim_lsa_class_name(pt.cls));
  return st;
}

/* ---- 2D (Figs. 11-13) ---- */

static afsim_status snapshots(paper_fig_out *o, const char *id, const char *name, const char *alt, afsim_error *err) {
  afsim_config cfg;
  afsim_status st = paper_run_config(paper_run_lookup(id), o->quick, &cfg, err);
  if (st != AFSIM_OK) return st;
  double times[AFSIM_MAX_SNAPSHOTS];
  size_t n;
  if ((st = afsim_snapshot_times(cfg.output.snapshots, times, AFSIM_MAX_SNAPSHOTS, &n, err)) != AFSIM_OK) return st;
  const paper_values *m = paper_run_meta(id, 0);
  if (m && paper_val(m, "failed") != 0)
    return afsim_error_set(err, AFSIM_ERR_RUN, "run %s failed: %s", id, paper_values_get(m, "failed")->text);
  return afsim_plot_snapshots(paper_run_file(id), paper_panel_path(o, name, alt), times, n, err);
}

static afsim_status fig_2d_pulsatory(paper_fig_out *o, afsim_error *err) {
  afsim_status st = snapshots(o, "c2d_central", "top_central",
                              "Top row: heat maps of A at five times, perturbation at one central site (Pe = 40)", err);
  if (st == AFSIM_OK)
    st = snapshots(o, "c2d_two", "bottom_two_sites",
                   "Bottom row: heat maps of A at five times, perturbations at two random sites (Pe = 40)", err);
  for (int k = 0; k < 2 && st == AFSIM_OK; k++) {
    afsim_analysis a;
    const char *id = k ? "c2d_two" : "c2d_central";
    if ((st = analyze(id, NAN, NAN, NAN, AFSIM_ANALYZE_CLASSIFY, &a, err)) != AFSIM_OK) break;
    put_class(o, k ? "class_two" : "class_central", &a);
    afsim_analysis_free(&a);
  }
  return st;
}

/* the ratio of the spread of A along y to that along x at the last sample (bands: small) */
static afsim_status band_ratio(const char *id, double *ratio, afsim_error *err) {
  afsim_runreader *r;
  afsim_status st = afsim_runreader_open(&r, paper_run_file(id), err);
  if (st != AFSIM_OK) return st;
  int nx, ny;
  afsim_runreader_shape(r, &nx, &ny);
  long nt = afsim_runreader_nt(r);
  double *A = malloc((size_t)nx * (size_t)ny * sizeof *A);
  if (!A) {
    afsim_runreader_close(r);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  st = afsim_runreader_fields(r, "A", nt - 1, 1, A, err);
  if (st == AFSIM_OK) {
    /* var over y within columns, averaged; var over x of the column means */
    double vy = 0, mean_all = 0;
    double *cm = calloc((size_t)nx, sizeof *cm);
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) cm[i] += A[(size_t)j * nx + i] / ny;
    for (int i = 0; i < nx; i++) mean_all += cm[i] / nx;
    double vx = 0;
    for (int i = 0; i < nx; i++) vx += (cm[i] - mean_all) * (cm[i] - mean_all) / nx;
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < nx; i++) {
        double d = A[(size_t)j * nx + i] - cm[i];
        vy += d * d / ((double)nx * ny);
      }
    *ratio = vx > 0 ? sqrt(vy / vx) : NAN;
    free(cm);
  }
  free(A);
  afsim_runreader_close(r);
  return st;
}

static afsim_status fig_band(paper_fig_out *o, afsim_error *err) {
  afsim_status st = snapshots(o, "c2d_band", "snapshots",
                              "Heat maps of A in the 20 x 5 rectangle at four times: pulsatory bands", err);
  double ratio = NAN;
  if (st == AFSIM_OK) st = band_ratio("c2d_band", &ratio, err);
  put(o, "y_over_x_spread", ratio);
  if (st == AFSIM_OK) {
    afsim_analysis a;
    if ((st = analyze("c2d_band", NAN, NAN, NAN, AFSIM_ANALYZE_CLASSIFY, &a, err)) == AFSIM_OK) {
      put_class(o, "class", &a);
      afsim_analysis_free(&a);
    }
  }
  return st;
}

static afsim_status fig_2d_chimera(paper_fig_out *o, afsim_error *err) {
  static const char *const ids[2] = {"c2d_pe80", "c2d_pe50"};
  static const char *const alts[2] = {
      "Left: Pe = 80, Lx = Ly = 5: kymograph of the horizontal section with time series at two marked points",
      "Right: Pe = 50, Lx = Ly = 15: kymograph of the horizontal section with time series at two marked points"};
  for (int k = 0; k < 2; k++) {
    afsim_config cfg;
    afsim_status st = paper_run_config(paper_run_lookup(ids[k]), o->quick, &cfg, err);
    if (st != AFSIM_OK) return st;
    const paper_values *m = paper_run_meta(ids[k], 0);
    if (m && paper_val(m, "failed") != 0)
      return afsim_error_set(err, AFSIM_ERR_RUN, "run %s failed: %s", ids[k], paper_values_get(m, "failed")->text);
    double chosen[2];
    st = afsim_plot_section(paper_run_file(ids[k]), paper_panel_path(o, k ? "right_pe50" : "left_pe80", alts[k]),
                            cfg.output.section_y, NULL, chosen, err);
    if (st != AFSIM_OK) return st;
    afsim_analysis a;
    if ((st = analyze(ids[k], NAN, NAN, NAN, AFSIM_ANALYZE_CLASSIFY, &a, err)) != AFSIM_OK) return st;
    char nm[48];
    snprintf(nm, sizeof nm, "class_%s", ids[k]);
    put_class(o, nm, &a);
    /* temporal std at the two chosen points */
    double sd[2];
    for (int q = 0; q < 2; q++) {
      size_t site;
      afsim_nearest_site(a.np, a.length, chosen[q], &site, err);
      double mean = 0, var = 0;
      for (size_t i = 0; i < a.nt; i++) mean += a.kymo[i * a.np + site] / (double)a.nt;
      for (size_t i = 0; i < a.nt; i++) var += pow(a.kymo[i * a.np + site] - mean, 2) / (double)a.nt;
      sd[q] = sqrt(var);
    }
    snprintf(nm, sizeof nm, "std_ratio_%s", ids[k]);
    put(o, nm, sd[1] > 0 ? sd[0] / sd[1] : INFINITY);
    afsim_analysis_free(&a);
  }
  return AFSIM_OK;
}

/* ---- Appendix: Galerkin and SVD (Figs. 14-17) ---- */

static afsim_status galerkin_panel(paper_fig_out *o, const char *id, const char *part, const char *name,
                                   const char *alt, afsim_error *err) {
  const char *base = paper_run_base(id);
  if (!base) return afsim_error_set(err, AFSIM_ERR_INPUT, "run %s not available", id);
  char src[AFSIM_PATH_LEN + 64];
  snprintf(src, sizeof src, "%s_%s.png", base, part);
  return copy_panel(o, src, name, alt, err);
}

static void put_regime(paper_fig_out *o, const char *id) {
  const paper_values *m = paper_run_meta(id, 0);
  if (!m) return;
  char nm[64];
  const paper_value *rg = paper_values_get(m, "regime");
  snprintf(nm, sizeof nm, "regime_%s", id);
  put_text(o, nm, rg ? rg->x : NAN, rg ? rg->text : "");
  snprintf(nm, sizeof nm, "Amin_%s", id);
  put(o, nm, paper_val(m, "A_min"));
  snprintf(nm, sizeof nm, "Amax_%s", id);
  put(o, nm, paper_val(m, "A_max"));
}

/* The printed two-mode equations against the exact projection: largest relative difference
 * of the right-hand sides over a few states (Pe = 40, beta = 1.75, L = 50). */
static afsim_status printed_vs_projected(paper_fig_out *o, afsim_error *err) {
  afsim_config cfg;
  afsim_status st = paper_run_config(paper_run_lookup("g2_pe40_paper"), o->quick, &cfg, err);
  if (st != AFSIM_OK) return st;
  afsim_galerkin *gp, *gx;
  if ((st = afsim_galerkin_create(&gp, &cfg.model, cfg.domain.L, 2, AFSIM_GALERKIN_PAPER, 0, err)) != AFSIM_OK)
    return st;
  if ((st = afsim_galerkin_create(&gx, &cfg.model, cfg.domain.L, 2, AFSIM_GALERKIN_PROJECTED, 0, err)) != AFSIM_OK) {
    afsim_galerkin_free(gp);
    return st;
  }
  double worst = 0, worst_lin = 0;
  static const double states[3][4] = {{0.01, 0, 0, 0}, {0.1, 0.05, -0.02, 0.03}, {0.3, -0.2, 0.1, 0.15}};
  for (int k = 0; k < 3 && st == AFSIM_OK; k++) {
    double fp[4], fx[4], num = 0, den = 0;
    if ((st = afsim_galerkin_rhs(gp, 0, states[k], fp, err)) != AFSIM_OK) break;
    if ((st = afsim_galerkin_rhs(gx, 0, states[k], fx, err)) != AFSIM_OK) break;
    for (int i = 0; i < 4; i++) num = fmax(num, fabs(fp[i] - fx[i])), den = fmax(den, fabs(fx[i]));
    if (k == 0) worst_lin = den > 0 ? num / den : 0;
    worst = fmax(worst, den > 0 ? num / den : 0);
  }
  afsim_galerkin_free(gp);
  afsim_galerkin_free(gx);
  put(o, "printed_vs_projected_rel", worst);
  put(o, "printed_vs_projected_rel_small", worst_lin);
  return st;
}

static afsim_status fig_merge11(paper_fig_out *o, afsim_error *err) {
  static const int pes[5] = {20, 40, 50, 58, 68};
  afsim_status st0 = printed_vs_projected(o, err);
  if (st0 != AFSIM_OK) return st0;
  for (int v = 0; v < 2; v++)
    for (int i = 0; i < 5; i++) {
      char id[32], name[64], alt[PAPER_TEXT_LEN];
      snprintf(id, sizeof id, "g2_pe%d_%s", pes[i], v ? "proj" : "paper");
      put_regime(o, id);
      const char *vn = v ? "the exact projection (corrected)" : "the printed equations";
      snprintf(name, sizeof name, "%s_pe%d_timeseries", v ? "corrected" : "printed", pes[i]);
      snprintf(alt, sizeof alt, "Two modes, %s, Pe = %d: time series of the amplitudes (A_2 as the paper's upper row)",
               vn, pes[i]);
      afsim_status st = galerkin_panel(o, id, "timeseries", name, alt, err);
      if (st != AFSIM_OK) return st;
      snprintf(name, sizeof name, "%s_pe%d_phase", v ? "corrected" : "printed", pes[i]);
      snprintf(alt, sizeof alt, "Two modes, %s, Pe = %d: phase portrait A_2 against I_2", vn, pes[i]);
      if ((st = galerkin_panel(o, id, "phase", name, alt, err)) != AFSIM_OK) return st;
    }
  return AFSIM_OK;
}

static afsim_status fig_merge0(paper_fig_out *o, afsim_error *err) {
  static const char *const ids[6] = {"g15a_paper", "g15a_proj", "g15b_paper", "g15b_proj", "g3_pe11", "g3_pe12"};
  static const char *const alts[6] = {
      "(a) printed two-mode equations, Pe = 27, beta = 3, L = 50: kymograph of A_p",
      "(a) corrected (exact projection) two-mode model, Pe = 27, beta = 3, L = 50: kymograph of A_p",
      "(b) printed two-mode equations, Pe = 33, beta = 3, L = 50: kymograph of A_p",
      "(b) corrected two-mode model, Pe = 33, beta = 3, L = 50: kymograph of A_p",
      "(c) three-mode model, Pe = 11, beta = 2, L = 25: kymograph of A_p",
      "(d) three-mode model, Pe = 12, beta = 2, L = 40: kymograph of A_p"};
  for (int i = 0; i < 6; i++) {
    put_regime(o, ids[i]);
    afsim_status st = galerkin_panel(o, ids[i], "kymograph", ids[i], alts[i], err);
    if (st != AFSIM_OK) return st;
  }
  return AFSIM_OK;
}

static afsim_status svd_row(paper_fig_out *o, const char *id, const char *tag, const char *rowname, afsim_error *err) {
  double T = used_T(o, id);
  afsim_analysis a;
  afsim_status st = analyze(id, T / 2, T, NAN, AFSIM_ANALYZE_SVD | AFSIM_ANALYZE_CLASSIFY, &a, err);
  if (st != AFSIM_OK) return st;
  char nm[64];
  snprintf(nm, sizeof nm, "Y1_%s", tag);
  put(o, nm, a.svd[0].energy[0]);
  double y3 = 0;
  for (size_t j = 0; j < 3 && j < a.svd[0].rank; j++) y3 += a.svd[0].energy[j];
  snprintf(nm, sizeof nm, "Y123_%s", tag);
  put(o, nm, y3);
  double y3c = 0;
  for (size_t j = 0; j < 3 && j < a.svd[1].rank; j++) y3c += a.svd[1].energy[j];
  snprintf(nm, sizeof nm, "Y123_centered_%s", tag);
  put(o, nm, y3c);
  snprintf(nm, sizeof nm, "modes99_centered_%s", tag);
  put(o, nm, (double)a.svd[1].modes_99);
  snprintf(nm, sizeof nm, "modes99_%s", tag);
  put(o, nm, (double)a.svd[0].modes_99);
  snprintf(nm, sizeof nm, "class_%s", tag);
  put_class(o, nm, &a);
  char prefix[AFSIM_PATH_LEN + 64];
  snprintf(prefix, sizeof prefix, "%s/cache/fig16_%s", o->outdir, tag);
  st = afsim_analysis_plot(&a, prefix, err);
  afsim_analysis_free(&a);
  if (st != AFSIM_OK) return st;
  char src[AFSIM_PATH_LEN + 96], alt[PAPER_TEXT_LEN], name[64];
  snprintf(src, sizeof src, "%s_svd_raw.png", prefix);
  snprintf(alt, sizeof alt, "%s: reconstruction from the first 3 SVD modes, the spatial modes phi_1..3 and the energies Y_j", rowname);
  snprintf(name, sizeof name, "%s_svd", tag);
  return copy_panel(o, src, name, alt, err);
}

static afsim_status fig_merge1(paper_fig_out *o, afsim_error *err) {
  afsim_status st = svd_row(o, "b12pe13", "pe13_beta1.2", "(a-e) Pe = 13, beta = 1.2", err);
  if (st == AFSIM_OK) st = svd_row(o, "b3pe15", "pe15_beta3", "(f-j) Pe = 15, beta = 3", err);
  if (st == AFSIM_OK)
    st = svd_row(o, "b12pe18", "pe18_beta1.2", "(text) Pe = 18, beta = 1.2, the spatio-temporal chaos of Appendix B",
                 err);
  return st;
}

static afsim_status fig_merge28(paper_fig_out *o, afsim_error *err) {
  put_regime(o, "g3_pe11");
  return galerkin_panel(o, "g3_pe11", "attractor", "attractors",
                        "3D attractors (A_1, A_2, A_3) and (I_1, I_2, I_3) of the three-mode model, Pe = 11, beta = 2, "
                        "R = 1, alpha = 0.1, L = 25",
                        err);
}

/* ---- the table ---- */

/* The paper's captions, in its words (figure environments in the order of its source). */
static const char caption_pe_r[] =
    "(a) Phase diagram of the different dynamical patterns that emerge, in the parameter space of the Peclet number "
    "Pe and the scaled nonlinear growth parameter R, obtained from Linear Stability Analysis. Here alpha = 0.1 and "
    "beta = 3. The brown colour represents the stable homogeneous steady state, pale blue represents oscillatory "
    "instability, and yellow represents stationary instability. The black curve represents the linear boundary "
    "between the stable homogeneous steady state and the regime of oscillatory instability, given by Eqn. 13. "
    "Further, the best-fit linear boundary, Pe ~ 34 R, between the regime of oscillatory instability and stationary "
    "instability is also demarcated in black. (Inset) Numerically obtained bifurcation diagram, with Pe varying from "
    "11 to 14 (beta = 3, alpha = 0.1, R = 1), clearly showing the transition from homogeneous steady states to "
    "oscillatory regime, through a supercritical Hopf bifurcation. (b-d) Kymographs for R = 1: (b) Pe = 18 (regular "
    "pulsatory state), (c) Pe = 35 (chimera state) and (d) Pe = 48 (spatiotemporal chaos).";
static const char caption_pe_beta[] =
    "(a) Phase diagram in the parameter space of the Peclet number Pe and asymmetry parameter beta, from Linear "
    "Stability Analysis, for alpha = 0.1 and R = 1. Brown: stable homogeneous steady state, pale blue: oscillatory "
    "instability, yellow: stationary instability. Symbols denote the patterns of numerical simulations: circle "
    "homogeneous steady states, square stationary Turing-like patterns, triangle pulsatory patterns, diamond chimera "
    "states and star merging-emerging dynamics. (b-d) Kymographs: (b) beta = 0.5, Pe = 5 (stationary patterns); (c) "
    "beta = 1.75, Pe = 14 (pulsatory pattern); (d) beta = 1.75, Pe = 17.";
static const char caption_dispersion[] =
    "Dispersion curves from Linear Stability Analysis, for varying Pe and beta, alpha = 0.1, R = 1. Top row: stable "
    "to oscillatory instability as Pe increases from 9 to 15, beta = 1.2. Middle row: stable to stationary "
    "instability as beta decreases from 1.1 to 0.7 at Pe = 6. Bottom row: oscillatory to stationary instability as "
    "Pe increases from 13 to 20, beta = 1.2. Blue: real part of the leading eigenvalue, red: imaginary part, black "
    "dotted: lambda = 0.";
static const char caption_attractors[] =
    "[(a),(e)] Kymographs of A; [(b),(f)] attractors in the A-I phase space at a typical location; [(c),(g)] "
    "snapshot of the spatial profile; [(d),(h)] power spectrum of the time series of A at a site with spatial PSDs "
    "in the insets. Upper row Pe = 13, beta = 1.5, lower row Pe = 48, beta = 3 (R = 1, alpha = 0.1). (b), (c): "
    "regular limit cycle; (f), (g): chaotic attractor and irregular profile.";
static const char caption_pe_increasing[] =
    "Emergence of an illustrative sequence of space-time patterns, ranging from transient Chimera states to "
    "irregular arrhythmic spatiotemporal patterns, R = 1, alpha = 0.1, beta = 3: (a) Pe = 27, (b) Pe = 35, (c) Pe = "
    "39, (d) Pe = 48.";
static const char caption_2regime[] =
    "Long-lived two-regime transient chimera state. (a) Kymograph. (b) and (c) time evolution of A at locations "
    "marked by different symbols in the kymograph. (d) mean value mu of A at different sites, markedly different in "
    "the distinct spatial domains. beta = 1.2, alpha = 0.1, R = 1, Pe = 13.";
static const char caption_3regime[] =
    "Three-regime transient chimera state. The kymograph displays the pattern from time 0 to 100. The panels on the "
    "sides display the time evolution of A at locations marked by different symbols in the kymograph. beta = 3, "
    "alpha = 0.1, R = 1, Pe = 32. The asymptotic state of the system is pulsatory.";
static const char caption_robust[] =
    "Kymographs displaying robust multi-head chimera states, Pe = 21, beta = 2, R = 1, alpha = 0.1. Time ranges from "
    "400 to 1100, across the four panels, from left to right.";
static const char caption_incoherence[] =
    "Dependence of the strength of incoherence S on the Peclet number. beta = 2, alpha = 0.1, R = 1 (blue circles) "
    "and R = 0.25 (red diamonds). S is 0 for coherent and 1 for completely incoherent states, in (0, 1) for chimera "
    "states. The emergence of chimera states after Pe ~ 15 is clearly evident for R = 1, while it does not occur for "
    "R = 0.25.";
static const char caption_merge[] =
    "Merging-emerging spatiotemporal dynamics. (a) Kymograph, Pe = 20, R = 1, beta = 1.2, alpha = 0.1. (b) and (c) "
    "spatial variation of A at t = 190 and t = 194: the emergence and annihilation of concentration peaks.";
static const char caption_2d_pulsatory[] =
    "Snapshots of the 2-dimensional domain at different instants: (top row) pulsatory patterns under perturbation at "
    "one central site; (bottom row) two distinct pulsatory domains under perturbation at two random sites. Heat map "
    "of A, Pe = 40, beta = 3, R = 1, alpha = 0.1, dt = 0.001, dx = 0.03, Lx = Ly = 5.";
static const char caption_band[] =
    "Snapshots of a 2-dimensional rectangular domain, Lx = 20, Ly = 5, at different instants, showing pulsatory "
    "band-like patterns: synchronized vertical domains, splitting into multi-clusters along the horizontal axis.";
static const char caption_2d_chimera[] =
    "Chimera state in two-dimensional systems: the kymograph shows a horizontal section for Pe = 80, beta = 3, R = "
    "1, alpha = 0.1, Lx = Ly = 5 (left) and Pe = 50, Lx = Ly = 15 (right), alongside time series at two "
    "representative locations in the two distinct domains, marked by different symbols on the kymograph.";
static const char caption_merge11[] =
    "2-mode coupling results: upper row the time series of A_2, lower row the phase portraits in the space of A_2 - "
    "I_2, for Pe = 20, 40, 50, 58, 68, with beta = 1.75, R = 1, alpha = 0.1, L = 50.";
static const char caption_merge0[] =
    "(a) Kymograph of pulsatory patterns of the perturbation A_p, Pe = 27, beta = 3, R = 1, alpha = 0.1, L = 50 and "
    "(b) amplitude chimera of A_p, Pe = 33 (mode 2 coupling). (c) Kymograph of A for Pe = 11, beta = 2, L = 25 "
    "(chimera states) and (d) multi-valued stationary states for Pe = 12, beta = 2, L = 40 (3 mode truncation).";
static const char caption_merge1[] =
    "(a-e) Reconstructed kymograph with the first 3 dominant SVD modes, three optimal basis functions and the "
    "relative strength of each mode for Pe = 13, beta = 1.2, R = 1, alpha = 0.1. (f-j) the same for Pe = 15, beta = "
    "3.";
static const char caption_merge28[] =
    "3D attractors of A_1, A_2, A_3 and I_1, I_2, I_3 corresponding to 3 mode coupling, for Pe = 11, beta = 2, R = "
    "1, alpha = 0.1, L = 25.";

#define RUNS(...) {__VA_ARGS__, NULL}
const paper_figure_def paper_figures[] = {
    {{1, "Pe_R", "Phase diagram in (Pe, R), the Hopf bifurcation, and kymographs at Pe = 18, 35, 48", caption_pe_r},
     RUNS("bif", "pe18", "pe35", "pe48"),
     fig_pe_r},
    {{2, "Pe_beta", "Phase diagrams in (Pe, beta) with simulated patterns, and kymographs", caption_pe_beta},
     RUNS("symbols", "b05pe5", "b175pe14", "b175pe17"),
     fig_pe_beta},
    {{3, "dispersion", "Dispersion curves", caption_dispersion}, {NULL}, fig_dispersion},
    {{4, "attractors", "Kymographs, attractors, profiles and spectra at Pe = 13 and Pe = 48", caption_attractors},
     RUNS("b15pe13", "pe48"),
     fig_attractors},
    {{5, "pe_increasing", "From transient chimeras to irregular patterns as Pe increases", caption_pe_increasing},
     RUNS("pe27", "pe35", "pe39", "pe48", "pe35_n512"),
     fig_pe_increasing},
    {{6, "2regime", "Long-lived two-regime transient chimera", caption_2regime}, RUNS("b12pe13"), fig_2regime},
    {{7, "3_regime_chimera", "Three-regime transient chimera", caption_3regime}, RUNS("pe32"), fig_3regime},
    {{8, "robust_chimera", "Robust multi-head chimera, four time windows", caption_robust}, RUNS("b2pe21"), fig_robust},
    {{9, "incoherence", "Strength of incoherence S against Pe", caption_incoherence}, RUNS("s_vs_pe"), fig_incoherence},
    {{10, "merge", "Merging-emerging dynamics", caption_merge}, RUNS("b12pe20"), fig_merge},
    {{11, "2d_pulsatory", "2D pulsatory patterns on a square", caption_2d_pulsatory},
     RUNS("c2d_central", "c2d_two"),
     fig_2d_pulsatory},
    {{12, "band", "2D pulsatory bands in a rectangle", caption_band}, RUNS("c2d_band"), fig_band},
    {{13, "2d_chimera_kymo", "2D chimeras: section kymographs with two time series", caption_2d_chimera},
     RUNS("c2d_pe80", "c2d_pe50"),
     fig_2d_chimera},
    {{14, "merge11", "Two-mode Galerkin model: time series and phase portraits (printed and corrected equations)",
      caption_merge11},
     RUNS("g2_pe20_paper", "g2_pe40_paper", "g2_pe50_paper", "g2_pe58_paper", "g2_pe68_paper", "g2_pe20_proj",
          "g2_pe40_proj", "g2_pe50_proj", "g2_pe58_proj", "g2_pe68_proj"),
     fig_merge11},
    {{15, "merge0", "Galerkin kymographs: two-mode (printed and corrected) and three-mode models", caption_merge0},
     RUNS("g15a_paper", "g15a_proj", "g15b_paper", "g15b_proj", "g3_pe11", "g3_pe12"),
     fig_merge0},
    {{16, "merge1", "SVD: reconstructions, optimal basis functions and mode energies", caption_merge1},
     RUNS("b12pe13", "b3pe15", "b12pe18"),
     fig_merge1},
    {{17, "merge28", "Three-mode Galerkin attractors", caption_merge28}, RUNS("g3_pe11"), fig_merge28},
};
#undef RUNS
const size_t paper_nfigures = sizeof paper_figures / sizeof paper_figures[0];

/* unused helper kept for the full-T reference of a run */
double paper_full_T(const char *id);
double paper_full_T(const char *id) { return run_T(id); }
