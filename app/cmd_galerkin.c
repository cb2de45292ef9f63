/* afsim galerkin: the reduced M-mode models of the paper's Appendix A. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/galerkin.h"
#include "cli.h"
#include "commands.h"

#define STR(x) #x
#define XSTR(x) STR(x) /* "64" */

static const char usage[] =
    "usage: afsim galerkin --modes M [--variant projected|paper] [--mean] [CONFIG.ini] [--set SECTION.KEY=VALUE]...\n"
    "                      [--init a1=..,i1=..,...] [-o FILE.h5] [--png-prefix P] [--transient T0]\n"
    "                      [--pde [--pde-stress linear|saturating]]\n"
    "                      [--json] [--quiet]\n\n"
    "Integrates the Galerkin truncation of the 1D model onto M cosine modes (paper, Appendix A), with the\n"
    "appendix's linear stress, by the adaptive Lawson/Dormand-Prince 5(4) method, and reports the regime\n"
    "(steady, periodic, aperiodic) the amplitudes settle into. Derivation: docs/galerkin.md.\n"
    "CONFIG.ini and --set: the keys of afsim run: model.Pe, model.beta, model.R, model.alpha, model.A0, ...,\n"
    "domain.L, time.T, time.rtol, time.atol, output.every; model.stress: linear (the appendix's, default\n"
    "here) or saturating (Eq. 6 to second order; projected only).";

typedef struct galerkin_args {
  cli_config_args ca;
  const char *output, *png_prefix, *init, *variant_name;
  int modes, have_modes, json, quiet, pde, mean, pde_stress;
  double transient;
  afsim_galerkin_variant variant;
  double u0[2 * AFSIM_GALERKIN_MAX_MODES + 1];
} galerkin_args;

static int parse_pde_stress(const char *cmd, const char *given, const char *v, void *dest) {
  (void)given;
  if (strcmp(v, "saturating") == 0) *(int *)dest = 2;
  else if (strcmp(v, "linear") == 0) *(int *)dest = 1;
  else return cli_fail(cmd, AFSIM_ERR_INPUT, "--pde-stress '%s': must be linear or saturating", v);
  return 0;
}

/* Table order is the order of the JSON echo: modes, variant, mean. */
static size_t galerkin_rows(galerkin_args *a, cli_opt *rows) {
  const cli_opt table[] = {
      {.name = "--modes", .meta = "M", .kind = CLI_OPT_INT, .dest = &a->modes, .min = -CLI_BIG, .max = CLI_BIG,
       .bad = "not an integer (1.." XSTR(AFSIM_GALERKIN_MAX_MODES) ")", .seen = &a->have_modes, .json = "modes",
       .help = "number of cosine modes, 1.." XSTR(AFSIM_GALERKIN_MAX_MODES) " (required)"},
      {.name = "--variant", .meta = "V", .kind = CLI_OPT_STRING, .dest = &a->variant_name, .json = "variant",
       .help = "projected (default): the exact projection, any M;\n"
               "paper: the appendix's printed two-mode equations (M = 2, A0 = I0 = 1)"},
      {.name = "--mean", .kind = CLI_OPT_FLAG, .dest = &a->mean, .json = "mean",
       .help = "projected variant: the mean of A is an unknown too (a_0; the appendix holds it\n"
               "at A0; the mean of I is conserved exactly)"},
      {.name = "--init", .meta = "LIST", .kind = CLI_OPT_STRING, .dest = &a->init,
       .help = "initial amplitudes a<n>=VALUE, i<n>=VALUE, a0=VALUE with --mean\n(default a1=0.01, all others 0)"},
      {.name = "-o", .alias = "--output", .meta = "FILE.h5", .kind = CLI_OPT_STRING, .dest = &a->output,
       .help = "HDF5 output: /t, /a [nt][M], /i [nt][M], /eps [nt][M] (/a0 with --mean), /k,\n"
               "/linear_eigenvalues [2M][2],\nevery parameter as an attribute (default: output.file when set, else none)"},
      {.name = "--png-prefix", .meta = "P", .kind = CLI_OPT_STRING, .dest = &a->png_prefix,
       .help = "figures P_timeseries.png, P_phase.png, P_kymograph.png, P_attractor.png (M >= 3)"},
      CLI_ROW_TRANSIENT(NULL, &a->transient, "judge the regime on t >= T0 (default time.T / 2)"),
      {.name = "--pde", .kind = CLI_OPT_FLAG, .dest = &a->pde,
       .help = "also run the full PDE (domain.N points, linear stress) from the same cosine data\n"
               "and compare its cosine amplitudes 1..M (HDF5 /pde/a, /pde/i)"},
      {.name = "--pde-stress", .meta = "S", .kind = CLI_OPT_CUSTOM, .parse = parse_pde_stress, .dest = &a->pde_stress,
       .help = "the PDE's stress: linear or saturating (the paper's Eq. 6); default model.stress;\nimplies --pde"},
      CLI_ROW_JSON(&a->json, "print a JSON summary on stdout: linear_eigenvalues ([re, im] for mode 1 branch\n"
                             "0, mode 1 branch 1, mode 2 ...), final, regime, steps, ..."),
      CLI_ROW_QUIET(&a->quiet, "no summary line on stderr"),
      CLI_ROW_SET(&a->ca),
  };
  return CLI_ROWS_COPY(rows, table);
}

static void json_doubles(json_writer *j, const char *key, int n, const double *v) {
  json_key(j, key);
  json_begin_array(j);
  for (int q = 0; q < n; q++) json_double(j, v[q]);
  json_end_array(j);
}

static void json_regime(json_writer *j, const afsim_regime_result *r, double transient) {
  json_begin_object(j);
  json_ks(j, "regime", afsim_regime_name(r->regime));
  json_kd(j, "period", r->period);
  json_kl(j, "period_cycles", r->period_peaks);
  json_kl(j, "cycles", r->peaks);
  json_kd(j, "mismatch", r->mismatch);
  json_kd(j, "range", r->range);
  json_kd(j, "transient", transient);
  json_end_object(j);
}

static void json_final(json_writer *j, const afsim_galerkin_run_result *r, int M, int mean) {
  json_key(j, "final");
  json_begin_object(j);
  json_kd(j, "t", r->t_final);
  json_doubles(j, "a", M, r->a);
  json_doubles(j, "i", M, r->i);
  json_doubles(j, "eps", M, r->eps);
  if (mean) json_kd(j, "a0", r->a0);
  json_end_object(j);
}

/* The comparison with the full PDE (--pde). */
static void json_pde(json_writer *j, const afsim_config *cfg, const afsim_galerkin_run_result *r, double transient) {
  json_key(j, "pde");
  json_begin_object(j);
  json_ks(j, "status", r->pde_status);
  json_kl(j, "N", cfg->domain.N);
  json_ks(j, "stress", r->pde_stress_saturating ? "saturating" : "linear");
  json_key(j, "regime");
  json_regime(j, &r->pde_regime, transient);
  json_kd(j, "max_rel_diff", r->pde_max_rel_diff);
  json_kd(j, "outside_fraction", r->pde_outside_fraction);
  json_kd(j, "sine_fraction", r->pde_sine_fraction);
  json_kd(j, "mean_shift", r->pde_mean_shift);
  json_kl(j, "steps", (long long)r->pde_stats.steps);
  json_kd(j, "wall_s", r->pde_stats.wall_s);
  json_end_object(j);
}

/* The JSON summary: the status, the options (modes, variant, mean: from the table), the
 * linear eigenvalues, the final state, the regime, the statistics. */
static void print_json(const afsim_config *cfg, const cli_opt *rows, size_t nrows, const galerkin_args *a,
                       const afsim_galerkin_run_result *r, double transient, const char *failure) {
  const int M = a->modes;
  json_writer j;
  json_init(&j, stdout);
  json_begin_object(&j);
  char status[AFSIM_MSG_LEN + 16] = "complete";
  if (failure) snprintf(status, sizeof status, "failed: %s", failure);
  json_ks(&j, "status", status);
  cli_opt_json(&j, rows, nrows);
  json_ks(&j, "stress", cfg->model.stress == AFSIM_STRESS_LINEAR ? "linear" : "saturating, second order");
  double k[AFSIM_GALERKIN_MAX_MODES];
  for (int n = 1; n <= M; n++) k[n - 1] = 2 * M_PI * n / cfg->domain.L;
  json_doubles(&j, "k", M, k);
  json_key(&j, "linear_eigenvalues");
  json_begin_array(&j);
  for (int q = 0; q < 2 * M; q++) {
    json_begin_array(&j);
    json_double(&j, r->lin_re[q]);
    json_double(&j, r->lin_im[q]);
    json_end_array(&j);
  }
  json_end_array(&j);
  json_final(&j, r, M, a->mean);
  json_key(&j, "regime");
  json_regime(&j, &r->regime, transient);
  json_kd(&j, "A_min", r->A_min);
  json_kd(&j, "A_max", r->A_max);
  json_kl(&j, "steps", (long long)r->stats.steps);
  json_kl(&j, "rejected", (long long)r->stats.rejected);
  json_kl(&j, "rhs_evals", (long long)r->stats.rhs_evals);
  json_kd(&j, "h_min", r->stats.h_min);
  json_kd(&j, "h_max", r->stats.h_max);
  json_kd(&j, "wall_s", r->stats.wall_s);
  json_kl(&j, "samples", r->samples);
  if (r->pde_done) json_pde(&j, cfg, r, transient);
  json_ks_or_null(&j, "output", r->output[0] ? r->output : NULL);
  json_end_object(&j);
  json_finish(&j);
}

/* The configuration: the keys of afsim run, the stress the appendix's linear one unless set
 * otherwise; the keys the truncation does not read are refused. */
static int galerkin_config(galerkin_args *a, afsim_config *cfg) {
  static const char *const cmd = "galerkin";
  afsim_error err;
  if (cli_load_config(&a->ca, cfg, &err) != AFSIM_OK) return cli_fail_err(cmd, &err);
  int stress_key = afsim_config_find_key("model.stress", &err);
  if (stress_key >= 0 && !cfg->is_set[stress_key] &&
      afsim_config_set_value(cfg, "model.stress", "linear", &err) != AFSIM_OK)
    return cli_fail_err(cmd, &err);
  if (afsim_config_finalize(cfg, &err) != AFSIM_OK) return cli_fail_err(cmd, &err);
  for (int k = 0; k < afsim_config_key_count(); k++) {
    const afsim_key_info *ki = afsim_config_key(k);
    if (cfg->is_set[k] != 1) continue;
    if (strcmp(ki->section, "init") == 0)
      return cli_fail(cmd, AFSIM_ERR_INPUT,
                      "init.%s has no effect on afsim galerkin: the amplitudes start from --init a1=..,i1=.. "
                      "(default a1=0.01)",
                      ki->name);
    if (strcmp(ki->section, "output") == 0 && strcmp(ki->name, "png") == 0)
      return cli_fail(cmd, AFSIM_ERR_INPUT, "output.png has no effect on afsim galerkin: use --png-prefix P");
  }
  int file_key = afsim_config_find_key("output.file", &err);
  if (!a->output && file_key >= 0 && cfg->is_set[file_key]) a->output = cfg->output.file;
  return CLI_OK;
}

/* The options, the configuration, the amplitudes of --init, the output paths. */
static int galerkin_validate(galerkin_args *a, afsim_config *cfg) {
  static const char *const cmd = "galerkin";
  afsim_error err;
  if (a->pde_stress) a->pde = 1;
  if (!a->have_modes) return cli_fail(cmd, AFSIM_ERR_INPUT, "--modes M is required (1..%d)", AFSIM_GALERKIN_MAX_MODES);
  if (a->modes < 1 || a->modes > AFSIM_GALERKIN_MAX_MODES)
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--modes %d: the number of modes must be 1..%d", a->modes,
                    AFSIM_GALERKIN_MAX_MODES);
  if (afsim_galerkin_variant_lookup(a->variant_name, &a->variant, &err) != AFSIM_OK)
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--%s", err.msg);
  int rc = galerkin_config(a, cfg);
  if (rc) return rc;
  if (a->mean && a->variant == AFSIM_GALERKIN_PAPER)
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--mean: the printed equations hold the mean fixed; use --variant projected");
  if (a->init && afsim_galerkin_parse_init(a->init, a->modes, a->mean, a->u0, &err) != AFSIM_OK)
    return cli_fail_err(cmd, &err);
  if (a->png_prefix && (!a->png_prefix[0] || !cli_dir_writable(a->png_prefix)))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--png-prefix '%s': the directory does not exist or is not writable",
                    a->png_prefix);
  if (cli_check_output(cmd, a->output == cfg->output.file ? "output.file =" : "-o", a->output)) return CLI_BAD_INPUT;
  return CLI_OK;
}

static void galerkin_summary(const galerkin_args *a, const afsim_galerkin_run_result *res) {
  fprintf(stderr, "afsim galerkin: %d modes (%s), t = %g: %s", a->modes, afsim_galerkin_variant_name(a->variant),
          res->stats.t_end, afsim_regime_name(res->regime.regime));
  if (res->regime.regime == AFSIM_REGIME_PERIODIC) fprintf(stderr, " (period %.6g)", res->regime.period);
  if (res->pde_done)
    fprintf(stderr, "; PDE: %s, max relative difference %.3g", afsim_regime_name(res->pde_regime.regime),
            res->pde_max_rel_diff);
  fprintf(stderr, "; %lu steps (%lu rejected), %lu RHS evaluations, %.3g s%s%s\n", res->stats.steps,
          res->stats.rejected, res->stats.rhs_evals, res->stats.wall_s, res->output[0] ? " -> " : "", res->output);
}

/* The run and its report; a blow-up is an outcome too: the summary says when (regime "diverged"). */
static int galerkin_execute(const galerkin_args *a, const cli_opt *rows, size_t nrows, const afsim_config *cfg,
                            afsim_galerkin_run_result *res) {
  cli_catch_signals();
  afsim_galerkin_run_opts opts = {.modes = a->modes, .variant = a->variant, .mean = a->mean,
                                  .u0 = a->init ? a->u0 : NULL, .output = a->output, .png_prefix = a->png_prefix,
                                  .transient = a->transient, .compare_pde = a->pde, .pde_stress = a->pde_stress,
                                  .stop = &cli_stop};
  afsim_error err;
  afsim_status st = afsim_galerkin_simulate(cfg, &opts, res, &err);
  double judged_from = isnan(a->transient) ? 0.5 * cfg->time.T : a->transient;
  if (a->json && (st == AFSIM_OK || st == AFSIM_ERR_RUN)) {
    print_json(cfg, rows, nrows, a, res, judged_from, st == AFSIM_OK ? NULL : err.msg);
    cli_json_done(); /* the summary carries the regime ("diverged") */
  }
  if (st == AFSIM_INTERRUPTED) {
    fprintf(stderr, "afsim galerkin: interrupted at t = %g%s%s\n", res->stats.t_end,
            a->output ? "; the file is closed with status interrupted: " : "", a->output ? a->output : "");
    return cli_interrupted_code();
  }
  if (st != AFSIM_OK) return cli_fail_err("galerkin", &err);
  if (!a->quiet && !a->json) galerkin_summary(a, res);
  return CLI_OK;
}

int cmd_galerkin(int argc, char **argv) {
  galerkin_args a = {.variant_name = "projected", .transient = NAN};
  cli_opt rows[16];
  cli_spec spec = {.cmd = "galerkin", .usage = usage, .opts = rows, .nopts = galerkin_rows(&a, rows),
                   .footer = "exit codes: 0 complete, 1 run failed (e.g. blow-up), 2 bad input (nothing written),\n"
                             "130/143 interrupted",
                   .unknown = "unknown or incomplete option", .positional = cli_positional_config,
                   .positional_ctx = &a.ca};
  int help;
  cli_begin(spec.cmd, argc, argv);
  int rc = cli_parse(&spec, argc, argv, &help);
  afsim_config cfg;
  if (rc || help || (rc = galerkin_validate(&a, &cfg)) != CLI_OK) return rc;
  afsim_galerkin_run_result *res = malloc(sizeof *res);
  if (!res) return cli_fail(spec.cmd, AFSIM_ERR_NOMEM, "out of memory");
  rc = galerkin_execute(&a, rows, spec.nopts, &cfg, res);
  free(res);
  return rc;
}
