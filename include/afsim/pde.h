/* afsim/pde.h - the model of Eqs. (7)-(9) (1D) and Sec. 5 (2D) on a periodic grid, as an
 * afsim_system for the steppers: Fourier pseudo-spectral, state u = (A_hat, I_hat).
 *
 *   dA/dt = -div(v A) + lap A + R A (1 - A)
 *   dI/dt = -div(v I) + alpha lap I
 *   v_hat = Pe i k f_hat / (1 + kappa |k|^2)   (kappa = 1 in 1D, 1 + eps in 2D)
 *
 * L (stiff, diagonal) = diffusion: -|k|^2 for A, -alpha |k|^2 for I.
 * N (the rest) = advection, active stress and growth, evaluated pseudo-spectrally with
 * 2 + 1 + dim + (2 dim + 1) real FFTs (7 in 1D), no allocation.
 * N refuses (AFSIM_ERR_RUN) states where any A, I is non-finite or the saturating stress
 * is singular (A + AS <= 0 or I + IS <= 0): the watchdog costs one comparison per point. */
#ifndef AFSIM_PDE_H
#define AFSIM_PDE_H

#include <complex.h>
#include <stddef.h>

#include "afsim/config.h"
#include "afsim/spectral.h"
#include "afsim/stepper.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct afsim_pde afsim_pde;

/* Optional extra source terms in physical space (manufactured solutions in tests):
 * fill gA, gI (npoints each) at time t; x and y are the grid coordinates (y NULL in 1D). */
typedef void (*afsim_forcing_fn)(void *ctx, double t, size_t npoints, const double *x, const double *y,
                                 double *gA, double *gI);

/* What the model needs: its parameters, the grid and how transforms are planned. */
typedef struct afsim_pde_opts {
  afsim_model_params model; /* Eqs. (7)-(9); eps (2D) gives kappa = 1 + eps */
  afsim_spectral_opts grid; /* dim, nx, ny, lx, ly (ny, ly ignored in 1D), dealias, planner, threads
                               (FFTW and the pointwise loops, 2D); max_batch is set by the model */
  const char *wisdom;       /* FFTW wisdom file imported before planning and exported after (NULL, "": none) */
} afsim_pde_opts;

/* Build grid, plans and work arrays. */
afsim_status afsim_pde_new(afsim_pde **pde, const afsim_pde_opts *opts, afsim_error *err);

/* The run layer's adapters (src/core/pde_config.c, which knows the configuration): the
 * options of a finalized config ([model], [domain], [fftw]; opts->wisdom points into cfg),
 * and afsim_pde_new of them. */
void afsim_pde_opts_from_config(const afsim_config *cfg, afsim_pde_opts *opts);
afsim_status afsim_pde_create(afsim_pde **pde, const afsim_config *cfg, afsim_error *err);
void afsim_pde_free(afsim_pde *pde);

/* The system du/dt = L u + N(u) for the steppers. rhs_count counts evaluations of N. */
const afsim_system *afsim_pde_system(afsim_pde *pde);

size_t afsim_pde_state_len(const afsim_pde *pde);   /* doubles in u: 4 nmodes */
size_t afsim_pde_npoints(const afsim_pde *pde);
afsim_spectral *afsim_pde_spectral(afsim_pde *pde);
const afsim_model_params *afsim_pde_model(const afsim_pde *pde);
/* Grid coordinates: x (npoints, x_j = j Lx / Nx repeated per row in 2D), y (NULL in 1D). */
const double *afsim_pde_x(const afsim_pde *pde);
const double *afsim_pde_y(const afsim_pde *pde);

/* State <-> fields (A, I: npoints each). Not re-entrant with N on the same pde. */
void afsim_pde_to_physical(afsim_pde *pde, const double *u, double *A, double *Iv);
void afsim_pde_from_physical(afsim_pde *pde, const double *A, const double *Iv, double *u);

/* Velocity (dim * npoints: u then v in 2D) of the state u. */
void afsim_pde_velocity(afsim_pde *pde, const double *u, double *vel);

/* Spatial mean of A (field 0) or I (field 1): the k = 0 coefficient. */
double afsim_pde_mean(const afsim_pde *pde, const double *u, int field);

/* Fraction of the spectral energy (A and I, perturbation about the mean) in the top
 * third of the resolved wavenumbers: the resolution monitor's measure. */
double afsim_pde_tail_fraction(const afsim_pde *pde, const double *u);

void afsim_pde_set_forcing(afsim_pde *pde, afsim_forcing_fn fn, void *ctx);

/* Directions of the state that carry no dynamics (mask 0, else 1; len doubles): the
 * imaginary parts of the self-conjugate coefficients (k = 0 and the Nyquist modes), which
 * are zero for real fields, and the mean of I, which is conserved. A Lyapunov twin kept off
 * them measures the largest exponent, not the neutral 0 of the conservation law. */
void afsim_pde_neutral_mask(const afsim_pde *pde, double *mask);

/* Benchmark aid: run exactly the transforms one evaluation of N performs, on the same
 * buffers and plans, without the pointwise and per-mode work (u as for N). The ratio of
 * the cost of N to the cost of this is the overhead of everything that is not an FFT. */
void afsim_pde_transforms_only(afsim_pde *pde, const double *u);

/* ---- resolution watch and grid transfer (domain.refine = auto, docs/numerics.md) ---- */

/* Spectral tail fractions of A (f = 0) and I (f = 1), the energy of the perturbation
 * about the mean: tail[f][d] beyond 2/3 of the resolved range in direction d (0 = x,
 * 1 = y; the resolution monitor's measure), coarse[f][d] beyond 1/3 (what the tail
 * would be on a grid half as fine in d). One pass over the modes, no transform. */
typedef struct afsim_tail {
  double tail[2][2];
  double coarse[2][2];
} afsim_tail;
void afsim_pde_watch_tail(const afsim_pde *pde, const double *u, afsim_tail *out);
/* The same in two parts, for a distributed grid whose processes each hold some of the modes:
 * the energy sums of the modes held here (sums of every process add up to the whole grid's),
 * then the fractions of those sums (afsim_pde_watch_tail of one grid is the two in turn). */
#define AFSIM_WATCH_SUMS 12
void afsim_pde_watch_sums(const afsim_pde *pde, const double *u, double sums[AFSIM_WATCH_SUMS]);
void afsim_pde_watch_tail_of_sums(const double sums[AFSIM_WATCH_SUMS], afsim_tail *out);

/* Minima of A and I over the grid at the last evaluation of N, if that evaluation was
 * of the state at address u (returns 1; adaptive Dormand-Prince evaluates N at every
 * accepted state, FSAL); else returns 0 and leaves minA, minI alone. */
int afsim_pde_watch_mins(const afsim_pde *pde, const double *u, double *minA, double *minI);
/* Forget the last evaluation (before a new integration reuses buffers). */
void afsim_pde_watch_reset(afsim_pde *pde);

/* Minima of A and I of state u and where they are (point indices jA, jI; may be NULL):
 * one backward transform of the two fields. Not re-entrant with N on the same pde. */
void afsim_pde_minima(afsim_pde *pde, const double *u, double *minA, size_t *jA, double *minI, size_t *jI);

/* State u of grid `from` on grid `to` (same model and box; serial grids): onto a grid
 * that is a multiple of `from` in each direction by exact spectral zero-padding (the
 * Nyquist coefficient split evenly between +k and -k), onto a grid that divides it by
 * taking the point values at the coarse points (exact values, positivity kept). A grid
 * finer in one direction and coarser in the other is AFSIM_ERR_INPUT. scratch: room for
 * 2 npoints(from) + 2 npoints(to) doubles (used when coarsening). */
afsim_status afsim_pde_transfer(afsim_pde *from, const double *u, afsim_pde *to, double *v, double *scratch,
                                afsim_error *err);

#ifdef __cplusplus
}
#endif
#endif
