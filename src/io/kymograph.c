/* The kymograph of a run file (include/afsim/plot.h): A over x (horizontal) and t
 * (vertical), grey from black (smallest A) to white (largest A), the scale shown (the paper's
 * fixed 0-2 saturates at A_max ~ 3). Long runs
 * are decimated in time to at most KYMO_MAX_ROWS rows, read with a strided selection
 * in blocks, so memory is that of the picture whatever the length of the run. In 2D
 * the horizontal section nearest output.section_y is drawn. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/io.h"
#include "afsim/plot.h"
#include "afsim/config.h"

#define KYMO_MAX_ROWS 2000
#define KYMO_BLOCK_ROWS 256 /* rows per read */

/* Index of the grid row nearest y0 on the periodic grid y[0..ny) of period ly. */
static int nearest_row(const double *y, int ny, double ly, double y0) {
  int best = 0;
  double dbest = INFINITY;
  for (int j = 0; j < ny; j++) {
    double d = fabs(y[j] - y0);
    if (ly > 0) d = fmin(d, ly - fmod(d, ly));
    if (d < dbest) dbest = d, best = j;
  }
  return best;
}

afsim_status afsim_plot_kymograph(const char *run_file, const char *png, afsim_error *err) {
  if (!png || !*png) return afsim_error_set(err, AFSIM_ERR_INPUT, "kymograph: no figure file name");
  afsim_runreader *r;
  afsim_status st = afsim_runreader_open(&r, run_file, err);
  if (st != AFSIM_OK) return st;
  const afsim_config *cfg = afsim_runreader_config(r);
  long nt = afsim_runreader_nt(r);
  int nx, ny;
  afsim_runreader_shape(r, &nx, &ny);
  double *t = NULL, *y = NULL, *image = NULL;
  afsim_figure *fig;
  if (nt < 1) {
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: no samples to draw", run_file);
    goto out;
  }

  /* Every stride-th sample, at most KYMO_MAX_ROWS of them. */
  long stride = (nt + KYMO_MAX_ROWS - 1) / KYMO_MAX_ROWS;
  long rows = (nt + stride - 1) / stride;
  t = malloc((size_t)nt * sizeof *t);
  image = malloc((size_t)rows * (size_t)nx * sizeof *image);
  if (!t || !image) {
    st = afsim_error_set(err, AFSIM_ERR_NOMEM, "kymograph: out of memory");
    goto out;
  }
  if ((st = afsim_runreader_times(r, t, err)) != AFSIM_OK) goto out;

  int iy = 0;
  double lx = cfg->domain.dim == 2 ? cfg->domain.Lx : cfg->domain.L;
  char where[64] = "";
  if (afsim_runreader_dim(r) == 2) {
    y = malloc((size_t)ny * sizeof *y);
    if (!y) {
      st = afsim_error_set(err, AFSIM_ERR_NOMEM, "kymograph: out of memory");
      goto out;
    }
    if ((st = afsim_runreader_grid(r, NULL, y, err)) != AFSIM_OK) goto out;
    iy = nearest_row(y, ny, cfg->domain.Ly, cfg->output.section_y);
    snprintf(where, sizeof where, ", y = %.4g", y[iy]);
  }
  for (long row = 0; row < rows; row += KYMO_BLOCK_ROWS) {
    long count = rows - row < KYMO_BLOCK_ROWS ? rows - row : KYMO_BLOCK_ROWS;
    st = afsim_runreader_section(r, "A", iy, row * stride, stride, count, image + (size_t)row * (size_t)nx, err);
    if (st != AFSIM_OK) goto out;
  }

  /* Rows are cells centred on their sample times (spacing stride * output interval). */
  double t0 = t[0], t1 = t[(rows - 1) * stride];
  double dt = rows > 1 ? (t1 - t0) / (double)(rows - 1) : (cfg->output.every > 0 ? cfg->output.every : 1);
  double ymin = t0 - 0.5 * dt, ymax = t1 + 0.5 * dt;
  char title[256];
  snprintf(title, sizeof title, "Pe = %.4g, R = %.4g, #gb = %.4g, #ga = %.4g%s", cfg->model.Pe, cfg->model.R,
           cfg->model.beta, cfg->model.alpha, where);
  if ((st = afsim_figure_open(&fig, png, 800, 700, 1, 1, err)) != AFSIM_OK) goto out;
  afsim_figure_panel(fig, 0, 0, 0, lx, ymin, ymax, "x", "t", title, 0);
  afsim_figure_image(fig, (size_t)nx, (size_t)rows, image, 0, lx, ymin, ymax, 0, 0, AFSIM_CMAP_GREY, "A"); /* data range */
  /* The figure holds its own copy of the picture: free ours before rendering. */
  free(image);
  image = NULL;
  st = afsim_figure_close(fig, err);
out:
  free(image);
  free(y);
  free(t);
  afsim_runreader_close(r);
  return st;
}
