/* Internal to src/paper/: the run, figure and claim tables, the cache and the values the
 * figures measure for the claims. */
#ifndef AFSIM_PAPER_INTERNAL_H
#define AFSIM_PAPER_INTERNAL_H

#include <stddef.h>
#include <sys/types.h>

#include "afsim/config.h"
#include "afsim/paper.h"
#include "afsim/status.h"

/* ---- runs: named once, shared by every figure that needs them ---- */

typedef enum paper_run_kind {
  PAPER_SIM = 0,      /* afsim_simulate: cache/HASH.h5 */
  PAPER_GALERKIN = 1, /* afsim_galerkin_simulate: cache/HASH.h5 and cache/HASH_*.png */
  PAPER_SWEEP = 2,    /* one job per run of an afsim sweep plan (afsim_sweep_run_one): cache/HASH.meta */
  PAPER_BIF = 3       /* one job per value of a bifurcation diagram (afsim_bifurcation_run) */
} paper_run_kind;

typedef struct paper_run_def {
  const char *id;     /* short name, unique */
  paper_run_kind kind;
  const char *sets;   /* KEY=VALUE assignments, space-separated, on top of the defaults */
  const char *quick;  /* more assignments for --quick (may be NULL) */
  /* galerkin: "modes variant mean"; sweep: --vary specs separated by ';'; bif: "KEY:start:stop:count" */
  const char *spec;
  const char *quick_spec; /* sweep / bif: the --quick replacement of spec (NULL: spec) */
  const char *example;    /* the examples/ file with the same parameters ("" none) */
  double cost;            /* expected seconds of one job on a quiet core (full; quick: cost / 20) */
} paper_run_def;

extern const paper_run_def paper_runs[];
extern const size_t paper_nruns;
const paper_run_def *paper_run_lookup(const char *id);

/* Build the configuration of a run (kind SIM, GALERKIN, BIF: the base; SWEEP: the base
 * before its axes). quick adds the quick assignments. Finalized except for SWEEP. */
afsim_status paper_run_config(const paper_run_def *r, int quick, afsim_config *cfg, afsim_error *err);

/* ---- measured values (figures -> claims) ---- */

#define PAPER_NAME_LEN 200
#define PAPER_TEXT_LEN 256

typedef struct paper_value {
  char name[PAPER_NAME_LEN];
  double x;
  char text[PAPER_TEXT_LEN];
} paper_value;

typedef struct paper_values {
  paper_value *v;
  size_t n, cap;
} paper_values;

void paper_values_put(paper_values *vs, const char *name, double x, const char *text);
const paper_value *paper_values_get(const paper_values *vs, const char *name);
double paper_val(const paper_values *vs, const char *name); /* NAN if absent */
void paper_values_free(paper_values *vs);

/* ---- figures ---- */

#define PAPER_MAX_PANELS 40
#define PAPER_MAX_FIG_RUNS 12

typedef struct paper_panel {
  char file[160];     /* relative to DIR */
  char alt[PAPER_TEXT_LEN];
} paper_panel;

/* What a figure job produces (written to its .meta file by the child, read by the parent). */
typedef struct paper_fig_out {
  const char *outdir;
  int quick;
  int number;
  paper_panel panels[PAPER_MAX_PANELS];
  size_t npanels;
  paper_values values;
  char notes[2048];   /* free text shown under the figure (what afsim found) */
} paper_fig_out;

typedef afsim_status (*paper_draw_fn)(paper_fig_out *out, afsim_error *err);

typedef struct paper_figure_def {
  afsim_paper_figure_info info;
  const char *runs[PAPER_MAX_FIG_RUNS]; /* ids, NULL-terminated */
  paper_draw_fn draw;
} paper_figure_def;

extern const paper_figure_def paper_figures[];
extern const size_t paper_nfigures;

/* For draw functions (in the figure's child process): the cache file of a run (SIM and
 * GALERKIN: its .h5) and the meta values of a run's jobs. */
const char *paper_run_file(const char *id);
/* The meta values of job `index` of run id (SIM/GALERKIN: index 0). NULL if missing. */
const paper_values *paper_run_meta(const char *id, size_t index);
/* Number of jobs of a run (sweep runs, bifurcation values; 1 otherwise). */
size_t paper_run_jobs(const char *id);
/* DIR/NAME for a new panel file; records the panel with its alt text. */
const char *paper_panel_path(paper_fig_out *out, const char *name, const char *alt);
void paper_note(paper_fig_out *out, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Executing one job of a run in the child (writes the cache files). */
afsim_status paper_run_execute(const paper_run_def *r, size_t index, int quick, const char *cache_base,
                               afsim_error *err);
/* The sweep plan of a SWEEP run (its spec's ';'-separated axes over its base). */
struct afsim_sweep_plan;
afsim_status paper_run_sweep_plan(const paper_run_def *r, int quick, struct afsim_sweep_plan **plan,
                                  afsim_error *err);
/* Jobs of a run (before execution; needs the plan for sweeps). */
afsim_status paper_run_count(const paper_run_def *r, int quick, size_t *count, afsim_error *err);
/* The text hashed for the cache key of job `index` of a run (kind, spec, index, resolved
 * configuration, afsim version); caller frees. NULL on error (err says why). */
char *paper_run_key_text(const paper_run_def *r, size_t index, int quick, afsim_error *err);
/* The exact command that regenerates a run, into buf. */
void paper_run_command(const paper_run_def *r, int quick, char *buf, size_t len);

/* meta files: "name value" / "name value text..." lines */
afsim_status paper_meta_write(const char *path, const paper_values *vs, afsim_error *err);
afsim_status paper_meta_read(const char *path, paper_values *vs, afsim_error *err);

/* ---- the report (report.c) ---- */

typedef struct paper_report_data {
  const char *outdir;
  int quick;
  size_t nfig;                    /* paper_nfigures */
  const int *selected;            /* [nfig] */
  const paper_fig_out *outs;      /* [nfig] */
  const char *const *fig_status;  /* [nfig]: NULL drawn, else the failure */
  const double *fig_wall;         /* [nfig] drawing wall s */
  const double *fig_run_wall, *fig_run_cpu; /* [nfig] the figure's runs (a shared run in each) */
  const paper_values *values;     /* every figure's values, prefixed fN. */
} paper_report_data;

/* Judge the claims of the selected figures and write DIR/claims.json and DIR/index.html. */
afsim_status paper_report_write(const paper_report_data *d, afsim_paper_summary *sum, afsim_error *err);

/* ---- claims ---- */

typedef struct paper_claim_result {
  char afsim[PAPER_TEXT_LEN];
  afsim_paper_verdict verdict;
  char reason[PAPER_TEXT_LEN];
} paper_claim_result;

typedef void (*paper_judge_fn)(const paper_values *v, paper_claim_result *r);

typedef struct paper_claim_def {
  afsim_paper_claim_info info;
  paper_judge_fn judge;
} paper_claim_def;

extern const paper_claim_def paper_claims[];
extern const size_t paper_nclaims;

/* 64-bit FNV-1a, as 16 hex digits. */
void paper_hash(const char *text, char out[17]);

#endif
