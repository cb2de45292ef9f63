/* afsim._core: the C extension under the Python package afsim (python/afsim). Shared
 * declarations of its files: core.c (configuration, runs, run files), h5read.c (any
 * HDF5 file as dictionaries of numpy arrays), tools.c (lsa, boundary, phase, analyze,
 * galerkin, sweep), build.c (keyword parsing and result dicts, both by tables). Everything
 * here is a thin layer over include/afsim/. */
#ifndef AFSIM_PYTHON_CORE_H
#define AFSIM_PYTHON_CORE_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <signal.h>

#define PY_ARRAY_UNIQUE_SYMBOL afpy_ARRAY_API
#ifndef AFPY_MAIN
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include <stddef.h>

#include "afsim/config.h"
#include "afsim/measures.h"
#include "afsim/status.h"

/* The exception classes (module attributes Error, ConfigError, RunError, FileError). */
extern PyObject *afpy_Error, *afpy_ConfigError, *afpy_RunError, *afpy_FileError;

/* Raise the Python exception for a library failure: AFSIM_ERR_INPUT -> ConfigError,
 * AFSIM_ERR_RUN -> RunError, AFSIM_ERR_IO -> FileError, AFSIM_ERR_NOMEM -> MemoryError,
 * AFSIM_INTERRUPTED -> KeyboardInterrupt; the message is the library's (the CLI's). NULL. */
PyObject *afpy_raise(const afsim_error *err);

/* The configuration handle: a finalized configuration and the loaded one before finalize. */
typedef struct afpy_config {
  PyObject_HEAD
  afsim_config base; /* defaults, file, assignments (not finalized) */
  afsim_config cfg;  /* base, finalized */
} afpy_config;
extern PyTypeObject afpy_config_type;

/* A Python value of key i of cfg: float, int or str by the key's type. */
PyObject *afpy_key_value(const afsim_config *cfg, int i);
/* {dotted key: value} of every key of cfg. */
PyObject *afpy_config_dict(const afsim_config *cfg);

/* Long calls: the GIL is released while the library works; callbacks from the library take
 * it back to call a Python progress function and to look for signals (Ctrl-C), and set
 * *stop so that the library stops cleanly. The first exception is kept and re-raised. */
typedef struct afpy_watch {
  PyObject *progress;           /* callable or NULL */
  volatile sig_atomic_t stop;
  PyObject *exc_type, *exc_value, *exc_tb; /* pending exception */
} afpy_watch;
void afpy_watch_init(afpy_watch *w, PyObject *progress);
/* Called from library callbacks without the GIL: progress(a, b) if set, then the signals. */
void afpy_watch_tick(afpy_watch *w, double a, double b);
/* With the GIL: re-raise the pending exception (returns 1) or return 0. */
int afpy_watch_reraise(afpy_watch *w);

/* For library calls without a progress callback (galerkin): while they run, SIGINT sets
 * *stop instead of Python's handler (main thread only); afpy_sigint_end restores Python's
 * handler and returns 1 if Ctrl-C was pressed (then KeyboardInterrupt is set). */
typedef struct afpy_sigint {
  int installed;
  void (*previous)(int);
} afpy_sigint;
void afpy_sigint_begin(afpy_sigint *s, volatile sig_atomic_t *stop);
int afpy_sigint_end(afpy_sigint *s);

/* h5read.c: every root attribute of an HDF5 file as a dict; every dataset (recursively,
 * by path without the leading '/') as numpy arrays (numbers) or lists of str. */
PyObject *afpy_h5_attrs(const char *path);
PyObject *afpy_h5_read(PyObject *self, PyObject *args);

/* tools.c: the module functions other than configuration and runs. */
PyObject *afpy_lsa(PyObject *self, PyObject *args, PyObject *kw);
PyObject *afpy_boundary(PyObject *self, PyObject *args, PyObject *kw);
PyObject *afpy_phase(PyObject *self, PyObject *args, PyObject *kw);
PyObject *afpy_analyze(PyObject *self, PyObject *args, PyObject *kw);
PyObject *afpy_galerkin(PyObject *self, PyObject *args, PyObject *kw);
PyObject *afpy_sweep(PyObject *self, PyObject *args, PyObject *kw);
PyObject *afpy_measures(PyObject *self, PyObject *unused);
PyObject *afpy_write_run(PyObject *self, PyObject *args);

/* Set d[key] = v and drop the reference to v; -1 (with v released) on failure. */
int afpy_set(PyObject *d, const char *key, PyObject *v);
/* A new float64 array of the given rank and shape, copied from v if not NULL. */
PyObject *afpy_doubles(int rank, const npy_intp *dims, const double *v);

/* ---- build.c: keyword parsing and result dicts, by tables ---- */

/* Arguments: one table entry {keyword, type, destination} per argument, in positional order;
 * the first `required` must be given, the others keep the destination's value when absent. */
typedef enum afpy_argtype {
  AFPY_ARG_CONFIG,       /* afpy_config * */
  AFPY_ARG_STR,          /* const char * (str) */
  AFPY_ARG_STR_OR_NONE,  /* const char * (str, or None: NULL) */
  AFPY_ARG_PATH,         /* const char * (str, bytes or os.PathLike, as the file system has it) */
  AFPY_ARG_PATH_OR_NONE, /* ... or None: NULL */
  AFPY_ARG_INT,          /* int */
  AFPY_ARG_LONG,         /* long */
  AFPY_ARG_UINT,         /* unsigned (no overflow check, as "I") */
  AFPY_ARG_DOUBLE,       /* double */
  AFPY_ARG_BOOL,         /* int, 0 or 1 (any object's truth) */
  AFPY_ARG_OBJECT        /* PyObject * (borrowed) */
} afpy_argtype;
typedef struct afpy_arg {
  const char *name;
  afpy_argtype type;
  void *dst;
} afpy_arg;
/* What the parsed arguments hold (the bytes of paths): release with afpy_args_release. */
#define AFPY_KEEP_MAX 8
typedef struct afpy_args {
  PyObject *obj[AFPY_KEEP_MAX];
  int n;
} afpy_args;
/* 1, or 0 with an exception set (then nothing is kept). At most 20 entries. */
int afpy_parse(PyObject *args, PyObject *kw, const afpy_arg *table, size_t n, size_t required, afpy_args *keep);
#define AFPY_PARSE(args, kw, table, required, keep) \
  afpy_parse(args, kw, table, sizeof(table) / sizeof(table)[0], required, keep)
void afpy_args_release(afpy_args *keep);

/* 1 if path ends in one of the suffixes (a NULL-terminated list), compared from its last '.';
 * afpy_figure_suffixes: those of figures (.png, .svg, .pdf). */
int afpy_has_suffix(const char *path, const char *const *suffixes);
extern const char *const afpy_figure_suffixes[];

/* Small builders: each takes the value's reference; the first failure sticks in *rc (a NULL
 * d or v is a failure), and later calls do nothing but release their value. */
void afpy_put(PyObject *d, const char *key, PyObject *v, int *rc);
void afpy_put_double(PyObject *d, const char *key, double v, int *rc);
void afpy_put_long(PyObject *d, const char *key, long long v, int *rc);
void afpy_put_text(PyObject *d, const char *key, const char *v, int *rc); /* NULL: None */
void afpy_put_doubles(PyObject *d, const char *key, size_t n, const double *v, int *rc);
/* d, or NULL (d released) if rc. */
PyObject *afpy_finish(PyObject *d, int rc);

/* An afsim_report_sink (afsim/measures.h) that fills the dict d: begin/end make nested dicts,
 * numbers floats, integers ints, text str (NULL: None), numbers 1-D float64 arrays. The
 * library's reports so give the names of the --json output. rc: -1 after a failure. */
#define AFPY_SINK_DEPTH 8
typedef struct afpy_sink {
  afsim_report_sink sink;
  PyObject *stack[AFPY_SINK_DEPTH]; /* borrowed: each is held by its parent, the first by the caller */
  int depth, rc;
} afpy_sink;
void afpy_sink_init(afpy_sink *s, PyObject *d);

/* A result the library has no report of: a table of its struct's fields {key, kind, offset}. */
typedef enum afpy_kind {
  AFPY_DOUBLE, AFPY_INT, AFPY_LONG, AFPY_ULONG, AFPY_SIZE,
  AFPY_BOOL,      /* int as True/False */
  AFPY_TEXT,      /* const char * (NULL: None) */
  AFPY_CHARS,     /* char[] ("": None) */
  AFPY_LSA_CLASS, /* afsim_lsa_class, by its name */
  AFPY_REGIME     /* afsim_regime, by its name */
} afpy_kind;
typedef struct afpy_field {
  const char *key;
  afpy_kind kind;
  size_t offset;
  ptrdiff_t finite_at; /* >= 0: None unless the double at this offset is finite */
} afpy_field;
#define AFPY_FIELD(key, kind, type, member) {key, kind, offsetof(type, member), -1}
#define AFPY_FIELD_IF_FINITE(key, kind, type, member, cond) \
  {key, kind, offsetof(type, member), (ptrdiff_t)offsetof(type, cond)}
/* d[key] = the value of each field of the struct at base, in table order. 0, or -1. */
int afpy_put_fields(PyObject *d, const void *base, const afpy_field *f, size_t n);
#define AFPY_PUT_FIELDS(d, base, table) afpy_put_fields(d, base, table, sizeof(table) / sizeof(table)[0])

/* Arrays of a struct: a pointer member and its size_t length members (n1 < 0: 1-D), put
 * where flag is 0 or in mask; a NULL pointer of a non-empty array is left out. */
typedef enum afpy_elem { AFPY_F64, AFPY_I8, AFPY_BOOL8, AFPY_I64_LONG, AFPY_I64_INT } afpy_elem;
typedef struct afpy_array {
  const char *key;
  afpy_elem elem; /* double, signed char, unsigned char as bool, long or int as int64 */
  unsigned flag;
  size_t data, n0;
  ptrdiff_t n1;
} afpy_array;
#define AFPY_ARRAY(key, elem, flag, type, data, n0) {key, elem, flag, offsetof(type, data), offsetof(type, n0), -1}
#define AFPY_ARRAY2(key, elem, flag, type, data, n0, n1) \
  {key, elem, flag, offsetof(type, data), offsetof(type, n0), (ptrdiff_t)offsetof(type, n1)}
int afpy_put_arrays(PyObject *d, const void *base, unsigned mask, const afpy_array *a, size_t n);
#define AFPY_PUT_ARRAYS(d, base, mask, table) afpy_put_arrays(d, base, mask, table, sizeof(table) / sizeof(table)[0])

/* Columns of an array of count structs (stride bytes apart): width 1, a 1-D array of elem;
 * width > 1, a [count, width] float64 array of the double[width] member. */
typedef struct afpy_column {
  const char *key;
  afpy_elem elem;
  size_t offset, width;
} afpy_column;
int afpy_put_columns(PyObject *d, const void *rows, size_t stride, size_t count, const afpy_column *c, size_t n);

#endif
