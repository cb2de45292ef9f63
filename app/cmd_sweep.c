/* afsim sweep: many runs as one command, on threads and (under mpirun) MPI ranks. */
#include <math.h>
#ifdef AFSIM_HAVE_MPI /* -DAFSIM_MPI=OFF: cmake/mpi.cmake */
#include <mpi.h>
#endif
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/preflight.h"
#include "afsim/sweep.h"
#include "cli.h"
#include "commands.h"

static volatile sig_atomic_t stop_flag = 0;
static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig) {
  stop_signal = sig;
  stop_flag = 1; /* running runs stop within a step; finished runs are in the journal */
}

static void sweep_usage(FILE *f) {
  fprintf(f,
          "usage: afsim sweep [CONFIG.ini] [--set SECTION.KEY=VALUE]... --vary SPEC [--vary SPEC]...\n"
          "                   [--seeds K] [--analyze LIST] [-o FILE.h5] [--csv FILE] [--points-csv FILE]\n"
          "                   [--png-prefix P] [--plot COL[,COL]] [--keep-runs DIR] [--jobs N] [--fresh]\n"
          "                   [--transient T0] [--delta D] [--max-rows N] [--site X] [--json] [--quiet]\n\n"
          "Runs the product of the --vary value lists times K seeds on top of CONFIG.ini and --set, analyses\n"
          "every run in memory, and writes one table (one row per run) with aggregates over seeds.\n\n"
          "  --vary KEY:start:stop:count   count equally spaced values, both ends included (number keys)\n"
          "  --vary KEY=v1,v2,...          listed values (any key); the first --vary is the slowest index\n"
          "  --seeds K          K runs per point with init.seed = 1..K (needs init.type = random, or gauss2 in 2D)\n"
          "  --analyze LIST     comma-separated: incoherence (S of Sec. 4, Gopal's S and DM), classify (class of\n"
          "                     the pattern), psd (temporal and spatial spectral peaks), lyapunov (largest\n"
          "                     exponent), svd (POD energies); on the window [T0, T] of A (2D: the section at\n"
          "                     output.section_y)\n"
          "  --transient T0     start of the analysis window (default T/2; also the Lyapunov transient)\n"
          "  --delta D          band half-width of the strength of incoherence (default 0.05)\n"
          "  --max-rows N       kymograph rows kept per run, subsampled evenly (default 2048)\n"
          "  --site X           x of the site for the temporal PSD (default L/2)\n"
          "  -o FILE.h5         results file (default sweep.h5); the journal is FILE.h5.journal\n"
          "  --csv FILE         the runs table as CSV;  --points-csv FILE: the aggregates per point as CSV\n"
          "  --png-prefix P     figures P_S.png ... (scalar against the last varied key, one curve per value of\n"
          "                     the others, error bars over seeds; a heat map for two keys with many values) and,\n"
          "                     with classify and two varied keys, P_classes.png: the class symbols over the\n"
          "                     linear-stability phase diagram\n"
          "  --plot COLS        the scalars drawn (default: S, lyapunov, psd_f_peak, svd_Y1 as analysed)\n"
          "  --keep-runs DIR    keep each run's HDF5 file as DIR/run_NNNNNN.h5\n"
          "  --jobs N           runs in parallel per process, each single-threaded (default: all cores; 1 per\n"
          "                     rank under mpirun; alias --threads)\n"
          "  --fresh            discard the journal of an earlier start and run everything again\n"
          "  --json             print a JSON summary on stdout at the end (failures: {\"error\": ...})\n"
          "  --quiet            no progress bar and no summary line\n\n"
          "Resuming: every finished run is appended to the journal at once, so after Ctrl-C, a crash or kill -9\n"
          "the same command runs only the missing runs and writes the same table. A run that fails (blow-up)\n"
          "is recorded with its status and message, and the sweep goes on.\n"
          "MPI: mpirun -np P afsim sweep ... distributes the runs over P ranks (rank 0 writes the files); as root,\n"
          "Open MPI needs OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (or mpirun --allow-run-as-root).\n\n"
          "exit codes: 0 every run recorded and the table written (failed runs included), 1 runs could not be\n"
          "            executed or files not written, 2 bad input (nothing run), 130 SIGINT, 143 SIGTERM\n");
}

typedef struct progress_state {
  int enabled, drawn;
} progress_state;

static void progress(void *ctx, const afsim_sweep_progress *p) {
  progress_state *s = ctx;
  if (!s->enabled) return;
  double frac = p->total ? (double)p->done / (double)p->total : 1;
  char bar[31];
  cli_progress_bar(bar, frac);
  char eta[32] = "  -  ";
  if (isfinite(p->eta_s)) snprintf(eta, sizeof eta, "%.0f s", p->eta_s);
  fprintf(stderr, "\r  runs %zu/%zu (%zu failed) [%s] %.3g runs/s  ETA %s   ", p->done, p->total, p->failed, bar,
          p->elapsed_s > 0 ? (double)p->executed / p->elapsed_s : 0.0, eta);
  s->drawn = 1;
}

/* Split a comma list in place. */
static size_t split_list(char *s, const char **items, size_t max) {
  size_t n = 0;
  for (char *tok = strtok(s, ","); tok && n < max; tok = strtok(NULL, ",")) items[n++] = tok;
  return n;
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
    if (rank != 0) {
      /* one report, from rank 0: the others would repeat it */
      if (!freopen("/dev/null", "w", stderr)) fclose(stderr);
      if (!freopen("/dev/null", "w", stdout)) fclose(stdout);
    }
  }
#endif
  int rc = CLI_OK;
#define FAIL(...)                                           \
  do {                                                      \
    rc = cli_fail("sweep", AFSIM_ERR_INPUT, __VA_ARGS__);   \
    goto done;                                              \
  } while (0)

  cli_config_args ca = {0};
  const char *vary[AFSIM_SWEEP_MAX_AXES + 1];
  size_t nvary = 0;
  long seeds = 0;
  const char *analyze = NULL, *output = "sweep.h5", *csv = NULL, *points_csv = NULL, *png_prefix = NULL;
  const char *keep_runs = NULL;
  char *plot_text = NULL;
  const char *plot[AFSIM_SWEEP_MAX_COLS];
  size_t nplot = 0;
  long jobs = 0;
  int fresh = 0, json = 0, quiet = 0;
  afsim_sweep_analysis_opts ao;
  afsim_sweep_analysis_defaults(&ao);
  afsim_sweep_plan *plan = NULL;

  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int taken = cli_take_set(&ca, argc, argv, &i);
    if (taken < 0) FAIL("--set needs SECTION.KEY=VALUE");
    if (taken) continue;
    if ((taken = cli_take_jobs("sweep", argc, argv, &i, &jobs)) != 0) {
      if (taken == 1) continue;
      rc = taken;
      goto done;
    }
    if ((taken = cli_take_transient("sweep", argc, argv, &i, NULL, &ao.transient)) != 0) {
      if (taken == 1) continue;
      rc = taken;
      goto done;
    }
    int has_value = i + 1 < argc;
    if (cli_is_help(a)) {
      if (rank == 0) sweep_usage(stdout);
      goto done;
    } else if (strcmp(a, "--vary") == 0 && has_value) {
      if (nvary >= AFSIM_SWEEP_MAX_AXES) FAIL("--vary: at most %d keys can be varied", AFSIM_SWEEP_MAX_AXES);
      vary[nvary++] = argv[++i];
    } else if (strcmp(a, "--seeds") == 0 && has_value) {
      if (!cli_parse_long(argv[++i], &seeds) || seeds < 1) FAIL("--seeds '%s': must be an integer >= 1", argv[i]);
    } else if (strcmp(a, "--analyze") == 0 && has_value) {
      analyze = argv[++i];
    } else if ((strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) && has_value) {
      output = argv[++i];
    } else if (strcmp(a, "--csv") == 0 && has_value) {
      csv = argv[++i];
    } else if (strcmp(a, "--points-csv") == 0 && has_value) {
      points_csv = argv[++i];
    } else if (strcmp(a, "--png-prefix") == 0 && has_value) {
      png_prefix = argv[++i];
    } else if (strcmp(a, "--plot") == 0 && has_value) {
      free(plot_text);
      plot_text = strdup(argv[++i]);
      if (!plot_text) FAIL("out of memory");
      nplot = split_list(plot_text, plot, AFSIM_SWEEP_MAX_COLS);
      if (nplot == 0) FAIL("--plot: empty list of columns");
    } else if (strcmp(a, "--keep-runs") == 0 && has_value) {
      keep_runs = argv[++i];
    } else if (strcmp(a, "--delta") == 0 && has_value) {
      if (!cli_parse_double(argv[++i], &ao.delta) || ao.delta < 0) FAIL("--delta '%s': must be a number >= 0", argv[i]);
    } else if (strcmp(a, "--max-rows") == 0 && has_value) {
      if (!cli_parse_long(argv[++i], &ao.max_rows) || ao.max_rows < 32) FAIL("--max-rows '%s': must be an integer >= 32", argv[i]);
    } else if (strcmp(a, "--site") == 0 && has_value) {
      if (!cli_parse_double(argv[++i], &ao.site)) FAIL("--site '%s': must be a number", argv[i]);
    } else if (strcmp(a, "--fresh") == 0) {
      fresh = 1;
    } else if (strcmp(a, "--json") == 0) {
      json = 1;
    } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
      quiet = 1;
    } else if (a[0] == '-') {
      FAIL("unknown or incomplete option '%s' (see afsim sweep --help)", a);
    } else if ((rc = cli_take_config_path("sweep", &ca, a)) != 0) {
      goto done;
    }
  }
  for (size_t v = 0; v < nvary; v++)
    if ((rc = cli_check_range_spec("sweep", "--vary", vary[v], "Pe:10:30:21")) != 0) goto done;
  if (png_prefix && !png_prefix[0]) FAIL("--png-prefix: empty prefix");
  { /* pre-flight (afsim/preflight.h): every output path, before any run */
    const char *paths[] = {output, csv, points_csv}, *what[] = {"-o", "--csv", "--points-csv"};
    afsim_error perr;
    for (int k = 0; k < 3; k++)
      if ((k == 0 || paths[k]) && afsim_preflight_path(paths[k], what[k], &perr) != AFSIM_OK) {
        rc = cli_fail_err("sweep", &perr);
        goto done;
      }
    if (cli_check_prefix("sweep", "--png-prefix", png_prefix)) {
      rc = CLI_BAD_INPUT;
      goto done;
    }
  }
  if (nplot && !png_prefix) FAIL("--plot chooses what --png-prefix draws: give --png-prefix too");

  afsim_config base;
  afsim_error err;
  afsim_status st;
  if ((st = cli_load_config(&ca, &base, &err)) != AFSIM_OK) {
    rc = cli_fail_err("sweep", &err);
    goto done;
  }
  afsim_sweep_spec spec = {.base = &base, .vary = vary, .nvary = nvary, .seeds = seeds, .analyze = analyze,
                           .aopts = &ao, .sets = ca.sets, .nsets = (size_t)ca.nsets};
  if ((st = afsim_sweep_plan_create(&plan, &spec, &err)) != AFSIM_OK) {
    rc = cli_fail_err("sweep", &err);
    goto done;
  }

  /* the command line, stored in the results file */
  size_t cmd_len = 16;
  for (int i = 0; i < argc; i++) cmd_len += strlen(argv[i]) + 1;
  char *command = malloc(cmd_len);
  if (command) {
    snprintf(command, cmd_len, "afsim");
    for (int i = 0; i < argc; i++) strcat(strcat(command, " "), argv[i]);
  }

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  progress_state ps = {.enabled = rank == 0 && !quiet && isatty(STDERR_FILENO)};
  afsim_sweep_opts so = {.output = output, .csv = csv, .points_csv = points_csv, .png_prefix = png_prefix,
                         .plot = nplot ? plot : NULL, .nplot = nplot, .keep_runs = keep_runs, .jobs = (int)jobs,
                         .mpi = use_mpi, .fresh = fresh, .command = command, .stop = &stop_flag,
                         .progress = progress, .ctx = &ps};
  afsim_sweep_summary sum;
  st = afsim_sweep_execute(plan, &so, &sum, &err);
  free(command);
  if (ps.drawn) fputc('\n', stderr);
  if (rank == 0 && json && st != AFSIM_ERR_INPUT) {
    json_writer j;
    json_init(&j, stdout);
    json_begin_object(&j);
    json_key(&j, "status");
    json_string(&j, st == AFSIM_OK ? "complete" : st == AFSIM_INTERRUPTED ? "interrupted" : "failed");
    json_key(&j, "runs_total");
    json_long(&j, (long long)sum.runs_total);
    json_key(&j, "points");
    json_long(&j, (long long)sum.points);
    json_key(&j, "seeds");
    json_long(&j, plan->seeds);
    json_key(&j, "runs_in_journal");
    json_long(&j, (long long)sum.runs_in_journal);
    json_key(&j, "runs_executed");
    json_long(&j, (long long)sum.runs_executed);
    json_key(&j, "runs_complete");
    json_long(&j, (long long)sum.runs_complete);
    json_key(&j, "runs_failed");
    json_long(&j, (long long)sum.runs_failed);
    json_key(&j, "jobs");
    json_long(&j, sum.jobs);
    json_key(&j, "ranks");
    json_long(&j, sum.ranks);
    json_key(&j, "wall_s");
    json_double(&j, sum.wall_s);
    json_key(&j, "runs_per_s");
    json_double(&j, sum.wall_s > 0 ? (double)sum.runs_executed / sum.wall_s : NAN);
    json_key(&j, "run_wall_s_mean");
    json_double(&j, sum.runs_executed ? sum.run_wall_s / (double)sum.runs_executed : NAN);
    json_key(&j, "run_cpu_s_mean");
    json_double(&j, sum.runs_executed ? sum.run_cpu_s / (double)sum.runs_executed : NAN);
    json_key(&j, "run_cpu_s_total");
    json_double(&j, sum.run_cpu_s);
    json_key(&j, "output");
    if (sum.written) json_string(&j, output);
    else json_null(&j);
    json_key(&j, "journal");
    json_string(&j, sum.journal);
    json_key(&j, "figures");
    json_long(&j, sum.figures);
    json_end_object(&j);
    json_finish(&j);
    cli_json_done(); /* the summary carries the status */
  }
  if (st == AFSIM_INTERRUPTED) {
    if (rank == 0)
      fprintf(stderr, "afsim sweep: %s; run the same command again to continue\n", err.msg);
    rc = stop_signal == SIGTERM ? 143 : 130;
    goto done;
  }
  if (st != AFSIM_OK) {
    rc = cli_fail_err("sweep", &err);
    goto done;
  }
  if (rank == 0 && !quiet && !json)
    fprintf(stderr, "afsim sweep: %zu runs (%zu from the journal, %zu executed, %zu failed) in %.3g s -> %s\n",
            sum.runs_total, sum.runs_in_journal, sum.runs_executed, sum.runs_failed, sum.wall_s, output);
done:
#undef FAIL
  afsim_sweep_plan_free(plan);
  free(plot_text);
#ifdef AFSIM_HAVE_MPI
  if (use_mpi) MPI_Finalize();
#endif
  return rc;
}
