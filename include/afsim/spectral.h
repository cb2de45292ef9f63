/* afsim/spectral.h - periodic grids, their wavenumbers, and batched FFTW real transforms
 * (1D and 2D behind one interface, so the model, steppers and driver are written once).
 *
 * Physical fields are arrays of npoints doubles, row-major [Ny][Nx] in 2D (x fastest).
 * Spectral fields are arrays of nmodes complex numbers (FFTW's r2c half-spectrum:
 * N/2+1 in 1D, [Ny][Nx/2+1] in 2D), normalised so that mode 0 is the spatial mean.
 * A batch of `howmany` fields is stored one field after another. Plans are made once,
 * at creation, for every batch size up to max_batch; transforms never allocate. */
#ifndef AFSIM_SPECTRAL_H
#define AFSIM_SPECTRAL_H

#include <complex.h>
#include <signal.h>
#include <stddef.h>

#include "afsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AFSIM_MAX_BATCH 8

typedef struct afsim_spectral afsim_spectral;

typedef struct afsim_spectral_opts {
  int dim;            /* 1 or 2 */
  int nx, ny;         /* points (ny ignored in 1D) */
  double lx, ly;      /* periods */
  int dealias;        /* 1: 2/3-rule mask */
  unsigned planner;   /* AFSIM_PLAN_ESTIMATE (0, the default), AFSIM_PLAN_MEASURE or AFSIM_PLAN_PATIENT */
  int threads;        /* FFTW threads (>= 1) */
  int max_batch;      /* largest batch that will be transformed (<= AFSIM_MAX_BATCH) */
} afsim_spectral_opts;

/* Create grids and plans. Thread-safe (planner calls are serialised by FFTW). */
afsim_status afsim_spectral_create(afsim_spectral **sp, const afsim_spectral_opts *opts, afsim_error *err);
void afsim_spectral_free(afsim_spectral *sp);

int afsim_spectral_dim(const afsim_spectral *sp);
size_t afsim_spectral_npoints(const afsim_spectral *sp);
size_t afsim_spectral_nmodes(const afsim_spectral *sp);
/* Grid size and period in direction d (0 = x, 1 = y). */
int afsim_spectral_n(const afsim_spectral *sp, int d);
double afsim_spectral_len(const afsim_spectral *sp, int d);

/* Wavenumber of each mode in direction d for first derivatives: i kd[d][m]; zero on
 * the Nyquist mode of that direction (so the derivative of a real field stays real). */
const double *afsim_spectral_kd(const afsim_spectral *sp, int d);
/* |k|^2 of each mode (the Nyquist mode keeps its true wavenumber, so diffusion damps it). */
const double *afsim_spectral_k2(const afsim_spectral *sp);
/* Dealiasing mask (1 keep, 0 drop); all ones without dealiasing. */
const unsigned char *afsim_spectral_keep(const afsim_spectral *sp);
/* Weight of mode m in sums over the full spectrum: 1 for self-conjugate columns
 * (kx = 0 and kx = Nyquist), 2 for the others (their conjugates are not stored). */
const double *afsim_spectral_weight(const afsim_spectral *sp);
/* Mode index number along x (0..N/2) and along y (-Ny/2+1..Ny/2) of mode m. */
void afsim_spectral_mode_index(const afsim_spectral *sp, size_t m, int *ix, int *iy);

/* Forward transforms of howmany physical fields (input preserved), normalised by 1/npoints. */
void afsim_spectral_forward(afsim_spectral *sp, int howmany, const double *phys, double complex *spec);
/* Backward transforms (input preserved: copied to internal scratch first). */
void afsim_spectral_backward(afsim_spectral *sp, int howmany, const double complex *spec, double *phys);

/* Hot-loop variants: the forward transform without the 1/npoints factor (the caller folds
 * it into its own per-mode loop), and a backward transform that may overwrite spec. */
void afsim_spectral_forward_unscaled(afsim_spectral *sp, int howmany, const double *phys, double complex *spec);
void afsim_spectral_backward_destroy(afsim_spectral *sp, int howmany, double complex *spec, double *phys);

/* ---- grids split over MPI processes (FFTW-MPI slabs of rows; 2D) ---------------------
 * A distributed grid holds the rows [row0, row0 + nrows) of the global grid, in physical
 * space ([Ny][Nx]) and in Fourier space ([Ny][Nx/2+1], not transposed): npoints and nmodes
 * are local counts, every per-mode array describes the local modes. On one process the
 * collective calls below are trivial. */

/* A 2D grid split over the processes of MPI_COMM_WORLD (collective; needs afsim_mpi_start).
 * Same interface as afsim_spectral_create; threads are ignored (one per process). */
afsim_status afsim_spectral_create_distributed(afsim_spectral **sp, const afsim_spectral_opts *o, afsim_error *err);
/* 1 if sp is split over processes. */
int afsim_spectral_distributed(const afsim_spectral *sp);
/* Points of the whole grid (the transforms' normalisation). */
size_t afsim_spectral_ntotal(const afsim_spectral *sp);
/* The rows of the global grid held here (0 and n[1] for one process). */
void afsim_spectral_rows(const afsim_spectral *sp, int *row0, int *nrows);
/* Sum values[0..n) over the processes, in place (collective). */
afsim_status afsim_spectral_allreduce_sum(afsim_spectral *sp, double *values, int n);
/* Agreement on one evaluation of the right-hand side (collective): st is this process's
 * watchdog verdict (with its message in err). Returns the first failing process's status
 * and message on every process, so that all of them stop at the same evaluation; also
 * combines the stop requests (afsim_spectral_set_stop). One process: st. */
afsim_status afsim_spectral_agree(afsim_spectral *sp, afsim_status st, afsim_error *err);
/* Stop requests: *raw is this process's own flag (its signal handler's); when any process's
 * raw flag is set at an agreement, *agreed is set on every process at the same evaluation,
 * so that the driver, which watches *agreed, stops after the same step everywhere. */
void afsim_spectral_set_stop(afsim_spectral *sp, volatile sig_atomic_t *raw, volatile sig_atomic_t *agreed);

/* Memory from fftw_malloc (aligned for SIMD), zero-filled; free with afsim_spectral_dealloc. */
void *afsim_spectral_alloc(size_t bytes);
void afsim_spectral_dealloc(void *p);

/* FFTW planners (our own values: FFTW_MEASURE is 0 in fftw3.h, so a zero-initialised
 * option must not mean it). */
#define AFSIM_PLAN_ESTIMATE 0u
#define AFSIM_PLAN_MEASURE 1u
#define AFSIM_PLAN_PATIENT 2u

/* Translate a planner name ("estimate", "measure", "patient"; NULL: estimate) to an
 * AFSIM_PLAN_* value; AFSIM_PLAN_ESTIMATE if unknown (the config layer validates names). */
unsigned afsim_spectral_planner_flags(const char *name);

/* Name of planner i (the AFSIM_PLAN_* value i), NULL past the last: the allowed values of
 * fftw.planner. */
const char *afsim_spectral_planner_name(int i);

/* The FFTW planner flags of an AFSIM_PLAN_* value. */
unsigned afsim_spectral_fftw_flags(unsigned planner);

/* Import (if the file exists) FFTW wisdom; export after planning. Return 1 on success. */
int afsim_spectral_import_wisdom(const char *path);
int afsim_spectral_export_wisdom(const char *path);

#ifdef __cplusplus
}
#endif
#endif
