/* The one-process spectral back-end: batched FFTW real transforms, 1D and 2D, planned for
 * every batch size (the grid and the public transforms: spectral_grid.c). */
#include "afsim/spectral.h"

#include <fftw3.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "spectral/spectral_impl.h"

/* FFTW's planner is not re-entrant and fftw_plan_with_nthreads is global: serialise. */
static pthread_mutex_t planner_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_once_t threads_once = PTHREAD_ONCE_INIT;
static int threads_ok = 0;
static void init_threads(void) { threads_ok = fftw_init_threads(); }

int afsim_spectral_import_wisdom(const char *path) {
  /* wisdom carries a hash of the planner's configuration: register the threaded solvers
   * first, as before planning, or FFTW refuses wisdom exported after planning */
  pthread_once(&threads_once, init_threads);
  pthread_mutex_lock(&planner_lock);
  int ok = fftw_import_wisdom_from_filename(path);
  pthread_mutex_unlock(&planner_lock);
  return ok;
}

int afsim_spectral_export_wisdom(const char *path) {
  pthread_mutex_lock(&planner_lock);
  int ok = fftw_export_wisdom_to_filename(path);
  pthread_mutex_unlock(&planner_lock);
  return ok;
}

/* ---- the one-process back-end ---- */

static void serial_release(afsim_spectral *sp) {
  pthread_mutex_lock(&planner_lock);
  for (int b = 0; b <= AFSIM_MAX_BATCH; b++) {
    if (sp->fwd[b]) fftw_destroy_plan(sp->fwd[b]);
    if (sp->bwd[b]) fftw_destroy_plan(sp->bwd[b]);
  }
  pthread_mutex_unlock(&planner_lock);
  fftw_free(sp->scratch);
}

static void serial_forward(afsim_spectral *sp, int howmany, const double *phys, double complex *spec, int scaled) {
  /* out-of-place r2c preserves its input (FFTW manual, 4.3.2 "Planner Flags") */
  fftw_execute_dft_r2c(sp->fwd[howmany], (double *)phys, (fftw_complex *)spec);
  if (!scaled) return;
  double scale = 1.0 / (double)sp->npoints;
  size_t n = (size_t)howmany * sp->nmodes;
  for (size_t m = 0; m < n; m++) spec[m] *= scale;
}

static void serial_backward(afsim_spectral *sp, int howmany, const double complex *spec, double *phys) {
  size_t n = (size_t)howmany * sp->nmodes;
  if (sp->dim == 1) { /* planned with FFTW_PRESERVE_INPUT: spec is only read */
    fftw_execute_dft_c2r(sp->bwd[howmany], (fftw_complex *)spec, phys);
    return;
  }
  memcpy(sp->scratch, spec, n * sizeof *spec);
  fftw_execute_dft_c2r(sp->bwd[howmany], (fftw_complex *)sp->scratch, phys);
}

static void serial_backward_destroy(afsim_spectral *sp, int howmany, double complex *spec, double *phys) {
  fftw_execute_dft_c2r(sp->bwd[howmany], (fftw_complex *)spec, phys);
}

static const afsim_spectral_backend serial_backend = {
    .name = "serial",
    .distributed = 0,
    .forward = serial_forward,
    .backward = serial_backward,
    .backward_destroy = serial_backward_destroy,
    .release = serial_release,
};

afsim_status afsim_spectral_create(afsim_spectral **out, const afsim_spectral_opts *o, afsim_error *err) {
  *out = NULL;
  afsim_spectral *sp;
  afsim_status st = afsim_spectral_new(&sp, o, err);
  if (st != AFSIM_OK) return st;
  sp->ops = &serial_backend;
  st = afsim_spectral_init_grid(sp, o, 0, sp->n[1], err);
  if (st != AFSIM_OK) {
    afsim_spectral_free(sp);
    return st;
  }
  size_t nm = sp->nmodes;
  sp->scratch = fftw_malloc((size_t)o->max_batch * nm * sizeof(double complex));
  /* arrays to plan on; the plans are executed on the caller's arrays (new-array execute),
   * so these are freed once planning is done */
  double *plan_real = fftw_malloc((size_t)o->max_batch * sp->npoints * sizeof(double));
  double complex *plan_cplx = fftw_malloc((size_t)o->max_batch * nm * sizeof(double complex));
  if (!sp->scratch || !plan_real || !plan_cplx) {
    fftw_free(plan_real);
    fftw_free(plan_cplx);
    afsim_spectral_free(sp);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "spectral: out of memory for %zu modes", nm);
  }
  pthread_once(&threads_once, init_threads);
  pthread_mutex_lock(&planner_lock);
  if (threads_ok) fftw_plan_with_nthreads(o->threads > 0 ? o->threads : 1);
  int rank = sp->dim;
  int dims[2] = {sp->n[1], sp->n[0]}; /* FFTW wants the slowest dimension first */
  int *nn = sp->dim == 2 ? dims : &sp->n[0];
  unsigned flags = afsim_spectral_fftw_flags(o->planner);
  /* 1D c2r transforms can keep their input (FFTW manual 4.3.2), which saves copying the
   * state before every backward transform; multi-dimensional c2r cannot */
  unsigned bflags = flags | (sp->dim == 1 ? FFTW_PRESERVE_INPUT : 0);
  int ok = 1;
  for (int b = 1; b <= o->max_batch && ok; b++) {
    sp->fwd[b] = fftw_plan_many_dft_r2c(rank, nn, b, plan_real, NULL, 1, (int)sp->npoints,
                                        (fftw_complex *)plan_cplx, NULL, 1, (int)nm, flags);
    sp->bwd[b] = fftw_plan_many_dft_c2r(rank, nn, b, (fftw_complex *)plan_cplx, NULL, 1, (int)nm,
                                        plan_real, NULL, 1, (int)sp->npoints, bflags);
    ok = sp->fwd[b] && sp->bwd[b];
  }
  if (threads_ok) fftw_plan_with_nthreads(1);
  pthread_mutex_unlock(&planner_lock);
  fftw_free(plan_real);
  fftw_free(plan_cplx);
  if (!ok) {
    afsim_spectral_free(sp);
    return afsim_error_set(err, AFSIM_ERR_RUN, "spectral: FFTW could not make a plan");
  }
  *out = sp;
  return AFSIM_OK;
}

