/* afsim._core: linear stability (lsa, boundary, phase), analysis of run files, Galerkin
 * models and sweeps. Each returns the dictionary of the command's --json output, under the
 * same names (app/cmd_*.c), plus the arrays the command writes to its files: through the
 * library's report (afsim_analysis_report, afsim_resolution_report) where it has one, else
 * from tables of the result's fields (build.c). Arguments are parsed by tables too. */
#include "core.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/run_stats.h"
#include "afsim/analysis.h"
#include "afsim/galerkin.h"
#include "afsim/io.h"
#include "afsim/lsa.h"
#include "afsim/lsa_summary.h"
#include "afsim/measures.h"
#include "afsim/pde.h"
#include "afsim/sweep.h"

#define N_OF(table) (sizeof(table) / sizeof(table)[0])

/* Raise the library's input error (ConfigError) with the message fmt, ...: NULL. */
static PyObject *input_error(const char *fmt, ...) {
  char msg[AFSIM_MSG_LEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  afsim_error err;
  afsim_error_set(&err, AFSIM_ERR_INPUT, "%s", msg);
  return afpy_raise(&err);
}

static const char *const h5_suffix[] = {".h5", NULL};

/* ---- the mode options of lsa, boundary, phase ---- */

typedef struct mode_opts {
  int nmax, nk;
  double kmax;
  const char *rule;
} mode_opts;
#define MODE_ARGS(mo)                                                                                            \
  {"nmax", AFPY_ARG_INT, &(mo).nmax}, {"kmax", AFPY_ARG_DOUBLE, &(mo).kmax}, {"nk", AFPY_ARG_INT, &(mo).nk}, \
      {"rule", AFPY_ARG_STR_OR_NONE, &(mo).rule}

/* The problem of cfg with the mode options (check: also afsim_lsa_problem_check). 0 with an
 * exception set on failure. */
static int make_problem(const afsim_config *cfg, const mode_opts *mo, int check, afsim_lsa_problem *pb) {
  afsim_error err;
  afsim_lsa_rule rule = AFSIM_LSA_RULE_LEADING;
  if (mo->rule && afsim_lsa_rule_parse(mo->rule, &rule, &err) != AFSIM_OK) return afpy_raise(&err), 0;
  if (check && (mo->nmax < 0 || mo->kmax < 0 || mo->nk < 0 || mo->nk == 1))
    return input_error("nmax, kmax must be positive and continuous >= 2"), 0;
  afsim_lsa_problem_from_config(pb, cfg);
  pb->rule = rule;
  if (afsim_lsa_problem_set_modes(pb, mo->nmax, mo->kmax, mo->nk, &err) != AFSIM_OK ||
      (check && afsim_lsa_problem_check(pb, &err) != AFSIM_OK))
    return afpy_raise(&err), 0;
  return 1;
}

/* ---- lsa ---- */

#define SUMMARY(key, kind, member) AFPY_FIELD(key, kind, afsim_lsa_summary, member)
#define SUMMARY_D(member) SUMMARY(#member, AFPY_DOUBLE, member)
static const afpy_field analytic_fields[] = {
    SUMMARY_D(kappa), SUMMARY_D(s), SUMMARY_D(k2max_trace), SUMMARY_D(kmax_trace), SUMMARY_D(trace_max),
    SUMMARY_D(pe_c_trace), SUMMARY_D(k_c_trace), SUMMARY_D(pe_c_det), SUMMARY_D(k_c_det), SUMMARY_D(pe_c),
    SUMMARY("pe_c_class", AFPY_LSA_CLASS, pe_c_class), SUMMARY("det_always_positive", AFPY_BOOL, det_always_positive),
    SUMMARY_D(pe_eq13), SUMMARY_D(pe_onset_modes),
    AFPY_FIELD_IF_FINITE("pe_onset_class", AFPY_LSA_CLASS, afsim_lsa_summary, pe_onset_class, pe_onset_modes),
    AFPY_FIELD_IF_FINITE("pe_onset_n", AFPY_INT, afsim_lsa_summary, pe_onset_n, pe_onset_modes)};

#define POINT(key, kind, member) AFPY_FIELD(key, kind, afsim_lsa_point, member)
static const afpy_field leading_fields[] = {POINT("n", AFPY_INT, n), POINT("m", AFPY_INT, m),
                                            POINT("k", AFPY_DOUBLE, k), POINT("re", AFPY_DOUBLE, growth),
                                            POINT("im", AFPY_DOUBLE, frequency)};
static const afpy_field class_field[] = {POINT("class", AFPY_LSA_CLASS, cls)}; /* then "rule" */
static const afpy_field point_fields[] = {
    POINT("class_leading", AFPY_LSA_CLASS, cls_leading), POINT("class_any_oscillatory", AFPY_LSA_CLASS, cls_any),
    POINT("growing", AFPY_INT, growing), POINT("growing_real", AFPY_INT, growing_real),
    POINT("growing_complex", AFPY_INT, growing_complex),
    POINT("real_growing_while_leading_complex", AFPY_BOOL, mixed)};
static const afpy_column mode_columns[] = {{"n", AFPY_I64_INT, offsetof(afsim_lsa_mode, n), 1},
                                           {"m", AFPY_I64_INT, offsetof(afsim_lsa_mode, m), 1},
                                           {"k", AFPY_F64, offsetof(afsim_lsa_mode, k), 1},
                                           {"re", AFPY_F64, offsetof(afsim_lsa_mode, re), 2},
                                           {"im", AFPY_F64, offsetof(afsim_lsa_mode, im), 2}};

/* A new dict of the table's fields of base. */
static PyObject *fields_dict(const void *base, const afpy_field *f, size_t n) {
  PyObject *d = PyDict_New();
  return afpy_finish(d, afpy_put_fields(d, base, f, n));
}

PyObject *afpy_lsa(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  afpy_config *c;
  mode_opts mo = {0};
  afpy_args keep;
  const afpy_arg spec[] = {{"cfg", AFPY_ARG_CONFIG, &c}, MODE_ARGS(mo)};
  afsim_lsa_problem pb;
  if (!AFPY_PARSE(args, kw, spec, 1, &keep) || !make_problem(&c->cfg, &mo, 1, &pb)) return NULL;
  size_t nm = afsim_lsa_mode_count(&pb);
  afsim_lsa_mode *modes = malloc((nm ? nm : 1) * sizeof *modes);
  if (!modes) return PyErr_NoMemory();
  afsim_lsa_dispersion(&pb, modes);
  afsim_lsa_point pt;
  afsim_lsa_classify(&pb, &pt);
  afsim_lsa_summary sum;
  afsim_lsa_summarize(&pb, &sum);
  PyObject *d = PyDict_New(), *md = PyDict_New();
  int rc = afpy_put_columns(md, modes, sizeof *modes, nm, mode_columns, N_OF(mode_columns));
  free(modes);
  afpy_put(d, "modes", md, &rc);
  afpy_put(d, "leading", fields_dict(&pt, leading_fields, N_OF(leading_fields)), &rc);
  if (!rc) rc = AFPY_PUT_FIELDS(d, &pt, class_field);
  afpy_put_text(d, "rule", afsim_lsa_rule_name(pb.rule), &rc);
  if (!rc) rc = AFPY_PUT_FIELDS(d, &pt, point_fields);
  afpy_put(d, "analytic", fields_dict(&sum, analytic_fields, N_OF(analytic_fields)), &rc);
  return afpy_finish(d, rc);
}

/* ---- boundary ---- */

#define BOUNDARY(key, kind, member) AFPY_FIELD(key, kind, afsim_lsa_boundary, member)
static const afpy_field boundary_fields[] = {
    BOUNDARY("stable_to_unstable", AFPY_DOUBLE, stable_to_unstable),
    AFPY_FIELD_IF_FINITE("first_unstable_class", AFPY_LSA_CLASS, afsim_lsa_boundary, first_unstable_class,
                         stable_to_unstable),
    BOUNDARY("oscillatory_to_stationary", AFPY_DOUBLE, oscillatory_to_stationary)};
static const afpy_field pe_fields[] = {SUMMARY_D(pe_onset_modes), SUMMARY("pe_c_continuous", AFPY_DOUBLE, pe_c),
                                       SUMMARY_D(pe_eq13)};
#define FIT(key, kind, member) AFPY_FIELD(key, kind, afsim_lsa_fit, member)
static const afpy_field fit_fields[] = {
    FIT("points", AFPY_INT, points), FIT("intercept", AFPY_DOUBLE, intercept), FIT("slope", AFPY_DOUBLE, slope),
    FIT("rms", AFPY_DOUBLE, rms), FIT("slope_through_origin", AFPY_DOUBLE, slope_origin),
    FIT("rms_through_origin", AFPY_DOUBLE, rms_origin)};
#define SEARCH(key, kind, member) AFPY_FIELD(key, kind, afsim_lsa_search, member)
static const afpy_field search_fields[] = {SEARCH("from", AFPY_DOUBLE, from), SEARCH("to", AFPY_DOUBLE, to),
                                           SEARCH("tol", AFPY_DOUBLE, tol), SEARCH("scan", AFPY_INT, scan)};

/* The search of vary over [lo, hi] (both None: Pe's default range), as the command checks it. */
static int boundary_search(const char *vary, PyObject *lo, PyObject *hi, afsim_lsa_search *s, const char **name) {
  afsim_error err;
  if (afsim_lsa_param_lookup(vary, &s->param, name, &err) != AFSIM_OK) return afpy_raise(&err), 0;
  if ((lo == Py_None) != (hi == Py_None)) return input_error("give both ends of the range"), 0;
  if (lo == Py_None && s->param != AFSIM_LSA_PE)
    return input_error("--vary %s needs --from and --to (only Pe has a default range)", *name), 0;
  s->from = lo == Py_None ? 0 : PyFloat_AsDouble(lo);
  s->to = hi == Py_None ? 200 : PyFloat_AsDouble(hi);
  if (PyErr_Occurred()) return 0;
  if (!(s->from < s->to)) {
    afsim_error_set(&err, AFSIM_ERR_INPUT, "--from %g --to %g: need from < to", s->from, s->to);
    return afpy_raise(&err), 0;
  }
  if (s->scan < 1 || !(s->tol > 0)) return input_error("scan must be >= 1 and tol > 0"), 0;
  return 1;
}

static PyObject *boundary_dict(const afsim_lsa_problem *pb, const afsim_lsa_search *s, const char *vary_name,
                               const afsim_lsa_boundary_scan *sc) {
  PyObject *d = PyDict_New();
  int rc = 0;
  afpy_put_text(d, "vary", vary_name, &rc);
  const char *along = sc->along >= 0 ? afsim_lsa_param_name((afsim_lsa_param)sc->along) : NULL;
  if (!along) {
    if (!rc) rc = AFPY_PUT_FIELDS(d, sc->b, boundary_fields);
    if (!rc && s->param == AFSIM_LSA_PE) { /* the exact closed forms beside the root-finding */
      afsim_lsa_summary sum;
      afsim_lsa_summarize(pb, &sum);
      rc = AFPY_PUT_FIELDS(d, &sum, pe_fields);
    }
  } else {
    afpy_put_text(d, "along", along, &rc);
    PyObject *recs = PyList_New(0), *fits = PyDict_New();
    for (size_t i = 0; i < sc->count && !rc; i++) {
      PyObject *e = PyDict_New();
      afpy_put_double(e, along, sc->values[i], &rc);
      if (!rc) rc = AFPY_PUT_FIELDS(e, &sc->b[i], boundary_fields);
      if (!rc) rc = PyList_Append(recs, e);
      Py_XDECREF(e);
    }
    afpy_put(d, "records", recs, &rc);
    afpy_put(fits, "stable_to_unstable", fields_dict(&sc->fit_stable, fit_fields, N_OF(fit_fields)), &rc);
    afpy_put(fits, "oscillatory_to_stationary", fields_dict(&sc->fit_oscillatory, fit_fields, N_OF(fit_fields)),
             &rc);
    afpy_put(d, "fits", fits, &rc);
  }
  if (!rc) rc = AFPY_PUT_FIELDS(d, s, search_fields);
  afpy_put_text(d, "rule", afsim_lsa_rule_name(pb->rule), &rc);
  afpy_put_long(d, "modes", (long long)afsim_lsa_mode_count(pb), &rc);
  afpy_put_long(d, "evaluations", sc->evaluations, &rc);
  afpy_put_double(d, "wall_s", sc->wall_s, &rc);
  return afpy_finish(d, rc);
}

PyObject *afpy_boundary(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  afpy_config *c;
  const char *vary, *along_spec = NULL, *vary_name;
  PyObject *lo = Py_None, *hi = Py_None;
  afsim_lsa_search s = {.scan = 200, .tol = 1e-8};
  mode_opts mo = {0};
  afpy_args keep;
  const afpy_arg spec[] = {{"cfg", AFPY_ARG_CONFIG, &c},   {"vary", AFPY_ARG_STR, &vary},
                           {"lo", AFPY_ARG_OBJECT, &lo},   {"hi", AFPY_ARG_OBJECT, &hi},
                           {"along", AFPY_ARG_STR_OR_NONE, &along_spec}, {"scan", AFPY_ARG_INT, &s.scan},
                           {"tol", AFPY_ARG_DOUBLE, &s.tol}, MODE_ARGS(mo)};
  if (!AFPY_PARSE(args, kw, spec, 2, &keep) || !boundary_search(vary, lo, hi, &s, &vary_name)) return NULL;
  afsim_lsa_axis along = {0};
  afsim_error err;
  if (along_spec && afsim_lsa_axis_parse(along_spec, &along, &err) != AFSIM_OK) return afpy_raise(&err);
  if (along_spec && along.param == s.param)
    return input_error("--along %s: the same parameter as --vary", afsim_lsa_param_name(along.param));
  afsim_lsa_problem pb;
  if (!make_problem(&c->cfg, &mo, 0, &pb)) return NULL;
  afsim_lsa_boundary_scan sc;
  afsim_status st;
  Py_BEGIN_ALLOW_THREADS;
  st = afsim_lsa_boundary_scan_run(&pb, &s, along_spec ? &along : NULL, &sc, &err);
  Py_END_ALLOW_THREADS;
  PyObject *d = st == AFSIM_OK ? boundary_dict(&pb, &s, vary_name, &sc) : afpy_raise(&err);
  afsim_lsa_boundary_scan_free(&sc);
  return d;
}

/* ---- phase ---- */

#define PHASE_ARRAY(key, elem, member, n) AFPY_ARRAY(key, elem, 0, afsim_lsa_phase, member, n)
#define PHASE_GRID(key, elem, member) AFPY_ARRAY2(key, elem, 0, afsim_lsa_phase, member, ny, nx)
static const afpy_array phase_arrays[] = {
    PHASE_ARRAY("x_values", AFPY_F64, x, nx),   PHASE_ARRAY("y_values", AFPY_F64, y, ny),
    PHASE_GRID("class", AFPY_I8, cls),          PHASE_GRID("growth", AFPY_F64, growth),
    PHASE_GRID("frequency", AFPY_F64, frequency), PHASE_GRID("mixed", AFPY_I8, mixed)};
static const afpy_array phase_boundaries[] = {
    PHASE_ARRAY("col_stable_unstable", AFPY_F64, col_stable, nx),
    PHASE_ARRAY("col_oscillatory_stationary", AFPY_F64, col_oscillatory, nx),
    PHASE_ARRAY("row_stable_unstable", AFPY_F64, row_stable, ny),
    PHASE_ARRAY("row_oscillatory_stationary", AFPY_F64, row_oscillatory, ny)};
static const afpy_field phase_fields[] = {AFPY_FIELD("nx", AFPY_SIZE, afsim_lsa_phase, nx),
                                          AFPY_FIELD("ny", AFPY_SIZE, afsim_lsa_phase, ny)};

static PyObject *phase_dict(const afsim_lsa_phase *ph, const afsim_lsa_problem *pb, const char *output,
                            const char *png) {
  PyObject *d = PyDict_New(), *counts = PyDict_New(), *bd = PyDict_New();
  int rc = 0;
  afpy_put_text(d, "x", afsim_lsa_param_name(ph->xa.param), &rc);
  afpy_put_text(d, "y", afsim_lsa_param_name(ph->ya.param), &rc);
  if (!rc) rc = AFPY_PUT_FIELDS(d, ph, phase_fields);
  afpy_put_long(d, "modes", (long long)afsim_lsa_mode_count(pb), &rc);
  afpy_put_text(d, "rule", afsim_lsa_rule_name(pb->rule), &rc);
  for (int k = 0; k < 3; k++) afpy_put_long(counts, afsim_lsa_class_name((afsim_lsa_class)k), ph->counts[k], &rc);
  afpy_put(d, "counts", counts, &rc);
  afpy_put_long(d, "real_growing_while_leading_complex", ph->mixed_count, &rc);
  afpy_put_text(d, "file", output, &rc);
  afpy_put_text(d, "png", png, &rc);
  afpy_put_double(d, "wall_s", ph->wall_s, &rc);
  if (!rc) rc = AFPY_PUT_ARRAYS(d, ph, 0, phase_arrays);
  if (!rc) rc = AFPY_PUT_ARRAYS(bd, ph, 0, phase_boundaries);
  afpy_put(d, "boundary", bd, &rc);
  return afpy_finish(d, rc);
}

PyObject *afpy_phase(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  afpy_config *c;
  const char *xspec, *yspec, *output = NULL, *png = NULL;
  int threads = 0;
  double tol = 1e-8;
  mode_opts mo = {0};
  afpy_args keep;
  const afpy_arg spec[] = {{"cfg", AFPY_ARG_CONFIG, &c},         {"x", AFPY_ARG_STR, &xspec},
                           {"y", AFPY_ARG_STR, &yspec},          {"threads", AFPY_ARG_INT, &threads},
                           {"tol", AFPY_ARG_DOUBLE, &tol},       {"output", AFPY_ARG_PATH_OR_NONE, &output},
                           {"png", AFPY_ARG_PATH_OR_NONE, &png}, MODE_ARGS(mo)};
  if (!AFPY_PARSE(args, kw, spec, 3, &keep)) return NULL;
  afsim_error err;
  afsim_lsa_axis xa, ya;
  afsim_lsa_problem pb;
  afsim_lsa_phase *ph = NULL;
  PyObject *d = NULL;
  if (output && !afpy_has_suffix(output, h5_suffix)) input_error("-o %s: the output must end in .h5", output);
  else if (png && !afpy_has_suffix(png, afpy_figure_suffixes))
    input_error("--png %s: the figure must end in .png, .svg or .pdf", png);
  else if (afsim_lsa_axis_parse(xspec, &xa, &err) != AFSIM_OK || afsim_lsa_axis_parse(yspec, &ya, &err) != AFSIM_OK)
    afpy_raise(&err);
  else if (make_problem(&c->cfg, &mo, 1, &pb)) {
    afsim_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = afsim_lsa_phase_compute(&pb, &xa, &ya, threads < 0 ? 0 : threads, tol, &ph, &err);
    if (st == AFSIM_OK && output) st = afsim_lsa_phase_write(ph, &pb, &c->cfg, output, &err);
    if (st == AFSIM_OK && png) st = afsim_lsa_phase_plot(ph, &pb, png, &err);
    Py_END_ALLOW_THREADS;
    d = st == AFSIM_OK ? phase_dict(ph, &pb, output, png) : afpy_raise(&err);
  }
  if (ph) afsim_lsa_phase_free(ph);
  afpy_args_release(&keep);
  return d;
}

/* ---- analyze ---- */

/* The arrays the measures write (beside the report): by the measure's bit (0: always). */
#define AN_ARRAY(key, elem, flag, member, n) AFPY_ARRAY(key, elem, flag, afsim_analysis, member, n)
static const afpy_array analysis_arrays[] = {
    AN_ARRAY("t", AFPY_F64, 0, t, nt),
    AN_ARRAY("x", AFPY_F64, 0, x, np),
    AN_ARRAY("series_A", AFPY_F64, 0, series_A, nt),
    AN_ARRAY("series_I", AFPY_F64, 0, series_I, nt),
    AN_ARRAY("freq", AFPY_F64, AFSIM_ANALYZE_PSD, freq, nfreq),
    AN_ARRAY("psd", AFPY_F64, AFSIM_ANALYZE_PSD, psd, nfreq),
    AN_ARRAY("k", AFPY_F64, AFSIM_ANALYZE_PSD, k, nk),
    AN_ARRAY("spatial_power", AFPY_F64, AFSIM_ANALYZE_PSD, spatial_power, nk),
    AN_ARRAY("svd_raw_sigma", AFPY_F64, AFSIM_ANALYZE_SVD, svd[0].sigma, svd[0].rank),
    AN_ARRAY("svd_centered_sigma", AFPY_F64, AFSIM_ANALYZE_SVD, svd[1].sigma, svd[1].rank),
    AN_ARRAY("mu", AFPY_F64, AFSIM_ANALYZE_INCOHERENCE, mu, np),
    AN_ARRAY("coherent", AFPY_BOOL8, AFSIM_ANALYZE_INCOHERENCE, coherent, np),
    AN_ARRAY("peak_counts", AFPY_I64_LONG, AFSIM_ANALYZE_PEAKS, peak_counts, nt)};

/* The report of `afsim analyze --json` (afsim_analysis_report, then the file's resolution
 * record: afsim_resolution_report) with "arrays" between them. */
static PyObject *analysis_dict(const afsim_analysis *a, const char *path) {
  PyObject *d = PyDict_New(), *arrays = PyDict_New();
  afpy_sink s;
  afpy_sink_init(&s, d);
  afsim_analysis_report(a, &s.sink);
  int rc = s.rc;
  if (!rc) rc = AFPY_PUT_ARRAYS(arrays, a, a->measures, analysis_arrays);
  afpy_put(d, "arrays", arrays, &rc);
  if (!rc) {
    afsim_resolution_summary ri;
    afsim_resolution_read(path, &ri);
    afpy_sink_init(&s, d);
    afsim_resolution_report(&ri, &s.sink);
    rc = s.rc;
  }
  return afpy_finish(d, rc);
}

/* The command's checks of the options it takes as numbers (exception set: 0). */
static int analysis_checks(long bin, long segment, long modes, const afsim_peak_opts *p, const char *output) {
  afsim_error err;
  afsim_status st = AFSIM_OK;
  if (bin < 1 || segment < 0 || modes < 1) /* --bin, --segment, --modes */
    st = afsim_error_set(&err, AFSIM_ERR_INPUT, "bin, modes must be whole numbers >= 1 and segment >= 0");
  else if (!(p->prominence >= 0))
    st = afsim_error_set(&err, AFSIM_ERR_INPUT, "--prominence %g must be >= 0", p->prominence);
  else if (!(p->max_jump > 0))
    st = afsim_error_set(&err, AFSIM_ERR_INPUT, "--max-jump %g must be > 0", p->max_jump);
  else if (!(p->merge_radius >= 0))
    st = afsim_error_set(&err, AFSIM_ERR_INPUT, "--merge-radius %g must be >= 0", p->merge_radius);
  else if (output && !afpy_has_suffix(output, h5_suffix))
    st = afsim_error_set(&err, AFSIM_ERR_INPUT, "-o %s: the results file must end in .h5", output);
  return st == AFSIM_OK ? 1 : (afpy_raise(&err), 0);
}

PyObject *afpy_analyze(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  const char *path, *output = NULL, *prefix = NULL;
  afsim_analysis_opts o;
  afsim_analysis_defaults(&o);
  long bin = (long)o.gopal_bin, segment = 0, modes = (long)o.reconstruct_modes;
  afpy_args keep;
  const afpy_arg spec[] = {
      {"path", AFPY_ARG_PATH, &path},           {"measures", AFPY_ARG_UINT, &o.measures},
      {"tmin", AFPY_ARG_DOUBLE, &o.tmin},       {"tmax", AFPY_ARG_DOUBLE, &o.tmax},
      {"site", AFPY_ARG_DOUBLE, &o.site},       {"delta", AFPY_ARG_DOUBLE, &o.delta},
      {"bin", AFPY_ARG_LONG, &bin},             {"gopal_delta", AFPY_ARG_DOUBLE, &o.gopal_delta},
      {"segment", AFPY_ARG_LONG, &segment},     {"prominence", AFPY_ARG_DOUBLE, &o.peaks.prominence},
      {"max_jump", AFPY_ARG_DOUBLE, &o.peaks.max_jump}, {"merge_radius", AFPY_ARG_DOUBLE, &o.peaks.merge_radius},
      {"modes", AFPY_ARG_LONG, &modes},         {"lyapunov", AFPY_ARG_DOUBLE, &o.lyapunov},
      {"output", AFPY_ARG_PATH_OR_NONE, &output}, {"png_prefix", AFPY_ARG_PATH_OR_NONE, &prefix}};
  if (!AFPY_PARSE(args, kw, spec, 1, &keep)) return NULL;
  PyObject *d = NULL;
  if (analysis_checks(bin, segment, modes, &o.peaks, output)) {
    if (!o.measures) o.measures = AFSIM_ANALYZE_ALL;
    o.gopal_bin = (size_t)bin;
    o.welch.segment = (size_t)segment;
    o.reconstruct_modes = (size_t)modes;
    afsim_analysis a;
    afsim_error err;
    afsim_status st, computed;
    Py_BEGIN_ALLOW_THREADS;
    st = computed = afsim_analyze_run(path, &o, &a, &err);
    if (st == AFSIM_OK && output) st = afsim_analysis_write(&a, output, &err);
    if (st == AFSIM_OK && prefix) st = afsim_analysis_plot(&a, prefix, &err);
    Py_END_ALLOW_THREADS;
    d = st == AFSIM_OK ? analysis_dict(&a, path) : afpy_raise(&err);
    if (computed == AFSIM_OK) afsim_analysis_free(&a);
  }
  afpy_args_release(&keep);
  return d;
}

/* measures(): the table of measures (afsim/measures.h) as [(name, bit, help)], in the order
 * `afsim analyze` reports them, and the bits `afsim analyze --all` computes. */
PyObject *afpy_measures(PyObject *self, PyObject *unused) {
  (void)self;
  (void)unused;
  size_t n = afsim_measure_count();
  PyObject *list = PyList_New((Py_ssize_t)n);
  for (size_t i = 0; list && i < n; i++) {
    const afsim_measure *m = afsim_measure_at(i);
    PyObject *t = Py_BuildValue("(sIs)", m->name, m->flag, m->help);
    if (!t) Py_CLEAR(list);
    else PyList_SET_ITEM(list, (Py_ssize_t)i, t);
  }
  return list ? Py_BuildValue("(NI)", list, (unsigned)AFSIM_ANALYZE_ALL) : NULL;
}

/* write_run(path, cfg, t, A, I, attrs): an in-memory run as a run file (no checkpoint). */
PyObject *afpy_write_run(PyObject *self, PyObject *args) {
  (void)self;
  PyObject *path_b, *to, *Ao, *Io, *attrs;
  afpy_config *c;
  if (!PyArg_ParseTuple(args, "O&O!OOOO", PyUnicode_FSConverter, &path_b, &afpy_config_type, &c, &to, &Ao, &Io,
                        &attrs))
    return NULL;
  PyArrayObject *t = (PyArrayObject *)PyArray_FROMANY(to, NPY_DOUBLE, 1, 1, NPY_ARRAY_CARRAY_RO);
  PyArrayObject *A = (PyArrayObject *)PyArray_FROMANY(Ao, NPY_DOUBLE, 2, 3, NPY_ARRAY_CARRAY_RO);
  PyArrayObject *Ia = (PyArrayObject *)PyArray_FROMANY(Io, NPY_DOUBLE, 2, 3, NPY_ARRAY_CARRAY_RO);
  PyObject *ret = NULL;
  afsim_error err;
  afsim_pde *pde = NULL;
  afsim_runfile *rf = NULL;
  if (!t || !A || !Ia) goto out;
  const afsim_config *cfg = &c->cfg;
  size_t np = (size_t)afsim_config_npoints(cfg), nt = (size_t)PyArray_DIM(t, 0);
  if ((size_t)PyArray_SIZE(A) != nt * np || (size_t)PyArray_SIZE(Ia) != nt * np) {
    PyErr_SetString(PyExc_ValueError, "A and I must have one row of the configuration's grid per time");
    goto out;
  }
  afsim_status st = afsim_pde_create(&pde, cfg, &err);
  double *ycol = NULL;
  if (st == AFSIM_OK && cfg->domain.dim == 2) {
    ycol = malloc((size_t)cfg->domain.Ny * sizeof *ycol);
    if (!ycol) st = afsim_error_set(&err, AFSIM_ERR_NOMEM, "out of memory");
    else
      for (int j = 0; j < cfg->domain.Ny; j++) ycol[j] = afsim_pde_y(pde)[(size_t)j * cfg->domain.Nx];
  }
  char *ini = st == AFSIM_OK ? afsim_config_to_ini(cfg) : NULL;
  if (st == AFSIM_OK)
    st = afsim_runfile_create(&rf, PyBytes_AS_STRING(path_b), cfg, ini, afsim_pde_x(pde), ycol,
                              afsim_pde_state_len(pde), &err);
  free(ini);
  free(ycol);
  const double *tv = PyArray_DATA(t), *Av = PyArray_DATA(A), *Iv = PyArray_DATA(Ia);
  for (size_t i = 0; st == AFSIM_OK && i < nt; i++) st = afsim_runfile_append(rf, tv[i], Av + i * np, Iv + i * np, &err);
  /* the numeric statistics of the run (the configuration keys are written by create) */
  /* (the one list, afsim/run_stats.h, under the names of this run's dimension; then lyapunov) */
  int dim = cfg->domain.dim == 2 ? 2 : 1;
  for (size_t k = 0; st == AFSIM_OK && k <= afsim_run_stat_count(); k++) {
    const char *name = k < afsim_run_stat_count() ? afsim_run_stat_name(afsim_run_stat_at(k), dim) : "lyapunov";
    PyObject *v = PyDict_GetItemString(attrs, name);
    if (v && PyFloat_Check(v)) st = afsim_runfile_set_attr_double(rf, name, PyFloat_AsDouble(v), &err);
  }
  PyObject *status = PyDict_GetItemString(attrs, "status");
  const char *status_text = status && PyUnicode_Check(status) ? PyUnicode_AsUTF8(status) : "complete";
  if (st == AFSIM_OK) {
    st = afsim_runfile_close(rf, status_text ? status_text : "complete", NULL, 0, &err);
    rf = NULL;
  }
  if (st != AFSIM_OK) afpy_raise(&err);
  else ret = (Py_INCREF(Py_None), Py_None);
out:
  if (rf) afsim_runfile_discard(rf);
  if (pde) afsim_pde_free(pde);
  Py_XDECREF(t);
  Py_XDECREF(A);
  Py_XDECREF(Ia);
  Py_DECREF(path_b);
  return ret;
}

/* ---- galerkin ---- */

#define REGIME(key, kind, member) AFPY_FIELD(key, kind, afsim_regime_result, member)
static const afpy_field regime_fields[] = {
    REGIME("regime", AFPY_REGIME, regime),      REGIME("period", AFPY_DOUBLE, period),
    REGIME("period_cycles", AFPY_INT, period_peaks), REGIME("cycles", AFPY_LONG, peaks),
    REGIME("mismatch", AFPY_DOUBLE, mismatch),  REGIME("range", AFPY_DOUBLE, range)};
#define GRES(key, kind, member) AFPY_FIELD(key, kind, afsim_galerkin_run_result, member)
static const afpy_field galerkin_fields[] = {
    GRES("A_min", AFPY_DOUBLE, A_min),           GRES("A_max", AFPY_DOUBLE, A_max),
    GRES("steps", AFPY_ULONG, stats.steps),      GRES("rejected", AFPY_ULONG, stats.rejected),
    GRES("rhs_evals", AFPY_ULONG, stats.rhs_evals), GRES("h_min", AFPY_DOUBLE, stats.h_min),
    GRES("h_max", AFPY_DOUBLE, stats.h_max),     GRES("wall_s", AFPY_DOUBLE, stats.wall_s),
    GRES("samples", AFPY_LONG, samples)};
static const afpy_field galerkin_pde_fields[] = {
    GRES("max_rel_diff", AFPY_DOUBLE, pde_max_rel_diff),
    GRES("outside_fraction", AFPY_DOUBLE, pde_outside_fraction),
    GRES("sine_fraction", AFPY_DOUBLE, pde_sine_fraction), GRES("mean_shift", AFPY_DOUBLE, pde_mean_shift),
    GRES("steps", AFPY_ULONG, pde_stats.steps), GRES("wall_s", AFPY_DOUBLE, pde_stats.wall_s)};
static const afpy_field galerkin_output[] = {GRES("output", AFPY_CHARS, output)};

static PyObject *regime_dict(const afsim_regime_result *r, double transient) {
  PyObject *d = PyDict_New();
  int rc = AFPY_PUT_FIELDS(d, r, regime_fields);
  afpy_put_double(d, "transient", transient, &rc);
  return afpy_finish(d, rc);
}

/* What the command's options of a Galerkin run set, before the configuration. */
typedef struct galerkin_args {
  afsim_galerkin_run_opts o;
  const char *variant, *init, *pde_stress;
} galerkin_args;

/* The command's configuration and options (the appendix's linear stress unless model.stress
 * was given; --pde-stress implies --pde). 1, or 0 with an exception set. */
static int galerkin_setup(const afpy_config *c, galerkin_args *g, afsim_config *cfg, double *u0) {
  afsim_error err;
  afsim_status st = AFSIM_OK;
  const int M = g->o.modes;
  if (M < 1 || M > AFSIM_GALERKIN_MAX_MODES)
    st = afsim_error_set(&err, AFSIM_ERR_INPUT, "--modes %d: the number of modes must be 1..%d", M,
                         AFSIM_GALERKIN_MAX_MODES);
  else if (afsim_galerkin_variant_lookup(g->variant, &g->o.variant, &err) != AFSIM_OK)
    st = AFSIM_ERR_INPUT;
  else if (!strcmp(g->pde_stress, "linear") || !strcmp(g->pde_stress, "saturating"))
    g->o.pde_stress = g->pde_stress[0] == 'l' ? 1 : 2, g->o.compare_pde = 1;
  else if (strcmp(g->pde_stress, "model"))
    st = afsim_error_set(&err, AFSIM_ERR_INPUT, "--pde-stress '%s': must be linear or saturating", g->pde_stress);
  if (st == AFSIM_OK && g->o.mean && g->o.variant == AFSIM_GALERKIN_PAPER)
    st = afsim_error_set(&err, AFSIM_ERR_INPUT,
                         "--mean: the printed equations hold the mean fixed; use --variant projected");
  *cfg = c->base;
  int stress_key = afsim_config_find_key("model.stress", &err);
  if (st == AFSIM_OK && stress_key >= 0 && !cfg->is_set[stress_key])
    st = afsim_config_set_value(cfg, "model.stress", "linear", &err);
  if (st == AFSIM_OK) st = afsim_config_finalize(cfg, &err);
  if (st == AFSIM_OK && g->init) st = afsim_galerkin_parse_init(g->init, M, g->o.mean, u0, &err);
  g->o.u0 = g->init ? u0 : NULL;
  return st == AFSIM_OK ? 1 : (afpy_raise(&err), 0);
}

static PyObject *galerkin_dict(const afsim_config *cfg, const afsim_galerkin_run_opts *o,
                               const afsim_galerkin_run_result *res, afsim_status st, const afsim_error *err) {
  const int M = o->modes;
  double judged_from = isnan(o->transient) ? 0.5 * cfg->time.T : o->transient, k[AFSIM_GALERKIN_MAX_MODES];
  char status[AFSIM_MSG_LEN + 16] = "complete";
  if (st != AFSIM_OK) snprintf(status, sizeof status, "failed: %s", err->msg);
  PyObject *d = PyDict_New(), *fin = PyDict_New();
  int rc = 0;
  afpy_put_text(d, "status", status, &rc);
  afpy_put_long(d, "modes", M, &rc);
  afpy_put_text(d, "variant", afsim_galerkin_variant_name(o->variant), &rc);
  afpy_put(d, "mean", PyBool_FromLong(o->mean), &rc);
  afpy_put_text(d, "stress", cfg->model.stress == AFSIM_STRESS_LINEAR ? "linear" : "saturating, second order", &rc);
  for (int n = 1; n <= M; n++) k[n - 1] = 2 * M_PI * n / cfg->domain.L;
  afpy_put_doubles(d, "k", (size_t)M, k, &rc);
  npy_intp dims[2] = {2 * M, 2};
  PyObject *lin = afpy_doubles(2, dims, NULL);
  for (int q = 0; lin && q < 2 * M; q++) {
    ((double *)PyArray_DATA((PyArrayObject *)lin))[2 * q] = res->lin_re[q];
    ((double *)PyArray_DATA((PyArrayObject *)lin))[2 * q + 1] = res->lin_im[q];
  }
  afpy_put(d, "linear_eigenvalues", lin, &rc);
  afpy_put_double(fin, "t", res->t_final, &rc);
  afpy_put_doubles(fin, "a", (size_t)M, res->a, &rc);
  afpy_put_doubles(fin, "i", (size_t)M, res->i, &rc);
  afpy_put_doubles(fin, "eps", (size_t)M, res->eps, &rc);
  if (o->mean) afpy_put_double(fin, "a0", res->a0, &rc);
  afpy_put(d, "final", fin, &rc);
  afpy_put(d, "regime", regime_dict(&res->regime, judged_from), &rc);
  if (!rc) rc = AFPY_PUT_FIELDS(d, res, galerkin_fields);
  if (res->pde_done) {
    PyObject *p = PyDict_New();
    afpy_put_text(p, "status", res->pde_status, &rc);
    afpy_put_long(p, "N", cfg->domain.N, &rc);
    afpy_put_text(p, "stress", res->pde_stress_saturating ? "saturating" : "linear", &rc);
    afpy_put(p, "regime", regime_dict(&res->pde_regime, judged_from), &rc);
    if (!rc) rc = AFPY_PUT_FIELDS(p, res, galerkin_pde_fields);
    afpy_put(d, "pde", p, &rc);
  }
  if (!rc) rc = AFPY_PUT_FIELDS(d, res, galerkin_output);
  return afpy_finish(d, rc);
}

PyObject *afpy_galerkin(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  afpy_config *c;
  afpy_watch w;
  afpy_watch_init(&w, NULL);
  galerkin_args g = {.o = {.modes = 2, .transient = NAN, .stop = &w.stop}, .variant = "projected",
                     .pde_stress = "model"};
  afpy_args keep;
  const afpy_arg spec[] = {
      {"cfg", AFPY_ARG_CONFIG, &c},         {"modes", AFPY_ARG_INT, &g.o.modes},
      {"variant", AFPY_ARG_STR, &g.variant}, {"mean", AFPY_ARG_INT, &g.o.mean},
      {"init", AFPY_ARG_STR_OR_NONE, &g.init}, {"transient", AFPY_ARG_DOUBLE, &g.o.transient},
      {"compare_pde", AFPY_ARG_BOOL, &g.o.compare_pde}, {"pde_stress", AFPY_ARG_STR, &g.pde_stress},
      {"output", AFPY_ARG_PATH_OR_NONE, &g.o.output}, {"png_prefix", AFPY_ARG_PATH_OR_NONE, &g.o.png_prefix}};
  if (!AFPY_PARSE(args, kw, spec, 1, &keep)) return NULL;
  PyObject *d = NULL;
  afsim_config cfg;
  double u0[2 * AFSIM_GALERKIN_MAX_MODES + 1];
  afsim_galerkin_run_result *res = malloc(sizeof *res);
  if (!res) PyErr_NoMemory();
  else if (galerkin_setup(c, &g, &cfg, u0)) {
    afsim_error err;
    afsim_status st;
    afpy_sigint si;
    afpy_sigint_begin(&si, &w.stop);
    Py_BEGIN_ALLOW_THREADS;
    st = afsim_galerkin_simulate(&cfg, &g.o, res, &err);
    Py_END_ALLOW_THREADS;
    int interrupted = afpy_sigint_end(&si); /* Ctrl-C: KeyboardInterrupt (a file is closed as interrupted) */
    if (!interrupted && st != AFSIM_OK && st != AFSIM_ERR_RUN) afpy_raise(&err);
    else if (!interrupted) d = galerkin_dict(&cfg, &g.o, res, st, &err);
  }
  free(res);
  afpy_args_release(&keep);
  return d;
}

/* ---- sweep ---- */

static void sweep_progress(void *ctx, const afsim_sweep_progress *p) { afpy_watch_tick(ctx, (double)p->done, (double)p->total); }

#define SUM(key, kind, member) AFPY_FIELD(key, kind, afsim_sweep_summary, member)
static const afpy_field sweep_counts[] = {SUM("runs_total", AFPY_SIZE, runs_total), SUM("points", AFPY_SIZE, points)};
static const afpy_field sweep_fields[] = {
    SUM("runs_in_journal", AFPY_SIZE, runs_in_journal), SUM("runs_executed", AFPY_SIZE, runs_executed),
    SUM("runs_complete", AFPY_SIZE, runs_complete),     SUM("runs_failed", AFPY_SIZE, runs_failed),
    SUM("runs_negative_I", AFPY_SIZE, runs_negative_I), SUM("I_min", AFPY_DOUBLE, I_min),
    SUM("jobs", AFPY_INT, jobs),                        SUM("ranks", AFPY_INT, ranks),
    SUM("wall_s", AFPY_DOUBLE, wall_s)};

static PyObject *sweep_dict(const afsim_sweep_summary *sum, long seeds, const char *output) {
  PyObject *d = PyDict_New();
  int rc = 0;
  double runs = (double)sum->runs_executed;
  afpy_put_text(d, "status", "complete", &rc);
  if (!rc) rc = AFPY_PUT_FIELDS(d, sum, sweep_counts);
  afpy_put_long(d, "seeds", seeds, &rc);
  if (!rc) rc = AFPY_PUT_FIELDS(d, sum, sweep_fields);
  afpy_put_double(d, "runs_per_s", sum->wall_s > 0 ? runs / sum->wall_s : NAN, &rc);
  afpy_put_double(d, "run_wall_s_mean", sum->runs_executed ? sum->run_wall_s / runs : NAN, &rc);
  afpy_put_double(d, "run_cpu_s_mean", sum->runs_executed ? sum->run_cpu_s / runs : NAN, &rc);
  afpy_put_double(d, "run_cpu_s_total", sum->run_cpu_s, &rc);
  afpy_put_text(d, "output", sum->written ? output : NULL, &rc);
  afpy_put_text(d, "journal", sum->journal, &rc);
  afpy_put_long(d, "figures", sum->figures, &rc);
  return afpy_finish(d, rc);
}

/* The str items of a sequence (NULL-terminated; *seq holds them). NULL with an exception set. */
static const char **strings_of(PyObject *o, const char *what, PyObject **seq, size_t *n) {
  const char **v = (*seq = PySequence_Fast(o, what)) ? calloc((size_t)PySequence_Fast_GET_SIZE(*seq) + 1, sizeof *v)
                                                     : NULL;
  if (*seq && !v) return PyErr_NoMemory(), NULL;
  *n = v ? (size_t)PySequence_Fast_GET_SIZE(*seq) : 0;
  for (size_t i = 0; i < *n; i++)
    if (!(v[i] = PyUnicode_AsUTF8(PySequence_Fast_GET_ITEM(*seq, (Py_ssize_t)i)))) return free(v), NULL;
  return v;
}

PyObject *afpy_sweep(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  afpy_config *c;
  PyObject *sets_o, *vary_o, *progress = Py_None, *sets = NULL, *vary = NULL, *d = NULL;
  afpy_watch w;
  afsim_sweep_analysis_opts ao;
  afsim_sweep_analysis_defaults(&ao);
  afsim_sweep_spec spec = {.aopts = &ao};
  afsim_sweep_opts so = {.command = "afsim.sweep (Python)", .stop = &w.stop, .progress = sweep_progress, .ctx = &w};
  double transient = NAN;
  afpy_args keep;
  const afpy_arg table[] = {
      {"cfg", AFPY_ARG_CONFIG, &c},             {"sets", AFPY_ARG_OBJECT, &sets_o},
      {"vary", AFPY_ARG_OBJECT, &vary_o},       {"seeds", AFPY_ARG_LONG, &spec.seeds},
      {"analyze", AFPY_ARG_STR_OR_NONE, &spec.analyze}, {"output", AFPY_ARG_STR, &so.output},
      {"jobs", AFPY_ARG_INT, &so.jobs},         {"fresh", AFPY_ARG_BOOL, &so.fresh},
      {"csv", AFPY_ARG_STR_OR_NONE, &so.csv},   {"points_csv", AFPY_ARG_STR_OR_NONE, &so.points_csv},
      {"png_prefix", AFPY_ARG_STR_OR_NONE, &so.png_prefix}, {"keep_runs", AFPY_ARG_STR_OR_NONE, &so.keep_runs},
      {"transient", AFPY_ARG_DOUBLE, &transient}, {"progress", AFPY_ARG_OBJECT, &progress}};
  if (!AFPY_PARSE(args, kw, table, 3, &keep)) return NULL;
  const char **set_v = strings_of(sets_o, "sets: a list of 'KEY=VALUE'", &sets, &spec.nsets);
  const char **vary_v = set_v ? strings_of(vary_o, "vary: a list of axis specifications", &vary, &spec.nvary) : NULL;
  afsim_sweep_plan *plan = NULL;
  afsim_error err;
  afsim_sweep_summary sum;
  afsim_status st;
  if (!isnan(transient)) ao.transient = transient;
  spec.base = &c->base, spec.sets = set_v, spec.vary = vary_v;
  afpy_watch_init(&w, progress);
  if (!vary_v) goto out;
  if (spec.seeds < 0 || so.jobs < 0) input_error("seeds and jobs must be >= 0");
  else if (afsim_sweep_plan_create(&plan, &spec, &err) != AFSIM_OK) afpy_raise(&err);
  else {
    Py_BEGIN_ALLOW_THREADS;
    st = afsim_sweep_execute(plan, &so, &sum, &err);
    Py_END_ALLOW_THREADS;
    if (!afpy_watch_reraise(&w)) d = st == AFSIM_OK ? sweep_dict(&sum, plan->seeds, so.output) : afpy_raise(&err);
  }
out:
  afsim_sweep_plan_free(plan);
  free(set_v);
  free(vary_v);
  Py_XDECREF(sets);
  Py_XDECREF(vary);
  return d;
}
