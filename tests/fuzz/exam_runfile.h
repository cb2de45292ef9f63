/* What the corrupted-file test (tests/test_corrupt_files.c) and the run-file fuzz target
 * (tests/fuzz/fuzz_runfile.c) do with each damaged file: read everything a reader can
 * (times, grid, both fields, a series, a section, the status, the checkpoint), the
 * read-only part of --resume, and every string attribute of every object. Nothing may
 * crash, hang or read past a buffer. 0: everything read, 1: something refused. */
#ifndef AFSIM_TESTS_EXAM_RUNFILE_H
#define AFSIM_TESTS_EXAM_RUNFILE_H

#include <stdlib.h>

#include "afsim/io.h"

/* Files claiming more than this many values are opened but not read (the fuzzer's inputs
 * may claim any size). */
#define EXAM_MAX_VALUES 10000000

static int exam_read_samples(afsim_runreader *r, afsim_error *err) {
  long nt = afsim_runreader_nt(r);
  size_t np = afsim_runreader_npoints(r);
  int nx, ny, refused = 0;
  afsim_runreader_shape(r, &nx, &ny);
  if (nt < 0 || (double)nt * (double)np > EXAM_MAX_VALUES || nx < 0 || ny < 0 || np > EXAM_MAX_VALUES) return 1;
  double *t = malloc(((size_t)nt + 1) * sizeof(double)), *x = malloc(((size_t)nx + 1) * sizeof(double));
  double *y = malloc(((size_t)ny + 1) * sizeof(double)), *f = malloc(((size_t)nt * np + 1) * sizeof(double));
  if (t && x && y && f) {
    refused |= afsim_runreader_times(r, t, err) != AFSIM_OK;
    refused |= afsim_runreader_grid(r, x, y, err) != AFSIM_OK;
    refused |= afsim_runreader_fields(r, "A", 0, nt, f, err) != AFSIM_OK;
    refused |= afsim_runreader_fields(r, "I", 0, nt, f, err) != AFSIM_OK;
    if (np > 0) refused |= afsim_runreader_series(r, "A", np - 1, t, err) != AFSIM_OK;
    if (nt > 0) refused |= afsim_runreader_section(r, "I", 0, 0, 1, nt, f, err) != AFSIM_OK;
    char buf[256];
    afsim_runreader_attr_string(r, "status", buf, sizeof buf, err);
    afsim_checkpoint ck = {0};
    if (afsim_runreader_checkpoint(r, &ck, err) == AFSIM_OK && ck.len < EXAM_MAX_VALUES) {
      ck.u = malloc((ck.len + 1) * sizeof(double));
      if (ck.u) refused |= afsim_runreader_checkpoint(r, &ck, err) != AFSIM_OK;
      free(ck.u);
    }
  }
  free(t);
  free(x);
  free(y);
  free(f);
  return refused;
}

static int exam_run_file(const char *path) {
  afsim_error err;
  afsim_runreader *r;
  int refused = 1;
  if (afsim_runreader_open(&r, path, &err) == AFSIM_OK) {
    refused = exam_read_samples(r, &err);
    afsim_runreader_close(r);
  }
  afsim_runfile *rf = NULL;
  afsim_config cfg;
  afsim_checkpoint ck = {0};
  if (afsim_runfile_reopen(&rf, path, &cfg, &ck, &err) != AFSIM_OK) refused = 1; /* ck.u NULL: reads only */
  if (afsim_h5_check_strings(path, &err) != AFSIM_OK) refused = 1;
  return refused;
}

#endif
