/* Private to src/spectral/: the grid/transform object behind afsim/spectral.h, shared by
 * the one-process back-end (spectral.c), the distributed one (spectral_mpi.c) and what
 * they have in common (spectral_grid.c). The rest of the library uses afsim/spectral.h.
 *
 * A distributed grid (FFTW's MPI slab decomposition) holds the rows [row0, row0 + nrows)
 * of the global grid, in physical space ([Ny][Nx]) and in Fourier space ([Ny][Nx/2+1], not
 * transposed), so that npoints and nmodes are local counts and every per-mode array (kd, k2,
 * keep, weight, ix, iy) describes the local modes; ntotal is the global number of points. */
#ifndef AFSIM_SPECTRAL_IMPL_H
#define AFSIM_SPECTRAL_IMPL_H

#include <fftw3.h>
#include <signal.h>

#include "afsim/spectral.h"
#include "afsim/status.h"

typedef struct afsim_spectral_dist afsim_spectral_dist; /* spectral_mpi.c */

/* A back-end: the transforms and collective operations of one kind of grid, filled by the
 * one-process back-end (spectral.c) and the FFTW-MPI one (spectral_mpi.c); the public
 * functions of afsim/spectral.h call them (spectral_grid.c). NULL collective entries: one
 * process (the sum is the value, the agreement is one's own verdict). */
typedef struct afsim_spectral_backend {
  const char *name;
  int distributed;
  void (*forward)(afsim_spectral *sp, int howmany, const double *phys, double complex *spec, int scaled);
  void (*backward)(afsim_spectral *sp, int howmany, const double complex *spec, double *phys);
  void (*backward_destroy)(afsim_spectral *sp, int howmany, double complex *spec, double *phys);
  void (*release)(afsim_spectral *sp); /* the back-end's plans and buffers */
  afsim_status (*allreduce_sum)(afsim_spectral *sp, double *values, int n);
  afsim_status (*agree)(afsim_spectral *sp, afsim_status st, afsim_error *err);
  void (*set_stop)(afsim_spectral *sp, volatile sig_atomic_t *raw, volatile sig_atomic_t *agreed);
} afsim_spectral_backend;

struct afsim_spectral {
  int dim;
  int n[2];       /* points in x, y (global) */
  double len[2];  /* periods */
  size_t npoints, nmodes; /* held by this process */
  size_t ntotal;  /* points of the whole grid (the transforms' normalisation) */
  int row0, nrows;/* rows of the global grid held here (0 and n[1] for one process) */
  int max_batch;
  double *kd[2], *k2, *weight;
  unsigned char *keep;
  int *ix, *iy;
  fftw_plan fwd[AFSIM_MAX_BATCH + 1], bwd[AFSIM_MAX_BATCH + 1];
  double complex *scratch; /* c2r destroys its input: transforms run on a copy */
  afsim_spectral_dist *dist; /* distributed transforms; NULL for one process */
  const afsim_spectral_backend *ops;
};

/* Check o (dimension, even grid sizes, batch size) and allocate the grid object with its
 * sizes and periods; the back-end then sets ops and calls afsim_spectral_init_grid. */
afsim_status afsim_spectral_new(afsim_spectral **sp, const afsim_spectral_opts *o, afsim_error *err);

/* Allocate and fill the per-mode arrays for rows [row0, row0 + nrows) (sets npoints,
 * nmodes, ntotal from sp->n). */
afsim_status afsim_spectral_init_grid(afsim_spectral *sp, const afsim_spectral_opts *o, int row0, int nrows,
                                      afsim_error *err);

#endif
