/* libFuzzer target: the run-file reader and the read-only part of --resume. The input is
 * an HDF5 file; everything a reader can read is read (times, grid, fields, series,
 * section, every string attribute of every object, checkpoint). Nothing may crash, hang
 * or read past a buffer. */
#include <hdf5.h>
#include <stdint.h>
#include <stdlib.h>

#include "afsim/io.h"
#include "fuzz_common.h"
#include "io/h5util.h"

/* Every string attribute of every object read as afsim reads strings (the global heap
 * collection checked first: afsim_h5_check_strings). */
static void read_all_strings(const char *path) {
  afsim_error e;
  afsim_h5_check_strings(path, &e);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_file(data, size, ".h5");
  afsim_error err;
  afsim_runreader *r;
  if (afsim_runreader_open(&r, path, &err) == AFSIM_OK) {
    long nt = afsim_runreader_nt(r);
    size_t np = afsim_runreader_npoints(r);
    int nx, ny;
    afsim_runreader_shape(r, &nx, &ny);
    if (nt < 100000 && np < 100000 && (size_t)nt * np < 10000000) {
      double *t = malloc(((size_t)nt + 1) * sizeof(double)), *x = malloc(((size_t)nx + 1) * sizeof(double));
      double *y = malloc(((size_t)ny + 1) * sizeof(double)), *f = malloc(((size_t)nt * np + 1) * sizeof(double));
      if (t && x && y && f) {
        afsim_runreader_times(r, t, &err);
        afsim_runreader_grid(r, x, y, &err);
        afsim_runreader_fields(r, "A", 0, nt, f, &err);
        if (np) afsim_runreader_series(r, "I", np - 1, t, &err);
        if (nt) afsim_runreader_section(r, "A", 0, 0, 1, nt, f, &err);
        char buf[128];
        afsim_runreader_attr_string(r, "status", buf, sizeof buf, &err);
        afsim_checkpoint ck = {0};
        if (afsim_runreader_checkpoint(r, &ck, &err) == AFSIM_OK && ck.len < 10000000) {
          ck.u = malloc((ck.len + 1) * sizeof(double));
          if (ck.u) afsim_runreader_checkpoint(r, &ck, &err);
          free(ck.u);
        }
      }
      free(t);
      free(x);
      free(y);
      free(f);
    }
    afsim_runreader_close(r);
  }
  afsim_runfile *rf = NULL;
  afsim_config cfg;
  afsim_checkpoint ck = {0};
  (void)afsim_runfile_reopen(&rf, path, &cfg, &ck, &err); /* ck.u NULL: reads only */
  read_all_strings(path);
  H5Eclear2(H5E_DEFAULT);
  return 0;
}
