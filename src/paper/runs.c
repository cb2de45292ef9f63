/* The runs of `afsim paper`: every simulation, Galerkin model, sweep and bifurcation
 * diagram the figures need, named once (a run two figures share is computed once), with
 * the paper's parameters (the same as the examples/ file named) and their --quick
 * reductions; how one job of a run is executed in a child process and cached. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "afsim/analysis.h"
#include "afsim/galerkin.h"
#include "afsim/io.h"
#include "afsim/run.h"
#include "afsim/sweep.h"
#include "afsim/run_stats.h"
#include "paper_internal.h"

/* 1D runs: L = 150, R = 1, alpha = 0.1, a Gaussian bump at the centre (defaults). Costs are
 * seconds on a quiet core (measured, loaded machine, divided by ~2; 2D and sweeps: CPU
 * seconds measured with the tolerances below).
 * Time tolerances (docs/numerics.md, "Time tolerances of the paper's runs"): the named 1D
 * runs keep the defaults (rtol 1e-6, atol 1e-9: their samples keep I >= -1e-6); the 2D
 * runs and the sweeps use TOL_FIG, with which their figures' values are unchanged (2D: to
 * 4 digits) or within the spread between two realizations (S and class of a chaotic
 * sweep point), for 3-5 times fewer steps. */
#define TOL_FIG "time.rtol=1e-4 time.atol=1e-6 "
#define BASE1 "model.R=1 model.alpha=0.1 domain.L=150 init.type=gauss "
#define BASE2 "domain.dim=2 model.R=1 model.alpha=0.1 model.eps=3 time.scheme=adaptive " TOL_FIG
#define GAL "model.R=1 model.alpha=0.1 model.stress=linear domain.dealias=2/3 time.rtol=1e-9 time.atol=1e-12 output.every=0.1 "

const paper_run_def paper_runs[] = {
    /* ---- 1D simulations ---- */
    {"pe18", PAPER_SIM, BASE1 "model.Pe=18 model.beta=3 domain.N=512 time.T=200 output.every=0.5",
     "time.T=40", NULL, NULL, "fig1b_pulsatory.ini", 2},
    {"pe27", PAPER_SIM, BASE1 "model.Pe=27 model.beta=3 domain.N=1024 domain.dealias=2/3 time.T=200 output.every=0.2",
     "time.T=30", NULL, NULL, "fig5_pe27.ini", 6},
    {"pe35", PAPER_SIM, BASE1 "model.Pe=35 model.beta=3 domain.N=1024 domain.dealias=2/3 time.T=200 output.every=0.2",
     "time.T=40", NULL, NULL, "fig1c_chimera.ini", 6},
    {"pe39", PAPER_SIM, BASE1 "model.Pe=39 model.beta=3 domain.N=1024 domain.dealias=2/3 time.T=200 output.every=0.2",
     "time.T=30", NULL, NULL, "fig5_pe39.ini", 7},
    {"pe48", PAPER_SIM, BASE1 "model.Pe=48 model.beta=3 domain.N=2048 domain.dealias=2/3 time.T=200 output.every=0.2",
     "time.T=20", NULL, NULL, "fig1d_chaos.ini", 25},
    {"pe35_n512", PAPER_SIM, BASE1 "model.Pe=35 model.beta=3 domain.N=512 time.T=200 output.every=0.2",
     "time.T=30", NULL, NULL, "", 3},
    {"b05pe5", PAPER_SIM, BASE1 "model.Pe=5 model.beta=0.5 domain.N=512 time.T=200 output.every=0.5",
     "time.T=60", NULL, NULL, "fig2b_stationary.ini", 1},
    {"b175pe14", PAPER_SIM, BASE1 "model.Pe=14 model.beta=1.75 domain.N=512 time.T=200 output.every=0.5",
     "time.T=60", NULL, NULL, "fig2c_pulsatory.ini", 1.5},
    {"b175pe17", PAPER_SIM, BASE1 "model.Pe=17 model.beta=1.75 domain.N=512 time.T=200 output.every=0.5",
     "time.T=60", NULL, NULL, "fig2d.ini", 2},
    {"b15pe13", PAPER_SIM, BASE1 "model.Pe=13 model.beta=1.5 domain.N=512 time.T=400 output.every=0.2",
     "time.T=80", NULL, NULL, "fig4.ini", 3},
    {"b12pe13", PAPER_SIM, BASE1 "model.Pe=13 model.beta=1.2 domain.N=512 time.T=400 output.every=0.2",
     "time.T=80", NULL, NULL, "fig6.ini", 3},
    {"pe32", PAPER_SIM, BASE1 "model.Pe=32 model.beta=3 domain.N=1024 domain.dealias=2/3 time.T=100 output.every=0.25",
     "time.T=30 output.every=0.1", NULL, NULL, "fig7_three_regime.ini", 3},
    {"b2pe21", PAPER_SIM, BASE1 "model.Pe=21 model.beta=2 domain.N=1024 domain.dealias=2/3 time.T=1100 output.every=1",
     "time.T=80 output.every=0.25", NULL, NULL, "fig8_robust_chimera.ini", 20},
    {"b12pe20", PAPER_SIM, BASE1 "model.Pe=20 model.beta=1.2 domain.N=1024 domain.dealias=2/3 time.T=400 output.every=0.2",
     "time.T=40", NULL, NULL, "fig10.ini", 8},
    {"b3pe15", PAPER_SIM, BASE1 "model.Pe=15 model.beta=3 domain.N=512 time.T=400 output.every=0.2",
     "time.T=80", NULL, NULL, "fig16.ini", 3},
    {"b12pe18", PAPER_SIM, BASE1 "model.Pe=18 model.beta=1.2 domain.N=1024 domain.dealias=2/3 time.T=400 output.every=0.2",
     "time.T=40", NULL, NULL, "", 8},
    /* ---- 2D simulations (Sec. 5) ---- */
    {"c2d_central", PAPER_SIM,
     BASE2 "model.Pe=40 model.beta=3 domain.Lx=5 domain.Ly=5 domain.Nx=160 domain.Ny=160 time.T=60 "
           "output.every=0.25 output.snapshots=58,58.5,59,59.5,60",
     "domain.Nx=48 domain.Ny=48 time.T=4 output.every=0.05 output.snapshots=2,2.5,3,3.5,4", NULL, NULL,
     "fig11_central.ini", 7},
    {"c2d_two", PAPER_SIM,
     BASE2 "model.Pe=40 model.beta=3 domain.Lx=5 domain.Ly=5 domain.Nx=160 domain.Ny=160 time.T=60 init.type=gauss2 "
           "init.seed=3 output.every=0.25 output.snapshots=58,58.5,59,59.5,60",
     "domain.Nx=48 domain.Ny=48 time.T=4 output.every=0.05 output.snapshots=2,2.5,3,3.5,4", NULL, NULL,
     "fig11_two_random.ini", 8},
    {"c2d_band", PAPER_SIM,
     BASE2 "model.Pe=40 model.beta=3 domain.Lx=20 domain.Ly=5 domain.Nx=640 domain.Ny=160 time.T=60 "
           "output.every=0.25 output.snapshots=57.75,58.5,59.25,60",
     "domain.Nx=128 domain.Ny=32 time.T=4 output.every=0.05 output.snapshots=1.75,2.5,3.25,4", NULL, NULL,
     "fig12.ini", 46},
    {"c2d_pe80", PAPER_SIM,
     BASE2 "model.Pe=80 model.beta=3 domain.Lx=5 domain.Ly=5 domain.Nx=160 domain.Ny=160 time.T=50 "
           "output.every=0.25 output.section_y=2.5",
     "domain.Nx=48 domain.Ny=48 time.T=4 output.every=0.05", NULL, NULL, "fig13_pe80.ini", 19},
    {"c2d_pe50", PAPER_SIM,
     BASE2 "model.Pe=50 model.beta=3 domain.Lx=15 domain.Ly=15 domain.Nx=480 domain.Ny=480 time.T=60 "
           "output.every=0.5 output.section_y=7.5",
     "domain.Nx=96 domain.Ny=96 time.T=4 output.every=0.05", NULL, NULL, "fig13_pe50.ini", 118},
    /* ---- Galerkin models (Appendix A): spec "modes variant mean" ---- */
/* One Galerkin model: Pe, beta, L, N of the PDE it projects, spec "modes variant mean". */
#define GRUN(name, pe, beta, L, N, spec, example)                                                               \
  {name, PAPER_GALERKIN, GAL "model.Pe=" #pe " model.beta=" #beta " domain.L=" #L " domain.N=" #N " time.T=1000", \
   "time.T=100", spec, NULL, example, 1}
    GRUN("g2_pe20_paper", 20, 1.75, 50, 512, "2 paper 0", "fig14.ini"),
    GRUN("g2_pe20_proj", 20, 1.75, 50, 512, "2 projected 0", "fig14.ini"),
    GRUN("g2_pe40_paper", 40, 1.75, 50, 512, "2 paper 0", "fig14.ini"),
    GRUN("g2_pe40_proj", 40, 1.75, 50, 512, "2 projected 0", "fig14.ini"),
    GRUN("g2_pe50_paper", 50, 1.75, 50, 512, "2 paper 0", "fig14.ini"),
    GRUN("g2_pe50_proj", 50, 1.75, 50, 512, "2 projected 0", "fig14.ini"),
    GRUN("g2_pe58_paper", 58, 1.75, 50, 512, "2 paper 0", "fig14.ini"),
    GRUN("g2_pe58_proj", 58, 1.75, 50, 512, "2 projected 0", "fig14.ini"),
    GRUN("g2_pe68_paper", 68, 1.75, 50, 512, "2 paper 0", "fig14.ini"),
    GRUN("g2_pe68_proj", 68, 1.75, 50, 512, "2 projected 0", "fig14.ini"),
    GRUN("g15a_paper", 27, 3, 50, 256, "2 paper 0", "fig15.ini"),
    GRUN("g15a_proj", 27, 3, 50, 256, "2 projected 0", "fig15.ini"),
    GRUN("g15b_paper", 33, 3, 50, 256, "2 paper 0", "fig15.ini"),
    GRUN("g15b_proj", 33, 3, 50, 256, "2 projected 0", "fig15.ini"),
    GRUN("g3_pe11", 11, 2, 25, 256, "3 projected 0", "fig15.ini"),
    GRUN("g3_pe12", 12, 2, 40, 256, "3 projected 0", "fig15.ini"),
#undef GRUN
    /* ---- sweeps: spec = --vary specifications separated by ';' ---- */
    {"s_vs_pe", PAPER_SWEEP,
     "model.beta=2 model.alpha=0.1 domain.L=150 domain.N=512 time.T=1000 time.scheme=adaptive " TOL_FIG
     "init.type=gauss output.every=0.5",
     "time.T=150", "model.R=1,0.25;model.Pe:10:30:21", "model.R=1,0.25;model.Pe:10:30:6", "fig9_sweep.ini", 25},
    {"symbols", PAPER_SWEEP,
     "model.R=1 model.alpha=0.1 domain.L=150 domain.N=512 time.T=500 time.scheme=adaptive " TOL_FIG
     "init.type=gauss output.every=0.5",
     "time.T=100", "model.beta:0.5:3:6;model.Pe:4:36:9", "model.beta:0.5:3:3;model.Pe:4:36:5", "fig2a_symbols.ini",
     15},
    /* ---- bifurcation diagram (Fig. 1a inset): spec = KEY:start:stop:count ---- */
    {"bif", PAPER_BIF,
     "model.beta=3 model.alpha=0.1 model.R=1 domain.L=150 domain.N=256 time.T=1500 output.every=0.25",
     "time.T=400", "model.Pe:11:14:31", "model.Pe:11:14:7", "", 3},
};
const size_t paper_nruns = sizeof paper_runs / sizeof paper_runs[0];

const paper_run_def *paper_run_lookup(const char *id) {
  for (size_t i = 0; i < paper_nruns; i++)
    if (strcmp(paper_runs[i].id, id) == 0) return &paper_runs[i];
  return NULL;
}

static afsim_status apply_sets(afsim_config *cfg, const char *sets, afsim_error *err) {
  if (!sets) return AFSIM_OK;
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", sets);
  for (char *save = NULL, *tok = strtok_r(buf, " ", &save); tok; tok = strtok_r(NULL, " ", &save)) {
    afsim_status st = afsim_config_set(cfg, tok, err);
    if (st != AFSIM_OK) return st;
  }
  return AFSIM_OK;
}

/* --quick is a smoke test of the whole machinery at reduced T and grids, marked quick on
 * every figure: its PDE runs keep the reduced grid (domain.refine = off) instead of being
 * refined to the grid each field needs (the full report's default, domain.refine = auto),
 * which would make the two-minute report a half-hour one. */
#define PAPER_QUICK_GRID "domain.refine=off"

static int quick_grid_applies(const paper_run_def *r) { return r->kind != PAPER_GALERKIN; }

afsim_status paper_run_config(const paper_run_def *r, int quick, afsim_config *cfg, afsim_error *err) {
  afsim_config_defaults(cfg);
  afsim_status st = apply_sets(cfg, r->sets, err);
  if (st == AFSIM_OK && quick) st = apply_sets(cfg, r->quick, err);
  if (st == AFSIM_OK && quick && quick_grid_applies(r)) st = afsim_config_set(cfg, PAPER_QUICK_GRID, err);
  if (st == AFSIM_OK && r->kind != PAPER_SWEEP) st = afsim_config_finalize(cfg, err);
  if (st != AFSIM_OK && err) {
    char msg[AFSIM_MSG_LEN];
    snprintf(msg, sizeof msg, "%s", err->msg);
    afsim_error_set(err, st, "run %s: %.900s", r->id, msg);
  }
  return st;
}

static const char *spec_of(const paper_run_def *r, int quick) {
  return quick && r->quick_spec ? r->quick_spec : r->spec;
}

/* Sweep plan of a run (spec's ';'-separated axes). */
afsim_status paper_run_sweep_plan(const paper_run_def *r, int quick, afsim_sweep_plan **plan, afsim_error *err) {
  afsim_config base;
  afsim_config_defaults(&base);
  afsim_status st = apply_sets(&base, r->sets, err);
  if (st == AFSIM_OK && quick) st = apply_sets(&base, r->quick, err);
  if (st == AFSIM_OK && quick) st = afsim_config_set(&base, PAPER_QUICK_GRID, err);
  if (st != AFSIM_OK) return st;
  char buf[512];
  snprintf(buf, sizeof buf, "%s", spec_of(r, quick));
  const char *vary[AFSIM_SWEEP_MAX_AXES];
  size_t nvary = 0;
  for (char *save = NULL, *tok = strtok_r(buf, ";", &save); tok && nvary < AFSIM_SWEEP_MAX_AXES;
       tok = strtok_r(NULL, ";", &save))
    vary[nvary++] = tok;
  afsim_sweep_spec spec = {.base = &base, .vary = vary, .nvary = nvary, .analyze = "incoherence,classify"};
  return afsim_sweep_plan_create(plan, &spec, err);
}

/* Bifurcation values of spec KEY:start:stop:count. */
static afsim_status bif_values(const paper_run_def *r, int quick, char *key, size_t keylen, double *values,
                               size_t max, size_t *n, afsim_error *err) {
  const char *s = spec_of(r, quick);
  const char *c = strchr(s, ':');
  double a, b;
  int count;
  if (!c || sscanf(c, ":%lf:%lf:%d", &a, &b, &count) != 3 || count < 2 || (size_t)count > max)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "run %s: bad bifurcation spec '%s'", r->id, s);
  snprintf(key, keylen, "%.*s", (int)(c - s), s);
  for (int i = 0; i < count; i++) values[i] = a + (b - a) * i / (count - 1);
  *n = (size_t)count;
  return AFSIM_OK;
}

afsim_status paper_run_count(const paper_run_def *r, int quick, size_t *count, afsim_error *err) {
  *count = 1;
  if (r->kind == PAPER_SWEEP) {
    afsim_sweep_plan *plan;
    afsim_status st = paper_run_sweep_plan(r, quick, &plan, err);
    if (st != AFSIM_OK) return st;
    *count = plan->nruns;
    afsim_sweep_plan_free(plan);
  } else if (r->kind == PAPER_BIF) {
    char key[64];
    double v[256];
    return bif_values(r, quick, key, sizeof key, v, 256, count, err);
  }
  return AFSIM_OK;
}

/* " --set KEY=VALUE" for every key of cfg that differs from the defaults (output.file left out). */
static void append(char *buf, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void append(char *buf, size_t len, const char *fmt, ...) {
  size_t used = strlen(buf);
  if (used + 1 >= len) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf + used, len - used, fmt, ap);
  va_end(ap);
}

static void set_list(const char *sets, char *buf, size_t len) {
  char tmp[1024];
  snprintf(tmp, sizeof tmp, "%s", sets ? sets : "");
  for (char *save = NULL, *tok = strtok_r(tmp, " ", &save); tok; tok = strtok_r(NULL, " ", &save))
    append(buf, len, " --set %s", tok);
}

void paper_run_command(const paper_run_def *r, int quick, char *buf, size_t len) {
  buf[0] = '\0';
  const char *s = spec_of(r, quick);
  switch (r->kind) {
  case PAPER_SIM: append(buf, len, "afsim run"); break;
  case PAPER_GALERKIN: {
    int modes = 2, mean = 0;
    char variant[32] = "projected";
    sscanf(s, "%d %31s %d", &modes, variant, &mean);
    append(buf, len, "afsim galerkin --modes %d --variant %s%s", modes, variant, mean ? " --mean" : "");
    break;
  }
  case PAPER_SWEEP: {
    append(buf, len, "afsim sweep");
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", s);
    for (char *save = NULL, *tok = strtok_r(tmp, ";", &save); tok; tok = strtok_r(NULL, ";", &save))
      append(buf, len, " --vary %s", tok);
    append(buf, len, " --analyze incoherence,classify");
    break;
  }
  case PAPER_BIF: {
    double T = NAN;
    afsim_config cfg;
    afsim_error e;
    if (paper_run_config(r, quick, &cfg, &e) == AFSIM_OK) T = cfg.time.T;
    append(buf, len, "afsim bifurcation --vary %s --transient %g", s, T * 2.0 / 3.0);
    break;
  }
  }
  set_list(r->sets, buf, len);
  if (quick) set_list(r->quick, buf, len);
  if (quick && quick_grid_applies(r)) append(buf, len, " --set %s", PAPER_QUICK_GRID);
}

/* ---- execution of one job (in a child process) ---- */

/* CPU seconds of this (child) process so far: a child starts from zero at fork. */
static double self_cpu(void) {
  struct rusage ru;
  if (getrusage(RUSAGE_SELF, &ru) != 0) return NAN;
  return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
         1e-6 * (double)ru.ru_stime.tv_usec;
}

static afsim_status write_meta(const char *base, paper_values *vs, afsim_error *err) {
  paper_values_put(vs, "cpu_s", self_cpu(), NULL);
  char path[AFSIM_PATH_LEN + 16];
  snprintf(path, sizeof path, "%s.meta", base);
  return paper_meta_write(path, vs, err);
}

/* What every simulation job shares: its result file DIR/cache/HASH.h5, the error of the
 * call and its start time. */
typedef struct job_call {
  char file[AFSIM_PATH_LEN + 16];
  afsim_error e;
  double t0;
} job_call;

static void job_call_start(job_call *c, const char *base) {
  snprintf(c->file, sizeof c->file, "%s.h5", base);
  afsim_error_clear(&c->e);
  c->t0 = afsim_wall_time();
}

/* The outcome of the call into vs: a run that stopped (AFSIM_ERR_RUN: a blow-up, not
 * resolved) is a result, recorded with its message as "failed" (failed_value) and the
 * wall time; any other error is the job's error (returned, vs untouched). */
static afsim_status job_call_outcome(const job_call *c, afsim_status st, double failed_value, paper_values *vs,
                                     afsim_error *err) {
  if (st != AFSIM_OK && st != AFSIM_ERR_RUN) return afsim_error_set(err, st, "%s", c->e.msg);
  paper_values_put(vs, "failed", failed_value, st == AFSIM_OK ? "complete" : c->e.msg);
  paper_values_put(vs, "wall_s", afsim_wall_time() - c->t0, NULL);
  return AFSIM_OK;
}

static afsim_status exec_sim(const paper_run_def *r, int quick, const char *base, afsim_error *err) {
  afsim_config cfg;
  afsim_status st = paper_run_config(r, quick, &cfg, err);
  if (st != AFSIM_OK) return st;
  job_call c;
  job_call_start(&c, base);
  afsim_run_opts ro = {.output = c.file, .png = ""};
  afsim_run_result res;
  memset(&res, 0, sizeof res);
  st = afsim_simulate(&cfg, &ro, &res, &c.e);
  paper_values vs = {0};
  if ((st = job_call_outcome(&c, st, st == AFSIM_OK ? 0 : 1, &vs, err)) != AFSIM_OK) return st;
  /* the run statistics with the resolution summary of adaptive refinement (domain.refine =
   * auto: the grids the solver needed), as the run file's attributes of the same names */
  int dim = cfg.domain.dim == 2 ? 2 : 1;
  for (size_t i = 0; i < afsim_run_stat_count(); i++) {
    const afsim_run_stat *rs = afsim_run_stat_at(i);
    if (!rs->wall && afsim_run_stat_applies(rs, &res, dim))
      paper_values_put(&vs, afsim_run_stat_name(rs, dim), rs->get(&res), NULL);
  }
  if (cfg.domain.dim == 2) {
    paper_values_put(&vs, "Nx", cfg.domain.Nx, NULL);
    paper_values_put(&vs, "Ny", cfg.domain.Ny, NULL);
  } else {
    paper_values_put(&vs, "N", cfg.domain.N, NULL);
  }
  st = write_meta(base, &vs, err);
  paper_values_free(&vs);
  return st;
}

static afsim_status exec_galerkin(const paper_run_def *r, int quick, const char *base, afsim_error *err) {
  afsim_config cfg;
  afsim_status st = paper_run_config(r, quick, &cfg, err);
  if (st != AFSIM_OK) return st;
  int modes = 2, mean = 0;
  char variant[32] = "projected";
  sscanf(r->spec, "%d %31s %d", &modes, variant, &mean);
  afsim_galerkin_run_opts go = {.modes = modes, .mean = mean, .transient = NAN};
  if ((st = afsim_galerkin_variant_lookup(variant, &go.variant, err)) != AFSIM_OK) return st;
  job_call c;
  job_call_start(&c, base);
  go.output = c.file;
  go.png_prefix = base;
  afsim_galerkin_run_result res;
  memset(&res, 0, sizeof res);
  st = afsim_galerkin_simulate(&cfg, &go, &res, &c.e);
  int diverged = st != AFSIM_OK;
  paper_values vs = {0};
  /* a diverging reduced model is a result of the figure (its regime), not a failed run */
  if ((st = job_call_outcome(&c, st, 0, &vs, err)) != AFSIM_OK) return st;
  paper_values_put(&vs, "diverged", diverged, NULL);
  paper_values_put(&vs, "regime", res.regime.regime, afsim_regime_name(res.regime.regime));
  paper_values_put(&vs, "period", res.regime.period, NULL);
  paper_values_put(&vs, "A_min", res.A_min, NULL);
  paper_values_put(&vs, "A_max", res.A_max, NULL);
  paper_values_put(&vs, "t_final", res.t_final, NULL);
  paper_values_put(&vs, "modes", modes, NULL);
  st = write_meta(base, &vs, err);
  paper_values_free(&vs);
  return st;
}

static afsim_status exec_sweep(const paper_run_def *r, size_t index, int quick, const char *base, afsim_error *err) {
  afsim_sweep_plan *plan;
  afsim_status st = paper_run_sweep_plan(r, quick, &plan, err);
  if (st != AFSIM_OK) return st;
  afsim_sweep_record rec;
  double t0 = afsim_wall_time();
  st = afsim_sweep_run_one(plan, index, NULL, NULL, &rec, err);
  if (st == AFSIM_OK) {
    paper_values vs = {0};
    paper_values_put(&vs, "failed", 0, NULL);
    paper_values_put(&vs, "status", rec.status, rec.message);
    paper_values_put(&vs, "wall_s", afsim_wall_time() - t0, NULL);
    for (size_t c = 0; c < plan->ncols; c++) paper_values_put(&vs, plan->columns[c], rec.values[c], NULL);
    st = write_meta(base, &vs, err);
    paper_values_free(&vs);
  }
  afsim_sweep_plan_free(plan);
  return st;
}

static afsim_status exec_bif(const paper_run_def *r, size_t index, int quick, const char *base, afsim_error *err) {
  afsim_config cfg;
  afsim_status st = paper_run_config(r, quick, &cfg, err);
  if (st != AFSIM_OK) return st;
  char key[64];
  double values[256];
  size_t n;
  if ((st = bif_values(r, quick, key, sizeof key, values, 256, &n, err)) != AFSIM_OK) return st;
  if (index >= n) return afsim_error_set(err, AFSIM_ERR_INPUT, "run %s: no value %zu", r->id, index);
  afsim_bifurcation_opts o;
  afsim_bifurcation_defaults(&o);
  o.key = key;
  o.values = &values[index];
  o.nvalues = 1;
  o.threads = 1;
  o.transient = cfg.time.T * 2.0 / 3.0;
  afsim_bifurcation_result res;
  double t0 = afsim_wall_time();
  if ((st = afsim_bifurcation_run(&cfg, &o, &res, err)) != AFSIM_OK) return st;
  paper_values vs = {0};
  const afsim_bifurcation_point *p = &res.points[0];
  paper_values_put(&vs, "failed", 0, NULL);
  paper_values_put(&vs, "value", p->value, NULL);
  paper_values_put(&vs, "run_failed", p->failed, p->status);
  paper_values_put(&vs, "amplitude", p->amplitude, NULL);
  paper_values_put(&vs, "decay", p->decay, NULL);
  paper_values_put(&vs, "site_x", res.site_x, NULL);
  paper_values_put(&vs, "transient", res.transient, NULL);
  paper_values_put(&vs, "wall_s", afsim_wall_time() - t0, NULL);
  paper_values_put(&vs, "nextrema", (double)p->nextrema, NULL);
  for (size_t k = 0; k < p->nextrema; k++) {
    char name[32];
    snprintf(name, sizeof name, "e%zu", k);
    paper_values_put(&vs, name, p->extrema[k], NULL);
  }
  st = write_meta(base, &vs, err);
  paper_values_free(&vs);
  afsim_bifurcation_free(&res);
  return st;
}

afsim_status paper_run_execute(const paper_run_def *r, size_t index, int quick, const char *cache_base,
                               afsim_error *err) {
  switch (r->kind) {
  case PAPER_SIM: return exec_sim(r, quick, cache_base, err);
  case PAPER_GALERKIN: return exec_galerkin(r, quick, cache_base, err);
  case PAPER_SWEEP: return exec_sweep(r, index, quick, cache_base, err);
  case PAPER_BIF: return exec_bif(r, index, quick, cache_base, err);
  }
  return afsim_error_set(err, AFSIM_ERR_INPUT, "run %s: unknown kind", r->id);
}

/* The hash key text of job `index` of a run: kind, spec, index, resolved configuration, version. */
char *paper_run_key_text(const paper_run_def *r, size_t index, int quick, afsim_error *err) {
  afsim_config cfg;
  char *ini = NULL;
  if (r->kind == PAPER_SWEEP) {
    afsim_sweep_plan *plan;
    if (paper_run_sweep_plan(r, quick, &plan, err) != AFSIM_OK) return NULL;
    afsim_config c;
    if (afsim_sweep_run_config(plan, index, &c, err) == AFSIM_OK) ini = afsim_config_to_ini(&c);
    char fp[64];
    snprintf(fp, sizeof fp, "%llx", plan->fingerprint);
    afsim_sweep_plan_free(plan);
    if (!ini) return NULL;
    size_t len = strlen(ini) + 256;
    char *out = malloc(len);
    if (out) snprintf(out, len, "afsim %s sweep %s run %zu\n%s", afsim_version(), fp, index, ini);
    free(ini);
    return out;
  }
  if (paper_run_config(r, quick, &cfg, err) != AFSIM_OK) return NULL;
  ini = afsim_config_to_ini(&cfg);
  if (!ini) return NULL;
  /* the names of the values a simulation's meta keeps (the run statistics): a cached run from
   * a binary that kept other values is not reused */
  char stats[1024] = "";
  for (size_t i = 0, used = 0; i < afsim_run_stat_count() && used < sizeof stats; i++)
    used += (size_t)snprintf(stats + used, sizeof stats - used, " %s", afsim_run_stat_at(i)->name);
  size_t len = strlen(ini) + strlen(stats) + 512;
  char *out = malloc(len);
  if (out)
    snprintf(out, len, "afsim %s kind %d spec %s index %zu values%s\n%s", afsim_version(), (int)r->kind,
             spec_of(r, quick) ? spec_of(r, quick) : "", index, stats, ini);
  free(ini);
  return out;
}
