/* Built with -DAFSIM_MPI=OFF (cmake/mpi.cmake): runs are never distributed. Takes the place of
 * run_mpi.c (afsim/distributed.h, core/run_mpi.h); under mpirun, afsim_mpi_start refuses. */
#include <stdlib.h>

#include "afsim/distributed.h"
#include "core/run_mpi.h"

int afsim_mpi_launched(void) {
  const char *s = getenv("OMPI_COMM_WORLD_SIZE");
  if (!s) s = getenv("PMI_SIZE");
  return s && atoi(s) > 1;
}

afsim_status afsim_mpi_start(int *argc, char ***argv, afsim_error *err) {
  (void)argc;
  (void)argv;
  if (!afsim_mpi_launched()) return AFSIM_OK;
  return afsim_error_set(err, AFSIM_ERR_INPUT,
                         "this afsim was built without MPI (-DAFSIM_MPI=OFF): run it without mpirun (2D runs use "
                         "fftw.threads), or rebuild with MPI");
}

int afsim_mpi_rank(void) { return 0; }
int afsim_mpi_size(void) { return 1; }
int afsim_mpi_distributed(void) { return 0; }

/* Never distributed: *dist stays NULL, and afsim_simulate calls none of the others with it. */
afsim_status afsim_dist_run_create(afsim_dist_run **dist, const afsim_config *cfg, const afsim_run_opts *opts,
                                   afsim_error *err) {
  (void)cfg;
  (void)opts;
  (void)err;
  *dist = NULL;
  return AFSIM_OK;
}

int afsim_dist_run_is_root(const afsim_dist_run *dist) {
  (void)dist;
  return 1;
}

afsim_status afsim_dist_run_worker(afsim_dist_run *dist, const afsim_config *cfg, const afsim_run_opts *opts,
                                   afsim_dist_integrate_fn integrate, void *ctx, afsim_run_result *res,
                                   afsim_error *err) {
  (void)dist;
  (void)cfg;
  (void)opts;
  (void)integrate;
  (void)ctx;
  (void)res;
  return afsim_error_set(err, AFSIM_ERR_INPUT, "this afsim was built without MPI (-DAFSIM_MPI=OFF)");
}

afsim_status afsim_dist_run_start(afsim_dist_run *dist, afsim_driver_opts *d, double h, double *u, int nx, int ny,
                                  long samples, int refine, afsim_error *err) {
  (void)dist;
  (void)d;
  (void)h;
  (void)u;
  (void)nx;
  (void)ny;
  (void)samples;
  (void)refine;
  (void)err;
  return AFSIM_OK;
}

const afsim_system *afsim_dist_run_system(afsim_dist_run *dist) {
  (void)dist;
  return NULL;
}

double *afsim_dist_run_state(afsim_dist_run *dist) {
  (void)dist;
  return NULL;
}

const afsim_observer *afsim_dist_run_observer(afsim_dist_run *dist, const afsim_observer *obs) {
  (void)dist;
  return obs;
}

void afsim_dist_run_gather(afsim_dist_run *dist, double *u) {
  (void)dist;
  (void)u;
}

/* Refinement of distributed runs: run.c calls these only with a distributed run (never here);
 * the sums and minima over one process are the values themselves. */
afsim_status afsim_dist_run_regrid(afsim_dist_run *dist, int nx, int ny, int ok, afsim_error *err) {
  (void)dist;
  (void)nx;
  (void)ny;
  (void)ok;
  return afsim_error_set(err, AFSIM_ERR_INPUT, "this afsim was built without MPI (-DAFSIM_MPI=OFF)");
}

afsim_pde *afsim_dist_run_pde(afsim_dist_run *dist) {
  (void)dist;
  return NULL;
}

void afsim_dist_run_grid(const afsim_dist_run *dist, int *nx, int *ny) {
  (void)dist;
  (void)nx;
  (void)ny;
}

void afsim_dist_run_gather_from(afsim_dist_run *dist, const double *u_local, double *u_global) {
  (void)dist;
  (void)u_local;
  (void)u_global;
}

void afsim_dist_run_scatter(afsim_dist_run *dist, const double *u_global) {
  (void)dist;
  (void)u_global;
}

void afsim_dist_sum(double *values, int n) {
  (void)values;
  (void)n;
}

void afsim_dist_min_at(double *values, double *where, int n) {
  (void)values;
  (void)where;
  (void)n;
}

void afsim_dist_run_finish(afsim_dist_run *dist, afsim_status rc, const afsim_error *err,
                           const afsim_run_result *res) {
  (void)dist;
  (void)rc;
  (void)err;
  (void)res;
}
