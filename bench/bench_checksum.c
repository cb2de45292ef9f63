/* Write cost of the Fletcher-32 checksum on the sample datasets of a run file (issue #11,
 * docs/performance.md "Reliability"). One afsim run writes a real file (with checksums, as
 * every run now does); its /A and /I are read back and written again, sample by sample
 * as the writer appends them, into two files of the run file's layout (chunks of one
 * sample with shuffle + deflate 1, the default output.compress = 1; and, with --plain,
 * ~512 KiB chunks without compression, output.compress = 0): once with and once without
 * the checksum filter. Prints the run's time, each write time and their ratio.
 * usage: bench_checksum [--plain] [N] [T]   (defaults: N = 512, T = 200, every 0.1) */
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/config.h"
#include "afsim/io.h"
#include "afsim/run.h"

static double write_copy(const char *path, const double *fa, const double *fi, long nt, size_t np, hsize_t rows,
                         int level, int checksum) {
  double t0 = afsim_wall_time();
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  hsize_t dims[2] = {0, np}, maxdims[2] = {H5S_UNLIMITED, np}, chunk[2] = {rows, np};
  hid_t d[2];
  for (int k = 0; k < 2; k++) {
    hid_t space = H5Screate_simple(2, dims, maxdims), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, chunk);
    if (level > 0) H5Pset_shuffle(dcpl), H5Pset_deflate(dcpl, (unsigned)level);
    if (checksum) H5Pset_fletcher32(dcpl);
    d[k] = H5Dcreate2(f, k ? "I" : "A", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Pclose(dcpl);
    H5Sclose(space);
  }
  H5Fstart_swmr_write(f);
  hsize_t one[2] = {1, np};
  hid_t ms = H5Screate_simple(2, one, NULL);
  for (long s = 0; s < nt; s++)
    for (int k = 0; k < 2; k++) {
      hsize_t ext[2] = {(hsize_t)s + 1, np}, start[2] = {(hsize_t)s, 0};
      H5Dset_extent(d[k], ext);
      hid_t fs = H5Dget_space(d[k]);
      H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, one, NULL);
      H5Dwrite(d[k], H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, (k ? fi : fa) + (size_t)s * np);
      H5Sclose(fs);
    }
  H5Sclose(ms);
  H5Dclose(d[0]);
  H5Dclose(d[1]);
  H5Fclose(f);
  H5Pclose(fapl);
  return afsim_wall_time() - t0;
}

int main(int argc, char **argv) {
  int plain = argc > 1 && strcmp(argv[1], "--plain") == 0;
  int a0 = plain ? 2 : 1;
  int N = argc > a0 ? atoi(argv[a0]) : 512;
  double T = argc > a0 + 1 ? atof(argv[a0 + 1]) : 200;
  char sets[4][64];
  snprintf(sets[0], sizeof sets[0], "domain.N=%d", N);
  snprintf(sets[1], sizeof sets[1], "time.T=%g", T);
  snprintf(sets[2], sizeof sets[2], "output.compress=%d", plain ? 0 : 1);
  snprintf(sets[3], sizeof sets[3], "output.every=0.1");
  afsim_config cfg;
  afsim_error err;
  afsim_config_defaults(&cfg);
  const char *more[] = {"model.Pe=18", "model.beta=3", "domain.L=150", "domain.refine=off", "init.type=gauss"};
  for (int i = 0; i < 4; i++)
    if (afsim_config_set(&cfg, sets[i], &err) != AFSIM_OK) return fprintf(stderr, "%s\n", err.msg), 2;
  for (size_t i = 0; i < sizeof more / sizeof *more; i++)
    if (afsim_config_set(&cfg, more[i], &err) != AFSIM_OK) return fprintf(stderr, "%s\n", err.msg), 2;
  if (afsim_config_finalize(&cfg, &err) != AFSIM_OK) return fprintf(stderr, "%s\n", err.msg), 2;
  const char *run = "bench_checksum_run.h5";
  afsim_run_opts opts = {.output = run};
  afsim_run_result res;
  double t0 = afsim_wall_time();
  if (afsim_simulate(&cfg, &opts, &res, &err) != AFSIM_OK) return fprintf(stderr, "%s\n", err.msg), 1;
  double t_run = afsim_wall_time() - t0;
  afsim_runreader *r;
  if (afsim_runreader_open(&r, run, &err) != AFSIM_OK) return fprintf(stderr, "%s\n", err.msg), 1;
  long nt = afsim_runreader_nt(r);
  size_t np = afsim_runreader_npoints(r);
  double *fa = malloc((size_t)nt * np * sizeof(double)), *fi = malloc((size_t)nt * np * sizeof(double));
  if (!fa || !fi || afsim_runreader_fields(r, "A", 0, nt, fa, &err) != AFSIM_OK ||
      afsim_runreader_fields(r, "I", 0, nt, fi, &err) != AFSIM_OK)
    return fprintf(stderr, "%s\n", err.msg), 1;
  afsim_runreader_close(r);
  /* the run file's chunk rows: one sample compressed, else ~512 KiB of whole samples */
  hsize_t rows = plain ? (hsize_t)(512 * 1024 / (np * sizeof(double))) : 1;
  if (rows < 1) rows = 1;
  int level = plain ? 0 : 1;
  /* each once, alternating, after one unmeasured warm-up of each */
  write_copy("bench_checksum_off.h5", fa, fi, nt, np, rows, level, 0);
  write_copy("bench_checksum_on.h5", fa, fi, nt, np, rows, level, 1);
  double off = write_copy("bench_checksum_off.h5", fa, fi, nt, np, rows, level, 0);
  double on = write_copy("bench_checksum_on.h5", fa, fi, nt, np, rows, level, 1);
  printf("run N = %d, T = %g, %ld samples of %zu points, %s: afsim run %.3f s\n", N, T, nt, np,
         plain ? "output.compress = 0" : "output.compress = 1", t_run);
  printf("writing /A and /I as a run does: without checksum %.3f s, with Fletcher-32 %.3f s: ratio %.3f; "
         "the checksum adds %.3f s = %.1f %% of the run's time\n",
         off, on, on / off, on - off, 100.0 * (on - off) / t_run);
  free(fa);
  free(fi);
  remove(run);
  remove("bench_checksum_off.h5");
  remove("bench_checksum_on.h5");
  return 0;
}
