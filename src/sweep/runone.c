/* One run of a sweep: simulate without a file, collect the kymograph of the analysis
 * window in memory, and turn it into the scalars of one table row. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>

#include "afsim/analysis.h"
#include "afsim/measures.h"
#include "afsim/run.h"
#include "afsim/run_stats.h"
#include "afsim/sweep.h"

/* The kymograph rows kept: samples k0, k0 + stride, ... (k = t / every), at most rows. */
typedef struct collector {
  double every;
  long k0, stride, rows, kept;
  size_t np;         /* points per row */
  size_t row_offset; /* 2D: first point of the section row */
  double *kymo;      /* rows x np */
} collector;

static afsim_status collect_sample(void *ctx, double t, const double *A, const double *Iv, size_t npoints,
                                   afsim_error *err) {
  (void)Iv;
  (void)npoints;
  (void)err;
  collector *c = ctx;
  if (c->kept >= c->rows) return AFSIM_OK;
  double kd = nearbyint(t / c->every);
  /* the driver's extra sample at T (when T is not a multiple of every) is off the grid */
  if (fabs(t - kd * c->every) > 1e-9 * fmax(1, fabs(t))) return AFSIM_OK;
  long k = (long)kd;
  if (k < c->k0 || (k - c->k0) % c->stride != 0) return AFSIM_OK;
  memcpy(c->kymo + (size_t)c->kept * c->np, A + c->row_offset, c->np * sizeof(double));
  c->kept++;
  return AFSIM_OK;
}

/* CPU seconds of the calling thread (the run's cost, whatever the load). */
static double thread_cpu_time(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Sets rec's values from column name on. */
typedef struct row_writer {
  const afsim_sweep_plan *plan;
  afsim_sweep_record *rec;
} row_writer;

static void put(row_writer *w, const char *name, double v) {
  int c = afsim_sweep_column(w->plan, name);
  if (c >= 0) w->rec->values[c] = v;
}

/* The measures' options from the sweep's (one set of defaults: afsim_analysis_defaults). */
static void measure_opts(const afsim_sweep_plan *plan, afsim_analysis_opts *o) {
  const afsim_sweep_analysis_opts *s = &plan->aopts;
  afsim_analysis_defaults(o);
  o->measures = plan->analyses;
  o->scalars_only = 1;
  o->site = s->site;
  o->delta = s->delta;
  o->gopal_bin = s->gopal_bin;
  o->gopal_delta = s->gopal_delta;
  o->classify = s->classify;
  o->peaks = s->classify.peaks;
}

/* The analyses of the plan on the collected window (afsim_analyze_window), their scalar
 * columns into the row. */
static afsim_status analyse(const afsim_sweep_plan *plan, const afsim_config *cfg, const collector *c,
                            double lyapunov, row_writer *w, afsim_error *err) {
  afsim_analysis_opts o;
  measure_opts(plan, &o);
  afsim_analysis a;
  memset(&a, 0, sizeof a);
  a.borrowed = 1;
  a.kymo = c->kymo;
  a.nt = (size_t)c->kept;
  a.np = c->np;
  a.dt = c->every * (double)c->stride;
  a.length = cfg->domain.dim == 2 ? cfg->domain.Lx : cfg->domain.L;
  a.lyapunov = lyapunov;
  afsim_status st = AFSIM_OK;
  double *series = NULL;
  if (plan->analyses & AFSIM_ANALYZE_PSD) {
    afsim_error e;
    double X = isnan(o.site) ? 0.5 * a.length : o.site;
    if ((st = afsim_nearest_site(a.np, a.length, X, &a.site, &e)) != AFSIM_OK)
      return afsim_error_set(err, st, "psd: %s", e.msg);
    if (!(series = malloc(a.nt * sizeof(double) + 1))) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
    afsim_kymograph_column(a.kymo, a.nt, a.np, a.site, series);
    a.series_A = series;
  }
  if ((st = afsim_analyze_window(&o, &a, err)) == AFSIM_OK)
    for (size_t i = 0; i < afsim_measure_count(); i++) {
      const afsim_measure *m = afsim_measure_at(i);
      if (!(plan->analyses & m->flag)) continue;
      for (size_t k = 0; k < m->ncolumns; k++) put(w, m->columns[k].name, m->columns[k].get(&a));
    }
  afsim_analysis_free(&a);
  free(series);
  return st;
}

/* Address space a run needs beyond what it allocates itself with checks: FFTW's planner
 * and thread set-up allocate through FFTW's own malloc, which aborts the process on
 * failure ("fftw: alloc.c:29: assertion failed: p", measured under ulimit -v 80 MB). So
 * before each run that much is allocated and given back at once: under an address-space
 * limit too tight for it, the run fails with out-of-memory (exit 1) instead of an abort.
 * The figure (16 MB and 64 doubles a grid point) is well above what FFTW's set-up and
 * planning of every batch size took in the runs measured (docs/reliability.md). It is a
 * check, not a reservation: a concurrent job may still take the space in between. */
#define HEADROOM_FIXED (16.0 * 1024 * 1024)
#define HEADROOM_PER_POINT (64.0 * sizeof(double))

static afsim_status check_headroom(const afsim_config *cfg, size_t run, afsim_error *err) {
  double bytes = HEADROOM_FIXED + HEADROOM_PER_POINT * afsim_config_npoints(cfg);
  void *p = bytes < 0.5 * (double)SIZE_MAX ? malloc((size_t)bytes) : NULL;
  if (p) {
    free(p);
    return AFSIM_OK;
  }
  struct rlimit rl;
  char limit[64] = "";
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    snprintf(limit, sizeof limit, " (address-space limit %.0f MB)", (double)rl.rlim_cur / 1048576.0);
  return afsim_error_set(err, AFSIM_ERR_NOMEM,
                         "run %zu: out of memory: cannot get %.0f MB for its transforms and arrays%s", run,
                         bytes / 1048576.0, limit);
}

/* Clear rec for run and fill its run-number and axis-value columns. */
static void record_start(const afsim_sweep_plan *plan, size_t run, afsim_sweep_record *rec) {
  memset(rec, 0, sizeof *rec);
  rec->run = run;
  for (size_t i = 0; i < AFSIM_SWEEP_MAX_COLS; i++) rec->values[i] = NAN;
  size_t idx[AFSIM_SWEEP_MAX_AXES];
  long s;
  afsim_sweep_run_coords(plan, run, idx, &s);
  rec->values[0] = (double)run;
  for (size_t a = 0; a < plan->naxes; a++) rec->values[1 + a] = plan->axes[a].values[idx[a]];
}

/* Size col for the analysis window [t0, T] of cfg (at most o->max_rows rows) and allocate its kymograph. */
static afsim_status collector_setup(const afsim_config *cfg, const afsim_sweep_analysis_opts *o, double t0,
                                    size_t run, collector *col, afsim_error *err) {
  double T = cfg->time.T, every = cfg->output.every;
  long k0 = (long)ceil(t0 / every - 1e-9), k1 = (long)floor(T / every + 1e-9);
  long n = k1 >= k0 ? k1 - k0 + 1 : 0;
  col->k0 = k0;
  col->stride = (n + o->max_rows - 1) / o->max_rows;
  if (col->stride < 1) col->stride = 1;
  col->rows = n > 0 ? (n - 1) / col->stride + 1 : 0;
  if (cfg->domain.dim == 2) {
    /* the horizontal section at output.section_y, as the 2D kymographs */
    size_t row;
    afsim_error e;
    /* the samples are on the output grid (output.Nx, Ny) */
    if (afsim_nearest_site((size_t)afsim_config_output_n(cfg, 1), cfg->domain.Ly, cfg->output.section_y, &row, &e) !=
        AFSIM_OK)
      row = 0;
    col->np = (size_t)afsim_config_output_n(cfg, 0);
    col->row_offset = row * col->np;
  } else {
    col->np = (size_t)afsim_config_output_n(cfg, 0);
  }
  col->kymo = malloc((size_t)col->rows * col->np * sizeof(double) + 1);
  if (!col->kymo) return afsim_error_set(err, AFSIM_ERR_NOMEM, "run %zu: out of memory for the kymograph", run);
  return AFSIM_OK;
}

/* The status, message and run statistics of a finished simulation into rec. */
static void record_outcome(const afsim_sweep_plan *plan, int dim, afsim_status st, const afsim_run_result *res,
                           const afsim_error *e, afsim_sweep_record *rec) {
  rec->status = st;
  snprintf(rec->message, sizeof rec->message, "%s", st == AFSIM_OK ? "complete" : res->status);
  if (st != AFSIM_OK && strncmp(rec->message, "failed", 6) != 0)
    snprintf(rec->message, sizeof rec->message, "failed: %s", e->msg);
  row_writer w = {plan, rec};
  /* the columns are named for plan->stat_dim; the values are those of this run's dimension */
  for (size_t i = 0; i < afsim_run_stat_count(); i++) { /* the run's own wall_s is not the row's (below) */
    const afsim_run_stat *s = afsim_run_stat_at(i);
    if (!s->wall) put(&w, afsim_run_stat_name(s, plan->stat_dim), afsim_run_stat_value(s, res, dim));
  }
}

/* The Lyapunov exponent and the window analyses of a completed run into rec; only running out of memory is an error. */
static afsim_status record_analyses(const afsim_sweep_plan *plan, const afsim_config *cfg, const collector *col,
                                    int need_kymo, const afsim_run_result *res, size_t run, afsim_sweep_record *rec,
                                    afsim_error *err) {
  row_writer w = {plan, rec};
  if (plan->analyses & AFSIM_SWEEP_LYAPUNOV) put(&w, "lyapunov", res->lyapunov);
  if (!need_kymo) return AFSIM_OK;
  afsim_error e;
  afsim_status ast = analyse(plan, cfg, col, res->lyapunov, &w, &e);
  if (ast == AFSIM_ERR_NOMEM) return afsim_error_set(err, ast, "run %zu: %s", run, e.msg);
  if (ast != AFSIM_OK) {
    /* the simulation ran; an analysis refused its kymograph: the run counts as failed */
    rec->status = AFSIM_ERR_RUN;
    snprintf(rec->message, sizeof rec->message, "failed: analysis %s", e.msg);
  }
  return AFSIM_OK;
}

afsim_status afsim_sweep_run_one(const afsim_sweep_plan *plan, size_t run, const char *keep_dir,
                                 volatile sig_atomic_t *stop, afsim_sweep_record *rec, afsim_error *err) {
  /* the run is single-threaded in the calling thread, so that thread's CPU time is its cost
   * (with fftw.threads > 1 in 2D the other threads are not counted) */
  double t_start = afsim_wall_time(), cpu_start = thread_cpu_time();
  record_start(plan, run, rec);

  afsim_config cfg;
  afsim_error e;
  if (afsim_sweep_run_config(plan, run, &cfg, &e) != AFSIM_OK) {
    /* afsim_sweep_plan_create finalized every point, so this is a plan made by hand */
    rec->status = AFSIM_ERR_INPUT;
    snprintf(rec->message, sizeof rec->message, "failed: %s", e.msg);
    rec->values[plan->col_status] = rec->status;
    return AFSIM_OK;
  }
  rec->values[plan->col_seed] = (double)cfg.init.seed;

  const afsim_sweep_analysis_opts *o = &plan->aopts;
  int need_kymo = afsim_measures_need_kymograph(plan->analyses);
  double t0 = isnan(o->transient) ? 0.5 * cfg.time.T : o->transient;
  collector col = {.every = cfg.output.every, .stride = 1};
  afsim_status st;
  if (need_kymo && (st = collector_setup(&cfg, o, t0, run, &col, err)) != AFSIM_OK) return st;

  char path[AFSIM_PATH_LEN + 32];
  afsim_run_opts ro = {.no_file = keep_dir == NULL, .png = "", .stop = stop};
  if (keep_dir) {
    snprintf(path, sizeof path, "%s/run_%06zu.h5", keep_dir, run);
    ro.output = path;
  }
  if (plan->analyses & AFSIM_SWEEP_LYAPUNOV) {
    ro.lyapunov = 1;
    ro.lyapunov_transient = t0;
  }
  if (need_kymo) {
    ro.on_sample = collect_sample;
    ro.sample_ctx = &col;
  }
  afsim_run_result res;
  if ((st = check_headroom(&cfg, run, err)) != AFSIM_OK) {
    free(col.kymo);
    return st;
  }
  st = afsim_simulate(&cfg, &ro, &res, &e);
  if (st == AFSIM_INTERRUPTED || st == AFSIM_ERR_IO || st == AFSIM_ERR_NOMEM) {
    free(col.kymo);
    return st == AFSIM_INTERRUPTED ? st : afsim_error_set(err, st, "run %zu: %s", run, e.msg);
  }
  record_outcome(plan, cfg.domain.dim == 2 ? 2 : 1, st, &res, &e, rec);
  if (st == AFSIM_OK && (st = record_analyses(plan, &cfg, &col, need_kymo, &res, run, rec, err)) != AFSIM_OK) {
    free(col.kymo);
    return st;
  }
  free(col.kymo);
  rec->values[plan->col_status] = rec->status;
  rec->values[plan->col_wall] = afsim_wall_time() - t_start;
  rec->values[plan->col_cpu] = thread_cpu_time() - cpu_start;
  return AFSIM_OK;
}
