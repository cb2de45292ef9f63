/* libFuzzer target: the run-file reader and the read-only part of --resume. The input is
 * an HDF5 file; everything a reader can read is read (times, grid, fields, series,
 * section, every string attribute of every object, checkpoint). Nothing may crash, hang
 * or read past a buffer. */
#include <hdf5.h>
#include <stdint.h>
#include <stdlib.h>

#include "afsim/io.h"
#include "fuzz_common.h"
#include "exam_runfile.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  exam_run_file(fuzz_file(data, size, ".h5"));
  H5Eclear2(H5E_DEFAULT);
  return 0;
}
