/* afsim paper: the whole paper regenerated and judged claim by claim (afsim/paper.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/paper.h"
#include "cli.h"
#include "commands.h"

static const char usage[] =
    "usage: afsim paper [-o DIR] [--quick] [--jobs N] [--only LIST] [--force] [--quiet]\n\n"
    "Regenerates every figure of the paper (numbered as its source orders them, 1 = Pe_R ... 17 = merge28)\n"
    "into DIR, judges each checkable statement of the paper from this run's results, and writes\n"
    "DIR/index.html (claims table first, then every figure with the paper's caption, the exact commands,\n"
    "the grid the solver needed and the wall time) and DIR/claims.json. Runs are cached in DIR/cache/ by a\n"
    "hash of their configuration and the afsim version: a second call reuses them.";

static const char footer[] =
    "exit codes: 0 every figure drawn, 1 some figure failed (the report shows which), 2 bad input,\n"
    "130/143 interrupted (finished runs stay cached)";

static size_t paper_rows(afsim_paper_opts *o, int *quiet, cli_opt *rows) {
  const cli_opt table[] = {
      {.name = "-o", .alias = "--output", .meta = "DIR", .kind = CLI_OPT_STRING, .dest = &o->outdir,
       .help = "output directory (default paper/)"},
      {.name = "--quick", .kind = CLI_OPT_FLAG, .dest = &o->quick,
       .help = "reduced final times and 2D grids (a smoke test, marked quick everywhere)"},
      {.name = "--jobs", .meta = "N", .kind = CLI_OPT_INT, .dest = &o->jobs, .min = 1, .max = 1e18,
       .help = "child processes at once (default: the cores)"},
      {.name = "--only", .meta = "LIST", .kind = CLI_OPT_STRING, .dest = &o->only,
       .help = "comma-separated figure numbers or labels (e.g. 1,9 or Pe_R,incoherence)"},
      {.name = "--force", .kind = CLI_OPT_FLAG, .dest = &o->force, .help = "recompute cached runs and figures"},
      CLI_ROW_QUIET(quiet, "no progress bar (there is none when stderr is not a terminal)"),
  };
  return CLI_ROWS_COPY(rows, table);
}

static void progress(void *ctx, const afsim_paper_progress *p) {
  cli_progress *s = ctx;
  if (!s->enabled) return;
  char bar[31], eta[32];
  cli_progress_bar(bar, p->total ? (double)p->done / (double)p->total : 1);
  cli_eta_text(eta, p->eta_s);
  fprintf(stderr, "\r  jobs %zu/%zu done, %zu running, %zu failed, %zu cached [%s] %.0f s  ETA %s   ", p->done,
          p->total, p->running, p->failed, p->cached, bar, p->elapsed_s, eta);
  s->drawn = 1;
}

int cmd_paper(int argc, char **argv) {
  afsim_paper_opts o = {.outdir = "paper", .stop = &cli_stop, .progress = progress};
  int quiet = 0;
  cli_opt rows[8];
  cli_spec spec = {.cmd = "paper", .usage = usage, .footer = footer, .opts = rows, .nopts = paper_rows(&o, &quiet, rows),
                   .unknown = "unknown or incomplete option"};
  int help, rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help) return rc;
  if (!cli_dir_writable(o.outdir)) return cli_fail("paper", AFSIM_ERR_INPUT, "%s: cannot write there", o.outdir);
  cli_progress bs = {.enabled = !quiet && isatty(STDERR_FILENO)};
  o.ctx = &bs;
  cli_catch_signals();
  afsim_paper_summary sum;
  afsim_error err;
  afsim_error_clear(&err);
  afsim_status st = afsim_paper_generate(&o, &sum, &err);
  cli_progress_end(&bs);
  if (st == AFSIM_INTERRUPTED) {
    fprintf(stderr, "afsim paper: %s\n", err.msg);
    return cli_interrupted_code();
  }
  if (st != AFSIM_OK && st != AFSIM_ERR_RUN) return cli_fail_err("paper", &err);
  printf("afsim paper%s: %zu figures (%zu failed), %zu claims: %zu reproduced, %zu differ, %zu not reproducible; "
         "%zu runs (%zu cached, %zu failed) in %.1f s\n%s\n%s\n",
         o.quick ? " --quick" : "", sum.figures, sum.figures_failed, sum.claims, sum.reproduced, sum.differs,
         sum.not_reproducible, sum.runs, sum.runs_cached, sum.runs_failed, sum.wall_s, sum.index_html,
         sum.claims_json);
  if (st == AFSIM_ERR_RUN) {
    fprintf(stderr, "afsim paper: %s\n", err.msg);
    return CLI_RUN_FAILED;
  }
  return CLI_OK;
}
