/* Initial conditions (afsim/init.h): THE registry of init.type names, and the built-in ones. */
#include "afsim/init.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Distance on a circle of period len, in [-len/2, len/2). */
static double wrap(double d, double len) { return d - len * floor(d / len + 0.5); }

static int key_set(const afsim_config *cfg, const char *key) {
  int i = afsim_config_find_key(key, NULL);
  return i >= 0 && cfg->is_set[i];
}

/* The grid of pde and the box of cfg: periods in x and y (1 for y in 1D). */
typedef struct grid_view {
  size_t np;
  const double *x, *y; /* y NULL in 1D */
  double lx, ly;
  int two_d;
} grid_view;

static grid_view view(const afsim_config *cfg, afsim_pde *pde) {
  int two_d = cfg->domain.dim == 2;
  return (grid_view){.np = afsim_pde_npoints(pde), .x = afsim_pde_x(pde), .y = afsim_pde_y(pde),
                     .lx = two_d ? cfg->domain.Lx : cfg->domain.L, .ly = two_d ? cfg->domain.Ly : 1, .two_d = two_d};
}

/* "small localized perturbation" (Sec. 4): nb Gaussian bumps on A, periodic distance. */
static void bumps(const afsim_config *cfg, afsim_pde *pde, int nb, const double *cx, const double *cy, double *A,
                  double *Iv) {
  grid_view g = view(cfg, pde);
  const afsim_init_params *in = &cfg->init;
  for (size_t j = 0; j < g.np; j++) {
    double a = cfg->model.A0;
    for (int b = 0; b < nb; b++) {
      double dx = wrap(g.x[j] - cx[b], g.lx), r2 = dx * dx;
      if (g.two_d) {
        double dy = wrap(g.y[j] - cy[b], g.ly);
        r2 += dy * dy;
      }
      a += in->amp * exp(-r2 / (in->width * in->width));
    }
    A[j] = a;
    Iv[j] = cfg->model.I0;
  }
}

static afsim_status fill_gauss(const afsim_config *cfg, afsim_pde *pde, double *A, double *Iv, afsim_error *err) {
  (void)err;
  bumps(cfg, pde, 1, &cfg->init.x0, &cfg->init.y0, A, Iv);
  return AFSIM_OK;
}

/* Two bumps; the sites not given are drawn from init.seed. */
static afsim_status fill_gauss2(const afsim_config *cfg, afsim_pde *pde, double *A, double *Iv, afsim_error *err) {
  (void)err;
  const afsim_init_params *in = &cfg->init;
  double cx[2] = {in->x0, in->x1}, cy[2] = {in->y0, in->y1};
  grid_view g = view(cfg, pde);
  afsim_rng rng;
  afsim_rng_seed(&rng, (unsigned long long)in->seed);
  double r[4];
  for (int k = 0; k < 4; k++) r[k] = afsim_rng_uniform(&rng);
  if (!key_set(cfg, "init.x0") && !key_set(cfg, "init.y0")) { cx[0] = r[0] * g.lx; cy[0] = r[1] * g.ly; }
  if (!key_set(cfg, "init.x1") || !key_set(cfg, "init.y1")) { cx[1] = r[2] * g.lx; cy[1] = r[3] * g.ly; }
  bumps(cfg, pde, 2, cx, cy, A, Iv);
  return AFSIM_OK;
}

static afsim_status check_gauss2(const afsim_config *cfg, afsim_error *err) {
  if (cfg->domain.dim != 2) return afsim_error_set(err, AFSIM_ERR_INPUT, "init.type = gauss2 is for domain.dim = 2");
  return AFSIM_OK;
}

static afsim_status fill_mode(const afsim_config *cfg, afsim_pde *pde, double *A, double *Iv, afsim_error *err) {
  (void)err;
  grid_view g = view(cfg, pde);
  const afsim_init_params *in = &cfg->init;
  for (size_t j = 0; j < g.np; j++) {
    double ph = 2 * M_PI * (in->n * g.x[j] / g.lx + (g.two_d ? in->m * g.y[j] / g.ly : 0));
    A[j] = cfg->model.A0 + in->amp * cos(ph);
    Iv[j] = cfg->model.I0;
  }
  return AFSIM_OK;
}

static afsim_status check_mode(const afsim_config *cfg, afsim_error *err) {
  int nmax = cfg->domain.dim == 2 ? cfg->domain.Nx / 2 : cfg->domain.N / 2;
  if (cfg->init.n > nmax)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "init.n = %d: must be <= N/2 = %d", cfg->init.n, nmax);
  return AFSIM_OK;
}

static afsim_status fill_random(const afsim_config *cfg, afsim_pde *pde, double *A, double *Iv, afsim_error *err) {
  (void)err;
  size_t np = afsim_pde_npoints(pde);
  const afsim_init_params *in = &cfg->init;
  afsim_rng rng;
  afsim_rng_seed(&rng, (unsigned long long)in->seed);
  for (size_t j = 0; j < np; j++) A[j] = cfg->model.A0 * (1 + in->amp * (2 * afsim_rng_uniform(&rng) - 1));
  for (size_t j = 0; j < np; j++) Iv[j] = cfg->model.I0 * (1 + in->amp * (2 * afsim_rng_uniform(&rng) - 1));
  return AFSIM_OK;
}

static afsim_status check_file(const afsim_config *cfg, afsim_error *err) {
  if (cfg->init.file[0] == '\0')
    return afsim_error_set(err, AFSIM_ERR_INPUT, "init.type = file needs init.file (an afsim HDF5 run)");
  return AFSIM_OK;
}

/* THE registry: its order is the order of the names in --help and in error messages. */
static const afsim_init_type registry[] = {
    {"gauss", "a Gaussian bump of A (amp, width) at (x0, y0)", "x0,y0,width", NULL, fill_gauss},
    {"gauss2", "2D: two bumps, at (x0, y0) and (x1, y1) (sites not given: random from seed)",
     "x0,y0,width,x1,y1,seed", check_gauss2, fill_gauss2},
    {"mode", "A0 + amp cos(2 pi (n x / Lx + m y / Ly))", "n,m", check_mode, fill_mode},
    {"random", "A and I times 1 + amp U(-1, 1), independent per point (seed)", "seed", NULL, fill_random},
    {"file", "a sample (time, default the last) of an afsim run file (file)", "file,time", check_file,
     afsim_init_from_file},
};

#define NREG ((int)(sizeof registry / sizeof registry[0]))

int afsim_init_count(void) { return NREG; }
const afsim_init_type *afsim_init_at(int i) { return i >= 0 && i < NREG ? &registry[i] : NULL; }
const char *afsim_init_name(int i) { return i >= 0 && i < NREG ? registry[i].name : NULL; }

const afsim_init_type *afsim_init_lookup(const char *name) {
  for (int i = 0; name && i < NREG; i++)
    if (strcmp(registry[i].name, name) == 0) return &registry[i];
  return NULL;
}

int afsim_init_reads(const afsim_init_type *type, const char *key) {
  size_t n = strlen(key);
  for (const char *s = type->keys; *s;) {
    size_t m = strcspn(s, ",");
    if (m == n && strncmp(s, key, n) == 0) return 1;
    s += m + (s[m] == ',');
  }
  return 0;
}

afsim_status afsim_initial_condition(const afsim_config *cfg, afsim_pde *pde, double *u, afsim_error *err) {
  const afsim_init_type *type = afsim_init_lookup(cfg->init.type);
  if (!type) return afsim_error_set(err, AFSIM_ERR_INPUT, "init.type = '%s': unknown", cfg->init.type);
  size_t np = afsim_pde_npoints(pde);
  double *A = malloc(2 * np * sizeof(double));
  if (!A) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  double *Iv = A + np;
  afsim_status st = type->fill(cfg, pde, A, Iv, err);
  if (st == AFSIM_OK) afsim_pde_from_physical(pde, A, Iv, u);
  free(A);
  return st;
}
