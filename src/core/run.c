/* One simulation: configuration -> initial state -> driver -> run file and figure. */
#include "afsim/run.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/io.h"
#include "afsim/lyapunov.h"
#include "afsim/run_stats.h"
#include "afsim/plot.h"
#include "afsim/preflight.h"
#include "core/run_mpi.h"

/* Threshold of the resolution monitor: energy fraction in the top third of the spectrum. */
#define RESOLUTION_WARN_FRACTION 1e-6
/* Checkpoints (exact-resume state) are written at most this often (wall seconds). */
#define CHECKPOINT_INTERVAL_S 2.0

/* domain.refine = auto (docs/numerics.md, "Adaptive resolution"): a state with A or I below
 * -REFINE_NEG_TOL counts as unresolved (the equations keep both >= 0) unless the grid is
 * already fine for it (the tail the coarser grid would have below COARSEN_FACTOR refine_tol:
 * then the negative value is the time error of a field depleted to ~0, which a finer grid
 * does not change, and the watch records it in solver_A_min / solver_I_min); a direction is
 * coarsened when the tail its coarser grid would have stays below COARSEN_FACTOR refine_tol
 * for COARSEN_HOLD time units and COARSEN_STEPS accepted steps (the hold doubles after a
 * coarsening that had to be undone); fixed-step schemes check positivity every
 * FIXED_CHECK_EVERY steps and at every sample (adaptive Dormand-Prince: every step, free). */
#define REFINE_NEG_TOL AFSIM_NEGATIVE_TOL
#define COARSEN_FACTOR 1e-2
#define COARSEN_HOLD 20.0
#define COARSEN_STEPS 20
#define FIXED_CHECK_EVERY 8
#define GOOD_EVERY 4
#define MAX_GRIDS 32

typedef struct grid_entry {
  afsim_pde *pde;
  int nx, ny;
} grid_entry;

enum { EVENT_NONE, EVENT_REFINE, EVENT_COARSEN };

typedef struct run_ctx {
  const afsim_config *cfg;
  const afsim_run_opts *opts;
  afsim_run_result *res;
  afsim_pde *pde;
  afsim_runfile *rf;
  size_t np, len;
  double *A, *Iv;
  double *vel, *velo; /* velocity at the sample on the solver's and the output grid, when the file stores it (output.fields) */
  double I_mass0;
  int have_mass0;
  int warned;
  double last_ckpt_wall;
  /* the state at the last sample, so the final checkpoint sits on a sample time */
  double *u_last, t_last, h_last;
  long last_index;
  /* adaptive resolution (refine = auto): the grids used so far (plans kept), the current
   * one, the last state that passed the watch, the record of grid changes */
  int refine;
  int dim, nx0, ny0, nx_max, ny_max, nx_out, ny_out;
  size_t np_max, len_max, np_out;
  grid_entry grids[MAX_GRIDS];
  int ngrids, nx, ny;
  double *good, t_good, h_good;
  size_t good_cap;                   /* doubles good holds */
  afsim_dist_run *dist;              /* a distributed run's grids (NULL: one process) */
  int good_valid, since_check, since_good;
  int neg_only, neg_off;             /* the event was a negative value only; such events ignored */
  int event_sampling;                /* the event came at a sample time (its sample not yet taken) */
  int event, event_dir;
  char event_why[512];
  double calm_since[2], hold, t_last_coarsen;
  unsigned long steps_since_change;
  size_t rec_n, rec_cap;
  double *rec_t;
  int *rec_nx, *rec_ny;
  int n_refine, n_coarsen, nx_used, ny_used, nmax_stop;
  double watch_tail_max, watch_A_min, watch_I_min, I_min;
  double *scratch, *ckbuf, *Ao, *Io; /* transfers (scratch, ckbuf); output grid */
  int nx_last, ny_last;              /* grid of u_last */
  /* Lyapunov twin */
  double *twin, *twin_mask;
  afsim_lyapunov_acc lyap;
  const afsim_stepper_type *stepper;
  afsim_system twin_sys;
  afsim_evolve *twin_ev; /* the twin's integrator: made once per grid, kept between samples */
  unsigned long twin_rhs;
  double t_prev;
  int have_prev;
} run_ctx;


/* A warning through the caller's callback (opts.warning; none: nothing). */
static void warn(const run_ctx *c, const char *fmt, ...) {
  if (!c->opts->warning) return;
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  c->opts->warning(c->opts->ctx, msg);
}

static const char *cure(const afsim_config *cfg) {
  if (strcmp(cfg->domain.refine, "auto") == 0 && cfg->domain.dim == 1)
    return "likely cures: raise domain.N_max, set domain.dealias = 2/3, or lower time.rtol";
  const afsim_stepper_type *s = afsim_stepper_lookup(cfg->time.scheme);
  int two_d = cfg->domain.dim == 2; /* the grid keys are Nx, Ny there */
  if (s && s->embedded_order > 0)
    return two_d ? "likely cures: increase domain.Nx and domain.Ny, set domain.dealias = 2/3, or lower time.rtol"
                 : "likely cures: increase domain.N, set domain.dealias = 2/3, or lower time.rtol";
  return two_d ? "likely cures: lower time.dt, increase domain.Nx and domain.Ny, or set domain.dealias = 2/3"
               : "likely cures: lower time.dt, increase domain.N, or set domain.dealias = 2/3";
}

static afsim_status write_checkpoint(run_ctx *c, double t, long sample_index, const double *u, int nx, int ny,
                                     const afsim_stats *st, afsim_error *err) {
  size_t len = 4 * (size_t)(nx / 2 + 1) * (size_t)ny;
  if (c->refine) afsim_runfile_set_checkpoint_grid(c->rf, nx, ny);
  /* on a grid coarser than the finest: its values, then zeros (written only as needed) */
  afsim_checkpoint ck = {.len = c->len_max, .u = (double *)u, .t = t,
                         .step_index = llround(t / c->cfg->time.dt), .sample_count = sample_index + 1,
                         .h = st->h_next, .used = len < c->len_max ? len : 0};
  c->last_ckpt_wall = afsim_wall_time();
  return afsim_runfile_checkpoint(c->rf, &ck, err);
}

/* The twin's integrator for the current grid (c->twin_sys): made at the start and again
 * when the grid changes, so that the samples in between reuse its exponentials and step. */
static afsim_status make_twin_integrator(run_ctx *c, afsim_error *err) {
  afsim_evolve_free(c->twin_ev);
  c->twin_ev = NULL;
  return afsim_evolve_alloc(&c->twin_ev, c->stepper, &c->twin_sys, err);
}

/* The twin's buffers, accumulator and integrator (--lyapunov); freed by free_twin. */
static afsim_status start_twin(run_ctx *c, afsim_error *err) {
  c->twin = malloc(c->len_max * sizeof(double));
  c->twin_mask = malloc(c->len_max * sizeof(double));
  if (!c->twin || !c->twin_mask) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  afsim_lyapunov_start(&c->lyap, c->opts->lyapunov_d0 > 0 ? c->opts->lyapunov_d0 : 1e-8);
  afsim_pde_neutral_mask(c->pde, c->twin_mask); /* keep the twin off the conserved mean of I */
  c->twin_sys = *afsim_pde_system(c->pde);
  c->twin_sys.rhs_count = &c->twin_rhs; /* the run's statistics count the main trajectory only */
  return make_twin_integrator(c, err);
}

static void free_twin(run_ctx *c) {
  free(c->twin);
  free(c->twin_mask);
  afsim_evolve_free(c->twin_ev);
}

/* The twin from one sample to the next, continuing with the step size and controller
 * memory of the previous interval (its state was renormalised: N is evaluated afresh). */
static afsim_status advance_twin(run_ctx *c, double t0, double t1, afsim_error *err) {
  afsim_driver_opts o = {.stepper = c->stepper, .t0 = t0, .T = t1, .dt = c->cfg->time.dt,
                         .every = t1 - t0, .rtol = c->cfg->time.rtol, .atol = c->cfg->time.atol,
                         .step_index0 = llround(t0 / c->cfg->time.dt)};
  afsim_stats st;
  return afsim_integrate_evolve(c->twin_ev, &c->twin_sys, c->twin, &o, NULL, &st, NULL, err);
}

/* At a sample: the twin to t, its separation measured and renormalised (the first sample
 * places it at distance d0). */
static afsim_status twin_on_sample(run_ctx *c, double t, const double *u, afsim_error *err) {
  if (c->have_prev && t > c->t_prev) {
    if (advance_twin(c, c->t_prev, t, err) != AFSIM_OK) {
      afsim_error e = *err;
      return afsim_error_set(err, AFSIM_ERR_RUN, "Lyapunov twin trajectory: %s", e.msg);
    }
    int accumulate = c->t_prev >= c->opts->lyapunov_transient;
    afsim_lyapunov_renormalize_masked(&c->lyap, c->len, u, c->twin_mask, c->twin, t - c->t_prev, accumulate);
  } else if (!c->have_prev) {
    afsim_lyapunov_perturb_masked(&c->lyap, c->len, u, c->twin_mask, c->twin);
  }
  c->t_prev = t;
  c->have_prev = 1;
  return AFSIM_OK;
}

static afsim_status on_sample(void *ctx, double t, long sample_index, const double *u, const afsim_stats *st,
                              afsim_error *err) {
  run_ctx *c = ctx;
  afsim_status rc;
  afsim_pde_to_physical(c->pde, u, c->A, c->Iv);
  for (size_t j = 0; j < c->np; j++)
    if (!isfinite(c->A[j]) || !isfinite(c->Iv[j]))
      return afsim_error_set(err, AFSIM_ERR_RUN, "t = %.6g: %s is not finite at grid point %zu", t,
                             isfinite(c->A[j]) ? "I" : "A", j);
  if (c->Ao != c->A) {
    /* the solver's own values at the output points (the output grid is a subset) */
    int sx = c->nx / c->nx_out, sy = c->ny / c->ny_out;
    for (int j = 0; j < c->ny_out; j++)
      for (int i = 0; i < c->nx_out; i++) {
        size_t src = (size_t)j * sy * c->nx + (size_t)i * sx, dst = (size_t)j * c->nx_out + i;
        c->Ao[dst] = c->A[src];
        c->Io[dst] = c->Iv[src];
      }
  }
  for (size_t j = 0; j < c->np_out; j++) {
    if (c->Ao[j] < c->res->A_min) c->res->A_min = c->Ao[j];
    if (c->Ao[j] > c->res->A_max) c->res->A_max = c->Ao[j];
    if (c->Io[j] < c->I_min) c->I_min = c->Io[j];
  }
  double mass = afsim_pde_mean(c->pde, u, 1);
  if (!c->have_mass0) {
    c->I_mass0 = mass;
    c->have_mass0 = 1;
  }
  c->res->I_mass_drift = c->I_mass0 != 0 ? (mass - c->I_mass0) / c->I_mass0 : 0;
  double tail = afsim_pde_tail_fraction(c->pde, u);
  if (tail > c->res->tail_fraction_max) c->res->tail_fraction_max = tail;
  if (tail > RESOLUTION_WARN_FRACTION && !c->warned && !c->refine) {
    c->warned = 1;
    warn(c,
         "t = %.6g: %.2g of the spectral energy is in the top third of the wavenumbers (threshold %g): "
         "the grid may be too coarse; increase %s%s",
         t, tail, RESOLUTION_WARN_FRACTION, c->cfg->domain.dim == 2 ? "domain.Nx and domain.Ny" : "domain.N",
         c->cfg->domain.dealias ? "" : " or set domain.dealias = 2/3");
  }
  if (c->rf) {
    const double *vout = NULL;
    if (c->vel) {
      afsim_pde_velocity(c->pde, u, c->vel); /* Eq. (9): v_hat = Pe i k f_hat / (1 + k^2), solver's grid */
      vout = c->vel;
      if (c->np != c->np_out) {
        /* the solver's own values at the output points, as for A and I */
        int sx = c->nx / c->nx_out, sy = c->ny / c->ny_out;
        for (int d = 0; d < c->dim; d++)
          for (int j = 0; j < c->ny_out; j++)
            for (int i = 0; i < c->nx_out; i++)
              c->velo[(size_t)d * c->np_out + (size_t)j * c->nx_out + i] =
                  c->vel[(size_t)d * c->np + (size_t)j * sy * c->nx + (size_t)i * sx];
        vout = c->velo;
      }
    }
    if ((rc = afsim_runfile_append_velocity(c->rf, t, c->Ao, c->Io, vout, err)) != AFSIM_OK) return rc;
    if (afsim_wall_time() - c->last_ckpt_wall >= CHECKPOINT_INTERVAL_S || sample_index == 0)
      if ((rc = write_checkpoint(c, t, sample_index, u, c->nx, c->ny, st, err)) != AFSIM_OK) return rc;
  }
  if (c->opts->on_sample &&
      (rc = c->opts->on_sample(c->opts->sample_ctx, t, c->Ao, c->Io, c->np_out, err)) != AFSIM_OK)
    return rc;
  if (c->twin && (rc = twin_on_sample(c, t, u, err)) != AFSIM_OK) return rc;
  c->res->samples = sample_index + 1;
  memcpy(c->u_last, u, c->len * sizeof(double));
  c->nx_last = c->nx;
  c->ny_last = c->ny;
  c->t_last = t;
  c->h_last = st->h_next;
  c->last_index = sample_index;
  return AFSIM_OK;
}

static void on_progress(void *ctx, double t, double T, const afsim_stats *st) {
  run_ctx *c = ctx;
  if (c->opts->progress) c->opts->progress(c->opts->ctx, t, T, st);
}

/* ---- adaptive resolution (domain.refine = auto) ---- */

/* The pde of grid nx x ny: made once per grid size and kept (coarsening back is free). */
static afsim_status get_grid(run_ctx *c, int nx, int ny, afsim_pde **out, afsim_error *err) {
  for (int i = 0; i < c->ngrids; i++)
    if (c->grids[i].nx == nx && c->grids[i].ny == ny) {
      *out = c->grids[i].pde;
      return AFSIM_OK;
    }
  if (c->ngrids == MAX_GRIDS) return afsim_error_set(err, AFSIM_ERR_RUN, "refine: more than %d grids", MAX_GRIDS);
  afsim_config g = *c->cfg;
  if (c->dim == 2) {
    g.domain.Nx = nx;
    g.domain.Ny = ny;
  } else {
    g.domain.N = nx;
  }
  afsim_status rc = afsim_pde_create(out, &g, err);
  if (rc != AFSIM_OK) return rc;
  c->grids[c->ngrids++] = (grid_entry){*out, nx, ny};
  return AFSIM_OK;
}

static afsim_status record_grid(run_ctx *c, double t, afsim_error *err) {
  if (c->rec_n == c->rec_cap) {
    size_t cap = c->rec_cap ? 2 * c->rec_cap : 16;
    double *rt = realloc(c->rec_t, cap * sizeof *rt);
    if (rt) c->rec_t = rt;
    int *rx = realloc(c->rec_nx, cap * sizeof *rx);
    if (rx) c->rec_nx = rx;
    int *ry = realloc(c->rec_ny, cap * sizeof *ry);
    if (ry) c->rec_ny = ry;
    if (!rt || !rx || !ry) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
    c->rec_cap = cap;
  }
  c->rec_t[c->rec_n] = t;
  c->rec_nx[c->rec_n] = c->nx;
  c->rec_ny[c->rec_n] = c->ny;
  c->rec_n++;
  if (c->nx > c->nx_used) c->nx_used = c->nx;
  if (c->ny > c->ny_used) c->ny_used = c->ny;
  return AFSIM_OK;
}

/* The pde the solver steps on: the current grid's, or this process's slab of it (MPI; its
 * one-process twin c->pde, on process 0 only, serves the samples and the transfers). */
static afsim_pde *stepping(const run_ctx *c) { return c->dist ? afsim_dist_run_pde(c->dist) : c->pde; }
static size_t step_len(const run_ctx *c) { return c->dist ? afsim_pde_state_len(stepping(c)) : c->len; }

/* The watch's tails of the whole grid (distributed: the processes' sums added, collective). */
static void watch_tail(const run_ctx *c, const afsim_pde *p, const double *u, afsim_tail *tl) {
  if (!c->dist) {
    afsim_pde_watch_tail(p, u, tl);
    return;
  }
  double sums[AFSIM_WATCH_SUMS];
  afsim_pde_watch_sums(p, u, sums);
  afsim_dist_sum(sums, AFSIM_WATCH_SUMS);
  afsim_pde_watch_tail_of_sums(sums, tl);
}

static void keep_good(run_ctx *c, const double *u, double t, double h) {
  memcpy(c->good, u, step_len(c) * sizeof(double));
  c->t_good = t;
  c->h_good = h;
  c->good_valid = 1;
}

/* The watch, after every accepted step: the spectral tails of A and I (one pass over the
 * modes) and their minima (from the last evaluation of N when it was of this state, else a
 * transform every FIXED_CHECK_EVERY steps and at samples). Asks for a finer grid (stopping
 * the driver with the event set) when a tail exceeds refine_tol or A or I < -REFINE_NEG_TOL,
 * a coarser one after a long calm. */
static afsim_status on_step(void *ctx, double t, const double *u, int sampling, const afsim_stats *st,
                            afsim_error *err) {
  (void)err;
  run_ctx *c = ctx;
  afsim_pde *p = stepping(c);
  const double tol = c->cfg->domain.refine_tol;
  afsim_tail tl;
  watch_tail(c, p, u, &tl);
  double tail[2] = {fmax(tl.tail[0][0], tl.tail[1][0]), fmax(tl.tail[0][1], tl.tail[1][1])};
  double coarse[2] = {fmax(tl.coarse[0][0], tl.coarse[1][0]), fmax(tl.coarse[0][1], tl.coarse[1][1])};
  double mA = 0, mI = 0, xA = 0, xI = 0;
  int have = afsim_pde_watch_mins(p, u, &mA, &mI), located = 0;
  if (!have && (sampling || ++c->since_check >= FIXED_CHECK_EVERY)) {
    size_t jA = 0, jI = 0;
    afsim_pde_minima(p, u, &mA, &jA, &mI, &jI);
    if (afsim_pde_npoints(p)) {
      xA = afsim_pde_x(p)[jA];
      xI = afsim_pde_x(p)[jI];
    }
    have = located = 1;
    c->since_check = 0;
  }
  if (have && c->dist) { /* the whole grid's minima (every process has the same `have`) */
    double v[2] = {mA, mI}, w[2] = {xA, xI};
    afsim_dist_min_at(v, w, 2);
    mA = v[0], mI = v[1], xA = w[0], xI = w[1];
  }
  int bad = (tail[0] > tol) | (c->dim == 2 && tail[1] > tol) << 1;
  int neg = have && !c->neg_off && !(mA >= -REFINE_NEG_TOL && mI >= -REFINE_NEG_TOL) &&
            (!isfinite(mA) || !isfinite(mI) || fmax(coarse[0], coarse[1]) >= COARSEN_FACTOR * tol);
  if (bad || neg) {
    c->neg_only = !bad;
    if (!bad) bad = c->dim == 2 && tail[1] > tail[0] ? 2 : 1;
    c->event = EVENT_REFINE;
    c->event_dir = bad;
    if (neg) {
      int isA = !(mA >= -REFINE_NEG_TOL);
      int n = snprintf(c->event_why, sizeof c->event_why, "t = %.6g: %s = %.3g < 0", t, isA ? "A" : "I",
                       isA ? mA : mI);
      if (located && n > 0 && (size_t)n < sizeof c->event_why)
        snprintf(c->event_why + n, sizeof c->event_why - (size_t)n, " at x = %.6g", isA ? xA : xI);
    } else {
      snprintf(c->event_why, sizeof c->event_why, "t = %.6g: spectral tail %.3g > domain.refine_tol = %g", t,
               fmax(tail[0], tail[1]), tol);
    }
    return AFSIM_INTERRUPTED;
  }
  if (fmax(tail[0], tail[1]) > c->watch_tail_max) c->watch_tail_max = fmax(tail[0], tail[1]);
  if (have) {
    if (mA < c->watch_A_min) c->watch_A_min = mA;
    if (mI < c->watch_I_min) c->watch_I_min = mI;
    /* the state to go back to: every GOOD_EVERY checked steps and at samples (a copy per step
     * would cost a few per cent of a step) */
    if (sampling || located || ++c->since_good >= GOOD_EVERY) {
      keep_good(c, u, t, st->h_next);
      c->since_good = 0;
    }
  }
  c->steps_since_change++;
  int n[2] = {c->nx, c->ny}, n0[2] = {c->nx0, c->ny0};
  for (int d = 0; d < c->dim; d++) {
    if (n[d] <= n0[d] || coarse[d] >= COARSEN_FACTOR * tol) c->calm_since[d] = INFINITY;
    else if (c->calm_since[d] == INFINITY) c->calm_since[d] = t;
    if (have && t < c->cfg->time.T && n[d] > n0[d] && c->steps_since_change >= COARSEN_STEPS &&
        t - c->calm_since[d] >= c->hold) {
      c->event_sampling = sampling;
      c->event = EVENT_COARSEN;
      c->event_dir = 1 << d;
      return AFSIM_INTERRUPTED;
    }
  }
  return AFSIM_OK;
}

/* Where the field of u (grid p) is steepest: x (and y) of max |grad f| over A and I, and the
 * width range(f) / max |df/dx_d| of that structure (the scale a grid must resolve). */
static void steepest(run_ctx *c, afsim_pde *p, const double *u, double *xw, double *yw, double *width,
                     int *field) {
  afsim_spectral *sp = afsim_pde_spectral(p);
  size_t nm = afsim_spectral_nmodes(sp), np = afsim_pde_npoints(p);
  double complex *dh = (double complex *)c->scratch;
  double *df = c->scratch + 2 * nm, *f = df + np;
  *width = INFINITY;
  *xw = *yw = 0;
  *field = 0;
  for (int fi = 0; fi < 2; fi++) {
    const double complex *uh = (const double complex *)u + (size_t)fi * nm;
    afsim_spectral_backward(sp, 1, uh, f);
    double lo = f[0], hi = f[0];
    for (size_t j = 1; j < np; j++) {
      lo = fmin(lo, f[j]);
      hi = fmax(hi, f[j]);
    }
    for (int d = 0; d < c->dim; d++) {
      const double *kd = afsim_spectral_kd(sp, d);
      for (size_t m = 0; m < nm; m++) dh[m] = I * kd[m] * uh[m];
      afsim_spectral_backward(sp, 1, dh, df);
      size_t jm = 0;
      for (size_t j = 1; j < np; j++)
        if (fabs(df[j]) > fabs(df[jm])) jm = j;
      double w = fabs(df[jm]) > 0 ? (hi - lo) / fabs(df[jm]) : INFINITY;
      if (w < *width) {
        *width = w;
        *xw = afsim_pde_x(p)[jm];
        *yw = c->dim == 2 ? afsim_pde_y(p)[jm] : 0;
        *field = fi;
      }
    }
  }
}

/* The grid of the stepping state has changed: room for the state to go back to. */
static afsim_status fit_good(run_ctx *c, afsim_error *err) {
  size_t n = step_len(c);
  if (n <= c->good_cap) return AFSIM_OK;
  double *g = realloc(c->good, n * sizeof(double));
  if (!g) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  c->good = g;
  c->good_cap = n;
  return AFSIM_OK;
}

/* switch_grid of a distributed run (collective): src (this process's slab) gathered on
 * process 0, which transfers it as a one-process run does (u: its global buffer; NULL on the
 * others), then scattered on the new distributed grid. */
static afsim_status switch_grid_dist(run_ctx *c, const double *src, int nx, int ny, double t, double *u,
                                     afsim_error *err) {
  afsim_dist_run_gather_from(c->dist, src, u);
  afsim_pde *to = NULL;
  afsim_error e;
  afsim_error_clear(&e);
  afsim_status rc = AFSIM_OK;
  if (c->pde && (rc = get_grid(c, nx, ny, &to, &e)) == AFSIM_OK)
    rc = afsim_pde_transfer(c->pde, u, to, c->ckbuf, c->scratch, &e);
  afsim_status grc = afsim_dist_run_regrid(c->dist, nx, ny, rc == AFSIM_OK, err);
  if (rc != AFSIM_OK) {
    *err = e;
    return rc;
  }
  if (grc != AFSIM_OK) return grc;
  afsim_dist_run_scatter(c->dist, to ? c->ckbuf : NULL);
  if (to) {
    c->pde = to;
    c->np = afsim_pde_npoints(to);
    c->len = afsim_pde_state_len(to);
  }
  c->nx = nx;
  c->ny = ny;
  c->steps_since_change = 0;
  c->calm_since[0] = c->calm_since[1] = INFINITY;
  if ((rc = fit_good(c, err)) != AFSIM_OK) return rc;
  return record_grid(c, t, err);
}

/* Put the state src (grid of c->pde) on grid nx x ny into u and make it current. */
static afsim_status switch_grid(run_ctx *c, const double *src, int nx, int ny, double t, double *u,
                                afsim_error *err) {
  if (c->dist) return switch_grid_dist(c, src, nx, ny, t, u, err);
  afsim_pde *to;
  afsim_status rc = get_grid(c, nx, ny, &to, err);
  if (rc != AFSIM_OK) return rc;
  double *v = c->ckbuf; /* src may be u itself */
  if ((rc = afsim_pde_transfer(c->pde, src, to, v, c->scratch, err)) != AFSIM_OK) return rc;
  if (c->twin) {
    if ((rc = afsim_pde_transfer(c->pde, c->twin, to, c->good, c->scratch, err)) != AFSIM_OK) return rc;
    memcpy(c->twin, c->good, afsim_pde_state_len(to) * sizeof(double));
    afsim_pde_neutral_mask(to, c->twin_mask);
    c->twin_sys = *afsim_pde_system(to);
    c->twin_sys.rhs_count = &c->twin_rhs;
    if ((rc = make_twin_integrator(c, err)) != AFSIM_OK) return rc;
  }
  c->pde = to;
  c->nx = nx;
  c->ny = ny;
  c->np = afsim_pde_npoints(to);
  c->len = afsim_pde_state_len(to);
  memcpy(u, v, c->len * sizeof(double));
  c->steps_since_change = 0;
  c->calm_since[0] = c->calm_since[1] = INFINITY;
  return record_grid(c, t, err);
}

static void add_stats(afsim_stats *sum, const afsim_stats *s, int first) {
  if (first || s->h_min < sum->h_min) sum->h_min = s->steps ? s->h_min : sum->h_min;
  if (first || s->h_max > sum->h_max) sum->h_max = s->h_max;
  sum->steps += s->steps;
  sum->rejected += s->rejected;
  sum->rhs_evals += s->rhs_evals;
  sum->wall_s += s->wall_s;
  sum->t_end = s->t_end;
  sum->h_next = s->h_next;
}

/* One segment of a refining run: afsim_integrate from o->t0 on the current grid until the
 * end or the watch's next event (s: the state stepped; see integrate_refining). */
static afsim_status run_segment(run_ctx *c, double *s, double *u, const afsim_driver_opts *o,
                                const afsim_observer *ob, afsim_stats *st, double *h, afsim_error *e) {
  c->event = EVENT_NONE;
  c->since_check = 0;
  afsim_pde_watch_reset(stepping(c));
  keep_good(c, s, o->t0, *h);
  afsim_error_clear(e);
  return c->dist ? afsim_integrate(afsim_dist_run_system(c->dist), s, o, afsim_dist_run_observer(c->dist, ob), st,
                                   h, e)
                 : afsim_integrate(afsim_pde_system(c->pde), u, o, ob, st, h, e);
}

/* The options of the next segment, from t_new on (at_sample: the sample at t_new is still to
 * be taken), with the sampling grid of the whole run (origin). */
static void restart_at(const run_ctx *c, afsim_driver_opts *o, double t_new, int at_sample, double origin) {
  o->t0 = t_new;
  o->sample_at_start = at_sample;
  o->first_sample_index = at_sample ? c->res->samples : c->res->samples - 1;
  o->step_index0 = llround(t_new / o->dt);
  o->use_sample_origin = 1;
  o->sample_origin = origin;
}

/* The directions to refine after a refine event or a failed segment (e: its error); 0 where
 * the grid is already the finest in every direction that would help. */
static int refine_direction(run_ctx *c, const afsim_error *e) {
  if (c->event != EVENT_REFINE) { /* the watchdog or the step control gave up: under-resolved */
    c->neg_only = 0;
    snprintf(c->event_why, sizeof c->event_why, "%.500s", e->msg);
    c->event_dir = 1;
    if (c->dim == 2) {
      afsim_tail tl;
      watch_tail(c, stepping(c), c->good, &tl);
      c->event_dir = fmax(tl.tail[0][1], tl.tail[1][1]) > fmax(tl.tail[0][0], tl.tail[1][0]) ? 2 : 1;
    }
  }
  int dir = c->event_dir;
  if ((dir & 1) && c->nx >= c->nx_max) dir &= ~1;
  if ((dir & 2) && c->ny >= c->ny_max) dir &= ~2;
  if (!dir && c->dim == 2 && c->event_dir != 3) dir = (c->event_dir == 1 ? 2 : 1) & ((c->nx < c->nx_max) | (c->ny < c->ny_max) << 1);
  return dir;
}

/* Only a value below -REFINE_NEG_TOL, on the finest grid, with the tails below refine_tol: a
 * depleted field's time error, which no grid cures. Go on (from the last good state, so no
 * sample is lost), record it (solver_A_min, solver_I_min), say so. */
static void ignore_negative(run_ctx *c, double *s, afsim_driver_opts *o, double *h, double origin) {
  c->neg_off = 1;
  warn(c,
       "%.500s on the finest grid (domain.N_max) with the spectral tails below domain.refine_tol: "
       "not refining for negative values from here on (lower time.rtol to reduce them)",
       c->event_why);
  memcpy(s, c->good, step_len(c) * sizeof(double));
  *h = c->h_good;
  restart_at(c, o, c->t_good, 0, origin);
}

/* The run stops unresolved on the finest grid: the error names the steepest structure and
 * the cure (s: the state stepped, u: process 0's global buffer). */
static afsim_status not_resolved(run_ctx *c, const double *s, double *u, afsim_error *err) {
  const char *fixed_note = c->stepper->embedded_order > 0 ? "" : ", lower time.dt";
  double xw, yw, width;
  int field;
  if (c->dist) afsim_dist_run_gather_from(c->dist, s, u); /* process 0 looks at the whole state */
  if (c->pde) steepest(c, c->pde, u, &xw, &yw, &width, &field);
  else xw = yw = width = 0, field = 0;
  double dx = (c->dim == 2 ? c->cfg->domain.Lx : c->cfg->domain.L) / c->nx;
  c->nmax_stop = 1;
  if (c->dim == 2)
    return afsim_error_set(err, AFSIM_ERR_RUN,
                           "not resolved on the finest grid Nx x Ny = %d x %d (domain.N_max): %s; the steepest "
                           "structure (%s) is at (x, y) = (%.6g, %.6g), %.3g wide (%.2g grid spacings); cure: "
                           "raise domain.N_max (e.g. %d)%s or see docs/numerics.md (finite-time collapse)",
                           c->nx, c->ny, c->event_why, field ? "I" : "A", xw, yw, width, width / dx,
                           2 * (c->nx > c->ny ? c->nx : c->ny), fixed_note);
  return afsim_error_set(err, AFSIM_ERR_RUN,
                         "not resolved on the finest grid N = %d (domain.N_max): %s; the steepest structure (%s) "
                         "is at x = %.6g, %.3g wide (%.2g grid spacings); cure: raise domain.N_max (e.g. %d)"
                         "%sor see docs/numerics.md (finite-time collapse)",
                         c->nx, c->event_why, field ? "I" : "A", xw, width, width / dx, 2 * c->nx,
                         *fixed_note ? ", lower time.dt (a fixed step that is stable on a coarse grid "
                                       "need not be on a fine one), " : " ");
}

/* afsim_integrate segment by segment, changing the grid at the watch's events. */
static afsim_status integrate_refining(run_ctx *c, double *u, const afsim_driver_opts *d0, const afsim_observer *obs,
                                       afsim_stats *stats, double *h, afsim_error *err) {
  afsim_driver_opts o = *d0;
  afsim_observer ob = *obs;
  ob.step = on_step;
  memset(stats, 0, sizeof *stats);
  const double origin = d0->t0;
  int first = 1;
  for (;;) {
    /* the state stepped: u, or this process's slab of it (distributed; u is then process 0's
     * global buffer for samples and transfers, NULL on the others) */
    double *s = c->dist ? afsim_dist_run_state(c->dist) : u;
    afsim_stats st;
    afsim_error e;
    afsim_status rc = run_segment(c, s, u, &o, &ob, &st, h, &e);
    add_stats(stats, &st, first);
    first = 0;
    double t_new;
    int nx = c->nx, ny = c->ny;
    const double *src;
    if (rc == AFSIM_INTERRUPTED && c->event == EVENT_COARSEN) {
      if (c->event_dir & 1) nx /= 2;
      else ny /= 2;
      src = s;
      t_new = st.t_end;
      c->n_coarsen++;
      c->t_last_coarsen = t_new;
    } else if ((rc == AFSIM_INTERRUPTED && c->event == EVENT_REFINE) || (rc == AFSIM_ERR_RUN && c->good_valid)) {
      int dir = refine_direction(c, &e);
      if (!dir && c->neg_only) {
        ignore_negative(c, s, &o, h, origin);
        if (!(o.t0 < o.T)) return AFSIM_OK;
        continue;
      }
      if (!dir) return not_resolved(c, s, u, err);
      if (dir & 1) nx *= 2;
      if (dir & 2) ny *= 2;
      src = c->good;
      t_new = c->t_good;
      *h = c->h_good;
      c->n_refine++;
      /* a coarsening undone soon after: wait twice as long before the next one */
      if (c->n_coarsen && t_new - c->t_last_coarsen < 2 * c->hold) c->hold *= 2;
    } else {
      *err = e;
      return rc;
    }
    afsim_status src_rc = switch_grid(c, src, nx, ny, t_new, u, err);
    if (src_rc != AFSIM_OK) return src_rc;
    /* a coarsening at a sample time: that sample is taken first thing on the new grid */
    restart_at(c, &o, t_new, c->event == EVENT_COARSEN && c->event_sampling, origin);
    if (!(t_new < o.T)) return AFSIM_OK;
  }
}

/* A fresh refining run: the initial condition made on finer grids until it is resolved
 * (tails below refine_tol, A and I >= 0), so that the run starts from the intended data,
 * not from its interpolant on a grid too coarse for it. */
static afsim_status resolve_initial(run_ctx *c, double *u, afsim_error *err) {
  const double tol = c->cfg->domain.refine_tol;
  for (;;) {
    afsim_tail tl;
    afsim_pde_watch_tail(c->pde, u, &tl);
    double mA, mI;
    afsim_pde_minima(c->pde, u, &mA, NULL, &mI, NULL);
    int dir = (fmax(tl.tail[0][0], tl.tail[1][0]) > tol && c->nx < c->nx_max) |
              (c->dim == 2 && fmax(tl.tail[0][1], tl.tail[1][1]) > tol && c->ny < c->ny_max) << 1;
    if (!dir && !(mA >= -REFINE_NEG_TOL && mI >= -REFINE_NEG_TOL) && c->nx < c->nx_max) dir = 1;
    if (!dir) return AFSIM_OK;
    afsim_pde *p;
    int nx = dir & 1 ? 2 * c->nx : c->nx, ny = dir & 2 ? 2 * c->ny : c->ny;
    afsim_status rc = get_grid(c, nx, ny, &p, err);
    if (rc != AFSIM_OK) return rc;
    if (strcmp(c->cfg->init.type, "random") == 0) {
      /* white noise is drawn on the grid the user chose (domain.N); a finer grid gets that
       * field, zero-padded, not fresh noise at its own points, which no grid would resolve */
      if ((rc = afsim_pde_transfer(c->pde, u, p, c->good, c->scratch, err)) != AFSIM_OK) return rc;
      memcpy(u, c->good, afsim_pde_state_len(p) * sizeof(double));
    } else {
      afsim_config g = *c->cfg;
      if (c->dim == 2) g.domain.Nx = nx, g.domain.Ny = ny;
      else g.domain.N = nx;
      if ((rc = afsim_initial_condition(&g, p, u, err)) != AFSIM_OK) return rc;
    }
    c->pde = p;
    c->nx = nx;
    c->ny = ny;
    c->np = afsim_pde_npoints(p);
    c->len = afsim_pde_state_len(p);
  }
}

/* --resume of a refining run, before the file is reopened: the record of grid changes and
 * the watch's extremes, as the file was closed (a run killed outright has none). */
static void read_record(run_ctx *c, const char *path) {
  afsim_runreader *r = NULL;
  afsim_error e;
  if (afsim_runreader_open(&r, path, &e) != AFSIM_OK) return;
  enum { CAP = 4096 };
  double *t = malloc(CAP * sizeof(double));
  int *x = malloc(CAP * sizeof(int)), *y = malloc(CAP * sizeof(int));
  size_t n = 0;
  if (t && x && y && afsim_runreader_resolution(r, CAP, &n, t, x, y, &e) == AFSIM_OK) {
    for (size_t i = 0; i < n; i++) {
      c->nx = x[i];
      c->ny = y[i];
      if (record_grid(c, t[i], &e) != AFSIM_OK) break;
    }
    c->nx = c->nx0;
    c->ny = c->ny0;
  }
  double v;
  if (afsim_runreader_attr_double(r, "solver_tail_max", &v, &e) == AFSIM_OK) c->watch_tail_max = v;
  if (afsim_runreader_attr_double(r, "solver_A_min", &v, &e) == AFSIM_OK) c->watch_A_min = v;
  if (afsim_runreader_attr_double(r, "solver_I_min", &v, &e) == AFSIM_OK) c->watch_I_min = v;
  free(t);
  free(x);
  free(y);
  afsim_runreader_close(r);
}

/* ... and after: the checkpoint's grid (its state is in u); the record up to the checkpoint. */
static afsim_status resume_grid(run_ctx *c, double t_ck, afsim_error *err) {
  int nx, ny;
  afsim_runfile_checkpoint_grid(c->rf, &nx, &ny);
  if (nx <= 0 || ny <= 0) nx = c->nx0, ny = c->ny0;
  if (nx != c->nx || ny != c->ny) {
    afsim_pde *p;
    afsim_status rc = get_grid(c, nx, ny, &p, err);
    if (rc != AFSIM_OK) return rc;
    c->pde = p;
    c->nx = nx;
    c->ny = ny;
    c->np = afsim_pde_npoints(p);
    c->len = afsim_pde_state_len(p);
  }
  size_t keep = 0;
  c->nx_used = c->ny_used = 0;
  for (size_t i = 0; i < c->rec_n && c->rec_t[i] <= t_ck; i++, keep++) {
    if (i > 0 && (c->rec_nx[i] > c->rec_nx[i - 1] || c->rec_ny[i] > c->rec_ny[i - 1])) c->n_refine++;
    if (i > 0 && (c->rec_nx[i] < c->rec_nx[i - 1] || c->rec_ny[i] < c->rec_ny[i - 1])) c->n_coarsen++;
    if (c->rec_nx[i] > c->nx_used) c->nx_used = c->rec_nx[i];
    if (c->rec_ny[i] > c->ny_used) c->ny_used = c->rec_ny[i];
  }
  c->rec_n = keep;
  if (!c->rec_n || c->rec_nx[c->rec_n - 1] != c->nx || c->rec_ny[c->rec_n - 1] != c->ny)
    return record_grid(c, t_ck, err);
  if (c->nx > c->nx_used) c->nx_used = c->nx;
  if (c->ny > c->ny_used) c->ny_used = c->ny;
  return AFSIM_OK;
}

/* Only time.T (and the names of outputs, how transforms are planned) may change when a run
 * is resumed: the keys marked resumable in the config table. */
static afsim_status check_resume_compatible(const afsim_config *stored, const afsim_config *cfg, afsim_error *err) {
  for (int i = 0; i < afsim_config_key_count(); i++) {
    const afsim_key_info *k = afsim_config_key(i);
    if (k->resumable) continue;
    char name[96];
    snprintf(name, sizeof name, "%s.%s", k->section, k->name);
    char a[AFSIM_PATH_LEN + 8], b[AFSIM_PATH_LEN + 8];
    afsim_config_value_text(stored, i, a, sizeof a);
    afsim_config_value_text(cfg, i, b, sizeof b);
    if (strcmp(a, b) != 0)
      return afsim_error_set(err, AFSIM_ERR_INPUT,
                             "--resume: %s is %s in the file but %s now; only time.T may change on resume", name, a, b);
  }
  return AFSIM_OK;
}

static afsim_status close_file(run_ctx *c, const char *status, afsim_error *err) {
  afsim_runfile *rf = c->rf;
  afsim_run_result *res = c->res;
  afsim_error e;
  /* the one list (afsim/run_stats.h), the summary of the resolution record included */
  for (size_t i = 0; i < afsim_run_stat_count(); i++) {
    const afsim_run_stat *st = afsim_run_stat_at(i);
    if (afsim_run_stat_applies(st, res, c->dim))
      afsim_runfile_set_attr_double(rf, afsim_run_stat_name(st, c->dim), st->get(res), &e);
  }
  if (c->opts->lyapunov) afsim_runfile_set_attr_double(rf, "lyapunov", res->lyapunov, &e);
  /* the resolution record: what the solver's grids were (docs/io.md) */
  if (res->refined) afsim_runfile_set_resolution(rf, c->rec_n, c->rec_t, c->rec_nx, c->rec_ny, &e);
  /* a resumed run may have a new T: keep the stored configuration truthful */
  afsim_runfile_set_attr_double(rf, "time.T", c->cfg->time.T, &e);
  char *ini = afsim_config_to_ini(c->cfg);
  if (ini) afsim_runfile_set_attr_string(rf, "config", ini, &e);
  free(ini);
  c->rf = NULL;
  return afsim_runfile_close(rf, status, res->output, sizeof res->output, err);
}

/* The grids of a refining run: the starting one, the finest, and the watch's first values. */
static void refine_start(run_ctx *c) {
  const afsim_config *cfg = c->cfg;
  c->dim = cfg->domain.dim == 2 ? 2 : 1;
  c->nx = c->nx0 = c->dim == 2 ? cfg->domain.Nx : cfg->domain.N;
  c->ny = c->ny0 = c->dim == 2 ? cfg->domain.Ny : 1;
  c->nx_max = c->refine ? afsim_config_n_max(cfg, 0) : c->nx0;
  c->ny_max = c->refine && c->dim == 2 ? afsim_config_n_max(cfg, 1) : c->ny0;
  c->watch_tail_max = 0;
  c->watch_A_min = c->watch_I_min = c->I_min = INFINITY;
  c->calm_since[0] = c->calm_since[1] = INFINITY;
  c->hold = COARSEN_HOLD;
  c->t_last_coarsen = -INFINITY;
}

/* A process other than 0 of a refining distributed run: the sample index (process 0 takes
 * the samples), and the watch and grid changes in step with process 0 (integrate_refining). */
static afsim_status worker_sample(void *ctx, double t, long sample_index, const double *u, const afsim_stats *st,
                                  afsim_error *err) {
  (void)t, (void)u, (void)st, (void)err;
  run_ctx *c = ctx;
  c->res->samples = sample_index + 1;
  return AFSIM_OK;
}

static afsim_status worker_integrate(void *ctx, afsim_dist_run *dist, const afsim_driver_opts *d, double *h,
                                     afsim_stats *stats, afsim_error *err) {
  run_ctx *c = ctx;
  afsim_dist_run_grid(dist, &c->nx, &c->ny);
  afsim_status rc = fit_good(c, err);
  if (rc != AFSIM_OK) return rc;
  afsim_observer obs = {.ctx = c, .sample = worker_sample};
  return integrate_refining(c, NULL, d, &obs, stats, h, err);
}

static afsim_status refine_worker(afsim_dist_run *dist, const afsim_config *cfg, const afsim_run_opts *opts,
                                  const afsim_stepper_type *stepper, afsim_run_result *res, afsim_error *err) {
  afsim_run_opts quiet = *opts;
  quiet.warning = NULL; /* process 0 reports */
  run_ctx c = {.cfg = cfg, .opts = &quiet, .res = res, .stepper = stepper, .dist = dist, .refine = 1};
  refine_start(&c);
  afsim_status rc = afsim_dist_run_worker(dist, cfg, opts, worker_integrate, &c, res, err);
  free(c.good);
  free(c.rec_t);
  free(c.rec_nx);
  free(c.rec_ny);
  return rc;
}

/* The run's buffers on the finest grid (the first grid's pde is made): the state u, the
 * samples, the last sample's state, the checkpoint and, refining, the transfers; freed by
 * free_run. */
/* malloc of n doubles, counting the bytes asked for into *bytes. */
static double *alloc_doubles(size_t n, size_t *bytes) {
  *bytes += n * sizeof(double);
  return malloc(n * sizeof(double));
}

static afsim_status alloc_buffers(run_ctx *c, double **u, afsim_error *err) {
  const afsim_config *cfg = c->cfg;
  c->nx_out = afsim_config_output_n(cfg, 0);
  c->ny_out = c->dim == 2 ? afsim_config_output_n(cfg, 1) : 1;
  c->np_out = (size_t)c->nx_out * (size_t)c->ny_out;
  c->np_max = (size_t)c->nx_max * (size_t)c->ny_max;
  c->len_max = 4 * (size_t)(c->nx_max / 2 + 1) * (size_t)c->ny_max;
  afsim_status rc = afsim_pde_create(&c->pde, cfg, err);
  if (rc != AFSIM_OK) return rc;
  c->grids[c->ngrids++] = (grid_entry){c->pde, c->nx, c->ny};
  c->np = afsim_pde_npoints(c->pde);
  c->len = afsim_pde_state_len(c->pde);
  if (c->dist && !c->refine) c->np_max = c->np_out = c->np, c->len_max = c->len; /* process 0 holds the whole grid */
  size_t bytes = 0; /* what the buffers ask for, for the message if they cannot be had */
  *u = alloc_doubles(c->len_max, &bytes);
  c->A = alloc_doubles(2 * c->np_max, &bytes);
  c->u_last = alloc_doubles(c->len_max, &bytes);
  c->ckbuf = alloc_doubles(c->len_max, &bytes);
  c->last_index = -1;
  c->nx_last = c->nx;
  c->ny_last = c->ny;
  if (c->refine) {
    c->good = alloc_doubles(c->len_max, &bytes);
    c->good_cap = c->len_max;
    c->scratch = alloc_doubles(4 * c->np_max, &bytes);
  }
  if (c->np_out != c->np_max) c->Ao = alloc_doubles(2 * c->np_out, &bytes);
  if (!*u || !c->A || !c->u_last || !c->ckbuf || (c->refine && (!c->good || !c->scratch)) ||
      (c->np_out != c->np_max && !c->Ao)) {
    /* the buffers are sized for the finest grid the run may refine to: say which, and what bounds it */
    if (c->refine)
      return afsim_error_set(err, AFSIM_ERR_NOMEM,
                             "out of memory for the state buffers of a run that may refine to %d x %d points "
                             "(%.3g MB): lower domain.N_max, or run where more memory is free",
                             c->nx_max, c->ny_max, (double)bytes / 1e6);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory for the state buffers of a %d x %d grid (%.3g MB)",
                           c->nx, c->ny, (double)bytes / 1e6);
  }
  c->Iv = c->A + c->np_max;
  if (!c->Ao) c->Ao = c->A;
  c->Io = c->Ao == c->A ? c->Iv : c->Ao + c->np_out;
  return AFSIM_OK;
}

/* --resume: the file reopened, checked against cfg, its checkpoint in u, and the driver's
 * options and step size h set to continue from it. */
static afsim_status resume_file(run_ctx *c, afsim_driver_opts *d, double *h, double *u, afsim_error *err) {
  const afsim_config *cfg = c->cfg;
  const afsim_run_opts *opts = c->opts;
  afsim_status rc;
  afsim_config stored;
  afsim_checkpoint ck = {0};
  if (c->refine) read_record(c, opts->resume);
  if ((rc = afsim_runfile_reopen(&c->rf, opts->resume, &stored, &ck, err)) != AFSIM_OK) return rc;
  if ((rc = check_resume_compatible(&stored, cfg, err)) != AFSIM_OK) return rc;
  if ((rc = afsim_preflight(cfg, opts->resume, ck.t, opts->force, NULL, err)) != AFSIM_OK) return rc;
  if (ck.len != c->len_max && ck.len == c->len && c->refine) {
    c->refine = 0; /* a file of a fixed-grid run (older afsim): continue on its grid */
    c->len_max = c->len;
  }
  if (ck.len != c->len_max)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--resume %s: checkpoint has %zu values, this grid needs %zu",
                           opts->resume, ck.len, c->len_max);
  ck.u = u;
  if ((rc = afsim_runfile_reopen(&c->rf, opts->resume, &stored, &ck, err)) != AFSIM_OK) return rc;
  if (c->refine && (rc = resume_grid(c, ck.t, err)) != AFSIM_OK) return rc;
  d->t0 = ck.t;
  d->step_index0 = ck.step_index;
  d->first_sample_index = ck.sample_count - 1; /* the checkpoint is the state of this sample */
  d->sample_at_start = 0;
  *h = ck.h > 0 ? ck.h : cfg->time.dt;
  c->res->samples = ck.sample_count;
  if (!(cfg->time.T >= ck.t))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--resume: time.T = %g is before the file's last time %g",
                           cfg->time.T, ck.t);
  /* the file is changed in place: a full disk mid-write could damage what it holds, so
   * the space is reserved first (--force: not, at the user's risk) */
  if (!opts->force &&
      (rc = afsim_runfile_reserve(c->rf, (long)floor((cfg->time.T - ck.t) / cfg->output.every + 1e-9), err)) !=
          AFSIM_OK)
    return rc;
  return AFSIM_OK;
}

/* A new run file at path, with the axes of the output grid and the config text. */
static afsim_status create_file(run_ctx *c, const char *path, afsim_error *err) {
  const afsim_config *cfg = c->cfg;
  afsim_status rc = AFSIM_OK;
  char *ini = afsim_config_to_ini(cfg);
  if (!ini) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  /* io.h wants the axes: x_i (row 0 of the pde's per-point x), and in 2D y_j (column 0 of its y) */
  double *ycol = NULL;
  const double *ypts = afsim_pde_y(c->pde);
  if (ypts) {
    int nx = afsim_spectral_n(afsim_pde_spectral(c->pde), 0), ny = afsim_spectral_n(afsim_pde_spectral(c->pde), 1);
    if ((ycol = malloc((size_t)ny * sizeof(double))))
      for (int j = 0; j < ny; j++) ycol[j] = ypts[(size_t)j * nx];
  }
  if (ypts && !ycol) rc = afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  else if (c->nx_out == c->nx && c->ny_out == c->ny)
    rc = afsim_runfile_create(&c->rf, path, cfg, ini, afsim_pde_x(c->pde), ycol, c->len_max, err);
  else {
    /* the output grid: every (N / output.N)-th point of the solver's */
    double *xo = malloc((size_t)c->nx_out * sizeof(double));
    if (!xo) rc = afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
    else {
      for (int i = 0; i < c->nx_out; i++) xo[i] = afsim_pde_x(c->pde)[(size_t)i * (c->nx / c->nx_out)];
      for (int j = 0; ycol && j < c->ny_out; j++) ycol[j] = ycol[(size_t)j * (c->ny / c->ny_out)];
      rc = afsim_runfile_create(&c->rf, path, cfg, ini, xo, ycol, c->len_max, err);
    }
    free(xo);
  }
  free(ycol);
  free(ini);
  return rc;
}

/* A fresh run: the initial condition in u and, unless --no-file, the new run file with disk
 * space for every sample. */
static afsim_status fresh_start(run_ctx *c, const char *path, double *u, afsim_error *err) {
  const afsim_config *cfg = c->cfg;
  afsim_status rc;
  if ((rc = afsim_initial_condition(cfg, c->pde, u, err)) != AFSIM_OK) return rc;
  if (c->opts->no_file) return AFSIM_OK;
  if ((rc = create_file(c, path, err)) != AFSIM_OK) return rc;
  /* disk space for every sample, so that a disk filled meanwhile cannot fail the run
   * (--force: not reserved; a failed write then ends the run cleanly) */
  if (!c->opts->force &&
      (rc = afsim_runfile_reserve(c->rf, (long)floor(cfg->time.T / cfg->output.every + 1e-9) + 1, err)) != AFSIM_OK)
    return rc;
  return AFSIM_OK;
}

/* Everything before the time loop: the file opened (resumed or new), the initial state in u,
 * the velocity buffers, a refining run's resolved initial grid, the Lyapunov twin. */
static afsim_status prepare_run(run_ctx *c, afsim_driver_opts *d, double *h, double *u, afsim_error *err) {
  const afsim_config *cfg = c->cfg;
  const afsim_run_opts *opts = c->opts;
  const char *path = opts->output ? opts->output : cfg->output.file;
  afsim_status rc = opts->resume ? resume_file(c, d, h, u, err) : fresh_start(c, path, u, err);
  if (rc != AFSIM_OK) return rc;
  if (c->rf && afsim_runfile_stores_velocity(c->rf) &&
      (!(c->vel = malloc((size_t)cfg->domain.dim * c->np_max * sizeof(double))) ||
       !(c->velo = malloc((size_t)cfg->domain.dim * c->np_out * sizeof(double)))))
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  if (c->refine && !opts->resume) {
    if (c->rf || opts->no_file) rc = resolve_initial(c, u, err);
    if (rc == AFSIM_OK) rc = record_grid(c, d->t0, err);
    if (rc != AFSIM_OK) return rc;
  }
  if (opts->lyapunov && (rc = start_twin(c, err)) != AFSIM_OK) return rc;
  return AFSIM_OK;
}

/* The time loop: afsim_integrate, or integrate_refining for refine = auto, on one process or
 * distributed; the final state gathered in u and the Lyapunov estimate taken. */
static afsim_status integrate_run(run_ctx *c, afsim_driver_opts *d, double *h, double *u, afsim_error *run_err) {
  afsim_dist_run *dist = c->dist;
  afsim_run_result *res = c->res;
  c->last_ckpt_wall = afsim_wall_time();
  afsim_observer obs = {.ctx = c, .sample = on_sample, .progress = on_progress};
  afsim_error_clear(run_err);
  /* distributed: the other processes get the options, the grid (a refining run's initial
   * data or checkpoint may be on a finer one) and the state */
  afsim_status run_rc =
      dist ? afsim_dist_run_start(dist, d, *h, u, c->nx, c->ny, res->samples, c->refine, run_err) : AFSIM_OK;
  if (run_rc == AFSIM_OK)
    run_rc = c->refine ? integrate_refining(c, u, d, &obs, &res->stats, h, run_err)
                       : afsim_integrate(dist ? afsim_dist_run_system(dist) : afsim_pde_system(c->pde),
                                         dist ? afsim_dist_run_state(dist) : u, d,
                                         dist ? afsim_dist_run_observer(dist, &obs) : &obs, &res->stats, h,
                                         run_err);
  if (dist) afsim_dist_run_gather(dist, u); /* the final state, for the checkpoint below */
  if (c->twin) res->lyapunov = afsim_lyapunov_estimate(&c->lyap);
  return run_rc;
}

/* The run's status text from the integration's result (failed: room for a failure's text,
 * n chars). */
static const char *run_status(const run_ctx *c, afsim_status run_rc, const afsim_error *run_err, char *failed,
                              size_t n) {
  const char *status = "complete";
  if (run_rc == AFSIM_INTERRUPTED) {
    status = "interrupted";
  } else if (run_rc == AFSIM_ERR_RUN) {
    if (c->nmax_stop) snprintf(failed, n, "failed: %s", run_err->msg); /* names its cure */
    else snprintf(failed, n, "failed: %s; %s", run_err->msg, cure(c->cfg));
    status = failed;
  } else if (run_rc != AFSIM_OK) {
    snprintf(failed, n, "failed: %s", run_err->msg);
    status = failed;
  }
  return status;
}

/* The resolution summary, for the file and for callers without one (sweeps, Python). */
static void summarize(const run_ctx *c) {
  afsim_run_result *res = c->res;
  res->I_min = c->I_min;
  res->refined = c->refine;
  if (c->refine) {
    res->n_used_max[0] = c->nx_used;
    res->n_used_max[1] = c->dim == 2 ? c->ny_used : 1;
    res->refinements = c->n_refine;
    res->coarsenings = c->n_coarsen;
    res->solver_tail_max = c->watch_tail_max;
    res->solver_A_min = c->watch_A_min;
    res->solver_I_min = c->watch_I_min;
  }
}

/* The file finished: the final checkpoint, the attributes, closed under its final name; a
 * failed write replaces a successful run's result (run_rc, run_err). */
static void finish_file(run_ctx *c, const char *status, afsim_status *run_rc, afsim_error *run_err) {
  const afsim_run_opts *opts = c->opts;
  /* the state of the last sample (a sample time, so a resumed run keeps the sampling
   * grid), for an exact --resume; an interrupted run recomputes the part after it */
  if (c->last_index >= 0) {
    afsim_stats st = c->res->stats;
    st.h_next = c->h_last;
    afsim_error ck_err;
    if (write_checkpoint(c, c->t_last, c->last_index, c->u_last, c->nx_last, c->ny_last, &st, &ck_err) != AFSIM_OK &&
        opts->warning) {
      char msg[AFSIM_MSG_LEN + 128];
      snprintf(msg, sizeof msg, "final checkpoint not written (%.900s): --resume continues from an earlier one",
               ck_err.msg);
      opts->warning(opts->ctx, msg);
    }
  }
  afsim_error close_err;
  afsim_status crc = close_file(c, status, &close_err);
  if (crc != AFSIM_OK && (*run_rc == AFSIM_OK || (*run_rc == AFSIM_ERR_IO && crc == AFSIM_ERR_IO))) {
    /* a failed write: close's message says what the file holds now */
    *run_rc = crc;
    *run_err = close_err;
  }
}

/* The kymograph figure of a run that produced a file (output.png or --png), unless it was
 * interrupted; a failure to draw it fails an otherwise successful run. */
static afsim_status draw_figure(const run_ctx *c, afsim_status rc, afsim_error *err) {
  const afsim_run_result *res = c->res;
  if (rc != AFSIM_INTERRUPTED && res->output[0]) {
    const char *png = c->opts->png ? c->opts->png : c->cfg->output.png;
    if (png && png[0]) {
      afsim_error perr;
      afsim_status prc = afsim_plot_kymograph(res->output, png, &perr);
      if (prc != AFSIM_OK && rc == AFSIM_OK) {
        rc = prc;
        *err = perr;
      }
    }
  }
  return rc;
}

/* Everything the run holds: a file still open is discarded (never left half-written). */
static void free_run(run_ctx *c, double *u) {
  if (c->rf) afsim_runfile_discard(c->rf);
  free_twin(c);
  free(c->vel);
  free(c->velo);
  free(c->u_last);
  free(c->A);
  free(c->ckbuf);
  free(c->good);
  free(c->scratch);
  if (c->Ao != c->A) free(c->Ao);
  free(c->rec_t);
  free(c->rec_nx);
  free(c->rec_ny);
  free(u);
  for (int i = 0; i < c->ngrids; i++) afsim_pde_free(c->grids[i].pde);
  if (!c->ngrids) afsim_pde_free(c->pde);
}

/* The result before the run: nothing sampled, status "not started". */
static void reset_result(afsim_run_result *res) {
  memset(res, 0, sizeof *res);
  res->A_min = INFINITY;
  res->A_max = -INFINITY;
  res->lyapunov = NAN;
  snprintf(res->status, sizeof res->status, "not started");
}

afsim_status afsim_simulate(const afsim_config *cfg, const afsim_run_opts *opts_in, afsim_run_result *res,
                            afsim_error *err) {
  afsim_run_opts opts0 = {0};
  const afsim_run_opts *opts = opts_in ? opts_in : &opts0;
  reset_result(res);
  const afsim_stepper_type *stepper = afsim_stepper_lookup(cfg->time.scheme);
  if (!stepper) return afsim_error_set(err, AFSIM_ERR_INPUT, "time.scheme = '%s': unknown", cfg->time.scheme);
  /* everything checkable is checked before any file is touched (a resumed run: below,
   * once its checkpoint time is known) */
  afsim_status prc = opts->resume ? AFSIM_OK
                                  : afsim_preflight(cfg, opts->no_file ? NULL : opts->output ? opts->output
                                                                                             : cfg->output.file,
                                                    0, opts->force, NULL, err);
  if (prc != AFSIM_OK) return prc;
  /* distributed 2D runs (mpirun, afsim/distributed.h): process 0 goes on below, the others
   * only integrate their slabs of the grid */
  afsim_dist_run *dist = NULL;
  afsim_status drc = afsim_dist_run_create(&dist, cfg, opts, err);
  if (drc != AFSIM_OK) return drc;
  int refine = strcmp(cfg->domain.refine, "auto") == 0;
  if (dist && !afsim_dist_run_is_root(dist))
    return refine ? refine_worker(dist, cfg, opts, stepper, res, err)
                  : afsim_dist_run_worker(dist, cfg, opts, NULL, NULL, res, err);

  run_ctx c = {.cfg = cfg, .opts = opts, .res = res, .stepper = stepper, .dist = dist, .refine = refine};
  refine_start(&c);
  double *u = NULL;
  afsim_status rc = alloc_buffers(&c, &u, err);
  if (rc != AFSIM_OK && !c.ngrids) { /* no pde made: nothing else allocated */
    afsim_dist_run_finish(dist, rc, err, res);
    return rc;
  }
  if (rc != AFSIM_OK) goto out;
  afsim_driver_opts d = {.stepper = stepper, .t0 = 0, .T = cfg->time.T, .dt = cfg->time.dt,
                         .every = cfg->output.every, .first_sample_index = 0, .sample_at_start = 1,
                         .rtol = cfg->time.rtol, .atol = cfg->time.atol, .stop = opts->stop};
  double h = cfg->time.dt;
  if ((rc = prepare_run(&c, &d, &h, u, err)) != AFSIM_OK) goto out;
  afsim_error run_err;
  afsim_status run_rc = integrate_run(&c, &d, &h, u, &run_err);
  if (run_rc == AFSIM_ERR_INPUT && c.rf) {
    /* bad input found only now: the file goes back to what it was (a new one is removed) */
    afsim_runfile_discard(c.rf);
    c.rf = NULL;
    snprintf(res->status, sizeof res->status, "not started");
    *err = run_err;
    rc = run_rc;
    goto out;
  }
  char failed[AFSIM_STATUS_LEN - 16];
  const char *status = run_status(&c, run_rc, &run_err, failed, sizeof failed);
  snprintf(res->status, sizeof res->status, "%s", status);
  summarize(&c);
  if (c.rf) finish_file(&c, status, &run_rc, &run_err);
  rc = run_rc;
  if (rc == AFSIM_ERR_RUN) afsim_error_set(err, rc, "%s", status + strlen("failed: "));
  else if (rc != AFSIM_OK) *err = run_err;
  rc = draw_figure(&c, rc, err);
out:
  afsim_dist_run_finish(dist, rc, err, res); /* the other processes' result */
  free_run(&c, u);
  return rc;
}
