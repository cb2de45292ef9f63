/* Internal helpers shared by the HDF5 writers and readers of src/io (not public API).
 *
 * Every entry point of the I/O layer calls h5u_quiet() first: the HDF5 library is built
 * thread-safe, so its automatic error printing is switched off per thread. HDF5 errors
 * become afsim_error messages through h5u_fail(), which names the file and the object
 * and appends the innermost description from HDF5's error stack. */
#ifndef AFSIM_IO_H5UTIL_H
#define AFSIM_IO_H5UTIL_H

#include <hdf5.h>
#include <stddef.h>

#include "afsim/config.h"
#include "afsim/status.h"

/* Turn off HDF5's automatic error printing for the calling thread. */
void h5u_quiet(void);

/* Fill err with st and "FILE: MESSAGE (HDF5: innermost error)" from the current HDF5
 * error stack (which is then cleared); returns st. */
afsim_status h5u_fail(afsim_error *err, afsim_status st, const char *file, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* "PATH.part" into buf; AFSIM_ERR_INPUT if it does not fit. */
afsim_status h5u_part_name(const char *path, char *buf, size_t len, afsim_error *err);

/* Check that file can be created (by creating and truncating it with open(2)), so that
 * a missing or read-only directory is AFSIM_ERR_INPUT with the system's reason. The
 * (empty) file is left for H5Fcreate with H5F_ACC_TRUNC. */
afsim_status h5u_probe_create(const char *file, afsim_error *err);

/* H5Fclose(f). When it fails (a flush on a full disk), HDF5 1.10 has already freed the
 * file's structures but keeps its identifier, and its exit handler later closes that
 * identifier again: a segfault at exit (H5F__close_cb). So a failed close also installs,
 * once, an on_exit handler that runs before HDF5's (handlers run in reverse order of
 * registration) and ends the process with its exit status, after flushing stdio, without
 * running HDF5's. Returns H5Fclose's value. */
herr_t h5u_fclose(hid_t f);

/* Property lists: file creation and dataset/group creation without object time stamps
 * (identical content gives identical bytes), and link creation that makes intermediate
 * groups ("svd/sigma"). Close with H5Pclose. */
hid_t h5u_fcpl(void);
hid_t h5u_ocpl(hid_t cls); /* H5P_DATASET_CREATE or H5P_GROUP_CREATE */
hid_t h5u_lcpl(void);

/* Root (or any object's) attributes. Writing an existing name replaces it. */
afsim_status h5u_attr_double(hid_t loc, const char *name, double v, const char *file, afsim_error *err);
afsim_status h5u_attr_int64(hid_t loc, const char *name, long long v, const char *file, afsim_error *err);
/* Variable-length UTF-8 string attribute. */
afsim_status h5u_attr_string(hid_t loc, const char *name, const char *v, const char *file, afsim_error *err);

/* Every key of cfg by its dotted name (numbers as double or int64, the rest as strings),
 * "afsim_version", and config_text (if not NULL) as "config". */
afsim_status h5u_config_attrs(hid_t loc, const afsim_config *cfg, const char *config_text, const char *file,
                              afsim_error *err);

/* Check the global heap objects that variable-length string attribute a refers to before
 * HDF5 reads them (HDF5 1.10 trusts their sizes: a flipped byte there crashes H5HG_read):
 * AFSIM_ERR_INPUT "FILE: corrupt file: attribute NAME: global heap collection at ADDR:
 * WHAT" if the collection is not as HDF5 writes it. h5u_read_attr_string* call it. */
afsim_status h5u_check_vlen_attr(hid_t a, const char *name, const char *file, afsim_error *err);

/* Read a string attribute (fixed or variable length) into buf (truncated to len - 1);
 * AFSIM_ERR_INPUT if absent or not a string. */
afsim_status h5u_read_attr_string(hid_t loc, const char *name, char *buf, size_t len, const char *file,
                                  afsim_error *err);
/* Read a string attribute of any length into a malloc'ed buffer (caller frees). */
afsim_status h5u_read_attr_string_alloc(hid_t loc, const char *name, char **out, const char *file,
                                        afsim_error *err);
/* Read a numeric scalar attribute as a double; AFSIM_ERR_INPUT if absent or not numeric. */
afsim_status h5u_read_attr_double(hid_t loc, const char *name, double *v, const char *file, afsim_error *err);

#endif
