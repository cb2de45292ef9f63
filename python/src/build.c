/* afsim._core: the two table-driven pieces every module function uses. Keyword parsing from a
 * table {keyword, type, destination}; result dicts from the library's reports (a report sink
 * that builds dicts: afsim/measures.h) or, for results the library has no report of, from
 * tables of a struct's fields and arrays (key, kind, offset). */
#include <string.h>

#include "core.h"

#include "afsim/galerkin.h"
#include "afsim/lsa.h"

/* ---- keyword parsing ---- */

#define MAX_ARGS 20

static int convert_arg(PyObject *o, const afpy_arg *a, afpy_args *keep) {
  long v;
  switch (a->type) {
  case AFPY_ARG_CONFIG:
    if (!PyObject_TypeCheck(o, &afpy_config_type))
      return PyErr_Format(PyExc_TypeError, "%s must be afsim._core.Config, not %.50s", a->name,
                          Py_TYPE(o)->tp_name),
             -1;
    *(afpy_config **)a->dst = (afpy_config *)o;
    return 0;
  case AFPY_ARG_STR_OR_NONE:
    if (o == Py_None) return *(const char **)a->dst = NULL, 0;
    /* fall through */
  case AFPY_ARG_STR: {
    Py_ssize_t n;
    if (!PyUnicode_Check(o))
      return PyErr_Format(PyExc_TypeError, "%s must be str, not %.50s", a->name, Py_TYPE(o)->tp_name), -1;
    const char *s = PyUnicode_AsUTF8AndSize(o, &n);
    if (!s) return -1;
    if ((size_t)n != strlen(s)) return PyErr_Format(PyExc_ValueError, "%s: embedded null character", a->name), -1;
    *(const char **)a->dst = s;
    return 0;
  }
  case AFPY_ARG_PATH_OR_NONE:
    if (o == Py_None) return *(const char **)a->dst = NULL, 0;
    /* fall through */
  case AFPY_ARG_PATH: {
    PyObject *b = NULL;
    if (keep->n == AFPY_KEEP_MAX) return PyErr_SetString(PyExc_SystemError, "too many paths"), -1;
    if (!PyUnicode_FSConverter(o, &b)) return -1;
    keep->obj[keep->n++] = b;
    *(const char **)a->dst = PyBytes_AS_STRING(b);
    return 0;
  }
  case AFPY_ARG_INT:
  case AFPY_ARG_LONG:
    if ((v = PyLong_AsLong(o)) == -1 && PyErr_Occurred()) return -1;
    if (a->type == AFPY_ARG_LONG) return *(long *)a->dst = v, 0;
    if (v < -2147483647L - 1 || v > 2147483647L)
      return PyErr_Format(PyExc_OverflowError, "%s: out of range of int", a->name), -1;
    return *(int *)a->dst = (int)v, 0;
  case AFPY_ARG_UINT: {
    unsigned long u = PyLong_AsUnsignedLongMask(o);
    if (u == (unsigned long)-1 && PyErr_Occurred()) return -1;
    return *(unsigned *)a->dst = (unsigned)u, 0;
  }
  case AFPY_ARG_DOUBLE: {
    double d = PyFloat_AsDouble(o);
    if (d == -1.0 && PyErr_Occurred()) return -1;
    return *(double *)a->dst = d, 0;
  }
  case AFPY_ARG_BOOL: {
    int t = PyObject_IsTrue(o);
    if (t < 0) return -1;
    return *(int *)a->dst = t, 0;
  }
  case AFPY_ARG_OBJECT: return *(PyObject **)a->dst = o, 0;
  }
  return PyErr_SetString(PyExc_SystemError, "unknown argument type"), -1;
}

int afpy_parse(PyObject *args, PyObject *kw, const afpy_arg *table, size_t n, size_t required, afpy_args *keep) {
  char fmt[MAX_ARGS + 2], *f = fmt;
  char *names[MAX_ARGS + 1];
  PyObject *o[MAX_ARGS] = {NULL};
  keep->n = 0;
  if (n > MAX_ARGS) return PyErr_SetString(PyExc_SystemError, "too many arguments in a table"), 0;
  for (size_t i = 0; i < n; i++) {
    if (i == required) *f++ = '|';
    *f++ = 'O';
    names[i] = (char *)table[i].name;
  }
  *f = '\0';
  names[n] = NULL;
  /* every entry as an object (Python's own messages for missing, repeated or unknown
   * keywords), then each converted by its type; the slots past n are not looked at */
  if (!PyArg_ParseTupleAndKeywords(args, kw, fmt, names, &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &o[6], &o[7],
                                   &o[8], &o[9], &o[10], &o[11], &o[12], &o[13], &o[14], &o[15], &o[16], &o[17],
                                   &o[18], &o[19]))
    return 0;
  for (size_t i = 0; i < n; i++)
    if (o[i] && convert_arg(o[i], &table[i], keep) != 0) {
      afpy_args_release(keep);
      return 0;
    }
  return 1;
}

void afpy_args_release(afpy_args *keep) {
  for (int i = 0; i < keep->n; i++) Py_DECREF(keep->obj[i]);
  keep->n = 0;
}

int afpy_has_suffix(const char *path, const char *const *suffixes) {
  const char *dot = strrchr(path, '.');
  for (; dot && *suffixes; suffixes++)
    if (!strcmp(dot, *suffixes)) return 1;
  return 0;
}
const char *const afpy_figure_suffixes[] = {".png", ".svg", ".pdf", NULL};

/* ---- dicts ---- */

void afpy_put(PyObject *d, const char *key, PyObject *v, int *rc) {
  if (*rc || !d) {
    Py_XDECREF(v);
    if (!d) *rc = -1;
    return;
  }
  *rc = afpy_set(d, key, v);
}

void afpy_put_double(PyObject *d, const char *key, double v, int *rc) { afpy_put(d, key, PyFloat_FromDouble(v), rc); }
void afpy_put_long(PyObject *d, const char *key, long long v, int *rc) { afpy_put(d, key, PyLong_FromLongLong(v), rc); }
void afpy_put_text(PyObject *d, const char *key, const char *v, int *rc) {
  afpy_put(d, key, v ? PyUnicode_FromString(v) : Py_NewRef(Py_None), rc);
}
void afpy_put_doubles(PyObject *d, const char *key, size_t n, const double *v, int *rc) {
  npy_intp dims[1] = {(npy_intp)n};
  afpy_put(d, key, afpy_doubles(1, dims, v), rc);
}

PyObject *afpy_finish(PyObject *d, int rc) {
  if (rc) {
    Py_XDECREF(d);
    return NULL;
  }
  return d;
}

/* The report sink: begin opens a dict inside the one opened last. */
static afpy_sink *sink_of(void *ctx) { return ctx; }
static PyObject *top(afpy_sink *s) { return s->stack[s->depth - 1]; }
static void sink_begin(void *ctx, const char *key) {
  afpy_sink *s = sink_of(ctx);
  PyObject *d = s->rc || s->depth >= AFPY_SINK_DEPTH ? NULL : PyDict_New();
  if (!d) {
    s->rc = -1;
    return;
  }
  if (PyDict_SetItemString(top(s), key, d) != 0) s->rc = -1;
  else s->stack[s->depth++] = d; /* borrowed: its parent holds it */
  Py_DECREF(d);
}
static void sink_end(void *ctx) {
  afpy_sink *s = sink_of(ctx);
  if (!s->rc && s->depth > 1) s->depth--;
}
static void sink_number(void *ctx, const char *key, double v) { afpy_put_double(top(ctx), key, v, &sink_of(ctx)->rc); }
static void sink_integer(void *ctx, const char *key, long long v) {
  afpy_put_long(top(ctx), key, v, &sink_of(ctx)->rc);
}
static void sink_text(void *ctx, const char *key, const char *v) { afpy_put_text(top(ctx), key, v, &sink_of(ctx)->rc); }
static void sink_numbers(void *ctx, const char *key, size_t n, const double *v) {
  afpy_put_doubles(top(ctx), key, n, v, &sink_of(ctx)->rc);
}

void afpy_sink_init(afpy_sink *s, PyObject *d) {
  memset(s, 0, sizeof *s);
  s->sink = (afsim_report_sink){s, sink_begin, sink_end, sink_number, sink_integer, sink_text, sink_numbers};
  s->stack[0] = d;
  s->depth = 1;
  s->rc = d ? 0 : -1;
}

/* ---- tables of fields and arrays ---- */

static PyObject *field_value(const char *p, afpy_kind kind) {
  switch (kind) {
  case AFPY_DOUBLE: return PyFloat_FromDouble(*(const double *)p);
  case AFPY_INT: return PyLong_FromLong(*(const int *)p);
  case AFPY_LONG: return PyLong_FromLong(*(const long *)p);
  case AFPY_ULONG: return PyLong_FromUnsignedLong(*(const unsigned long *)p);
  case AFPY_SIZE: return PyLong_FromSize_t(*(const size_t *)p);
  case AFPY_BOOL: return PyBool_FromLong(*(const int *)p);
  case AFPY_TEXT: return *(const char *const *)p ? PyUnicode_FromString(*(const char *const *)p) : Py_NewRef(Py_None);
  case AFPY_CHARS: return p[0] ? PyUnicode_FromString(p) : Py_NewRef(Py_None);
  case AFPY_LSA_CLASS: return PyUnicode_FromString(afsim_lsa_class_name(*(const afsim_lsa_class *)p));
  case AFPY_REGIME: return PyUnicode_FromString(afsim_regime_name(*(const afsim_regime *)p));
  }
  return PyErr_Format(PyExc_SystemError, "unknown field kind %d", (int)kind);
}

int afpy_put_fields(PyObject *d, const void *base, const afpy_field *f, size_t n) {
  const char *b = base;
  int rc = d ? 0 : -1;
  for (size_t i = 0; i < n && !rc; i++) {
    int none = f[i].finite_at >= 0 && !isfinite(*(const double *)(b + f[i].finite_at));
    afpy_put(d, f[i].key, none ? Py_NewRef(Py_None) : field_value(b + f[i].offset, f[i].kind), &rc);
  }
  return rc;
}

static const int elem_type[] = {[AFPY_F64] = NPY_DOUBLE, [AFPY_I8] = NPY_INT8, [AFPY_BOOL8] = NPY_BOOL,
                                [AFPY_I64_LONG] = NPY_INT64, [AFPY_I64_INT] = NPY_INT64};

/* A new array of n elements of kind e read from v with a stride of `stride` bytes. */
static PyObject *strided_array(int rank, const npy_intp *dims, afpy_elem e, const char *v, size_t stride) {
  PyObject *a = PyArray_SimpleNew(rank, (npy_intp *)dims, elem_type[e]);
  if (!a) return NULL;
  size_t n = (size_t)PyArray_SIZE((PyArrayObject *)a);
  void *out = PyArray_DATA((PyArrayObject *)a);
  for (size_t i = 0; i < n; i++, v += stride) switch (e) {
    case AFPY_F64: ((double *)out)[i] = *(const double *)v; break;
    case AFPY_I8: ((signed char *)out)[i] = *(const signed char *)v; break;
    case AFPY_BOOL8: ((npy_bool *)out)[i] = *(const unsigned char *)v != 0; break;
    case AFPY_I64_LONG: ((npy_int64 *)out)[i] = *(const long *)v; break;
    case AFPY_I64_INT: ((npy_int64 *)out)[i] = *(const int *)v; break;
    }
  return a;
}

static const size_t elem_size[] = {[AFPY_F64] = sizeof(double), [AFPY_I8] = 1, [AFPY_BOOL8] = 1,
                                   [AFPY_I64_LONG] = sizeof(long), [AFPY_I64_INT] = sizeof(int)};

int afpy_put_arrays(PyObject *d, const void *base, unsigned mask, const afpy_array *a, size_t n) {
  const char *b = base;
  int rc = d ? 0 : -1;
  for (size_t i = 0; i < n && !rc; i++) {
    if (a[i].flag && !(mask & a[i].flag)) continue;
    const char *data = *(const char *const *)(b + a[i].data);
    npy_intp dims[2] = {(npy_intp) * (const size_t *)(b + a[i].n0),
                        a[i].n1 >= 0 ? (npy_intp) * (const size_t *)(b + a[i].n1) : 1};
    if (!data && dims[0] * dims[1] > 0) continue; /* not computed */
    afpy_put(d, a[i].key, strided_array(a[i].n1 >= 0 ? 2 : 1, dims, a[i].elem, data, elem_size[a[i].elem]), &rc);
  }
  return rc;
}

int afpy_put_columns(PyObject *d, const void *rows, size_t stride, size_t count, const afpy_column *c, size_t n) {
  int rc = d ? 0 : -1;
  for (size_t i = 0; i < n && !rc; i++) {
    npy_intp dims[2] = {(npy_intp)count, (npy_intp)c[i].width};
    const char *v = (const char *)rows + c[i].offset;
    PyObject *a = NULL;
    if (c[i].width == 1) a = strided_array(1, dims, c[i].elem, v, stride);
    else if ((a = afpy_doubles(2, dims, NULL))) /* width doubles a row */
      for (size_t r = 0; r < count; r++)
        memcpy((double *)PyArray_DATA((PyArrayObject *)a) + r * c[i].width, v + r * stride,
               c[i].width * sizeof(double));
    afpy_put(d, c[i].key, a, &rc);
  }
  return rc;
}
