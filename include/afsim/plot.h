/* afsim/plot.h - figures (PNG, SVG, PDF) drawn with PLplot's cairo devices.
 *
 * A figure is a grid of panels. Typical use:
 *   afsim_figure *fig;
 *   afsim_figure_open(&fig, "kymo.png", 900, 700, 1, 1, &err);
 *   afsim_figure_panel(fig, 0, 0, 0, L, 0, T, "x", "t", "A(x, t)", 0);
 *   afsim_figure_image(fig, nx, nt, A, 0, L, 0, T, 0, 2, AFSIM_CMAP_GREY, "A");
 *   afsim_figure_close(fig, &err);
 * The device follows the extension (.png pngcairo, .svg svgcairo, .pdf pdfcairo). The
 * file is written under a temporary name (PATH.tmp-<pid>-<n>, created by open, so an
 * unwritable place fails there) and renamed at close. The drawing calls only record
 * what to draw (with copies of the data); close lays the page out and renders it with
 * PLplot. PLplot keeps global state, so rendering is serialised by a process-wide lock:
 * several threads may build figures at once, and close waits while another thread's
 * figure is being rendered. The drawing calls cannot fail; a misuse (panel outside the
 * grid, drawing before a panel is selected, bad ranges) or lack of memory is reported
 * by close, which then leaves no file. */
#ifndef AFSIM_PLOT_H
#define AFSIM_PLOT_H

#include <stddef.h>

#include "afsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct afsim_figure afsim_figure;

typedef struct afsim_rgb { unsigned char r, g, b; } afsim_rgb;

/* Colours used across afsim figures (the paper's: blue Re, red Im, brown / pale blue /
 * yellow for stable / oscillatory / stationary). */
#define AFSIM_BLACK ((afsim_rgb){0, 0, 0})
#define AFSIM_BLUE ((afsim_rgb){31, 119, 180})
#define AFSIM_RED ((afsim_rgb){214, 39, 40})
#define AFSIM_GREEN ((afsim_rgb){44, 160, 44})
#define AFSIM_ORANGE ((afsim_rgb){255, 127, 14})
#define AFSIM_GREY ((afsim_rgb){127, 127, 127})
#define AFSIM_BROWN ((afsim_rgb){150, 90, 50})
#define AFSIM_PALEBLUE ((afsim_rgb){170, 210, 240})
#define AFSIM_YELLOW ((afsim_rgb){250, 230, 90})

typedef enum afsim_colormap {
  AFSIM_CMAP_GREY,    /* black (low) to white (high), as the paper's kymographs */
  AFSIM_CMAP_VIRIDIS, /* perceptually uniform, for heat maps */
  AFSIM_CMAP_DIVERGING /* blue - white - red, for signed fields */
} afsim_colormap;

typedef enum afsim_line_style { AFSIM_SOLID = 0, AFSIM_DOTTED = 1, AFSIM_DASHED = 2 } afsim_line_style;

typedef enum afsim_symbol {
  AFSIM_SYM_CIRCLE, AFSIM_SYM_SQUARE, AFSIM_SYM_TRIANGLE, AFSIM_SYM_DIAMOND, AFSIM_SYM_STAR, AFSIM_SYM_CROSS,
  AFSIM_SYM_DOT
} afsim_symbol;

/* Axis flags for afsim_figure_panel. */
#define AFSIM_AXIS_LOGX 1
#define AFSIM_AXIS_LOGY 2

/* Open a figure of cols x rows panels, width x height pixels (points for PDF/SVG). */
afsim_status afsim_figure_open(afsim_figure **fig, const char *path, int width, int height, int cols, int rows,
                               afsim_error *err);

/* Finish the file (rename from its temporary name) and free the figure. */
afsim_status afsim_figure_close(afsim_figure *fig, afsim_error *err);

/* Select panel (col, row) (row 0 at the top), set its world coordinates and draw the
 * box, axes, labels and title. With AFSIM_AXIS_LOG*, ranges are given in data units
 * (> 0) and data passed to the drawing calls below is in data units too. */
void afsim_figure_panel(afsim_figure *fig, int col, int row, double xmin, double xmax, double ymin, double ymax,
                        const char *xlabel, const char *ylabel, const char *title, int axis_flags);

/* 3D panel: box with the given ranges, viewed from altitude alt and azimuth az (degrees). */
void afsim_figure_panel3d(afsim_figure *fig, int col, int row, const double lo[3], const double hi[3],
                          const char *xlabel, const char *ylabel, const char *zlabel, const char *title, double alt,
                          double az);

/* Polyline through (x[i], y[i]) in the current panel (points with non-finite values break the line). */
void afsim_figure_line(afsim_figure *fig, size_t n, const double *x, const double *y, afsim_rgb color,
                       afsim_line_style style, double width);

/* Polyline in the current 3D panel. */
void afsim_figure_line3d(afsim_figure *fig, size_t n, const double *x, const double *y, const double *z,
                         afsim_rgb color);

/* Symbols at (x[i], y[i]); size is a scale factor (1 = default). */
void afsim_figure_points(afsim_figure *fig, size_t n, const double *x, const double *y, afsim_rgb color,
                         afsim_symbol symbol, double size);

/* Vertical error bars from ylo[i] to yhi[i] at x[i]. */
void afsim_figure_errorbars(afsim_figure *fig, size_t n, const double *x, const double *ylo, const double *yhi,
                            afsim_rgb color);

/* Image of z (row-major, ny rows of nx values; row 0 at ymin) over [xmin, xmax] x [ymin, ymax]
 * in the current panel (cell (i, j) covers the i-th of nx equal parts of [xmin, xmax] and
 * the j-th of ny of [ymin, ymax]), colours from zmin to zmax (values clipped; zmin >= zmax:
 * the finite data range; non-finite values left blank), with a colour bar labelled
 * cbar_label at the right (NULL: no bar). An image with more cells than the panel has
 * pixels is drawn block-averaged to about one cell per pixel. */
void afsim_figure_image(afsim_figure *fig, size_t nx, size_t ny, const double *z, double xmin, double xmax,
                        double ymin, double ymax, double zmin, double zmax, afsim_colormap cmap,
                        const char *cbar_label);

/* Image of small integer classes 0..ncolors-1 (row-major as above), class c drawn in colors[c]. */
void afsim_figure_classes(afsim_figure *fig, size_t nx, size_t ny, const signed char *cls, double xmin,
                          double xmax, double ymin, double ymax, size_t ncolors, const afsim_rgb *colors);

/* Legend in the current panel: n entries, each a line (symbol < 0) or a symbol, in the
 * corner that hides the fewest data (AFSIM_LEGEND_AUTO). */
void afsim_figure_legend(afsim_figure *fig, size_t n, const char *const *labels, const afsim_rgb *colors,
                         const int *symbols);

/* Where a legend sits inside its panel: AUTO (the default of afsim_figure_legend) takes the
 * corner where it covers the fewest points of the panel's lines and symbols. */
typedef enum afsim_legend_pos {
  AFSIM_LEGEND_AUTO = 0, AFSIM_LEGEND_TOP_RIGHT, AFSIM_LEGEND_TOP_LEFT, AFSIM_LEGEND_BOTTOM_RIGHT,
  AFSIM_LEGEND_BOTTOM_LEFT
} afsim_legend_pos;

/* Legend as afsim_figure_legend, each line entry sampled in its line style (styles[i]: an
 * afsim_line_style; NULL: solid), at a chosen corner. */
void afsim_figure_legend_styled(afsim_figure *fig, size_t n, const char *const *labels, const afsim_rgb *colors,
                                const int *symbols, const int *styles, afsim_legend_pos pos);

/* Text at world coordinates (x, y) of the current panel. */
void afsim_figure_text(afsim_figure *fig, double x, double y, const char *text);

/* A shared colour bar for a row of image panels (drawn at the right of the figure). */
void afsim_figure_colorbar(afsim_figure *fig, double zmin, double zmax, afsim_colormap cmap, const char *label);

/* Draw the kymograph of a run file (A over x horizontally and t vertically, grey from
 * black at the smallest A to white at the largest, with the colour bar); in 2D, the section
 * at the run's output.section_y. src/io/kymograph.c. */
afsim_status afsim_plot_kymograph(const char *run_file, const char *png, afsim_error *err);

#ifdef __cplusplus
}
#endif
#endif
