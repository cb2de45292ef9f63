/* Initial conditions and the portable random generator. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/init.h"
#include "afsim/pde.h"
#include "testutil.h"

static void test_rng(void) {
  /* reference values from an independent implementation of splitmix64 + xoshiro256**
   * (Blackman & Vigna), top 53 bits scaled by 2^-53 */
  static const double seed1[4] = {0.7029218331588505, 0.5204366199388569, 0.5741057000197225, 0.39132860204190445};
  static const double seed12345[4] = {0.7438081631565894, 0.13004553462783452, 0.9633344930128545,
                                      0.048340114836345816};
  afsim_rng r;
  afsim_rng_seed(&r, 1);
  for (int i = 0; i < 4; i++) CHECK(afsim_rng_uniform(&r) == seed1[i]);
  afsim_rng_seed(&r, 12345);
  for (int i = 0; i < 4; i++) CHECK(afsim_rng_uniform(&r) == seed12345[i]);
  /* uniform on [0, 1): mean and variance of many draws */
  double s = 0, s2 = 0;
  const int n = 200000;
  int outside = 0;
  for (int i = 0; i < n; i++) {
    double u = afsim_rng_uniform(&r);
    outside += !(u >= 0 && u < 1);
    s += u;
    s2 += u * u;
  }
  CHECK(outside == 0);
  CHECK_CLOSE(s / n, 0.5, 0.005);
  CHECK_CLOSE(s2 / n - (s / n) * (s / n), 1.0 / 12, 0.002);
}

static afsim_pde *make(afsim_config *cfg, const char *const *sets, int n) {
  afsim_config_defaults(cfg);
  afsim_error err;
  for (int i = 0; i < n; i++) CHECK_MSG(afsim_config_set(cfg, sets[i], &err) == AFSIM_OK, "%s", err.msg);
  CHECK_MSG(afsim_config_finalize(cfg, &err) == AFSIM_OK, "%s", err.msg);
  afsim_pde *pde = NULL;
  CHECK(afsim_pde_create(&pde, cfg, &err) == AFSIM_OK);
  return pde;
}

static void fields(const afsim_config *cfg, afsim_pde *pde, double **A, double **Iv) {
  size_t np = afsim_pde_npoints(pde), len = afsim_pde_state_len(pde);
  double *u = malloc(len * sizeof(double));
  *A = malloc(np * sizeof(double));
  *Iv = malloc(np * sizeof(double));
  afsim_error err;
  CHECK_MSG(afsim_initial_condition(cfg, pde, u, &err) == AFSIM_OK, "%s", err.msg);
  afsim_pde_to_physical(pde, u, *A, *Iv);
  free(u);
}

static void test_gauss_and_mode(void) {
  const char *g[] = {"domain.N=128", "domain.L=40", "init.amp=0.2", "init.width=2", "model.I0=1.5"};
  afsim_config cfg;
  afsim_pde *pde = make(&cfg, g, 5);
  double *A, *Iv;
  fields(&cfg, pde, &A, &Iv);
  const double *x = afsim_pde_x(pde);
  double e = 0;
  for (size_t j = 0; j < 128; j++) {
    double d = x[j] - 20; /* default centre L/2 */
    e = fmax(e, fabs(A[j] - (1 + 0.2 * exp(-d * d / 4))) + fabs(Iv[j] - 1.5));
  }
  CHECK(e < 1e-12);
  free(A);
  free(Iv);
  afsim_pde_free(pde);
  const char *m[] = {"domain.N=64", "domain.L=30", "init.type=mode", "init.n=3", "init.amp=0.1"};
  pde = make(&cfg, m, 5);
  fields(&cfg, pde, &A, &Iv);
  x = afsim_pde_x(pde);
  e = 0;
  for (size_t j = 0; j < 64; j++) e = fmax(e, fabs(A[j] - (1 + 0.1 * cos(2 * M_PI * 3 * x[j] / 30))));
  CHECK(e < 1e-12);
  free(A);
  free(Iv);
  afsim_pde_free(pde);
}

static void test_random(void) {
  const char *r[] = {"domain.N=64", "init.type=random", "init.amp=0.05", "init.seed=7"};
  afsim_config cfg;
  afsim_pde *pde = make(&cfg, r, 4);
  double *A, *Iv;
  fields(&cfg, pde, &A, &Iv);
  afsim_rng rng;
  afsim_rng_seed(&rng, 7);
  double e = 0;
  for (int j = 0; j < 64; j++) e = fmax(e, fabs(A[j] - (1 + 0.05 * (2 * afsim_rng_uniform(&rng) - 1))));
  for (int j = 0; j < 64; j++) e = fmax(e, fabs(Iv[j] - (1 + 0.05 * (2 * afsim_rng_uniform(&rng) - 1))));
  CHECK(e < 1e-12);
  free(A);
  free(Iv);
  afsim_pde_free(pde);
}

/* The registry: unique names, every key it names is an init.* key of the config table, and
 * the config table refuses exactly the init.* keys that the chosen type does not read. */
static void test_registry(void) {
  CHECK(afsim_init_count() >= 5 && afsim_init_at(afsim_init_count()) == NULL && afsim_init_name(afsim_init_count()) == NULL);
  CHECK(afsim_init_lookup("nope") == NULL && afsim_init_lookup(NULL) == NULL);
  for (int t = 0; t < afsim_init_count(); t++) {
    const afsim_init_type *ty = afsim_init_at(t);
    CHECK(ty->name && ty->summary && ty->keys && ty->fill && afsim_init_lookup(ty->name) == ty);
    CHECK(strcmp(afsim_init_name(t), ty->name) == 0);
    for (int u = 0; u < t; u++) CHECK(strcmp(afsim_init_at(u)->name, ty->name) != 0);
    for (int i = 0; i < afsim_config_key_count(); i++) {
      const afsim_key_info *k = afsim_config_key(i);
      if (strcmp(k->section, "init") != 0 || strcmp(k->name, "type") == 0 || strcmp(k->name, "amp") == 0) continue;
      afsim_config cfg;
      afsim_config_defaults(&cfg);
      afsim_error err;
      char set[96];
      snprintf(set, sizeof set, "init.type=%s", ty->name);
      CHECK(afsim_config_set(&cfg, set, &err) == AFSIM_OK);
      CHECK(afsim_config_set(&cfg, "domain.dim=2", &err) == AFSIM_OK); /* gauss2 is 2D only */
      if (strcmp(ty->name, "file") == 0) CHECK(afsim_config_set(&cfg, "init.file=x.h5", &err) == AFSIM_OK);
      char value[64];
      snprintf(value, sizeof value, "init.%s=%s", k->name, strcmp(k->name, "file") == 0 ? "x.h5" : "1");
      CHECK_MSG(afsim_config_set(&cfg, value, &err) == AFSIM_OK, "%s", err.msg);
      afsim_status st = afsim_config_finalize(&cfg, &err);
      int refused = st != AFSIM_OK && strstr(err.msg, "has no effect with init.type") != NULL;
      int reads = afsim_init_reads(ty, k->name);
      CHECK_MSG(refused == !reads, "init.type = %s, init.%s: %s", ty->name, k->name, st == AFSIM_OK ? "accepted" : err.msg);
    }
  }
  /* the key list is matched whole: "x0" is read by gauss, "x" is not */
  CHECK(afsim_init_reads(afsim_init_lookup("gauss"), "x0") && !afsim_init_reads(afsim_init_lookup("gauss"), "x"));
}

/* gauss2 with both sites given: the sum of two bumps (periodic distance), independent of the seed. */
static void test_gauss2(void) {
  const char *g[] = {"domain.dim=2", "domain.Nx=32", "domain.Ny=16", "domain.Lx=8", "domain.Ly=4", "init.type=gauss2",
                     "init.x0=1", "init.y0=1", "init.x1=7", "init.y1=3", "init.amp=0.3"};
  afsim_config cfg;
  afsim_pde *pde = make(&cfg, g, 11);
  double *A, *Iv;
  fields(&cfg, pde, &A, &Iv);
  const double *x = afsim_pde_x(pde), *y = afsim_pde_y(pde);
  double e = 0;
  for (size_t j = 0; j < afsim_pde_npoints(pde); j++) {
    double d0x = fmin(fabs(x[j] - 1), 8 - fabs(x[j] - 1)), d0y = fmin(fabs(y[j] - 1), 4 - fabs(y[j] - 1));
    double d1x = fmin(fabs(x[j] - 7), 8 - fabs(x[j] - 7)), d1y = fmin(fabs(y[j] - 3), 4 - fabs(y[j] - 3));
    double want = 1 + 0.3 * exp(-(d0x * d0x + d0y * d0y)) + 0.3 * exp(-(d1x * d1x + d1y * d1y));
    e = fmax(e, fabs(A[j] - want) + fabs(Iv[j] - 1));
  }
  CHECK(e < 1e-12);
  free(A);
  free(Iv);
  afsim_pde_free(pde);
}

/* The model built from options written by hand (no configuration) is the model of the
 * configuration: the same state and the same N(u), bit for bit (1D and 2D). */
static void test_pde_opts(void) {
  for (int dim = 1; dim <= 2; dim++) {
    const char *s1[] = {"domain.N=64", "domain.L=30", "model.Pe=20", "init.amp=0.3"};
    const char *s2[] = {"domain.dim=2", "domain.Nx=16", "domain.Ny=8", "domain.Lx=6", "domain.Ly=3", "model.eps=2",
                        "domain.dealias=2/3", "model.stress=linear", "init.amp=0.3"};
    afsim_config cfg;
    afsim_pde *a = dim == 1 ? make(&cfg, s1, 4) : make(&cfg, s2, 9);
    afsim_pde_opts o = {.model = cfg.model, .wisdom = NULL};
    o.grid = dim == 1 ? (afsim_spectral_opts){.dim = 1, .nx = 64, .lx = 30, .threads = 1}
                      : (afsim_spectral_opts){.dim = 2, .nx = 16, .ny = 8, .lx = 6, .ly = 3, .dealias = 1, .threads = 1};
    afsim_pde *b = NULL;
    afsim_error err;
    CHECK_MSG(afsim_pde_new(&b, &o, &err) == AFSIM_OK, "%s", err.msg);
    size_t len = afsim_pde_state_len(a);
    CHECK(afsim_pde_state_len(b) == len && afsim_pde_npoints(b) == afsim_pde_npoints(a));
    double *u = calloc(4 * len, sizeof(double)), *v = u + len, *nu = u + 2 * len, *nv = u + 3 * len;
    CHECK(afsim_initial_condition(&cfg, a, u, &err) == AFSIM_OK && afsim_initial_condition(&cfg, b, v, &err) == AFSIM_OK);
    const afsim_system *sa = afsim_pde_system(a), *sb = afsim_pde_system(b);
    CHECK(sa->nonlinear(sa->ctx, 0, u, nu, &err) == AFSIM_OK && sb->nonlinear(sb->ctx, 0, v, nv, &err) == AFSIM_OK);
    CHECK(memcmp(u, v, len * sizeof(double)) == 0 && memcmp(nu, nv, len * sizeof(double)) == 0);
    CHECK(memcmp(sa->lin, sb->lin, len * sizeof(double)) == 0);
    free(u);
    afsim_pde_free(a);
    afsim_pde_free(b);
  }
}

int main(void) {
  test_pde_opts();
  test_registry();
  test_gauss2();
  test_rng();
  test_gauss_and_mode();
  test_random();
  return TEST_SUMMARY();
}
