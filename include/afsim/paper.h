/* afsim/paper.h - the whole paper regenerated and judged, claim by claim (`afsim paper`).
 *
 * The paper's figures and checkable statements are two tables (src/paper/):
 *   figures  one entry per figure environment of the paper's source, in its order
 *            (1 = label Pe_R, ..., 17 = merge28): label, the paper's caption, the runs it
 *            needs, and the function that draws its panels and measures what its claims use;
 *   claims   one entry per statement: id, figure, the paper's words, the paper's value, the
 *            criterion in words and the function that computes afsim's value and the verdict
 *            from this invocation's measurements (no verdict is typed in).
 * Runs (simulations, Galerkin models, sweep points, bifurcation points) are named once and
 * shared by the figures that need them; each is cached under DIR/cache/ by a hash of its
 * kind, its resolved configuration and the afsim version, so a second call reuses them.
 * Work is done in child processes (fork), at most `jobs` at once: runs first (longest
 * expected first), each figure as soon as its runs are there. A failing run or figure
 * fails only the figures that need it; their claims are "not reproducible" with the
 * message. The report is DIR/index.html (self-contained: images are files in DIR) and
 * DIR/claims.json. docs/paper.md lists every criterion. */
#ifndef AFSIM_PAPER_H
#define AFSIM_PAPER_H

#include <signal.h>
#include <stddef.h>

#include "afsim/config.h"
#include "afsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum afsim_paper_verdict {
  AFSIM_PAPER_REPRODUCED = 0,
  AFSIM_PAPER_DIFFERS = 1,
  AFSIM_PAPER_NOT_REPRODUCIBLE = 2
} afsim_paper_verdict;

/* "reproduced", "differs", "not reproducible". */
const char *afsim_paper_verdict_name(afsim_paper_verdict v);

/* What the scheduler reports, from the calling thread, about 5 times a second and after
 * every finished job. */
typedef struct afsim_paper_progress {
  size_t total;      /* jobs (runs and figures) of this invocation */
  size_t done;       /* finished (cached ones included) */
  size_t running;
  size_t failed;
  size_t cached;     /* found in the cache */
  double elapsed_s;
  double eta_s;      /* estimate for the rest (NAN before the first job finished) */
  const char *last;  /* name of the job that finished last ("" if none) */
} afsim_paper_progress;

typedef struct afsim_paper_opts {
  const char *outdir;   /* DIR (created if missing) */
  int quick;            /* 1: reduced T and resolution, marked quick everywhere */
  int jobs;             /* concurrent child processes (<= 0: the cores) */
  const char *only;     /* comma-separated figure numbers or labels (NULL: all) */
  int force;            /* 1: recompute cached runs and figures */
  volatile sig_atomic_t *stop; /* set to stop: running children are terminated */
  void (*progress)(void *ctx, const afsim_paper_progress *p);
  void *ctx;
} afsim_paper_opts;

typedef struct afsim_paper_summary {
  size_t figures, figures_failed;
  size_t claims, reproduced, differs, not_reproducible;
  size_t runs, runs_cached, runs_failed;
  double wall_s;
  /* CPU seconds (user + sys of the child processes): of the jobs computed by this call; of
   * every job of the report (cached ones as recorded when computed); of the longest job */
  double cpu_s, cpu_all_s, cpu_longest_s;
  /* the report's wall time on quiet_slots idle cores: the scheduler's order replayed with
   * every job's CPU seconds as its duration (NAN if unknown) */
  double quiet_estimate_s;
  int quiet_slots;
  char index_html[AFSIM_PATH_LEN + 32];
  char claims_json[AFSIM_PATH_LEN + 32];
} afsim_paper_summary;

/* Regenerate the selected figures and every claim of them. Returns AFSIM_OK when every
 * figure was drawn (whatever the verdicts), AFSIM_ERR_RUN when some figure failed (the
 * report is written all the same and says which, with its message), AFSIM_ERR_INPUT for a
 * bad --only list (nothing written), AFSIM_ERR_IO when DIR or the report cannot be
 * written, AFSIM_INTERRUPTED when stopped. */
afsim_status afsim_paper_generate(const afsim_paper_opts *o, afsim_paper_summary *sum, afsim_error *err);

/* The tables (read-only), for listings and tests. */
typedef struct afsim_paper_figure_info {
  int number;           /* 1..17, the order of the figure environments of the paper's source */
  const char *label;    /* its \label */
  const char *title;    /* short title in the paper's words */
  const char *caption;  /* the paper's caption */
} afsim_paper_figure_info;

typedef struct afsim_paper_claim_info {
  const char *id;
  int figure;
  const char *statement; /* the paper's words */
  const char *paper;     /* the paper's value */
  const char *criterion; /* how the verdict is decided */
} afsim_paper_claim_info;

size_t afsim_paper_figure_count(void);
const afsim_paper_figure_info *afsim_paper_figure(size_t i);
size_t afsim_paper_claim_count(void);
const afsim_paper_claim_info *afsim_paper_claim(size_t i);

#ifdef __cplusplus
}
#endif
#endif
