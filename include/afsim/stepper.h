/* afsim/stepper.h - one time step of one method, for systems  du/dt = L u + N(t, u).
 *
 * The problem (afsim_system) is separate from the integrator (SUNDIALS style): L is a
 * diagonal, stiff, linear operator given as one real number per unknown (diffusion in
 * Fourier space, -k^2), N is the non-stiff rest, evaluated by a callback. The state is
 * an array of doubles; a complex Fourier coefficient is two consecutive doubles with the
 * same entry of L. The same interface serves the 1D and 2D PDEs, the Galerkin models
 * and plain ODEs (L = NULL) such as the Lorenz system.
 *
 * Each method is one file in src/time/ that fills one afsim_stepper_type (GSL style);
 * the registry (src/time/stepper.c) is the one list of names. */
#ifndef AFSIM_STEPPER_H
#define AFSIM_STEPPER_H

#include <stddef.h>

#include "afsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Non-stiff part: write N(t, u) into nu (length dim). Return AFSIM_OK, or
 * AFSIM_ERR_RUN with a message when u is outside the model's domain (non-finite values,
 * singular stress); an adaptive integrator then retries with a smaller step. */
typedef afsim_status (*afsim_nonlinear_fn)(void *ctx, double t, const double *u, double *nu, afsim_error *err);

typedef struct afsim_system {
  size_t dim;                  /* number of real unknowns */
  const double *lin;           /* diagonal of L (length dim), or NULL for L = 0 */
  afsim_nonlinear_fn nonlinear;
  void *ctx;
  unsigned long *rhs_count;    /* if not NULL, incremented per evaluation of N */
  /* Distributed systems (MPI): sum values[0..n-1] over all ranks in place, so that error
   * norms are global. NULL for a system held by one process. */
  afsim_status (*allreduce_sum)(void *ctx, double *values, int n);
} afsim_system;

/* Evaluate N through the system, counting. */
afsim_status afsim_system_eval(const afsim_system *sys, double t, const double *u, double *nu, afsim_error *err);

/* Arguments of one step from (t, u) to (t + h, u_new). */
typedef struct afsim_step_io {
  const double *u;   /* state at t (not modified) */
  const double *nu;  /* N(t, u) if the caller knows it (FSAL), else NULL */
  double *u_new;     /* receives the state at t + h */
  double *nu_new;    /* if the method evaluates N(t+h, u_new) anyway (FSAL), it stores it here */
  int nu_new_valid;  /* set to 1 by the method when nu_new was filled */
  double *err_est;   /* embedded methods: local error estimate per unknown (may be NULL) */
} afsim_step_io;

typedef struct afsim_stepper_type {
  const char *name;        /* the name users write: time.scheme = NAME */
  const char *summary;     /* one line for --help */
  const char *reference;   /* where the method comes from */
  int order;               /* order of the solution */
  int embedded_order;      /* order of the error estimate; 0 for fixed-step methods */
  double default_dt;       /* time.dt when the user gives none */
  /* The method's coefficients, passed to alloc and apply: one engine serves many tables
   * (src/time/lawson_rk.c: each scheme is its Butcher table). NULL when unused. */
  const void *data;
  /* Make the method's state for sys (work vectors; nothing is allocated by apply). */
  afsim_status (*alloc)(void **state, const void *data, const afsim_system *sys, afsim_error *err);
  /* One step. Coefficients that depend on h are computed when h changes and cached.
   * On failure io->u_new is unspecified and the caller keeps io->u. */
  afsim_status (*apply)(void *state, const void *data, const afsim_system *sys, double t, double h,
                        afsim_step_io *io, afsim_error *err);
  void (*free)(void *state);
} afsim_stepper_type;

/* The registered methods. */
extern const afsim_stepper_type afsim_stepper_imex_euler;  /* "imex-euler" */
extern const afsim_stepper_type afsim_stepper_etdrk4;      /* "etdrk4" */
extern const afsim_stepper_type afsim_stepper_lawson_dp54; /* "adaptive" */
extern const afsim_stepper_type afsim_stepper_lawson_rk4;  /* "lawson-rk4": classical RK4 on the integrating-factor form */
extern const afsim_stepper_type afsim_stepper_lawson_bs32; /* "lawson-bs32": Bogacki-Shampine 3(2), adaptive */

/* Look up a method by name (also accepts aliases listed in --help); NULL if unknown. */
const afsim_stepper_type *afsim_stepper_lookup(const char *name);

/* Number of registered methods and method i, for listings. */
int afsim_stepper_count(void);
const afsim_stepper_type *afsim_stepper_at(int i);

/* Comma-separated names; caller frees. */
char *afsim_stepper_names(void);

/* phi-functions of exponential integrators, phi_0(z) = e^z, phi_{j+1}(z) = (phi_j(z) - 1/j!)/z,
 * for real z, accurate to a few ulps for all z (Taylor series near 0, no cancellation).
 * Fills phi[0..jmax], jmax <= 4. */
void afsim_phi_functions(double z, int jmax, double *phi);

#ifdef __cplusplus
}
#endif
#endif
