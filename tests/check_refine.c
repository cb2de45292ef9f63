/* Adaptive resolution (domain.refine = auto, src/core/run.c; the grid transfer itself:
 * test_refine.c): a run that needs a finer grid gets it and agrees with a fixed fine-grid run, N_max stops
 * keep their samples and name the cause, resume works across a refinement, the output grid
 * keeps its shape, 2D refines each direction on its own, a field that smooths out goes back
 * to coarser grids, and the watch changes nothing in a
 * run that never refines (bit for bit the fixed-grid run). */
#include <complex.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <unistd.h>

#include "afsim/io.h"
#include "afsim/pde.h"
#include "afsim/run.h"
#include "testutil.h"

/* The defaults, then sets[0..n), then extra[0..nextra) (later settings win). */
static void configure(afsim_config *cfg, const char *const *sets, size_t n, const char *const *extra, size_t nextra) {
  afsim_error err;
  afsim_config_defaults(cfg);
  for (size_t i = 0; i < n + nextra; i++) {
    const char *kv = i < n ? sets[i] : extra[i - n];
    CHECK_MSG(afsim_config_set(cfg, kv, &err) == AFSIM_OK, "%s", err.msg);
  }
  CHECK_MSG(afsim_config_finalize(cfg, &err) == AFSIM_OK, "%s", err.msg);
}

/* The pulsatory case of Fig. 1b on a short box, started far too coarse (N = 32, dx = 1.25). */
static const char *const coarse_case[] = {"domain.L=40", "domain.N=32", "time.T=12", "output.every=0.5",
                                          "time.rtol=1e-8"};
#define NCOARSE (sizeof coarse_case / sizeof coarse_case[0])

typedef struct field { long nt; size_t np; double *t, *A, *In; } field;

static field read_run(const char *path) {
  field f = {0};
  afsim_runreader *r;
  afsim_error err;
  CHECK_MSG(afsim_runreader_open(&r, path, &err) == AFSIM_OK, "%s", err.msg);
  f.nt = afsim_runreader_nt(r);
  f.np = afsim_runreader_npoints(r);
  f.t = malloc((size_t)f.nt * sizeof(double));
  f.A = malloc((size_t)f.nt * f.np * sizeof(double));
  f.In = malloc((size_t)f.nt * f.np * sizeof(double));
  CHECK(afsim_runreader_times(r, f.t, &err) == AFSIM_OK);
  CHECK(afsim_runreader_fields(r, "A", 0, f.nt, f.A, &err) == AFSIM_OK);
  CHECK(afsim_runreader_fields(r, "I", 0, f.nt, f.In, &err) == AFSIM_OK);
  afsim_runreader_close(r);
  return f;
}

static void field_free(field *f) {
  free(f->t);
  free(f->A);
  free(f->In);
}

static double attr(const char *path, const char *name) {
  afsim_runreader *r;
  afsim_error err;
  double v = NAN;
  if (afsim_runreader_open(&r, path, &err) != AFSIM_OK) return NAN;
  if (afsim_runreader_attr_double(r, name, &v, &err) != AFSIM_OK) v = NAN;
  afsim_runreader_close(r);
  return v;
}

/* Largest |a - b| over samples of equal times, b sampled every `stride` points. */
static double max_diff(const field *a, const field *b, size_t stride) {
  double d = 0;
  CHECK(a->nt == b->nt && a->np * stride == b->np);
  if (a->nt != b->nt || a->np * stride != b->np) return INFINITY;
  for (long k = 0; k < a->nt; k++)
    for (size_t j = 0; j < a->np; j++) {
      d = fmax(d, fabs(a->A[k * a->np + j] - b->A[k * b->np + j * stride]));
      d = fmax(d, fabs(a->In[k * a->np + j] - b->In[k * b->np + j * stride]));
    }
  return d;
}

static afsim_status run(const afsim_config *cfg, const char *path, afsim_run_result *res, afsim_error *err) {
  afsim_run_opts o = {.output = path, .png = ""};
  return afsim_simulate(cfg, &o, res, err);
}

/* A run of configure(sets, extra) into dir/name (path: its file name). */
static afsim_status run_case(const char *dir, const char *name, const char *const *sets, size_t n,
                             const char *const *extra, size_t nextra, char path[512], afsim_run_result *res,
                             afsim_error *err) {
  afsim_config cfg;
  configure(&cfg, sets, n, extra, nextra);
  snprintf(path, 512, "%s/%s", dir, name);
  return run(&cfg, path, res, err);
}

/* The coarse case refines, stays >= 0, and agrees with a fixed run on the finest grid it used
 * and on one twice as fine; samples stay on the starting grid; output.N = N/2 stores every
 * other point. */
static void test_needs_refinement(const char *dir) {
  afsim_error err;
  afsim_run_result res;
  char pa[512], pf[512], ph[512];
  afsim_status rc = run_case(dir, "auto.h5", coarse_case, NCOARSE, NULL, 0, pa, &res, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s", err.msg);
  int nused = (int)attr(pa, "N_used_max");
  CHECK_MSG(nused >= 128 && attr(pa, "refinements") >= 2, "N used %d after %g refinements", nused,
            attr(pa, "refinements"));
  field fa = read_run(pa);
  CHECK(fa.np == 32);
  double imin = INFINITY;
  for (long k = 0; k < fa.nt * (long)fa.np; k++) imin = fmin(imin, fa.In[k]);
  CHECK_MSG(imin >= -1e-6, "I = %.3g < 0 in a stored sample", imin);
  for (int twice = 0; twice < 2; twice++) {
    int n = nused << twice;
    char set[64], name[64];
    snprintf(set, sizeof set, "domain.N=%d", n);
    snprintf(name, sizeof name, "fixed%d.h5", n);
    const char *fixed[] = {set, "domain.refine=off"};
    CHECK(run_case(dir, name, coarse_case, NCOARSE, fixed, 2, pf, &res, &err) == AFSIM_OK);
    field ff = read_run(pf);
    double d = max_diff(&fa, &ff, (size_t)n / 32);
    printf("refined run vs fixed N = %d: max |diff| %.3g\n", n, d);
    CHECK_MSG(d < 2e-4, "refined run differs from fixed N = %d by %.3g", n, d);
    field_free(&ff);
  }
  /* output.N = 16: every other point of the 32-point output */
  const char *half[] = {"output.N=16"};
  CHECK(run_case(dir, "half.h5", coarse_case, NCOARSE, half, 1, ph, &res, &err) == AFSIM_OK);
  field fh = read_run(ph);
  CHECK(fh.np == 16);
  CHECK_MSG(max_diff(&fh, &fa, 2) == 0, "output.N = 16 is not every other point of the N = 32 output");
  field_free(&fh);
  field_free(&fa);
}

/* N_max = 128 is not enough: exit status 1, every sample so far kept, the message names
 * where, how wide, the N reached and the cure. */
static void test_nmax_stop(const char *dir) {
  const char *nmax[] = {"domain.N_max=128"};
  afsim_error err;
  afsim_run_result res;
  char p[512];
  afsim_status rc = run_case(dir, "nmax.h5", coarse_case, NCOARSE, nmax, 1, p, &res, &err);
  CHECK(rc == AFSIM_ERR_RUN);
  printf("N_max stop: %s\n", err.msg);
  CHECK_MSG(strstr(err.msg, "N = 128") && strstr(err.msg, "N_max") && strstr(err.msg, "x = ") &&
                strstr(err.msg, "wide") && strstr(err.msg, "cure"),
            "message: %s", err.msg);
  field f = read_run(res.output);
  CHECK_MSG(f.nt == res.samples && f.nt > 2, "%ld samples in the file, %ld taken", f.nt, res.samples);
  char status[AFSIM_STATUS_LEN];
  afsim_runreader *r;
  CHECK(afsim_runreader_open(&r, res.output, &err) == AFSIM_OK);
  CHECK(afsim_runreader_attr_string(r, "status", status, sizeof status, &err) == AFSIM_OK);
  CHECK_MSG(strncmp(status, "failed: not resolved", 20) == 0, "status %s", status);
  afsim_runreader_close(r);
  field_free(&f);
}

typedef struct stopper { volatile sig_atomic_t *flag; double at; } stopper;
static afsim_status stop_at(void *ctx, double t, const double *A, const double *Iv, size_t np, afsim_error *err) {
  (void)A, (void)Iv, (void)np, (void)err;
  stopper *s = ctx;
  if (t >= s->at) *s->flag = 1;
  return AFSIM_OK;
}

/* Interrupted after the refinements, resumed: the same samples as the uninterrupted run,
 * the record of the grids kept, the checkpoint on the fine grid. */
static void test_resume(const char *dir) {
  afsim_error err;
  afsim_run_result res;
  afsim_config cfg;
  configure(&cfg, coarse_case, NCOARSE, NULL, 0);
  char pa[512], pr[512];
  snprintf(pa, sizeof pa, "%s/auto.h5", dir);
  snprintf(pr, sizeof pr, "%s/resumed.h5", dir);
  volatile sig_atomic_t flag = 0;
  stopper sp = {&flag, 9.0};
  afsim_run_opts o = {.output = pr, .png = "", .stop = &flag, .on_sample = stop_at, .sample_ctx = &sp};
  CHECK(afsim_simulate(&cfg, &o, &res, &err) == AFSIM_INTERRUPTED);
  double nref = attr(pr, "refinements");
  CHECK_MSG(nref >= 2, "interrupted run: %g refinements", nref);
  afsim_run_opts ro = {.resume = pr, .png = ""};
  CHECK_MSG(afsim_simulate(&cfg, &ro, &res, &err) == AFSIM_OK, "%s", err.msg);
  field fa = read_run(pa), fr = read_run(pr);
  double d = max_diff(&fr, &fa, 1);
  /* adaptive steps: the controller's memory restarts, so agreement is to the tolerance */
  CHECK_MSG(d < 1e-6, "resumed run differs from the uninterrupted one by %.3g", d);
  CHECK(attr(pr, "refinements") == attr(pa, "refinements"));
  CHECK(attr(pr, "N_used_max") == attr(pa, "N_used_max"));
  afsim_runreader *r;
  CHECK(afsim_runreader_open(&r, pr, &err) == AFSIM_OK);
  size_t n = 0;
  double t[64];
  int nx[64];
  CHECK(afsim_runreader_resolution(r, 64, &n, t, nx, NULL, &err) == AFSIM_OK);
  CHECK_MSG(n >= 2 && nx[0] >= 64 && t[0] == 0 && nx[1] > nx[0], "record of %zu entries", n);
  afsim_runreader_close(r);
  field_free(&fa);
  field_free(&fr);
}

/* A run that never needs refining is the fixed-grid run, bit for bit. */
static void test_off_unchanged(const char *dir) {
  afsim_error err;
  afsim_run_result res;
  const char *s[] = {"domain.L=40", "domain.N=256", "time.T=4", "output.every=0.5"}, *off[] = {"domain.refine=off"};
  char pa[512], po[512];
  CHECK(run_case(dir, "r_auto.h5", s, 4, NULL, 0, pa, &res, &err) == AFSIM_OK);
  CHECK(run_case(dir, "r_off.h5", s, 4, off, 1, po, &res, &err) == AFSIM_OK);
  CHECK(attr(pa, "refinements") == 0);
  CHECK(isnan(attr(po, "refinements")));
  field a = read_run(pa), b = read_run(po);
  CHECK_MSG(max_diff(&a, &b, 1) == 0, "refine = auto without a refinement differs from refine = off");
  field_free(&a);
  field_free(&b);
}

/* 2D: a box long in x on a grid too coarse in x only refines Nx and leaves Ny. */
static void test_2d(const char *dir) {
  afsim_error err;
  afsim_run_result res;
  const char *s[] = {"domain.dim=2", "domain.Lx=20", "domain.Ly=2", "domain.Nx=16", "domain.Ny=16",
                     "init.type=mode", "init.n=3", "init.amp=0.2", "time.T=3", "output.every=0.5"};
  char p[512];
  afsim_status rc = run_case(dir, "r2d.h5", s, sizeof s / sizeof *s, NULL, 0, p, &res, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s", err.msg);
  double nx = attr(p, "Nx_used_max"), ny = attr(p, "Ny_used_max");
  printf("2D: Nx used %g, Ny used %g\n", nx, ny);
  CHECK_MSG(nx > 16 && ny == 16, "2D refinement: Nx %g, Ny %g", nx, ny);
  afsim_runreader *r;
  CHECK(afsim_runreader_open(&r, p, &err) == AFSIM_OK);
  int gx, gy;
  afsim_runreader_shape(r, &gx, &gy);
  CHECK(gx == 16 && gy == 16);
  afsim_runreader_close(r);
}

/* A narrow bump that diffuses (Pe = 5, below the instability): the initial data need a fine
 * grid, the spread field does not; the run coarsens back (also at sample times, whose samples
 * are kept), and agrees with a fixed run on the finest grid. */
static void test_coarsen(const char *dir) {
  afsim_error err;
  afsim_run_result res;
  const char *s[] = {"domain.L=40", "domain.N=32", "model.Pe=5", "init.width=0.3", "init.amp=0.5", "time.T=60",
                     "output.every=1"};
  const char *fixed[] = {"domain.N=256", "domain.refine=off"};
  char pa[512], pf[512];
  CHECK(run_case(dir, "coarsen.h5", s, 7, NULL, 0, pa, &res, &err) == AFSIM_OK);
  CHECK(run_case(dir, "coarsen_fixed.h5", s, 7, fixed, 2, pf, &res, &err) == AFSIM_OK);
  CHECK_MSG(attr(pa, "coarsenings") >= 2 && attr(pa, "N_used_max") >= 256, "%g coarsenings from N = %g",
            attr(pa, "coarsenings"), attr(pa, "N_used_max"));
  field a = read_run(pa), b = read_run(pf);
  CHECK(a.nt == 61);
  int times_ok = 1;
  for (long k = 0; k < a.nt; k++) times_ok &= a.t[k] == (double)k;
  CHECK_MSG(times_ok, "sample times are not 0, 1, ..., 60");
  double d = max_diff(&a, &b, 8);
  CHECK_MSG(d < 1e-8, "coarsened run differs from fixed N = 256 by %.3g", d);
  field_free(&a);
  field_free(&b);
}

/* A fixed-step scheme (ETDRK4; its exponentials are made per grid) refines the same way. */
static void test_fixed_step(const char *dir) {
  afsim_error err;
  afsim_run_result res;
  /* the coarse case without its last entry, time.rtol (a fixed-step scheme refuses it) */
  const char *etd[] = {"time.scheme=etdrk4", "time.dt=0.005", "domain.N=512", "domain.refine=off"};
  char pa[512], pf[512];
  CHECK_MSG(run_case(dir, "etd.h5", coarse_case, NCOARSE - 1, etd, 2, pa, &res, &err) == AFSIM_OK, "%s", err.msg);
  CHECK(run_case(dir, "etd_fixed.h5", coarse_case, NCOARSE - 1, etd, 4, pf, &res, &err) == AFSIM_OK);
  CHECK_MSG(attr(pa, "N_used_max") == 512 && attr(pa, "refinements") >= 1, "etdrk4: N used %g",
            attr(pa, "N_used_max"));
  field a = read_run(pa), b = read_run(pf);
  double d = max_diff(&a, &b, 16);
  printf("etdrk4 refined vs fixed N = 512: %.3g\n", d);
  CHECK_MSG(d < 5e-5, "etdrk4: refined run differs from fixed N = 512 by %.3g", d);
  field_free(&a);
  field_free(&b);
}

/* The test's own scratch directory: its files, then itself. */
static void remove_dir(const char *dir) {
  DIR *d = opendir(dir);
  struct dirent *e;
  char p[1024];
  while (d && (e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name) < (int)sizeof p)
      unlink(p);
  if (d) closedir(d);
  if (rmdir(dir) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

int main(void) {
  char dir[] = "/tmp/afsim_refine_XXXXXX";
  if (!mkdtemp(dir)) return 1;
  test_needs_refinement(dir);
  test_nmax_stop(dir);
  test_resume(dir);
  test_off_unchanged(dir);
  test_2d(dir);
  test_coarsen(dir);
  test_fixed_step(dir);
  remove_dir(dir);
  return TEST_SUMMARY();
}
