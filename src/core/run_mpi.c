/* Distributed 2D runs: MPI start-up, and the collective steps of afsim_simulate (run_mpi.h). */
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/distributed.h"
#include "core/run_mpi.h"

static int mpi_started = 0, mpi_rank = 0, mpi_size = 1;

int afsim_mpi_launched(void) {
  const char *s = getenv("OMPI_COMM_WORLD_SIZE");
  if (!s) s = getenv("PMI_SIZE");
  return s && atoi(s) > 1;
}

static void finalize_at_exit(void) {
  int done = 0;
  MPI_Finalized(&done);
  if (!done) MPI_Finalize();
}

afsim_status afsim_mpi_start(int *argc, char ***argv, afsim_error *err) {
  if (mpi_started || !afsim_mpi_launched()) return AFSIM_OK;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    int provided;
    /* OpenMP threads never call MPI: only the main thread communicates */
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
      return afsim_error_set(err, AFSIM_ERR_RUN, "MPI_Init failed");
    atexit(finalize_at_exit);
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &mpi_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &mpi_size);
  mpi_started = mpi_size > 1;
  return AFSIM_OK;
}

int afsim_mpi_rank(void) { return mpi_started ? mpi_rank : 0; }
int afsim_mpi_size(void) { return mpi_started ? mpi_size : 1; }
int afsim_mpi_distributed(void) { return mpi_started; }

/* Grids of a refining run (domain.refine = auto): each made once (collectively) and kept. */
#define DIST_MAX_GRIDS 32
typedef struct dist_grid {
  afsim_pde *pde;
  int nx, ny;
} dist_grid;

struct afsim_dist_run {
  afsim_pde *pde;            /* this process's slab of the current grid */
  afsim_config cfg;          /* the run's configuration (the grids differ in Nx, Ny only) */
  dist_grid grids[DIST_MAX_GRIDS];
  int ngrids, nx, ny;
  size_t u_cap;              /* doubles dr->u holds */
  volatile sig_atomic_t *stop_raw;
  double *u;                 /* local state */
  size_t nm_local, nm_global;/* Fourier modes per field, here and in all */
  int *counts, *displs;      /* per process: doubles of one field, offset in the global field */
  double *u_global;          /* process 0: the run's global state (not owned) */
  afsim_observer inner, outer;
  volatile sig_atomic_t agreed; /* the stop flag all processes agree on */
  int started;
};

/* Fixed-size messages from process 0. */
typedef struct setup_msg {
  int status;
  char msg[AFSIM_MSG_LEN];
  double t0, T, dt, every, rtol, atol, h;
  long first_sample_index, step_index0, samples;
  int sample_at_start, nx, ny; /* the grid the run starts on (a refining run: maybe not Nx x Ny) */
  int refine;                  /* process 0 refines (not: refine = off, or a fixed-grid file resumed) */
} setup_msg;

typedef struct final_msg {
  int status;
  char msg[AFSIM_MSG_LEN];
  afsim_run_result res;
} final_msg;

static void dist_free(afsim_dist_run *dr) {
  if (!dr) return;
  for (int i = 0; i < dr->ngrids; i++) afsim_pde_free(dr->grids[i].pde);
  free(dr->u);
  free(dr->counts);
  free(dr->displs);
  free(dr);
}

/* (Collective) make pde the current grid: where each process's rows of a field lie in the
 * global field ([Ny][Nx/2+1] complex), room for the local state. ok: this process's verdict
 * so far; returns 1 when every process's was 1 (else nothing changed). */
static int set_layout(afsim_dist_run *dr, afsim_pde *pde, int nx, int ny, int ok) {
  int rows[2] = {0, 0}, nxc = nx / 2 + 1;
  if (pde) afsim_pde_rows(pde, &rows[0], &rows[1]);
  size_t nm_local = pde ? afsim_pde_state_len(pde) / 4 : 0;
  int *all = malloc(2 * (size_t)mpi_size * sizeof(int));
  int *counts = malloc((size_t)mpi_size * sizeof(int)), *displs = malloc((size_t)mpi_size * sizeof(int));
  double *u = dr->u;
  if (4 * nm_local + 1 > dr->u_cap && !(u = malloc((4 * nm_local + 1) * sizeof(double)))) ok = 0;
  ok = ok && pde && all && counts && displs;
  int all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (all_ok) MPI_Allgather(rows, 2, MPI_INT, all, 2, MPI_INT, MPI_COMM_WORLD);
  if (!all_ok) {
    if (u != dr->u) free(u);
    free(all);
    free(counts);
    free(displs);
    return 0;
  }
  for (int r = 0; r < mpi_size; r++) {
    displs[r] = 2 * all[2 * r] * nxc;
    counts[r] = 2 * all[2 * r + 1] * nxc;
  }
  free(all);
  free(dr->counts);
  free(dr->displs);
  dr->counts = counts;
  dr->displs = displs;
  if (u != dr->u) {
    free(dr->u);
    dr->u = u;
    dr->u_cap = 4 * nm_local + 1;
  }
  dr->pde = pde;
  dr->nx = nx;
  dr->ny = ny;
  dr->nm_local = nm_local;
  dr->nm_global = (size_t)nxc * (size_t)ny;
  return 1;
}

afsim_status afsim_dist_run_create(afsim_dist_run **out, const afsim_config *cfg, const afsim_run_opts *opts,
                                   afsim_error *err) {
  *out = NULL;
  if (!afsim_mpi_distributed()) return AFSIM_OK;
  /* decided from cfg and opts alone: every process reaches the same verdict */
  if (cfg->domain.dim != 2)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "mpirun with %d processes: distributed runs need domain.dim = 2 "
                           "(run 1D cases with one process)", mpi_size);
  if (opts && opts->lyapunov)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--lyapunov is not available in distributed (mpirun) runs");
  afsim_dist_run *dr = calloc(1, sizeof *dr);
  if (!dr) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  dr->cfg = *cfg;
  dr->stop_raw = opts ? opts->stop : NULL;
  afsim_pde *pde = NULL;
  afsim_status st = afsim_pde_create_distributed(&pde, cfg, err);
  if (st == AFSIM_OK) dr->grids[dr->ngrids++] = (dist_grid){pde, cfg->domain.Nx, cfg->domain.Ny};
  if (!set_layout(dr, pde, cfg->domain.Nx, cfg->domain.Ny, st == AFSIM_OK)) {
    dist_free(dr);
    return st != AFSIM_OK ? st : afsim_error_set(err, AFSIM_ERR_NOMEM, "another process ran out of memory");
  }
  afsim_pde_set_stop(dr->pde, dr->stop_raw, &dr->agreed);
  *out = dr;
  return AFSIM_OK;
}

afsim_status afsim_dist_run_regrid(afsim_dist_run *dr, int nx, int ny, int ok, afsim_error *err) {
  afsim_pde *pde = NULL;
  for (int i = 0; i < dr->ngrids; i++)
    if (dr->grids[i].nx == nx && dr->grids[i].ny == ny) pde = dr->grids[i].pde;
  int made = 0;
  afsim_error e;
  afsim_error_clear(&e);
  /* every process makes the new grid's plans (collective), then they agree */
  if (!pde && dr->ngrids < DIST_MAX_GRIDS) {
    afsim_config g = dr->cfg;
    g.domain.Nx = nx;
    g.domain.Ny = ny;
    if (afsim_pde_create_distributed(&pde, &g, &e) == AFSIM_OK) made = 1;
    else pde = NULL;
  }
  if (!set_layout(dr, pde, nx, ny, ok)) {
    if (made) afsim_pde_free(pde);
    if (!ok) return afsim_error_set(err, AFSIM_ERR_RUN, "refine: the grid change failed on process 0");
    return afsim_error_set(err, AFSIM_ERR_RUN, "refine: the distributed %d x %d grid could not be made%s%s", nx, ny,
                           e.msg[0] ? ": " : " (on another process)", e.msg);
  }
  if (made) {
    dr->grids[dr->ngrids++] = (dist_grid){pde, nx, ny};
    afsim_pde_set_stop(pde, dr->stop_raw, &dr->agreed);
  }
  return AFSIM_OK;
}

afsim_pde *afsim_dist_run_pde(afsim_dist_run *dr) { return dr->pde; }

int afsim_dist_run_is_root(const afsim_dist_run *dr) {
  (void)dr;
  return mpi_rank == 0;
}

/* Field by field: the local slabs of u_local -> the global state on process 0. */
void afsim_dist_run_gather_from(afsim_dist_run *dr, const double *u_local, double *u_global) {
  for (int f = 0; f < 2; f++)
    MPI_Gatherv(u_local + 2 * dr->nm_local * f, (int)(2 * dr->nm_local), MPI_DOUBLE,
                u_global ? u_global + 2 * dr->nm_global * f : NULL, dr->counts, dr->displs, MPI_DOUBLE, 0,
                MPI_COMM_WORLD);
}

static void scatter_state(afsim_dist_run *dr, const double *u_global) {
  for (int f = 0; f < 2; f++)
    MPI_Scatterv(u_global ? u_global + 2 * dr->nm_global * f : NULL, dr->counts, dr->displs, MPI_DOUBLE,
                 dr->u + 2 * dr->nm_local * f, (int)(2 * dr->nm_local), MPI_DOUBLE, 0, MPI_COMM_WORLD);
}

void afsim_dist_run_scatter(afsim_dist_run *dr, const double *u_global) { scatter_state(dr, u_global); }

void afsim_dist_sum(double *values, int n) {
  MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

void afsim_dist_min_at(double *values, double *where, int n) {
  enum { MAXN = 4 };
  double mine[2 * MAXN] = {0};
  double *all = n <= MAXN ? malloc(2 * (size_t)n * (size_t)mpi_size * sizeof(double)) : NULL;
  if (!all) { /* out of memory (n <= 2 here): the minima alone */
    MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    return;
  }
  for (int i = 0; i < n; i++) mine[2 * i] = values[i], mine[2 * i + 1] = where[i];
  MPI_Allgather(mine, 2 * n, MPI_DOUBLE, all, 2 * n, MPI_DOUBLE, MPI_COMM_WORLD);
  for (int i = 0; i < n; i++) {
    /* the lowest rank's among equal minima; NaN counts as the lowest (as afsim_pde_minima) */
    double v = all[2 * i], w = all[2 * i + 1];
    for (int r = 1; r < mpi_size; r++) {
      double vr = all[(size_t)r * 2 * n + 2 * i];
      if (vr < v || (isnan(vr) && !isnan(v))) v = vr, w = all[(size_t)r * 2 * n + 2 * i + 1];
    }
    values[i] = v;
    where[i] = w;
  }
  free(all);
}


/* The observer of every process: gather the state, let process 0 take the sample, share
 * its verdict (so that a failure to write stops every process). */
static afsim_status dist_sample(void *ctx, double t, long idx, const double *u, const afsim_stats *st,
                                afsim_error *err) {
  afsim_dist_run *dr = ctx;
  afsim_dist_run_gather_from(dr, u, dr->u_global);
  struct { int status; char msg[AFSIM_MSG_LEN]; } v = {AFSIM_OK, ""};
  if (mpi_rank == 0 && dr->inner.sample) {
    afsim_error e;
    afsim_error_clear(&e);
    v.status = (int)dr->inner.sample(dr->inner.ctx, t, idx, dr->u_global, st, &e);
    snprintf(v.msg, sizeof v.msg, "%s", e.msg);
  }
  MPI_Bcast(&v, (int)sizeof v, MPI_BYTE, 0, MPI_COMM_WORLD);
  if (v.status != AFSIM_OK) return afsim_error_set(err, (afsim_status)v.status, "%s", v.msg);
  /* the other processes' observer (a refining run's): the sample index, no state */
  if (mpi_rank != 0 && dr->inner.sample) return dr->inner.sample(dr->inner.ctx, t, idx, NULL, st, err);
  return AFSIM_OK;
}

/* The resolution watch runs on every process, on its slab (it reduces what it needs). */
static afsim_status dist_step(void *ctx, double t, const double *u, int sampling, const afsim_stats *st,
                              afsim_error *err) {
  afsim_dist_run *dr = ctx;
  return dr->inner.step(dr->inner.ctx, t, u, sampling, st, err);
}

static void dist_progress(void *ctx, double t, double T, const afsim_stats *st) {
  afsim_dist_run *dr = ctx;
  if (mpi_rank == 0 && dr->inner.progress) dr->inner.progress(dr->inner.ctx, t, T, st);
}

const afsim_system *afsim_dist_run_system(afsim_dist_run *dr) { return afsim_pde_system(dr->pde); }
double *afsim_dist_run_state(afsim_dist_run *dr) { return dr->u; }

const afsim_observer *afsim_dist_run_observer(afsim_dist_run *dr, const afsim_observer *obs) {
  if (obs) dr->inner = *obs;
  dr->outer = (afsim_observer){.ctx = dr, .sample = dist_sample, .progress = dist_progress,
                               .step = dr->inner.step ? dist_step : NULL};
  return &dr->outer;
}

afsim_status afsim_dist_run_start(afsim_dist_run *dr, afsim_driver_opts *d, double h, double *u, int nx, int ny,
                                  long samples, int refine, afsim_error *err) {
  setup_msg m;
  memset(&m, 0, sizeof m);
  m.status = AFSIM_OK;
  m.t0 = d->t0, m.T = d->T, m.dt = d->dt, m.every = d->every, m.rtol = d->rtol, m.atol = d->atol, m.h = h;
  m.first_sample_index = d->first_sample_index, m.step_index0 = d->step_index0;
  m.sample_at_start = d->sample_at_start;
  m.nx = nx, m.ny = ny, m.samples = samples, m.refine = refine;
  MPI_Bcast(&m, (int)sizeof m, MPI_BYTE, 0, MPI_COMM_WORLD);
  dr->u_global = u;
  d->stop = &dr->agreed;
  dr->started = 1;
  afsim_status rc = nx != dr->nx || ny != dr->ny ? afsim_dist_run_regrid(dr, nx, ny, 1, err) : AFSIM_OK;
  if (rc == AFSIM_OK) scatter_state(dr, u);
  return rc;
}

void afsim_dist_run_gather(afsim_dist_run *dr, double *u) { afsim_dist_run_gather_from(dr, dr->u, u); }

void afsim_dist_run_grid(const afsim_dist_run *dr, int *nx, int *ny) {
  *nx = dr->nx;
  *ny = dr->ny;
}

void afsim_dist_run_finish(afsim_dist_run *dr, afsim_status rc, const afsim_error *err,
                           const afsim_run_result *res) {
  if (!dr) return;
  if (!dr->started) {
    /* the set-up failed on process 0: the others are waiting for the driver options */
    setup_msg m;
    memset(&m, 0, sizeof m);
    m.status = rc != AFSIM_OK ? (int)rc : (int)AFSIM_ERR_RUN;
    snprintf(m.msg, sizeof m.msg, "%s", err ? err->msg : "");
    MPI_Bcast(&m, (int)sizeof m, MPI_BYTE, 0, MPI_COMM_WORLD);
  } else {
    final_msg f;
    memset(&f, 0, sizeof f);
    f.status = (int)rc;
    if (rc != AFSIM_OK && err) snprintf(f.msg, sizeof f.msg, "%s", err->msg);
    if (res) f.res = *res;
    MPI_Bcast(&f, (int)sizeof f, MPI_BYTE, 0, MPI_COMM_WORLD);
  }
  dist_free(dr);
}

afsim_status afsim_dist_run_worker(afsim_dist_run *dr, const afsim_config *cfg, const afsim_run_opts *opts,
                                   afsim_dist_integrate_fn integrate, void *ctx, afsim_run_result *res,
                                   afsim_error *err) {
  (void)opts;
  memset(res, 0, sizeof *res);
  snprintf(res->status, sizeof res->status, "not started");
  setup_msg m;
  MPI_Bcast(&m, (int)sizeof m, MPI_BYTE, 0, MPI_COMM_WORLD);
  if (m.status != AFSIM_OK) {
    afsim_error_set(err, (afsim_status)m.status, "%s", m.msg);
    dist_free(dr);
    return (afsim_status)m.status;
  }
  afsim_error run_err;
  afsim_error_clear(&run_err);
  dr->started = 1;
  /* the grid process 0 starts on (a refining run's initial data or checkpoint may be finer) */
  afsim_status rc =
      m.nx != dr->nx || m.ny != dr->ny ? afsim_dist_run_regrid(dr, m.nx, m.ny, 1, &run_err) : AFSIM_OK;
  if (rc == AFSIM_OK) {
    scatter_state(dr, NULL);
    afsim_driver_opts d = {.stepper = afsim_stepper_lookup(cfg->time.scheme), .t0 = m.t0, .T = m.T, .dt = m.dt,
                           .every = m.every, .first_sample_index = m.first_sample_index,
                           .sample_at_start = m.sample_at_start, .rtol = m.rtol, .atol = m.atol,
                           .stop = &dr->agreed, .step_index0 = m.step_index0};
    double h = m.h;
    res->samples = m.samples;
    if (integrate && m.refine) integrate(ctx, dr, &d, &h, &res->stats, &run_err);
    else afsim_integrate(afsim_pde_system(dr->pde), dr->u, &d, afsim_dist_run_observer(dr, NULL), &res->stats, &h,
                         &run_err);
  }
  afsim_dist_run_gather_from(dr, dr->u, NULL);
  final_msg f;
  MPI_Bcast(&f, (int)sizeof f, MPI_BYTE, 0, MPI_COMM_WORLD);
  rc = (afsim_status)f.status;
  *res = f.res;
  if (rc != AFSIM_OK) afsim_error_set(err, rc, "%s", f.msg);
  dist_free(dr);
  return rc;
}
