/* afsim analyze: pattern diagnostics of a run file (Sec. 4, Appendix B). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/analysis.h"
#include "afsim/io.h"
#include "afsim/measures.h"
#include "cli.h"
#include "commands.h"

static const char usage[] =
    "usage: afsim analyze RUN.h5 [--transient T0] [--tmax T1] [--site X] [--psd] [--svd] [--incoherence]\n"
    "                     [--peaks] [--classify] [--all] [--png-prefix P] [--json] [-o FILE.h5] [--quiet]\n"
    "                     [options]\n\n"
    "Diagnostics of an afsim run over the window [T0, T1] (default: the second half of the run). With no\n"
    "measure named, all are computed. 2D runs: the horizontal section at output.section_y.\n"
    "Defaults of the options: docs/analysis.md.";

static const char footer[] =
    "exit codes: 0 ok, 2 bad input (not an afsim run, missing dataset, empty window, site outside the\n"
    "domain, bad option; nothing is written)";

typedef struct analyze_args {
  afsim_analysis_opts o;
  const char *run, *prefix, *output;
  int json, quiet;
  unsigned measures;              /* the measures named */
  char measure_names[16][40];     /* their options: "--psd", ... */
  char all_help[256];             /* --all: the measures of AFSIM_ANALYZE_ALL */
} analyze_args;

#define NUMBER(nm, mt, dst, text)                                                                             \
  {.name = nm, .meta = mt, .kind = CLI_OPT_DOUBLE, .dest = (dst), .min = -CLI_BIG, .max = CLI_BIG,              \
   .bad = "not a number", .help = text}
#define COUNT(nm, mt, dst, text)                                                                              \
  {.name = nm, .meta = mt, .kind = CLI_OPT_SIZE, .dest = (dst), .min = 1, .max = 1e18,                          \
   .bad = "must be a whole number >= 1", .help = text}

/* One flag per measure of the library's table (afsim/measures.h) that is computed from the
 * window; the lyapunov measure comes with the run (its --lyapunov L is a number here). */
static size_t measure_rows(analyze_args *a, cli_opt *rows) {
  size_t n = 0;
  for (size_t i = 0; i < afsim_measure_count() && n < 15; i++) {
    const afsim_measure *m = afsim_measure_at(i);
    if (!m->needs_kymograph) continue;
    snprintf(a->measure_names[n], sizeof a->measure_names[n], "--%s", m->name);
    rows[n] = (cli_opt){.name = a->measure_names[n], .kind = CLI_OPT_BIT, .dest = &a->measures, .bit = m->flag,
                        .help = m->help};
    n++;
  }
  size_t used = (size_t)snprintf(a->all_help, sizeof a->all_help, "the default set when none is named:");
  for (size_t i = 0; i < afsim_measure_count() && used < sizeof a->all_help; i++)
    if (afsim_measure_at(i)->flag & AFSIM_ANALYZE_ALL)
      used += (size_t)snprintf(a->all_help + used, sizeof a->all_help - used, " %s", afsim_measure_at(i)->name);
  rows[n++] = (cli_opt){.name = "--all", .kind = CLI_OPT_BIT, .dest = &a->measures, .bit = AFSIM_ANALYZE_ALL,
                        .help = a->all_help};
  return n;
}

static size_t analyze_rows(analyze_args *a, cli_opt *rows) {
  afsim_analysis_opts *o = &a->o;
  const cli_opt window[] = {
      CLI_ROW_TRANSIENT("--tmin", &o->tmin, "start of the analysis window"),
      NUMBER("--tmax", "T1", &o->tmax, "its end"),
      NUMBER("--site", "X", &o->site, "site of the time series, PSD and attractor: the grid point nearest x = X\n(default L/2)"),
  };
  size_t n = CLI_ROWS_COPY(rows, window);
  n += measure_rows(a, rows + n);
  const cli_opt table[] = {
      {.name = "--png-prefix", .meta = "P", .kind = CLI_OPT_STRING, .dest = &a->prefix,
       .help = "figures P_kymograph.png, P_series, P_attractor, P_snapshot, P_psd,\n"
               "P_localmean, P_peaks, P_svd_raw, P_svd_centered"},
      CLI_ROW_JSON(&a->json, "one JSON object on stdout (otherwise a summary on stderr)"),
      CLI_ROW_QUIET(&a->quiet, "no summary"),
      {.name = "-o", .alias = "--output", .meta = "FILE.h5", .kind = CLI_OPT_STRING, .dest = &a->output,
       .help = "results (arrays and scalars) as HDF5"},
      NUMBER("--delta", "D", &o->delta, "band half-width of the paper's S (0.05)"),
      COUNT("--bin", "N", &o->gopal_bin, "Gopal et al. bin size in sites (16)"),
      NUMBER("--gopal-delta", "D", &o->gopal_delta, "Gopal et al. threshold; negative: |D| x (max A - min A) (-0.05)"),
      COUNT("--segment", "M", &o->welch.segment, "Welch segment length in samples (largest power of 2 <= n/4)"),
      NUMBER("--prominence", "P", &o->peaks.prominence, "peak prominence (0.1)"),
      NUMBER("--max-jump", "J", &o->peaks.max_jump, "largest peak displacement between samples (1.0)"),
      NUMBER("--merge-radius", "R", &o->peaks.merge_radius, "distance within which a vanishing peak has merged (2.0)"),
      COUNT("--modes", "N", &o->reconstruct_modes, "modes of the SVD reconstruction (3)"),
      NUMBER("--lyapunov", "L", &o->lyapunov, "largest Lyapunov exponent for --classify (default: the run's, if stored)"),
  };
  return n + CLI_ROWS_COPY(rows + n, table);
}

/* The run file: one. */
static int take_run(const char *cmd, void *ctx, const char *arg) {
  analyze_args *a = ctx;
  if (a->run) return cli_fail(cmd, AFSIM_ERR_INPUT, "unexpected argument '%s' (one run file)", arg);
  a->run = arg;
  return 0;
}

static int analyze_validate(analyze_args *a) {
  static const char *const cmd = "analyze";
  const afsim_peak_opts *p = &a->o.peaks;
  if (!(p->prominence >= 0)) return cli_fail(cmd, AFSIM_ERR_INPUT, "--prominence %g must be >= 0", p->prominence);
  if (!(p->max_jump > 0)) return cli_fail(cmd, AFSIM_ERR_INPUT, "--max-jump %g must be > 0", p->max_jump);
  if (!(p->merge_radius >= 0)) return cli_fail(cmd, AFSIM_ERR_INPUT, "--merge-radius %g must be >= 0", p->merge_radius);
  if (!a->run) return cli_fail(cmd, AFSIM_ERR_INPUT, "no run file given (see afsim analyze --help)");
  if (cli_check_extension(cmd, "-o", a->output, "results file", "h5") || cli_check_output(cmd, "-o", a->output) ||
      cli_check_prefix(cmd, "--png-prefix", a->prefix))
    return CLI_BAD_INPUT;
  a->o.measures = a->measures ? a->measures : AFSIM_ANALYZE_ALL;
  return CLI_OK;
}

/* The report of the measures (afsim_analysis_report) as JSON. */
static void sink_begin(void *ctx, const char *key) {
  json_key(ctx, key);
  json_begin_object(ctx);
}
static void sink_end(void *ctx) { json_end_object(ctx); }
static void sink_number(void *ctx, const char *key, double v) {
  json_key(ctx, key);
  json_double(ctx, v);
}
static void sink_integer(void *ctx, const char *key, long long v) {
  json_key(ctx, key);
  json_long(ctx, v);
}
static void sink_text(void *ctx, const char *key, const char *s) {
  json_key(ctx, key);
  json_string(ctx, s);
}
static void sink_numbers(void *ctx, const char *key, size_t n, const double *v) {
  json_key(ctx, key);
  json_begin_array(ctx);
  for (size_t i = 0; i < n; i++) json_double(ctx, v[i]);
  json_end_array(ctx);
}

/* ---- resolution record of the file (domain.refine; afsim_resolution_read) ---- */

typedef afsim_resolution_summary resolution_info;

static void print_resolution(const resolution_info *ri) {
  if (ri->refine_auto) {
    fprintf(stderr, "  resolution: domain.refine = auto, %g refinements, %g coarsenings, largest grid %g", ri->refinements,
           ri->coarsenings, ri->n_used[0]);
    if (ri->dim == 2) fprintf(stderr, " x %g", ri->n_used[1]);
    fprintf(stderr, "; on the solver's grid: largest tail %.3g, min A %.4g, min I %.4g\n    grids (t: N):", ri->tail_max,
           ri->A_min, ri->I_min);
    for (size_t i = 0; i < ri->n; i++) {
      if (i == 12 && ri->n > 13) {
        fprintf(stderr, " ... (%zu more)", ri->n - 12);
        break;
      }
      if (ri->dim == 2) fprintf(stderr, " %g: %dx%d", ri->t[i], ri->nx[i], ri->ny[i]);
      else fprintf(stderr, " %g: %d", ri->t[i], ri->nx[i]);
    }
    fprintf(stderr, "\n");
  } else {
    fprintf(stderr, "  resolution: fixed grid (domain.refine = off), largest tail fraction %.3g", ri->sample_tail_max);
    if (!isnan(ri->sample_I_min)) fprintf(stderr, ", min I %.4g", ri->sample_I_min);
    fprintf(stderr, "\n");
  }
}

static void warn_resolution(const char *path, const resolution_info *ri) {
  if (ri->under_resolved)
    fprintf(stderr,
            "afsim analyze: warning: %s was computed on a fixed grid (domain.refine = off) that does not resolve the "
            "field (largest spectral tail %.3g > 1e-6%s): its measures are not converged; rerun it with "
            "domain.refine = auto\n",
            path, ri->sample_tail_max, ri->sample_I_min < -1e-6 ? ", I < 0 in a sample" : "");
}

static void print_json(const afsim_analysis *a, const resolution_info *rip) {
  json_writer j;
  json_init(&j, stdout);
  afsim_report_sink sink = {&j, sink_begin, sink_end, sink_number, sink_integer, sink_text, sink_numbers};
  json_begin_object(&j);
  afsim_analysis_report(a, &sink);
  afsim_resolution_report(rip, &sink);
  json_end_object(&j);
  json_finish(&j);
}

/* The human summary (stderr, as every command's). */
static void print_summary(const afsim_analysis *a) {
  fprintf(stderr, "%s: t in [%g, %g] (%zu samples), site x = %g\n", a->path, a->t[0], a->t[a->nt - 1], a->nt, a->site_x);
  if (a->measures & AFSIM_ANALYZE_PSD)
    fprintf(stderr, "  psd: peak frequency %.6g, peak wavenumber %.6g (segment %zu, %zu segments)\n", a->peak_frequency,
           a->peak_wavenumber, a->welch.segment, a->welch.nseg);
  if (a->measures & AFSIM_ANALYZE_INCOHERENCE)
    fprintf(stderr, "  incoherence: S_paper %.4g (delta %g, <A_c> %.4g, %zu coherent sites), S_gopal %.4g (%zu bins, delta "
           "%.3g, DM %g)\n",
           a->S_paper, a->delta, a->Ac, a->ncoherent, a->gopal.S, a->gopal.bins, a->gopal.delta, a->gopal.DM);
  if (a->measures & AFSIM_ANALYZE_PEAKS)
    fprintf(stderr, "  peaks: %.2f per sample, merging %ld, emerging %ld, splitting %ld, vanishing %ld\n",
           a->peaks.mean_count, a->peaks.merging, a->peaks.emerging, a->peaks.splitting, a->peaks.vanishing);
  if (a->measures & AFSIM_ANALYZE_SVD)
    for (int c = 0; c < 2; c++)
      fprintf(stderr, "  svd (%s): Y1 %.4g, modes for 97 %% %zu, 99 %% %zu, error of %zu modes %.3g\n",
             c ? "centred" : "raw", a->svd[c].energy[0], a->svd[c].modes_97, a->svd[c].modes_99,
             a->reconstruct_modes, a->reconstruction_error[c]);
  if (a->measures & AFSIM_ANALYZE_CLASSIFY)
    fprintf(stderr, "  class: %s (%s)\n", afsim_class_name(a->cls.cls), a->cls.reason);
}

int cmd_analyze(int argc, char **argv) {
  analyze_args a = {0};
  afsim_analysis_defaults(&a.o);
  cli_opt rows[32];
  cli_spec spec = {.cmd = "analyze", .usage = usage, .footer = footer, .opts = rows, .nopts = analyze_rows(&a, rows),
                   .unknown = "unknown or incomplete option", .positional = take_run, .positional_ctx = &a};
  int help;
  cli_begin(spec.cmd, argc, argv);
  int rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help || (rc = analyze_validate(&a)) != CLI_OK) return rc;
  afsim_analysis an;
  afsim_error err;
  if (afsim_analyze_run(a.run, &a.o, &an, &err) != AFSIM_OK) return cli_fail_err(spec.cmd, &err);
  if ((a.output && afsim_analysis_write(&an, a.output, &err) != AFSIM_OK) ||
      (a.prefix && afsim_analysis_plot(&an, a.prefix, &err) != AFSIM_OK)) {
    afsim_analysis_free(&an);
    return cli_fail_err(spec.cmd, &err);
  }
  resolution_info ri;
  afsim_resolution_read(a.run, &ri);
  warn_resolution(a.run, &ri);
  if (a.json) print_json(&an, &ri);
  else if (!a.quiet) {
    print_summary(&an);
    print_resolution(&ri);
  }
  afsim_analysis_free(&an);
  return CLI_OK;
}
