/* Options shared by afsim plot and afsim movie (plot_options.h). */
#include "plot_options.h"

#include <string.h>

static int parse_field(const char *cmd, const char *given, const char *v, void *dest) {
  (void)given;
  if (strcmp(v, "A") && strcmp(v, "I") && strcmp(v, "u") && strcmp(v, "v"))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--field '%s': must be A, I, v or (2D) u", v);
  *(const char **)dest = v;
  return 0;
}

static int parse_range(const char *cmd, const char *given, const char *v, void *dest) {
  (void)given;
  double *range = dest;
  const char *colon = strchr(v, ':');
  char lo[64];
  if (!colon || (size_t)(colon - v) >= sizeof lo) return cli_fail(cmd, AFSIM_ERR_INPUT, "--range '%s': expected LO:HI", v);
  memcpy(lo, v, (size_t)(colon - v));
  lo[colon - v] = '\0';
  if (!cli_parse_double(lo, &range[0]) || !cli_parse_double(colon + 1, &range[1]) || !(range[0] < range[1]))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--range '%s': expected LO:HI with numbers LO < HI", v);
  return 0;
}

static int parse_cmap(const char *cmd, const char *given, const char *v, void *dest) {
  (void)given;
  if (!afsim_colormap_lookup(v, dest))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--cmap '%s': must be one of %s", v, afsim_colormap_names());
  return 0;
}

size_t plot_common_rows(cli_opt *rows, plot_common *c) {
  snprintf(c->cmap_help, sizeof c->cmap_help, "%s (default viridis)", afsim_colormap_names());
  const cli_opt table[PLOT_COMMON_ROWS] = {
      {.name = "--field", .meta = "F", .kind = CLI_OPT_CUSTOM, .parse = parse_field, .dest = &c->field,
       .help = "A (default), I, or a stored velocity: v (2D: u, v; see output.fields)"},
      {.name = "--range", .meta = "LO:HI", .kind = CLI_OPT_CUSTOM, .parse = parse_range, .dest = c->range,
       .help = "colour range of images, value axis of curves (default: the data's)"},
      {.name = "--cmap", .meta = "NAME", .kind = CLI_OPT_CUSTOM, .parse = parse_cmap, .dest = &c->cmap,
       .help = c->cmap_help},
      {.name = "--tmin", .meta = "T0", .kind = CLI_OPT_DOUBLE, .dest = &c->tmin, .min = -CLI_BIG, .max = CLI_BIG,
       .bad = "not a number", .help = "start of the time window (default: the whole run)"},
      {.name = "--tmax", .meta = "T1", .kind = CLI_OPT_DOUBLE, .dest = &c->tmax, .min = -CLI_BIG, .max = CLI_BIG,
       .bad = "not a number", .help = "its end"},
  };
  memcpy(rows, table, sizeof table);
  return PLOT_COMMON_ROWS;
}

int plot_take_run(const char *cmd, void *ctx, const char *arg) {
  const char **run = ctx;
  if (*run) return cli_fail(cmd, AFSIM_ERR_INPUT, "one run file per call ('%s' after '%s')", arg, *run);
  *run = arg;
  return 0;
}
