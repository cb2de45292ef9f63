/* Phase diagrams: the class of every point of a grid in two parameters (OpenMP across
 * points), the boundaries refined along every row and column, the HDF5 file and the
 * figure in the paper's colours (Figs. 1a, 2a). */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/io.h"
#include "afsim/lsa.h"
#include "afsim/plot.h"
#include "lsa_internal.h"

void afsim_lsa_phase_free(afsim_lsa_phase *ph) {
  if (!ph) return;
  free(ph->x);
  free(ph->y);
  free(ph->cls);
  free(ph->growth);
  free(ph->frequency);
  free(ph->mixed);
  free(ph->col_stable);
  free(ph->col_oscillatory);
  free(ph->row_stable);
  free(ph->row_oscillatory);
  free(ph);
}

static afsim_status check_axis(const afsim_lsa_axis *a, const char *which, afsim_error *err) {
  const char *name = afsim_lsa_param_name(a->param);
  if (a->count < 2)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--%s %s: count = %d, need >= 2", which, name, a->count);
  if (!isfinite(a->start) || !isfinite(a->stop) || !(a->start < a->stop))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--%s %s: start = %g, stop = %g, need start < stop", which, name,
                           a->start, a->stop);
  return AFSIM_OK;
}

static double axis_value(const afsim_lsa_axis *a, size_t i) {
  if ((int)i == a->count - 1) return a->stop;
  return a->start + (a->stop - a->start) * (double)i / (a->count - 1);
}

/* The axes, the tolerance (0: the default 1e-8) and the problem at the box's four corners. */
static afsim_status check_phase_input(const afsim_lsa_problem *pb, const afsim_lsa_axis *xa,
                                      const afsim_lsa_axis *ya, double *tol, afsim_error *err) {
  afsim_status st;
  if ((st = check_axis(xa, "x", err)) != AFSIM_OK) return st;
  if ((st = check_axis(ya, "y", err)) != AFSIM_OK) return st;
  if (xa->param == ya->param)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--x and --y are both %s", afsim_lsa_param_name(xa->param));
  if (*tol == 0) *tol = 1e-8;
  if (!(*tol > 0)) return afsim_error_set(err, AFSIM_ERR_INPUT, "tolerance %g: must be > 0", *tol);
  /* every constraint on a parameter is an interval, so checking the corners checks the box */
  for (int c = 0; c < 4; c++) {
    afsim_lsa_problem work = *pb;
    double xv = c & 1 ? xa->stop : xa->start, yv = c & 2 ? ya->stop : ya->start;
    afsim_lsa_set(&work, xa->param, xv);
    afsim_lsa_set(&work, ya->param, yv);
    afsim_error e;
    if (afsim_lsa_problem_check(&work, &e) != AFSIM_OK)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "at %s = %g, %s = %g: %s", afsim_lsa_param_name(xa->param), xv,
                             afsim_lsa_param_name(ya->param), yv, e.msg);
  }
  return AFSIM_OK;
}

/* An empty phase diagram on the axes' grid: its arrays allocated, the axis values filled in. */
static afsim_status phase_alloc(const afsim_lsa_axis *xa, const afsim_lsa_axis *ya, double tol,
                                afsim_lsa_phase **out, afsim_error *err) {
  size_t nx = (size_t)xa->count, ny = (size_t)ya->count, np = nx * ny;
  afsim_lsa_phase *ph = calloc(1, sizeof *ph);
  if (!ph) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  ph->xa = *xa;
  ph->ya = *ya;
  ph->nx = nx;
  ph->ny = ny;
  ph->tol = tol;
  ph->x = malloc(nx * sizeof *ph->x);
  ph->y = malloc(ny * sizeof *ph->y);
  ph->cls = malloc(np);
  ph->mixed = malloc(np);
  ph->growth = malloc(np * sizeof *ph->growth);
  ph->frequency = malloc(np * sizeof *ph->frequency);
  ph->col_stable = malloc(nx * sizeof(double));
  ph->col_oscillatory = malloc(nx * sizeof(double));
  ph->row_stable = malloc(ny * sizeof(double));
  ph->row_oscillatory = malloc(ny * sizeof(double));
  if (!ph->x || !ph->y || !ph->cls || !ph->mixed || !ph->growth || !ph->frequency || !ph->col_stable ||
      !ph->col_oscillatory || !ph->row_stable || !ph->row_oscillatory) {
    afsim_lsa_phase_free(ph);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory for a %zu x %zu phase diagram", nx, ny);
  }
  for (size_t i = 0; i < nx; i++) ph->x[i] = axis_value(xa, i);
  for (size_t j = 0; j < ny; j++) ph->y[j] = axis_value(ya, j);
  *out = ph;
  return AFSIM_OK;
}

/* The class, growth rate and frequency at every grid point, and the counts of each class. */
static void classify_grid(const afsim_lsa_problem *pb, const afsim_lsa_axis *xa, const afsim_lsa_axis *ya,
                          int nthreads, afsim_lsa_phase *ph) {
  size_t nx = ph->nx, np = ph->nx * ph->ny;
  /* the grid: every point is independent */
  long counts[3] = {0, 0, 0}, mixed = 0;
#pragma omp parallel num_threads(nthreads) reduction(+ : mixed)
  {
    afsim_lsa_problem work = *pb;
    long local[3] = {0, 0, 0};
#pragma omp for schedule(static, 64)
    for (size_t p = 0; p < np; p++) {
      size_t i = p % nx, j = p / nx;
      afsim_lsa_set(&work, xa->param, ph->x[i]);
      afsim_lsa_set(&work, ya->param, ph->y[j]);
      afsim_lsa_point pt;
      afsim_lsa_classify(&work, &pt);
      ph->cls[p] = (signed char)pt.cls;
      ph->growth[p] = pt.growth;
      ph->frequency[p] = pt.frequency;
      ph->mixed[p] = (signed char)pt.mixed;
      local[pt.cls]++;
      mixed += pt.mixed;
    }
#pragma omp critical
    for (int c = 0; c < 3; c++) counts[c] += local[c];
  }
  for (int c = 0; c < 3; c++) ph->counts[c] = counts[c];
  ph->mixed_count = mixed;
}

/* The transitions along every column (in y) and every row (in x) of the classified grid. */
static void find_boundaries(const afsim_lsa_problem *pb, const afsim_lsa_axis *xa, const afsim_lsa_axis *ya,
                            int nthreads, double tol, afsim_lsa_phase *ph) {
  size_t nx = ph->nx, ny = ph->ny;
  /* boundaries: bisection between neighbouring grid points of different class, along
   * each column (in y) and each row (in x) */
#pragma omp parallel num_threads(nthreads)
  {
    afsim_lsa_problem work = *pb;
#pragma omp for schedule(dynamic, 4)
    for (size_t i = 0; i < nx + ny; i++) {
      afsim_lsa_boundary b = {0};
      if (i < nx) {
        afsim_lsa_set(&work, xa->param, ph->x[i]);
        lsa_line_transitions(&work, ya->param, ny, ph->y, ph->cls + i, nx, tol, &b);
        ph->col_stable[i] = b.stable_to_unstable;
        ph->col_oscillatory[i] = b.oscillatory_to_stationary;
      } else {
        size_t j = i - nx;
        afsim_lsa_set(&work, ya->param, ph->y[j]);
        lsa_line_transitions(&work, xa->param, nx, ph->x, ph->cls + j * nx, 1, tol, &b);
        ph->row_stable[j] = b.stable_to_unstable;
        ph->row_oscillatory[j] = b.oscillatory_to_stationary;
      }
    }
  }
}

afsim_status afsim_lsa_phase_compute(const afsim_lsa_problem *pb, const afsim_lsa_axis *xa,
                                     const afsim_lsa_axis *ya, int threads, double tol, afsim_lsa_phase **out,
                                     afsim_error *err) {
  *out = NULL;
  afsim_status st;
  if ((st = check_phase_input(pb, xa, ya, &tol, err)) != AFSIM_OK) return st;
  double t0 = omp_get_wtime();
  afsim_lsa_phase *ph = NULL;
  if ((st = phase_alloc(xa, ya, tol, &ph, err)) != AFSIM_OK) return st;
  int nthreads = threads > 0 ? threads : omp_get_max_threads();
  classify_grid(pb, xa, ya, nthreads, ph);
  find_boundaries(pb, xa, ya, nthreads, tol, ph);
  ph->wall_s = omp_get_wtime() - t0;
  *out = ph;
  return AFSIM_OK;
}

/* "section.name" of a parameter, for attributes. */
static void dotted_name(afsim_lsa_param param, char *buf, size_t len) {
  const char *name = afsim_lsa_param_name(param);
  int domain = param == AFSIM_LSA_L || param == AFSIM_LSA_LX || param == AFSIM_LSA_LY;
  snprintf(buf, len, "%s.%s", domain ? "domain" : "model", name);
}

afsim_status afsim_lsa_phase_write(const afsim_lsa_phase *ph, const afsim_lsa_problem *pb, const afsim_config *cfg,
                                   const char *path, afsim_error *err) {
  char *ini = cfg ? afsim_config_to_ini(cfg) : NULL;
  afsim_h5out *o;
  afsim_status st = afsim_h5out_create(&o, path, cfg, ini, err);
  free(ini);
  if (st != AFSIM_OK) return st;
  size_t dims[2] = {ph->ny, ph->nx};
  char xkey[64], ykey[64];
  dotted_name(ph->xa.param, xkey, sizeof xkey);
  dotted_name(ph->ya.param, ykey, sizeof ykey);
  if (st == AFSIM_OK) st = afsim_h5out_int8(o, "class", 2, dims, ph->cls, err);
  if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "growth", 2, dims, ph->growth, err);
  if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "frequency", 2, dims, ph->frequency, err);
  if (st == AFSIM_OK) st = afsim_h5out_int8(o, "mixed", 2, dims, ph->mixed, err);
  if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "x", 1, &ph->nx, ph->x, err);
  if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "y", 1, &ph->ny, ph->y, err);
  if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "boundary/col_stable_unstable", 1, &ph->nx, ph->col_stable, err);
  if (st == AFSIM_OK)
    st = afsim_h5out_doubles(o, "boundary/col_oscillatory_stationary", 1, &ph->nx, ph->col_oscillatory, err);
  if (st == AFSIM_OK) st = afsim_h5out_doubles(o, "boundary/row_stable_unstable", 1, &ph->ny, ph->row_stable, err);
  if (st == AFSIM_OK)
    st = afsim_h5out_doubles(o, "boundary/row_oscillatory_stationary", 1, &ph->ny, ph->row_oscillatory, err);
  /* axes as dimension scales of the maps and boundaries (#15) */
  static const char *const maps[] = {"class", "growth", "frequency", "mixed"};
  for (size_t i = 0; i < 4 && st == AFSIM_OK; i++) {
    st = afsim_h5out_scale(o, maps[i], 0, "y", err);
    if (st == AFSIM_OK) st = afsim_h5out_scale(o, maps[i], 1, "x", err);
  }
  if (st == AFSIM_OK) st = afsim_h5out_scale(o, "boundary/col_stable_unstable", 0, "x", err);
  if (st == AFSIM_OK) st = afsim_h5out_scale(o, "boundary/col_oscillatory_stationary", 0, "x", err);
  if (st == AFSIM_OK) st = afsim_h5out_scale(o, "boundary/row_stable_unstable", 0, "y", err);
  if (st == AFSIM_OK) st = afsim_h5out_scale(o, "boundary/row_oscillatory_stationary", 0, "y", err);
  if (st == AFSIM_OK) st = afsim_h5out_describe(o, "x", "1", xkey, err);
  if (st == AFSIM_OK) st = afsim_h5out_describe(o, "y", "1", ykey, err);
  if (st == AFSIM_OK) st = afsim_h5out_describe(o, "class", "1", "linear-stability class: 0 stable, 1 oscillatory, 2 stationary", err);
  if (st == AFSIM_OK) st = afsim_h5out_attr_string(o, "x_key", xkey, err);
  if (st == AFSIM_OK) st = afsim_h5out_attr_string(o, "y_key", ykey, err);
  if (st == AFSIM_OK) st = afsim_h5out_attr_string(o, "rule", afsim_lsa_rule_name(pb->rule), err);
  if (st == AFSIM_OK) st = afsim_h5out_attr_string(o, "classes", "0 stable, 1 oscillatory, 2 stationary", err);
  const struct { const char *name; double v; } attrs[] = {
      {"nmax", pb->nmax}, {"mmax", pb->mmax}, {"kmax", pb->kmax}, {"continuous", pb->continuous},
      {"nk", pb->nk}, {"tol", ph->tol}, {"modes", (double)afsim_lsa_mode_count(pb)},
      {"count_stable", (double)ph->counts[0]}, {"count_oscillatory", (double)ph->counts[1]},
      {"count_stationary", (double)ph->counts[2]}, {"count_mixed", (double)ph->mixed_count},
      {"wall_s", ph->wall_s}};
  for (size_t i = 0; i < sizeof attrs / sizeof attrs[0] && st == AFSIM_OK; i++)
    st = afsim_h5out_attr_double(o, attrs[i].name, attrs[i].v, err);
  if (st != AFSIM_OK) {
    afsim_h5out_discard(o);
    return st;
  }
  return afsim_h5out_close(o, err);
}

const char *lsa_param_label(afsim_lsa_param param) {
  switch (param) {
    case AFSIM_LSA_ALPHA: return "#ga";
    case AFSIM_LSA_BETA: return "#gb";
    case AFSIM_LSA_EPS: return "#ge";
    case AFSIM_LSA_AS: return "A#dS#u";
    case AFSIM_LSA_IS: return "I#dS#u";
    case AFSIM_LSA_A0: return "A#d0#u";
    case AFSIM_LSA_I0: return "I#d0#u";
    case AFSIM_LSA_LX: return "L#dx#u";
    case AFSIM_LSA_LY: return "L#dy#u";
    default: return afsim_lsa_param_name(param);
  }
}

/* A boundary y(x) sampled at n points as a polyline, broken where it jumps by more than
 * `jump` (a steep stretch is drawn from the other direction's samples instead). */
static void draw_curve(afsim_figure *fig, size_t n, const double *along, const double *at, int transpose,
                       double jump, afsim_rgb colour, afsim_line_style style, double *bx, double *by) {
  for (size_t i = 0; i < n; i++) {
    bx[i] = transpose ? at[i] : along[i];
    by[i] = transpose ? along[i] : at[i];
  }
  size_t start = 0;
  while (start < n) {
    if (!isfinite(at[start])) {
      start++;
      continue;
    }
    size_t end = start + 1;
    while (end < n && isfinite(at[end]) && fabs(at[end] - at[end - 1]) <= jump) end++;
    if (end - start >= 2) afsim_figure_line(fig, end - start, bx + start, by + start, colour, style, 2);
    start = end;
  }
}

afsim_status afsim_lsa_phase_plot(const afsim_lsa_phase *ph, const afsim_lsa_problem *pb, const char *path,
                                  afsim_error *err) {
  afsim_figure *fig;
  afsim_status st = afsim_figure_open(&fig, path, 900, 700, 1, 1, err);
  if (st != AFSIM_OK) return st;
  size_t nx = ph->nx, ny = ph->ny, nmax = nx > ny ? nx : ny;
  double *bx = malloc(nmax * sizeof *bx), *by = malloc(nmax * sizeof *by);
  double *ex = malloc(nmax * sizeof *ex), *ey = malloc(nmax * sizeof *ey);
  if (!bx || !by || !ex || !ey) {
    free(bx); free(by); free(ex); free(ey);
    afsim_figure_close(fig, NULL);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  double dx = (ph->xa.stop - ph->xa.start) / (nx - 1), dy = (ph->ya.stop - ph->ya.start) / (ny - 1);
  char title[160];
  snprintf(title, sizeof title, "phase diagram from linear stability analysis: stable, oscillatory, stationary");
  afsim_figure_panel(fig, 0, 0, ph->xa.start, ph->xa.stop, ph->ya.start, ph->ya.stop, lsa_param_label(ph->xa.param),
                     lsa_param_label(ph->ya.param), title, 0);
  /* one cell per grid point, centred on it */
  const afsim_rgb colours[3] = {AFSIM_BROWN, AFSIM_PALEBLUE, AFSIM_YELLOW};
  afsim_figure_classes(fig, nx, ny, ph->cls, ph->xa.start - dx / 2, ph->xa.stop + dx / 2, ph->ya.start - dy / 2,
                       ph->ya.stop + dy / 2, 3, colours);
  const double jump = 4; /* grid cells */
  draw_curve(fig, nx, ph->x, ph->col_stable, 0, jump * dy, AFSIM_BLACK, AFSIM_SOLID, bx, by);
  draw_curve(fig, ny, ph->y, ph->row_stable, 1, jump * dx, AFSIM_BLACK, AFSIM_SOLID, bx, by);
  draw_curve(fig, nx, ph->x, ph->col_oscillatory, 0, jump * dy, AFSIM_BLACK, AFSIM_SOLID, bx, by);
  draw_curve(fig, ny, ph->y, ph->row_oscillatory, 1, jump * dx, AFSIM_BLACK, AFSIM_SOLID, bx, by);
  /* Eq. (13) where one axis is Pe: Pe_c = (1 + kappa)(1 + alpha + g) / s at each value of the other */
  int pe_x = ph->xa.param == AFSIM_LSA_PE, pe_y = ph->ya.param == AFSIM_LSA_PE;
  int have_eq13 = 0;
  if (pe_x || pe_y) {
    afsim_lsa_problem work = *pb;
    const afsim_lsa_axis *other = pe_x ? &ph->ya : &ph->xa;
    const double *ov = pe_x ? ph->y : ph->x;
    size_t no = pe_x ? ny : nx;
    for (size_t i = 0; i < no; i++) {
      afsim_lsa_set(&work, other->param, ov[i]);
      afsim_lsa_analytic an;
      afsim_lsa_analytic_eval(&work.model, afsim_lsa_kappa(&work), &an);
      double pe = an.pe_eq13;
      const afsim_lsa_axis *pa = pe_x ? &ph->xa : &ph->ya;
      if (!(pe >= pa->start && pe <= pa->stop)) pe = NAN;
      ex[i] = pe_x ? pe : ov[i];
      ey[i] = pe_x ? ov[i] : pe;
      have_eq13 |= isfinite(pe);
    }
    if (have_eq13) afsim_figure_line(fig, no, ex, ey, AFSIM_BLACK, AFSIM_DASHED, 2);
  }
  const char *labels[5] = {"stable", "oscillatory", "stationary", "computed boundary", "Eq. (13)"};
  const afsim_rgb lcol[5] = {AFSIM_BROWN, AFSIM_PALEBLUE, AFSIM_YELLOW, AFSIM_BLACK, AFSIM_BLACK};
  const int lsym[5] = {AFSIM_SYM_SQUARE, AFSIM_SYM_SQUARE, AFSIM_SYM_SQUARE, -1, -1};
  const int lsty[5] = {AFSIM_SOLID, AFSIM_SOLID, AFSIM_SOLID, AFSIM_SOLID, AFSIM_DASHED};
  afsim_figure_legend_styled(fig, have_eq13 ? 5 : 4, labels, lcol, lsym, lsty, AFSIM_LEGEND_AUTO);
  free(bx); free(by); free(ex); free(ey);
  return afsim_figure_close(fig, err);
}
