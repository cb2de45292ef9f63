/* afsim._core: configuration handles, runs (in memory or streamed to HDF5) and run files.
 * The Python package python/afsim wraps these in the documented classes (docs/python.md). */
#define AFPY_MAIN
#include "core.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afsim/run_stats.h"
#include "afsim/figures2d.h"
#include "afsim/io.h"
#include "afsim/pde.h"
#include "afsim/run.h"

PyObject *afpy_Error, *afpy_ConfigError, *afpy_RunError, *afpy_FileError;

PyObject *afpy_raise(const afsim_error *err) {
  PyObject *type;
  switch (err->status) {
  case AFSIM_ERR_INPUT: type = afpy_ConfigError; break;
  case AFSIM_ERR_RUN: type = afpy_RunError; break;
  case AFSIM_ERR_IO: type = afpy_FileError; break;
  case AFSIM_ERR_NOMEM: type = PyExc_MemoryError; break;
  case AFSIM_INTERRUPTED: type = PyExc_KeyboardInterrupt; break;
  default: type = afpy_Error; break;
  }
  PyErr_SetString(type, err->msg[0] ? err->msg : "afsim: failed");
  return NULL;
}

int afpy_set(PyObject *d, const char *key, PyObject *v) {
  if (!v) return -1;
  int rc = PyDict_SetItemString(d, key, v);
  Py_DECREF(v);
  return rc;
}

PyObject *afpy_doubles(int rank, const npy_intp *dims, const double *v) {
  PyObject *a = PyArray_SimpleNew(rank, (npy_intp *)dims, NPY_DOUBLE);
  if (!a) return NULL;
  npy_intp n = PyArray_SIZE((PyArrayObject *)a);
  if (n > 0 && v) memcpy(PyArray_DATA((PyArrayObject *)a), v, (size_t)n * sizeof(double));
  return a;
}

/* ---- watching long calls ---- */

void afpy_watch_init(afpy_watch *w, PyObject *progress) {
  memset(w, 0, sizeof *w);
  w->progress = progress && progress != Py_None ? progress : NULL;
}

void afpy_watch_tick(afpy_watch *w, double a, double b) {
  PyGILState_STATE g = PyGILState_Ensure();
  if (!w->exc_type) {
    int failed = 0;
    if (w->progress) {
      PyObject *r = PyObject_CallFunction(w->progress, "dd", a, b);
      if (r) Py_DECREF(r);
      else failed = 1;
    }
    if (!failed && PyErr_CheckSignals() < 0) failed = 1; /* Ctrl-C: KeyboardInterrupt */
    if (failed) {
      PyErr_Fetch(&w->exc_type, &w->exc_value, &w->exc_tb);
      w->stop = 1;
    }
  }
  PyGILState_Release(g);
}

int afpy_watch_reraise(afpy_watch *w) {
  if (!w->exc_type) return 0;
  PyErr_Restore(w->exc_type, w->exc_value, w->exc_tb);
  w->exc_type = w->exc_value = w->exc_tb = NULL;
  return 1;
}

static volatile sig_atomic_t *sigint_stop;
static volatile sig_atomic_t sigint_seen;

static void on_sigint(int sig) {
  (void)sig;
  sigint_seen = 1;
  if (sigint_stop) *sigint_stop = 1;
}

static int in_main_thread(void) {
  PyObject *threading = PyImport_ImportModule("threading");
  PyObject *main = threading ? PyObject_CallMethod(threading, "main_thread", NULL) : NULL;
  PyObject *ident = main ? PyObject_GetAttrString(main, "ident") : NULL;
  int yes = ident && PyLong_AsUnsignedLong(ident) == PyThread_get_thread_ident();
  Py_XDECREF(ident);
  Py_XDECREF(main);
  Py_XDECREF(threading);
  PyErr_Clear();
  return yes;
}

void afpy_sigint_begin(afpy_sigint *s, volatile sig_atomic_t *stop) {
  s->installed = 0;
  if (!in_main_thread()) return;
  sigint_seen = 0;
  sigint_stop = stop;
  s->previous = PyOS_setsig(SIGINT, on_sigint);
  s->installed = 1;
}

int afpy_sigint_end(afpy_sigint *s) {
  if (!s->installed) return 0;
  PyOS_setsig(SIGINT, s->previous);
  sigint_stop = NULL;
  s->installed = 0;
  if (!sigint_seen) return 0;
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  return 1;
}

/* ---- configuration ---- */

PyObject *afpy_key_value(const afsim_config *cfg, int i) {
  const afsim_key_info *k = afsim_config_key(i);
  char text[AFSIM_PATH_LEN + 64];
  switch (k->type) {
  case AFSIM_KEY_DOUBLE: return PyFloat_FromDouble(afsim_config_value_double(cfg, i));
  case AFSIM_KEY_INT:
  case AFSIM_KEY_LONG: return PyLong_FromLongLong((long long)afsim_config_value_double(cfg, i));
  default:
    afsim_config_value_text(cfg, i, text, sizeof text);
    return PyUnicode_FromString(text);
  }
}

PyObject *afpy_config_dict(const afsim_config *cfg) {
  PyObject *d = PyDict_New();
  if (!d) return NULL;
  for (int i = 0; i < afsim_config_key_count(); i++) {
    const afsim_key_info *k = afsim_config_key(i);
    char name[96];
    snprintf(name, sizeof name, "%s.%s", k->section, k->name);
    if (afpy_set(d, name, afpy_key_value(cfg, i)) < 0) {
      Py_DECREF(d);
      return NULL;
    }
  }
  return d;
}

/* Config(ini=None, text=None, sets=()): defaults, the INI text, the INI file (path), then
 * each (key, value text) of sets in order, then finalize: what the CLI does with
 * CONFIG.ini and --set. */
static int config_init(afpy_config *self, PyObject *args, PyObject *kw) {
  static char *names[] = {"ini", "text", "sets", NULL};
  PyObject *ini = Py_None, *text = Py_None, *sets = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "|OOO", names, &ini, &text, &sets)) return -1;
  afsim_error err;
  afsim_config_defaults(&self->base);
  if (text != Py_None) { /* first: a resumed run's stored configuration, then the file on top */
    const char *t = PyUnicode_AsUTF8(text);
    if (!t) return -1;
    if (afsim_config_load_string(&self->base, t, &err) != AFSIM_OK) return afpy_raise(&err), -1;
  }
  if (ini != Py_None) {
    PyObject *path = NULL;
    if (!PyUnicode_FSConverter(ini, &path)) return -1;
    afsim_status st = afsim_config_load_file(&self->base, PyBytes_AS_STRING(path), &err);
    Py_DECREF(path);
    if (st != AFSIM_OK) return afpy_raise(&err), -1;
  }
  if (sets) {
    PyObject *seq = PySequence_Fast(sets, "sets must be a sequence of (key, value) pairs");
    if (!seq) return -1;
    for (Py_ssize_t i = 0; i < PySequence_Fast_GET_SIZE(seq); i++) {
      const char *key, *value;
      if (!PyArg_ParseTuple(PySequence_Fast_GET_ITEM(seq, i), "ss", &key, &value)) {
        Py_DECREF(seq);
        return -1;
      }
      if (afsim_config_set_value(&self->base, key, value, &err) != AFSIM_OK) {
        Py_DECREF(seq);
        return afpy_raise(&err), -1;
      }
    }
    Py_DECREF(seq);
  }
  self->cfg = self->base;
  if (afsim_config_finalize(&self->cfg, &err) != AFSIM_OK) return afpy_raise(&err), -1;
  return 0;
}

/* The index of the key arg names (SECTION.KEY or a unique bare KEY), or -1 with KeyError set. */
static int key_index(PyObject *arg) {
  const char *key = PyUnicode_AsUTF8(arg);
  if (!key) return -1;
  afsim_error err;
  int i = afsim_config_find_key(key, &err);
  if (i < 0) PyErr_SetString(PyExc_KeyError, err.msg);
  return i;
}

static PyObject *config_get(afpy_config *self, PyObject *arg) {
  int i = key_index(arg);
  return i < 0 ? NULL : afpy_key_value(&self->cfg, i);
}

static PyObject *config_dict(afpy_config *self, PyObject *unused) {
  (void)unused;
  return afpy_config_dict(&self->cfg);
}

static PyObject *config_to_ini(afpy_config *self, PyObject *unused) {
  (void)unused;
  char *ini = afsim_config_to_ini(&self->cfg);
  if (!ini) return PyErr_NoMemory();
  PyObject *s = PyUnicode_FromString(ini);
  free(ini);
  return s;
}

static PyObject *config_is_set(afpy_config *self, PyObject *arg) {
  int i = key_index(arg);
  return i < 0 ? NULL : PyBool_FromLong(self->cfg.is_set[i]);
}

static PyMethodDef config_methods[] = {
    {"get", (PyCFunction)config_get, METH_O, "get(key): the value of SECTION.KEY or a unique bare KEY"},
    {"dict", (PyCFunction)config_dict, METH_NOARGS, "dict(): {SECTION.KEY: value} of every key"},
    {"to_ini", (PyCFunction)config_to_ini, METH_NOARGS, "to_ini(): the resolved configuration as INI text"},
    {"is_set", (PyCFunction)config_is_set, METH_O, "is_set(key): the key was given (file or override)"},
    {NULL, NULL, 0, NULL}};

PyTypeObject afpy_config_type = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "afsim._core.Config",
    .tp_basicsize = sizeof(afpy_config),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "A finalized afsim configuration (use afsim.Config).",
    .tp_methods = config_methods,
    .tp_init = (initproc)config_init,
    .tp_new = PyType_GenericNew,
};

static PyObject *key_table(PyObject *self, PyObject *unused) {
  (void)self;
  (void)unused;
  int n = afsim_config_key_count();
  PyObject *list = PyList_New(n);
  if (!list) return NULL;
  static const char *types[] = {"float", "int", "int", "str", "str", "str"};
  for (int i = 0; i < n; i++) {
    const afsim_key_info *k = afsim_config_key(i);
    PyObject *t = Py_BuildValue("(sssss)", k->section, k->name, types[k->type], k->default_text, k->help);
    if (!t) {
      Py_DECREF(list);
      return NULL;
    }
    PyList_SET_ITEM(list, i, t);
  }
  return list;
}

/* ---- reading run files ---- */

/* A new float64 array of the given shape stored as d[key]; returns it borrowed (NULL on failure). */
static PyArrayObject *new_array(PyObject *d, const char *key, int rank, const npy_intp *dims) {
  PyObject *a = PyArray_SimpleNew(rank, (npy_intp *)dims, NPY_DOUBLE);
  if (afpy_set(d, key, a) < 0) return NULL;
  return (PyArrayObject *)a;
}

/* The run file at path as {t, x, y, A, I, attrs, path} (no y in 1D). */
static PyObject *read_run(const char *path) {
  afsim_runreader *r;
  afsim_error err;
  afsim_status st;
  Py_BEGIN_ALLOW_THREADS;
  st = afsim_runreader_open(&r, path, &err);
  Py_END_ALLOW_THREADS;
  if (st != AFSIM_OK) return afpy_raise(&err);
  int nx, ny, dim = afsim_runreader_dim(r);
  afsim_runreader_shape(r, &nx, &ny);
  long nt = afsim_runreader_nt(r);
  npy_intp dt[1] = {nt}, dx[1] = {nx}, dy[1] = {ny}, df[3] = {nt, dim == 2 ? ny : nx, nx};
  PyObject *d = PyDict_New();
  PyArrayObject *t = NULL, *x = NULL, *y = NULL, *A = NULL, *Ia = NULL;
  if (d && (t = new_array(d, "t", 1, dt)) && (x = new_array(d, "x", 1, dx)) &&
      (dim != 2 || (y = new_array(d, "y", 1, dy))) && (A = new_array(d, "A", dim == 2 ? 3 : 2, df)) &&
      (Ia = new_array(d, "I", dim == 2 ? 3 : 2, df))) {
    Py_BEGIN_ALLOW_THREADS;
    st = afsim_runreader_times(r, PyArray_DATA(t), &err);
    if (st == AFSIM_OK) st = afsim_runreader_grid(r, PyArray_DATA(x), y ? PyArray_DATA(y) : NULL, &err);
    if (st == AFSIM_OK && nt > 0) st = afsim_runreader_fields(r, "A", 0, nt, PyArray_DATA(A), &err);
    if (st == AFSIM_OK && nt > 0) st = afsim_runreader_fields(r, "I", 0, nt, PyArray_DATA(Ia), &err);
    Py_END_ALLOW_THREADS;
    afsim_runreader_close(r);
    if (st != AFSIM_OK) afpy_raise(&err);
    else if (afpy_set(d, "attrs", afpy_h5_attrs(path)) == 0 &&
             afpy_set(d, "path", PyUnicode_DecodeFSDefault(path)) == 0)
      return d;
  } else {
    afsim_runreader_close(r);
  }
  Py_XDECREF(d);
  return NULL;
}

/* fn(the run file arg names): its path, or PATH.part where the path does not exist and that
 * does (a run being written, or left by a killed one). */
static PyObject *on_run_file(PyObject *arg, PyObject *(*fn)(const char *path)) {
  PyObject *bytes = NULL;
  if (!PyUnicode_FSConverter(arg, &bytes)) return NULL;
  const char *path = PyBytes_AS_STRING(bytes);
  char part[AFSIM_PATH_LEN + 8];
  if (access(path, F_OK) != 0 && snprintf(part, sizeof part, "%s.part", path) < (int)sizeof part &&
      access(part, F_OK) == 0)
    path = part;
  PyObject *v = fn(path);
  Py_DECREF(bytes);
  return v;
}

/* open(path): a run file (on_run_file). */
static PyObject *open_run(PyObject *self, PyObject *arg) {
  (void)self;
  return on_run_file(arg, read_run);
}

/* ---- runs ---- */

typedef struct sample_buffer {
  size_t np, n, cap;
  double *t, *A, *Iv;
} sample_buffer;

static afsim_status keep_sample(void *ctx, double t, const double *A, const double *Iv, size_t np,
                                afsim_error *err) {
  sample_buffer *b = ctx;
  if (b->n == b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 64;
    double *nt = realloc(b->t, cap * sizeof(double));
    if (nt) b->t = nt;
    double *nA = nt ? realloc(b->A, cap * np * sizeof(double)) : NULL;
    if (nA) b->A = nA;
    double *nI = nA ? realloc(b->Iv, cap * np * sizeof(double)) : NULL;
    if (nI) b->Iv = nI;
    if (!nI) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory for %zu samples of %zu points", cap, np);
    b->cap = cap;
  }
  b->np = np;
  b->t[b->n] = t;
  memcpy(b->A + b->n * np, A, np * sizeof(double));
  memcpy(b->Iv + b->n * np, Iv, np * sizeof(double));
  b->n++;
  return AFSIM_OK;
}

static void run_progress(void *ctx, double t, double T, const afsim_stats *st) {
  (void)st;
  afpy_watch_tick(ctx, t, T);
}

/* The attributes a run file of this run would carry (an in-memory run). */
static PyObject *memory_attrs(const afsim_config *cfg, const afsim_run_result *res, int lyapunov) {
  PyObject *d = afpy_config_dict(cfg);
  if (!d) return NULL;
  char *ini = afsim_config_to_ini(cfg);
  if (!ini) {
    Py_DECREF(d);
    return PyErr_NoMemory();
  }
  int rc = afpy_set(d, "afsim_version", PyUnicode_FromString(afsim_version()));
  if (!rc) rc = afpy_set(d, "config", PyUnicode_FromString(ini));
  free(ini);
  if (!rc) rc = afpy_set(d, "status", PyUnicode_FromString(res->status));
  /* the one list of run statistics (afsim/run_stats.h), as a run file has them */
  int dim = cfg->domain.dim == 2 ? 2 : 1;
  for (size_t i = 0; i < afsim_run_stat_count() && !rc; i++) {
    const afsim_run_stat *st = afsim_run_stat_at(i);
    if (afsim_run_stat_applies(st, res, dim))
      rc = afpy_set(d, afsim_run_stat_name(st, dim), PyFloat_FromDouble(st->get(res)));
  }
  if (!rc && lyapunov) rc = afpy_set(d, "lyapunov", PyFloat_FromDouble(res->lyapunov));
  if (rc) {
    Py_DECREF(d);
    return NULL;
  }
  return d;
}

/* The grid of cfg (x, and y in 2D) as the solver has it. */
static int memory_grid(const afsim_config *cfg, PyObject *d) {
  afsim_pde *pde;
  afsim_error err;
  if (afsim_pde_create(&pde, cfg, &err) != AFSIM_OK) return afpy_raise(&err), -1;
  const double *x = afsim_pde_x(pde), *y = afsim_pde_y(pde);
  int two = cfg->domain.dim == 2, nx = two ? cfg->domain.Nx : cfg->domain.N, ny = two ? cfg->domain.Ny : 1;
  npy_intp dx[1] = {nx}, dy[1] = {ny};
  int rc = afpy_set(d, "x", afpy_doubles(1, dx, x));
  if (!rc && two) {
    PyObject *ya = afpy_doubles(1, dy, NULL);
    if (ya)
      for (int j = 0; j < ny; j++) ((double *)PyArray_DATA((PyArrayObject *)ya))[j] = y[(size_t)j * nx];
    rc = afpy_set(d, "y", ya);
  }
  afsim_pde_free(pde);
  return rc;
}

static PyObject *memory_run(const afsim_config *cfg, const sample_buffer *b, const afsim_run_result *res,
                            int lyapunov) {
  PyObject *d = PyDict_New();
  if (!d) return NULL;
  int two = cfg->domain.dim == 2;
  npy_intp dt[1] = {(npy_intp)b->n};
  npy_intp df[3] = {(npy_intp)b->n, two ? cfg->domain.Ny : cfg->domain.N, cfg->domain.Nx};
  int rc = afpy_set(d, "t", afpy_doubles(1, dt, b->t));
  if (!rc) rc = memory_grid(cfg, d);
  if (!rc) rc = afpy_set(d, "A", afpy_doubles(two ? 3 : 2, df, b->A));
  if (!rc) rc = afpy_set(d, "I", afpy_doubles(two ? 3 : 2, df, b->Iv));
  if (!rc) rc = afpy_set(d, "attrs", memory_attrs(cfg, res, lyapunov));
  if (!rc) rc = PyDict_SetItemString(d, "path", Py_None);
  if (rc) {
    Py_DECREF(d);
    return NULL;
  }
  return d;
}

/* The command's checks of a run's figure and output before it starts: 1, or 0 with an
 * exception set. */
static int run_checks(const afsim_config *cfg, const char *out, const char *png) {
  afsim_error err;
  afsim_status st = AFSIM_OK;
  if (png[0] && !out) st = afsim_error_set(&err, AFSIM_ERR_INPUT, "png %s: a figure needs an output file", png);
  else if (png[0] && !afpy_has_suffix(png, afpy_figure_suffixes))
    st = afsim_error_set(&err, AFSIM_ERR_INPUT, "--png %s: the figure must end in .png, .svg or .pdf", png);
  if (st == AFSIM_OK && out) st = afsim_figures2d_check(cfg, &err);
  return st == AFSIM_OK ? 1 : (afpy_raise(&err), 0);
}

/* What run returns for afsim_simulate's status st: the run (its file read back, or the samples
 * kept in memory) with "stats"; RunError with .partial = the samples before a blow-up. */
static PyObject *run_result(const afsim_config *cfg, afsim_status st, const afsim_error *err, afpy_watch *w,
                            const sample_buffer *buf, const afsim_run_result *res, int lyapunov, int to_file) {
  if (st == AFSIM_INTERRUPTED) return afpy_watch_reraise(w) ? NULL : afpy_raise(err);
  if (afpy_watch_reraise(w)) return NULL; /* a progress function that raised after the run's last step */
  if (st != AFSIM_OK && st != AFSIM_ERR_RUN) return afpy_raise(err);
  PyObject *result = to_file ? read_run(res->output) : memory_run(cfg, buf, res, lyapunov);
  if (result && st == AFSIM_ERR_RUN) {
    PyObject *exc = PyObject_CallFunction(afpy_RunError, "s", err->msg);
    if (exc) {
      PyObject_SetAttrString(exc, "partial", result);
      PyErr_SetObject(afpy_RunError, exc);
      Py_DECREF(exc);
    }
    Py_CLEAR(result);
  } else if (result) {
    PyObject *r = PyDict_New();
    int rc = 0;
    afpy_put_long(r, "samples", res->samples, &rc);
    afpy_put_double(r, "h_min", res->stats.h_min, &rc);
    afpy_put_double(r, "h_max", res->stats.h_max, &rc);
    afpy_put(result, "stats", r, &rc);
    if (rc) Py_CLEAR(result);
  }
  return result;
}

/* run(cfg, output=None, progress=None, lyapunov=False, png=None, lyapunov_transient=0,
 * resume=None) -> dict (see read_run). A blow-up raises RunError with .partial = the samples
 * before it. */
static PyObject *run(PyObject *self, PyObject *args, PyObject *kw) {
  (void)self;
  afpy_config *c;
  const char *out = NULL, *png = NULL, *resume = NULL;
  PyObject *progress = Py_None, *result = NULL;
  int lyapunov = 0;
  double transient = 0;
  afpy_args keep;
  const afpy_arg spec[] = {{"cfg", AFPY_ARG_CONFIG, &c},
                           {"output", AFPY_ARG_PATH_OR_NONE, &out},
                           {"progress", AFPY_ARG_OBJECT, &progress},
                           {"lyapunov", AFPY_ARG_BOOL, &lyapunov},
                           {"png", AFPY_ARG_PATH_OR_NONE, &png},
                           {"lyapunov_transient", AFPY_ARG_DOUBLE, &transient},
                           {"resume", AFPY_ARG_PATH_OR_NONE, &resume}};
  if (!AFPY_PARSE(args, kw, spec, 1, &keep)) return NULL;
  const afsim_config *cfg = &c->cfg;
  if (resume) out = resume; /* a resumed run appends to its file */
  if (!png) png = out ? cfg->output.png : ""; /* the configuration's output.png, as the command without --png */
  if (progress != Py_None && !PyCallable_Check(progress))
    PyErr_SetString(PyExc_TypeError, "progress must be callable as progress(t, T)");
  else if (run_checks(cfg, out, png)) {
    afpy_watch w;
    afpy_watch_init(&w, progress);
    sample_buffer buf = {0};
    afsim_run_opts opts = {.output = out, .no_file = out == NULL, .resume = resume, .png = png, .stop = &w.stop,
                           .lyapunov = lyapunov, .lyapunov_transient = transient,
                           .on_sample = out ? NULL : keep_sample, .sample_ctx = &buf,
                           .progress = run_progress, .ctx = &w};
    afsim_run_result res;
    afsim_error err;
    afsim_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = afsim_simulate(cfg, &opts, &res, &err);
    if (st == AFSIM_OK && res.output[0]) st = afsim_figures2d_write(res.output, cfg, png, &err);
    Py_END_ALLOW_THREADS;
    result = run_result(cfg, st, &err, &w, &buf, &res, lyapunov, out != NULL);
    free(buf.t);
    free(buf.A);
    free(buf.Iv);
  }
  afpy_args_release(&keep);
  return result;
}

/* stored_config(path): the resolved INI text stored in a run file (PATH or PATH.part). */
static PyObject *stored_ini(const char *path) {
  afsim_runreader *r;
  afsim_error err;
  if (afsim_runreader_open(&r, path, &err) != AFSIM_OK) return afpy_raise(&err);
  char *ini = afsim_config_to_ini(afsim_runreader_config(r));
  afsim_runreader_close(r);
  PyObject *text = ini ? PyUnicode_FromString(ini) : PyErr_NoMemory();
  free(ini);
  return text;
}
static PyObject *stored_config(PyObject *self, PyObject *arg) {
  (void)self;
  return on_run_file(arg, stored_ini);
}

static PyObject *version(PyObject *self, PyObject *unused) {
  (void)self;
  (void)unused;
  return PyUnicode_FromString(afsim_version());
}

static PyMethodDef module_methods[] = {
    {"run", (PyCFunction)(void (*)(void))run, METH_VARARGS | METH_KEYWORDS, "run(cfg, output, progress, lyapunov, png)"},
    {"open", open_run, METH_O, "open(path): a run file as a dict"},
    {"h5read", afpy_h5_read, METH_VARARGS, "h5read(path): (attrs, datasets, dataset attributes) of any HDF5 file"},
    {"stored_config", stored_config, METH_O, "stored_config(path): the INI text stored in a run file"},
    {"write_run", afpy_write_run, METH_VARARGS, "write_run(path, cfg, t, A, I, attrs)"},
    {"key_table", key_table, METH_NOARGS, "key_table(): [(section, key, type, default, help)]"},
    {"version", version, METH_NOARGS, "version(): the library version"},
    {"measures", afpy_measures, METH_NOARGS, "measures(): ([(name, bit, help)] of the measure table, --all's bits)"},
    {"lsa", (PyCFunction)(void (*)(void))afpy_lsa, METH_VARARGS | METH_KEYWORDS, "lsa(cfg, ...)"},
    {"boundary", (PyCFunction)(void (*)(void))afpy_boundary, METH_VARARGS | METH_KEYWORDS, "boundary(cfg, ...)"},
    {"phase", (PyCFunction)(void (*)(void))afpy_phase, METH_VARARGS | METH_KEYWORDS, "phase(cfg, ...)"},
    {"analyze", (PyCFunction)(void (*)(void))afpy_analyze, METH_VARARGS | METH_KEYWORDS, "analyze(path, ...)"},
    {"galerkin", (PyCFunction)(void (*)(void))afpy_galerkin, METH_VARARGS | METH_KEYWORDS, "galerkin(cfg, ...)"},
    {"sweep", (PyCFunction)(void (*)(void))afpy_sweep, METH_VARARGS | METH_KEYWORDS, "sweep(cfg, ...)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "afsim._core",
                                    "The C extension of the afsim package (use the package afsim).", -1,
                                    module_methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__core(void) {
  import_array();
  PyObject *m = PyModule_Create(&module);
  if (!m) return NULL;
  if (PyType_Ready(&afpy_config_type) < 0) return NULL;
  Py_INCREF(&afpy_config_type);
  PyModule_AddObject(m, "Config", (PyObject *)&afpy_config_type);
  afpy_Error = PyErr_NewExceptionWithDoc("afsim.Error", "Any failure reported by the afsim library.", NULL, NULL);
  PyObject *bases = PyTuple_Pack(2, afpy_Error, PyExc_ValueError);
  afpy_ConfigError = PyErr_NewExceptionWithDoc(
      "afsim.ConfigError", "Bad input: a key, value, option or input file (the CLI's exit code 2).", bases, NULL);
  Py_XDECREF(bases);
  afpy_RunError = PyErr_NewExceptionWithDoc(
      "afsim.RunError",
      "The computation failed (e.g. blow-up; the CLI's exit code 1). .run holds the samples before it.", afpy_Error,
      NULL);
  bases = PyTuple_Pack(2, afpy_Error, PyExc_OSError);
  afpy_FileError = PyErr_NewExceptionWithDoc("afsim.FileError", "A file could not be written or read.", bases, NULL);
  Py_XDECREF(bases);
  if (!afpy_Error || !afpy_ConfigError || !afpy_RunError || !afpy_FileError) return NULL;
  Py_INCREF(afpy_Error);
  PyModule_AddObject(m, "Error", afpy_Error);
  Py_INCREF(afpy_ConfigError);
  PyModule_AddObject(m, "ConfigError", afpy_ConfigError);
  Py_INCREF(afpy_RunError);
  PyModule_AddObject(m, "RunError", afpy_RunError);
  Py_INCREF(afpy_FileError);
  PyModule_AddObject(m, "FileError", afpy_FileError);
  return m;
}
