/* Sweep specifications: --vary axes, the list of analyses, the plan of every run, the
 * columns of the results table, and the checks made before any run starts. */
#include "afsim/sweep.h"
#include "afsim/measures.h"
#include "afsim/run_stats.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Shortest of %.15g, %.16g, %.17g that reads back to v exactly: "0.1", not
 * "0.10000000000000001", and the table's numbers survive text (journal, CSV). */
static void shortest_text(double v, char *buf, size_t len) {
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(buf, len, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) return;
  }
}

static char *trimmed_copy(const char *s, size_t n) {
  while (n > 0 && isspace((unsigned char)*s)) s++, n--;
  while (n > 0 && isspace((unsigned char)s[n - 1])) n--;
  char *out = malloc(n + 1);
  if (!out) return NULL;
  memcpy(out, s, n);
  out[n] = '\0';
  return out;
}

void afsim_sweep_axis_free(afsim_sweep_axis *axis) {
  if (!axis) return;
  if (axis->texts)
    for (size_t i = 0; i < axis->count; i++) free(axis->texts[i]);
  free(axis->texts);
  free(axis->values);
  axis->texts = NULL;
  axis->values = NULL;
  axis->count = 0;
}

static int key_is_numeric(int key) {
  afsim_key_type t = afsim_config_key(key)->type;
  return t == AFSIM_KEY_DOUBLE || t == AFSIM_KEY_INT || t == AFSIM_KEY_LONG;
}

static int key_is_integer(int key) {
  afsim_key_type t = afsim_config_key(key)->type;
  return t == AFSIM_KEY_INT || t == AFSIM_KEY_LONG;
}

static afsim_status axis_alloc(afsim_sweep_axis *axis, size_t count, afsim_error *err) {
  axis->count = 0;
  axis->values = calloc(count, sizeof(double));
  axis->texts = calloc(count, sizeof(char *));
  if (!axis->values || !axis->texts) {
    afsim_sweep_axis_free(axis);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  return AFSIM_OK;
}

/* Check value text against the key (type and parse) and store it as value i. */
static afsim_status axis_add(afsim_sweep_axis *axis, const char *spec, char *text, afsim_error *err) {
  afsim_config scratch;
  afsim_config_defaults(&scratch);
  afsim_error e;
  if (afsim_config_set_value(&scratch, axis->name, text, &e) != AFSIM_OK) {
    free(text);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: %s", spec, e.msg);
  }
  size_t i = axis->count;
  if (axis->numeric) {
    axis->values[i] = afsim_config_value_double(&scratch, axis->key);
    /* keep the text of the value the configuration holds */
    if (afsim_config_key(axis->key)->type == AFSIM_KEY_DOUBLE) {
      char buf[64];
      shortest_text(axis->values[i], buf, sizeof buf);
      char *t = strdup(buf);
      if (!t) {
        free(text);
        return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
      }
      free(text);
      text = t;
    }
  } else {
    axis->values[i] = (double)i;
  }
  for (size_t j = 0; j < i; j++) {
    int same = axis->numeric ? axis->values[j] == axis->values[i] : strcmp(axis->texts[j], text) == 0;
    if (same) {
      afsim_status st = afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: value %s is listed twice", spec, text);
      free(text);
      return st;
    }
  }
  axis->texts[i] = text;
  axis->count++;
  return AFSIM_OK;
}

/* Read KEY (before '=' or ':') of a --vary spec into axis; *sep gets the separator, *list_form whether it is '='. */
static afsim_status axis_parse_key(const char *spec, afsim_sweep_axis *axis, const char **sep_out, int *list_form_out,
                                   afsim_error *err) {
  const char *eq = strchr(spec, '='), *colon = strchr(spec, ':');
  int list_form = eq && (!colon || eq < colon);
  const char *sep = list_form ? eq : colon;
  if (!sep)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary '%s': expected KEY:start:stop:count or KEY=v1,v2,...", spec);
  char *key = trimmed_copy(spec, (size_t)(sep - spec));
  if (!key) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  if (!key[0]) {
    free(key);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary '%s': the key is missing before '%c'", spec, *sep);
  }
  afsim_error e;
  int k = afsim_config_find_key(key, &e);
  free(key);
  if (k < 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: %s", spec, e.msg);
  const afsim_key_info *info = afsim_config_key(k);
  axis->key = k;
  snprintf(axis->name, sizeof axis->name, "%s.%s", info->section, info->name);
  axis->numeric = key_is_numeric(k);
  *sep_out = sep;
  *list_form_out = list_form;
  return AFSIM_OK;
}

/* Add text (owned) as the next value; on failure free the axis. */
static afsim_status axis_add_or_free(afsim_sweep_axis *axis, const char *spec, char *text, afsim_error *err) {
  afsim_status st = axis_add(axis, spec, text, err);
  if (st != AFSIM_OK) afsim_sweep_axis_free(axis);
  return st;
}

/* Fill axis from the list form KEY=v1,v2,... (rest: the text after '='). */
static afsim_status axis_parse_list(const char *spec, const char *rest, afsim_sweep_axis *axis, afsim_error *err) {
  afsim_status st;
  size_t n = 1;
  for (const char *p = rest; *p; p++) n += *p == ',';
  const char *q = rest;
  while (isspace((unsigned char)*q)) q++;
  if (!*q) return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: the list of values is empty", spec);
  if ((st = axis_alloc(axis, n, err)) != AFSIM_OK) return st;
  const char *p = rest;
  for (size_t i = 0; i < n; i++) {
    const char *end = strchr(p, ',');
    size_t len = end ? (size_t)(end - p) : strlen(p);
    char *text = trimmed_copy(p, len);
    if (!text) {
      afsim_sweep_axis_free(axis);
      return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
    }
    if (!text[0]) {
      free(text);
      afsim_sweep_axis_free(axis);
      return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: value %zu of the list is empty", spec, i + 1);
    }
    if ((st = axis_add_or_free(axis, spec, text, err)) != AFSIM_OK) return st;
    p = end ? end + 1 : p + len;
  }
  return AFSIM_OK;
}

/* Read start:stop:count of the range form (rest: the text after KEY:) and check them. */
static afsim_status axis_range_bounds(const char *spec, const char *rest, const afsim_sweep_axis *axis,
                                      double *start_out, double *stop_out, long *count_out, afsim_error *err) {
  if (!axis->numeric)
    return afsim_error_set(err, AFSIM_ERR_INPUT,
                           "--vary %s: %s is not a number key: list its values (%s=v1,v2,...)", spec, axis->name,
                           axis->name);
  double start, stop;
  char *end;
  errno = 0;
  start = strtod(rest, &end);
  if (end == rest || *end != ':' || !isfinite(start))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: start is not a number (KEY:start:stop:count)", spec);
  rest = end + 1;
  stop = strtod(rest, &end);
  if (end == rest || *end != ':' || !isfinite(stop))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: stop is not a number (KEY:start:stop:count)", spec);
  rest = end + 1;
  long count = strtol(rest, &end, 10);
  while (isspace((unsigned char)*end)) end++;
  if (end == rest || *end || errno == ERANGE)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: count is not an integer (KEY:start:stop:count)", spec);
  if (count < 1) return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: count must be >= 1", spec);
  if (count > 10000000) return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: count %ld is too large", spec, count);
  if (count == 1 && start != stop)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: count 1 needs start = stop (or write %s=VALUE)", spec,
                           axis->name);
  *start_out = start;
  *stop_out = stop;
  *count_out = count;
  return AFSIM_OK;
}

/* Fill axis from the range form KEY:start:stop:count (rest: the text after ':'). */
static afsim_status axis_parse_range(const char *spec, const char *rest, afsim_sweep_axis *axis, afsim_error *err) {
  afsim_status st;
  double start = 0, stop = 0;
  long count = 0;
  if ((st = axis_range_bounds(spec, rest, axis, &start, &stop, &count, err)) != AFSIM_OK) return st;
  if ((st = axis_alloc(axis, (size_t)count, err)) != AFSIM_OK) return st;
  for (long i = 0; i < count; i++) {
    /* start + (stop - start) i / (count - 1): both ends exact */
    double v = count == 1 ? start : i == count - 1 ? stop : start + (stop - start) * (double)i / (double)(count - 1);
    char buf[64];
    if (key_is_integer(axis->key)) {
      double r = nearbyint(v);
      if (fabs(v - r) > 1e-9 * fmax(1, fabs(v))) {
        afsim_sweep_axis_free(axis);
        return afsim_error_set(err, AFSIM_ERR_INPUT,
                               "--vary %s: %s is an integer key but value %ld of the range is %.6g", spec,
                               axis->name, i + 1, v);
      }
      snprintf(buf, sizeof buf, "%.0f", r);
    } else {
      shortest_text(v, buf, sizeof buf);
    }
    char *text = strdup(buf);
    if (!text) {
      afsim_sweep_axis_free(axis);
      return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
    }
    if ((st = axis_add_or_free(axis, spec, text, err)) != AFSIM_OK) return st;
  }
  return AFSIM_OK;
}

afsim_status afsim_sweep_axis_parse(const char *spec, afsim_sweep_axis *axis, afsim_error *err) {
  memset(axis, 0, sizeof *axis);
  const char *sep = NULL;
  int list_form = 0;
  afsim_status st = axis_parse_key(spec, axis, &sep, &list_form, err);
  if (st != AFSIM_OK) return st;
  if (list_form) return axis_parse_list(spec, sep + 1, axis, err);
  /* KEY:start:stop:count */
  return axis_parse_range(spec, sep + 1, axis, err);
}

/* ---- analyses: the measures of afsim/measures.h ---- */

const afsim_measure *afsim_sweep_measure(size_t i) {
  static const char *const first[] = {"incoherence", "classify", "psd", "lyapunov", "svd"};
  const size_t nfirst = sizeof first / sizeof first[0];
  if (i < nfirst) return afsim_measure_find(first[i]);
  /* the others in table order */
  for (size_t t = 0, k = nfirst; t < afsim_measure_count(); t++) {
    const afsim_measure *m = afsim_measure_at(t);
    int listed = 0;
    for (size_t f = 0; f < nfirst; f++) listed |= strcmp(m->name, first[f]) == 0;
    if (!listed && k++ == i) return m;
  }
  return NULL;
}

/* The plan's measures as bits of the sweep order (the fingerprint's numbering). */
static unsigned sweep_order_mask(unsigned analyses) {
  unsigned mask = 0;
  for (size_t i = 0; i < afsim_measure_count(); i++)
    if (analyses & afsim_sweep_measure(i)->flag) mask |= 1u << i;
  return mask;
}

afsim_status afsim_sweep_parse_analyses(const char *list, unsigned *mask, afsim_error *err) {
  return afsim_measure_parse_list(list, "--analyze", mask, err);
}

void afsim_sweep_analysis_defaults(afsim_sweep_analysis_opts *o) {
  afsim_analysis_opts a;
  afsim_analysis_defaults(&a);
  memset(o, 0, sizeof *o);
  o->transient = NAN;
  o->max_rows = 2048;
  o->delta = a.delta;
  o->gopal_bin = a.gopal_bin;
  o->gopal_delta = a.gopal_delta;
  o->site = a.site;
  o->classify = a.classify;
  o->classify.peaks = a.peaks;
}

/* ---- the plan ---- */

static int key_named(const afsim_sweep_axis *a, const char *name) { return strcmp(a->name, name) == 0; }

static void add_column(afsim_sweep_plan *p, const char *name) {
  snprintf(p->columns[p->ncols], AFSIM_SWEEP_NAME_LEN, "%s", name);
  p->ncols++;
}

/* The table's columns: coordinates, status, run statistics, then the analyses' scalars
 * (the order afsim_sweep_run_one fills them in). */
static void build_columns(afsim_sweep_plan *p) {
  p->ncols = 0;
  add_column(p, "run");
  for (size_t a = 0; a < p->naxes; a++) add_column(p, p->axes[a].name);
  p->col_seed = (int)p->ncols;
  add_column(p, "seed");
  p->col_status = (int)p->ncols;
  add_column(p, "status");
  p->col_wall = p->col_first_stat = (int)p->ncols;
  p->col_cpu = p->col_wall + 1;
  /* the row's wall and CPU times (the whole run with its analyses), then the run's statistics */
  add_column(p, "wall_s");
  add_column(p, "cpu_s");
  int dim_varied = 0;
  for (size_t a = 0; a < p->naxes; a++) dim_varied |= key_named(&p->axes[a], "domain.dim");
  p->stat_dim = !dim_varied && p->base.domain.dim == 2 ? 2 : 1;
  for (size_t i = 0; i < afsim_run_stat_count(); i++)
    if (!afsim_run_stat_at(i)->wall) add_column(p, afsim_run_stat_name(afsim_run_stat_at(i), p->stat_dim));
  /* the measures' scalar columns, in the sweep order */
  p->col_class = -1;
  for (size_t k = 0; k < afsim_measure_count(); k++) {
    const afsim_measure *m = afsim_sweep_measure(k);
    if (!(p->analyses & m->flag)) continue;
    if (m->flag == AFSIM_ANALYZE_CLASSIFY) p->col_class = (int)p->ncols;
    for (size_t i = 0; i < m->ncolumns; i++) add_column(p, m->columns[i].name);
  }
}

int afsim_sweep_column(const afsim_sweep_plan *plan, const char *name) {
  for (size_t i = 0; i < plan->ncols; i++)
    if (strcmp(plan->columns[i], name) == 0) return (int)i;
  return -1;
}

void afsim_sweep_run_coords(const afsim_sweep_plan *plan, size_t run, size_t *idx, long *seed_index) {
  size_t point = run / (size_t)plan->seeds;
  if (seed_index) *seed_index = (long)(run % (size_t)plan->seeds);
  for (size_t a = plan->naxes; a-- > 0;) {
    idx[a] = point % plan->axes[a].count;
    point /= plan->axes[a].count;
  }
}

/* Base plus the values of point idx and seed (seed < 0: keep the base's), not finalized. */
static afsim_status point_config(const afsim_sweep_plan *plan, const size_t *idx, long seed, afsim_config *cfg,
                                 afsim_error *err) {
  *cfg = plan->base;
  afsim_status st;
  for (size_t a = 0; a < plan->naxes; a++)
    if ((st = afsim_config_set_value(cfg, plan->axes[a].name, plan->axes[a].texts[idx[a]], err)) != AFSIM_OK)
      return st;
  if (seed >= 0) {
    char s[32];
    snprintf(s, sizeof s, "%ld", seed);
    if ((st = afsim_config_set_value(cfg, "init.seed", s, err)) != AFSIM_OK) return st;
  }
  return AFSIM_OK;
}

afsim_status afsim_sweep_run_config(const afsim_sweep_plan *plan, size_t run, afsim_config *cfg, afsim_error *err) {
  if (run >= plan->nruns) return afsim_error_set(err, AFSIM_ERR_INPUT, "run %zu: the sweep has %zu runs", run, plan->nruns);
  size_t idx[AFSIM_SWEEP_MAX_AXES];
  long s;
  afsim_sweep_run_coords(plan, run, idx, &s);
  afsim_status st = point_config(plan, idx, plan->seeds_given ? s + 1 : -1, cfg, err);
  if (st != AFSIM_OK) return st;
  return afsim_config_finalize(cfg, err);
}

/* "model.Pe = 10, model.R = 1" for messages. */
static void point_label(const afsim_sweep_plan *plan, const size_t *idx, char *buf, size_t len) {
  size_t n = 0;
  buf[0] = '\0';
  for (size_t a = 0; a < plan->naxes && n < len; a++)
    n += (size_t)snprintf(buf + n, len - n, "%s%s = %s", a ? ", " : "", plan->axes[a].name, plan->axes[a].texts[idx[a]]);
}

/* FNV-1a, 64 bit. */
static void hash_bytes(unsigned long long *h, const void *data, size_t n) {
  const unsigned char *p = data;
  for (size_t i = 0; i < n; i++) {
    *h ^= p[i];
    *h *= 1099511628211ull;
  }
}
static void hash_str(unsigned long long *h, const char *s) { hash_bytes(h, s, strlen(s) + 1); }
static void hash_num(unsigned long long *h, double v) {
  char buf[64];
  snprintf(buf, sizeof buf, "%.17g", v);
  hash_str(h, buf);
}

static unsigned long long fingerprint(const afsim_sweep_plan *p) {
  unsigned long long h = 1469598103934665603ull;
  hash_str(&h, "afsim sweep v1");
  char *ini = afsim_config_to_ini(&p->base);
  if (ini) hash_str(&h, ini);
  free(ini);
  for (int i = 0; i < afsim_config_key_count(); i++) hash_num(&h, p->base.is_set[i]);
  for (size_t a = 0; a < p->naxes; a++) {
    hash_str(&h, p->axes[a].name);
    for (size_t i = 0; i < p->axes[a].count; i++) hash_str(&h, p->axes[a].texts[i]);
  }
  hash_num(&h, (double)p->seeds);
  hash_num(&h, p->seeds_given);
  hash_num(&h, sweep_order_mask(p->analyses));
  const afsim_sweep_analysis_opts *o = &p->aopts;
  hash_num(&h, o->transient);
  hash_num(&h, (double)o->max_rows);
  hash_num(&h, o->delta);
  hash_num(&h, (double)o->gopal_bin);
  hash_num(&h, o->gopal_delta);
  hash_num(&h, o->site);
  /* of the classification thresholds, subwindows (delta is the one above; the others are
   * taken at their defaults by the command line: afsim_classify_defaults) */
  hash_num(&h, o->classify.subwindows);
  for (size_t i = 0; i < p->ncols; i++) hash_str(&h, p->columns[i]);
  return h;
}


/* Keys a 1D run does not read, and keys a 2D run does not read. */
static int key_for_dim(const char *name) {
  static const char *const only1[] = {"domain.L", "domain.N", NULL};
  static const char *const only2[] = {"domain.Lx", "domain.Ly", "domain.Nx", "domain.Ny", "model.eps",
                                      "init.y0",   "init.x1",   "init.y1",   "output.section_y", NULL};
  for (const char *const *k = only1; *k; k++)
    if (strcmp(name, *k) == 0) return 1;
  for (const char *const *k = only2; *k; k++)
    if (strcmp(name, *k) == 0) return 2;
  return 0;
}

/* Samples in the analysis window of a finalized configuration. */
static long window_samples(const afsim_config *cfg, const afsim_sweep_analysis_opts *o, double *t0) {
  double T = cfg->time.T, every = cfg->output.every;
  *t0 = isnan(o->transient) ? 0.5 * T : o->transient;
  if (*t0 > T) return 0;
  double k0 = ceil(*t0 / every - 1e-9), k1 = floor(T / every + 1e-9);
  return k1 >= k0 ? (long)(k1 - k0) + 1 : 0;
}

static afsim_status check_plan(afsim_sweep_plan *p, const afsim_sweep_spec *spec, afsim_error *err) {
  for (size_t a = 0; a < p->naxes; a++) {
    for (size_t b = 0; b < a; b++)
      if (p->axes[a].key == p->axes[b].key)
        return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary: %s is varied twice", p->axes[a].name);
    static const char *const unused[] = {"output.file", "output.png", "output.movie", "output.snapshots", NULL};
    for (const char *const *u = unused; *u; u++)
      if (key_named(&p->axes[a], *u))
        return afsim_error_set(err, AFSIM_ERR_INPUT,
                               "--vary %s: sweep runs write no files of their own (see --keep-runs), so %s has no "
                               "effect",
                               p->axes[a].name, p->axes[a].name);
    if (key_named(&p->axes[a], "init.seed") && spec->seeds > 0)
      return afsim_error_set(err, AFSIM_ERR_INPUT,
                             "--vary init.seed conflicts with --seeds (which sets init.seed = 1..K): use one of them");
    for (size_t s = 0; s < spec->nsets; s++) {
      const char *eq = strchr(spec->sets[s], '=');
      if (!eq) continue;
      char key[128];
      size_t n = (size_t)(eq - spec->sets[s]);
      if (n >= sizeof key) continue;
      memcpy(key, spec->sets[s], n);
      key[n] = '\0';
      afsim_error e;
      if (afsim_config_find_key(key, &e) == p->axes[a].key)
        return afsim_error_set(err, AFSIM_ERR_INPUT,
                               "--set %s conflicts with --vary %s: the key is given twice (drop one of them)",
                               spec->sets[s], p->axes[a].name);
    }
  }
  int dim_varied = 0;
  for (size_t a = 0; a < p->naxes; a++) dim_varied |= key_named(&p->axes[a], "domain.dim");

  /* Every point: its configuration finalizes, the window holds enough samples. */
  int need_kymo = afsim_measures_need_kymograph(p->analyses);
  size_t idx[AFSIM_SWEEP_MAX_AXES];
  for (size_t point = 0; point < p->npoints; point++) {
    afsim_sweep_run_coords(p, point * (size_t)p->seeds, idx, NULL);
    afsim_config cfg;
    afsim_error e;
    char label[512];
    point_label(p, idx, label, sizeof label);
    if (point_config(p, idx, p->seeds_given ? 1 : -1, &cfg, &e) != AFSIM_OK ||
        afsim_config_finalize(&cfg, &e) != AFSIM_OK)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "point %s%s%s", label[0] ? label : "(base)", ": ", e.msg);
    for (size_t a = 0; a < p->naxes && !dim_varied; a++) {
      int d = key_for_dim(p->axes[a].name);
      if (d && d != cfg.domain.dim)
        return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary %s: the key has no effect when domain.dim = %d",
                               p->axes[a].name, cfg.domain.dim);
    }
    if (p->seeds > 1 && strcmp(cfg.init.type, "random") != 0 && strcmp(cfg.init.type, "gauss2") != 0)
      return afsim_error_set(err, AFSIM_ERR_INPUT,
                             "--seeds %ld: init.type = %s does not use init.seed, so every seed would give the same "
                             "run (use init.type = random%s)",
                             p->seeds, cfg.init.type, cfg.domain.dim == 2 ? " or gauss2" : "");
    size_t np = (size_t)(cfg.domain.dim == 2 ? cfg.domain.Nx : cfg.domain.N);
    if ((p->analyses & AFSIM_ANALYZE_INCOHERENCE) && p->aopts.gopal_bin > np)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "point %s: the bin of Gopal's S (%zu sites) is larger than a row (%zu)",
                             label[0] ? label : "(base)", p->aopts.gopal_bin, np);
    if (need_kymo) {
      double t0;
      long n = window_samples(&cfg, &p->aopts, &t0);
      if (n < 32)
        return afsim_error_set(err, AFSIM_ERR_INPUT,
                               "point %s: the analysis window [%g, %g] holds %ld samples at output.every = %g; the "
                               "analyses need >= 32 (lower output.every, raise time.T or lower --transient)",
                               label[0] ? label : "(base)", t0, cfg.time.T, n, cfg.output.every);
    }
  }
  return AFSIM_OK;
}

afsim_status afsim_sweep_plan_create(afsim_sweep_plan **out, const afsim_sweep_spec *spec, afsim_error *err) {
  *out = NULL;
  if (spec->nvary > AFSIM_SWEEP_MAX_AXES)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--vary: at most %d keys can be varied", AFSIM_SWEEP_MAX_AXES);
  if (spec->seeds < 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "--seeds %ld: must be >= 1", spec->seeds);
  afsim_sweep_plan *p = calloc(1, sizeof *p);
  if (!p) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  p->base = *spec->base;
  p->seeds = spec->seeds > 0 ? spec->seeds : 1;
  p->seeds_given = spec->seeds > 0;
  if (spec->aopts) p->aopts = *spec->aopts;
  else afsim_sweep_analysis_defaults(&p->aopts);
  afsim_status st = afsim_sweep_parse_analyses(spec->analyze, &p->analyses, err);
  if (st != AFSIM_OK) goto fail;
  if (p->aopts.max_rows < 32) {
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "--max-rows %ld: must be >= 32", p->aopts.max_rows);
    goto fail;
  }
  if (!(p->aopts.delta >= 0)) {
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "--delta %g: must be >= 0", p->aopts.delta);
    goto fail;
  }
  if (!isnan(p->aopts.transient) && !(p->aopts.transient >= 0)) {
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "--transient %g: must be >= 0", p->aopts.transient);
    goto fail;
  }
  p->npoints = 1;
  for (size_t a = 0; a < spec->nvary; a++) {
    if ((st = afsim_sweep_axis_parse(spec->vary[a], &p->axes[a], err)) != AFSIM_OK) goto fail;
    p->naxes = a + 1;
    if (p->npoints > SIZE_MAX / p->axes[a].count) {
      st = afsim_error_set(err, AFSIM_ERR_INPUT, "--vary: too many points");
      goto fail;
    }
    p->npoints *= p->axes[a].count;
  }
  if (p->npoints > (size_t)1e9 / (size_t)p->seeds) {
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "the sweep has more than 1e9 runs");
    goto fail;
  }
  p->nruns = p->npoints * (size_t)p->seeds;
  build_columns(p);
  if ((st = check_plan(p, spec, err)) != AFSIM_OK) goto fail;
  p->fingerprint = fingerprint(p);
  *out = p;
  return AFSIM_OK;
fail:
  afsim_sweep_plan_free(p);
  return st;
}

void afsim_sweep_plan_free(afsim_sweep_plan *plan) {
  if (!plan) return;
  for (size_t a = 0; a < plan->naxes; a++) afsim_sweep_axis_free(&plan->axes[a]);
  free(plan);
}
