/* afsim run: one simulation. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/distributed.h"
#include "afsim/figures2d.h"
#include "afsim/io.h"
#include "afsim/preflight.h"
#include "afsim/run.h"
#include "afsim/run_stats.h"
#include "cli.h"
#include "commands.h"

static const char usage[] =
    "usage: afsim run [CONFIG.ini] [--set SECTION.KEY=VALUE]... [-o FILE.h5] [--png FILE.png]\n"
    "                 [--resume FILE.h5] [--lyapunov] [--transient T0] [--jobs N] [--force] [--json] [--quiet]\n\n"
    "Runs one simulation of the model (paper Eqs. 7-9, or Sec. 5 with domain.dim = 2) and writes an HDF5\n"
    "file with /t, /x, /A, /I, every parameter as an attribute, and optionally a kymograph figure.\n"
    "CONFIG.ini: an INI file ([model], [domain], [time], [init], [output], [fftw]); see afsim --help.";

static const char footer[] =
    "exit codes: 0 complete, 1 run failed (e.g. blow-up; the file keeps every sample before it),\n"
    "            2 bad input (nothing written), 130 SIGINT, 143 SIGTERM (file closed as interrupted)";

typedef struct run_args {
  cli_config_args ca;
  const char *output, *png, *resume;
  int json, quiet, lyapunov, force, transient_given;
  double lyap_transient;
  long jobs;
} run_args;

static size_t run_rows(run_args *a, cli_opt *rows) {
  const cli_opt table[] = {
      CLI_ROW_SET(&a->ca),
      {.name = "-o", .alias = "--output", .meta = "FILE.h5", .kind = CLI_OPT_STRING, .dest = &a->output,
       .help = "output file (default output.file)"},
      {.name = "--png", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->png,
       .help = "kymograph figure (.png, .svg or .pdf; default output.png)"},
      {.name = "--resume", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->resume,
       .help = "continue FILE (complete, interrupted, or a killed run's FILE.part) to the new\n"
               "time.T, appending to it; only time.T may change (-o is refused: the file is FILE)"},
      {.name = "--lyapunov", .kind = CLI_OPT_FLAG, .dest = &a->lyapunov,
       .help = "also estimate the largest Lyapunov exponent (renormalised twin trajectory,\n"
               "renormalised at every output sample)"},
      {.name = "--transient", .alias = "--lyapunov-transient", .meta = "T0", .kind = CLI_OPT_DOUBLE,
       .dest = &a->lyap_transient, .min = 0, .max = CLI_BIG, .seen = &a->transient_given,
       .need = "T0 (start of the analysis window)", .bad = "must be a number >= 0 (start of the analysis window)",
       .help = "start of the analysis window: the Lyapunov estimate skips t < T0 (implies\n--lyapunov)"},
      CLI_ROW_JOBS(&a->jobs, "threads of a 2D run (fftw.threads); 1D runs are serial"),
      {.name = "--force", .kind = CLI_OPT_FLAG, .dest = &a->force,
       .help = "run even if the output would exceed output.max_size (default 10 GB) or the\n"
               "free space on its file system (the estimate is checked before anything runs)"},
      CLI_ROW_JSON(&a->json, "print a JSON summary on stdout at the end (failures: {\"error\": ...})"),
      CLI_ROW_QUIET(&a->quiet, "no progress bar and no summary line (warnings and errors still on stderr)"),
  };
  return CLI_ROWS_COPY(rows, table);
}

/* The configuration of a new run, or of the resumed file with the file and --set on top
 * (only time.T may differ); --jobs as fftw.threads; finalized. */
static afsim_status run_config(const run_args *a, afsim_config *cfg, afsim_error *err) {
  afsim_status st;
  if (a->resume) {
    afsim_runreader *r;
    if ((st = afsim_runreader_open(&r, a->resume, err)) != AFSIM_OK) {
      char part[AFSIM_PATH_LEN + 8];
      snprintf(part, sizeof part, "%s.part", a->resume);
      afsim_error e2;
      if (afsim_runreader_open(&r, part, &e2) != AFSIM_OK) {
        if (access(a->resume, F_OK) != 0 && access(part, F_OK) == 0) *err = e2;
        return err->status;
      }
    }
    *cfg = *afsim_runreader_config(r);
    afsim_runreader_close(r);
    if (a->ca.config_path && (st = afsim_config_load_file(cfg, a->ca.config_path, err)) != AFSIM_OK) return st;
    for (int k = 0; k < a->ca.nsets; k++)
      if ((st = afsim_config_set(cfg, a->ca.sets[k], err)) != AFSIM_OK) return st;
  } else if ((st = cli_load_config(&a->ca, cfg, err)) != AFSIM_OK) {
    return st;
  }
  if (a->jobs) {
    /* --jobs N: the threads of a 2D run (fftw.threads); a 1D run is serial */
    if (cfg->domain.dim != 2)
      return afsim_error_set(err, AFSIM_ERR_INPUT,
                             "--jobs %ld has no effect on a 1D run (serial): afsim sweep --jobs N runs many 1D runs at once",
                             a->jobs);
    char text[32];
    snprintf(text, sizeof text, "%ld", a->jobs);
    if ((st = afsim_config_set_value(cfg, "fftw.threads", text, err)) != AFSIM_OK) return st;
  }
  return afsim_config_finalize(cfg, err);
}

/* Everything that can be checked before the run: the output paths, the 2D figure keys, the
 * size estimate (said aloud when it is large). */
static int run_preflight(const run_args *a, const afsim_config *cfg) {
  afsim_error err;
  if (a->png && a->png[0] && cli_check_figure("run", a->png)) return CLI_BAD_INPUT;
  if (!a->resume && cli_check_output("run", a->output ? "-o" : "output.file =", a->output ? a->output : cfg->output.file))
    return CLI_BAD_INPUT;
  const char *fig = a->png ? a->png : cfg->output.png;
  if (fig[0] && cli_check_output("run", a->png ? "--png" : "output.png =", fig)) return CLI_BAD_INPUT;
  if (afsim_figures2d_check(cfg, &err) != AFSIM_OK) return cli_fail_err("run", &err);
  if (fig[0] && afsim_preflight_path(fig, "--png", &err) != AFSIM_OK) return cli_fail_err("run", &err);
  if (!a->resume) {
    afsim_estimate est;
    if (afsim_preflight(cfg, a->output ? a->output : cfg->output.file, 0, a->force, &est, &err) != AFSIM_OK)
      return cli_fail_err("run", &err);
    if (!a->quiet && (est.steps > 1e8 || est.bytes > 1e9))
      fprintf(stderr, "afsim run: estimate: %.3g steps, %.3g samples, %.3g GB of output\n", est.steps, est.samples,
              est.bytes / 1e9);
  }
  return CLI_OK;
}

static void run_json(const afsim_run_result *res, int dim, int lyapunov) {
  json_writer j;
  json_init(&j, stdout);
  json_begin_object(&j);
  json_ks(&j, "status", res->status);
  for (size_t i = 0; i < afsim_run_stat_count(); i++) { /* the one list of run statistics */
    const afsim_run_stat *st = afsim_run_stat_at(i);
    if (!afsim_run_stat_applies(st, res, dim)) continue;
    if (st->integer) json_kl(&j, afsim_run_stat_name(st, dim), (long long)st->get(res));
    else json_kd(&j, afsim_run_stat_name(st, dim), st->get(res));
  }
  json_kl(&j, "samples", res->samples);
  if (lyapunov) json_kd(&j, "lyapunov", res->lyapunov);
  json_ks_or_null(&j, "output", res->output[0] ? res->output : NULL);
  json_end_object(&j);
  json_finish(&j);
  cli_json_done(); /* the summary carries the status */
}

static void progress(void *ctx, double t, double T, const afsim_stats *st) {
  cli_progress *p = ctx;
  if (!p->enabled) return;
  double frac = T > 0 ? t / T : 1;
  double rate = st->wall_s > 0 ? st->steps / st->wall_s : 0;
  double eta = frac > 0 ? st->wall_s * (1 - frac) / frac : 0;
  char bar[31];
  cli_progress_bar(bar, frac);
  fprintf(stderr, "\r  t = %-9.4g / %-9.4g [%s] %8.0f steps/s  ETA %4.0f s ", t, T, bar, rate, eta);
  p->drawn = 1;
}

static void warning(void *ctx, const char *msg) {
  cli_progress_end(ctx);
  fprintf(stderr, "afsim run: warning: %s\n", msg);
}

/* The run, its 2D figures, the report. */
static int run_execute(const run_args *a, const afsim_config *cfg) {
  cli_catch_signals();
  cli_progress ps = {.enabled = !a->quiet && isatty(STDERR_FILENO)};
  afsim_run_opts opts = {.output = a->output, .resume = a->resume, .png = a->png, .stop = &cli_stop,
                         .lyapunov = a->lyapunov, .lyapunov_transient = a->lyap_transient, .progress = progress,
                         .warning = warning, .ctx = &ps, .force = a->force};
  afsim_run_result res;
  afsim_error err;
  afsim_status st = afsim_simulate(cfg, &opts, &res, &err);
  if (st == AFSIM_OK && res.output[0] && afsim_mpi_rank() == 0) /* 2D: snapshots, section figure, movie frames */
    st = afsim_figures2d_write(res.output, cfg, a->png ? a->png : cfg->output.png, &err);
  cli_progress_end(&ps);
  if (a->json) run_json(&res, cfg->domain.dim == 2 ? 2 : 1, a->lyapunov);
  if (st == AFSIM_INTERRUPTED) {
    fprintf(stderr, "afsim run: interrupted at t = %g; %s is closed (status interrupted), continue with --resume\n",
            res.stats.t_end, res.output[0] ? res.output : "the file");
    return cli_interrupted_code();
  }
  if (st != AFSIM_OK) return cli_fail_err("run", &err);
  if (!a->quiet && !a->json)
    fprintf(stderr, "afsim run: complete: t = %g, %lu steps (%lu rejected), %lu RHS evaluations, %.3g s -> %s\n",
            res.stats.t_end, res.stats.steps, res.stats.rejected, res.stats.rhs_evals, res.stats.wall_s, res.output);
  return CLI_OK;
}

int cmd_run(int argc, char **argv) {
  /* under mpirun: one distributed 2D run (afsim/distributed.h), reported by process 0 alone */
  afsim_error err;
  cli_begin("run", argc, argv);
  if (afsim_mpi_start(&argc, &argv, &err) != AFSIM_OK) return cli_fail_err("run", &err);
  if (afsim_mpi_rank() > 0) {
    if (!freopen("/dev/null", "w", stdout)) fclose(stdout);
    if (!freopen("/dev/null", "w", stderr)) fclose(stderr);
  }
  run_args a = {0};
  cli_opt rows[16];
  cli_spec spec = {.cmd = "run", .usage = usage, .footer = footer, .opts = rows, .nopts = run_rows(&a, rows),
                   .unknown = "unknown or incomplete option", .positional = cli_positional_config,
                   .positional_ctx = &a.ca};
  int help, rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help) return rc;
  if (a.transient_given) a.lyapunov = 1;
  if (a.resume && a.output)
    return cli_fail("run", AFSIM_ERR_INPUT,
                    "-o %s with --resume %s: a resumed run appends to its own file; drop -o (or copy the file first)",
                    a.output, a.resume);
  afsim_config cfg;
  if (run_config(&a, &cfg, &err) != AFSIM_OK) return cli_fail_err("run", &err);
  if ((rc = run_preflight(&a, &cfg)) != CLI_OK) return rc;
  return run_execute(&a, &cfg);
}
