/* afsim/sweep.h - parameter sweeps: many runs as one command, on threads and MPI ranks,
 * resumable, with a results table, aggregates over seeds and the paper's sweep figures
 * (Sec. 4: Fig. 9, strength of incoherence against Pe; Fig. 2a, simulation symbols on the
 * linear-stability phase diagram).
 *
 * A sweep is the product of value lists over configuration keys ("axes", given as
 * KEY:start:stop:count or KEY=v1,v2,...) times K seeds (init.seed = 1..K) on top of a base
 * configuration. Runs are numbered with the first axis slowest and the seed fastest:
 *   point = (i_0 n_1 + i_1) n_2 + ... + i_{d-1},   run = point K + (seed index),
 * so the K runs of a point are consecutive rows of the table.
 *
 * Each run is simulated without a file (afsim_simulate with no_file; --keep-runs keeps
 * it), the kymograph of A over the analysis window [transient, T] is collected in memory
 * (at most max_rows rows, subsampled by a fixed stride; in 2D the section at
 * output.section_y), and the requested analyses of afsim/analysis.h turn it into scalars:
 * one row of the table holds the run's coordinates, its status code, the wall time and the
 * CPU time of the run (its worker thread's), the run statistics and every scalar of the
 * analyses.
 *
 * afsim_sweep_execute() runs what the journal does not hold yet on `jobs` threads per
 * process (each run single-threaded) and, when MPI is initialised, over the ranks of
 * MPI_COMM_WORLD with dynamic scheduling: rank 0 hands out run indices one at a time as
 * workers ask, receives the results and alone writes files. Every finished run (complete
 * or failed) is appended to the journal PATH.journal as one line by one write(2) followed
 * by fsync, so after a crash, SIGINT or kill -9 the same sweep runs only what is missing;
 * a torn last line is dropped. When every run is recorded, the results file PATH (HDF5),
 * the CSV files and the figures are written from the journal's values, sorted by run, so
 * they do not depend on the number of threads or ranks or on interruptions (but for the
 * columns wall_s and cpu_s). */
#ifndef AFSIM_SWEEP_H
#define AFSIM_SWEEP_H

#include <signal.h>
#include <stddef.h>

#include "afsim/analysis.h"
#include "afsim/measures.h"
#include "afsim/config.h"
#include "afsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AFSIM_SWEEP_MAX_AXES 8
#define AFSIM_SWEEP_MAX_COLS 64
#define AFSIM_SWEEP_NAME_LEN 96
#define AFSIM_SWEEP_MSG_LEN 1400

/* ---- axes: the varied keys ---------------------------------------------------------- */

typedef struct afsim_sweep_axis {
  int key;                          /* index in the configuration table (afsim_config_key) */
  char name[AFSIM_SWEEP_NAME_LEN];  /* dotted name, "model.Pe" */
  int numeric;                      /* 1: number key; 0: string key (values are then 0, 1, ...) */
  size_t count;                     /* number of values, >= 1 */
  double *values;                   /* count numbers (as the configuration will hold them) */
  char **texts;                     /* count texts, as given to afsim_config_set_value */
} afsim_sweep_axis;

/* Parse one --vary specification:
 *   KEY:start:stop:count   count equally spaced values from start to stop, both included
 *                          (number keys; integer keys need integer values; count 1 needs
 *                          start = stop);
 *   KEY=v1,v2,...          the listed values (any key type).
 * KEY is dotted or a unique bare name. Values are checked against the key's type (ranges
 * are checked per run configuration by afsim_sweep_plan_create). Numbers are kept as the
 * shortest text that reads back to the same double. AFSIM_ERR_INPUT naming the problem:
 * unknown or ambiguous key, empty list or value, count < 1, start != stop with count 1,
 * a value listed twice, a value of the wrong type. Free with afsim_sweep_axis_free. */
afsim_status afsim_sweep_axis_parse(const char *spec, afsim_sweep_axis *axis, afsim_error *err);
void afsim_sweep_axis_free(afsim_sweep_axis *axis);

/* ---- analyses ------------------------------------------------------------------------ */

/* The measures of afsim/measures.h (the same bits as afsim analyze's): */
enum {
  AFSIM_SWEEP_INCOHERENCE = AFSIM_ANALYZE_INCOHERENCE, /* S (paper, Sec. 4), <A_c>, coherent fraction; Gopal et al.'s S and DM */
  AFSIM_SWEEP_CLASSIFY = AFSIM_ANALYZE_CLASSIFY,       /* afsim_classify: class and its measures */
  AFSIM_SWEEP_PSD = AFSIM_ANALYZE_PSD,                 /* peak of the temporal PSD at a site, peak of the spatial spectrum */
  AFSIM_SWEEP_LYAPUNOV = AFSIM_ANALYZE_LYAPUNOV,       /* largest Lyapunov exponent (twin trajectory, after the transient) */
  AFSIM_SWEEP_SVD = AFSIM_ANALYZE_SVD,                 /* energy of the first POD mode, modes for 97 % and 99 % */
  AFSIM_SWEEP_PEAKS = AFSIM_ANALYZE_PEAKS              /* peak tracking: mean count, merging, emerging, ... events */
};

/* The measures in the order of a sweep's columns (i < afsim_measure_count()): incoherence,
 * classify, psd, lyapunov, svd (the order sweep files have always had), then the others in
 * table order. A plan's fingerprint counts measure i as the bit 1 << i of this order, the
 * numbering of every journal written so far. */
const afsim_measure *afsim_sweep_measure(size_t i);

/* Parse "incoherence,classify,psd,lyapunov,svd,peaks" (any subset, any order; "" or "none":
 * no analysis) into a mask (afsim_measure_parse_list). AFSIM_ERR_INPUT naming an unknown
 * name and the known ones. */
afsim_status afsim_sweep_parse_analyses(const char *list, unsigned *mask, afsim_error *err);

typedef struct afsim_sweep_analysis_opts {
  double transient;      /* the analysis window is [transient, T] (NAN: T / 2) */
  long max_rows;         /* most kymograph rows kept per run (default 2048): memory per worker
                            is max_rows x N doubles */
  double delta;          /* band half-width of the paper's S, also used by the classification (default 0.05) */
  size_t gopal_bin;      /* sites per bin of Gopal's S (0: 16 or the row length when shorter, as `afsim
                            analyze`; a larger bin than the row is refused by afsim_sweep_plan_create) */
  double gopal_delta;    /* threshold of Gopal's S (afsim_incoherence_gopal; default -0.05: 5 % of the range) */
  double site;           /* psd: x of the site whose time series is analysed (NAN: L / 2) */
  afsim_classify_opts classify; /* thresholds of the classification (its delta is replaced by delta above);
                                   only delta and subwindows enter the fingerprint; its peaks also serve the
                                   peaks measure */
} afsim_sweep_analysis_opts;

/* The defaults of afsim_analysis_defaults (one set for analyze and sweeps), transient NAN
 * and max_rows 2048. */
void afsim_sweep_analysis_defaults(afsim_sweep_analysis_opts *o);

/* ---- the plan: every run of a sweep -------------------------------------------------- */

typedef struct afsim_sweep_spec {
  const afsim_config *base;        /* loaded (file, --set), not finalized */
  const char *const *vary;         /* nvary --vary specifications (at most AFSIM_SWEEP_MAX_AXES) */
  size_t nvary;
  long seeds;                      /* K >= 1: init.seed = 1..K; 0: not given (one run per point) */
  const char *analyze;             /* list for afsim_sweep_parse_analyses (NULL: none) */
  const afsim_sweep_analysis_opts *aopts; /* NULL: defaults */
  const char *const *sets;         /* the --set assignments ("KEY=VALUE"): a varied key may not be one */
  size_t nsets;
} afsim_sweep_spec;

typedef struct afsim_sweep_plan {
  afsim_config base;               /* not finalized: every run is base + its values, then finalized */
  size_t naxes;
  afsim_sweep_axis axes[AFSIM_SWEEP_MAX_AXES];
  long seeds;                      /* K runs per point */
  int seeds_given;                 /* 1: init.seed = 1..K; 0: the base's init.seed */
  size_t npoints, nruns;
  unsigned analyses;               /* AFSIM_SWEEP_* mask */
  afsim_sweep_analysis_opts aopts;
  size_t ncols;                    /* columns of the runs table */
  char columns[AFSIM_SWEEP_MAX_COLS][AFSIM_SWEEP_NAME_LEN];
  int col_seed, col_status, col_wall, col_cpu, col_class; /* positions (col_class -1 without classify) */
  int col_first_stat;              /* first column aggregated over seeds (wall_s) */
  int stat_dim;                    /* the run statistics' columns have this dimension's names
                                    * (afsim_run_stat_name; 1 when domain.dim is varied) */
  unsigned long long fingerprint;  /* hash of everything that decides the table's values */
} afsim_sweep_plan;

/* Build the plan and check it before any run starts: the axes (afsim_sweep_axis_parse),
 * no key varied twice, no varied key also given with --set, init.seed not varied together
 * with seeds, no output.* key that runs do not use (file, png, movie, snapshots), no key
 * of the other dimension (domain.N in 2D, domain.Nx or model.eps in 1D), seeds > 1 only
 * with an init.type that uses the seed (random, gauss2); then every point's configuration
 * is finalized (AFSIM_ERR_INPUT naming the point and the key) and, with analyses that
 * need a kymograph, its window must hold at least 32 samples. Free with
 * afsim_sweep_plan_free. */
afsim_status afsim_sweep_plan_create(afsim_sweep_plan **plan, const afsim_sweep_spec *spec, afsim_error *err);
void afsim_sweep_plan_free(afsim_sweep_plan *plan);

/* Coordinates of run r: idx[a] the value index on axis a (naxes entries), *seed_index in 0..K-1. */
void afsim_sweep_run_coords(const afsim_sweep_plan *plan, size_t run, size_t *idx, long *seed_index);

/* The finalized configuration of run r (base, its axis values, init.seed). */
afsim_status afsim_sweep_run_config(const afsim_sweep_plan *plan, size_t run, afsim_config *cfg, afsim_error *err);

/* Column index by name (-1 if absent). */
int afsim_sweep_column(const afsim_sweep_plan *plan, const char *name);

/* ---- one run ------------------------------------------------------------------------- */

typedef struct afsim_sweep_record {
  size_t run;
  afsim_status status;                  /* AFSIM_OK, AFSIM_ERR_RUN (blow-up, failed analysis), AFSIM_ERR_INPUT */
  double values[AFSIM_SWEEP_MAX_COLS];  /* plan->ncols values (NAN where not measured) */
  char message[AFSIM_SWEEP_MSG_LEN];    /* "complete" or "failed: ..." */
} afsim_sweep_record;

/* Simulate run r and analyse it in memory. keep_dir (NULL: none) keeps the run file as
 * keep_dir/run_NNNNNN.h5. Returns AFSIM_OK with rec filled, also when the run itself
 * failed (rec->status and rec->message say how: a blow-up is AFSIM_ERR_RUN); returns
 * AFSIM_INTERRUPTED when *stop was set (rec is then not a result), and AFSIM_ERR_IO or
 * AFSIM_ERR_NOMEM for trouble that is not the run's (not to be recorded). Thread-safe. */
afsim_status afsim_sweep_run_one(const afsim_sweep_plan *plan, size_t run, const char *keep_dir,
                                 volatile sig_atomic_t *stop, afsim_sweep_record *rec, afsim_error *err);

/* ---- the journal --------------------------------------------------------------------- */

typedef struct afsim_sweep_journal afsim_sweep_journal;

/* Open (create) the journal at path for plan. An existing journal must carry the plan's
 * fingerprint and shape (AFSIM_ERR_INPUT otherwise, saying how to start over); each of
 * its records is passed to on_record (may be NULL), a torn last line is cut off. fresh = 1
 * discards an existing journal. The journal is locked (flock) while open: AFSIM_ERR_INPUT
 * when another sweep holds it, or when the file cannot be created. */
afsim_status afsim_sweep_journal_open(afsim_sweep_journal **j, const char *path, const afsim_sweep_plan *plan,
                                      int fresh, void (*on_record)(void *ctx, const afsim_sweep_record *rec),
                                      void *ctx, afsim_error *err);

/* Append one record: one line, one write(2), then fsync. AFSIM_ERR_IO on failure. */
afsim_status afsim_sweep_journal_append(afsim_sweep_journal *j, const afsim_sweep_record *rec, afsim_error *err);

void afsim_sweep_journal_close(afsim_sweep_journal *j);

/* ---- aggregates over seeds ----------------------------------------------------------- */

typedef struct afsim_sweep_points {
  size_t npoints;
  size_t nstats;                 /* aggregated scalar columns */
  int stat_col[AFSIM_SWEEP_MAX_COLS]; /* their columns in the runs table */
  double *mean, *std;            /* [npoints][nstats]: over the point's complete runs with a finite value;
                                    std is the sample standard deviation (n - 1), 0 for one value, NAN for none */
  long *count;                   /* [npoints][nstats]: values that entered */
  long *runs, *failed;           /* [npoints]: runs, and runs not complete */
  double *class_frac;            /* [npoints][AFSIM_NCLASSES]: fraction of the point's runs in each class
                                    (failed runs in none), NULL without classify */
  int *class_mode;               /* [npoints]: the most frequent class (lowest on ties), -1 if none */
} afsim_sweep_points;

/* Aggregate the runs table (plan->nruns rows of plan->ncols values, rows in run order) per
 * point: every column from plan->col_first_stat on except the class, and the class
 * fractions. Free with afsim_sweep_points_free. */
afsim_status afsim_sweep_aggregate(const afsim_sweep_plan *plan, const double *table, afsim_sweep_points *out,
                                   afsim_error *err);
void afsim_sweep_points_free(afsim_sweep_points *p);

/* ---- results files and figures ------------------------------------------------------- */

/* The results file (afsim_h5out, temp name + rename): /runs/table [nruns][ncols],
 * /runs/columns, /runs/message; /points/table [npoints][...] (axis values, runs, failed,
 * mean and std of each aggregated scalar, class fractions and mode), /points/columns;
 * /axes/KEY (numbers, or strings for string keys); /classes (with classify); root
 * attributes: afsim_version, config (the base configuration), fingerprint, seeds,
 * analyses, transient, runs, failed, command (may be NULL). */
afsim_status afsim_sweep_write_h5(const afsim_sweep_plan *plan, const double *table, const char *const *messages,
                                  const afsim_sweep_points *pts, const char *path, const char *command,
                                  afsim_error *err);

/* CSV of the runs (header line of column names, then one line per run; string axes by
 * their text; the last column is the status message, quoted). Numbers are the shortest
 * text that reads back to the same double. */
afsim_status afsim_sweep_write_csv(const afsim_sweep_plan *plan, const double *table, const char *const *messages,
                                   const char *path, afsim_error *err);

/* CSV of the aggregates, one line per point (the columns of /points/table). */
afsim_status afsim_sweep_write_points_csv(const afsim_sweep_plan *plan, const afsim_sweep_points *pts,
                                          const char *path, afsim_error *err);

/* Figures from the aggregates, drawn by what was varied; the horizontal axis is the last
 * axis with more than one numeric value:
 *   PREFIX_NAME.png for each scalar column NAME in plot (NULL: the headline scalar of each
 *     analysis - S, lyapunov, psd_f_peak, svd_Y1 - or A_max without analyses): mean
 *     against that axis, one curve per combination of the other axes' values (at most
 *     8), error bars of one standard deviation over seeds (the paper's Fig. 9);
 *   PREFIX_classes.png with classify and a second numeric axis (the vertical one): the
 *     linear-stability phase diagram of the two keys as background (afsim/lsa.h; none
 *     when a key does not enter the stability analysis) and one symbol per point for its
 *     most frequent class: circle homogeneous, square stationary, triangle pulsatory,
 *     diamond chimera, star merging-emerging, cross chaotic (the paper's Fig. 2a).
 * A prefix ending in '/', '_' or '-' is followed by NAME directly. written (may be NULL)
 * receives the number of files written. AFSIM_ERR_INPUT for an unknown column in plot or
 * when no axis has two numeric values. */
afsim_status afsim_sweep_plot(const afsim_sweep_plan *plan, const afsim_sweep_points *pts, const char *prefix,
                              const char *const *plot, size_t nplot, int *written, afsim_error *err);

/* The checks of afsim_sweep_plot that need no results (made before any run starts). */
afsim_status afsim_sweep_plot_check(const afsim_sweep_plan *plan, const char *const *plot, size_t nplot,
                                    afsim_error *err);

/* ---- execution ----------------------------------------------------------------------- */

typedef struct afsim_sweep_progress {
  size_t total;          /* runs in the sweep */
  size_t done;           /* recorded (journal before this start included) */
  size_t failed;         /* recorded as not complete */
  size_t executed;       /* recorded by this invocation */
  double elapsed_s;      /* since this invocation started */
  double eta_s;          /* estimate for the rest (NAN before the first run of this invocation) */
} afsim_sweep_progress;

typedef struct afsim_sweep_opts {
  const char *output;        /* results file (HDF5); the journal is output + ".journal" */
  const char *csv;           /* runs CSV (NULL: none) */
  const char *points_csv;    /* aggregates CSV (NULL: none) */
  const char *png_prefix;    /* figures (NULL: none), see afsim_sweep_plot */
  const char *const *plot;   /* columns to plot (NULL: default) */
  size_t nplot;
  const char *keep_runs;     /* directory for the run files (NULL: none; created if missing) */
  int jobs;                  /* threads per process (<= 0: all cores; 1 per rank under MPI) */
  int mpi;                   /* 1: MPI is initialised (MPI_THREAD_FUNNELED or more): use MPI_COMM_WORLD */
  int fresh;                 /* 1: discard an existing journal */
  const char *command;       /* stored in the results file (may be NULL) */
  volatile sig_atomic_t *stop; /* set to stop: running runs are interrupted and not recorded */
  void (*progress)(void *ctx, const afsim_sweep_progress *p); /* rank 0, main thread, <= 5 per second
                                                                  and after each record */
  void *ctx;
} afsim_sweep_opts;

typedef struct afsim_sweep_summary {
  size_t runs_total, points;
  size_t runs_in_journal;    /* recorded before this invocation */
  size_t runs_executed;      /* recorded by this invocation (all ranks) */
  size_t runs_failed;        /* recorded as not complete, over the whole sweep */
  size_t runs_complete;
  /* complete runs whose stored samples have I < -AFSIM_NEGATIVE_TOL (the time error of a
   * depleted field; lower time.rtol), the smallest I of any complete run and that run's
   * index (I_min NAN and I_min_run 0 when no run is complete) */
  size_t runs_negative_I;
  double I_min;
  size_t I_min_run;
  int jobs, ranks, rank;
  double wall_s;             /* this invocation */
  double run_wall_s;         /* sum of the wall times of the runs recorded by this invocation */
  double run_cpu_s;          /* ... and of their CPU times (load-independent cost) */
  int written;               /* 1: every run is recorded and the results files are written */
  int figures;               /* figures written */
  char journal[AFSIM_PATH_LEN + 16];
} afsim_sweep_summary;

/* Run the sweep (see the top of this file). Returns AFSIM_OK when every run is recorded
 * and the results are written (failed runs included: they are results), AFSIM_INTERRUPTED
 * when stopped (the journal keeps every finished run), AFSIM_ERR_INPUT for a journal of
 * another sweep or an output that cannot be written (before any run starts), AFSIM_ERR_IO
 * when a run could not be executed for reasons of its own (rerun to retry it) or a file
 * could not be written. Under MPI every rank calls it; rank 0 alone writes files, and the
 * summary's counts are complete on rank 0. With the svd analysis, OpenBLAS is set to one
 * thread for the process (openblas_set_num_threads), so that every run stays on one core. */
afsim_status afsim_sweep_execute(const afsim_sweep_plan *plan, const afsim_sweep_opts *o, afsim_sweep_summary *sum,
                                 afsim_error *err);

#ifdef __cplusplus
}
#endif
#endif
