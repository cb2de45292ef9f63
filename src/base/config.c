/* The table of every configuration key, and everything that walks it. */
#include "afsim/config.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/init.h"
#include "afsim/spectral.h"
#include "afsim/stepper.h"

/* Range rule of a numeric key. */
typedef enum { R_ANY, R_POS, R_NONNEG, R_EVEN8, R_DIM, R_GE1 } range_rule;

typedef struct key_def {
  afsim_key_info info;
  size_t offset;   /* of the field inside afsim_config */
  size_t size;     /* for strings */
  range_rule rule;
} key_def;

#define F(member) offsetof(afsim_config, member), sizeof(((afsim_config *)0)->member)
#define RESUMABLE 1 /* may change on --resume: the names of outputs, time.T, how transforms are planned */

/* ---- the choices: their names come from the registries that own them ---- */
static const char *stress_name(int i) { /* afsim_stress_kind order */
  static const char *const n[] = {"saturating", "linear"};
  return i >= 0 && i < 2 ? n[i] : NULL;
}
static const char *dealias_name(int i) { /* afsim_domain_params.dealias: 0 none, 1 the 2/3 rule */
  static const char *const n[] = {"none", "2/3"};
  return i >= 0 && i < 2 ? n[i] : NULL;
}
static const char *dealias_alias(const char *v) { return strcmp(v, "0") == 0 ? "none" : NULL; }
static const char *refine_name(int i) {
  static const char *const n[] = {"auto", "off"};
  return i >= 0 && i < 2 ? n[i] : NULL;
}
static const char *scheme_name(int i) {
  const afsim_stepper_type *s = afsim_stepper_at(i);
  return s ? s->name : NULL;
}
static const char *scheme_alias(const char *v) {
  const afsim_stepper_type *s = afsim_stepper_lookup(v);
  return s ? s->name : NULL;
}
static const afsim_choice stress_choice = {stress_name, NULL, 1};
static const afsim_choice dealias_choice = {dealias_name, dealias_alias, 1};
static const afsim_choice refine_choice = {refine_name, NULL, 0};
static const afsim_choice scheme_choice = {scheme_name, scheme_alias, 0};
static const afsim_choice init_choice = {afsim_init_name, NULL, 0};
static const afsim_choice planner_choice = {afsim_spectral_planner_name, NULL, 0};

static const key_def keys[] = {
  /* [model] paper Eqs. (7)-(9); defaults: Fig. 1b (Pe = 18, R = 1, beta = 3, alpha = 0.1) */
  {{"model", "Pe", AFSIM_KEY_DOUBLE, "18", "Peclet number (active stress / diffusion)", NULL, 0}, F(model.Pe), R_ANY},
  {{"model", "R", AFSIM_KEY_DOUBLE, "1", "scaled logistic growth rate, >= 0", NULL, 0}, F(model.R), R_NONNEG},
  {{"model", "alpha", AFSIM_KEY_DOUBLE, "0.1", "diffusivity ratio D_I/D_A, > 0", NULL, 0}, F(model.alpha), R_POS},
  {{"model", "beta", AFSIM_KEY_DOUBLE, "3", "asymmetry of stress regulation", NULL, 0}, F(model.beta), R_ANY},
  {{"model", "A0", AFSIM_KEY_DOUBLE, "1", "homogeneous A, > 0", NULL, 0}, F(model.A0), R_POS},
  {{"model", "I0", AFSIM_KEY_DOUBLE, "1", "homogeneous I, > 0", NULL, 0}, F(model.I0), R_POS},
  {{"model", "AS", AFSIM_KEY_DOUBLE, "3 A0", "saturation of A in f, > 0", NULL, 0}, F(model.AS), R_POS},
  {{"model", "IS", AFSIM_KEY_DOUBLE, "3 I0", "saturation of I in f, > 0", NULL, 0}, F(model.IS), R_POS},
  {{"model", "eps", AFSIM_KEY_DOUBLE, "3", "2D: bulk/shear viscosity eta_v/eta, >= 0", NULL, 0}, F(model.eps), R_NONNEG},
  {{"model", "stress", AFSIM_KEY_CHOICE, "saturating", "stress function", &stress_choice, 0}, F(model.stress), R_ANY},
  /* [domain] */
  {{"domain", "dim", AFSIM_KEY_INT, "1", "dimension: 1 or 2", NULL, 0}, F(domain.dim), R_DIM},
  {{"domain", "L", AFSIM_KEY_DOUBLE, "150", "1D period length, > 0", NULL, 0}, F(domain.L), R_POS},
  {{"domain", "N", AFSIM_KEY_INT, "512", "1D grid points, even, >= 8", NULL, 0}, F(domain.N), R_EVEN8},
  {{"domain", "Lx", AFSIM_KEY_DOUBLE, "5", "2D period in x, > 0", NULL, 0}, F(domain.Lx), R_POS},
  {{"domain", "Ly", AFSIM_KEY_DOUBLE, "5", "2D period in y, > 0", NULL, 0}, F(domain.Ly), R_POS},
  {{"domain", "Nx", AFSIM_KEY_INT, "128", "2D grid points in x, even, >= 8", NULL, 0}, F(domain.Nx), R_EVEN8},
  {{"domain", "Ny", AFSIM_KEY_INT, "128", "2D grid points in y, even, >= 8", NULL, 0}, F(domain.Ny), R_EVEN8},
  {{"domain", "dealias", AFSIM_KEY_CHOICE, "none", "dealiasing of products", &dealias_choice, 0}, F(domain.dealias), R_ANY},
  {{"domain", "refine", AFSIM_KEY_CHOICE, "auto", "adaptive grid (auto follows the field, off keeps it fixed)", &refine_choice, 0}, F(domain.refine), R_ANY},
  {{"domain", "refine_tol", AFSIM_KEY_DOUBLE, "1e-6", "refine when the spectral tail of A or I exceeds this, > 0", NULL, 0}, F(domain.refine_tol), R_POS},
  {{"domain", "N_max", AFSIM_KEY_INT, "0: 16 N (1D), 4 Nx, 4 Ny (2D)", "refine: largest grid per direction (grids are N times powers of 2)", NULL, 0}, F(domain.N_max), R_NONNEG},
  /* [time] */
  {{"time", "T", AFSIM_KEY_DOUBLE, "200", "final time, >= 0", NULL, RESUMABLE}, F(time.T), R_NONNEG},
  {{"time", "dt", AFSIM_KEY_DOUBLE, "1e-4 (imex-euler), 1e-2 (etdrk4), 1e-3 (adaptive: first guess)", "time step, > 0", NULL, 0}, F(time.dt), R_POS},
  {{"time", "scheme", AFSIM_KEY_CHOICE, "adaptive", "time-stepper", &scheme_choice, 0}, F(time.scheme), R_ANY},
  {{"time", "rtol", AFSIM_KEY_DOUBLE, "1e-6", "adaptive: relative tolerance, > 0", NULL, 0}, F(time.rtol), R_POS},
  {{"time", "atol", AFSIM_KEY_DOUBLE, "1e-9", "adaptive: absolute tolerance, >= 0", NULL, 0}, F(time.atol), R_NONNEG},
  /* [init] */
  {{"init", "type", AFSIM_KEY_CHOICE, "gauss", "initial condition", &init_choice, 0}, F(init.type), R_ANY},
  {{"init", "amp", AFSIM_KEY_DOUBLE, "0.01", "perturbation amplitude, >= 0", NULL, 0}, F(init.amp), R_NONNEG},
  {{"init", "x0", AFSIM_KEY_DOUBLE, "centre", "bump centre x", NULL, 0}, F(init.x0), R_ANY},
  {{"init", "y0", AFSIM_KEY_DOUBLE, "centre", "2D: bump centre y", NULL, 0}, F(init.y0), R_ANY},
  {{"init", "x1", AFSIM_KEY_DOUBLE, "random", "2D gauss2: second bump x", NULL, 0}, F(init.x1), R_ANY},
  {{"init", "y1", AFSIM_KEY_DOUBLE, "random", "2D gauss2: second bump y", NULL, 0}, F(init.y1), R_ANY},
  {{"init", "width", AFSIM_KEY_DOUBLE, "1", "bump width, > 0", NULL, 0}, F(init.width), R_POS},
  {{"init", "n", AFSIM_KEY_INT, "1", "mode number in x, >= 0", NULL, 0}, F(init.n), R_NONNEG},
  {{"init", "m", AFSIM_KEY_INT, "0", "2D: mode number in y, >= 0", NULL, 0}, F(init.m), R_NONNEG},
  {{"init", "seed", AFSIM_KEY_LONG, "1", "random seed, >= 0", NULL, 0}, F(init.seed), R_NONNEG},
  {{"init", "file", AFSIM_KEY_STRING, "", "file: afsim HDF5 run to start from", NULL, 0}, F(init.file), R_ANY},
  {{"init", "time", AFSIM_KEY_DOUBLE, "last", "file: sample time to start from", NULL, 0}, F(init.time), R_ANY},
  /* [output] */
  {{"output", "file", AFSIM_KEY_STRING, "run.h5", "HDF5 output file", NULL, RESUMABLE}, F(output.file), R_ANY},
  {{"output", "every", AFSIM_KEY_DOUBLE, "0.5", "sampling interval, > 0", NULL, 0}, F(output.every), R_POS},
  {{"output", "N", AFSIM_KEY_INT, "0: domain.N", "1D: points of the stored samples (an even divisor of domain.N)", NULL, 0}, F(output.N), R_NONNEG},
  {{"output", "Nx", AFSIM_KEY_INT, "0: domain.Nx", "2D: stored samples in x (an even divisor of domain.Nx)", NULL, 0}, F(output.Nx), R_NONNEG},
  {{"output", "Ny", AFSIM_KEY_INT, "0: domain.Ny", "2D: stored samples in y (an even divisor of domain.Ny)", NULL, 0}, F(output.Ny), R_NONNEG},
  {{"output", "png", AFSIM_KEY_STRING, "none", "kymograph figure (.png, .svg or .pdf)", NULL, RESUMABLE}, F(output.png), R_ANY},
  {{"output", "snapshots", AFSIM_KEY_STRING, "", "2D: times of the heat-map panels, comma-separated", NULL, RESUMABLE}, F(output.snapshots), R_ANY},
  {{"output", "section_y", AFSIM_KEY_DOUBLE, "Ly/2", "2D: y of the section kymograph", NULL, 0}, F(output.section_y), R_ANY},
  {{"output", "movie", AFSIM_KEY_STRING, "", "2D: prefix of numbered PNG frames", NULL, RESUMABLE}, F(output.movie), R_ANY},
  {{"output", "compress", AFSIM_KEY_INT, "1", "run file: shuffle + deflate level of the fields, 0 (none) .. 9", NULL, 0}, F(output.compress), R_NONNEG},
  {{"output", "fields", AFSIM_KEY_STRING, "A,I", "run file: fields stored, from A, I, v (1D), u, v (2D), velocity", NULL, 0}, F(output.fields), R_ANY},
  {{"output", "max_size", AFSIM_KEY_DOUBLE, "10e9", "largest output file in bytes (run refuses above, unless --force), > 0", NULL, RESUMABLE}, F(output.max_size), R_POS},
  /* [fftw] */
  {{"fftw", "planner", AFSIM_KEY_CHOICE, "estimate", "FFTW planner", &planner_choice, RESUMABLE}, F(fftw.planner), R_ANY},
  {{"fftw", "wisdom", AFSIM_KEY_STRING, "", "FFTW wisdom file (imported, then updated)", NULL, RESUMABLE}, F(fftw.wisdom), R_ANY},
  {{"fftw", "threads", AFSIM_KEY_INT, "1", "threads for 2D transforms and loops, >= 1", NULL, RESUMABLE}, F(fftw.threads), R_GE1},
};
#undef F

#define NKEYS ((int)(sizeof keys / sizeof keys[0]))
_Static_assert(sizeof keys / sizeof keys[0] <= AFSIM_MAX_KEYS, "raise AFSIM_MAX_KEYS");

int afsim_config_key_count(void) { return NKEYS; }
const afsim_key_info *afsim_config_key(int i) { return (i >= 0 && i < NKEYS) ? &keys[i].info : NULL; }

static void *field(afsim_config *cfg, int i) { return (char *)cfg + keys[i].offset; }
static const void *cfield(const afsim_config *cfg, int i) { return (const char *)cfg + keys[i].offset; }

static int key_index(const char *section, const char *name) {
  for (int i = 0; i < NKEYS; i++)
    if (strcmp(keys[i].info.section, section) == 0 && strcmp(keys[i].info.name, name) == 0) return i;
  return -1;
}

void afsim_config_defaults(afsim_config *cfg) {
  memset(cfg, 0, sizeof *cfg);
  cfg->model = (afsim_model_params){.Pe = 18, .R = 1, .alpha = 0.1, .beta = 3, .A0 = 1, .I0 = 1,
                                    .AS = 3, .IS = 3, .eps = 3, .stress = AFSIM_STRESS_SATURATING};
  cfg->domain = (afsim_domain_params){.dim = 1, .L = 150, .N = 512, .Lx = 5, .Ly = 5, .Nx = 128, .Ny = 128, .dealias = 0};
  cfg->time = (afsim_time_params){.T = 200, .dt = 1e-3, .rtol = 1e-6, .atol = 1e-9};
  snprintf(cfg->time.scheme, sizeof cfg->time.scheme, "adaptive");
  cfg->init = (afsim_init_params){.amp = 0.01, .x0 = NAN, .y0 = NAN, .x1 = NAN, .y1 = NAN, .width = 1,
                                  .n = 1, .m = 0, .seed = 1, .time = NAN};
  snprintf(cfg->init.type, sizeof cfg->init.type, "gauss");
  cfg->output = (afsim_output_params){.every = 0.5, .section_y = NAN, .compress = 1, .max_size = 10e9};
  snprintf(cfg->output.fields, sizeof cfg->output.fields, "A,I");
  snprintf(cfg->domain.refine, sizeof cfg->domain.refine, "auto");
  cfg->domain.refine_tol = 1e-6;
  snprintf(cfg->output.file, sizeof cfg->output.file, "run.h5");
  snprintf(cfg->fftw.planner, sizeof cfg->fftw.planner, "estimate");
  cfg->fftw.threads = 1;
}

static int is_blank(const char *s) {
  while (*s && isspace((unsigned char)*s)) s++;
  return *s == '\0';
}

/* The text value of key i, without surrounding blanks, into its field. */
static afsim_status copy_text(afsim_config *cfg, int i, const char *value, afsim_error *err) {
  const key_def *k = &keys[i];
  while (isspace((unsigned char)*value)) value++;
  size_t n = strlen(value);
  while (n > 0 && isspace((unsigned char)value[n - 1])) n--;
  if (n >= k->size)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s.%s: value longer than %zu characters", k->info.section,
                           k->info.name, k->size - 1);
  char *dst = field(cfg, i);
  memcpy(dst, value, n);
  dst[n] = '\0';
  return AFSIM_OK;
}

/* Parse value text into key i; on failure say what is allowed. */
static afsim_status parse_into(afsim_config *cfg, int i, const char *value, afsim_error *err) {
  const key_def *k = &keys[i];
  char *end = NULL;
  errno = 0;
  switch (k->info.type) {
    case AFSIM_KEY_DOUBLE: {
      double v = strtod(value, &end);
      if (end == value || !is_blank(end) || errno == ERANGE)
        return afsim_error_set(err, AFSIM_ERR_INPUT, "%s.%s = '%s': not a number (%s)", k->info.section,
                               k->info.name, value, k->info.help);
      if (!isfinite(v))
        return afsim_error_set(err, AFSIM_ERR_INPUT, "%s.%s = '%s': must be finite (%s)", k->info.section,
                               k->info.name, value, k->info.help);
      *(double *)field(cfg, i) = v;
      break;
    }
    case AFSIM_KEY_INT:
    case AFSIM_KEY_LONG: {
      long v = strtol(value, &end, 10);
      if (end == value || !is_blank(end) || errno == ERANGE ||
          (k->info.type == AFSIM_KEY_INT && (v > INT32_MAX || v < INT32_MIN)))
        return afsim_error_set(err, AFSIM_ERR_INPUT, "%s.%s = '%s': not an integer (%s)", k->info.section,
                               k->info.name, value, k->info.help);
      if (k->info.type == AFSIM_KEY_INT)
        *(int *)field(cfg, i) = (int)v;
      else
        *(long *)field(cfg, i) = v;
      break;
    }
    case AFSIM_KEY_STRING: {
      afsim_status st = copy_text(cfg, i, value, err);
      if (st != AFSIM_OK) return st;
      char *dst = field(cfg, i);
      if (strcmp(k->info.name, "png") == 0 && strcmp(dst, "none") == 0) dst[0] = '\0';
      break;
    }
    case AFSIM_KEY_CHOICE: {
      const afsim_choice *ch = k->info.choice;
      int idx = afsim_choice_index(ch, value);
      if (idx < 0) {
        char names[256];
        afsim_choice_list(ch, NULL, names, sizeof names);
        return afsim_error_set(err, AFSIM_ERR_INPUT, "%s.%s = '%s': must be %s", k->info.section, k->info.name, value,
                               names);
      }
      if (ch->stored_as_index) {
        *(int *)field(cfg, i) = idx;
      } else {
        afsim_status st = copy_text(cfg, i, value, err);
        if (st != AFSIM_OK) return st;
      }
      break;
    }
  }
  cfg->is_set[i] = 1;
  return AFSIM_OK;
}

/* Edit distance (case-insensitive, at most 31 characters compared) for "did you mean". */
static int edit_distance(const char *a, const char *b) {
  size_t na = strlen(a), nb = strlen(b);
  if (na > 31) na = 31;
  if (nb > 31) nb = 31;
  int d[32][32];
  for (size_t i = 0; i <= na; i++) d[i][0] = (int)i;
  for (size_t j = 0; j <= nb; j++) d[0][j] = (int)j;
  for (size_t i = 1; i <= na; i++)
    for (size_t j = 1; j <= nb; j++) {
      int sub = d[i - 1][j - 1] + (tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]));
      int del = d[i - 1][j] + 1, ins = d[i][j - 1] + 1;
      d[i][j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
    }
  return d[na][nb];
}

/* The key nearest to NAME (in SECTION when given, else anywhere), as "SECTION.KEY", in buf;
 * "" if none is close (distance <= 2, or 1 for names of up to 3 characters). */
static void suggest_key(const char *section, const char *name, char *buf, size_t len) {
  int best = -1, best_d = 1 << 30;
  for (int pass = 0; pass < 2 && best < 0; pass++)
    for (int i = 0; i < NKEYS; i++) {
      if (pass == 0 && section && strcmp(keys[i].info.section, section) != 0) continue;
      int d = edit_distance(name, keys[i].info.name);
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
  size_t n = strlen(name);
  int limit = n <= 3 ? 1 : 2;
  if (best >= 0 && best_d <= limit)
    snprintf(buf, len, "%s.%s", keys[best].info.section, keys[best].info.name);
  else if (len)
    buf[0] = '\0';
}

int afsim_config_find_key(const char *key, afsim_error *err) {
  const char *dot = strchr(key, '.');
  if (dot) {
    char section[64];
    size_t n = (size_t)(dot - key);
    if (n >= sizeof section) n = sizeof section - 1;
    memcpy(section, key, n);
    section[n] = '\0';
    int i = key_index(section, dot + 1);
    if (i < 0) {
      int known_section = 0;
      for (int j = 0; j < NKEYS; j++) known_section |= strcmp(keys[j].info.section, section) == 0;
      char near[96];
      suggest_key(known_section ? section : NULL, dot + 1, near, sizeof near);
      char hint[128] = "";
      if (near[0]) snprintf(hint, sizeof hint, "; did you mean %s?", near);
      if (!known_section && section[0] == '\0')
        afsim_error_set(err, AFSIM_ERR_INPUT, "key '%s' is outside any [section]%s (is a [section] header above it missing or unclosed?)",
                        dot + 1, hint);
      else if (!known_section)
        afsim_error_set(err, AFSIM_ERR_INPUT, "unknown section '%s' in key '%s' (sections: model, domain, time, init, output, fftw)%s",
                        section, key, hint);
      else
        afsim_error_set(err, AFSIM_ERR_INPUT, "unknown key '%s' in section [%s]%s (see `afsim --help`)", dot + 1, section,
                        hint);
    }
    return i;
  }
  int found = -1, count = 0;
  for (int i = 0; i < NKEYS; i++)
    if (strcmp(keys[i].info.name, key) == 0) {
      found = i;
      count++;
    }
  if (count == 0) {
    char near[96];
    suggest_key(NULL, key, near, sizeof near);
    if (near[0])
      afsim_error_set(err, AFSIM_ERR_INPUT, "unknown key '%s'; did you mean %s? (see `afsim --help` for the keys)", key, near);
    else
      afsim_error_set(err, AFSIM_ERR_INPUT, "unknown key '%s' (see `afsim --help` for the keys)", key);
    return -1;
  }
  if (count > 1) {
    /* N, Nx, Ny: the bare name is the solver grid (domain.*), as before output.N existed */
    int dom = key_index("domain", key);
    if (dom >= 0 && count == 2 && key_index("output", key) >= 0) return dom;
    afsim_error_set(err, AFSIM_ERR_INPUT, "key '%s' is in several sections: write SECTION.%s", key, key);
    return -1;
  }
  return found;
}

/* A control character (other than tab) in a value is an error, never silently part of it
 * (or, for NUL in a file, the end of it). Returns the first one, or 0. */
static int control_char(const char *value) {
  for (const unsigned char *p = (const unsigned char *)value; *p; p++)
    if ((*p < 0x20 && *p != '\t') || *p == 0x7f) return *p;
  return 0;
}

afsim_status afsim_config_set_value(afsim_config *cfg, const char *key, const char *value, afsim_error *err) {
  int i = afsim_config_find_key(key, err);
  if (i < 0) return AFSIM_ERR_INPUT;
  int cc = control_char(value);
  if (cc)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: the value holds the control character 0x%02x", key, cc);
  return parse_into(cfg, i, value, err);
}

afsim_status afsim_config_set(afsim_config *cfg, const char *assignment, afsim_error *err) {
  const char *eq = strchr(assignment, '=');
  if (!eq || eq == assignment)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--set '%s': expected SECTION.KEY=VALUE", assignment);
  char key[128];
  size_t n = (size_t)(eq - assignment);
  if (n >= sizeof key) return afsim_error_set(err, AFSIM_ERR_INPUT, "--set '%s': key too long", assignment);
  memcpy(key, assignment, n);
  key[n] = '\0';
  while (n > 0 && isspace((unsigned char)key[n - 1])) key[--n] = '\0';
  return afsim_config_set_value(cfg, key, eq + 1, err);
}

typedef struct ini_ctx {
  afsim_config *cfg;
  afsim_error *err;
  const char *name;
  int failed;          /* the first error is in *err (with its line in fail_line) */
  int fail_line;
  int line;            /* line being parsed, counted by the reader */
  int prev_key;        /* the previous non-blank line was a key = value line */
  unsigned char mark;  /* is_set value given to the keys read (1: user input, 2: a stored configuration) */
  int first_line[AFSIM_MAX_KEYS];
  FILE *file;          /* the source: a file, or the text at pos */
  const char *pos;
} ini_ctx;

static void ini_fail(ini_ctx *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void ini_fail(ini_ctx *c, const char *fmt, ...) {
  if (c->failed) return;
  c->failed = 1;
  c->fail_line = c->line;
  if (!c->err) return;
  va_list ap;
  va_start(ap, fmt);
  char msg[sizeof c->err->msg];
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  afsim_error_set(c->err, AFSIM_ERR_INPUT, "%s", msg);
}

/* Lines that libinih would misread, refused where they are read: an unclosed [section]
 * header (libinih would go on in the section before it) and an indented continuation
 * line (libinih would hand the key over again with only the continued text). */
static void ini_check_line(ini_ctx *c, const char *line) {
  const char *p = line;
  while (*p == ' ' || *p == '\t') p++;
  int indented = p != line;
  if (*p == '\0' || *p == '\n' || *p == '\r' || *p == ';' || *p == '#') return;
  if (*p == '[') {
    c->prev_key = 0;
    if (!strchr(p, ']')) {
      char head[64];
      size_t n = strcspn(p, "\r\n;#");
      while (n > 0 && isspace((unsigned char)p[n - 1])) n--;
      snprintf(head, sizeof head, "%.*s", (int)(n < 60 ? n : 60), p);
      ini_fail(c, "section header '%s' is not closed: write %s]", head, head);
    }
    return;
  }
  if (indented && c->prev_key)
    ini_fail(c, "indented line continues the previous value: write each key = value on one line, unindented");
  c->prev_key = 1;
}

static char *ini_read_line(char *str, int num, void *stream) {
  ini_ctx *c = stream;
  if (c->file) {
    if (!fgets(str, num, c->file)) return NULL;
  } else {
    if (!c->pos || !*c->pos || num < 2) return NULL;
    int n = 0;
    while (n < num - 1 && c->pos[n] && c->pos[n] != '\n') n++;
    if (c->pos[n] == '\n' && n < num - 1) n++;
    memcpy(str, c->pos, (size_t)n);
    str[n] = '\0';
    c->pos += n;
  }
  c->line++;
  ini_check_line(c, str);
  return str;
}

/* libinih strips inline comments that start with ';' after white space; '#' likewise here. */
static void strip_hash_comment(const char *value, char *buf, size_t len) {
  snprintf(buf, len, "%s", value);
  for (char *p = buf; *p; p++)
    if (*p == '#' && (p == buf || isspace((unsigned char)p[-1]))) {
      *p = '\0';
      break;
    }
  size_t n = strlen(buf);
  while (n > 0 && isspace((unsigned char)buf[n - 1])) buf[--n] = '\0';
}

static int config_ini_line(void *user, const char *section, const char *name, const char *value) {
  ini_ctx *c = user;
  if (c->failed) return 0;
  int i = key_index(section, name);
  afsim_error e;
  if (i < 0) {
    char dotted[160];
    snprintf(dotted, sizeof dotted, "%s.%s", section, name);
    afsim_config_find_key(dotted, &e);
    ini_fail(c, "%s", e.msg);
    return 0;
  }
  if (c->first_line[i]) {
    ini_fail(c, "%s.%s is given twice (lines %d and %d): keep one", section, name, c->first_line[i], c->line);
    return 0;
  }
  c->first_line[i] = c->line;
  char text[AFSIM_PATH_LEN + 64];
  strip_hash_comment(value, text, sizeof text);
  if (parse_into(c->cfg, i, text, &e) != AFSIM_OK) {
    ini_fail(c, "%s", e.msg);
    return 0;
  }
  c->cfg->is_set[i] = c->mark;
  return 1;
}

static afsim_status ini_run(ini_ctx *c, const char *where) {
  int rc = ini_parse_stream(ini_read_line, c, config_ini_line, c);
  if (c->failed) {
    afsim_error e = c->err ? *c->err : (afsim_error){0};
    return afsim_error_set(c->err, AFSIM_ERR_INPUT, "%s:%d: %s", where, c->fail_line, e.msg);
  }
  if (rc != 0)
    return afsim_error_set(c->err, AFSIM_ERR_INPUT, "%s:%d: cannot parse this line (expected [section] or key = value)",
                           where, rc);
  return AFSIM_OK;
}

/* libinih (Debian's build) reads lines of at most 199 characters and silently splits
 * longer ones; refuse them instead of misreading the rest of the line as a key. */
#define INI_LINE_MAX 199

/* NUL and other control characters (but tab, CR, LF) anywhere in a config file are
 * errors naming the line: libinih would end a line at a NUL and read "Pe = 1\0 8" as 1. */
static afsim_status check_file_bytes(FILE *f, const char *path, afsim_error *err) {
  int line = 1, ch;
  while ((ch = fgetc(f)) != EOF) {
    if (ch == '\n') line++;
    else if ((ch < 0x20 && ch != '\t' && ch != '\r') || ch == 0x7f)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s:%d: control character 0x%02x%s in the file", path, line, ch,
                             ch == 0 ? " (NUL)" : "");
  }
  rewind(f);
  return AFSIM_OK;
}

afsim_status afsim_config_load_file(afsim_config *cfg, const char *path, afsim_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: cannot read config file: %s", path, strerror(errno));
  if (check_file_bytes(f, path, err) != AFSIM_OK) {
    fclose(f);
    return AFSIM_ERR_INPUT;
  }
  int line = 1, len = 0, ch;
  while ((ch = fgetc(f)) != EOF) {
    if (ch == '\n') {
      line++;
      len = 0;
    } else if (++len > INI_LINE_MAX) {
      fclose(f);
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s:%d: line longer than %d characters", path, line, INI_LINE_MAX);
    }
  }
  rewind(f);
  ini_ctx c = {.cfg = cfg, .err = err, .name = path, .mark = 1, .file = f};
  afsim_status st = ini_run(&c, path);
  fclose(f);
  return st;
}

afsim_status afsim_config_load_string(afsim_config *cfg, const char *text, afsim_error *err) {
  ini_ctx c = {.cfg = cfg, .err = err, .name = "<config>", .mark = 2, .pos = text};
  return ini_run(&c, "<config>");
}

static afsim_status check_range(const afsim_config *cfg, int i, afsim_error *err) {
  const key_def *k = &keys[i];
  double v;
  if (k->info.type == AFSIM_KEY_DOUBLE) v = *(const double *)cfield(cfg, i);
  else if (k->info.type == AFSIM_KEY_INT) v = *(const int *)cfield(cfg, i);
  else if (k->info.type == AFSIM_KEY_LONG) v = (double)*(const long *)cfield(cfg, i);
  else return AFSIM_OK;
  const char *need = NULL;
  switch (k->rule) {
    case R_ANY: break;
    case R_POS: if (!(v > 0)) need = "must be > 0"; break;
    case R_NONNEG: if (!(v >= 0)) need = "must be >= 0"; break;
    case R_GE1: if (!(v >= 1)) need = "must be >= 1"; break;
    case R_DIM: if (v != 1 && v != 2) need = "must be 1 or 2"; break;
    case R_EVEN8: if (!(v >= 8) || fmod(v, 2) != 0) need = "must be even and >= 8"; break;
  }
  if (!need && k->info.type == AFSIM_KEY_DOUBLE && !isfinite(v) && !(isnan(v) && !cfg->is_set[i])) need = "must be finite";
  if (need) {
    char text[64];
    afsim_config_value_text(cfg, i, text, sizeof text);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s.%s = %s: %s (%s)", k->info.section, k->info.name, text, need,
                           k->info.help);
  }
  return AFSIM_OK;
}

int afsim_choice_index(const afsim_choice *choice, const char *value) {
  char buf[AFSIM_NAME_LEN];
  while (isspace((unsigned char)*value)) value++;
  size_t n = strlen(value);
  while (n > 0 && isspace((unsigned char)value[n - 1])) n--;
  if (n >= sizeof buf) return -1;
  memcpy(buf, value, n);
  buf[n] = '\0';
  const char *name = buf, *canonical = choice->alias ? choice->alias(buf) : NULL;
  for (int pass = 0; pass < 2; pass++, name = canonical)
    for (int i = 0; name && choice->name(i); i++)
      if (strcmp(choice->name(i), name) == 0) return i;
  return -1;
}

void afsim_choice_list(const afsim_choice *choice, const char *sep, char *buf, size_t len) {
  int n = 0;
  while (choice->name(n)) n++;
  if (len) buf[0] = '\0';
  for (int i = 0; i < n; i++) {
    size_t used = strlen(buf);
    const char *s = i == 0 ? "" : sep ? sep : i == n - 1 ? " or " : ", ";
    snprintf(buf + used, len - used, "%s%s", s, choice->name(i));
  }
}

void afsim_config_key_help(int i, char *buf, size_t len) {
  if (i < 0 || i >= NKEYS) {
    if (len) buf[0] = '\0';
    return;
  }
  const afsim_key_info *k = &keys[i].info;
  char names[256] = "";
  if (k->choice) afsim_choice_list(k->choice, " | ", names, sizeof names);
  snprintf(buf, len, "%s%s%s", k->help, names[0] ? ": " : "", names);
}

/* The text choices, which a caller may have written into the structure directly. */
static afsim_status check_choices(const afsim_config *cfg, afsim_error *err) {
  for (int i = 0; i < NKEYS; i++) {
    const afsim_choice *ch = keys[i].info.choice;
    if (!ch || ch->stored_as_index) continue;
    const char *value = cfield(cfg, i);
    if (afsim_choice_index(ch, value) >= 0) continue;
    char names[256];
    afsim_choice_list(ch, NULL, names, sizeof names);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s.%s = '%s': must be %s", keys[i].info.section, keys[i].info.name,
                           value, names);
  }
  return AFSIM_OK;
}

/* A key given explicitly (is_set == 1: a file or --set, not a stored configuration) that this
 * run would not use: the other dimension's keys, error control of a fixed-step scheme, the
 * parameters of another initial condition. Say which key to use instead. */
static afsim_status check_effect(const afsim_config *cfg, const afsim_stepper_type *stepper, afsim_error *err) {
  static const struct {
    const char *section, *name;
    int dim;            /* 1 or 2: used only in that dimension (0: any) */
    const char *advice;
  } only[] = {
    {"domain", "L", 1, "use domain.Lx and domain.Ly, or set domain.dim = 1"},
    {"domain", "N", 1, "use domain.Nx and domain.Ny, or set domain.dim = 1"},
    {"domain", "Lx", 2, "use domain.L, or set domain.dim = 2"},
    {"domain", "Ly", 2, "a 1D run has no y (domain.L is its length), or set domain.dim = 2"},
    {"domain", "Nx", 2, "use domain.N, or set domain.dim = 2"},
    {"domain", "Ny", 2, "a 1D run has no y (domain.N is its grid), or set domain.dim = 2"},
    {"model", "eps", 2, "the 1D model has no bulk viscosity; set domain.dim = 2 for the 2D model"},
    {"init", "y0", 2, "use init.x0, or set domain.dim = 2"},
    {"init", "x1", 2, "init.type = gauss2 (two bumps) is 2D only; set domain.dim = 2"},
    {"init", "y1", 2, "init.type = gauss2 (two bumps) is 2D only; set domain.dim = 2"},
    {"init", "m", 2, "use init.n, or set domain.dim = 2"},
    {"output", "snapshots", 2, "heat-map panels are 2D only; use output.png for the 1D kymograph"},
    {"output", "section_y", 2, "the 1D kymograph is the whole field; set domain.dim = 2 for sections"},
    {"output", "movie", 2, "movie frames are 2D only; use output.png for the 1D kymograph"},
    {"output", "N", 1, "use output.Nx and output.Ny, or set domain.dim = 1"},
    {"output", "Nx", 2, "use output.N, or set domain.dim = 2"},
    {"output", "Ny", 2, "a 1D run has no y (output.N is its output grid), or set domain.dim = 2"},
    {"fftw", "threads", 2, "1D runs are serial (afsim sweep --jobs N runs many at once)"},
  };
  const int dim = cfg->domain.dim;
  for (size_t q = 0; q < sizeof only / sizeof only[0]; q++) {
    int i = key_index(only[q].section, only[q].name);
    if (i < 0 || cfg->is_set[i] != 1 || only[q].dim == dim) continue;
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s.%s has no effect in a %dD run (domain.dim = %d): %s",
                           only[q].section, only[q].name, dim, dim, only[q].advice);
  }
  if (stepper->embedded_order == 0) {
    static const char *const control[] = {"rtol", "atol"};
    for (int q = 0; q < 2; q++) {
      int i = key_index("time", control[q]);
      if (i >= 0 && cfg->is_set[i] == 1)
        return afsim_error_set(err, AFSIM_ERR_INPUT,
                               "time.%s has no effect with time.scheme = %s (fixed steps of time.dt): use time.dt, "
                               "or time.scheme = adaptive for error control",
                               control[q], stepper->name);
    }
  }
  /* an init.* key that the chosen initial condition does not read (afsim/init.h) */
  const afsim_init_type *type = afsim_init_lookup(cfg->init.type);
  for (int i = 0; i < NKEYS; i++) {
    if (strcmp(keys[i].info.section, "init") != 0 || cfg->is_set[i] != 1 || afsim_init_reads(type, keys[i].info.name))
      continue;
    char readers[128] = "";
    for (int t = 0; t < afsim_init_count(); t++)
      if (afsim_init_reads(afsim_init_at(t), keys[i].info.name))
        snprintf(readers + strlen(readers), sizeof readers - strlen(readers), "%s%s", readers[0] ? "," : "",
                 afsim_init_at(t)->name);
    if (readers[0])
      return afsim_error_set(err, AFSIM_ERR_INPUT, "init.%s has no effect with init.type = %s: it is read by init.type = %s",
                             keys[i].info.name, cfg->init.type, readers);
  }
  return AFSIM_OK;
}

/* domain.refine, N_max and the output grid (output.N / Nx / Ny; 0 follows the domain grid). */
static afsim_status finalize_refine(const afsim_config *cfg, afsim_error *err) {
  int two_d = cfg->domain.dim == 2;
  for (int d = 0; d < 1 + two_d; d++) {
    int n0 = two_d ? (d ? cfg->domain.Ny : cfg->domain.Nx) : cfg->domain.N, no = afsim_config_output_n(cfg, d);
    const char *oname = two_d ? (d ? "output.Ny" : "output.Nx") : "output.N";
    const char *dname = two_d ? (d ? "domain.Ny" : "domain.Nx") : "domain.N";
    if (no < 2 || n0 % no != 0 || no % 2 != 0)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s = %d: must be an even divisor of %s = %d (or 0: the same)",
                             oname, no, dname, n0);
    if (cfg->domain.N_max != 0 && cfg->domain.N_max < n0)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "domain.N_max = %d: must be >= %s = %d (or 0: the default)",
                             cfg->domain.N_max, dname, n0);
  }
  return AFSIM_OK;
}

afsim_status afsim_config_finalize(afsim_config *cfg, afsim_error *err) {
  afsim_status st;
  /* Derived defaults: the paper's AS = 3 A0, IS = 3 I0. */
  if (!cfg->is_set[key_index("model", "AS")]) cfg->model.AS = 3 * cfg->model.A0;
  if (!cfg->is_set[key_index("model", "IS")]) cfg->model.IS = 3 * cfg->model.I0;
  if ((st = check_choices(cfg, err)) != AFSIM_OK) return st;
  const afsim_stepper_type *stepper = afsim_stepper_lookup(cfg->time.scheme);
  if (!cfg->is_set[key_index("time", "dt")]) cfg->time.dt = stepper->default_dt;
  double lx = cfg->domain.dim == 2 ? cfg->domain.Lx : cfg->domain.L;
  if (!cfg->is_set[key_index("init", "x0")]) cfg->init.x0 = 0.5 * lx;
  if (!cfg->is_set[key_index("init", "y0")]) cfg->init.y0 = cfg->domain.dim == 2 ? 0.5 * cfg->domain.Ly : 0;
  if (!cfg->is_set[key_index("output", "section_y")]) cfg->output.section_y = cfg->domain.dim == 2 ? 0.5 * cfg->domain.Ly : 0;
  for (int i = 0; i < NKEYS; i++)
    if ((st = check_range(cfg, i, err)) != AFSIM_OK) return st;
  const afsim_init_type *init = afsim_init_lookup(cfg->init.type);
  if (init->check && (st = init->check(cfg, err)) != AFSIM_OK) return st;
  if (cfg->output.file[0] == '\0') return afsim_error_set(err, AFSIM_ERR_INPUT, "output.file is empty");
  if (cfg->output.compress > 9)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "output.compress = %d: must be 0 (none) to 9", cfg->output.compress);
  unsigned fields;
  if ((st = afsim_output_fields(cfg->output.fields, cfg->domain.dim, &fields, err)) != AFSIM_OK) return st;
  if ((st = finalize_refine(cfg, err)) != AFSIM_OK) return st;
  return check_effect(cfg, stepper, err);
}

afsim_status afsim_output_fields(const char *text, int dim, unsigned *mask, afsim_error *err) {
  *mask = 0;
  const char *s = text ? text : "";
  for (;;) {
    while (isspace((unsigned char)*s)) s++;
    size_t n = strcspn(s, ",");
    size_t m = n;
    while (m > 0 && isspace((unsigned char)s[m - 1])) m--;
    unsigned bit = 0;
    if (m == 1 && s[0] == 'A') bit = AFSIM_FIELD_A;
    else if (m == 1 && s[0] == 'I') bit = AFSIM_FIELD_I;
    else if (m == 1 && s[0] == 'v') bit = dim == 2 ? AFSIM_FIELD_VY : AFSIM_FIELD_VX;
    else if (m == 1 && s[0] == 'u' && dim == 2) bit = AFSIM_FIELD_VX;
    else if (m == 8 && strncmp(s, "velocity", 8) == 0) bit = AFSIM_FIELD_VX | (dim == 2 ? AFSIM_FIELD_VY : 0);
    if (!bit)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "output.fields = '%s': '%.*s' is not a field (%s)", text ? text : "",
                             (int)m, s, dim == 2 ? "A, I, u, v, velocity" : "A, I, v, velocity");
    *mask |= bit;
    if (s[n] != ',') break;
    s += n + 1;
  }
  if (!(*mask & AFSIM_FIELD_A))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "output.fields = '%s': must include A (readers and figures use it)",
                           text ? text : "");
  return AFSIM_OK;
}

void afsim_config_value_text(const afsim_config *cfg, int i, char *buf, size_t len) {
  const key_def *k = &keys[i];
  const void *p = cfield(cfg, i);
  switch (k->info.type) {
    case AFSIM_KEY_DOUBLE: snprintf(buf, len, "%.17g", *(const double *)p); break;
    case AFSIM_KEY_INT: snprintf(buf, len, "%d", *(const int *)p); break;
    case AFSIM_KEY_LONG: snprintf(buf, len, "%ld", *(const long *)p); break;
    case AFSIM_KEY_STRING: snprintf(buf, len, "%s", (const char *)p); break;
    case AFSIM_KEY_CHOICE:
      if (k->info.choice->stored_as_index) {
        const char *name = k->info.choice->name(*(const int *)p);
        snprintf(buf, len, "%s", name ? name : "?");
      } else {
        snprintf(buf, len, "%s", (const char *)p);
      }
      break;
  }
}

double afsim_config_value_double(const afsim_config *cfg, int i) {
  const void *p = cfield(cfg, i);
  switch (keys[i].info.type) {
    case AFSIM_KEY_DOUBLE: return *(const double *)p;
    case AFSIM_KEY_INT: return *(const int *)p;
    case AFSIM_KEY_LONG: return (double)*(const long *)p;
    case AFSIM_KEY_CHOICE: return keys[i].info.choice->stored_as_index ? *(const int *)p : NAN;
    case AFSIM_KEY_STRING: break;
  }
  return NAN;
}

/* Append to a growing heap buffer. */
typedef struct sbuf { char *s; size_t n, cap; int oom; } sbuf;
static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...) {
  if (b->oom) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
    va_end(ap);
    if (w < 0) { b->oom = 1; return; }
    if (b->s && b->n + (size_t)w < b->cap) { b->n += (size_t)w; return; }
    size_t cap = (b->cap ? 2 * b->cap : 1024) + (size_t)w;
    char *s = realloc(b->s, cap);
    if (!s) { b->oom = 1; return; }
    b->s = s;
    b->cap = cap;
  }
}

char *afsim_config_to_ini(const afsim_config *cfg) {
  sbuf b = {0};
  const char *section = "";
  for (int i = 0; i < NKEYS; i++) {
    if (strcmp(section, keys[i].info.section) != 0) {
      section = keys[i].info.section;
      sb_printf(&b, "%s[%s]\n", i ? "\n" : "", section);
    }
    char v[AFSIM_PATH_LEN + 8];
    afsim_config_value_text(cfg, i, v, sizeof v);
    if (strcmp(keys[i].info.name, "png") == 0 && v[0] == '\0') snprintf(v, sizeof v, "none");
    if (keys[i].info.type == AFSIM_KEY_DOUBLE && isnan(*(const double *)cfield(cfg, i)))
      sb_printf(&b, "; %s = %s\n", keys[i].info.name, keys[i].info.default_text); /* unset: its default applies */
    else
      sb_printf(&b, "%s = %s\n", keys[i].info.name, v);
  }
  if (b.oom) { free(b.s); return NULL; }
  return b.s;
}

char *afsim_config_help_text(void) {
  sbuf b = {0};
  const char *section = "";
  for (int i = 0; i < NKEYS; i++) {
    if (strcmp(section, keys[i].info.section) != 0) {
      section = keys[i].info.section;
      sb_printf(&b, "  [%s]\n", section);
    }
    char help[512];
    afsim_config_key_help(i, help, sizeof help);
    sb_printf(&b, "    %-10s %-40s default %s\n", keys[i].info.name, help, keys[i].info.default_text);
  }
  if (b.oom) { free(b.s); return NULL; }
  return b.s;
}
