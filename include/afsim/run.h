/* afsim/run.h - one simulation from a configuration: initial condition, solver, driver,
 * watchdog, output file and figure. The `afsim run` command, sweeps and bifurcation
 * diagrams all call afsim_simulate(). */
#ifndef AFSIM_RUN_H
#define AFSIM_RUN_H

#include <signal.h>
#include <stddef.h>

#include "afsim/config.h"
#include "afsim/driver.h"
#include "afsim/init.h"
#include "afsim/pde.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Receives every sample in physical space (A, I: npoints each), in order. */
typedef afsim_status (*afsim_sample_fn)(void *ctx, double t, const double *A, const double *Iv, size_t npoints,
                                        afsim_error *err);

typedef struct afsim_run_opts {
  const char *output;        /* HDF5 file (NULL: cfg->output.file) */
  int no_file;               /* 1: write no HDF5 file (samples go to on_sample only) */
  const char *resume;        /* continue this run file to cfg->time.T (NULL: new run) */
  const char *png;           /* kymograph figure (NULL: cfg->output.png; "" none) */
  volatile sig_atomic_t *stop; /* set to stop cleanly (SIGINT/SIGTERM) */
  int lyapunov;              /* 1: also estimate the largest Lyapunov exponent */
  double lyapunov_d0;        /* separation of the twin trajectory (default 1e-8) */
  double lyapunov_tau;       /* renormalisation interval (default: output.every) */
  double lyapunov_transient; /* time before averaging starts (default 0) */
  afsim_sample_fn on_sample; /* optional in-memory consumer (analyses in sweeps) */
  void *sample_ctx;
  void (*progress)(void *ctx, double t, double T, const afsim_stats *st);
  void (*warning)(void *ctx, const char *message); /* resolution monitor, once per run */
  void *ctx;                 /* for progress and warning */
  int force;                 /* 1: run even above output.max_size or the free space (afsim/preflight.h) */
} afsim_run_opts;

#define AFSIM_STATUS_LEN (AFSIM_MSG_LEN + 256)

/* A or I below -AFSIM_NEGATIVE_TOL is negative beyond round-off (the equations keep both
 * >= 0): refinement treats it as unresolved where a finer grid can cure it, and sweeps count
 * the complete runs whose stored samples go below it (docs/numerics.md). */
#define AFSIM_NEGATIVE_TOL 1e-6

typedef struct afsim_run_result {
  afsim_stats stats;
  char status[AFSIM_STATUS_LEN]; /* "complete", "interrupted", "failed: ..." */
  double A_min, A_max;        /* over all samples */
  double I_mass_drift;        /* relative change of the integral of I */
  double tail_fraction_max;   /* resolution monitor: largest spectral tail fraction seen */
  double lyapunov;            /* largest Lyapunov exponent (NAN unless requested) */
  long samples;
  char output[AFSIM_PATH_LEN];/* final file name ("" if none) */
  double I_min;               /* smallest I over the stored samples */
  /* Resolution summary of a run with domain.refine = auto (refined = 1; the file's attributes
   * of the same names, docs/numerics.md): the largest solver grid, how often the grid changed,
   * and the extremes the watch saw on the solver's own grid. */
  int refined;
  int n_used_max[2];          /* largest Nx (N in 1D) and Ny (1 in 1D) used */
  long refinements, coarsenings;
  double solver_tail_max, solver_A_min, solver_I_min;
} afsim_run_result;

/* Run cfg (finalized). Returns AFSIM_OK, AFSIM_ERR_RUN (blow-up: res->status and the
 * message name time, quantity and cure; every earlier sample is in the file, which is
 * closed with status "failed: ..."), AFSIM_INTERRUPTED (file closed with status
 * "interrupted"), or AFSIM_ERR_INPUT / AFSIM_ERR_IO (nothing written). */
afsim_status afsim_simulate(const afsim_config *cfg, const afsim_run_opts *opts, afsim_run_result *res,
                            afsim_error *err);

#ifdef __cplusplus
}
#endif
#endif
