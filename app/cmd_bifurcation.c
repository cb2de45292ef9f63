/* afsim bifurcation: local extrema at a site against a parameter (Fig. 1a inset). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/analysis.h"
#include "cli.h"
#include "commands.h"

static const char usage[] =
    "usage: afsim bifurcation [CONFIG.ini] --vary KEY:START:STOP:COUNT [--set SECTION.KEY=VALUE]... [options]\n\n"
    "One simulation per value of KEY (COUNT values from START to STOP), in parallel (each run single-threaded).\n"
    "Records the local extrema A_m of A at the site after the transient and the envelope of the oscillation\n"
    "(the RMS over x of the change of A between samples). The Hopf onset combines two estimates: where the\n"
    "envelope growth rates of the values nearest the sign change cross zero (they are linear in KEY - KEY_c),\n"
    "and a fit of amplitude^2 = a (KEY - KEY_c) through the first saturated values; it is given with its\n"
    "uncertainty beside the linear-stability threshold (afsim lsa, discrete modes), with a warning when they\n"
    "differ by more. Each run is marked decaying, growing (not saturated by time.T) or saturated.\n"
    "Details: docs/analysis.md, section 7.";

typedef struct bif_args {
  cli_config_args ca;
  afsim_bifurcation_opts o;
  const char *vary, *output, *png;
  int json, quiet;
  long jobs, count;
  double v0, v1;
  char key[96]; /* of --vary */
} bif_args;

static size_t bif_rows(bif_args *a, cli_opt *rows) {
  const cli_opt table[] = {
      {.name = "--vary", .meta = "K:A:B:N", .kind = CLI_OPT_STRING, .dest = &a->vary,
       .help = "the parameter and its N values from A to B, e.g. Pe:11:14:31 (the paper's Fig. 1a inset)"},
      {.name = "--site", .meta = "X", .kind = CLI_OPT_DOUBLE, .dest = &a->o.site, .min = -CLI_BIG, .max = CLI_BIG,
       .help = "x of the recorded site (default L/2, the centre of the default bump)"},
      CLI_ROW_TRANSIENT(NULL, &a->o.transient, "start of the analysis window: extrema before t = T0 are dropped (default time.T / 2)"),
      {.name = "-o", .alias = "--output", .meta = "FILE.h5", .kind = CLI_OPT_STRING, .dest = &a->output,
       .help = "values, amplitudes, regimes, envelope rates, every extremum, the onset and the threshold"},
      {.name = "--png", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->png, .help = "the diagram (.png, .svg or .pdf)"},
      CLI_ROW_JSON(&a->json, "one JSON object on stdout (otherwise a summary on stderr)"),
      CLI_ROW_JOBS(&a->jobs, "runs in parallel (default: OMP_NUM_THREADS or the number of cores)"),
      {.name = "--fit-points", .meta = "N", .kind = CLI_OPT_SIZE, .dest = &a->o.fit_points, .min = 2, .max = 256,
       .help = "values used by each onset fit (4): the rates nearest the sign change, the first saturated amplitudes"},
      {.name = "--amp-floor", .meta = "A", .kind = CLI_OPT_DOUBLE, .dest = &a->o.amp_floor, .min = 0, .max = CLI_BIG,
       .help = "smaller amplitudes count as homogeneous (1e-4)"},
      CLI_ROW_QUIET(&a->quiet, "no progress line and no summary"),
      CLI_ROW_SET(&a->ca),
  };
  return CLI_ROWS_COPY(rows, table);
}

/* KEY:START:STOP:COUNT */
static int parse_vary(const char *spec, char *key, size_t keylen, double *a, double *b, long *n) {
  const char *c1 = strchr(spec, ':');
  if (!c1 || (size_t)(c1 - spec) >= keylen || c1 == spec) return 0;
  memcpy(key, spec, (size_t)(c1 - spec));
  key[c1 - spec] = 0;
  char *end;
  *a = strtod(c1 + 1, &end);
  if (*end != ':') return 0;
  *b = strtod(end + 1, &end);
  if (*end != ':') return 0;
  const char *cnt = end + 1;
  *n = strtol(cnt, &end, 10);
  return *end == 0 && end != cnt && isfinite(*a) && isfinite(*b);
}

static int bif_validate(bif_args *a) {
  static const char *const cmd = "bifurcation";
  if (a->jobs) a->o.threads = (int)a->jobs;
  if (!a->vary) return cli_fail(cmd, AFSIM_ERR_INPUT, "--vary KEY:START:STOP:COUNT is required");
  if (cli_check_range_spec(cmd, "--vary", a->vary, "Pe:11:14:31")) return CLI_BAD_INPUT;
  if (!parse_vary(a->vary, a->key, sizeof a->key, &a->v0, &a->v1, &a->count))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--vary '%s': expected KEY:START:STOP:COUNT, e.g. Pe:11:14:31", a->vary);
  if (a->count < 2 || !(a->v1 > a->v0))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--vary '%s': need COUNT >= 2 and START < STOP", a->vary);
  if (cli_check_extension(cmd, "-o", a->output, "results file", "h5") || cli_check_figure(cmd, a->png) ||
      cli_check_output(cmd, "-o", a->output) || cli_check_output(cmd, "--png", a->png))
    return CLI_BAD_INPUT;
  return CLI_OK;
}

/* The fields of one point (in the object the caller opened). */
static void json_point(json_writer *j, const afsim_bifurcation_point *p) {
  json_kd(j, "value", p->value);
  json_kd(j, "amplitude", p->amplitude);
  json_kd(j, "decay", p->decay);
  json_kd(j, "growth_rate", p->growth);
  json_kd(j, "growth_rate_se", p->growth_se);
  json_key(j, "growth_window");
  json_begin_array(j);
  json_double(j, p->growth_t0);
  json_double(j, p->growth_t1);
  json_end_array(j);
  json_kb(j, "saturated", p->saturated);
  json_ks(j, "regime", p->regime);
  json_kl(j, "extrema", (long long)p->nextrema);
  json_ks(j, "status", p->status);
}

static void bif_json(const afsim_bifurcation_result *r, const char *key, size_t failed) {
  json_writer j;
  json_init(&j, stdout);
  json_begin_object(&j);
  json_ks(&j, "key", key);
  json_kd(&j, "site_x", r->site_x);
  json_kd(&j, "transient", r->transient);
  json_kd(&j, "onset_estimate", r->onset);
  json_kd(&j, "onset_uncertainty", r->onset_uncertainty);
  json_ks(&j, "onset_method", r->onset_method);
  json_kl(&j, "onset_points", (long long)r->onset_used);
  json_kd(&j, "onset_growth_rate", r->onset_growth);
  json_kd(&j, "onset_growth_slope", r->onset_growth_slope);
  json_kd(&j, "onset_amplitude_fit", r->onset_amplitude);
  json_kd(&j, "onset_slope", r->onset_slope);
  json_kb(&j, "onset_disagrees", r->onset_disagrees);
  json_kd(&j, "linear_threshold", r->linear_threshold);
  json_ks(&j, "linear_threshold_method",
          "afsim/lsa.h over the discrete modes k_n = 2 pi n / L, n = 1..N/2 (exact onset for Pe)");
  json_ks(&j, "linear_class", r->linear_class);
  json_kd(&j, "linear_k", r->linear_k);
  json_kd(&j, "linear_frequency", r->linear_frequency);
  json_kd(&j, "relative_difference", (r->onset - r->linear_threshold) / r->linear_threshold);
  json_kl(&j, "failed_runs", (long long)failed);
  json_key(&j, "points");
  json_begin_array(&j);
  for (size_t i = 0; i < r->npoints; i++) {
    json_begin_object(&j);
    json_point(&j, &r->points[i]);
    json_end_object(&j);
  }
  json_end_array(&j);
  json_end_object(&j);
  json_finish(&j);
}

static void bif_summary(const bif_args *a, const afsim_bifurcation_result *r, size_t failed) {
  const int quiet = a->quiet;
  cli_summary(quiet, "afsim bifurcation: %s from %g to %g (%zu runs, %zu failed), site x = %g, extrema after t = %g\n",
              a->key, a->v0, a->v1, r->npoints, failed, r->site_x, r->transient);
  for (size_t i = 0; i < r->npoints; i++) {
    const afsim_bifurcation_point *p = &r->points[i];
    cli_summary(quiet, "  %s = %-10.6g %-9s amplitude %-10.4g envelope rate %.4g +- %.2g\n", a->key, p->value,
                p->regime, p->amplitude, p->growth, p->growth_se);
  }
  cli_summary(quiet,
              "  onset estimate %.6g +- %.2g (%s, %zu values; amplitude^2 fit: %.6g), linear threshold %.6g (%s, "
              "k = %.4g, f = %.4g)\n",
              r->onset, r->onset_uncertainty, r->onset_method, r->onset_used, r->onset_amplitude, r->linear_threshold,
              r->linear_class, r->linear_k, r->linear_frequency);
}

static void bif_warn(const afsim_bifurcation_result *r) {
  if (r->onset_disagrees)
    fprintf(stderr,
            "afsim bifurcation: warning: the onset estimate %.6g and the linear threshold %.6g differ by %.3g, more than "
            "the estimate's uncertainty %.2g%s\n",
            r->onset, r->linear_threshold, fabs(r->onset - r->linear_threshold), r->onset_uncertainty,
            isfinite(r->onset_uncertainty) ? "" : " (unknown)");
}

static void progress(void *ctx, size_t done, size_t total) {
  cli_progress *p = ctx;
  if (!p->enabled) return;
  fprintf(stderr, "\r  afsim bifurcation: %zu / %zu runs ", done, total);
  p->drawn = 1;
}

/* The runs, the files, the report. */
static int bif_execute(bif_args *a, const afsim_config *cfg, double *values) {
  for (long i = 0; i < a->count; i++) values[i] = a->v0 + (a->v1 - a->v0) * (double)i / (double)(a->count - 1);
  cli_progress ps = {.enabled = !a->quiet && isatty(STDERR_FILENO)};
  a->o.key = a->key;
  a->o.values = values;
  a->o.nvalues = (size_t)a->count;
  a->o.stop = &cli_stop;
  a->o.progress = progress;
  a->o.ctx = &ps;
  cli_catch_signals();
  afsim_bifurcation_result res;
  afsim_error err;
  afsim_status st = afsim_bifurcation_run(cfg, &a->o, &res, &err);
  cli_progress_end(&ps);
  if (st == AFSIM_INTERRUPTED) {
    fprintf(stderr, "afsim bifurcation: interrupted; nothing written\n");
    return 130;
  }
  if (st != AFSIM_OK) return cli_fail_err("bifurcation", &err);
  size_t failed = 0;
  for (size_t i = 0; i < res.npoints; i++) failed += (size_t)res.points[i].failed;
  if (a->output) st = afsim_bifurcation_write(&res, cfg, a->key, a->output, &err);
  if (st == AFSIM_OK && a->png) st = afsim_bifurcation_plot(&res, a->key, a->png, &err);
  int code = failed == res.npoints ? CLI_RUN_FAILED : CLI_OK;
  if (st != AFSIM_OK) code = cli_fail_err("bifurcation", &err);
  else if (a->json) bif_json(&res, a->key, failed);
  else bif_summary(a, &res, failed);
  if (st == AFSIM_OK) bif_warn(&res);
  afsim_bifurcation_free(&res);
  return code;
}

int cmd_bifurcation(int argc, char **argv) {
  bif_args a = {0};
  afsim_bifurcation_defaults(&a.o);
  cli_opt rows[16];
  cli_spec spec = {.cmd = "bifurcation", .usage = usage, .opts = rows, .nopts = bif_rows(&a, rows),
                   .footer = "exit codes: 0 ok, 1 every run failed, 2 bad input (nothing written), 130 interrupted",
                   .positional = cli_positional_config, .positional_ctx = &a.ca};
  int help;
  cli_begin(spec.cmd, argc, argv);
  int rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help || (rc = bif_validate(&a)) != CLI_OK) return rc;
  afsim_config cfg;
  afsim_error err;
  if (cli_build_config(&a.ca, &cfg, &err) != AFSIM_OK) return cli_fail_err(spec.cmd, &err);
  double *values = malloc((size_t)a.count * sizeof(double));
  if (!values) return cli_fail(spec.cmd, AFSIM_ERR_NOMEM, "out of memory");
  rc = bif_execute(&a, &cfg, values);
  free(values);
  return rc;
}
