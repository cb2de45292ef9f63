/* The distributed spectral back-end (afsim_spectral_create_distributed): 2D transforms by FFTW's MPI interface, slab decomposition over the rows (y) of
 * the grid, the Fourier side not transposed (so each process holds the same rows of the
 * [Ny][Nx] physical and the [Ny][Nx/2+1] Fourier grid), over MPI_COMM_WORLD. */
#include <mpi.h>
#include <fftw3-mpi.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "spectral/spectral_impl.h"

struct afsim_spectral_dist {
  int rank, size;
  ptrdiff_t local_n0, local_0_start;
  double *rbuf;              /* local rows of the real grid, padded to 2 (Nx/2+1) per row */
  fftw_complex *cbuf;        /* local rows of the Fourier grid */
  fftw_plan r2c, c2r;        /* one field at a time (batches loop over fields) */
  volatile sig_atomic_t *stop_raw, *stop_agreed;
};

static pthread_once_t mpi_fftw_once = PTHREAD_ONCE_INIT;
static void init_mpi_fftw(void) { fftw_mpi_init(); }

static void dist_release(afsim_spectral *sp) {
  afsim_spectral_dist *d = sp->dist;
  if (!d) return;
  if (d->r2c) fftw_destroy_plan(d->r2c);
  if (d->c2r) fftw_destroy_plan(d->c2r);
  fftw_free(d->rbuf);
  fftw_free(d->cbuf);
  free(d);
  sp->dist = NULL;
}

static void dist_forward(afsim_spectral *sp, int howmany, const double *phys, double complex *spec,
                                 int scaled) {
  afsim_spectral_dist *d = sp->dist;
  const size_t nx = (size_t)sp->n[0], pad = 2 * (nx / 2 + 1), rows = (size_t)sp->nrows;
  const double scale = 1.0 / (double)sp->ntotal;
  for (int b = 0; b < howmany; b++) {
    const double *src = phys + (size_t)b * sp->npoints;
    for (size_t r = 0; r < rows; r++) memcpy(d->rbuf + r * pad, src + r * nx, nx * sizeof(double));
    fftw_execute(d->r2c);
    double complex *dst = spec + (size_t)b * sp->nmodes;
    const double complex *c = (const double complex *)d->cbuf;
    if (scaled)
      for (size_t m = 0; m < sp->nmodes; m++) dst[m] = scale * c[m];
    else
      memcpy(dst, c, sp->nmodes * sizeof *dst);
  }
}

static void dist_backward(afsim_spectral *sp, int howmany, const double complex *spec, double *phys) {
  afsim_spectral_dist *d = sp->dist;
  const size_t nx = (size_t)sp->n[0], pad = 2 * (nx / 2 + 1), rows = (size_t)sp->nrows;
  for (int b = 0; b < howmany; b++) {
    memcpy(d->cbuf, spec + (size_t)b * sp->nmodes, sp->nmodes * sizeof(double complex));
    fftw_execute(d->c2r);
    double *dst = phys + (size_t)b * sp->npoints;
    for (size_t r = 0; r < rows; r++) memcpy(dst + r * nx, d->rbuf + r * pad, nx * sizeof(double));
  }
}

static afsim_status dist_allreduce_sum(afsim_spectral *sp, double *values, int n) {
  (void)sp;
  if (MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD) != MPI_SUCCESS)
    return AFSIM_ERR_RUN;
  return AFSIM_OK;
}

static void dist_set_stop(afsim_spectral *sp, volatile sig_atomic_t *raw, volatile sig_atomic_t *agreed) {
  sp->dist->stop_raw = raw;
  sp->dist->stop_agreed = agreed;
}

static afsim_status dist_agree(afsim_spectral *sp, afsim_status st, afsim_error *err) {
  afsim_spectral_dist *d = sp->dist;
  /* [0]: the lowest failing rank (size if none); [1]: a stop was asked somewhere */
  int mine[2] = {st != AFSIM_OK ? d->rank : d->size, d->stop_raw && *d->stop_raw ? 1 : 0};
  int all[2] = {0, 0};
  MPI_Allreduce(&mine[0], &all[0], 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&mine[1], &all[1], 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (all[1] && d->stop_agreed) *d->stop_agreed = 1;
  if (all[0] == d->size) return AFSIM_OK;
  /* the failing process's message, on every process */
  char msg[AFSIM_MSG_LEN];
  int code = (int)st;
  if (d->rank == all[0]) snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
  MPI_Bcast(&code, 1, MPI_INT, all[0], MPI_COMM_WORLD);
  MPI_Bcast(msg, AFSIM_MSG_LEN, MPI_CHAR, all[0], MPI_COMM_WORLD);
  return afsim_error_set(err, (afsim_status)code, "%s", msg);
}

/* the backward transform keeps its input anyway (it is copied into cbuf) */
static void dist_backward_destroy(afsim_spectral *sp, int howmany, double complex *spec, double *phys) {
  dist_backward(sp, howmany, spec, phys);
}

static const afsim_spectral_backend dist_backend = {
    .name = "fftw-mpi",
    .distributed = 1,
    .forward = dist_forward,
    .backward = dist_backward,
    .backward_destroy = dist_backward_destroy,
    .release = dist_release,
    .allreduce_sum = dist_allreduce_sum,
    .agree = dist_agree,
    .set_stop = dist_set_stop,
};

afsim_status afsim_spectral_create_distributed(afsim_spectral **out, const afsim_spectral_opts *o, afsim_error *err) {
  *out = NULL;
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) return afsim_error_set(err, AFSIM_ERR_INPUT, "spectral: distributed grid without MPI");
  if (o->dim != 2) return afsim_error_set(err, AFSIM_ERR_INPUT, "spectral: only 2D grids are distributed");
  afsim_spectral *sp;
  afsim_status st = afsim_spectral_new(&sp, o, err);
  if (st != AFSIM_OK) return st;
  pthread_once(&mpi_fftw_once, init_mpi_fftw);
  afsim_spectral_dist *d = calloc(1, sizeof *d);
  if (!d) {
    afsim_spectral_free(sp);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "spectral: out of memory");
  }
  sp->dist = d;
  sp->ops = &dist_backend;
  MPI_Comm_rank(MPI_COMM_WORLD, &d->rank);
  MPI_Comm_size(MPI_COMM_WORLD, &d->size);
  const ptrdiff_t nxc = o->nx / 2 + 1;
  /* the r2c layout: local_n0 rows of Nx/2+1 complex numbers (real side: 2 (Nx/2+1) doubles) */
  ptrdiff_t alloc = fftw_mpi_local_size_2d(o->ny, nxc, MPI_COMM_WORLD, &d->local_n0, &d->local_0_start);
  if (alloc < 1) alloc = 1;
  st = afsim_spectral_init_grid(sp, o, (int)d->local_0_start, (int)d->local_n0, err);
  d->rbuf = fftw_alloc_real(2 * (size_t)alloc);
  d->cbuf = fftw_alloc_complex((size_t)alloc);
  if (st == AFSIM_OK && (!d->rbuf || !d->cbuf)) st = afsim_error_set(err, AFSIM_ERR_NOMEM, "spectral: out of memory");
  /* every process plans (collective), even after a local failure, then they agree */
  unsigned flags = afsim_spectral_fftw_flags(o->planner);
  if (d->rbuf && d->cbuf) {
    d->r2c = fftw_mpi_plan_dft_r2c_2d(o->ny, o->nx, d->rbuf, d->cbuf, MPI_COMM_WORLD, flags);
    d->c2r = fftw_mpi_plan_dft_c2r_2d(o->ny, o->nx, d->cbuf, d->rbuf, MPI_COMM_WORLD, flags);
  }
  int bad = st != AFSIM_OK || !d->r2c || !d->c2r, any = 0;
  MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (any) {
    if (st == AFSIM_OK) afsim_error_set(err, AFSIM_ERR_RUN, "spectral: FFTW could not make a distributed plan");
    afsim_spectral_free(sp);
    return st != AFSIM_OK ? st : AFSIM_ERR_RUN;
  }
  *out = sp;
  return AFSIM_OK;
}

