/* Figures with PLplot's cairo devices (include/afsim/plot.h).
 *
 * The drawing calls do not talk to PLplot: they record what to draw, per panel, with
 * copies of the data. afsim_figure_close() then lays the page out knowing everything
 * (which panels carry a colour bar, whether the figure has a shared one) and renders it
 * under one process-wide lock, because PLplot keeps global state. So figures can be
 * built concurrently by several threads (sweeps) and only the rendering is serialised;
 * a figure never shows a half-drawn panel, and the file appears under its final name
 * only when complete (it is written to PATH.tmp-<pid>-<n> and renamed). */
#include "afsim/plot.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <plplot.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "afsim/colormap.h"
#include "afsim/config.h"
#include "io/commit.h"

typedef enum op_kind {
  OP_LINE, OP_LINE3D, OP_POINTS, OP_ERRORBARS, OP_IMAGE, OP_CLASSES, OP_LEGEND, OP_TEXT
} op_kind;

/* One recorded drawing call; arrays and strings are owned copies. */
typedef struct op {
  op_kind kind;
  struct op *next;
  size_t n, nx, ny;
  double *x, *y, *z;           /* coordinates, or z image (ny rows of nx) */
  signed char *cls;
  afsim_rgb color;
  afsim_rgb *colors;           /* classes: ncolors = n; legend: n */
  int *symbols;                /* legend */
  int *styles;                 /* legend: line style per entry (NULL: solid) */
  int legend_pos;              /* legend: afsim_legend_pos */
  char **labels;               /* legend */
  int style, symbol;
  double size;                 /* line width or symbol scale */
  double box[4];               /* image extent xmin, xmax, ymin, ymax; text position in box[0..1] */
  double zmin, zmax;
  afsim_colormap cmap;
  char *text;                  /* colour-bar label or text */
} op;

typedef struct panel {
  int used, is3d, flags;
  double xmin, xmax, ymin, ymax;
  double lo[3], hi[3], alt, az;
  char *xlabel, *ylabel, *zlabel, *title;
  int has_bar;                 /* an image in this panel has its own colour bar */
  int legend_outside;          /* set while rendering: the legend is right of the plot */
  op *first, *last;
} panel;

struct afsim_figure {
  char path[AFSIM_PATH_LEN];
  char tmp[AFSIM_PATH_LEN + 64];
  const char *device;
  int width, height, cols, rows;
  panel *panels;
  panel *current;
  int shared_bar;
  double bar_zmin, bar_zmax;
  afsim_colormap bar_cmap;
  char *bar_label;
  afsim_error err;             /* first recording error (bad panel index, no memory) */
};

static pthread_mutex_t plplot_lock = PTHREAD_MUTEX_INITIALIZER;
static atomic_uint temp_counter;

/* PLplot reports non-fatal problems through plabort(), which prints unless the stream
 * has an error buffer (plsError); the message becomes the figure's error instead. Only
 * used under plplot_lock. */
static PLINT plplot_errcode;
static char plplot_message[1100];

/* Colour-map indices: cmap0 0 is the background, 1 the foreground, 2 the colour of the
 * element being drawn, 3.. the legend entries. */
enum { COL_BG = 0, COL_FG = 1, COL_DRAW = 2, COL_LEGEND = 3, NCMAP0 = 64 };

static char *dup_string(const char *s) {
  if (!s) s = "";
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

static double *dup_doubles(const double *v, size_t n) {
  if (!v || n == 0) return NULL;
  double *d = malloc(n * sizeof *d);
  if (d) memcpy(d, v, n * sizeof *d);
  return d;
}

static void note_error(afsim_figure *fig, afsim_status st, const char *what) {
  if (fig->err.status == AFSIM_OK) afsim_error_set(&fig->err, st, "figure %s: %s", fig->path, what);
}

static void free_op(op *o) {
  free(o->x);
  free(o->y);
  free(o->z);
  free(o->cls);
  free(o->colors);
  free(o->symbols);
  free(o->styles);
  if (o->labels)
    for (size_t i = 0; i < o->n; i++) free(o->labels[i]);
  free(o->labels);
  free(o->text);
  free(o);
}

static void free_figure(afsim_figure *fig) {
  if (!fig) return;
  for (int p = 0; fig->panels && p < fig->cols * fig->rows; p++) {
    panel *pn = &fig->panels[p];
    for (op *o = pn->first, *next; o; o = next) {
      next = o->next;
      free_op(o);
    }
    free(pn->xlabel);
    free(pn->ylabel);
    free(pn->zlabel);
    free(pn->title);
  }
  free(fig->panels);
  free(fig->bar_label);
  free(fig);
}

/* A new op appended to the current panel, or NULL (error noted). */
static op *new_op(afsim_figure *fig, op_kind kind) {
  if (!fig || fig->err.status != AFSIM_OK) return NULL;
  if (!fig->current) {
    note_error(fig, AFSIM_ERR_INPUT, "drawing before afsim_figure_panel selected a panel");
    return NULL;
  }
  op *o = calloc(1, sizeof *o);
  if (!o) {
    note_error(fig, AFSIM_ERR_NOMEM, "out of memory");
    return NULL;
  }
  o->kind = kind;
  if (fig->current->last) fig->current->last->next = o;
  else fig->current->first = o;
  fig->current->last = o;
  return o;
}

static void op_nomem(afsim_figure *fig) { note_error(fig, AFSIM_ERR_NOMEM, "out of memory"); }

/* ------------------------------------------------------------------ opening */

static const char *device_for(const char *path) {
  const char *dot = strrchr(path, '.');
  const char *slash = strrchr(path, '/');
  if (!dot || (slash && dot < slash)) return NULL;
  if (strcmp(dot, ".png") == 0) return "pngcairo";
  if (strcmp(dot, ".svg") == 0) return "svgcairo";
  if (strcmp(dot, ".pdf") == 0) return "pdfcairo";
  return NULL;
}

afsim_status afsim_figure_open(afsim_figure **figp, const char *path, int width, int height, int cols, int rows,
                               afsim_error *err) {
  *figp = NULL;
  if (!path || !*path) return afsim_error_set(err, AFSIM_ERR_INPUT, "figure: empty file name");
  const char *device = device_for(path);
  if (!device)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "figure %s: unknown extension (use .png, .svg or .pdf)", path);
  if (strlen(path) >= AFSIM_PATH_LEN) return afsim_error_set(err, AFSIM_ERR_INPUT, "figure %s: path too long", path);
  if (width < 16 || height < 16 || width > 20000 || height > 20000)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "figure %s: size %d x %d out of range (16..20000)", path, width,
                           height);
  if (cols < 1 || rows < 1 || cols * rows > 256)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "figure %s: %d x %d panels out of range", path, cols, rows);

  afsim_figure *fig = calloc(1, sizeof *fig);
  if (!fig) return afsim_error_set(err, AFSIM_ERR_NOMEM, "figure %s: out of memory", path);
  fig->panels = calloc((size_t)cols * (size_t)rows, sizeof *fig->panels);
  if (!fig->panels) {
    free(fig);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "figure %s: out of memory", path);
  }
  snprintf(fig->path, sizeof fig->path, "%s", path);
  fig->device = device;
  fig->width = width;
  fig->height = height;
  fig->cols = cols;
  fig->rows = rows;
  afsim_error_clear(&fig->err);

  /* Create the temporary file now, so that an unwritable place fails at open and PLplot
   * (which would retry and then exit() on a file it cannot open) always finds it. */
  int fd = -1;
  for (int tries = 0; tries < 100 && fd < 0; tries++) {
    snprintf(fig->tmp, sizeof fig->tmp, "%s.tmp-%ld-%u", path, (long)getpid(), atomic_fetch_add(&temp_counter, 1));
    fd = open(fig->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    int e = errno;
    free_figure(fig);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "figure %s: cannot create the file (%s)", path, strerror(e));
  }
  close(fd);
  *figp = fig;
  return AFSIM_OK;
}

/* ------------------------------------------------------------------ recording */

static panel *select_panel(afsim_figure *fig, int col, int row) {
  if (!fig || fig->err.status != AFSIM_OK) return NULL;
  if (col < 0 || col >= fig->cols || row < 0 || row >= fig->rows) {
    char what[96];
    snprintf(what, sizeof what, "panel (%d, %d) outside the %d x %d grid", col, row, fig->cols, fig->rows);
    note_error(fig, AFSIM_ERR_INPUT, what);
    fig->current = NULL;
    return NULL;
  }
  panel *p = &fig->panels[row * fig->cols + col];
  free(p->xlabel);
  free(p->ylabel);
  free(p->zlabel);
  free(p->title);
  p->xlabel = p->ylabel = p->zlabel = p->title = NULL;
  p->used = 1;
  fig->current = p;
  return p;
}

void afsim_figure_panel(afsim_figure *fig, int col, int row, double xmin, double xmax, double ymin, double ymax,
                        const char *xlabel, const char *ylabel, const char *title, int axis_flags) {
  panel *p = select_panel(fig, col, row);
  if (!p) return;
  if (!(xmin < xmax) || !(ymin < ymax) || !isfinite(xmin) || !isfinite(xmax) || !isfinite(ymin) ||
      !isfinite(ymax) || ((axis_flags & AFSIM_AXIS_LOGX) && !(xmin > 0)) ||
      ((axis_flags & AFSIM_AXIS_LOGY) && !(ymin > 0))) {
    char what[160];
    snprintf(what, sizeof what, "panel (%d, %d): bad range x [%g, %g], y [%g, %g]", col, row, xmin, xmax, ymin,
             ymax);
    note_error(fig, AFSIM_ERR_INPUT, what);
    fig->current = NULL;
    return;
  }
  p->is3d = 0;
  p->flags = axis_flags;
  p->xmin = xmin;
  p->xmax = xmax;
  p->ymin = ymin;
  p->ymax = ymax;
  p->xlabel = dup_string(xlabel);
  p->ylabel = dup_string(ylabel);
  p->title = dup_string(title);
  if (!p->xlabel || !p->ylabel || !p->title) op_nomem(fig);
}

void afsim_figure_panel3d(afsim_figure *fig, int col, int row, const double lo[3], const double hi[3],
                          const char *xlabel, const char *ylabel, const char *zlabel, const char *title, double alt,
                          double az) {
  panel *p = select_panel(fig, col, row);
  if (!p) return;
  for (int k = 0; k < 3; k++) {
    if (!(lo[k] < hi[k]) || !isfinite(lo[k]) || !isfinite(hi[k])) {
      note_error(fig, AFSIM_ERR_INPUT, "3D panel: each range needs lo < hi (finite)");
      fig->current = NULL;
      return;
    }
    p->lo[k] = lo[k];
    p->hi[k] = hi[k];
  }
  p->is3d = 1;
  p->flags = 0;
  p->alt = alt;
  p->az = az;
  p->xlabel = dup_string(xlabel);
  p->ylabel = dup_string(ylabel);
  p->zlabel = dup_string(zlabel);
  p->title = dup_string(title);
  if (!p->xlabel || !p->ylabel || !p->zlabel || !p->title) op_nomem(fig);
}

void afsim_figure_line(afsim_figure *fig, size_t n, const double *x, const double *y, afsim_rgb color,
                       afsim_line_style style, double width) {
  op *o = new_op(fig, OP_LINE);
  if (!o || n == 0) return;
  o->n = n;
  o->x = dup_doubles(x, n);
  o->y = dup_doubles(y, n);
  o->color = color;
  o->style = style;
  o->size = width;
  if (!o->x || !o->y) op_nomem(fig);
}

void afsim_figure_line3d(afsim_figure *fig, size_t n, const double *x, const double *y, const double *z,
                         afsim_rgb color) {
  op *o = new_op(fig, OP_LINE3D);
  if (!o || n == 0) return;
  o->n = n;
  o->x = dup_doubles(x, n);
  o->y = dup_doubles(y, n);
  o->z = dup_doubles(z, n);
  o->color = color;
  if (!o->x || !o->y || !o->z) op_nomem(fig);
}

void afsim_figure_points(afsim_figure *fig, size_t n, const double *x, const double *y, afsim_rgb color,
                         afsim_symbol symbol, double size) {
  op *o = new_op(fig, OP_POINTS);
  if (!o || n == 0) return;
  o->n = n;
  o->x = dup_doubles(x, n);
  o->y = dup_doubles(y, n);
  o->color = color;
  o->symbol = symbol;
  o->size = size;
  if (!o->x || !o->y) op_nomem(fig);
}

void afsim_figure_errorbars(afsim_figure *fig, size_t n, const double *x, const double *ylo, const double *yhi,
                            afsim_rgb color) {
  op *o = new_op(fig, OP_ERRORBARS);
  if (!o || n == 0) return;
  o->n = n;
  o->x = dup_doubles(x, n);
  o->y = dup_doubles(ylo, n);
  o->z = dup_doubles(yhi, n);
  o->color = color;
  if (!o->x || !o->y || !o->z) op_nomem(fig);
}

void afsim_figure_image(afsim_figure *fig, size_t nx, size_t ny, const double *z, double xmin, double xmax,
                        double ymin, double ymax, double zmin, double zmax, afsim_colormap cmap,
                        const char *cbar_label) {
  op *o = new_op(fig, OP_IMAGE);
  if (!o || nx == 0 || ny == 0) return;
  o->nx = nx;
  o->ny = ny;
  o->z = dup_doubles(z, nx * ny);
  o->box[0] = xmin;
  o->box[1] = xmax;
  o->box[2] = ymin;
  o->box[3] = ymax;
  o->zmin = zmin;
  o->zmax = zmax;
  o->cmap = cmap;
  if (cbar_label) {
    o->text = dup_string(cbar_label);
    fig->current->has_bar = 1;
    if (!o->text) op_nomem(fig);
  }
  if (!o->z) op_nomem(fig);
}

void afsim_figure_classes(afsim_figure *fig, size_t nx, size_t ny, const signed char *cls, double xmin,
                          double xmax, double ymin, double ymax, size_t ncolors, const afsim_rgb *colors) {
  op *o = new_op(fig, OP_CLASSES);
  if (!o || nx == 0 || ny == 0 || ncolors == 0) return;
  o->nx = nx;
  o->ny = ny;
  o->n = ncolors;
  o->cls = malloc(nx * ny);
  o->colors = malloc(ncolors * sizeof *o->colors);
  if (!o->cls || !o->colors) {
    op_nomem(fig);
    return;
  }
  memcpy(o->cls, cls, nx * ny);
  memcpy(o->colors, colors, ncolors * sizeof *colors);
  o->box[0] = xmin;
  o->box[1] = xmax;
  o->box[2] = ymin;
  o->box[3] = ymax;
}

void afsim_figure_legend(afsim_figure *fig, size_t n, const char *const *labels, const afsim_rgb *colors,
                         const int *symbols) {
  op *o = new_op(fig, OP_LEGEND);
  if (!o || n == 0) return;
  if (n > NCMAP0 - COL_LEGEND) n = NCMAP0 - COL_LEGEND;
  o->labels = calloc(n, sizeof *o->labels);
  o->colors = malloc(n * sizeof *o->colors);
  o->symbols = malloc(n * sizeof *o->symbols);
  if (!o->labels || !o->colors || !o->symbols) {
    op_nomem(fig);
    return;
  }
  o->n = n;
  for (size_t i = 0; i < n; i++) {
    o->labels[i] = dup_string(labels[i]);
    if (!o->labels[i]) op_nomem(fig);
    o->colors[i] = colors[i];
    o->symbols[i] = symbols ? symbols[i] : -1;
  }
}

void afsim_figure_legend_styled(afsim_figure *fig, size_t n, const char *const *labels, const afsim_rgb *colors,
                                const int *symbols, const int *styles, afsim_legend_pos pos) {
  afsim_figure_legend(fig, n, labels, colors, symbols);
  op *o = fig && fig->current ? fig->current->last : NULL;
  if (!o || o->kind != OP_LEGEND || o->n == 0) return;
  o->legend_pos = (int)pos;
  if (styles) {
    o->styles = malloc(o->n * sizeof *o->styles);
    if (!o->styles) {
      op_nomem(fig);
      return;
    }
    for (size_t i = 0; i < o->n; i++) o->styles[i] = styles[i];
  }
}

void afsim_figure_text(afsim_figure *fig, double x, double y, const char *text) {
  op *o = new_op(fig, OP_TEXT);
  if (!o) return;
  o->box[0] = x;
  o->box[1] = y;
  o->text = dup_string(text);
  if (!o->text) op_nomem(fig);
}

void afsim_figure_colorbar(afsim_figure *fig, double zmin, double zmax, afsim_colormap cmap, const char *label) {
  if (!fig || fig->err.status != AFSIM_OK) return;
  free(fig->bar_label);
  fig->bar_label = dup_string(label);
  if (!fig->bar_label) op_nomem(fig);
  fig->shared_bar = 1;
  fig->bar_zmin = zmin;
  fig->bar_zmax = zmax;
  fig->bar_cmap = cmap;
}

/* ------------------------------------------------------------------ rendering */

static void use_colour(afsim_rgb c) {
  plscol0(COL_DRAW, c.r, c.g, c.b);
  plcol0(COL_DRAW);
}

/* cmap1 for a colour map (the maps are in src/io/colormap.c). */
static void set_colormap(afsim_colormap cmap) {
  const double *pos, *r, *g, *b;
  PLINT n = (PLINT)afsim_colormap_points(cmap, &pos, &r, &g, &b);
  plscmap1n(256);
  plscmap1l(1, n, pos, r, g, b, NULL);
}

/* World coordinate of a data value on a (possibly logarithmic) axis; NAN if it cannot be shown. */
static double axis_value(double v, int log_axis) {
  if (!isfinite(v)) return NAN;
  if (log_axis) return v > 0 ? log10(v) : NAN;
  return v;
}

/* Scratch buffers reused by the rendering of one figure. */
typedef struct scratch {
  PLFLT *a, *b, *c;
  size_t cap;
} scratch;

/* *p grown to n values; 0 (*p kept as it was) when out of memory. */
static int grow(PLFLT **p, size_t n) {
  PLFLT *q = realloc(*p, n * sizeof *q);
  if (!q) return 0;
  *p = q;
  return 1;
}

static int scratch_reserve(scratch *s, size_t n) {
  if (n <= s->cap) return 1;
  if (!grow(&s->a, n) || !grow(&s->b, n) || !grow(&s->c, n)) return 0;
  s->cap = n;
  return 1;
}

static void set_line_style(int style) {
  static const PLINT dot_mark[] = {400}, dot_space[] = {1200};
  static const PLINT dash_mark[] = {3000}, dash_space[] = {1800};
  if (style == AFSIM_DOTTED) plstyl(1, dot_mark, dot_space);
  else if (style == AFSIM_DASHED) plstyl(1, dash_mark, dash_space);
  else plstyl(0, NULL, NULL);
}

/* Glyphs (UTF-8) for the symbols; drawn with plstring so the fonts' filled shapes are used. */
static const char *symbol_glyph(int symbol) {
  switch (symbol) {
    case AFSIM_SYM_CIRCLE: return "\xe2\x97\x8f";   /* U+25CF black circle */
    case AFSIM_SYM_SQUARE: return "\xe2\x96\xa0";   /* U+25A0 black square */
    case AFSIM_SYM_TRIANGLE: return "\xe2\x96\xb2"; /* U+25B2 black up-pointing triangle */
    case AFSIM_SYM_DIAMOND: return "\xe2\x97\x86";  /* U+25C6 black diamond */
    case AFSIM_SYM_STAR: return "\xe2\x98\x85";     /* U+2605 black star */
    case AFSIM_SYM_CROSS: return "\xc3\x97";        /* U+00D7 multiplication sign */
    case AFSIM_SYM_DOT:
    default: return "\xe2\x80\xa2";                 /* U+2022 bullet */
  }
}

/* Polyline split at non-finite points (each finite run of >= 2 points is drawn). */
static void draw_polyline(size_t n, const PLFLT *x, const PLFLT *y, const PLFLT *z) {
  size_t start = 0;
  while (start < n) {
    while (start < n && !(isfinite(x[start]) && isfinite(y[start]) && (!z || isfinite(z[start])))) start++;
    size_t end = start;
    while (end < n && isfinite(x[end]) && isfinite(y[end]) && (!z || isfinite(z[end]))) end++;
    if (end - start >= 2) {
      if (z) plline3((PLINT)(end - start), x + start, y + start, z + start);
      else plline((PLINT)(end - start), x + start, y + start);
    }
    start = end;
  }
}

/* Maps image corner indices to world coordinates so that the cells exactly tile
 * [xmin, xmax] x [ymin, ymax]. (Without a transform plimagefr treats the values as nodes
 * spaced (xmax - xmin) / (nx - 1) and lets the last row and column spill outside the
 * box.) Corner i of a block-averaged image is input column min(i fx, nx). */
typedef struct cell_map { double x0, dx, y0, dy; size_t fx, fy, nx, ny; } cell_map;
static void map_cells(PLFLT i, PLFLT j, PLFLT *x, PLFLT *y, PLPointer data) {
  const cell_map *m = data;
  *x = m->x0 + fmin(i * (double)m->fx, (double)m->nx) * m->dx;
  *y = m->y0 + fmin(j * (double)m->fy, (double)m->ny) * m->dy;
}

/* plimagefr wants idata[ix][iy]; z is row-major with row 0 at ymin. Values are clipped
 * to [zmin, zmax]; non-finite ones (and classes out of range) are left undrawn.
 * PLplot draws every cell as a polygon, so an image with more cells than the panel has
 * pixels (max_x, max_y) is drawn block-averaged to about one cell per pixel, which
 * looks the same and keeps long kymographs fast; class maps are drawn cell by cell. */
static int draw_image(size_t nx, size_t ny, const double *z, const signed char *cls, const double box[4],
                      double zmin, double zmax, const panel *p, double max_x, double max_y) {
  double x0 = axis_value(box[0], p->flags & AFSIM_AXIS_LOGX), x1 = axis_value(box[1], p->flags & AFSIM_AXIS_LOGX);
  double y0 = axis_value(box[2], p->flags & AFSIM_AXIS_LOGY), y1 = axis_value(box[3], p->flags & AFSIM_AXIS_LOGY);
  if (!isfinite(x0) || !isfinite(x1) || !isfinite(y0) || !isfinite(y1)) return 1;
  size_t fx = 1, fy = 1;
  if (!cls) {
    if (max_x >= 1 && (double)nx > max_x) fx = (size_t)ceil((double)nx / max_x);
    if (max_y >= 1 && (double)ny > max_y) fy = (size_t)ceil((double)ny / max_y);
  }
  size_t cnx = (nx + fx - 1) / fx, cny = (ny + fy - 1) / fy;
  PLFLT *data = malloc(cnx * cny * sizeof *data);
  PLFLT **cols = malloc(cnx * sizeof *cols);
  if (!data || !cols) {
    free(data);
    free(cols);
    return 0;
  }
  for (size_t ci = 0; ci < cnx; ci++) {
    cols[ci] = data + ci * cny;
    for (size_t cj = 0; cj < cny; cj++) {
      double sum = 0;
      size_t count = 0;
      for (size_t j = cj * fy; j < (cj + 1) * fy && j < ny; j++)
        for (size_t i = ci * fx; i < (ci + 1) * fx && i < nx; i++) {
          double v = z ? z[j * nx + i] : (double)cls[j * nx + i];
          if (cls ? !(v >= zmin && v <= zmax) : !isfinite(v)) continue;
          sum += fmin(fmax(v, zmin), zmax);
          count++;
        }
      cols[ci][cj] = count ? sum / (double)count : NAN; /* plimagefr skips NaN */
    }
  }
  cell_map m = {x0, (x1 - x0) / (double)nx, y0, (y1 - y0) / (double)ny, fx, fy, nx, ny};
  plimagefr((PLFLT_MATRIX)cols, (PLINT)cnx, (PLINT)cny, x0, x1, y0, y1, zmin, zmax, zmin, zmax, map_cells, &m);
  free(cols);
  free(data);
  return 1;
}

/* Image range: the caller's, or the finite data range when zmin >= zmax. */
static void image_range(const op *o, double *zmin, double *zmax) {
  *zmin = o->zmin;
  *zmax = o->zmax;
  if (*zmin < *zmax) return;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < o->nx * o->ny; i++)
    if (isfinite(o->z[i])) {
      lo = fmin(lo, o->z[i]);
      hi = fmax(hi, o->z[i]);
    }
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (lo == hi) lo -= 0.5, hi += 0.5;
  *zmin = lo;
  *zmax = hi;
}

/* Colour-bar tick labels in %g form: PLplot's default numeric labels move a common power
 * of ten to a separate label that colour bars do not show (2.5e-5 read as "2.5"). */
/* A tick label with as many significant digits as the axis span needs, so that the labels
 * of one axis never repeat (ticks 0.995, 1, 1.005 over a span of 0.02 are not "1, 1, 1")
 * and no multiplier is needed. */
static void format_tick(double value, double span, char *text, size_t length) {
  if (!(span > 0)) span = fabs(value) > 0 ? fabs(value) : 1;
  if (fabs(value) < 1e-9 * span) value = 0; /* tick at zero, not 1e-20 */
  int digits = 3;
  if (value != 0) {
    int need = (int)ceil(log10(fabs(value) / span * 20)) + 1;
    if (need > digits) digits = need > 12 ? 12 : need;
    /* whole numbers below a million in full ("1000", not "1e+03") */
    int whole = fabs(value) >= 1 && fabs(value) < 1e6 ? (int)floor(log10(fabs(value))) + 1 : 0;
    if (whole > digits) digits = whole;
  }
  snprintf(text, length, "%.*g", digits, value);
}

static void colorbar_label(PLINT axis, PLFLT value, PLCHAR_NC_VECTOR text, PLINT length, PLPointer data) {
  (void)axis;
  format_tick(value, *(const double *)data, text, (size_t)length);
}

typedef struct axis_spans { double x, y; } axis_spans;

static void axis_label(PLINT axis, PLFLT value, PLCHAR_NC_VECTOR text, PLINT length, PLPointer data) {
  const axis_spans *s = data;
  format_tick(value, axis == PL_Y_AXIS ? s->y : s->x, text, (size_t)length);
}

/* Vertical colour bar to the right of the current viewport (vp_w mm wide), as high as
 * the viewport; its sizes are given to PLplot as fractions of the viewport width. */
static void draw_colorbar(double zmin, double zmax, afsim_colormap cmap, const char *label, double ch, double vp_w) {
  set_colormap(cmap);
  plcol0(COL_FG);
  PLFLT w, h;
  PLINT label_opts[] = {PL_COLORBAR_LABEL_RIGHT};
  PLCHAR_VECTOR labels[] = {label ? label : ""};
  PLCHAR_VECTOR axis_opts[] = {"bcvmto"};
  PLFLT ticks[] = {0};
  PLINT sub_ticks[] = {0};
  PLINT n_values[] = {2};
  PLFLT range[] = {zmin, zmax};
  PLFLT_VECTOR values[] = {range};
  double span = fabs(zmax - zmin);
  plslabelfunc(colorbar_label, &span);
  plcolorbar(&w, &h, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, ch / vp_w,
             0, 1.2 * ch / vp_w, 1.0, COL_BG, COL_FG, 1, 0, 0, 0, 0, 1, label_opts, labels, 1, axis_opts, ticks, sub_ticks,
             n_values, (PLFLT_MATRIX)values);
  plslabelfunc(NULL, NULL);
}

/* The corner of the panel where the legend covers the fewest points of the panel's lines and
 * symbols (its size estimated from the labels), for legends placed automatically. */
/* outside: the legend goes to the right of the plot (every inside corner would hide data) */
typedef struct legend_geom { const panel *p; double vw, vh, ch; int outside; } legend_geom;

/* The inside corner of the viewport whose legend box hides the fewest data; *hidden: how many
 * points it hides there. */
static PLINT legend_corner(const op *lg, const legend_geom *gm, long *hidden) {
  static const PLINT corners[4] = {PL_POSITION_TOP | PL_POSITION_RIGHT, PL_POSITION_TOP | PL_POSITION_LEFT,
                                   PL_POSITION_BOTTOM | PL_POSITION_RIGHT, PL_POSITION_BOTTOM | PL_POSITION_LEFT};
  size_t maxlen = 0;
  for (size_t i = 0; i < lg->n; i++)
    if (lg->labels[i] && strlen(lg->labels[i]) > maxlen) maxlen = strlen(lg->labels[i]);
  double fw = fmin(0.9, ((double)maxlen * 0.6 + 7) * gm->ch / gm->vw);
  double fh = fmin(0.9, ((double)lg->n * 1.7 + 1) * gm->ch / gm->vh);
  const panel *p = gm->p;
  int lx = p->flags & AFSIM_AXIS_LOGX, ly = p->flags & AFSIM_AXIS_LOGY;
  double x0 = axis_value(p->xmin, lx), x1 = axis_value(p->xmax, lx);
  double y0 = axis_value(p->ymin, ly), y1 = axis_value(p->ymax, ly);
  long count[4] = {0, 0, 0, 0};
  for (const op *o = p->first; o; o = o->next) {
    if (o->kind != OP_LINE && o->kind != OP_POINTS && o->kind != OP_ERRORBARS) continue;
    for (size_t i = 0; i < o->n; i++) {
      double fx = (axis_value(o->x[i], lx) - x0) / (x1 - x0), fy = (axis_value(o->y[i], ly) - y0) / (y1 - y0);
      if (!isfinite(fx) || !isfinite(fy)) continue;
      int top = fy >= 1 - fh - 0.03, bottom = fy <= fh + 0.03, right = fx >= 1 - fw - 0.03, left = fx <= fw + 0.03;
      if (top && right) count[0]++;
      if (top && left) count[1]++;
      if (bottom && right) count[2]++;
      if (bottom && left) count[3]++;
    }
  }
  int best = 0;
  for (int c = 1; c < 4; c++)
    if (count[c] < count[best]) best = c;
  if (hidden) *hidden = count[best];
  return corners[best];
}

/* Width (mm) a legend placed automatically needs outside the plot, on the right: non-zero when
 * every inside corner of the viewport vp would hide data (the plot is narrowed for it). */
static double legend_outside_width(const panel *p, double ch, const double vp[4]) {
  for (const op *o = p->first; o; o = o->next) {
    if (o->kind != OP_LEGEND || o->legend_pos != AFSIM_LEGEND_AUTO) continue;
    legend_geom gm = {p, vp[1] - vp[0], vp[3] - vp[2], ch, 0};
    long hidden = 0;
    legend_corner(o, &gm, &hidden);
    if (hidden == 0) return 0;
    size_t maxlen = 0;
    for (size_t i = 0; i < o->n; i++)
      if (o->labels[i] && strlen(o->labels[i]) > maxlen) maxlen = strlen(o->labels[i]);
    return ((double)maxlen * 0.6 + 9) * ch;
  }
  return 0;
}

static void draw_legend(const op *o, const legend_geom *gm) {
  size_t n = o->n;
  PLINT opt[NCMAP0], colors[NCMAP0], styles[NCMAP0], numbers[NCMAP0];
  PLFLT widths[NCMAP0], scales[NCMAP0];
  PLCHAR_VECTOR text[NCMAP0], glyphs[NCMAP0];
  for (size_t i = 0; i < n; i++) {
    PLINT c = (PLINT)(COL_LEGEND + i);
    plscol0(c, o->colors[i].r, o->colors[i].g, o->colors[i].b);
    opt[i] = o->symbols[i] < 0 ? PL_LEGEND_LINE : PL_LEGEND_SYMBOL;
    colors[i] = c;
    /* PLplot's built-in patterns closest to set_line_style's: 3 long dashes, 2 short dashes */
    styles[i] = !o->styles || o->styles[i] == AFSIM_SOLID ? 1 : o->styles[i] == AFSIM_DASHED ? 3 : 2;
    widths[i] = 2;
    scales[i] = 1;
    numbers[i] = 1;
    text[i] = o->labels[i];
    glyphs[i] = symbol_glyph(o->symbols[i] < 0 ? AFSIM_SYM_DOT : o->symbols[i]);
  }
  PLINT text_colors[NCMAP0];
  for (size_t i = 0; i < n; i++) text_colors[i] = COL_FG;
  PLFLT w, h;
  plcol0(COL_FG);
  plstyl(0, NULL, NULL);
  PLINT pos = PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE;
  if (o->legend_pos == AFSIM_LEGEND_AUTO && gm->outside) pos = PL_POSITION_RIGHT | PL_POSITION_OUTSIDE;
  else if (o->legend_pos == AFSIM_LEGEND_AUTO) pos = legend_corner(o, gm, NULL) | PL_POSITION_INSIDE;
  else if (o->legend_pos == AFSIM_LEGEND_TOP_LEFT) pos = PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE;
  else if (o->legend_pos == AFSIM_LEGEND_BOTTOM_RIGHT) pos = PL_POSITION_BOTTOM | PL_POSITION_RIGHT | PL_POSITION_INSIDE;
  else if (o->legend_pos == AFSIM_LEGEND_BOTTOM_LEFT) pos = PL_POSITION_BOTTOM | PL_POSITION_LEFT | PL_POSITION_INSIDE;
  pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, pos,
           0.02, 0.02, 0.08, COL_BG, COL_FG, 1, 0, 0, (PLINT)n, opt, 1.0, 1.0, 2.0, 0, text_colors, text, NULL, NULL,
           NULL, NULL, colors, styles, widths, colors, scales, numbers, glyphs);
}


/* Page geometry of one rendering, in millimetres (PLplot's plsvpa units). */
typedef struct layout {
  double page_w, page_h;  /* page */
  double cell_w, cell_h;  /* one panel's cell */
  double ch;              /* character height */
  double px_per_mm;       /* device pixels (points for SVG and PDF) per millimetre */
} layout;

/* The viewport of panel (col, row) inside its cell: margins leave room for the tick
 * labels and axis labels (left, below), the title (above) and a colour bar (right). */
static void panel_viewport(const layout *g, const panel *p, int col, int row, double vp[4]) {
  double ch = g->ch;
  double left = 7 * ch, bottom = 4.5 * ch, top = 3 * ch, right = (p && p->has_bar ? 10 : 2) * ch;
  if (p && p->is3d) left = right = bottom = ch;
  vp[0] = col * g->cell_w + left;
  vp[1] = (col + 1) * g->cell_w - right;
  vp[2] = g->page_h - (row + 1) * g->cell_h + bottom;
  vp[3] = g->page_h - row * g->cell_h - top;
  if (vp[1] <= vp[0]) vp[1] = vp[0] + 1;
  if (vp[3] <= vp[2]) vp[3] = vp[2] + 1;
}

static int render_op(const op *o, const panel *p, const layout *g, const double vp[4], scratch *s) {
  double vp_w = vp[1] - vp[0], px_x = vp_w * g->px_per_mm, px_y = (vp[3] - vp[2]) * g->px_per_mm;
  int lx = p->flags & AFSIM_AXIS_LOGX, ly = p->flags & AFSIM_AXIS_LOGY;
  switch (o->kind) {
    case OP_LINE:
    case OP_LINE3D:
      if (!scratch_reserve(s, o->n)) return 0;
      for (size_t i = 0; i < o->n; i++) {
        s->a[i] = axis_value(o->x[i], lx);
        s->b[i] = axis_value(o->y[i], ly);
        if (o->kind == OP_LINE3D) s->c[i] = o->z[i];
      }
      use_colour(o->color);
      if (o->kind == OP_LINE) {
        set_line_style(o->style);
        plwidth(o->size > 0 ? o->size : 1);
      }
      draw_polyline(o->n, s->a, s->b, o->kind == OP_LINE3D ? s->c : NULL);
      plstyl(0, NULL, NULL);
      plwidth(1);
      break;
    case OP_POINTS: {
      if (!scratch_reserve(s, o->n)) return 0;
      size_t m = 0;
      for (size_t i = 0; i < o->n; i++) {
        double x = axis_value(o->x[i], lx), y = axis_value(o->y[i], ly);
        if (isfinite(x) && isfinite(y)) s->a[m] = x, s->b[m] = y, m++;
      }
      use_colour(o->color);
      plschr(0, 0.8 * (o->size > 0 ? o->size : 1));
      if (m) plstring((PLINT)m, s->a, s->b, symbol_glyph(o->symbol));
      plschr(0, 1);
      break;
    }
    case OP_ERRORBARS: {
      if (!scratch_reserve(s, o->n)) return 0;
      size_t m = 0;
      for (size_t i = 0; i < o->n; i++) {
        double x = axis_value(o->x[i], lx), lo = axis_value(o->y[i], ly), hi = axis_value(o->z[i], ly);
        if (isfinite(x) && isfinite(lo) && isfinite(hi)) s->a[m] = x, s->b[m] = lo, s->c[m] = hi, m++;
      }
      use_colour(o->color);
      if (m) plerry((PLINT)m, s->a, s->b, s->c);
      break;
    }
    case OP_IMAGE: {
      double zmin, zmax;
      image_range(o, &zmin, &zmax);
      set_colormap(o->cmap);
      if (!draw_image(o->nx, o->ny, o->z, NULL, o->box, zmin, zmax, p, px_x, px_y)) return 0;
      if (o->text) draw_colorbar(zmin, zmax, o->cmap, o->text, g->ch, vp_w);
      break;
    }
    case OP_CLASSES: {
      /* Discrete cmap1 with one entry per class: class c maps to c / (n - 1), which
       * plcol1 turns back into entry c exactly. */
      size_t n = o->n;
      PLINT r[256], gr[256], b[256];
      if (n > 256) n = 256;
      for (size_t c = 0; c < n; c++) r[c] = o->colors[c].r, gr[c] = o->colors[c].g, b[c] = o->colors[c].b;
      if (n == 1) r[1] = r[0], gr[1] = gr[0], b[1] = b[0];
      plscmap1n((PLINT)(n > 1 ? n : 2));
      plscmap1(r, gr, b, (PLINT)(n > 1 ? n : 2));
      if (!draw_image(o->nx, o->ny, NULL, o->cls, o->box, 0, n > 1 ? (double)(n - 1) : 1, p, 0, 0)) return 0;
      break;
    }
    case OP_LEGEND: {
      legend_geom gm = {p, vp[1] - vp[0], vp[3] - vp[2], g->ch, p->legend_outside};
      draw_legend(o, &gm);
      break;
    }
    case OP_TEXT: {
      double x = axis_value(o->box[0], lx), y = axis_value(o->box[1], ly);
      plcol0(COL_FG);
      if (isfinite(x) && isfinite(y)) plptex(x, y, 1, 0, 0, o->text);
      break;
    }
  }
  return 1;
}

/* Major tick interval for a linear axis of the given range with room for at most
 * max_labels labels: 1, 2 or 5 times a power of ten. (PLplot's automatic choice looks
 * at the range only and crowds narrow panels.) */
static double tick_interval(double range, double max_labels) {
  if (max_labels < 2) max_labels = 2;
  double raw = fabs(range) / max_labels, p = pow(10, floor(log10(raw))), m = raw / p;
  return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * p;
}

static int render_panel(panel *p, int col, int row, const layout *g, scratch *s) {
  double vp[4];
  panel_viewport(g, p, col, row, vp);
  if (!p->is3d) {
    double lw = legend_outside_width(p, g->ch, vp);
    p->legend_outside = lw > 0 && vp[1] - lw > vp[0] + 10 * g->ch;
    if (p->legend_outside) vp[1] -= lw;
  }
  plsvpa(vp[0], vp[1], vp[2], vp[3]);
  plcol0(COL_FG);
  if (p->is3d) {
    plwind(-1, 1, -0.9, 1.1);
    plw3d(1, 1, 1, p->lo[0], p->hi[0], p->lo[1], p->hi[1], p->lo[2], p->hi[2], p->alt, p->az);
    plbox3("bnstu", p->xlabel, 0, 0, "bnstu", p->ylabel, 0, 0, "bcdmnstuv", p->zlabel, 0, 0);
    plmtex("t", 1.0, 0.5, 0.5, p->title);
    for (const op *o = p->first; o; o = o->next)
      if (o->kind == OP_LINE3D && !render_op(o, p, g, vp, s)) return 0;
    return 1;
  }
  int lx = p->flags & AFSIM_AXIS_LOGX, ly = p->flags & AFSIM_AXIS_LOGY;
  plwind(axis_value(p->xmin, lx), axis_value(p->xmax, lx), axis_value(p->ymin, ly), axis_value(p->ymax, ly));
  for (const op *o = p->first; o; o = o->next)
    if (o->kind != OP_LINE3D && !render_op(o, p, g, vp, s)) return 0;
  /* Axes last, so that they lie on top of images. */
  plcol0(COL_FG);
  plwidth(1);
  /* Labels like "-0.25" are about 5 characters wide; on the y axis they are written
   * horizontally and need about 2.5 character heights each. */
  double xtick = lx ? 0 : tick_interval(p->xmax - p->xmin, fmin(8, (vp[1] - vp[0]) / (5.5 * g->ch)));
  double ytick = ly ? 0 : tick_interval(p->ymax - p->ymin, fmin(8, (vp[3] - vp[2]) / (2.5 * g->ch)));
  /* linear axes: our own labels (enough digits, never a multiplier that could be clipped) */
  axis_spans spans = {fabs(p->xmax - p->xmin), fabs(p->ymax - p->ymin)};
  plslabelfunc(axis_label, &spans);
  plbox(lx ? "bcnstl" : "bcnsto", xtick, 0, ly ? "bcnstvl" : "bcnstvo", ytick, 0);
  plslabelfunc(NULL, NULL);
  /* the y label clear of tick labels of up to about 7 characters (written horizontally) */
  pllab(p->xlabel, "", p->title);
  if (p->ylabel) plmtex("l", 6.0, 0.5, 0.5, p->ylabel);
  return 1;
}

static int device_available(const char *name) {
  /* plgDevs fills caller-provided arrays of capacity n. */
  PLCHAR_VECTOR menu_names[128], device_names[128];
  PLCHAR_VECTOR *menu = menu_names, *devs = device_names;
  int n = 128;
  plgDevs(&menu, &devs, &n);
  for (int i = 0; i < n; i++)
    if (strcmp(devs[i], name) == 0) return 1;
  return 0;
}

/* Render fig into fig->tmp; called under plplot_lock. */
static afsim_status render(afsim_figure *fig, afsim_error *err) {
  if (!device_available(fig->device))
    return afsim_error_set(err, AFSIM_ERR_IO, "figure %s: PLplot has no %s device", fig->path, fig->device);
  char geometry[64];
  snprintf(geometry, sizeof geometry, "%dx%d", fig->width, fig->height);
  plplot_errcode = 0;
  plplot_message[0] = '\0';
  plsError(&plplot_errcode, plplot_message);
  plsetopt("geometry", geometry);
  plsdev(fig->device);
  plsfnam(fig->tmp);
  plspause(0);
  plscolbg(255, 255, 255);
  plscmap0n(NCMAP0);
  plinit();
  plscol0(COL_FG, 0, 0, 0);
  pladv(0);

  layout g;
  PLFLT x0, x1, y0, y1, def, ht;
  plgspa(&x0, &x1, &y0, &y1);
  g.page_w = x1 - x0;
  g.page_h = y1 - y0;
  g.px_per_mm = fig->width / g.page_w;
  /* Letters scale with the panel size, within readable bounds. */
  double cell = fmin(g.page_w / fig->cols, g.page_h / fig->rows);
  plschr(fmin(fmax(cell / 28, 2.0), 3.5), 1.0);
  plgchr(&def, &ht);
  g.ch = ht;
  double strip = fig->shared_bar ? 9 * g.ch : 0;
  g.cell_w = (g.page_w - strip) / fig->cols;
  g.cell_h = g.page_h / fig->rows;

  scratch s = {0};
  int ok = 1;
  for (int row = 0; row < fig->rows && ok; row++)
    for (int col = 0; col < fig->cols && ok; col++) {
      panel *p = &fig->panels[row * fig->cols + col];
      if (p->used) ok = render_panel(p, col, row, &g, &s);
    }
  if (ok && fig->shared_bar) {
    /* Spans the panels' height, just right of the rightmost column. */
    double first[4], last[4];
    panel_viewport(&g, NULL, 0, 0, first);
    panel_viewport(&g, NULL, fig->cols - 1, fig->rows - 1, last);
    plsvpa(first[0], last[1], last[2], first[3]);
    plwind(0, 1, 0, 1);
    draw_colorbar(fig->bar_zmin, fig->bar_zmax, fig->bar_cmap, fig->bar_label, g.ch, last[1] - first[0]);
  }
  plend();
  plsError(NULL, NULL);
  free(s.a);
  free(s.b);
  free(s.c);
  if (!ok) return afsim_error_set(err, AFSIM_ERR_NOMEM, "figure %s: out of memory while drawing", fig->path);
  if (plplot_errcode) {
    /* plabort's message starts with a newline and ends with ", aborting operation\n". */
    char *m = plplot_message;
    while (*m == '\n') m++;
    m[strcspn(m, "\n")] = '\0';
    return afsim_error_set(err, AFSIM_ERR_IO, "figure %s: PLplot: %s", fig->path, m);
  }
  return AFSIM_OK;
}

afsim_status afsim_figure_close(afsim_figure *fig, afsim_error *err) {
  if (!fig) return AFSIM_OK;
  afsim_status st = fig->err.status;
  if (st != AFSIM_OK) {
    if (err) *err = fig->err;
  } else {
    pthread_mutex_lock(&plplot_lock);
    st = render(fig, err);
    pthread_mutex_unlock(&plplot_lock);
  }
  if (st == AFSIM_OK) st = io_commit_file(fig->tmp, fig->path, err); /* synced, complete, renamed */
  if (st != AFSIM_OK) unlink(fig->tmp);
  free_figure(fig);
  return st;
}
