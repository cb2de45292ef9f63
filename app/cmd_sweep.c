/* afsim sweep: many runs as one command, on threads and (under mpirun) MPI ranks. */
#include <math.h>
#ifdef AFSIM_HAVE_MPI /* -DAFSIM_MPI=OFF: cmake/mpi.cmake */
#include <mpi.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/preflight.h"
#include "afsim/run.h"
#include "afsim/sweep.h"
#include "cli.h"
#include "commands.h"

static const char usage[] =
    "usage: afsim sweep [CONFIG.ini] [--set SECTION.KEY=VALUE]... --vary SPEC [--vary SPEC]...\n"
    "                   [--seeds K] [--analyze LIST] [-o FILE.h5] [--csv FILE] [--points-csv FILE]\n"
    "                   [--png-prefix P] [--plot COL[,COL]] [--keep-runs DIR] [--jobs N] [--fresh]\n"
    "                   [--transient T0] [--delta D] [--max-rows N] [--site X] [--json] [--quiet]\n\n"
    "Runs the product of the --vary value lists times K seeds on top of CONFIG.ini and --set, analyses\n"
    "every run in memory, and writes one table (one row per run) with aggregates over seeds.\n\n"
    "Resuming: every finished run is appended to the journal at once, so after Ctrl-C, a crash or kill -9\n"
    "the same command runs only the missing runs and writes the same table. A run that fails (blow-up)\n"
    "is recorded with its status and message, and the sweep goes on.\n"
    "MPI: mpirun -np P afsim sweep ... distributes the runs over P ranks (rank 0 writes the files); as root,\n"
    "Open MPI needs OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (or mpirun --allow-run-as-root).";

static const char footer[] =
    "exit codes: 0 every run recorded and the table written (failed runs included), 1 runs could not be\n"
    "            executed or files not written, 2 bad input (nothing run), 130 SIGINT, 143 SIGTERM";

typedef struct sweep_args {
  cli_config_args ca;
  const char *vary_items[AFSIM_SWEEP_MAX_AXES + 1];
  cli_list vary;
  long seeds, jobs;
  const char *analyze, *output, *csv, *points_csv, *png_prefix, *keep_runs, *plot_list;
  char *plot_text;
  const char *plot[AFSIM_SWEEP_MAX_COLS];
  size_t nplot;
  int fresh, json, quiet;
  afsim_sweep_analysis_opts ao;
} sweep_args;

static size_t sweep_rows(sweep_args *a, cli_opt *rows) {
  const cli_opt table[] = {
      {.name = "--vary", .meta = "KEY:start:stop:count", .kind = CLI_OPT_LIST, .dest = &a->vary,
       .help = "count equally spaced values, both ends included (number keys); or --vary\n"
               "KEY=v1,v2,...: listed values (any key); repeatable, the first --vary is the slowest index"},
      {.name = "--seeds", .meta = "K", .kind = CLI_OPT_LONG, .dest = &a->seeds, .min = 1, .max = 1e18,
       .help = "K runs per point with init.seed = 1..K (needs init.type = random, or gauss2 in 2D)"},
      {.name = "--analyze", .meta = "LIST", .kind = CLI_OPT_STRING, .dest = &a->analyze,
       .help = "comma-separated: incoherence (S of Sec. 4, Gopal's S and DM), classify (class of the\n"
               "pattern), psd (temporal and spatial spectral peaks), lyapunov (largest exponent), svd\n"
               "(POD energies); on the window [T0, T] of A (2D: the section at output.section_y)"},
      CLI_ROW_TRANSIENT(NULL, &a->ao.transient, "start of the analysis window (default T/2; also the Lyapunov transient)"),
      {.name = "--delta", .meta = "D", .kind = CLI_OPT_DOUBLE, .dest = &a->ao.delta, .min = 0, .max = CLI_BIG,
       .help = "band half-width of the strength of incoherence (default 0.05)"},
      {.name = "--max-rows", .meta = "N", .kind = CLI_OPT_LONG, .dest = &a->ao.max_rows, .min = 32, .max = 1e18,
       .help = "kymograph rows kept per run, subsampled evenly (default 2048)"},
      {.name = "--site", .meta = "X", .kind = CLI_OPT_DOUBLE, .dest = &a->ao.site, .min = -CLI_BIG, .max = CLI_BIG,
       .help = "x of the site for the temporal PSD (default L/2)"},
      {.name = "-o", .alias = "--output", .meta = "FILE.h5", .kind = CLI_OPT_STRING, .dest = &a->output,
       .help = "results file (default sweep.h5); the journal is FILE.h5.journal"},
      {.name = "--csv", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->csv, .help = "the runs table as CSV"},
      {.name = "--points-csv", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->points_csv,
       .help = "the aggregates per point as CSV"},
      {.name = "--png-prefix", .meta = "P", .kind = CLI_OPT_STRING, .dest = &a->png_prefix,
       .help = "figures P_S.png ... (scalar against the last varied key, one curve per value of\n"
               "the others, error bars over seeds; a heat map for two keys with many values) and,\n"
               "with classify and two varied keys, P_classes.png: the class symbols over the\n"
               "linear-stability phase diagram"},
      {.name = "--plot", .meta = "COLS", .kind = CLI_OPT_STRING, .dest = &a->plot_list,
       .help = "the scalars drawn (default: S, lyapunov, psd_f_peak, svd_Y1 as analysed)"},
      {.name = "--keep-runs", .meta = "DIR", .kind = CLI_OPT_STRING, .dest = &a->keep_runs,
       .help = "keep each run's HDF5 file as DIR/run_NNNNNN.h5"},
      CLI_ROW_JOBS(&a->jobs, "runs in parallel per process, each single-threaded (default: all cores; 1 per\n"
                             "rank under mpirun)"),
      {.name = "--fresh", .kind = CLI_OPT_FLAG, .dest = &a->fresh,
       .help = "discard the journal of an earlier start and run everything again"},
      CLI_ROW_JSON(&a->json, "print a JSON summary on stdout at the end (failures: {\"error\": ...})"),
      CLI_ROW_QUIET(&a->quiet, "no progress bar and no summary line"),
      CLI_ROW_SET(&a->ca),
  };
  return CLI_ROWS_COPY(rows, table);
}

/* Everything checked before any run: the ranges, --plot, every output path. */
static int sweep_validate(sweep_args *a) {
  static const char *const cmd = "sweep";
  for (int v = 0; v < a->vary.n; v++)
    if (cli_check_range_spec(cmd, "--vary", a->vary.items[v], "Pe:10:30:21")) return CLI_BAD_INPUT;
  if (a->plot_list) { /* a comma list of columns */
    if (!(a->plot_text = strdup(a->plot_list))) return cli_fail(cmd, AFSIM_ERR_NOMEM, "out of memory");
    for (char *tok = strtok(a->plot_text, ","); tok && a->nplot < AFSIM_SWEEP_MAX_COLS; tok = strtok(NULL, ","))
      a->plot[a->nplot++] = tok;
    if (a->nplot == 0) return cli_fail(cmd, AFSIM_ERR_INPUT, "--plot: empty list of columns");
  }
  if (a->png_prefix && !a->png_prefix[0]) return cli_fail(cmd, AFSIM_ERR_INPUT, "--png-prefix: empty prefix");
  /* pre-flight (afsim/preflight.h): every output path, before any run */
  const char *paths[] = {a->output, a->csv, a->points_csv}, *what[] = {"-o", "--csv", "--points-csv"};
  afsim_error perr;
  for (int k = 0; k < 3; k++)
    if ((k == 0 || paths[k]) && afsim_preflight_path(paths[k], what[k], &perr) != AFSIM_OK)
      return cli_fail_err(cmd, &perr);
  if (cli_check_prefix(cmd, "--png-prefix", a->png_prefix)) return CLI_BAD_INPUT;
  if (a->nplot && !a->png_prefix)
    return cli_fail(cmd, AFSIM_ERR_INPUT, "--plot chooses what --png-prefix draws: give --png-prefix too");
  return CLI_OK;
}

static void sweep_json(afsim_status st, const afsim_sweep_summary *sum, long seeds, const char *output) {
  json_writer j;
  json_init(&j, stdout);
  json_begin_object(&j);
  json_ks(&j, "status", st == AFSIM_OK ? "complete" : st == AFSIM_INTERRUPTED ? "interrupted" : "failed");
  json_kl(&j, "runs_total", (long long)sum->runs_total);
  json_kl(&j, "points", (long long)sum->points);
  json_kl(&j, "seeds", seeds);
  json_kl(&j, "runs_in_journal", (long long)sum->runs_in_journal);
  json_kl(&j, "runs_executed", (long long)sum->runs_executed);
  json_kl(&j, "runs_complete", (long long)sum->runs_complete);
  json_kl(&j, "runs_failed", (long long)sum->runs_failed);
  json_kl(&j, "runs_negative_I", (long long)sum->runs_negative_I);
  json_kd(&j, "I_min", sum->I_min);
  json_kl(&j, "jobs", sum->jobs);
  json_kl(&j, "ranks", sum->ranks);
  json_kd(&j, "wall_s", sum->wall_s);
  json_kd(&j, "runs_per_s", sum->wall_s > 0 ? (double)sum->runs_executed / sum->wall_s : NAN);
  json_kd(&j, "run_wall_s_mean", sum->runs_executed ? sum->run_wall_s / (double)sum->runs_executed : NAN);
  json_kd(&j, "run_cpu_s_mean", sum->runs_executed ? sum->run_cpu_s / (double)sum->runs_executed : NAN);
  json_kd(&j, "run_cpu_s_total", sum->run_cpu_s);
  json_ks_or_null(&j, "output", sum->written ? output : NULL);
  json_ks(&j, "journal", sum->journal);
  json_kl(&j, "figures", sum->figures);
  json_end_object(&j);
  json_finish(&j);
  cli_json_done(); /* the summary carries the status */
}

static void progress(void *ctx, const afsim_sweep_progress *p) {
  cli_progress *s = ctx;
  if (!s->enabled) return;
  char bar[31], eta[32];
  cli_progress_bar(bar, p->total ? (double)p->done / (double)p->total : 1);
  cli_eta_text(eta, p->eta_s);
  fprintf(stderr, "\r  runs %zu/%zu (%zu failed) [%s] %.3g runs/s  ETA %s   ", p->done, p->total, p->failed, bar,
          p->elapsed_s > 0 ? (double)p->executed / p->elapsed_s : 0.0, eta);
  s->drawn = 1;
}

/* The command line, stored in the results file (NULL if out of memory). */
static char *command_line(int argc, char **argv) {
  size_t len = 16;
  for (int i = 0; i < argc; i++) len += strlen(argv[i]) + 1;
  char *command = malloc(len);
  if (command) {
    snprintf(command, len, "afsim");
    for (int i = 0; i < argc; i++) strcat(strcat(command, " "), argv[i]);
  }
  return command;
}

/* The runs (every rank), the files and the report (rank 0). */
static int sweep_execute(const sweep_args *a, afsim_sweep_plan *plan, int use_mpi, int rank, int argc, char **argv) {
  cli_catch_signals();
  cli_progress ps = {.enabled = rank == 0 && !a->quiet && isatty(STDERR_FILENO)};
  char *command = command_line(argc, argv);
  afsim_sweep_opts so = {.output = a->output, .csv = a->csv, .points_csv = a->points_csv, .png_prefix = a->png_prefix,
                         .plot = a->nplot ? a->plot : NULL, .nplot = a->nplot, .keep_runs = a->keep_runs,
                         .jobs = (int)a->jobs, .mpi = use_mpi, .fresh = a->fresh, .command = command,
                         .stop = &cli_stop, .progress = progress, .ctx = &ps};
  afsim_sweep_summary sum;
  afsim_error err;
  afsim_status st = afsim_sweep_execute(plan, &so, &sum, &err);
  free(command);
  cli_progress_end(&ps);
  if (rank == 0 && a->json && st != AFSIM_ERR_INPUT) sweep_json(st, &sum, plan->seeds, a->output);
  if (st == AFSIM_INTERRUPTED) {
    if (rank == 0) fprintf(stderr, "afsim sweep: %s; run the same command again to continue\n", err.msg);
    return cli_interrupted_code();
  }
  if (st != AFSIM_OK) return cli_fail_err("sweep", &err);
  if (rank == 0 && !a->quiet && !a->json)
    fprintf(stderr, "afsim sweep: %zu runs (%zu from the journal, %zu executed, %zu failed) in %.3g s -> %s\n",
            sum.runs_total, sum.runs_in_journal, sum.runs_executed, sum.runs_failed, sum.wall_s, a->output);
  /* a warning even under --quiet: such values are in the table (column I_min), not refused */
  if (rank == 0 && sum.runs_negative_I > 0)
    fprintf(stderr,
            "afsim sweep: warning: %zu complete run(s) have I < -%g in their stored samples (lowest %.3g, run %zu; "
            "column I_min): the time error of a depleted field (lower time.rtol) or, with domain.refine = off, a grid "
            "too coarse\n",
            sum.runs_negative_I, AFSIM_NEGATIVE_TOL, sum.I_min, sum.I_min_run);
  return CLI_OK;
}

/* Parse, check, plan and run (between MPI_Init and MPI_Finalize). */
static int sweep_main(sweep_args *a, int use_mpi, int rank, int argc, char **argv) {
  cli_opt rows[24];
  cli_spec spec = {.cmd = "sweep", .usage = usage, .footer = footer, .opts = rows, .nopts = sweep_rows(a, rows),
                   .unknown = "unknown or incomplete option", .positional = cli_positional_config,
                   .positional_ctx = &a->ca};
  int help, rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help || (rc = sweep_validate(a)) != CLI_OK) return rc;
  afsim_config base;
  afsim_error err;
  if (cli_load_config(&a->ca, &base, &err) != AFSIM_OK) return cli_fail_err(spec.cmd, &err);
  afsim_sweep_spec sp = {.base = &base, .vary = a->vary.items, .nvary = (size_t)a->vary.n, .seeds = a->seeds,
                         .analyze = a->analyze, .aopts = &a->ao, .sets = a->ca.sets, .nsets = (size_t)a->ca.nsets};
  afsim_sweep_plan *plan = NULL;
  if (afsim_sweep_plan_create(&plan, &sp, &err) != AFSIM_OK) return cli_fail_err(spec.cmd, &err);
  rc = sweep_execute(a, plan, use_mpi, rank, argc, argv);
  afsim_sweep_plan_free(plan);
  return rc;
}

int cmd_sweep(int argc, char **argv) {
  /* under mpirun (Open MPI sets OMPI_COMM_WORLD_SIZE; PMI_SIZE / PMIX_RANK for other launchers) */
  int use_mpi = getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
  int rank = 0;
  cli_begin("sweep", argc, argv);
#ifndef AFSIM_HAVE_MPI
  if (use_mpi)
    return cli_fail("sweep", AFSIM_ERR_INPUT, "this afsim was built without MPI (-DAFSIM_MPI=OFF): run the sweep "
                    "without mpirun (--jobs N runs it on threads), or rebuild with MPI");
#else
  if (use_mpi) {
    int provided;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank != 0) { /* one report, from rank 0: the others would repeat it */
      if (!freopen("/dev/null", "w", stderr)) fclose(stderr);
      if (!freopen("/dev/null", "w", stdout)) fclose(stdout);
    }
  }
#endif
  sweep_args *a = calloc(1, sizeof *a);
  int rc = a ? CLI_OK : cli_fail("sweep", AFSIM_ERR_NOMEM, "out of memory");
  if (a) {
    a->output = "sweep.h5";
    a->vary = (cli_list){.items = a->vary_items, .cap = AFSIM_SWEEP_MAX_AXES,
                         .too_many = "--vary: at most %d keys can be varied"};
    afsim_sweep_analysis_defaults(&a->ao);
    rc = sweep_main(a, use_mpi, rank, argc, argv);
    free(a->plot_text);
    free(a);
  }
#ifdef AFSIM_HAVE_MPI
  if (use_mpi) MPI_Finalize();
#endif
  return rc;
}
