/* What every spectral back-end shares: the grid and its per-mode arrays, the public
 * queries, and the transforms, which call the back-end's table (spectral_impl.h). The
 * back-ends: one process (spectral.c) and FFTW-MPI slabs (spectral_mpi.c); neither calls
 * the other. */
#include "afsim/spectral.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "spectral/spectral_impl.h"

void *afsim_spectral_alloc(size_t bytes) {
  void *p = fftw_malloc(bytes ? bytes : 1);
  if (p) memset(p, 0, bytes);
  return p;
}
void afsim_spectral_dealloc(void *p) { fftw_free(p); }

/* The planners by AFSIM_PLAN_* value: THE list of fftw.planner names. */
static const char *const planner_names[] = {"estimate", "measure", "patient"};

const char *afsim_spectral_planner_name(int i) {
  return i >= 0 && i < (int)(sizeof planner_names / sizeof planner_names[0]) ? planner_names[i] : NULL;
}

unsigned afsim_spectral_planner_flags(const char *name) {
  for (int i = 1; name && afsim_spectral_planner_name(i); i++)
    if (strcmp(name, planner_names[i]) == 0) return (unsigned)i;
  return AFSIM_PLAN_ESTIMATE;
}

unsigned afsim_spectral_fftw_flags(unsigned planner) {
  switch (planner) {
    case AFSIM_PLAN_MEASURE: return FFTW_MEASURE;
    case AFSIM_PLAN_PATIENT: return FFTW_PATIENT;
    default: return FFTW_ESTIMATE;
  }
}

void afsim_spectral_free(afsim_spectral *sp) {
  if (!sp) return;
  if (sp->ops && sp->ops->release) sp->ops->release(sp);
  fftw_free(sp->kd[0]);
  fftw_free(sp->kd[1]);
  fftw_free(sp->k2);
  fftw_free(sp->weight);
  fftw_free(sp->keep);
  fftw_free(sp->ix);
  fftw_free(sp->iy);
  free(sp);
}

afsim_status afsim_spectral_new(afsim_spectral **out, const afsim_spectral_opts *o, afsim_error *err) {
  *out = NULL;
  if (o->dim != 1 && o->dim != 2) return afsim_error_set(err, AFSIM_ERR_INPUT, "spectral: dim must be 1 or 2");
  if (o->nx < 2 || o->nx % 2 || (o->dim == 2 && (o->ny < 2 || o->ny % 2)))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "spectral: grid sizes must be even");
  if (o->max_batch < 1 || o->max_batch > AFSIM_MAX_BATCH)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "spectral: batch size must be 1..%d", AFSIM_MAX_BATCH);
  afsim_spectral *sp = calloc(1, sizeof *sp);
  if (!sp) return afsim_error_set(err, AFSIM_ERR_NOMEM, "spectral: out of memory");
  sp->dim = o->dim;
  sp->n[0] = o->nx;
  sp->n[1] = o->dim == 2 ? o->ny : 1;
  sp->len[0] = o->lx;
  sp->len[1] = o->dim == 2 ? o->ly : 1;
  sp->max_batch = o->max_batch;
  *out = sp;
  return AFSIM_OK;
}

afsim_status afsim_spectral_init_grid(afsim_spectral *sp, const afsim_spectral_opts *o, int row0, int nrows,
                                      afsim_error *err) {
  int nxc = sp->n[0] / 2 + 1;
  sp->row0 = row0;
  sp->nrows = nrows;
  sp->ntotal = (size_t)sp->n[0] * sp->n[1];
  sp->npoints = (size_t)sp->n[0] * nrows;
  sp->nmodes = (size_t)nxc * nrows;
  size_t nm = sp->nmodes;
  sp->kd[0] = fftw_malloc(nm * sizeof(double) + 1);
  sp->kd[1] = fftw_malloc(nm * sizeof(double) + 1);
  sp->k2 = fftw_malloc(nm * sizeof(double) + 1);
  sp->weight = fftw_malloc(nm * sizeof(double) + 1);
  sp->keep = fftw_malloc(nm + 1);
  sp->ix = fftw_malloc(nm * sizeof(int) + 1);
  sp->iy = fftw_malloc(nm * sizeof(int) + 1);
  if (!sp->kd[0] || !sp->kd[1] || !sp->k2 || !sp->weight || !sp->keep || !sp->ix || !sp->iy)
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "spectral: out of memory for %zu modes", nm);
  for (int jl = 0; jl < nrows; jl++) {
    int j = row0 + jl;
    int jy = (j <= sp->n[1] / 2) ? j : j - sp->n[1]; /* signed mode number in y */
    double ky = sp->dim == 2 ? 2 * M_PI * jy / sp->len[1] : 0;
    int y_nyquist = sp->dim == 2 && j == sp->n[1] / 2;
    for (int i = 0; i < nxc; i++) {
      size_t m = (size_t)jl * nxc + i;
      double kx = 2 * M_PI * i / sp->len[0];
      int x_nyquist = i == sp->n[0] / 2;
      sp->kd[0][m] = x_nyquist ? 0 : kx;
      sp->kd[1][m] = y_nyquist ? 0 : ky;
      sp->k2[m] = kx * kx + ky * ky;
      sp->weight[m] = (i == 0 || x_nyquist) ? 1 : 2;
      sp->ix[m] = i;
      sp->iy[m] = jy;
      /* 2/3 rule: keep |n| <= N/3 in each direction */
      int keep = 1;
      if (o->dealias) {
        keep = 3 * i <= sp->n[0] && (sp->dim == 1 || 3 * abs(jy) <= sp->n[1]);
      }
      sp->keep[m] = (unsigned char)keep;
    }
  }
  return AFSIM_OK;
}

int afsim_spectral_dim(const afsim_spectral *sp) { return sp->dim; }
size_t afsim_spectral_npoints(const afsim_spectral *sp) { return sp->npoints; }
size_t afsim_spectral_nmodes(const afsim_spectral *sp) { return sp->nmodes; }
int afsim_spectral_n(const afsim_spectral *sp, int d) { return sp->n[d]; }
double afsim_spectral_len(const afsim_spectral *sp, int d) { return sp->len[d]; }
const double *afsim_spectral_kd(const afsim_spectral *sp, int d) { return sp->kd[d]; }
const double *afsim_spectral_k2(const afsim_spectral *sp) { return sp->k2; }
const unsigned char *afsim_spectral_keep(const afsim_spectral *sp) { return sp->keep; }
const double *afsim_spectral_weight(const afsim_spectral *sp) { return sp->weight; }
void afsim_spectral_mode_index(const afsim_spectral *sp, size_t m, int *ix, int *iy) {
  *ix = sp->ix[m];
  *iy = sp->iy[m];
}

int afsim_spectral_distributed(const afsim_spectral *sp) { return sp->ops->distributed; }
size_t afsim_spectral_ntotal(const afsim_spectral *sp) { return sp->ntotal; }
void afsim_spectral_rows(const afsim_spectral *sp, int *row0, int *nrows) {
  *row0 = sp->row0;
  *nrows = sp->nrows;
}

void afsim_spectral_forward(afsim_spectral *sp, int howmany, const double *phys, double complex *spec) {
  sp->ops->forward(sp, howmany, phys, spec, 1);
}

void afsim_spectral_forward_unscaled(afsim_spectral *sp, int howmany, const double *phys, double complex *spec) {
  sp->ops->forward(sp, howmany, phys, spec, 0);
}

void afsim_spectral_backward(afsim_spectral *sp, int howmany, const double complex *spec, double *phys) {
  sp->ops->backward(sp, howmany, spec, phys);
}

void afsim_spectral_backward_destroy(afsim_spectral *sp, int howmany, double complex *spec, double *phys) {
  sp->ops->backward_destroy(sp, howmany, spec, phys);
}

afsim_status afsim_spectral_allreduce_sum(afsim_spectral *sp, double *values, int n) {
  return sp->ops->allreduce_sum ? sp->ops->allreduce_sum(sp, values, n) : AFSIM_OK;
}

afsim_status afsim_spectral_agree(afsim_spectral *sp, afsim_status st, afsim_error *err) {
  return sp->ops->agree ? sp->ops->agree(sp, st, err) : st;
}

void afsim_spectral_set_stop(afsim_spectral *sp, volatile sig_atomic_t *raw, volatile sig_atomic_t *agreed) {
  if (sp->ops->set_stop) sp->ops->set_stop(sp, raw, agreed);
}
