/* Run files: write, read back bitwise, attributes, resume (append after the checkpoint,
 * truncate what came after it), a writer killed with SIGKILL (its .part file is
 * readable and resumable), the 2D layout, rejection of files that are not runs, and
 * flat memory over many samples. */
#include <hdf5.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "afsim/config.h"
#include "afsim/io.h"
#include "afsim/plot.h"
#include "afsim/run.h"
#include "testutil.h"

#ifdef __SANITIZE_ADDRESS__
/* HDF5 allocates and frees a buffer for every chunk it passes through a filter (the
 * sample datasets' Fletcher-32 checksum); ASan's default quarantine of 256 MB keeps those
 * resident, which the flat-memory check below would take for growth. A 1 MB quarantine
 * still catches a use after free of recent blocks. */
const char *__asan_default_options(void);
const char *__asan_default_options(void) { return "quarantine_size_mb=1"; }
#endif


#define STATE_LEN 34

static int exists(const char *p) {
  struct stat sb;
  return stat(p, &sb) == 0;
}

/* Sample k of A and I at n points: values that differ in every bit pattern. */
static void sample(int k, size_t n, double *A, double *Iv) {
  for (size_t j = 0; j < n; j++) {
    A[j] = 1 + sin(0.1 * k + 0.37 * (double)j) / 3;
    Iv[j] = 1.0 / (1 + k + (double)j) + 1e-17 * k;
  }
}

static double sample_time(int k) { return 0.1 * k + 1e-15; }

static void state(int k, double *u) {
  for (int i = 0; i < STATE_LEN; i++) u[i] = k * 1000 + i + 0.5;
}

static afsim_status append_samples(afsim_runfile *rf, int from, int to, size_t n, afsim_error *err) {
  double A[4096], Iv[4096];
  for (int k = from; k < to; k++) {
    sample(k, n, A, Iv);
    afsim_status st = afsim_runfile_append(rf, sample_time(k), A, Iv, err);
    if (st != AFSIM_OK) return st;
  }
  return AFSIM_OK;
}

static afsim_status checkpoint(afsim_runfile *rf, int k, long count, afsim_error *err) {
  double u[STATE_LEN];
  state(k, u);
  afsim_checkpoint ck = {STATE_LEN, u, sample_time(k), 10LL * k, count, 0.01 * k, 0};
  return afsim_runfile_checkpoint(rf, &ck, err);
}

/* The file at path holds exactly samples 0..nt-1 of sample(), bitwise. */
static int holds_samples(const char *path, long nt, size_t n) {
  afsim_error err;
  afsim_runreader *r;
  if (afsim_runreader_open(&r, path, &err) != AFSIM_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return 0;
  }
  int ok = afsim_runreader_nt(r) == nt && afsim_runreader_npoints(r) == n;
  double *t = malloc((size_t)(nt ? nt : 1) * sizeof *t), *A = malloc(nt * n * sizeof *A + 8),
         *Iv = malloc(nt * n * sizeof *Iv + 8), *eA = malloc(n * sizeof *eA), *eI = malloc(n * sizeof *eI);
  ok = ok && afsim_runreader_times(r, t, &err) == AFSIM_OK;
  ok = ok && afsim_runreader_fields(r, "A", 0, nt, A, &err) == AFSIM_OK;
  ok = ok && afsim_runreader_fields(r, "I", 0, nt, Iv, &err) == AFSIM_OK;
  for (long k = 0; ok && k < nt; k++) {
    sample((int)k, n, eA, eI);
    double tk = sample_time((int)k);
    ok = memcmp(&t[k], &tk, sizeof tk) == 0 && memcmp(A + k * n, eA, n * sizeof *eA) == 0 &&
         memcmp(Iv + k * n, eI, n * sizeof *eI) == 0;
  }
  free(t);
  free(A);
  free(Iv);
  free(eA);
  free(eI);
  afsim_runreader_close(r);
  return ok;
}

static long resident_kib(void) {
  long pages = 0, rss = 0;
  FILE *f = fopen("/proc/self/statm", "r");
  if (!f) return -1;
  if (fscanf(f, "%ld %ld", &pages, &rss) != 2) rss = -1;
  fclose(f);
  return rss * (sysconf(_SC_PAGESIZE) / 1024);
}

static void grid(const afsim_config *cfg, double *x) {
  for (int j = 0; j < cfg->domain.N; j++) x[j] = j * cfg->domain.L / cfg->domain.N;
}

/* A refining run's checkpoint (domain.refine = auto, the default of cfg): a state on a
 * grid coarser than the finest stores only its `used` values; the rest read back as zeros,
 * also after a shorter state overwrote a longer one in the same slot; the file holds only
 * the chunks written; /checkpoint/used is covered by the checksum that --resume checks. */
#define BIG_LEN 400000 /* 3.2 MB a slot: four chunks of 1 MiB */
static void check_partial_checkpoints(const char *dir, const afsim_config *cfg, const char *ini, const double *x) {
  char path[600];
  afsim_error err;
  snprintf(path, sizeof path, "%s/partial.h5", dir);
  double *u = malloc(BIG_LEN * sizeof *u), *back = malloc(BIG_LEN * sizeof *back);
  CHECK(u && back);
  if (!u || !back) return;
  afsim_runfile *rf;
  CHECK(afsim_runfile_create(&rf, path, cfg, ini, x, NULL, BIG_LEN, &err) == AFSIM_OK);
  /* slot 0: 1000 of 400000 values (the tail of u is not zero: it must not be stored) */
  for (size_t i = 0; i < BIG_LEN; i++) u[i] = i < 1000 ? 1.0 + (double)i : 7.0;
  CHECK(append_samples(rf, 0, 1, 16, &err) == AFSIM_OK);
  afsim_checkpoint ck = {.len = BIG_LEN, .u = u, .t = sample_time(0), .sample_count = 1, .h = 0.5, .used = 1000};
  CHECK_MSG(afsim_runfile_checkpoint(rf, &ck, &err) == AFSIM_OK, "%s", err.msg);
  char part[700];
  struct stat sb;
  snprintf(part, sizeof part, "%s.part", path);
  /* flushed: one chunk of 1 MiB is allocated, not the 6.4 MB of both slots */
  CHECK(stat(part, &sb) == 0);
  CHECK_MSG(sb.st_size < 2 * 1024 * 1024, "file of %lld bytes after a checkpoint of 1000 values", (long long)sb.st_size);
  /* slot 1: the whole state; then slot 0 again, shorter than slot 1 but longer than before */
  for (size_t i = 0; i < BIG_LEN; i++) u[i] = 2000.0 + (double)i;
  CHECK(append_samples(rf, 1, 2, 16, &err) == AFSIM_OK);
  ck = (afsim_checkpoint){.len = BIG_LEN, .u = u, .t = sample_time(1), .sample_count = 2, .h = 0.5, .used = 0};
  CHECK(afsim_runfile_checkpoint(rf, &ck, &err) == AFSIM_OK);
  for (size_t i = 0; i < BIG_LEN; i++) u[i] = i < 300000 ? 3000.0 + (double)i : 9.0;
  CHECK(append_samples(rf, 2, 3, 16, &err) == AFSIM_OK);
  ck = (afsim_checkpoint){.len = BIG_LEN, .u = u, .t = sample_time(2), .sample_count = 3, .h = 0.5, .used = 300000};
  CHECK(afsim_runfile_checkpoint(rf, &ck, &err) == AFSIM_OK);
  /* slot 1 again, short after the whole state: zeros over the rest */
  for (size_t i = 0; i < BIG_LEN; i++) u[i] = i < 500 ? 4000.0 + (double)i : 11.0;
  CHECK(append_samples(rf, 3, 4, 16, &err) == AFSIM_OK);
  ck = (afsim_checkpoint){.len = BIG_LEN, .u = u, .t = sample_time(3), .sample_count = 4, .h = 0.5, .used = 500};
  CHECK(afsim_runfile_checkpoint(rf, &ck, &err) == AFSIM_OK);
  char final[AFSIM_PATH_LEN];
  CHECK(afsim_runfile_close(rf, "interrupted", final, sizeof final, &err) == AFSIM_OK);

  /* the raw rows: slot 1's 500 values then zeros; slot 0's 300000 values then zeros */
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT), d = H5Dopen2(f, "checkpoint/u", H5P_DEFAULT);
  double *rows = malloc(2 * (size_t)BIG_LEN * sizeof *rows);
  CHECK(rows && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows) >= 0);
  int ok = rows != NULL;
  for (size_t i = 0; ok && i < BIG_LEN; i++) {
    ok &= rows[i] == (i < 300000 ? 3000.0 + (double)i : 0.0);
    ok &= rows[BIG_LEN + i] == (i < 500 ? 4000.0 + (double)i : 0.0);
  }
  CHECK_MSG(ok, "checkpoint rows are not the states followed by zeros");
  free(rows);
  H5Dclose(d);
  H5Fclose(f);

  /* --resume reads the active slot: 500 values, zeros after */
  afsim_config cfg2;
  afsim_checkpoint got = {.len = BIG_LEN, .u = back};
  afsim_runfile *rf2 = NULL;
  CHECK_MSG(afsim_runfile_reopen(&rf2, path, &cfg2, &got, &err) == AFSIM_OK, "%s", err.msg);
  ok = got.used == 500 && got.sample_count == 4;
  for (size_t i = 0; ok && i < BIG_LEN; i++) ok &= back[i] == (i < 500 ? 4000.0 + (double)i : 0.0);
  CHECK(ok);
  if (rf2) afsim_runfile_discard(rf2);

  /* /checkpoint/used is part of the checksum: a changed count is refused */
  f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  d = H5Dopen2(f, "checkpoint/used", H5P_DEFAULT);
  int64_t used[2] = {300000, 400};
  CHECK(H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, used) >= 0);
  H5Dclose(d);
  H5Fclose(f);
  rf2 = NULL;
  CHECK(afsim_runfile_reopen(&rf2, path, &cfg2, &got, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "checksum"));
  if (rf2) afsim_runfile_discard(rf2);
  free(u);
  free(back);
  unlink(path);
}

int main(void) {
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  char dir[400], path[600], part[700], other[700] = "/nonexistent/kymo.gif";
  snprintf(dir, sizeof dir, "%s/test_io-%ld", test_tmpdir(), (long)getpid());
  CHECK(mkdir(dir, 0755) == 0);
  afsim_error err;
  afsim_config cfg;
  afsim_config_defaults(&cfg);
  CHECK(afsim_config_set_value(&cfg, "domain.N", "16", &err) == AFSIM_OK);
  CHECK(afsim_config_set_value(&cfg, "Pe", "35", &err) == AFSIM_OK);
  CHECK(afsim_config_finalize(&cfg, &err) == AFSIM_OK);
  char *ini = afsim_config_to_ini(&cfg);
  const size_t n = 16;
  double x[16];
  grid(&cfg, x);

  /* ---- write 5 samples, checkpoints at 3 and 5 ---- */
  snprintf(path, sizeof path, "%s/run.h5", dir);
  snprintf(part, sizeof part, "%s.part", path);
  afsim_runfile *rf;
  afsim_status st = afsim_runfile_create(&rf, path, &cfg, ini, x, NULL, STATE_LEN, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  CHECK(exists(part) && !exists(path));
  CHECK(append_samples(rf, 0, 3, n, &err) == AFSIM_OK);
  CHECK(checkpoint(rf, 2, 3, &err) == AFSIM_OK);
  CHECK(append_samples(rf, 3, 5, n, &err) == AFSIM_OK);
  CHECK(checkpoint(rf, 4, 5, &err) == AFSIM_OK);
  CHECK(afsim_runfile_samples(rf) == 5);
  {
    double u[3] = {0};
    afsim_checkpoint bad = {3, u, 0, 0, 5, 0, 0};
    CHECK(afsim_runfile_checkpoint(rf, &bad, &err) == AFSIM_ERR_INPUT);
  }
  CHECK(afsim_runfile_set_attr_double(rf, "steps", 12, &err) == AFSIM_OK);
  CHECK(afsim_runfile_set_attr_double(rf, "steps", 123, &err) == AFSIM_OK);
  CHECK(afsim_runfile_set_attr_string(rf, "note", "first leg", &err) == AFSIM_OK);
  char final[AFSIM_PATH_LEN];
  st = afsim_runfile_close(rf, "complete", final, sizeof final, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  CHECK(strcmp(final, path) == 0 && exists(path) && !exists(part));

  /* ---- read everything back ---- */
  CHECK(holds_samples(path, 5, n));
  afsim_runreader *r;
  CHECK(afsim_runreader_open(&r, path, &err) == AFSIM_OK);
  CHECK(afsim_runreader_dim(r) == 1);
  int nx = 0, ny = 0;
  afsim_runreader_shape(r, &nx, &ny);
  CHECK(nx == 16 && ny == 1);
  double xb[16], series[5], A[5 * 16], Iv[5 * 16];
  CHECK(afsim_runreader_grid(r, xb, NULL, &err) == AFSIM_OK && memcmp(xb, x, sizeof x) == 0);
  CHECK(afsim_runreader_fields(r, "A", 0, 5, A, &err) == AFSIM_OK);
  CHECK(afsim_runreader_series(r, "A", 7, series, &err) == AFSIM_OK);
  int series_ok = 1;
  for (int k = 0; k < 5; k++) series_ok &= memcmp(&series[k], &A[k * 16 + 7], sizeof(double)) == 0;
  CHECK(series_ok);
  CHECK(afsim_runreader_fields(r, "I", 2, 3, Iv, &err) == AFSIM_OK);
  {
    double eA[16], eI[16];
    sample(2, n, eA, eI);
    CHECK(memcmp(Iv, eI, sizeof eI) == 0);
  }
  CHECK(afsim_runreader_fields(r, "A", 3, 3, A, &err) == AFSIM_ERR_INPUT);
  CHECK(afsim_runreader_fields(r, "B", 0, 1, A, &err) == AFSIM_ERR_INPUT);
  CHECK(afsim_runreader_series(r, "I", 16, series, &err) == AFSIM_ERR_INPUT);
  char text[AFSIM_MSG_LEN];
  CHECK(afsim_runreader_attr_string(r, "status", text, sizeof text, &err) == AFSIM_OK && strcmp(text, "complete") == 0);
  CHECK(afsim_runreader_attr_string(r, "afsim_version", text, sizeof text, &err) == AFSIM_OK &&
        strcmp(text, afsim_version()) == 0);
  CHECK(afsim_runreader_attr_string(r, "note", text, sizeof text, &err) == AFSIM_OK && strcmp(text, "first leg") == 0);
  CHECK(afsim_runreader_attr_string(r, "time.scheme", text, sizeof text, &err) == AFSIM_OK &&
        strcmp(text, cfg.time.scheme) == 0);
  double v = 0;
  CHECK(afsim_runreader_attr_double(r, "model.Pe", &v, &err) == AFSIM_OK && v == 35);
  CHECK(afsim_runreader_attr_double(r, "domain.N", &v, &err) == AFSIM_OK && v == 16);
  CHECK(afsim_runreader_attr_double(r, "steps", &v, &err) == AFSIM_OK && v == 123);
  CHECK(afsim_runreader_attr_double(r, "nothing", &v, &err) == AFSIM_ERR_INPUT);
  CHECK(afsim_runreader_attr_double(r, "status", &v, &err) == AFSIM_ERR_INPUT);
  char *ini_back = afsim_config_to_ini(afsim_runreader_config(r));
  CHECK(ini_back && strcmp(ini_back, ini) == 0);
  free(ini_back);
  {
    afsim_checkpoint ck = {0};
    CHECK(afsim_runreader_checkpoint(r, &ck, &err) == AFSIM_OK && ck.len == STATE_LEN);
    double u[STATE_LEN], e[STATE_LEN];
    ck.u = u;
    CHECK(afsim_runreader_checkpoint(r, &ck, &err) == AFSIM_OK);
    state(4, e);
    CHECK(memcmp(u, e, sizeof e) == 0 && ck.t == sample_time(4) && ck.step_index == 40 && ck.sample_count == 5 &&
          ck.h == 0.04);
  }
  afsim_runreader_close(r);

  /* ---- resume: first call learns the length and touches nothing ---- */
  afsim_config cfg2;
  afsim_checkpoint ck = {0};
  CHECK(afsim_runfile_reopen(&rf, path, &cfg2, &ck, &err) == AFSIM_OK && rf == NULL && ck.len == STATE_LEN);
  CHECK(exists(path) && !exists(part));
  double u[STATE_LEN];
  ck.u = u;
  st = afsim_runfile_reopen(&rf, path, &cfg2, &ck, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  CHECK(!exists(path) && exists(part));
  CHECK(cfg2.domain.N == 16 && cfg2.model.Pe == 35 && ck.sample_count == 5 && afsim_runfile_samples(rf) == 5);
  CHECK(append_samples(rf, 5, 8, n, &err) == AFSIM_OK);
  CHECK(checkpoint(rf, 7, 8, &err) == AFSIM_OK);
  CHECK(append_samples(rf, 8, 10, n, &err) == AFSIM_OK); /* after the checkpoint */
  CHECK(afsim_runfile_close(rf, "interrupted", NULL, 0, &err) == AFSIM_OK);
  CHECK(holds_samples(path, 10, n));
  /* Resuming drops the two samples written after the last checkpoint. */
  ck.u = u;
  CHECK(afsim_runfile_reopen(&rf, path, &cfg2, &ck, &err) == AFSIM_OK);
  CHECK(ck.sample_count == 8 && afsim_runfile_samples(rf) == 8 && ck.t == sample_time(7));
  CHECK(append_samples(rf, 8, 12, n, &err) == AFSIM_OK);
  CHECK(afsim_runfile_close(rf, NULL, NULL, 0, &err) == AFSIM_OK);
  CHECK(holds_samples(path, 12, n));
  CHECK(afsim_runreader_open(&r, path, &err) == AFSIM_OK);
  CHECK(afsim_runreader_attr_string(r, "status", text, sizeof text, &err) == AFSIM_OK && strcmp(text, "complete") == 0);
  CHECK(afsim_runreader_attr_double(r, "steps", &v, &err) == AFSIM_OK && v == 123); /* kept from the first leg */
  afsim_runreader_close(r);
  /* Giving up on a resumed run keeps the file, its name and its status. */
  ck.u = u;
  CHECK(afsim_runfile_reopen(&rf, path, &cfg2, &ck, &err) == AFSIM_OK && !exists(path) && exists(part));
  afsim_runfile_discard(rf);
  CHECK(exists(path) && !exists(part));
  CHECK(holds_samples(path, 12, n));
  CHECK(afsim_runreader_open(&r, path, &err) == AFSIM_OK);
  CHECK(afsim_runreader_attr_string(r, "status", text, sizeof text, &err) == AFSIM_OK && strcmp(text, "complete") == 0);
  /* Strided rows: samples 1, 4, 7, 10. */
  double rows4[4 * 16], eA[16], eI[16];
  CHECK(afsim_runreader_section(r, "A", 0, 1, 3, 4, rows4, &err) == AFSIM_OK);
  int rows_ok = 1;
  for (int k = 0; k < 4; k++) {
    sample(1 + 3 * k, n, eA, eI);
    rows_ok &= memcmp(rows4 + 16 * k, eA, sizeof eA) == 0;
  }
  CHECK(rows_ok);
  CHECK(afsim_runreader_section(r, "A", 0, 1, 3, 5, rows4, &err) == AFSIM_ERR_INPUT); /* sample 13 */
  CHECK(afsim_runreader_section(r, "A", 1, 0, 1, 1, rows4, &err) == AFSIM_ERR_INPUT); /* 1D has one row */
  afsim_runreader_close(r);

  /* Kymograph of the run; no figure from a file that is not a run. */
  char png[700];
  snprintf(png, sizeof png, "%s/kymo.png", dir);
  st = afsim_plot_kymograph(path, png, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  CHECK(exists(png));
  CHECK(afsim_plot_kymograph(path, other, &err) == AFSIM_ERR_INPUT);

  /* ---- a writer killed outright ---- */
  snprintf(path, sizeof path, "%s/killed.h5", dir);
  snprintf(part, sizeof part, "%s.part", path);
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    afsim_runfile *crf;
    afsim_error cerr;
    if (afsim_runfile_create(&crf, path, &cfg, ini, x, NULL, STATE_LEN, &cerr) != AFSIM_OK) _exit(3);
    if (append_samples(crf, 0, 4, n, &cerr) != AFSIM_OK) _exit(4);
    if (checkpoint(crf, 3, 4, &cerr) != AFSIM_OK) _exit(5);
    if (append_samples(crf, 4, 7, n, &cerr) != AFSIM_OK) _exit(6);
    raise(SIGKILL);
    _exit(7);
  }
  int wstatus = 0;
  CHECK(waitpid(pid, &wstatus, 0) == pid);
  CHECK_MSG(WIFSIGNALED(wstatus) && WTERMSIG(wstatus) == SIGKILL, "child status %d", wstatus);
  CHECK(!exists(path) && exists(part));
  st = afsim_runreader_open(&r, part, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  if (st == AFSIM_OK) {
    long nt = afsim_runreader_nt(r);
    CHECK_MSG(nt >= 4 && nt <= 7, "nt = %ld", nt);
    fprintf(stderr, "killed writer left %ld samples\n", nt);
    CHECK(afsim_runreader_attr_string(r, "status", text, sizeof text, &err) == AFSIM_OK &&
          strcmp(text, "running") == 0);
    double got[4 * 16], eA[16], eI[16];
    CHECK(afsim_runreader_fields(r, "A", 0, 4, got, &err) == AFSIM_OK);
    int ok = 1;
    for (int k = 0; k < 4; k++) {
      sample(k, n, eA, eI);
      ok &= memcmp(got + 16 * k, eA, sizeof eA) == 0;
    }
    CHECK(ok);
    afsim_runreader_close(r);
  }
  /* Resume by the final name, which does not exist: the .part file is used. */
  ck = (afsim_checkpoint){0};
  CHECK(afsim_runfile_reopen(&rf, path, &cfg2, &ck, &err) == AFSIM_OK && ck.len == STATE_LEN);
  ck.u = u;
  st = afsim_runfile_reopen(&rf, path, &cfg2, &ck, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  if (st == AFSIM_OK) {
    double e[STATE_LEN];
    state(3, e);
    CHECK(ck.sample_count == 4 && afsim_runfile_samples(rf) == 4 && memcmp(u, e, sizeof e) == 0);
    CHECK(append_samples(rf, 4, 6, n, &err) == AFSIM_OK);
    CHECK(afsim_runfile_close(rf, "complete", NULL, 0, &err) == AFSIM_OK);
    CHECK(exists(path) && !exists(part));
    CHECK(holds_samples(path, 6, n));
  }

  /* ---- a reader of a file being written (SWMR), in another process ---- */
  snprintf(path, sizeof path, "%s/live.h5", dir);
  snprintf(part, sizeof part, "%s.part", path);
  int to_child[2], to_parent[2];
  CHECK(pipe(to_child) == 0 && pipe(to_parent) == 0);
  fflush(NULL);
  pid = fork();
  if (pid == 0) {
    afsim_runfile *crf;
    afsim_error cerr;
    char go = 0;
    if (afsim_runfile_create(&crf, path, &cfg, ini, x, NULL, STATE_LEN, &cerr) != AFSIM_OK) _exit(3);
    if (append_samples(crf, 0, 6, n, &cerr) != AFSIM_OK || checkpoint(crf, 5, 6, &cerr) != AFSIM_OK) _exit(4);
    if (write(to_parent[1], "w", 1) != 1 || read(to_child[0], &go, 1) != 1) _exit(5);
    if (append_samples(crf, 6, 9, n, &cerr) != AFSIM_OK) _exit(6);
    _exit(afsim_runfile_close(crf, "complete", NULL, 0, &cerr) == AFSIM_OK ? 0 : 7);
  }
  char token = 0;
  CHECK(read(to_parent[0], &token, 1) == 1 && token == 'w');
  st = afsim_runreader_open(&r, part, &err); /* while the writer is still open */
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  if (st == AFSIM_OK) {
    CHECK(afsim_runreader_nt(r) == 6);
    afsim_runreader_close(r);
  }
  CHECK(holds_samples(part, 6, n));
  /* Nobody else may write it meanwhile: neither resume it nor start a run over it. */
  ck = (afsim_checkpoint){0};
  CHECK(afsim_runfile_reopen(&rf, path, &cfg2, &ck, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "another process"));
  ck.u = u;
  ck.len = STATE_LEN;
  CHECK(afsim_runfile_reopen(&rf, part, &cfg2, &ck, &err) == AFSIM_ERR_INPUT && rf == NULL);
  CHECK(afsim_runfile_create(&rf, path, &cfg, ini, x, NULL, STATE_LEN, &err) == AFSIM_ERR_INPUT && rf == NULL);
  CHECK(strstr(err.msg, "another process") != NULL);
  CHECK(write(to_child[1], "g", 1) == 1);
  CHECK(waitpid(pid, &wstatus, 0) == pid && WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0);
  CHECK(holds_samples(path, 9, n) && !exists(part));
  close(to_child[0]);
  close(to_child[1]);
  close(to_parent[0]);
  close(to_parent[1]);

  /* ---- 2D layout ---- */
  afsim_config c2;
  afsim_config_defaults(&c2);
  CHECK(afsim_config_set_value(&c2, "domain.dim", "2", &err) == AFSIM_OK);
  CHECK(afsim_config_set_value(&c2, "domain.Nx", "8", &err) == AFSIM_OK);
  CHECK(afsim_config_set_value(&c2, "domain.Ny", "10", &err) == AFSIM_OK);
  CHECK(afsim_config_finalize(&c2, &err) == AFSIM_OK);
  double x2[8], y2[10];
  for (int i = 0; i < 8; i++) x2[i] = i;
  for (int j = 0; j < 10; j++) y2[j] = 100 + j;
  snprintf(path, sizeof path, "%s/two.h5", dir);
  st = afsim_runfile_create(&rf, path, &c2, NULL, x2, y2, 4, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  double F[80], G[80];
  for (int k = 0; k < 3; k++) {
    for (int p = 0; p < 80; p++) F[p] = k * 1000 + p, G[p] = -F[p];
    CHECK(afsim_runfile_append(rf, k, F, G, &err) == AFSIM_OK);
  }
  CHECK(afsim_runfile_close(rf, "complete", NULL, 0, &err) == AFSIM_OK);
  {
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = H5Dopen2(f, "A", H5P_DEFAULT), s = H5Dget_space(d);
    hsize_t dims[3] = {0};
    CHECK(H5Sget_simple_extent_ndims(s) == 3 && H5Sget_simple_extent_dims(s, dims, NULL) == 3);
    CHECK(dims[0] == 3 && dims[1] == 10 && dims[2] == 8); /* [nt][Ny][Nx], x fastest */
    H5Sclose(s);
    H5Dclose(d);
    CHECK(H5Lexists(f, "y", H5P_DEFAULT) > 0);
    H5Fclose(f);
  }
  CHECK(afsim_runreader_open(&r, path, &err) == AFSIM_OK);
  afsim_runreader_shape(r, &nx, &ny);
  CHECK(afsim_runreader_dim(r) == 2 && nx == 8 && ny == 10 && afsim_runreader_npoints(r) == 80 &&
        afsim_runreader_nt(r) == 3);
  double xr[8], yr[10], col[3];
  CHECK(afsim_runreader_grid(r, xr, yr, &err) == AFSIM_OK && memcmp(xr, x2, sizeof x2) == 0 &&
        memcmp(yr, y2, sizeof y2) == 0);
  CHECK(afsim_runreader_series(r, "I", 3 * 8 + 5, col, &err) == AFSIM_OK);
  CHECK(col[0] == -(3 * 8 + 5) && col[2] == -(2000 + 3 * 8 + 5));
  CHECK(afsim_runreader_fields(r, "A", 1, 1, F, &err) == AFSIM_OK && F[0] == 1000 && F[79] == 1079);
  CHECK(afsim_runreader_config(r)->domain.dim == 2 && afsim_runreader_config(r)->domain.Ny == 10);
  CHECK(afsim_runreader_section(r, "A", 7, 0, 2, 2, F, &err) == AFSIM_OK);
  CHECK(F[0] == 7 * 8 && F[7] == 7 * 8 + 7 && F[8] == 2000 + 7 * 8 && F[15] == 2000 + 7 * 8 + 7);
  afsim_runreader_close(r);
  snprintf(png, sizeof png, "%s/kymo2d.svg", dir);
  st = afsim_plot_kymograph(path, png, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  CHECK(exists(png));

  /* ---- files that are not runs ---- */
  snprintf(path, sizeof path, "%s/result.h5", dir);
  afsim_h5out *o;
  CHECK(afsim_h5out_create(&o, path, &cfg, ini, &err) == AFSIM_OK && afsim_h5out_close(o, &err) == AFSIM_OK);
  CHECK(afsim_runreader_open(&r, path, &err) == AFSIM_ERR_INPUT && r == NULL);
  CHECK_MSG(strstr(err.msg, "not an afsim run file (no /t dataset)") != NULL, "%s", err.msg);
  snprintf(png, sizeof png, "%s/nokymo.png", dir);
  CHECK(afsim_plot_kymograph(path, png, &err) == AFSIM_ERR_INPUT && !exists(png));
  snprintf(other, sizeof other, "%s/plain.h5", dir);
  hid_t f = H5Fcreate(other, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  CHECK(afsim_runreader_open(&r, other, &err) == AFSIM_ERR_INPUT);
  CHECK(strstr(err.msg, "afsim_version") != NULL);
  snprintf(other, sizeof other, "%s/text.h5", dir);
  FILE *tf = fopen(other, "w");
  fputs("not hdf5\n", tf);
  fclose(tf);
  CHECK(afsim_runreader_open(&r, other, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "not an HDF5 file"));
  snprintf(other, sizeof other, "%s/missing.h5", dir);
  CHECK(afsim_runreader_open(&r, other, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "missing.h5"));
  ck = (afsim_checkpoint){0};
  CHECK(afsim_runfile_reopen(&rf, other, &cfg2, &ck, &err) == AFSIM_ERR_INPUT);
  /* A run without a checkpoint cannot be resumed. */
  snprintf(path, sizeof path, "%s/nock.h5", dir);
  CHECK(afsim_runfile_create(&rf, path, &cfg, ini, x, NULL, STATE_LEN, &err) == AFSIM_OK);
  CHECK(append_samples(rf, 0, 2, n, &err) == AFSIM_OK);
  CHECK(afsim_runfile_close(rf, "complete", NULL, 0, &err) == AFSIM_OK);
  ck = (afsim_checkpoint){0};
  CHECK(afsim_runfile_reopen(&rf, path, &cfg2, &ck, &err) == AFSIM_ERR_INPUT && strstr(err.msg, "checkpoint"));
  CHECK(exists(path));

  /* ---- unwritable place: nothing left behind ---- */
  snprintf(path, sizeof path, "%s/missing/run.h5", dir);
  CHECK(afsim_runfile_create(&rf, path, &cfg, ini, x, NULL, STATE_LEN, &err) == AFSIM_ERR_INPUT && rf == NULL);
  CHECK(strstr(err.msg, "missing/run.h5.part") != NULL);
  /* discard removes the .part */
  snprintf(path, sizeof path, "%s/discarded.h5", dir);
  snprintf(part, sizeof part, "%s.part", path);
  CHECK(afsim_runfile_create(&rf, path, &cfg, ini, x, NULL, STATE_LEN, &err) == AFSIM_OK);
  afsim_runfile_discard(rf);
  CHECK(!exists(part) && !exists(path));

  /* ---- memory stays flat over 20000 samples of 128 points (41 MB of data) ---- */
  afsim_config cbig = cfg;
  CHECK(afsim_config_set_value(&cbig, "domain.N", "128", &err) == AFSIM_OK);
#ifdef __SANITIZE_ADDRESS__
  /* ASan's quarantine keeps the buffers zlib frees at every compressed chunk resident
   * (up to 256 MB): measure the uncompressed writer there, the default one elsewhere (the
   * Fletcher-32 filter's chunk buffers too: __asan_default_options below) */
  CHECK(afsim_config_set_value(&cbig, "output.compress", "0", &err) == AFSIM_OK);
#endif
  CHECK(afsim_config_finalize(&cbig, &err) == AFSIM_OK);
  double xbig[128];
  grid(&cbig, xbig);
  snprintf(path, sizeof path, "%s/long.h5", dir);
  CHECK(afsim_runfile_create(&rf, path, &cbig, NULL, xbig, NULL, STATE_LEN, &err) == AFSIM_OK);
  CHECK(append_samples(rf, 0, 500, 128, &err) == AFSIM_OK);
  long rss0 = resident_kib();
  CHECK(append_samples(rf, 500, 20000, 128, &err) == AFSIM_OK);
  long rss1 = resident_kib();
  CHECK(afsim_runfile_close(rf, "complete", NULL, 0, &err) == AFSIM_OK);
  CHECK_MSG(rss1 - rss0 < 20 * 1024, "RSS grew by %ld KiB", rss1 - rss0);
  printf("RSS growth over 19500 appends of 128 points: %ld KiB\n", rss1 - rss0);
  CHECK(afsim_runreader_open(&r, path, &err) == AFSIM_OK);
  CHECK(afsim_runreader_nt(r) == 20000);
  double *longseries = malloc(20000 * sizeof *longseries);
  CHECK(afsim_runreader_series(r, "A", 100, longseries, &err) == AFSIM_OK);
  {
    double eA[128], eI[128];
    sample(19999, 128, eA, eI);
    CHECK(longseries[19999] == eA[100]);
  }
  free(longseries);
  afsim_runreader_close(r);
  snprintf(png, sizeof png, "%s/kymolong.png", dir);
  st = afsim_plot_kymograph(path, png, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  CHECK(exists(png));

  check_partial_checkpoints(dir, &cfg, ini, x);
  free(ini);
  if (test_failed_count == 0) {
    const char *names[] = {"run.h5",   "killed.h5", "two.h5",     "result.h5",    "plain.h5", "text.h5",
                           "nock.h5",  "long.h5",   "kymo.png",   "kymo2d.svg",   "live.h5",  "kymolong.png"};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
      snprintf(path, sizeof path, "%s/%s", dir, names[i]);
      unlink(path);
    }
    rmdir(dir);
  }
  return TEST_SUMMARY();
}
