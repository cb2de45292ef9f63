/* afsim_h5_check_strings (include/afsim/io.h): every string attribute of every object of a
 * file read as afsim's own readers read them (h5u_read_attr_string_alloc, which checks a
 * variable-length string's global heap collection before HDF5 reads it), for readers that
 * walk a whole file with the HDF5 API themselves (the Python module's afsim.open of result
 * files) and for the corrupted-file test and the fuzz target. */
#include <hdf5.h>
#include <stdlib.h>

#include "afsim/io.h"
#include "io/h5util.h"

typedef struct check_ctx {
  const char *path;
  afsim_error *err;
  afsim_status st;
} check_ctx;

static herr_t check_attr(hid_t loc, const char *name, const H5A_info_t *info, void *op) {
  (void)info;
  check_ctx *c = op;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT), type = a >= 0 ? H5Aget_type(a) : -1;
  int is_string = type >= 0 && H5Tget_class(type) == H5T_STRING;
  if (type >= 0) H5Tclose(type);
  if (a >= 0) H5Aclose(a);
  if (a < 0) c->st = afsim_error_set(c->err, AFSIM_ERR_INPUT, "%s: corrupt file: cannot open attribute %s", c->path, name);
  char *text = NULL;
  if (is_string) c->st = h5u_read_attr_string_alloc(loc, name, &text, c->path, c->err);
  free(text);
  return c->st == AFSIM_OK ? 0 : 1;
}

static herr_t check_object(hid_t root, const char *name, const H5O_info_t *info, void *op) {
  check_ctx *c = op;
  if (info->num_attrs == 0) return 0;
  hid_t o = H5Oopen(root, name, H5P_DEFAULT);
  if (o < 0) {
    c->st = afsim_error_set(c->err, AFSIM_ERR_INPUT, "%s: corrupt file: cannot open object %s", c->path, name);
    return 1;
  }
  hsize_t at = 0;
  if (H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, &at, check_attr, c) < 0 && c->st == AFSIM_OK)
    c->st = afsim_error_set(c->err, AFSIM_ERR_INPUT, "%s: corrupt file: cannot list the attributes of %s", c->path, name);
  H5Oclose(o);
  return c->st == AFSIM_OK ? 0 : 1;
}

afsim_status afsim_h5_check_strings(const char *path, afsim_error *err) {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  H5Pset_metadata_read_attempts(fapl, 1);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  if (f < 0) {
    H5Eclear2(H5E_DEFAULT);
    f = H5Fopen(path, H5F_ACC_RDONLY, fapl);
  }
  H5Pclose(fapl);
  if (f < 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: cannot open the HDF5 file", path);
  check_ctx c = {path, err, AFSIM_OK};
  if (H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, check_object, &c) < 0 && c.st == AFSIM_OK)
    c.st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: corrupt file: cannot walk its objects", path);
  H5Eclear2(H5E_DEFAULT);
  H5Fclose(f);
  return c.st;
}
