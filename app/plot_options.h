/* Options shared by afsim plot and afsim movie: --field, --range, --cmap, --tmin, --tmax. */
#ifndef AFSIM_APP_PLOT_OPTIONS_H
#define AFSIM_APP_PLOT_OPTIONS_H

#include "afsim/colormap.h"
#include "cli.h"

/* The values of the shared options (copied from and back to the command's own options). */
typedef struct plot_common {
  const char *field;
  double range[2]; /* lo, hi */
  afsim_colormap cmap;
  double tmin, tmax;
  char cmap_help[256];
} plot_common;

#define PLOT_COMMON_ROWS 5

/* The shared values from / back to the options o of afsim_replot or afsim_movie_frames
 * (two types with the same field names). */
#define PLOT_COMMON_FROM(c, o) \
  ((c) = (plot_common){.field = (o).field, .range = {(o).lo, (o).hi}, .cmap = (o).cmap, .tmin = (o).tmin, .tmax = (o).tmax})
#define PLOT_COMMON_TO(o, c) \
  ((o).field = (c).field, (o).lo = (c).range[0], (o).hi = (c).range[1], (o).cmap = (c).cmap, (o).tmin = (c).tmin, \
   (o).tmax = (c).tmax)

/* The positional argument of plot and movie: one run file (ctx: const char **). */
int plot_take_run(const char *cmd, void *ctx, const char *arg);

/* The rows of the shared options into rows (PLOT_COMMON_ROWS); their count. */
size_t plot_common_rows(cli_opt *rows, plot_common *c);

#endif
