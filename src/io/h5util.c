/* Helpers shared by src/io's HDF5 code: quiet error handling, property lists,
 * attributes and the configuration stored as attributes (see h5util.h). */
#define _GNU_SOURCE /* on_exit */
#include "io/h5util.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void h5u_quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

/* H5Ewalk2 callback: keep the description of the innermost error (the first walked
 * upward), which is where HDF5 says what actually went wrong. */
static herr_t innermost_error(unsigned n, const H5E_error2_t *e, void *data) {
  char *buf = data;
  if (n == 0 && e->desc) snprintf(buf, 256, "%s", e->desc);
  return 0;
}

afsim_status h5u_fail(afsim_error *err, afsim_status st, const char *file, const char *fmt, ...) {
  char what[AFSIM_MSG_LEN / 2], hdf5[256] = "";
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_error, hdf5);
  H5Eclear2(H5E_DEFAULT);
  if (hdf5[0]) return afsim_error_set(err, st, "%s: %s (HDF5: %s)", file, what, hdf5);
  return afsim_error_set(err, st, "%s: %s", file, what);
}

afsim_status h5u_part_name(const char *path, char *buf, size_t len, afsim_error *err) {
  if (!path || !*path) return afsim_error_set(err, AFSIM_ERR_INPUT, "empty output file name");
  if ((size_t)snprintf(buf, len, "%s.part", path) >= len)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: path too long", path);
  return AFSIM_OK;
}

afsim_status h5u_probe_create(const char *file, afsim_error *err) {
  int fd = open(file, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: cannot create the file (%s)", file, strerror(errno));
  close(fd);
  return AFSIM_OK;
}

static void exit_before_hdf5(int status, void *arg);
static void install_exit_guard(void) { on_exit(exit_before_hdf5, NULL); }

static void exit_before_hdf5(int status, void *arg) {
  (void)arg;
  fflush(NULL);
  _exit(status);
}

herr_t h5u_fclose(hid_t f) {
  herr_t rc = H5Fclose(f);
  if (rc < 0) {
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, install_exit_guard);
  }
  return rc;
}

hid_t h5u_fcpl(void) {
  hid_t p = H5Pcreate(H5P_FILE_CREATE);
  if (p >= 0) H5Pset_obj_track_times(p, 0); /* the root group's header */
  return p;
}

hid_t h5u_ocpl(hid_t cls) {
  hid_t p = H5Pcreate(cls);
  if (p >= 0) H5Pset_obj_track_times(p, 0);
  return p;
}

hid_t h5u_lcpl(void) {
  hid_t p = H5Pcreate(H5P_LINK_CREATE);
  if (p >= 0) H5Pset_create_intermediate_group(p, 1);
  return p;
}

/* Create (replacing) attribute name of type type with a scalar dataspace and write buf. */
static afsim_status write_scalar_attr(hid_t loc, const char *name, hid_t type, const void *buf, const char *file,
                                      afsim_error *err) {
  if (H5Aexists(loc, name) > 0 && H5Adelete(loc, name) < 0)
    return h5u_fail(err, AFSIM_ERR_IO, file, "cannot replace attribute %s", name);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = space >= 0 ? H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT) : -1;
  herr_t rc = a >= 0 ? H5Awrite(a, type, buf) : -1;
  if (a >= 0) H5Aclose(a);
  if (space >= 0) H5Sclose(space);
  if (rc < 0) return h5u_fail(err, AFSIM_ERR_IO, file, "cannot write attribute %s", name);
  return AFSIM_OK;
}

afsim_status h5u_attr_double(hid_t loc, const char *name, double v, const char *file, afsim_error *err) {
  return write_scalar_attr(loc, name, H5T_NATIVE_DOUBLE, &v, file, err);
}

afsim_status h5u_attr_int64(hid_t loc, const char *name, long long v, const char *file, afsim_error *err) {
  int64_t x = (int64_t)v;
  return write_scalar_attr(loc, name, H5T_NATIVE_INT64, &x, file, err);
}

afsim_status h5u_attr_string(hid_t loc, const char *name, const char *v, const char *file, afsim_error *err) {
  hid_t type = H5Tcopy(H5T_C_S1);
  if (type < 0 || H5Tset_size(type, H5T_VARIABLE) < 0 || H5Tset_cset(type, H5T_CSET_UTF8) < 0) {
    if (type >= 0) H5Tclose(type);
    return h5u_fail(err, AFSIM_ERR_IO, file, "cannot make a string type for attribute %s", name);
  }
  const char *s = v ? v : "";
  afsim_status st = write_scalar_attr(loc, name, type, &s, file, err);
  H5Tclose(type);
  return st;
}

afsim_status h5u_config_attrs(hid_t loc, const afsim_config *cfg, const char *config_text, const char *file,
                              afsim_error *err) {
  afsim_status st = AFSIM_OK;
  for (int i = 0; cfg && st == AFSIM_OK && i < afsim_config_key_count(); i++) {
    const afsim_key_info *k = afsim_config_key(i);
    char name[2 * AFSIM_NAME_LEN + 2];
    snprintf(name, sizeof name, "%s.%s", k->section, k->name);
    if (k->type == AFSIM_KEY_DOUBLE) {
      st = h5u_attr_double(loc, name, afsim_config_value_double(cfg, i), file, err);
    } else if (k->type == AFSIM_KEY_INT || k->type == AFSIM_KEY_LONG) {
      st = h5u_attr_int64(loc, name, (long long)afsim_config_value_double(cfg, i), file, err);
    } else {
      char text[AFSIM_PATH_LEN + 8];
      afsim_config_value_text(cfg, i, text, sizeof text);
      st = h5u_attr_string(loc, name, text, file, err);
    }
  }
  if (st == AFSIM_OK) st = h5u_attr_string(loc, "afsim_version", afsim_version(), file, err);
  if (st == AFSIM_OK && config_text) st = h5u_attr_string(loc, "config", config_text, file, err);
  return st;
}

/* Open attribute name of loc; AFSIM_ERR_INPUT naming it if absent. */
static afsim_status open_attr(hid_t loc, const char *name, hid_t *a, const char *file, afsim_error *err) {
  *a = -1;
  htri_t e = H5Aexists(loc, name);
  if (e < 0) return h5u_fail(err, AFSIM_ERR_IO, file, "cannot look up attribute %s", name);
  if (e == 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: no attribute %s", file, name);
  *a = H5Aopen(loc, name, H5P_DEFAULT);
  if (*a < 0) return h5u_fail(err, AFSIM_ERR_IO, file, "cannot open attribute %s", name);
  return AFSIM_OK;
}

/* ---- global heap check (variable-length strings) ----
 *
 * A variable-length string attribute holds, in the object header or dense attribute
 * storage (both checksummed), a heap ID: the string's length (4 bytes), the address of a
 * global heap collection and the object's index in it. The collection itself ("GCOL",
 * HDF5 file format spec, section III.E) has no checksum, and HDF5 1.10 reads it without
 * checking its object sizes: a flipped byte there makes H5HG_read copy past its buffers
 * (crash) or loop. So before HDF5 reads a string, its collection is checked as HDF5
 * walks it: signature, version, size within the file, every object header within the
 * collection and the whole walk ending at its end, and the string's object present with
 * exactly the length the heap ID says. The heap ID is had through the HDF5 API: a soft
 * conversion from variable-length strings to an opaque type of the same size (tagged as
 * ours) that copies nothing, so H5Aread returns the attribute's stored bytes. */

#define GHEAP_TAG "afsim raw heap ID"
#define GHEAP_MIN_SIZE 4096               /* H5HG_MINSIZE: HDF5 never makes a smaller one */
#define GHEAP_MAX_CHECK (64 * 1024 * 1024) /* larger collections are not afsim's: refused */

static herr_t raw_heap_id(hid_t src, hid_t dst, H5T_cdata_t *cdata, size_t nelmts, size_t buf_stride,
                          size_t bkg_stride, void *buf, void *bkg, hid_t dxpl) {
  (void)nelmts, (void)buf_stride, (void)bkg_stride, (void)buf, (void)bkg, (void)dxpl;
  if (cdata->command != H5T_CONV_INIT) return 0; /* CONV: the bytes stay as stored; FREE: nothing */
  cdata->need_bkg = H5T_BKG_NO;
  if (H5Tis_variable_str(src) <= 0 || H5Tget_class(dst) != H5T_OPAQUE) return -1;
  char *tag = H5Tget_tag(dst);
  int ours = tag && strcmp(tag, GHEAP_TAG) == 0;
  H5free_memory(tag);
  return ours && H5Tget_size(src) == H5Tget_size(dst) ? 0 : -1;
}

static herr_t raw_heap_registered = -1;
static void register_raw_heap_id(void) {
  hid_t vs = H5Tcopy(H5T_C_S1), op = H5Tcreate(H5T_OPAQUE, 16);
  if (vs >= 0 && op >= 0 && H5Tset_size(vs, H5T_VARIABLE) >= 0 && H5Tset_tag(op, GHEAP_TAG) >= 0)
    raw_heap_registered = H5Tregister(H5T_PERS_SOFT, "afsim_raw_heap_id", vs, op, raw_heap_id);
  if (op >= 0) H5Tclose(op);
  if (vs >= 0) H5Tclose(vs);
}

static uint64_t le_bytes(const unsigned char *p, size_t n) {
  uint64_t v = 0;
  for (size_t i = n; i-- > 0;) v = v << 8 | p[i];
  return v;
}

/* Read n bytes at offset off of the file behind file_id (its own descriptor for the
 * default driver, else the file opened again by name). 0 on success. */
static int read_file_bytes(hid_t file_id, uint64_t off, void *buf, size_t n, uint64_t *file_size) {
  int fd = -1, own = 0;
  hid_t fapl = H5Fget_access_plist(file_id);
  void *handle = NULL;
  if (fapl >= 0 && H5Pget_driver(fapl) == H5FD_SEC2 && H5Fget_vfd_handle(file_id, fapl, &handle) >= 0 && handle)
    fd = *(int *)handle;
  if (fapl >= 0) H5Pclose(fapl);
  if (fd < 0) {
    char name[4096];
    if (H5Fget_name(file_id, name, sizeof name) <= 0) return -1;
    fd = open(name, O_RDONLY | O_CLOEXEC);
    own = 1;
  }
  struct stat sb;
  int rc = fd >= 0 && fstat(fd, &sb) == 0 ? 0 : -1;
  if (rc == 0) *file_size = (uint64_t)sb.st_size;
  if (rc == 0 && buf && (off > *file_size || n > *file_size - off || pread(fd, buf, n, (off_t)off) != (ssize_t)n))
    rc = -1;
  if (own && fd >= 0) close(fd);
  return rc;
}

/* Check the collection at addr (relative to base) and that it holds object idx of
 * exactly len bytes; NULL if so, else what is wrong. */
static const char *check_collection(hid_t file_id, uint64_t base, uint64_t addr, uint64_t idx, uint64_t len,
                                    size_t sizeof_size) {
  unsigned char hdr[32];
  uint64_t fsize = 0;
  size_t hsize = 8 + sizeof_size, ohsize = 8 + sizeof_size; /* collection header, object header */
  if (read_file_bytes(file_id, 0, NULL, 0, &fsize) != 0) return "cannot read the file";
  if (addr > fsize || base > fsize - addr || read_file_bytes(file_id, base + addr, hdr, hsize, &fsize) != 0)
    return "collection address past the end of the file";
  if (memcmp(hdr, "GCOL", 4) != 0 || hdr[4] != 1) return "no collection signature";
  uint64_t size = le_bytes(hdr + 8, sizeof_size);
  if (size < GHEAP_MIN_SIZE || size % 8 != 0 || size > fsize - base - addr) return "collection size out of the file";
  if (size > GHEAP_MAX_CHECK) return "collection implausibly large";
  unsigned char *c = malloc((size_t)size);
  if (!c) return "out of memory";
  const char *bad = NULL;
  if (read_file_bytes(file_id, base + addr, c, (size_t)size, &fsize) != 0) bad = "cannot read the collection";
  int found = 0;
  uint64_t found_len = 0, p = hsize;
  while (!bad && p < size) {
    if (p + ohsize > size) break; /* a tail too small for an object: free space */
    uint64_t id = le_bytes(c + p, 2), osize = le_bytes(c + p + 8, sizeof_size);
    if (osize > size) {
      bad = "object size past the collection";
      break;
    }
    uint64_t need = id > 0 ? ohsize + ((osize + 7) & ~(uint64_t)7) : osize; /* object 0 (free space) counts its header */
    if (need < ohsize || need > size - p) {
      bad = "object size past the collection";
      break;
    }
    if (id == idx) {
      found = 1;
      found_len = osize;
    }
    p += need;
  }
  free(c);
  if (bad) return bad;
  if (idx == 0 || !found) return "no such object in the collection";
  if (found_len != len) return "object length differs from the string's";
  return NULL;
}

afsim_status h5u_check_vlen_attr(hid_t a, const char *name, const char *file, afsim_error *err) {
  static pthread_once_t once = PTHREAD_ONCE_INIT;
  pthread_once(&once, register_raw_heap_id);
  if (raw_heap_registered < 0)
    return afsim_error_set(err, AFSIM_ERR_IO, "%s: attribute %s: cannot register the heap check", file, name);
  hid_t space = H5Aget_space(a), fid = H5Iget_file_id(a), fcpl = fid >= 0 ? H5Fget_create_plist(fid) : -1;
  size_t sizeof_addr = 0, sizeof_size = 0;
  hsize_t base = 0;
  hssize_t n = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
  afsim_status st = AFSIM_OK;
  if (fcpl < 0 || H5Pget_sizes(fcpl, &sizeof_addr, &sizeof_size) < 0 || H5Pget_userblock(fcpl, &base) < 0 ||
      sizeof_addr < 2 || sizeof_addr > 8 || sizeof_size < 2 || sizeof_size > 8 || n < 0 || n > 1024)
    st = h5u_fail(err, AFSIM_ERR_INPUT, file, "attribute %s: cannot check its storage", name);
  size_t idsize = 8 + sizeof_addr; /* length (4), collection address, object index (4) */
  unsigned char *ids = st == AFSIM_OK ? calloc((size_t)n + 1, idsize) : NULL;
  hid_t raw = st == AFSIM_OK ? H5Tcreate(H5T_OPAQUE, idsize) : -1;
  if (st == AFSIM_OK && (!ids || raw < 0 || H5Tset_tag(raw, GHEAP_TAG) < 0))
    st = afsim_error_set(err, AFSIM_ERR_NOMEM, "%s: attribute %s: out of memory", file, name);
  else if (st == AFSIM_OK && (H5Aget_storage_size(a) != (hsize_t)n * idsize || H5Aread(a, raw, ids) < 0))
    st = h5u_fail(err, AFSIM_ERR_INPUT, file, "corrupt file: attribute %s: cannot read its heap IDs", name);
  for (hssize_t i = 0; st == AFSIM_OK && i < n; i++) {
    const unsigned char *id = ids + (size_t)i * idsize;
    uint64_t len = le_bytes(id, 4), addr = le_bytes(id + 4, sizeof_addr), idx = le_bytes(id + 4 + sizeof_addr, 4);
    if (addr == 0) continue; /* a null string: HDF5 reads no heap */
    const char *bad = check_collection(fid, base, addr, idx, len, sizeof_size);
    if (bad)
      st = afsim_error_set(err, AFSIM_ERR_INPUT,
                           "%s: corrupt file: attribute %s: global heap collection at %llu: %s", file, name,
                           (unsigned long long)addr, bad);
  }
  if (raw >= 0) H5Tclose(raw);
  free(ids);
  if (fcpl >= 0) H5Pclose(fcpl);
  if (fid >= 0) H5Fclose(fid);
  if (space >= 0) H5Sclose(space);
  H5Eclear2(H5E_DEFAULT);
  return st;
}

afsim_status h5u_read_attr_string_alloc(hid_t loc, const char *name, char **out, const char *file,
                                        afsim_error *err) {
  *out = NULL;
  hid_t a;
  afsim_status st = open_attr(loc, name, &a, file, err);
  if (st != AFSIM_OK) return st;
  hid_t type = H5Aget_type(a), space = H5Aget_space(a);
  if (type < 0 || space < 0 || H5Tget_class(type) != H5T_STRING || H5Sget_simple_extent_npoints(space) != 1) {
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: attribute %s is not a string", file, name);
  } else if (H5Tis_variable_str(type) > 0 && (st = h5u_check_vlen_attr(a, name, file, err)) == AFSIM_OK) {
    hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    char *s = NULL;
    if (H5Aread(a, mem, &s) < 0) {
      st = h5u_fail(err, AFSIM_ERR_IO, file, "cannot read attribute %s", name);
    } else {
      size_t n = s ? strlen(s) : 0;
      *out = malloc(n + 1);
      if (*out) {
        if (n) memcpy(*out, s, n);
        (*out)[n] = '\0';
      } else {
        st = afsim_error_set(err, AFSIM_ERR_NOMEM, "%s: out of memory", file);
      }
      H5free_memory(s);
    }
    H5Tclose(mem);
  } else if (st == AFSIM_OK) {
    size_t n = H5Tget_size(type);
    hid_t mem = H5Tcopy(type);
    *out = calloc(1, n + 1);
    if (!*out) st = afsim_error_set(err, AFSIM_ERR_NOMEM, "%s: out of memory", file);
    else if (H5Aread(a, mem, *out) < 0) st = h5u_fail(err, AFSIM_ERR_IO, file, "cannot read attribute %s", name);
    H5Tclose(mem);
    if (st != AFSIM_OK) {
      free(*out);
      *out = NULL;
    }
  }
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
  H5Aclose(a);
  return st;
}

afsim_status h5u_read_attr_string(hid_t loc, const char *name, char *buf, size_t len, const char *file,
                                  afsim_error *err) {
  char *s;
  afsim_status st = h5u_read_attr_string_alloc(loc, name, &s, file, err);
  if (st != AFSIM_OK) return st;
  snprintf(buf, len, "%s", s);
  free(s);
  return AFSIM_OK;
}

afsim_status h5u_read_attr_double(hid_t loc, const char *name, double *v, const char *file, afsim_error *err) {
  hid_t a;
  afsim_status st = open_attr(loc, name, &a, file, err);
  if (st != AFSIM_OK) return st;
  hid_t type = H5Aget_type(a), space = H5Aget_space(a);
  H5T_class_t cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
  if ((cls != H5T_FLOAT && cls != H5T_INTEGER) || space < 0 || H5Sget_simple_extent_npoints(space) != 1)
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: attribute %s is not a number", file, name);
  else if (H5Aread(a, H5T_NATIVE_DOUBLE, v) < 0)
    st = h5u_fail(err, AFSIM_ERR_IO, file, "cannot read attribute %s", name);
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
  H5Aclose(a);
  return st;
}
