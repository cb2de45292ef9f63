/* One Galerkin run (`afsim galerkin`): integrate the M-mode model with the shared driver,
 * write /t, /a, /i, /eps row by row, judge the regime after the transient, draw the
 * figures, and optionally run the full PDE from the same cosine data for comparison. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/galerkin.h"
#include "afsim/io.h"
#include "afsim/pde.h"
#include "afsim/spectral.h"

/* Points of the reconstructed field used for A_min, A_max. */
#define FIELD_POINTS 256
/* Samples between flushes of the result file. */
#define FLUSH_EVERY 1024
/* An accepted or rejected step below this (time units) ends a run as a blow-up: the driver's
 * h_min, which it tests on accepted steps too. The reduced models' time scales are 1e-2 .. 1 (the
 * printed equations' bursts with |A| ~ 6000 take steps of 3e-6). A runaway of the second-order
 * stress model grows ever stiffer (its gain ~ a_0^2), and the controller follows it at the
 * explicit method's stability limit with accepted steps of 1e-13 and no rejection: the driver's
 * test of accepted steps is what stops it. */
#define GALERKIN_H_MIN 1e-8
/* Without figures or --pde only the samples after the transient are kept, at most this many (the
 * latest: a ring), for the regime. */
#define REGIME_MAX_SAMPLES 100000
/* The PDE's regime is judged on its first modes, cosine and sine, not only on 1..M: its pattern
 * may live outside the truncation. */
#define PDE_REGIME_MODES 64

typedef struct run_ctx {
  const afsim_config *cfg;
  const afsim_galerkin_run_opts *opts;
  afsim_galerkin_run_result *res;
  afsim_galerkin *g;
  int M;
  size_t n;                /* doubles in the state: 2M [+ 1] */
  const char *config_text;
  afsim_h5out *out;
  /* stored samples: all of them (figures, PDE comparison) or those after the transient */
  int store_all;
  size_t head;             /* ring of the regime window (!store_all): index of the oldest row once full */
  double transient;
  size_t cap, count;
  double *t_hist, *u_hist; /* count rows of n */
  double *cos_table;       /* FIELD_POINTS x M: cos(k_n x_j) */
  double scale;            /* largest |amplitude| seen */
  double eps[AFSIM_GALERKIN_MAX_MODES];
  /* runaway watchdog on the statistics' h_min, from before the driver tested accepted steps
   * against h_min itself (it now stops such a runaway first); it still sees the short steps that
   * land on a sample time, which the driver's test leaves out */
  volatile sig_atomic_t stop_any; /* the user's stop or the watchdog's */
  int runaway;
  double runaway_t, runaway_h;
} run_ctx;

static afsim_status open_output(run_ctx *c, afsim_error *err) {
  afsim_status st = afsim_h5out_create(&c->out, c->opts->output, c->cfg, c->config_text, err);
  if (st != AFSIM_OK) return st;
  char init[64 * 2 * AFSIM_GALERKIN_MAX_MODES] = "";
  size_t used = 0;
  for (size_t r = 0; r < c->n; r++) {
    const double *u0 = c->opts->u0;
    double v = u0 ? u0[r] : (r == 0 ? 0.01 : 0);
    if (v == 0) continue;
    int mode = r < 2 * (size_t)c->M ? (int)(r % (size_t)c->M) + 1 : 0; /* u[2M] is a_0 */
    int w = snprintf(init + used, sizeof init - used, "%s%c%d=%.17g", used ? "," : "",
                     r < (size_t)c->M || r == 2 * (size_t)c->M ? 'a' : 'i', mode, v);
    if (w > 0 && (size_t)w < sizeof init - used) used += (size_t)w;
  }
  if ((st = afsim_h5out_attr_double(c->out, "galerkin.modes", c->M, err)) != AFSIM_OK) return st;
  if ((st = afsim_h5out_attr_string(c->out, "galerkin.variant", afsim_galerkin_variant_name(c->opts->variant),
                                    err)) != AFSIM_OK)
    return st;
  if ((st = afsim_h5out_attr_string(c->out, "galerkin.init", init, err)) != AFSIM_OK) return st;
  return afsim_h5out_attr_string(c->out, "status", "running", err);
}

static afsim_status on_sample(void *ctx, double t, long index, const double *u, const afsim_stats *st,
                              afsim_error *err) {
  run_ctx *c = ctx;
  if (st->steps > 0 && st->h_min < GALERKIN_H_MIN)
    return afsim_error_set(err, AFSIM_ERR_RUN, "t = %.6g: the step size fell to %.3g (below %g): the truncation runs away",
                           t, st->h_min, GALERKIN_H_MIN);
  const int M = c->M;
  afsim_status s;
  if (index == 0 && c->opts->output && (s = open_output(c, err)) != AFSIM_OK) return s;
  afsim_galerkin_strain_rate(c->g, u, c->eps);
  if (c->out) {
    if ((s = afsim_h5out_append_row(c->out, "t", 1, &t, err)) != AFSIM_OK) return s;
    if ((s = afsim_h5out_append_row(c->out, "a", (size_t)M, u, err)) != AFSIM_OK) return s;
    if ((s = afsim_h5out_append_row(c->out, "i", (size_t)M, u + M, err)) != AFSIM_OK) return s;
    if ((s = afsim_h5out_append_row(c->out, "eps", (size_t)M, c->eps, err)) != AFSIM_OK) return s;
    if (c->n > 2 * (size_t)M && (s = afsim_h5out_append_row(c->out, "a0", 1, u + 2 * M, err)) != AFSIM_OK) return s;
    if ((index + 1) % FLUSH_EVERY == 0 && (s = afsim_h5out_flush(c->out, err)) != AFSIM_OK) return s;
  }
  for (size_t r = 0; r < c->n; r++) c->scale = fmax(c->scale, fabs(u[r]));
  /* range of the reconstructed A(x, t) = A0 [+ a_0] + sum_n A_n cos(k_n x) */
  afsim_galerkin_run_result *res = c->res;
  for (size_t j = 0; j < FIELD_POINTS; j++) {
    double a = c->cfg->model.A0 + (c->n > 2 * (size_t)M ? u[2 * M] : 0);
    const double *cs = c->cos_table + j * (size_t)M;
    for (int n = 0; n < M; n++) a += u[n] * cs[n];
    if (a < res->A_min) res->A_min = a;
    if (a > res->A_max) res->A_max = a;
  }
  if ((c->store_all || t >= c->transient) && c->count < c->cap) {
    c->t_hist[c->count] = t;
    memcpy(c->u_hist + c->count * c->n, u, c->n * sizeof *u);
    c->count++;
  } else if (!c->store_all && t >= c->transient) {
    /* the window is full: overwrite the oldest row */
    c->t_hist[c->head] = t;
    memcpy(c->u_hist + c->head * c->n, u, c->n * sizeof *u);
    c->head = (c->head + 1) % c->cap;
  }
  res->samples = index + 1;
  res->t_final = t;
  return AFSIM_OK;
}

/* About every 0.2 s of wall time: pass the user's stop on, and stop a runaway (see run_ctx). */
static void on_progress(void *ctx, double t, double T, const afsim_stats *st) {
  (void)T;
  run_ctx *c = ctx;
  if (c->opts->stop && *c->opts->stop) c->stop_any = 1;
  if (st->steps > 0 && st->h_min < GALERKIN_H_MIN && !c->runaway) {
    c->runaway = 1;
    c->runaway_t = t;
    c->runaway_h = st->h_min;
    c->stop_any = 1;
  }
}

/* Reverse rows [a, b) of t (1 value) and u (n values per row) in place. */
static void reverse_rows(double *t, double *u, size_t n, size_t a, size_t b) {
  for (; a + 1 < b; a++, b--) {
    double s = t[a];
    t[a] = t[b - 1];
    t[b - 1] = s;
    for (size_t r = 0; r < n; r++) {
      s = u[a * n + r];
      u[a * n + r] = u[(b - 1) * n + r];
      u[(b - 1) * n + r] = s;
    }
  }
}

/* Put a full ring (oldest row at head) back in time order: three reversals. */
static void unroll_ring(run_ctx *c) {
  if (c->head == 0) return;
  reverse_rows(c->t_hist, c->u_hist, c->n, 0, c->head);
  reverse_rows(c->t_hist, c->u_hist, c->n, c->head, c->count);
  reverse_rows(c->t_hist, c->u_hist, c->n, 0, c->count);
  c->head = 0;
}

/* Regime of the stored samples at t >= transient. */
static void judge(const double *t, const double *u, size_t count, size_t ncomp, double transient, double scale,
                  afsim_regime_result *r) {
  size_t first = 0;
  while (first < count && t[first] < transient) first++;
  afsim_regime_opts o;
  afsim_regime_default_opts(&o);
  o.scale = scale;
  afsim_error e;
  if (count - first < 9 ||
      afsim_regime_classify(count - first, t + first, ncomp, u + first * ncomp, &o, r, &e) != AFSIM_OK) {
    memset(r, 0, sizeof *r);
    r->regime = AFSIM_REGIME_UNRESOLVED;
    r->period = NAN;
    r->mismatch = NAN;
  }
}

/* ---- the full PDE from the same cosine data ---- */

typedef struct pde_ctx {
  afsim_pde *pde;
  int M;
  size_t n;                /* row length: 2M [+ 1] */
  size_t nm;
  const double *g_t, *g_u; /* the Galerkin samples (all of them) */
  size_t g_count;
  double *amp;             /* the PDE as a row: cosine amplitudes 1..M [, mean of A - A0] */
  double *p_t, *p_u;       /* stored PDE samples for its regime: times and rows of w, p_cap at most */
  size_t p_cap, K, w;      /* w = 4 K + 1: cos and sin amplitudes of modes 1..K of A and I, the mean of A */
  double *row;             /* the current row of w */
  double scale;            /* largest |entry| of the rows */
  double A0;
  size_t rows;             /* PDE samples stored */
  double max_diff, max_norm;
  afsim_h5out *out;
} pde_ctx;

static afsim_status on_pde_sample(void *ctx, double t, long index, const double *u, const afsim_stats *st,
                                  afsim_error *err) {
  (void)st;
  pde_ctx *c = ctx;
  const int M = c->M;
  /* A = sum_n (u_hat_n e^{i k_n x} + c.c.): cosine amplitude 2 Re u_hat_n */
  for (int s = 0; s < 2; s++)
    for (int n = 1; n <= M; n++) c->amp[s * M + n - 1] = 2 * u[2 * ((size_t)s * c->nm + (size_t)n)];
  if (c->n > 2 * (size_t)M) c->amp[2 * M] = u[0] - c->A0; /* mode 0 is the mean */
  for (size_t s = 0; s < 2; s++)
    for (size_t n = 1; n <= c->K; n++) {
      const double *uh = u + 2 * (s * c->nm + n);
      c->row[(2 * s) * c->K + n - 1] = 2 * uh[0];      /* cos amplitude */
      c->row[(2 * s + 1) * c->K + n - 1] = -2 * uh[1]; /* sin amplitude */
    }
  c->row[4 * c->K] = u[0] - c->A0;
  if ((size_t)index < c->p_cap) {
    c->p_t[index] = t;
    memcpy(c->p_u + (size_t)index * c->w, c->row, c->w * sizeof *c->row);
    c->rows = (size_t)index + 1;
  }
  for (size_t r = 0; r < c->w; r++) c->scale = fmax(c->scale, fabs(c->row[r]));
  /* the Galerkin run has this sample (it may have blown up earlier) */
  if ((size_t)index < c->g_count && fabs(c->g_t[index] - t) <= 1e-9 * fmax(1, fabs(t))) {
    const double *g = c->g_u + (size_t)index * c->n;
    double d = 0, n2 = 0;
    for (size_t r = 0; r < c->n; r++) {
      d += (g[r] - c->amp[r]) * (g[r] - c->amp[r]);
      n2 += c->amp[r] * c->amp[r];
    }
    c->max_diff = fmax(c->max_diff, sqrt(d));
    c->max_norm = fmax(c->max_norm, sqrt(n2));
  }
  if (c->out) {
    afsim_status s;
    if ((s = afsim_h5out_append_row(c->out, "pde/a", (size_t)M, c->amp, err)) != AFSIM_OK) return s;
    if ((s = afsim_h5out_append_row(c->out, "pde/i", (size_t)M, c->amp + M, err)) != AFSIM_OK) return s;
  }
  return AFSIM_OK;
}

static afsim_status compare_with_pde(run_ctx *c, const afsim_driver_opts *dopt, afsim_error *err) {
  afsim_galerkin_run_result *res = c->res;
  const int M = c->M;
  afsim_pde *pde;
  afsim_config pcfg = *c->cfg;
  if (c->opts->pde_stress == 1) pcfg.model.stress = AFSIM_STRESS_LINEAR;
  if (c->opts->pde_stress == 2) pcfg.model.stress = AFSIM_STRESS_SATURATING; /* the paper's Eq. (6) */
  res->pde_stress_saturating = pcfg.model.stress == AFSIM_STRESS_SATURATING;
  afsim_status st = afsim_pde_create(&pde, &pcfg, err);
  if (st != AFSIM_OK) return st;
  const size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde), nm = len / 4;
  if ((size_t)M >= nm - 1) {
    afsim_pde_free(pde);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--pde: domain.N = %zu resolves fewer than %d modes", np, M + 1);
  }
  double *A = malloc(np * sizeof *A), *Iv = malloc(np * sizeof *Iv), *u = malloc(len * sizeof *u);
  const size_t K = nm - 2 < PDE_REGIME_MODES ? nm - 2 : PDE_REGIME_MODES; /* modes 1..K, below Nyquist */
  pde_ctx pc = {.pde = pde, .M = M, .n = c->n, .nm = nm, .A0 = c->cfg->model.A0, .g_t = c->t_hist,
                .g_u = c->u_hist, .g_count = c->count, .amp = malloc(c->n * sizeof(double)), .p_cap = c->cap,
                .K = K, .w = 4 * K + 1, .row = malloc((4 * K + 1) * sizeof(double)),
                .p_t = malloc(c->cap * sizeof(double)), .p_u = malloc(c->cap * (4 * K + 1) * sizeof(double)),
                .out = c->out};
  if (!A || !Iv || !u || !pc.amp || !pc.row || !pc.p_t || !pc.p_u) {
    st = afsim_error_set(err, AFSIM_ERR_NOMEM, "--pde: out of memory");
    goto done;
  }
  afsim_galerkin_reconstruct(c->g, c->u_hist, np, A, Iv); /* sample 0 is the initial state */
  afsim_pde_from_physical(pde, A, Iv, u);
  afsim_driver_opts pde_opt = *dopt;
  pde_opt.h_min = 0;             /* the driver's default for the PDE */
  pde_opt.stop = c->opts->stop;  /* the user's flag itself: no progress callback here */
  afsim_observer obs = {.ctx = &pc, .sample = on_pde_sample};
  afsim_error e;
  st = afsim_integrate(afsim_pde_system(pde), u, &pde_opt, &obs, &res->pde_stats, NULL, &e);
  if (st == AFSIM_ERR_RUN) {
    snprintf(res->pde_status, sizeof res->pde_status, "failed: %s", e.msg);
    st = AFSIM_OK; /* the reduced run stands; the report says the PDE failed */
  } else if (st != AFSIM_OK) {
    *err = e;
    goto done;
  } else {
    snprintf(res->pde_status, sizeof res->pde_status, "complete");
  }
  res->pde_done = 1;
  res->pde_max_rel_diff = pc.max_norm > 0 ? pc.max_diff / pc.max_norm : NAN;
  /* where the PDE's perturbation energy sits at the end */
  const double *w = afsim_spectral_weight(afsim_pde_spectral(pde));
  double total = 0, inside = 0, sine = 0;
  for (int s = 0; s < 2; s++)
    for (size_t m = 1; m < nm; m++) {
      double re = u[2 * (s * nm + m)], im = u[2 * (s * nm + m) + 1];
      total += w[m] * (re * re + im * im);
      sine += w[m] * im * im;
      if (m <= (size_t)M) inside += w[m] * re * re;
    }
  res->pde_outside_fraction = total > 0 ? (total - inside) / total : 0;
  res->pde_sine_fraction = total > 0 ? sine / total : 0;
  res->pde_mean_shift = afsim_pde_mean(pde, u, 0) - c->cfg->model.A0;
  if (strcmp(res->pde_status, "complete") == 0)
    judge(pc.p_t, pc.p_u, pc.rows, pc.w, c->transient, pc.scale, &res->pde_regime);
  else res->pde_regime.regime = AFSIM_REGIME_DIVERGED;
done:
  free(A);
  free(Iv);
  free(u);
  free(pc.amp);
  free(pc.row);
  free(pc.p_t);
  free(pc.p_u);
  afsim_pde_free(pde);
  return st;
}

/* ---- the run ---- */

static afsim_status close_output(run_ctx *c, const char *status, afsim_error *err) {
  afsim_galerkin_run_result *res = c->res;
  const int M = c->M;
  afsim_status st = AFSIM_OK;
  double k[AFSIM_GALERKIN_MAX_MODES], eig[4 * AFSIM_GALERKIN_MAX_MODES];
  for (int n = 1; n <= M; n++) k[n - 1] = afsim_galerkin_wavenumber(c->g, n);
  for (int q = 0; q < 2 * M; q++) {
    eig[2 * q] = res->lin_re[q];
    eig[2 * q + 1] = res->lin_im[q];
  }
  size_t dk[1] = {(size_t)M}, de[2] = {2 * (size_t)M, 2};
  const afsim_stats *s = &res->stats;
#define TRY(call) \
  if (st == AFSIM_OK) st = (call)
  TRY(afsim_h5out_doubles(c->out, "k", 1, dk, k, err));
  TRY(afsim_h5out_doubles(c->out, "linear_eigenvalues", 2, de, eig, err));
  TRY(afsim_h5out_attr_string(c->out, "status", status, err));
  TRY(afsim_h5out_attr_double(c->out, "steps", (double)s->steps, err));
  TRY(afsim_h5out_attr_double(c->out, "rejected", (double)s->rejected, err));
  TRY(afsim_h5out_attr_double(c->out, "rhs_evals", (double)s->rhs_evals, err));
  TRY(afsim_h5out_attr_double(c->out, "wall_s", s->wall_s, err));
  TRY(afsim_h5out_attr_double(c->out, "h_min", s->h_min, err));
  TRY(afsim_h5out_attr_double(c->out, "h_max", s->h_max, err));
  TRY(afsim_h5out_attr_double(c->out, "t_end", s->t_end, err));
  TRY(afsim_h5out_attr_string(c->out, "regime", afsim_regime_name(res->regime.regime), err));
  TRY(afsim_h5out_attr_double(c->out, "regime.period", res->regime.period, err));
  TRY(afsim_h5out_attr_double(c->out, "regime.transient", c->transient, err));
  if (res->pde_done) {
    TRY(afsim_h5out_attr_string(c->out, "pde.status", res->pde_status, err));
    TRY(afsim_h5out_attr_string(c->out, "pde.stress", res->pde_stress_saturating ? "saturating" : "linear", err));
    TRY(afsim_h5out_attr_string(c->out, "pde.regime", afsim_regime_name(res->pde_regime.regime), err));
    TRY(afsim_h5out_attr_double(c->out, "pde.regime.period", res->pde_regime.period, err));
    TRY(afsim_h5out_attr_double(c->out, "pde.max_rel_diff", res->pde_max_rel_diff, err));
    TRY(afsim_h5out_attr_double(c->out, "pde.outside_fraction", res->pde_outside_fraction, err));
    TRY(afsim_h5out_attr_double(c->out, "pde.sine_fraction", res->pde_sine_fraction, err));
    TRY(afsim_h5out_attr_double(c->out, "pde.mean_shift", res->pde_mean_shift, err));
  }
#undef TRY
  if (st != AFSIM_OK) {
    afsim_h5out_discard(c->out);
    c->out = NULL;
    return st;
  }
  st = afsim_h5out_close(c->out, err);
  c->out = NULL;
  if (st == AFSIM_OK) snprintf(res->output, sizeof res->output, "%s", c->opts->output);
  return st;
}

/* Sizes and buffers of a run, the field's cosine table, the initial data in *u_out and the
 * linear eigenvalues; the caller frees *u_out, *ini_out and the buffers, also on failure. */
static afsim_status prepare_run(run_ctx *c, double **u_out, char **ini_out, afsim_error *err) {
  const afsim_config *cfg = c->cfg;
  const afsim_galerkin_run_opts *opts = c->opts;
  const int M = c->M;
  const size_t n = c->n = afsim_galerkin_state_len(c->g);
  const double T = cfg->time.T, every = cfg->output.every;
  c->transient = isnan(opts->transient) ? 0.5 * T : opts->transient;
  c->store_all = opts->png_prefix != NULL || opts->compare_pde;
  c->cap = (size_t)floor(T / every + 1e-9) + 3;
  if (!c->store_all) c->cap = (size_t)fmin(floor(fmax(T - c->transient, 0) / every + 1e-9) + 3, REGIME_MAX_SAMPLES);
  double *u = *u_out = calloc(n, sizeof *u);
  c->t_hist = malloc(c->cap * sizeof(double));
  c->u_hist = malloc(c->cap * n * sizeof(double));
  c->cos_table = malloc(FIELD_POINTS * (size_t)M * sizeof(double));
  char *ini = *ini_out = afsim_config_to_ini(cfg);
  c->config_text = ini;
  if (!u || !c->t_hist || !c->u_hist || !c->cos_table || !ini)
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory for %zu samples of %d modes", c->cap, M);
  for (size_t j = 0; j < FIELD_POINTS; j++)
    for (int n = 1; n <= M; n++)
      c->cos_table[j * (size_t)M + n - 1] = cos(afsim_galerkin_wavenumber(c->g, n) * cfg->domain.L * (double)j / FIELD_POINTS);
  if (opts->u0) memcpy(u, opts->u0, n * sizeof *u);
  else u[0] = 0.01; /* the default initial data: A_1 = 0.01 */
  return afsim_galerkin_linear_eigenvalues(c->g, c->res->lin_re, c->res->lin_im, err);
}

/* The status after a later step: its failure (message later_err, copied to *run_err) replaces a success. */
static afsim_status keep_first_failure(afsim_status st, afsim_status later, const afsim_error *later_err,
                                       afsim_error *run_err) {
  if (st == AFSIM_OK && later != AFSIM_OK) {
    st = later;
    *run_err = *later_err;
  }
  return st;
}

/* The figures of a finished or blown-up run (st: the run's status so far); returns the new status,
 * a figure's failure replacing a success (its message in *run_err). */
static afsim_status draw_figures(run_ctx *c, afsim_status st, afsim_error *run_err) {
  const size_t n = c->n;
  if (!((st == AFSIM_OK || st == AFSIM_ERR_RUN) && c->opts->png_prefix && c->count >= 2)) return st;
  /* a blown-up run is drawn up to its last sample too */
  afsim_error ferr;
  /* a blown-up run: its whole trajectory, up to the first sample with an amplitude above
   * 10 max(A0, I0) (the last samples before a blow-up would fill the axes) */
  double t_fig = st == AFSIM_OK ? c->transient : 0;
  size_t n_fig = c->count;
  if (st != AFSIM_OK) {
    const double bound = 10 * fmax(c->cfg->model.A0, c->cfg->model.I0);
    for (size_t k = 0; k < c->count && n_fig == c->count; k++)
      for (size_t r = 0; r < n; r++)
        if (fabs(c->u_hist[k * n + r]) > bound) n_fig = k;
    if (n_fig < 2) n_fig = c->count < 2 ? c->count : 2;
  }
  afsim_status fst = afsim_galerkin_figures(c->g, c->opts->png_prefix, n_fig, c->t_hist, c->u_hist, t_fig, &ferr);
  return keep_first_failure(st, fst, &ferr, run_err);
}

/* Closes the result file (if any) with the run's status as text; returns the new status, a
 * failure to close replacing a success (its message in *run_err). */
static afsim_status finish_output(run_ctx *c, afsim_status st, afsim_error *run_err) {
  if (!c->out) return st;
  char status[AFSIM_MSG_LEN + 16];
  if (st == AFSIM_OK) snprintf(status, sizeof status, "complete");
  else if (st == AFSIM_INTERRUPTED) snprintf(status, sizeof status, "interrupted");
  else snprintf(status, sizeof status, "failed: %.*s", AFSIM_MSG_LEN - 1, run_err->msg);
  afsim_error cerr;
  afsim_status cst = close_output(c, status, &cerr);
  return keep_first_failure(st, cst, &cerr, run_err);
}

/* Integrates from u, fills the result (final state, regime), then the PDE comparison, the
 * figures and the result file's status. */
static afsim_status run_and_report(run_ctx *c, const afsim_stepper_type *stepper, double *u, afsim_error *err) {
  const afsim_config *cfg = c->cfg;
  afsim_galerkin_run_result *res = c->res;
  const int M = c->M;
  const size_t n = c->n;
  afsim_driver_opts dopt = {.stepper = stepper, .t0 = 0, .T = cfg->time.T, .dt = cfg->time.dt,
                            .every = cfg->output.every, .first_sample_index = 0, .sample_at_start = 1,
                            .rtol = cfg->time.rtol, .atol = cfg->time.atol, .stop = &c->stop_any,
                            .h_min = GALERKIN_H_MIN};
  afsim_observer obs = {.ctx = c, .sample = on_sample, .progress = on_progress};
  afsim_error run_err;
  afsim_error_clear(&run_err);
  afsim_status st = afsim_integrate(afsim_galerkin_system(c->g), u, &dopt, &obs, &res->stats, NULL, &run_err);
  if (st == AFSIM_INTERRUPTED && c->runaway) {
    st = afsim_error_set(&run_err, AFSIM_ERR_RUN,
                         "t = %.6g: the step size fell to %.3g (below %g): the truncation runs away", c->runaway_t,
                         c->runaway_h, GALERKIN_H_MIN);
  }
  afsim_galerkin_strain_rate(c->g, u, res->eps);
  memcpy(res->a, u, (size_t)M * sizeof *u);
  memcpy(res->i, u + M, (size_t)M * sizeof *u);
  res->a0 = n > 2 * (size_t)M ? u[2 * M] : 0;
  unroll_ring(c);
  if (st == AFSIM_OK) judge(c->t_hist, c->u_hist, c->count, n, c->transient, c->scale, &res->regime);
  else if (st == AFSIM_ERR_RUN) res->regime.regime = AFSIM_REGIME_DIVERGED; /* blow-up */
  if (st != AFSIM_OK) res->regime.mismatch = NAN;
  res->t_final = res->stats.t_end; /* the time of the state in res->a, res->i (the last good one) */
  if ((st == AFSIM_OK || st == AFSIM_ERR_RUN) && c->opts->compare_pde && c->count >= 1) {
    /* the PDE runs also when the truncation blew up: that is a result to compare */
    afsim_error perr;
    afsim_status pst = compare_with_pde(c, &dopt, &perr);
    if (pst != AFSIM_OK) {
      st = pst;
      run_err = perr;
    }
  }
  st = draw_figures(c, st, &run_err);
  st = finish_output(c, st, &run_err);
  if (st != AFSIM_OK && err) *err = run_err;
  if (st == AFSIM_INTERRUPTED && err) afsim_error_set(err, st, "interrupted at t = %g", res->stats.t_end);
  return st;
}

afsim_status afsim_galerkin_simulate(const afsim_config *cfg, const afsim_galerkin_run_opts *opts,
                                     afsim_galerkin_run_result *res, afsim_error *err) {
  memset(res, 0, sizeof *res);
  res->A_min = INFINITY;
  res->A_max = -INFINITY;
  res->regime.regime = AFSIM_REGIME_UNRESOLVED;
  res->regime.period = res->pde_regime.period = NAN;
  if (cfg->domain.dim != 1)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "domain.dim = %d: the Galerkin models are one-dimensional",
                           cfg->domain.dim);
  const afsim_stepper_type *stepper = afsim_stepper_lookup(cfg->time.scheme);
  if (!stepper) return afsim_error_set(err, AFSIM_ERR_INPUT, "time.scheme = '%s': unknown", cfg->time.scheme);
  run_ctx c = {.cfg = cfg, .opts = opts, .res = res, .M = opts->modes};
  afsim_status st = afsim_galerkin_create(&c.g, &cfg->model, cfg->domain.L, opts->modes, opts->variant,
                                         opts->mean ? AFSIM_GALERKIN_MEAN : 0, err);
  if (st != AFSIM_OK) return st;
  double *u = NULL;
  char *ini = NULL;
  st = prepare_run(&c, &u, &ini, err);
  if (st == AFSIM_OK) st = run_and_report(&c, stepper, u, err);
  if (c.out) afsim_h5out_discard(c.out);
  free(u);
  free(c.t_hist);
  free(c.u_hist);
  free(c.cos_table);
  free(ini);
  afsim_galerkin_free(c.g);
  return st;
}
