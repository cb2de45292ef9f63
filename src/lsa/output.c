/* Files and figures of dispersion relations (Fig. 3) and of boundaries. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/io.h"
#include "afsim/lsa.h"
#include "afsim/plot.h"
#include "lsa_internal.h"

static const char *extension(const char *path) {
  const char *dot = strrchr(path, '.');
  return dot ? dot : "";
}

/* A CSV written under PATH.part and renamed when complete, like the HDF5 files. */
typedef struct csv_file {
  FILE *f;
  char part[AFSIM_PATH_LEN + 8];
  const char *path;
} csv_file;

static afsim_status csv_open(csv_file *c, const char *path, afsim_error *err) {
  c->path = path;
  if (snprintf(c->part, sizeof c->part, "%s.part", path) >= (int)sizeof c->part)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: path too long", path);
  c->f = fopen(c->part, "w");
  if (!c->f) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: cannot create: %s", path, strerror(errno));
  return AFSIM_OK;
}

static afsim_status csv_close(csv_file *c, afsim_error *err) {
  int bad = ferror(c->f);
  bad |= fclose(c->f) != 0;
  if (bad || rename(c->part, c->path) != 0) {
    unlink(c->part);
    return afsim_error_set(err, AFSIM_ERR_IO, "%s: write failed", c->path);
  }
  return AFSIM_OK;
}

/* ---- dispersion relations ---- */

/* The modes of each problem, one block of count modes per problem. */
static afsim_status all_modes(size_t npanels, const afsim_lsa_problem *pbs, afsim_lsa_mode **modes, size_t *count,
                              afsim_error *err) {
  *modes = NULL;
  *count = afsim_lsa_mode_count(&pbs[0]);
  for (size_t p = 1; p < npanels; p++)
    if (afsim_lsa_mode_count(&pbs[p]) != *count)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "panel %zu has %zu modes, panel 0 has %zu: panels must share the "
                             "wavenumbers", p, afsim_lsa_mode_count(&pbs[p]), *count);
  if (*count == 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "no modes");
  *modes = malloc(npanels * *count * sizeof **modes);
  if (!*modes) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory for %zu modes", npanels * *count);
  for (size_t p = 0; p < npanels; p++) afsim_lsa_dispersion(&pbs[p], *modes + p * *count);
  return AFSIM_OK;
}

afsim_status afsim_lsa_dispersion_write(size_t npanels, const afsim_lsa_problem *pbs, const afsim_config *cfg,
                                        const char *path, afsim_error *err) {
  const char *ext = extension(path);
  if (strcmp(ext, ".csv") != 0 && strcmp(ext, ".h5") != 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: the output must end in .csv or .h5", path);
  afsim_lsa_mode *modes;
  size_t nm;
  afsim_status st = all_modes(npanels, pbs, &modes, &nm, err);
  if (st != AFSIM_OK) return st;
  if (strcmp(ext, ".csv") == 0) {
    csv_file c;
    if ((st = csv_open(&c, path, err)) == AFSIM_OK) {
      fprintf(c.f, "panel,n,m,k,re1,re2,im1,im2\n");
      for (size_t p = 0; p < npanels; p++)
        for (size_t i = 0; i < nm; i++) {
          const afsim_lsa_mode *md = &modes[p * nm + i];
          fprintf(c.f, "%zu,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", p, md->n, md->m, md->k, md->re[0], md->re[1],
                  md->im[0], md->im[1]);
        }
      st = csv_close(&c, err);
    }
    free(modes);
    return st;
  }
  double *n = malloc(nm * sizeof *n), *m = malloc(nm * sizeof *m), *k = malloc(nm * sizeof *k);
  double *re = malloc(2 * npanels * nm * sizeof *re), *im = malloc(2 * npanels * nm * sizeof *im);
  char *ini = cfg ? afsim_config_to_ini(cfg) : NULL;
  afsim_h5out *o = NULL;
  if (!n || !m || !k || !re || !im) st = afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  else st = afsim_h5out_create(&o, path, cfg, ini, err);
  if (st == AFSIM_OK) {
    for (size_t i = 0; i < nm; i++) {
      n[i] = modes[i].n;
      m[i] = modes[i].m;
      k[i] = modes[i].k;
    }
    for (size_t i = 0; i < npanels * nm; i++) {
      re[2 * i] = modes[i].re[0];
      re[2 * i + 1] = modes[i].re[1];
      im[2 * i] = modes[i].im[0];
      im[2 * i + 1] = modes[i].im[1];
    }
    size_t d1[1] = {nm}, d3[3] = {npanels, nm, 2};
    int rank = npanels > 1 ? 3 : 2;
    const size_t *d = npanels > 1 ? d3 : d3 + 1;
    st = afsim_h5out_doubles(o, "n", 1, d1, n, err);
    if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "m", 1, d1, m, err);
    if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "k", 1, d1, k, err);
    if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "re", rank, d, re, err);
    if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "im", rank, d, im, err);
    /* the modes' wavenumbers as the dimension scale of the eigenvalues (#15) */
    if (st == AFSIM_OK) st = afsim_h5out_scale(o, "re", (unsigned)rank - 2, "k", err);
    if (st == AFSIM_OK) st = afsim_h5out_scale(o, "im", (unsigned)rank - 2, "k", err);
    if (st == AFSIM_OK) st = afsim_h5out_describe(o, "re", "1", "growth rates Re(lambda) of the two branches", err);
    if (st == AFSIM_OK) st = afsim_h5out_describe(o, "im", "1", "frequencies Im(lambda) of the two branches", err);
    if (st == AFSIM_OK) st = afsim_h5out_attr_double(o, "continuous", pbs[0].continuous, err);
    if (st == AFSIM_OK) st = afsim_h5out_attr_double(o, "panels", (double)npanels, err);
    if (st == AFSIM_OK) st = afsim_h5out_close(o, err);
    else afsim_h5out_discard(o);
  }
  free(ini);
  free(n);
  free(m);
  free(k);
  free(re);
  free(im);
  free(modes);
  return st;
}

afsim_status afsim_lsa_dispersion_plot(size_t npanels, const afsim_lsa_problem *pbs, const char *const *titles,
                                       int cols, const char *path, afsim_error *err) {
  if (npanels == 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "no panels");
  if (cols < 1) cols = 1;
  if ((size_t)cols > npanels) cols = (int)npanels;
  int rows = (int)((npanels + (size_t)cols - 1) / (size_t)cols);
  size_t nmax = 0;
  for (size_t p = 0; p < npanels; p++) {
    size_t c = afsim_lsa_mode_count(&pbs[p]);
    if (c > nmax) nmax = c;
  }
  if (nmax == 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "no modes");
  afsim_lsa_mode *modes = malloc(nmax * sizeof *modes);
  double *k = malloc((nmax + 1) * sizeof *k), *re = malloc((nmax + 1) * sizeof *re),
         *im = malloc((nmax + 1) * sizeof *im);
  if (!modes || !k || !re || !im) {
    free(modes); free(k); free(re); free(im);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  afsim_figure *fig;
  afsim_status st = afsim_figure_open(&fig, path, 420 * cols, 340 * rows, cols, rows, err);
  if (st != AFSIM_OK) {
    free(modes); free(k); free(re); free(im);
    return st;
  }
  for (size_t p = 0; p < npanels; p++) {
    const afsim_lsa_problem *pb = &pbs[p];
    size_t nm = afsim_lsa_mode_count(pb);
    afsim_lsa_dispersion(pb, modes);
    afsim_lsa_point pt;
    afsim_lsa_classify(pb, &pt);
    double kmax = 0, lo = 0, hi = 0;
    for (size_t i = 0; i < nm; i++) {
      k[i] = modes[i].k;
      re[i] = modes[i].re[0];
      im[i] = modes[i].im[0];
      kmax = fmax(kmax, k[i]);
      lo = fmin(lo, fmin(re[i], im[i]));
      hi = fmax(hi, fmax(re[i], im[i]));
    }
    double pad = 0.05 * (hi - lo > 0 ? hi - lo : 1);
    char title[200];
    snprintf(title, sizeof title, "%s%s%s", titles && titles[p] ? titles[p] : "", titles && titles[p] ? ": " : "",
             afsim_lsa_class_name(pt.cls));
    afsim_figure_panel(fig, (int)(p % (size_t)cols), (int)(p / (size_t)cols), 0, kmax, lo - pad, hi + pad, "k",
                       "#gl", title, 0);
    double zx[2] = {0, kmax}, zy[2] = {0, 0};
    afsim_figure_line(fig, 2, zx, zy, AFSIM_BLACK, AFSIM_DOTTED, 1);
    if (pb->dim == 2 && !pb->continuous) {
      /* wave vectors (n, m) are not ordered in |k|: symbols */
      afsim_figure_points(fig, nm, k, re, AFSIM_BLUE, AFSIM_SYM_CIRCLE, 0.6);
      afsim_figure_points(fig, nm, k, im, AFSIM_RED, AFSIM_SYM_CIRCLE, 0.6);
    } else {
      afsim_figure_line(fig, nm, k, re, AFSIM_BLUE, AFSIM_SOLID, 2);
      afsim_figure_line(fig, nm, k, im, AFSIM_RED, AFSIM_SOLID, 2);
    }
    if (p == 0) {
      const char *labels[2] = {"Re #gl", "Im #gl"};
      const afsim_rgb colours[2] = {AFSIM_BLUE, AFSIM_RED};
      const int symbols[2] = {-1, -1};
      afsim_figure_legend(fig, 2, labels, colours, symbols);
    }
  }
  free(modes); free(k); free(re); free(im);
  return afsim_figure_close(fig, err);
}

/* ---- boundaries ---- */

static void csv_number(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, "%.17g", v);
}

afsim_status afsim_lsa_boundary_write(const char *path, const afsim_config *cfg, const afsim_lsa_search *s,
                                      int along, size_t count, const double *values, const afsim_lsa_boundary *b,
                                      const afsim_lsa_fit *fit_stable, const afsim_lsa_fit *fit_oscillatory,
                                      afsim_error *err) {
  const char *ext = extension(path);
  if (strcmp(ext, ".csv") != 0 && strcmp(ext, ".h5") != 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: the output must end in .csv or .h5", path);
  if (along < 0) count = 1;
  const char *vary = afsim_lsa_param_name(s->param);
  const char *along_name = along >= 0 ? afsim_lsa_param_name((afsim_lsa_param)along) : "";
  afsim_status st;
  if (strcmp(ext, ".csv") == 0) {
    csv_file c;
    if ((st = csv_open(&c, path, err)) != AFSIM_OK) return st;
    if (along >= 0) fprintf(c.f, "%s,", along_name);
    fprintf(c.f, "stable_to_unstable,first_unstable_class,oscillatory_to_stationary\n");
    for (size_t i = 0; i < count; i++) {
      if (along >= 0) fprintf(c.f, "%.17g,", values[i]);
      csv_number(c.f, b[i].stable_to_unstable);
      fprintf(c.f, ",%s,", isfinite(b[i].stable_to_unstable) ? afsim_lsa_class_name(b[i].first_unstable_class) : "");
      csv_number(c.f, b[i].oscillatory_to_stationary);
      fputc('\n', c.f);
    }
    return csv_close(&c, err);
  }
  double *su = malloc(count * sizeof *su), *os = malloc(count * sizeof *os);
  signed char *fc = malloc(count);
  char *ini = cfg ? afsim_config_to_ini(cfg) : NULL;
  afsim_h5out *o = NULL;
  if (!su || !os || !fc) st = afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  else st = afsim_h5out_create(&o, path, cfg, ini, err);
  if (st == AFSIM_OK) {
    for (size_t i = 0; i < count; i++) {
      su[i] = b[i].stable_to_unstable;
      os[i] = b[i].oscillatory_to_stationary;
      fc[i] = (signed char)(isfinite(su[i]) ? b[i].first_unstable_class : AFSIM_LSA_STABLE);
    }
    st = afsim_h5out_doubles(o, "stable_to_unstable", 1, &count, su, err);
    if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "oscillatory_to_stationary", 1, &count, os, err);
    if (st == AFSIM_OK) st = afsim_h5out_int8(o, "first_unstable_class", 1, &count, fc, err);
    if (st == AFSIM_OK && along >= 0) st = afsim_h5out_doubles(o, "along", 1, &count, values, err);
    if (st == AFSIM_OK) st = afsim_h5out_attr_string(o, "vary", vary, err);
    if (st == AFSIM_OK && along >= 0) st = afsim_h5out_attr_string(o, "along", along_name, err);
    const struct { const char *name; double v; } attrs[] = {
        {"from", s->from}, {"to", s->to}, {"tol", s->tol}, {"scan", s->scan}};
    for (size_t i = 0; i < sizeof attrs / sizeof attrs[0] && st == AFSIM_OK; i++)
      st = afsim_h5out_attr_double(o, attrs[i].name, attrs[i].v, err);
    const afsim_lsa_fit *fits[2] = {fit_stable, fit_oscillatory};
    const char *fit_names[2] = {"fit_stable_to_unstable", "fit_oscillatory_to_stationary"};
    for (int f = 0; f < 2 && st == AFSIM_OK && along >= 0; f++) {
      if (!fits[f]) continue;
      const struct { const char *what; double v; } fa[] = {
          {"slope", fits[f]->slope}, {"intercept", fits[f]->intercept}, {"rms", fits[f]->rms},
          {"slope_origin", fits[f]->slope_origin}, {"rms_origin", fits[f]->rms_origin},
          {"points", fits[f]->points}};
      for (size_t i = 0; i < sizeof fa / sizeof fa[0] && st == AFSIM_OK; i++) {
        char name[96];
        snprintf(name, sizeof name, "%s_%s", fit_names[f], fa[i].what);
        st = afsim_h5out_attr_double(o, name, fa[i].v, err);
      }
    }
    if (st == AFSIM_OK) st = afsim_h5out_close(o, err);
    else afsim_h5out_discard(o);
  }
  free(ini);
  free(su);
  free(os);
  free(fc);
  return st;
}

/* A vertical dashed line at x over [lo, hi] (nothing if x is not finite). */
static void vline(afsim_figure *fig, double x, double lo, double hi, afsim_rgb colour) {
  if (!isfinite(x)) return;
  double vx[2] = {x, x}, vy[2] = {lo, hi};
  afsim_figure_line(fig, 2, vx, vy, colour, AFSIM_DASHED, 1.5);
}

/* The leading eigenvalue's real and imaginary parts along the search, its transitions marked; closes fig. */
static afsim_status plot_eigenvalue_scan(afsim_figure *fig, const afsim_lsa_problem *pb, const afsim_lsa_search *s,
                                         const char *vary, const afsim_lsa_boundary *b, afsim_error *err) {
  enum { NS = 401 };
  double x[NS], re[NS], im[NS], lo = 0, hi = 0;
  afsim_lsa_problem work = *pb;
  for (int i = 0; i < NS; i++) {
    x[i] = s->from + (s->to - s->from) * i / (NS - 1);
    afsim_lsa_set(&work, s->param, x[i]);
    afsim_lsa_point pt;
    afsim_lsa_classify(&work, &pt);
    re[i] = pt.growth;
    im[i] = pt.frequency;
    lo = fmin(lo, fmin(re[i], im[i]));
    hi = fmax(hi, fmax(re[i], im[i]));
  }
  double pad = 0.05 * (hi - lo > 0 ? hi - lo : 1);
  char title[200];
  snprintf(title, sizeof title, "leading eigenvalue; transitions at %s = %.6g, %.6g", vary, b->stable_to_unstable,
           b->oscillatory_to_stationary);
  afsim_figure_panel(fig, 0, 0, s->from, s->to, lo - pad, hi + pad, vary, "#gl", title, 0);
  double zx[2] = {s->from, s->to}, zy[2] = {0, 0};
  afsim_figure_line(fig, 2, zx, zy, AFSIM_BLACK, AFSIM_DOTTED, 1);
  afsim_figure_line(fig, NS, x, re, AFSIM_BLUE, AFSIM_SOLID, 2);
  afsim_figure_line(fig, NS, x, im, AFSIM_RED, AFSIM_SOLID, 2);
  vline(fig, b->stable_to_unstable, lo - pad, hi + pad, AFSIM_BLACK);
  vline(fig, b->oscillatory_to_stationary, lo - pad, hi + pad, AFSIM_GREY);
  const char *labels[4] = {"Re #gl", "Im #gl", "stable | unstable", "oscillatory | stationary"};
  const afsim_rgb colours[4] = {AFSIM_BLUE, AFSIM_RED, AFSIM_BLACK, AFSIM_GREY};
  const int symbols[4] = {-1, -1, -1, -1};
  afsim_figure_legend(fig, 4, labels, colours, symbols);
  return afsim_figure_close(fig, err);
}

/* The transitions found at each value of the along parameter, with their line fits; closes fig. */
static afsim_status plot_boundaries_along(afsim_figure *fig, const afsim_lsa_search *s, const char *vary, int along,
                                          size_t count, const double *values, const afsim_lsa_boundary *b,
                                          const afsim_lsa_fit *fit_stable, const afsim_lsa_fit *fit_oscillatory,
                                          afsim_error *err) {
  double *su = malloc(count * sizeof *su), *os = malloc(count * sizeof *os);
  if (!su || !os) {
    free(su);
    free(os);
    afsim_figure_close(fig, NULL);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < count; i++) {
    su[i] = b[i].stable_to_unstable;
    os[i] = b[i].oscillatory_to_stationary;
    if (isfinite(su[i])) lo = fmin(lo, su[i]), hi = fmax(hi, su[i]);
    if (isfinite(os[i])) lo = fmin(lo, os[i]), hi = fmax(hi, os[i]);
  }
  if (!(lo < hi)) {
    lo = s->from;
    hi = s->to;
  }
  double pad = 0.05 * (hi - lo);
  double x0 = values[0], x1 = values[count - 1];
  if (!(x0 < x1)) x1 = x0 + 1;
  const char *along_label = lsa_param_label((afsim_lsa_param)along);
  char title[200];
  snprintf(title, sizeof title, "boundaries in %s against %s", vary, along_label);
  afsim_figure_panel(fig, 0, 0, x0, x1, lo - pad, hi + pad, along_label, vary, title, 0);
  afsim_figure_points(fig, count, values, su, AFSIM_BLACK, AFSIM_SYM_CIRCLE, 0.8);
  afsim_figure_points(fig, count, values, os, AFSIM_BLUE, AFSIM_SYM_SQUARE, 0.8);
  char lab_s[96] = "stable | unstable", lab_o[96] = "oscillatory | stationary";
  const afsim_lsa_fit *fits[2] = {fit_stable, fit_oscillatory};
  char *labs[2] = {lab_s, lab_o};
  const afsim_rgb fc[2] = {AFSIM_BLACK, AFSIM_BLUE};
  for (int f = 0; f < 2; f++) {
    if (!fits[f] || !isfinite(fits[f]->slope)) continue;
    double fx[2] = {x0, x1};
    double fy[2] = {fits[f]->intercept + fits[f]->slope * x0, fits[f]->intercept + fits[f]->slope * x1};
    afsim_figure_line(fig, 2, fx, fy, fc[f], AFSIM_DASHED, 1.5);
    size_t len = strlen(labs[f]);
    snprintf(labs[f] + len, 96 - len, ": %.4g + %.4g %s", fits[f]->intercept, fits[f]->slope, along_label);
  }
  const char *labels[2] = {lab_s, lab_o};
  const int symbols[2] = {AFSIM_SYM_CIRCLE, AFSIM_SYM_SQUARE};
  afsim_figure_legend(fig, 2, labels, fc, symbols);
  free(su);
  free(os);
  return afsim_figure_close(fig, err);
}

afsim_status afsim_lsa_boundary_plot(const char *path, const afsim_lsa_problem *pb, const afsim_lsa_search *s,
                                     int along, size_t count, const double *values, const afsim_lsa_boundary *b,
                                     const afsim_lsa_fit *fit_stable, const afsim_lsa_fit *fit_oscillatory,
                                     afsim_error *err) {
  afsim_figure *fig;
  afsim_status st = afsim_figure_open(&fig, path, 800, 600, 1, 1, err);
  if (st != AFSIM_OK) return st;
  const char *vary = lsa_param_label(s->param);
  if (along < 0) return plot_eigenvalue_scan(fig, pb, s, vary, b, err);
  return plot_boundaries_along(fig, s, vary, along, count, values, b, fit_stable, fit_oscillatory, err);
}
