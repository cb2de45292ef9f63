/* Any HDF5 file (run, phase diagram, sweep results, analysis) as Python objects: root
 * attributes as a dict of numbers and strings, datasets by path as numpy arrays (numbers)
 * or lists of str. A file being written (SWMR, a run's .part) is opened as an SWMR reader. */
#include <hdf5.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/io.h"
#include "core.h"

/* The file, opened after its string attributes were checked (afsim_h5_check_strings: a
 * corrupt one raises FileError instead of crashing HDF5); -1 with the exception set. */
static hid_t open_file(const char *path) {
  afsim_error err;
  if (afsim_h5_check_strings(path, &err) != AFSIM_OK) {
    PyErr_SetString(afpy_FileError, err.msg);
    return -1;
  }
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  H5Pclose(fapl);
  if (f < 0) {
    H5Eclear2(H5E_DEFAULT);
    f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  return f;
}

/* Strings of an attribute or dataset (n of them) as a list, or the first as a str. */
static PyObject *read_strings(hid_t obj, hid_t type, hid_t space, int is_attr, int scalar) {
  hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) n = 0;
  PyObject *list = PyList_New(n);
  if (!list) return NULL;
  int ok = 1;
  if (H5Tis_variable_str(type) > 0) {
    hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    char **v = calloc((size_t)n + 1, sizeof *v);
    if (v && (is_attr ? H5Aread(obj, mem, v) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, v)) >= 0) {
      for (hssize_t i = 0; i < n; i++) {
        PyObject *s = PyUnicode_DecodeUTF8(v[i] ? v[i] : "", v[i] ? (Py_ssize_t)strlen(v[i]) : 0, "replace");
        if (!s) ok = 0;
        else PyList_SET_ITEM(list, i, s);
      }
      H5Dvlen_reclaim(mem, space, H5P_DEFAULT, v);
    } else {
      ok = 0;
    }
    free(v);
    H5Tclose(mem);
  } else {
    size_t len = H5Tget_size(type);
    char *v = calloc((size_t)n * len + 1, 1);
    hid_t mem = H5Tcopy(type);
    if (v && (is_attr ? H5Aread(obj, mem, v) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, v)) >= 0) {
      for (hssize_t i = 0; i < n; i++) {
        const char *p = v + (size_t)i * len;
        size_t m = strnlen(p, len);
        PyObject *s = PyUnicode_DecodeUTF8(p, (Py_ssize_t)m, "replace");
        if (!s) ok = 0;
        else PyList_SET_ITEM(list, i, s);
      }
    } else {
      ok = 0;
    }
    H5Tclose(mem);
    free(v);
  }
  if (!ok) {
    Py_DECREF(list);
    if (!PyErr_Occurred()) PyErr_SetString(afpy_FileError, "cannot read a string");
    return NULL;
  }
  if (scalar && n == 1) {
    PyObject *s = PyList_GET_ITEM(list, 0);
    Py_INCREF(s);
    Py_DECREF(list);
    return s;
  }
  return list;
}

/* Numbers: a numpy array of the file's shape (float64, int8 or int64); a scalar attribute
 * as a Python float or int. */
static PyObject *read_numbers(hid_t obj, hid_t type, hid_t space, int is_attr) {
  int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[H5S_MAX_RANK];
  if (rank < 0) return PyErr_SetString(afpy_FileError, "cannot read a dataspace"), NULL;
  H5Sget_simple_extent_dims(space, dims, NULL);
  npy_intp nd[H5S_MAX_RANK];
  for (int i = 0; i < rank; i++) nd[i] = (npy_intp)dims[i];
  H5T_class_t cls = H5Tget_class(type);
  int npy = NPY_DOUBLE;
  hid_t mem = H5T_NATIVE_DOUBLE;
  if (cls == H5T_INTEGER) {
    int small = H5Tget_size(type) == 1 && H5Tget_sign(type) == H5T_SGN_2;
    npy = small ? NPY_INT8 : NPY_INT64;
    mem = small ? H5T_NATIVE_SCHAR : H5T_NATIVE_INT64;
  }
  PyObject *a = PyArray_SimpleNew(rank, nd, npy);
  if (!a) return NULL;
  void *data = PyArray_DATA((PyArrayObject *)a);
  herr_t rc = 0;
  if (PyArray_SIZE((PyArrayObject *)a) > 0)
    rc = is_attr ? H5Aread(obj, mem, data) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (rc < 0) {
    Py_DECREF(a);
    PyErr_SetString(afpy_FileError, "cannot read a dataset or attribute");
    return NULL;
  }
  if (is_attr && rank == 0) {
    PyObject *s = cls == H5T_INTEGER ? PyLong_FromLongLong(*(long long *)data) : PyFloat_FromDouble(*(double *)data);
    if (npy == NPY_INT8) {
      Py_XDECREF(s);
      s = PyLong_FromLong(*(signed char *)data);
    }
    Py_DECREF(a);
    return s;
  }
  return a;
}

static PyObject *read_object(hid_t obj, int is_attr) {
  hid_t type = is_attr ? H5Aget_type(obj) : H5Dget_type(obj);
  hid_t space = is_attr ? H5Aget_space(obj) : H5Dget_space(obj);
  PyObject *v;
  H5T_class_t cls = H5Tget_class(type);
  if (cls == H5T_STRING)
    v = read_strings(obj, type, space, is_attr, is_attr && H5Sget_simple_extent_ndims(space) == 0);
  else if (cls == H5T_INTEGER || cls == H5T_FLOAT)
    v = read_numbers(obj, type, space, is_attr);
  else
    v = (Py_INCREF(Py_None), Py_None); /* compound or other types: not written by afsim */
  H5Sclose(space);
  H5Tclose(type);
  return v;
}

static herr_t attr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *op) {
  (void)info;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return 0;
  PyObject *v = read_object(a, 1);
  H5Aclose(a);
  if (!v || afpy_set(op, name, v) < 0) return -1;
  return 0;
}

static PyObject *attrs_of(hid_t loc) {
  PyObject *d = PyDict_New();
  if (!d) return NULL;
  hsize_t idx = 0;
  if (H5Aiterate2(loc, H5_INDEX_NAME, H5_ITER_INC, &idx, attr_cb, d) < 0) {
    Py_DECREF(d);
    if (!PyErr_Occurred()) PyErr_SetString(afpy_FileError, "cannot read the attributes");
    return NULL;
  }
  return d;
}

PyObject *afpy_h5_attrs(const char *path) {
  hid_t f = open_file(path);
  if (f < 0) {
    if (!PyErr_Occurred()) PyErr_Format(afpy_FileError, "%s: cannot open the HDF5 file", path);
    return NULL;
  }
  PyObject *d = attrs_of(f);
  H5Fclose(f);
  return d;
}

typedef struct visit_out {
  PyObject *data, *attrs; /* {path: array}, {path: {attribute: value}} (datasets with attributes) */
} visit_out;

static herr_t visit_cb(hid_t loc, const char *name, const H5O_info_t *info, void *op) {
  visit_out *out = op;
  if (info->type != H5O_TYPE_DATASET) return 0;
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  if (ds < 0) return 0;
  if (H5Drefresh(ds) < 0) H5Eclear2(H5E_DEFAULT); /* SWMR: the extent the writer has flushed */
  PyObject *v = read_object(ds, 0);
  PyObject *a = v && info->num_attrs > 0 ? attrs_of(ds) : NULL;
  H5Dclose(ds);
  if (!v || afpy_set(out->data, name, v) < 0) {
    Py_XDECREF(a);
    return -1;
  }
  if (info->num_attrs > 0 && (!a || afpy_set(out->attrs, name, a) < 0)) return -1;
  return 0;
}

/* h5read(path) -> (attrs, datasets, dataset attributes). */
PyObject *afpy_h5_read(PyObject *self, PyObject *args) {
  (void)self;
  PyObject *bytes;
  if (!PyArg_ParseTuple(args, "O&", PyUnicode_FSConverter, &bytes)) return NULL;
  const char *path = PyBytes_AS_STRING(bytes);
  hid_t f = open_file(path);
  if (f < 0) {
    if (!PyErr_Occurred()) PyErr_Format(afpy_FileError, "%s: cannot open the HDF5 file", path);
    Py_DECREF(bytes);
    return NULL;
  }
  PyObject *attrs = attrs_of(f);
  visit_out out = {attrs ? PyDict_New() : NULL, attrs ? PyDict_New() : NULL};
  if (out.data && out.attrs &&
      H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, visit_cb, &out, H5O_INFO_BASIC | H5O_INFO_NUM_ATTRS) < 0) {
    if (!PyErr_Occurred()) PyErr_Format(afpy_FileError, "%s: cannot read the datasets", path);
    Py_CLEAR(out.data);
  }
  H5Fclose(f);
  Py_DECREF(bytes);
  if (!out.data || !out.attrs) {
    Py_XDECREF(attrs);
    Py_XDECREF(out.data);
    Py_XDECREF(out.attrs);
    return NULL;
  }
  return Py_BuildValue("(NNN)", attrs, out.data, out.attrs);
}
