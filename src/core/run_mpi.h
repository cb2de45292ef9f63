/* Private to the library: the distributed side of afsim_simulate (run.c), see
 * afsim/distributed.h. Process 0 runs afsim_simulate as a one-process run does (initial
 * condition, run file, samples, checkpoints, figures) on the global state; the others call
 * afsim_dist_run_worker, which mirrors only its collective steps:
 *   set-up verdict -> driver options and initial state (scatter) -> the integration, with
 *   a gather of the state at every sample -> the final state (gather) -> the result. */
#ifndef AFSIM_RUN_MPI_H
#define AFSIM_RUN_MPI_H

#include "afsim/driver.h"
#include "afsim/run.h"

typedef struct afsim_dist_run afsim_dist_run;

/* *dist = NULL when runs are not distributed (afsim_mpi_distributed() is 0). Otherwise
 * (collective) the distributed model on this process's slab; AFSIM_ERR_INPUT, the same on
 * every process, for what a distributed run cannot do (1D, --lyapunov). */
afsim_status afsim_dist_run_create(afsim_dist_run **dist, const afsim_config *cfg, const afsim_run_opts *opts,
                                   afsim_error *err);

int afsim_dist_run_is_root(const afsim_dist_run *dist);

/* The integration of a process other than 0 in place of afsim_integrate (a refining run's:
 * run.c): d as process 0 gave it (its stop flag the agreed one), the local state
 * afsim_dist_run_state(dist), and the observer afsim_dist_run_observer(dist, obs). */
typedef afsim_status (*afsim_dist_integrate_fn)(void *ctx, afsim_dist_run *dist, const afsim_driver_opts *d,
                                                double *h, afsim_stats *stats, afsim_error *err);

/* A process other than 0: its part of afsim_simulate; res receives process 0's result (its
 * res->samples, during the integration, the samples taken so far). integrate: NULL, or
 * when process 0 does not refine, afsim_integrate of the distributed system. Frees dist. */
afsim_status afsim_dist_run_worker(afsim_dist_run *dist, const afsim_config *cfg, const afsim_run_opts *opts,
                                   afsim_dist_integrate_fn integrate, void *ctx, afsim_run_result *res,
                                   afsim_error *err);

/* Process 0, once the set-up succeeded: share the driver options d (its stop flag is
 * replaced by the agreed one), the step h, the samples taken so far, whether it refines
 * (refine: the others' integrate function of afsim_dist_run_worker runs), the grid nx x ny and
 * the initial global state u on it with the other processes (a refining run may start on a
 * finer grid than Nx x Ny: its initial data or checkpoint). u stays the buffer that
 * receives the gathered state at every sample. An error (the grid could not be made) is
 * the same on every process; the integration is then skipped, the rest goes on. */
afsim_status afsim_dist_run_start(afsim_dist_run *dist, afsim_driver_opts *d, double h, double *u, int nx, int ny,
                                  long samples, int refine, afsim_error *err);

/* What process 0 integrates after afsim_dist_run_start: the distributed system, the local
 * state, and an observer that gathers the state into u before calling obs on it. */
const afsim_system *afsim_dist_run_system(afsim_dist_run *dist);
double *afsim_dist_run_state(afsim_dist_run *dist);
const afsim_observer *afsim_dist_run_observer(afsim_dist_run *dist, const afsim_observer *obs);

/* After the integration (collective): the final state into process 0's u. */
void afsim_dist_run_gather(afsim_dist_run *dist, double *u);

/* ---- refinement of distributed runs (domain.refine = auto; run.c's watch and grids) ----
 * Every process runs the same watch on its slab, reduces what it decides from over all
 * processes (afsim_dist_sum, afsim_dist_min_at), so every process takes the same decision
 * at the same step; a grid change gathers the state on process 0, which transfers it
 * (afsim_pde_transfer, exact) as a one-process run does, and scatters it on the new grid. */

/* (Collective) make the distributed grid nx x ny current (its pde made once and kept; the
 * local state afsim_dist_run_state may move, its values are not kept). ok: this process's
 * verdict on what came before (0: every process fails, nothing changes). */
afsim_status afsim_dist_run_regrid(afsim_dist_run *dist, int nx, int ny, int ok, afsim_error *err);
afsim_pde *afsim_dist_run_pde(afsim_dist_run *dist);
void afsim_dist_run_grid(const afsim_dist_run *dist, int *nx, int *ny);

/* (Collective) local state u_local of the current grid -> global state on process 0
 * (u_global: NULL on the others); and back. */
void afsim_dist_run_gather_from(afsim_dist_run *dist, const double *u_local, double *u_global);
void afsim_dist_run_scatter(afsim_dist_run *dist, const double *u_global);

/* (Collective) values[0..n) summed over the processes; minima over the processes (n <= 4),
 * where[i] the owner's (NaN counts as the lowest value). */
void afsim_dist_sum(double *values, int n);
void afsim_dist_min_at(double *values, double *where, int n);

/* Process 0, at the end of afsim_simulate (NULL dist: nothing): tell the other processes
 * the set-up failure (before afsim_dist_run_start) or the final status, message and
 * result; frees dist. */
void afsim_dist_run_finish(afsim_dist_run *dist, afsim_status rc, const afsim_error *err,
                           const afsim_run_result *res);

#endif
