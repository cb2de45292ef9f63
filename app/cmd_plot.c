/* afsim plot: redraw a figure from an existing run file (afsim/replot.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/replot.h"
#include "cli.h"
#include "commands.h"
#include "plot_options.h"

static const char usage[] =
    "usage: afsim plot RUN.h5 --kind KIND [--field F] [--range LO:HI] [--cmap NAME] [--tmin T0] [--tmax T1]\n"
    "                  [--at X[,Y]] (--png | --svg | --pdf) FILE\n\n"
    "Redraw a figure from a run file (also a .part being written or left by a killed run).";

static const char footer[] =
    "exit codes: 0 ok, 1 drawing failed, 2 bad input (bad option, not an afsim run, a field the file\n"
    "does not store, an empty window; nothing is written)";

typedef struct plot_args {
  afsim_replot_opts o;
  plot_common common;
  const char *run, *out;
  int have_kind;
} plot_args;

static int parse_kind(const char *cmd, const char *given, const char *v, void *dest) {
  (void)given;
  if (!afsim_replot_kind_lookup(v, dest))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--kind '%s': must be one of %s", v, afsim_replot_kinds());
  return 0;
}

static int parse_at(const char *cmd, const char *given, const char *v, void *dest) {
  (void)given;
  afsim_replot_opts *o = dest;
  const char *comma = strchr(v, ',');
  char xs[64] = "";
  snprintf(xs, sizeof xs, "%.*s", comma ? (int)(comma - v) : (int)strlen(v), v);
  if ((xs[0] && !cli_parse_double(xs, &o->at_x)) || (comma && !cli_parse_double(comma + 1, &o->at_y)))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--at '%s': expected X or X,Y (numbers)", v);
  return 0;
}

/* --png, --svg, --pdf FILE: one figure, its name ending in the format. */
static int parse_figure(const char *cmd, const char *given, const char *v, void *dest) {
  const char **out = dest;
  if (*out) return cli_fail(cmd, AFSIM_ERR_INPUT, "one figure per call (%s given after %s)", given, *out);
  const char *dot = strrchr(v, '.');
  if (!dot || strcmp(dot + 1, given + 2) != 0)
    return cli_fail(cmd, AFSIM_ERR_INPUT, "%s %s: the file name must end in .%s", given, v, given + 2);
  *out = v;
  return 0;
}

static size_t plot_rows(plot_args *a, cli_opt *rows) {
  const cli_opt head[] = {
      {.name = "--kind", .meta = "KIND", .kind = CLI_OPT_CUSTOM, .parse = parse_kind, .dest = &a->o.kind,
       .seen = &a->have_kind,
       .help = "kymograph   F over x and t (2D: the row nearest y = output.section_y, or --at ,Y)\n"
               "snapshot    F at the last sample of the window (2D: heat map; 1D: profile)\n"
               "section     the profile of F along x at that sample (2D: the row of kymograph)\n"
               "timeseries  F at the grid point nearest --at against t\n"
               "attractor   (F, I) at that point (F = I: (I, A))\n"
               "psd         power spectral density of that series (Welch, Hann)"},
  };
  size_t n = CLI_ROWS_COPY(rows, head);
  n += plot_common_rows(rows + n, &a->common);
  const cli_opt tail[] = {
      {.name = "--at", .meta = "X[,Y]", .kind = CLI_OPT_CUSTOM, .parse = parse_at, .dest = &a->o,
       .help = "site of timeseries/attractor/psd (default: the centre)"},
      {.name = "--png", .meta = "FILE", .kind = CLI_OPT_CUSTOM, .parse = parse_figure, .dest = &a->out,
       .help = "the figure (written under a temporary name, then renamed)"},
      {.name = "--svg", .meta = "FILE", .kind = CLI_OPT_CUSTOM, .parse = parse_figure, .dest = &a->out,
       .help = "the figure as SVG"},
      {.name = "--pdf", .meta = "FILE", .kind = CLI_OPT_CUSTOM, .parse = parse_figure, .dest = &a->out,
       .help = "the figure as PDF"},
  };
  return n + CLI_ROWS_COPY(rows + n, tail);
}

int cmd_plot(int argc, char **argv) {
  plot_args a = {0};
  afsim_replot_defaults(&a.o);
  PLOT_COMMON_FROM(a.common, a.o);
  cli_opt rows[16];
  cli_spec spec = {.cmd = "plot", .usage = usage, .footer = footer, .opts = rows, .nopts = plot_rows(&a, rows),
                   .positional = plot_take_run, .positional_ctx = &a.run};
  int help, rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help) return rc;
  PLOT_COMMON_TO(a.o, a.common);
  if (!a.run) return cli_fail("plot", AFSIM_ERR_INPUT, "no run file (see afsim plot --help)");
  if (!a.have_kind) return cli_fail("plot", AFSIM_ERR_INPUT, "--kind is required (%s)", afsim_replot_kinds());
  if (!a.out) return cli_fail("plot", AFSIM_ERR_INPUT, "no figure: give --png, --svg or --pdf FILE");
  if (!cli_dir_writable(a.out))
    return cli_fail("plot", AFSIM_ERR_INPUT, "%s: its directory does not exist or is not writable", a.out);
  afsim_error err;
  if (afsim_replot(a.run, &a.o, a.out, &err) != AFSIM_OK) return cli_fail_err("plot", &err);
  return CLI_OK;
}
