/* Figures of a sweep, by what was varied: a scalar against one key with one curve per
 * value of the others (the paper's Fig. 9), or a heat map when two keys have many values;
 * and the class of each point over the linear-stability phase diagram (Fig. 2a). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/lsa.h"
#include "afsim/plot.h"
#include "afsim/measures.h"
#include "afsim/sweep.h"

#define MAX_CURVES 8

/* The last axis with two or more numeric values before `before` (-1 if none). */
static int numeric_axis_before(const afsim_sweep_plan *plan, int before) {
  for (int a = before - 1; a >= 0; a--)
    if (plan->axes[a].numeric && plan->axes[a].count > 1) return a;
  return -1;
}

static const char *bare(const char *dotted) {
  const char *d = strchr(dotted, '.');
  return d ? d + 1 : dotted;
}

static void figure_path(const char *prefix, const char *name, char *buf, size_t len) {
  size_t n = strlen(prefix);
  int direct = n == 0 || prefix[n - 1] == '/' || prefix[n - 1] == '_' || prefix[n - 1] == '-';
  snprintf(buf, len, "%s%s%s.png", prefix, direct ? "" : "_", name);
}

/* The columns plotted by default: the headline scalar of each analysis. */
static size_t default_columns(const afsim_sweep_plan *plan, const char **cols) {
  size_t n = 0;
  for (size_t i = 0; i < afsim_measure_count(); i++) {
    const afsim_measure *m = afsim_sweep_measure(i);
    if ((plan->analyses & m->flag) && m->headline && n < 7) cols[n++] = m->headline; /* room for 8 */
  }
  if (n == 0 && !(plan->analyses & AFSIM_SWEEP_CLASSIFY)) cols[n++] = "A_max";
  return n;
}

/* Index of column name among the aggregated scalars (-1 if it is not one). */
static int stat_index(const afsim_sweep_plan *plan, const afsim_sweep_points *pts, const char *name) {
  int c = afsim_sweep_column(plan, name);
  for (size_t i = 0; i < pts->nstats; i++)
    if (pts->stat_col[i] == c) return (int)i;
  return -1;
}

afsim_status afsim_sweep_plot_check(const afsim_sweep_plan *plan, const char *const *plot, size_t nplot,
                                    afsim_error *err) {
  if (numeric_axis_before(plan, (int)plan->naxes) < 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT,
                           "--png-prefix: the figures need a varied number key with at least two values");
  for (size_t i = 0; i < nplot; i++) {
    int c = afsim_sweep_column(plan, plot[i]);
    if (c < plan->col_first_stat || c == plan->col_class)
      return afsim_error_set(err, AFSIM_ERR_INPUT,
                             "--plot %s: not a scalar of this sweep (columns from wall_s on, except class; the "
                             "analyses given with --analyze add theirs)",
                             plot[i]);
  }
  return AFSIM_OK;
}

/* Points between two consecutive values of axis a in the point order (the product of the later axes' counts). */
static size_t axis_stride(const afsim_sweep_plan *plan, int a) {
  size_t stride = 1;
  for (size_t b = (size_t)a + 1; b < plan->naxes; b++) stride *= plan->axes[b].count;
  return stride;
}

/* Smallest and largest value of an axis. */
static void axis_extent(const afsim_sweep_axis *X, double *lo, double *hi) {
  double xmin = X->values[0], xmax = X->values[0];
  for (size_t i = 0; i < X->count; i++) xmin = fmin(xmin, X->values[i]), xmax = fmax(xmax, X->values[i]);
  *lo = xmin;
  *hi = xmax;
}

/* The entries of a figure legend, added one by one. */
typedef struct legend {
  const char *labels[MAX_CURVES + AFSIM_NCLASSES + 1];
  afsim_rgb colors[MAX_CURVES + AFSIM_NCLASSES + 1];
  int syms[MAX_CURVES + AFSIM_NCLASSES + 1];
  size_t n;
} legend;

/* Append one entry to lg. */
static void legend_add(legend *lg, const char *label, afsim_rgb color, int sym) {
  lg->labels[lg->n] = label;
  lg->colors[lg->n] = color;
  lg->syms[lg->n] = sym;
  lg->n++;
}

/* Draw lg in the current panel, if it has entries. */
static void legend_draw(afsim_figure *fig, const legend *lg) {
  if (lg->n) afsim_figure_legend(fig, lg->n, lg->labels, lg->colors, lg->syms);
}

/* The points of one scalar (stat si) of the curves against axis xa: curve c is combination c of the other axes. */
typedef struct curve_grid {
  const afsim_sweep_plan *plan;
  const afsim_sweep_points *pts;
  const afsim_sweep_axis *X;
  int xa, si;
  size_t nx, ncurves, stride, ns;
} curve_grid;

/* Combination c of the other axes -> the point of x index i. */
static size_t point_of(const curve_grid *g, size_t c, size_t i) {
  return (c / g->stride) * g->nx * g->stride + i * g->stride + c % g->stride;
}

/* Range of mean +- std over every finite point of the curves ([0, 1] if none). */
static void curves_yrange(const curve_grid *g, double *ymin_out, double *ymax_out) {
  double ymin = INFINITY, ymax = -INFINITY;
  for (size_t c = 0; c < g->ncurves; c++)
    for (size_t i = 0; i < g->nx; i++) {
      size_t p = point_of(g, c, i);
      double m = g->pts->mean[p * g->ns + (size_t)g->si], s = g->pts->std[p * g->ns + (size_t)g->si];
      if (!isfinite(m)) continue;
      if (!isfinite(s)) s = 0;
      ymin = fmin(ymin, m - s);
      ymax = fmax(ymax, m + s);
    }
  if (!isfinite(ymin)) ymin = 0, ymax = 1;
  *ymin_out = ymin;
  *ymax_out = ymax;
}

/* Label of curve c: the other varied axes' values at its combination (empty if none varies). */
static void curve_label(const curve_grid *g, size_t c, char *label, size_t len) {
  const afsim_sweep_plan *plan = g->plan;
  size_t idx[AFSIM_SWEEP_MAX_AXES], n = 0;
  afsim_sweep_run_coords(plan, point_of(g, c, 0) * (size_t)plan->seeds, idx, NULL);
  label[0] = '\0';
  for (size_t a = 0; a < plan->naxes; a++)
    if ((int)a != g->xa && plan->axes[a].count > 1 && n < len)
      n += (size_t)snprintf(label + n, len - n, "%s%s = %s", n ? ", " : "", bare(plan->axes[a].name),
                            plan->axes[a].texts[idx[a]]);
}

/* Draw curve c (line, points and, over several seeds, error bars); buf holds 4 nx doubles. */
static void draw_curve(afsim_figure *fig, const curve_grid *g, size_t c, afsim_rgb color, afsim_symbol symbol,
                       double *buf) {
  size_t nx = g->nx;
  double *x = buf, *y = x + nx, *lo = y + nx, *hi = lo + nx;
  for (size_t i = 0; i < nx; i++) {
    size_t p = point_of(g, c, i);
    double m = g->pts->mean[p * g->ns + (size_t)g->si], s = g->pts->std[p * g->ns + (size_t)g->si];
    x[i] = g->X->values[i];
    y[i] = m;
    lo[i] = isfinite(m) && isfinite(s) ? m - s : NAN;
    hi[i] = isfinite(m) && isfinite(s) ? m + s : NAN;
  }
  afsim_figure_line(fig, nx, x, y, color, AFSIM_SOLID, 1);
  afsim_figure_points(fig, nx, x, y, color, symbol, 1.2);
  if (g->plan->seeds > 1) afsim_figure_errorbars(fig, nx, x, lo, hi, color);
}

/* Mark with a grey cross at height y_mark each x where every run of some curve failed; buf: 2 nx doubles. */
static void mark_failed(afsim_figure *fig, const curve_grid *g, double y_mark, double *buf, legend *lg) {
  /* (blow-up) so that a gap in a curve reads as "failed" and not as "not swept" */
  double *x = buf, *y = x + g->nx;
  size_t nfailed = 0;
  for (size_t i = 0; i < g->nx; i++) {
    int all_failed = 0;
    for (size_t c = 0; c < g->ncurves; c++) {
      size_t p = point_of(g, c, i);
      all_failed |= g->pts->failed[p] == g->pts->runs[p];
    }
    if (!all_failed) continue;
    x[nfailed] = g->X->values[i];
    y[nfailed] = y_mark;
    nfailed++;
  }
  if (nfailed) {
    afsim_figure_points(fig, nfailed, x, y, AFSIM_GREY, AFSIM_SYM_CROSS, 1.0);
    legend_add(lg, "every run failed", AFSIM_GREY, AFSIM_SYM_CROSS);
  }
}

/* A scalar against the x axis: one curve per combination of the other axes. */
static afsim_status plot_curves(const afsim_sweep_plan *plan, const afsim_sweep_points *pts, int xa, int si,
                                const char *path, afsim_error *err) {
  const afsim_sweep_axis *X = &plan->axes[xa];
  size_t nx = X->count, ncomb = plan->npoints / nx;
  curve_grid g = {plan, pts, X, xa, si, nx, ncomb < MAX_CURVES ? ncomb : MAX_CURVES, axis_stride(plan, xa),
                  pts->nstats};
  const char *name = plan->columns[pts->stat_col[si]];
  double *buf = malloc(4 * nx * sizeof(double));
  if (!buf) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  double ymin, ymax, xmin, xmax;
  curves_yrange(&g, &ymin, &ymax);
  double pad = ymax > ymin ? 0.05 * (ymax - ymin) : fmax(0.5, 0.1 * fabs(ymax));
  axis_extent(X, &xmin, &xmax);
  double xpad = 0.03 * (xmax - xmin);

  afsim_figure *fig;
  afsim_status st = afsim_figure_open(&fig, path, 900, 650, 1, 1, err);
  if (st != AFSIM_OK) {
    free(buf);
    return st;
  }
  char title[256];
  snprintf(title, sizeof title, "%s%s%s", name, plan->seeds > 1 ? " (mean and std over seeds)" : "",
           ncomb > g.ncurves ? " - first 8 curves" : "");
  afsim_figure_panel(fig, 0, 0, xmin - xpad, xmax + xpad, ymin - pad, ymax + pad, bare(X->name), name, title, 0);
  static const afsim_symbol symbols[MAX_CURVES] = {AFSIM_SYM_CIRCLE, AFSIM_SYM_DIAMOND, AFSIM_SYM_SQUARE,
                                                   AFSIM_SYM_TRIANGLE, AFSIM_SYM_STAR, AFSIM_SYM_CROSS,
                                                   AFSIM_SYM_DOT, AFSIM_SYM_CIRCLE};
  const afsim_rgb colors[MAX_CURVES] = {AFSIM_BLUE,  AFSIM_RED,  AFSIM_GREEN, AFSIM_ORANGE,
                                        AFSIM_BROWN, AFSIM_GREY, AFSIM_BLACK, AFSIM_PALEBLUE};
  char labels[MAX_CURVES][256];
  legend lg = {.n = 0};
  for (size_t c = 0; c < g.ncurves; c++) {
    draw_curve(fig, &g, c, colors[c], symbols[c], buf);
    curve_label(&g, c, labels[c], sizeof labels[c]);
    if (labels[c][0]) legend_add(&lg, labels[c], colors[c], symbols[c]);
  }
  mark_failed(fig, &g, ymin - 0.5 * pad, buf, &lg);
  legend_draw(fig, &lg);
  free(buf);
  return afsim_figure_close(fig, err);
}

/* Two keys with many values: the scalar as a heat map over them. */
static afsim_status plot_heatmap(const afsim_sweep_plan *plan, const afsim_sweep_points *pts, int xa, int ya, int si,
                                 const char *path, afsim_error *err) {
  const afsim_sweep_axis *X = &plan->axes[xa], *Y = &plan->axes[ya];
  size_t nx = X->count, ny = Y->count, ns = pts->nstats;
  double *z = malloc(nx * ny * sizeof(double));
  if (!z) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  size_t sx = axis_stride(plan, xa), sy = axis_stride(plan, ya);
  /* the image runs from the smallest value up: a descending axis is read backwards; the
   * other axes at their first value; cells are centred on equally spaced values */
  int flip_x = X->values[nx - 1] < X->values[0], flip_y = Y->values[ny - 1] < Y->values[0];
  for (size_t j = 0; j < ny; j++)
    for (size_t i = 0; i < nx; i++) {
      size_t ii = flip_x ? nx - 1 - i : i, jj = flip_y ? ny - 1 - j : j;
      z[j * nx + i] = pts->mean[(jj * sy + ii * sx) * ns + (size_t)si];
    }
  double xlo = fmin(X->values[0], X->values[nx - 1]), xhi = fmax(X->values[0], X->values[nx - 1]);
  double ylo = fmin(Y->values[0], Y->values[ny - 1]), yhi = fmax(Y->values[0], Y->values[ny - 1]);
  double dx = (xhi - xlo) / (double)(nx - 1), dy = (yhi - ylo) / (double)(ny - 1);
  const char *name = plan->columns[pts->stat_col[si]];
  afsim_figure *fig;
  afsim_status st = afsim_figure_open(&fig, path, 900, 700, 1, 1, err);
  if (st != AFSIM_OK) {
    free(z);
    return st;
  }
  double x0 = xlo - dx / 2, x1 = xhi + dx / 2, y0 = ylo - dy / 2, y1 = yhi + dy / 2;
  afsim_figure_panel(fig, 0, 0, x0, x1, y0, y1, bare(X->name), bare(Y->name), name, 0);
  afsim_figure_image(fig, nx, ny, z, x0, x1, y0, y1, 0, 0, AFSIM_CMAP_VIRIDIS, name);
  free(z);
  return afsim_figure_close(fig, err);
}

/* The stability phase diagram over keys X, Y at the plan's first point (NULL if a key does not enter it). */
static afsim_lsa_phase *lsa_background(const afsim_sweep_plan *plan, const afsim_sweep_axis *X,
                                       const afsim_sweep_axis *Y, double hx, double hy) {
  /* over the points' box padded by hx, hy, or else over the box itself */
  double xmin, xmax, ymin, ymax;
  axis_extent(X, &xmin, &xmax);
  axis_extent(Y, &ymin, &ymax);
  afsim_lsa_phase *ph = NULL;
  afsim_lsa_param px, py;
  afsim_error e;
  afsim_config cfg;
  if (afsim_lsa_param_lookup(X->name, &px, NULL, &e) == AFSIM_OK &&
      afsim_lsa_param_lookup(Y->name, &py, NULL, &e) == AFSIM_OK &&
      afsim_sweep_run_config(plan, 0, &cfg, &e) == AFSIM_OK) {
    afsim_lsa_problem pb;
    afsim_lsa_problem_from_config(&pb, &cfg);
    afsim_lsa_axis ax = {px, xmin - hx, xmax + hx, 201}, ay = {py, ymin - hy, ymax + hy, 201};
    if (afsim_lsa_phase_compute(&pb, &ax, &ay, 0, 1e-6, &ph, &e) != AFSIM_OK) {
      /* e.g. R < 0 at the padded corner: the box of the points themselves */
      ax.start = xmin, ax.stop = xmax, ay.start = ymin, ay.stop = ymax;
      if (afsim_lsa_phase_compute(&pb, &ax, &ay, 0, 1e-6, &ph, &e) != AFSIM_OK) ph = NULL;
    }
  }
  return ph;
}

/* Draw the stability classes of ph as the background, with their boundaries. */
static void draw_lsa(afsim_figure *fig, const afsim_lsa_phase *ph) {
  const afsim_rgb lsa_colors[3] = {AFSIM_BROWN, AFSIM_PALEBLUE, AFSIM_YELLOW};
  double cx = 0.5 * (ph->x[1] - ph->x[0]), cy = 0.5 * (ph->y[1] - ph->y[0]);
  afsim_figure_classes(fig, ph->nx, ph->ny, ph->cls, ph->x[0] - cx, ph->x[ph->nx - 1] + cx, ph->y[0] - cy,
                       ph->y[ph->ny - 1] + cy, 3, lsa_colors);
  /* the boundaries as y(x) along columns and as x(y) along rows: a boundary parallel to
   * the y axis (the stable / oscillatory onset at fixed Pe) appears only in the second */
  afsim_figure_line(fig, ph->nx, ph->x, ph->col_stable, AFSIM_BLACK, AFSIM_SOLID, 1.5);
  afsim_figure_line(fig, ph->nx, ph->x, ph->col_oscillatory, AFSIM_BLACK, AFSIM_SOLID, 1.5);
  afsim_figure_line(fig, ph->ny, ph->row_stable, ph->y, AFSIM_BLACK, AFSIM_SOLID, 1.5);
  afsim_figure_line(fig, ph->ny, ph->row_oscillatory, ph->y, AFSIM_BLACK, AFSIM_SOLID, 1.5);
}

static const afsim_symbol class_symbol[AFSIM_NCLASSES] = {AFSIM_SYM_CIRCLE,  AFSIM_SYM_SQUARE, AFSIM_SYM_TRIANGLE,
                                                          AFSIM_SYM_DIAMOND, AFSIM_SYM_STAR,   AFSIM_SYM_CROSS};

/* Draw each point of the (xa, ya) plane in the symbol of its most frequent class; lg gets the classes drawn. */
static void draw_class_points(afsim_figure *fig, const afsim_sweep_plan *plan, const afsim_sweep_points *pts, int xa,
                              int ya, legend *lg) {
  const afsim_sweep_axis *X = &plan->axes[xa], *Y = &plan->axes[ya];
  size_t sx = axis_stride(plan, xa), sy = axis_stride(plan, ya);
  int present[AFSIM_NCLASSES] = {0}, any_failed = 0;
  for (int c = -1; c < AFSIM_NCLASSES; c++) {
    for (size_t j = 0; j < Y->count; j++)
      for (size_t i = 0; i < X->count; i++) {
        size_t p = j * sy + i * sx; /* the other axes at their first value */
        if (pts->class_mode[p] != c) continue;
        double x = X->values[i], y = Y->values[j];
        if (c < 0) afsim_figure_points(fig, 1, &x, &y, AFSIM_GREY, AFSIM_SYM_DOT, 1.5); /* every run failed */
        else afsim_figure_points(fig, 1, &x, &y, AFSIM_BLACK, class_symbol[c], 1.5);
        if (c >= 0) present[c] = 1;
        else any_failed = 1;
      }
  }
  for (int c = 0; c < AFSIM_NCLASSES; c++)
    if (present[c]) legend_add(lg, afsim_class_name((afsim_pattern_class)c), AFSIM_BLACK, class_symbol[c]);
  if (any_failed) legend_add(lg, "every run failed", AFSIM_GREY, AFSIM_SYM_DOT);
}

/* The most frequent class of each point over the stability phase diagram. */
static afsim_status plot_classes(const afsim_sweep_plan *plan, const afsim_sweep_points *pts, int xa, int ya,
                                 const char *path, afsim_error *err) {
  const afsim_sweep_axis *X = &plan->axes[xa], *Y = &plan->axes[ya];
  double xmin, xmax, ymin, ymax;
  axis_extent(X, &xmin, &xmax);
  axis_extent(Y, &ymin, &ymax);
  double hx = 0.5 * (xmax - xmin) / (double)(X->count - 1), hy = 0.5 * (ymax - ymin) / (double)(Y->count - 1);

  /* background: the linear-stability classes of the two keys, if both enter it */
  afsim_lsa_phase *ph = lsa_background(plan, X, Y, hx, hy);
  double bx0 = xmin - hx, bx1 = xmax + hx, by0 = ymin - hy, by1 = ymax + hy;
  afsim_figure *fig;
  afsim_status st = afsim_figure_open(&fig, path, 900, 700, 1, 1, err);
  if (st != AFSIM_OK) {
    afsim_lsa_phase_free(ph);
    return st;
  }
  afsim_figure_panel(fig, 0, 0, bx0, bx1, by0, by1, bare(X->name), bare(Y->name),
                     ph ? "classes over the stability diagram (brown stable, pale blue oscillatory, yellow stationary)"
                        : "classes of the simulations",
                     0);
  if (ph) draw_lsa(fig, ph);
  legend lg = {.n = 0};
  draw_class_points(fig, plan, pts, xa, ya, &lg);
  legend_draw(fig, &lg);
  afsim_lsa_phase_free(ph);
  return afsim_figure_close(fig, err);
}

afsim_status afsim_sweep_plot(const afsim_sweep_plan *plan, const afsim_sweep_points *pts, const char *prefix,
                              const char *const *plot, size_t nplot, int *written, afsim_error *err) {
  if (written) *written = 0;
  afsim_status st = afsim_sweep_plot_check(plan, plot, nplot, err);
  if (st != AFSIM_OK) return st;
  int xa = numeric_axis_before(plan, (int)plan->naxes), ya = numeric_axis_before(plan, xa);
  const char *defaults[8];
  if (!plot) {
    nplot = default_columns(plan, defaults);
    plot = defaults;
  }
  size_t ncurves = plan->npoints / plan->axes[xa].count;
  /* many curves over two keys read better as a heat map */
  int heat = ncurves > MAX_CURVES && ya >= 0 && ncurves == plan->axes[ya].count;
  char path[AFSIM_PATH_LEN + 128];
  for (size_t i = 0; i < nplot; i++) {
    int si = stat_index(plan, pts, plot[i]);
    figure_path(prefix, plot[i], path, sizeof path);
    st = heat ? plot_heatmap(plan, pts, xa, ya, si, path, err) : plot_curves(plan, pts, xa, si, path, err);
    if (st != AFSIM_OK) return st;
    if (written) (*written)++;
  }
  if (plan->col_class >= 0 && ya >= 0) {
    figure_path(prefix, "classes", path, sizeof path);
    if ((st = plot_classes(plan, pts, xa, ya, path, err)) != AFSIM_OK) return st;
    if (written) (*written)++;
  }
  return AFSIM_OK;
}
