/* Corrupted run files never crash, hang or fool a reader or a resume (issue #11):
 *   - truncations of a small run file at every 512 bytes, and 256 single-byte flips
 *     spread over it: each case runs in a child process with a time limit; reading
 *     everything (times, grid, fields, series, sections, checkpoint) and the read-only
 *     part of --resume must return (either status), never crash (a signal) or hang
 *     (SIGALRM);
 *   - a flipped bit in any byte of the active checkpoint slot (state, time, step, sample
 *     count, step size): --resume refuses it as bad input naming the inconsistency, and
 *     the file keeps its bytes;
 *   - /x with another length than /A (the heap overflow of afsim_runreader_grid): bad
 *     input, naming /x;
 *   - a checkpoint whose time does not match its sample in /t (the file written without
 *     a checksum, as older files are): refused by the cross-check alone;
 *   - a flipped byte in a chunk of /A, /I or /t: "corrupt data in /A ..." (their
 *     Fletcher-32 checksums), bad input.
 * Flips inside HDF5's global heap (variable-length strings) are included: afsim checks a
 * collection before HDF5 reads it (h5u_check_vlen_attr). */
#include <hdf5.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "afsim/config.h"
#include "afsim/io.h"
#include "afsim/run.h"
#include "io/h5util.h"
#include "testutil.h"
#include "fuzz/exam_runfile.h"

#define CASE_SECONDS 10 /* per case; a healthy case takes milliseconds */

static char *slurp(const char *path, long *n) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  *n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)*n + 1);
  if (b && fread(b, 1, (size_t)*n, f) != (size_t)*n) {
    free(b);
    b = NULL;
  }
  fclose(f);
  return b;
}

static int spit(const char *path, const char *b, long n) {
  FILE *f = fopen(path, "wb");
  if (!f) return 0;
  int ok = fwrite(b, 1, (size_t)n, f) == (size_t)n;
  return fclose(f) == 0 && ok;
}

static afsim_status make_run(const char *path, afsim_error *err) {
  afsim_config cfg;
  afsim_config_defaults(&cfg);
  /* a small fixed grid: the file's bytes are what is tested, not the field */
  const char *sets[] = {"domain.N=16", "domain.refine=off", "time.scheme=etdrk4", "time.dt=0.01", "time.T=1",
                        "output.every=0.05"};
  for (size_t i = 0; i < sizeof sets / sizeof *sets; i++)
    if (afsim_config_set(&cfg, sets[i], err) != AFSIM_OK) return err->status;
  afsim_status st = afsim_config_finalize(&cfg, err);
  if (st != AFSIM_OK) return st;
  afsim_run_opts opts = {.output = path};
  afsim_run_result res;
  return afsim_simulate(&cfg, &opts, &res, err);
}

typedef struct tally {
  int cases, opened, refused, crashed, hung;
  double worst_s;
} tally;

/* exam_run_file(path) (tests/fuzz/exam_runfile.h, shared with the fuzz target) in a child
 * process with a time limit. */
static void run_case(const char *path, tally *t) {
  struct timespec a, b;
  clock_gettime(CLOCK_MONOTONIC, &a);
  fflush(NULL);
  pid_t pid = fork();
  if (pid == 0) {
    alarm(CASE_SECONDS);
    _exit(exam_run_file(path));
  }
  int ws = 0;
  waitpid(pid, &ws, 0);
  clock_gettime(CLOCK_MONOTONIC, &b);
  double s = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
  if (s > t->worst_s) t->worst_s = s;
  t->cases++;
  if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0) t->opened++;
  else if (WIFEXITED(ws) && WEXITSTATUS(ws) == 1) t->refused++;
  else if (WIFSIGNALED(ws) && WTERMSIG(ws) == SIGALRM) {
    t->hung++;
    fprintf(stderr, "  hang: %s\n", path);
  } else {
    t->crashed++;
    fprintf(stderr, "  crash (%s): %s\n", WIFSIGNALED(ws) ? strsignal(WTERMSIG(ws)) : "exit code", path);
  }
}

static uint64_t le64(const char *p) {
  uint64_t v = 0;
  for (int b = 7; b >= 0; b--) v = v << 8 | (unsigned char)p[b];
  return v;
}

/* run_case on a flipped copy; a crash or hang keeps the file under the test directory. */
static void flip_case(const char *path, const char *copy, long n, long at, int bit, tally *t) {
  int before = t->crashed + t->hung;
  run_case(path, t);
  if (t->crashed + t->hung > before) {
    char keep[700];
    snprintf(keep, sizeof keep, "%s/crash-%ld-%d.h5", test_tmpdir(), at, bit);
    fprintf(stderr, "  (byte %ld, bit %d: kept as %s)\n", at, bit, keep);
    spit(keep, copy, n);
  }
}

/* File offset and byte length of row `slot` of checkpoint dataset name (contiguous storage). */
static int slot_bytes(const char *path, const char *name, int slot, long *off, long *len) {
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return 0;
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  hid_t s = H5Dget_space(d), ty = H5Dget_type(d);
  hsize_t dims[2] = {0, 1};
  int rank = H5Sget_simple_extent_dims(s, dims, NULL);
  haddr_t base = H5Dget_offset(d);
  size_t es = H5Tget_size(ty);
  long row = (long)(rank == 2 ? dims[1] : 1) * (long)es;
  *off = (long)base + slot * row;
  *len = row;
  H5Tclose(ty);
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return base != HADDR_UNDEF;
}

static int active_slot(const char *path) {
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, "checkpoint/active", H5P_DEFAULT);
  int64_t a = -1;
  H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &a);
  H5Dclose(d);
  H5Fclose(f);
  return (int)a;
}

static int same_bytes(const char *path, const char *b, long n) {
  long m;
  char *c = slurp(path, &m);
  int same = c && m == n && memcmp(b, c, (size_t)n) == 0;
  free(c);
  return same;
}

int main(int argc, char **argv) {
  const char *source_dir = argc > 1 ? argv[1] : ".";
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  /* debugging aid: examine one kept file in this process (AFSIM_CORRUPT_EXAM=FILE) */
  if (getenv("AFSIM_CORRUPT_EXAM")) return exam_run_file(getenv("AFSIM_CORRUPT_EXAM"));
  char dir[512], good[600], bad[600];
  snprintf(dir, sizeof dir, "%s/test_corrupt-%ld", test_tmpdir(), (long)getpid());
  mkdir(dir, 0777);
  snprintf(good, sizeof good, "%s/good.h5", dir);
  snprintf(bad, sizeof bad, "%s/bad.h5", dir);
  afsim_error err;
  afsim_status st = make_run(good, &err);
  CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
  long n = 0;
  char *orig = slurp(good, &n);
  CHECK(orig && n > 4096);
  if (!orig) return TEST_SUMMARY();
  CHECK(exam_run_file(good) == 0); /* the intact file reads and resumes */

  /* 1. truncations at every 512 bytes */
  tally tr = {0};
  for (long k = 0; k < n; k += 512) {
    CHECK(spit(bad, orig, k));
    run_case(bad, &tr);
  }
  printf("truncations: %d cases (file %ld bytes): %d opened, %d refused, %d crashed, %d hung; slowest %.3f s\n",
         tr.cases, n, tr.opened, tr.refused, tr.crashed, tr.hung, tr.worst_s);
  CHECK(tr.crashed == 0 && tr.hung == 0);
  CHECK(tr.refused >= tr.cases - 2); /* all but (at most) the cut just past the last used byte */

  /* 2. single-byte flips spread over the whole file, the global heap collections
   * included ("GCOL": where variable-length strings such as config, status, units and
   * long_name live; HDF5 1.10 trusts the object sizes there, afsim checks them first,
   * h5u_check_vlen_attr) */
  char *copy = malloc((size_t)n);
  tally fl = {0};
  enum { FLIPS = 320 };
  for (int i = 0; i < FLIPS && copy; i++) {
    long at = (long)((double)i * (double)(n - 1) / (FLIPS - 1.0));
    memcpy(copy, orig, (size_t)n);
    copy[at] ^= (char)(1u << (i % 8));
    CHECK(spit(bad, copy, n));
    flip_case(bad, copy, n, at, i % 8, &fl);
  }
  printf("byte flips: %d cases: %d opened, %d refused, %d crashed, %d hung; slowest %.3f s\n", fl.cases, fl.opened,
         fl.refused, fl.crashed, fl.hung, fl.worst_s);
  CHECK(fl.crashed == 0 && fl.hung == 0);
  CHECK(fl.cases == FLIPS);

  /* 2b. inside every global heap collection: each byte of its header and of each object's
   * index and size fields (the low byte of the index, the two low bytes and the high byte of the
   * size: where a flip used to crash H5HG_read), and the fuzzer's input
   * that crashed it (tests/fuzz/known) */
  tally gh = {0};
  int ngcol = 0, heap_refused = 0;
  for (long k = 0; copy && k + 16 <= n; k++) {
    if (memcmp(orig + k, "GCOL", 4) != 0) continue;
    ngcol++;
    long size = (long)le64(orig + k + 8);
    if (size > n - k) size = n - k;
    long pos[2048];
    int np = 0;
    for (int b = 0; b < 16; b++) pos[np++] = k + b;
    for (long p = 16; p + 16 <= size && np + 10 <= 2048;) {
      unsigned idx = (unsigned char)orig[k + p] | (unsigned)(unsigned char)orig[k + p + 1] << 8;
      long osize = (long)le64(orig + k + p + 8);
      pos[np++] = k + p; /* object index (low byte) */
      pos[np++] = k + p + 8;  /* object size: the two low bytes ... */
      pos[np++] = k + p + 9;
      pos[np++] = k + p + 15; /* ... and the highest */
      if (idx == 0 || osize < 0 || osize > size) break;   /* the free space closes the collection */
      p += 16 + ((osize + 7) & ~7L);
    }
    for (int j = 0; j < np; j++) {
      memcpy(copy, orig, (size_t)n);
      copy[pos[j]] ^= (char)(1u << (j % 8));
      CHECK(spit(bad, copy, n));
      int before = gh.refused;
      flip_case(bad, copy, n, pos[j], j % 8, &gh);
      heap_refused += gh.refused > before;
    }
  }
  char known[1024];
  snprintf(known, sizeof known, "%s/tests/fuzz/known/hdf5-h5hg_read-overlap.h5", source_dir);
  int known_before = gh.refused;
  run_case(known, &gh);
  CHECK(gh.refused == known_before + 1); /* refused, no crash */
  printf("global heap: %d collections, %d cases (headers, object indices and sizes; the fuzzer's input): %d opened, "
         "%d refused, %d crashed, %d hung; slowest %.3f s\n",
         ngcol, gh.cases, gh.opened, gh.refused, gh.crashed, gh.hung, gh.worst_s);
  CHECK(ngcol >= 1 && gh.cases > 100);
  CHECK(gh.crashed == 0 && gh.hung == 0);
  CHECK(heap_refused > gh.cases / 4); /* most such flips are caught, not read as other strings */

  /* 3. every byte of the active checkpoint slot: refused, file untouched */
  int slot = active_slot(good);
  CHECK(slot == 0 || slot == 1);
  const char *fields[] = {"checkpoint/u", "checkpoint/t", "checkpoint/step_index", "checkpoint/sample_count",
                          "checkpoint/h"};
  int flips = 0, refused = 0, untouched = 0;
  for (size_t k = 0; k < sizeof fields / sizeof *fields && copy; k++) {
    long off, len;
    CHECK(slot_bytes(good, fields[k], slot, &off, &len));
    for (long b = 0; b < len; b++) {
      memcpy(copy, orig, (size_t)n);
      copy[off + b] ^= (char)(1u << (b % 8));
      CHECK(spit(bad, copy, n));
      afsim_runfile *rf = NULL;
      afsim_config cfg;
      afsim_checkpoint ck = {0};
      afsim_error e;
      afsim_status rs = afsim_runfile_reopen(&rf, bad, &cfg, &ck, &e);
      flips++;
      if (rs == AFSIM_ERR_INPUT && strstr(e.msg, "inconsistent checkpoint")) refused++;
      else fprintf(stderr, "  %s byte %ld accepted (%d): %s\n", fields[k], b, rs, e.msg);
      untouched += same_bytes(bad, copy, n);
    }
  }
  printf("checkpoint flips: %d, refused %d, file untouched %d\n", flips, refused, untouched);
  CHECK(flips > 100 && refused == flips && untouched == flips);

  /* ... and the whole resume (afsim_simulate) on one of them: exit-2 status, no change */
  if (copy) {
    long off, len;
    slot_bytes(good, "checkpoint/u", slot, &off, &len);
    memcpy(copy, orig, (size_t)n);
    copy[off + 3] ^= 0x10;
    spit(bad, copy, n);
    afsim_config cfg;
    afsim_runreader *r;
    CHECK(afsim_runreader_open(&r, good, &err) == AFSIM_OK);
    cfg = *afsim_runreader_config(r);
    afsim_runreader_close(r);
    cfg.time.T = 2;
    afsim_run_opts opts = {.resume = bad};
    afsim_run_result res;
    st = afsim_simulate(&cfg, &opts, &res, &err);
    CHECK_MSG(st == AFSIM_ERR_INPUT && strstr(err.msg, "checksum"), "%d %s", st, err.msg);
    CHECK(same_bytes(bad, copy, n));
    char part[700];
    snprintf(part, sizeof part, "%s.part", bad);
    CHECK(access(part, F_OK) != 0);
  }

  /* 4. /x of another length than /A */
  CHECK(spit(bad, orig, n));
  hid_t f = H5Fopen(bad, H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "x", H5P_DEFAULT);
  hsize_t big = 4096;
  hid_t sp = H5Screate_simple(1, &big, NULL);
  hid_t d = H5Dcreate2(f, "x", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dclose(d);
  H5Sclose(sp);
  H5Fclose(f);
  afsim_runreader *r = NULL;
  st = afsim_runreader_open(&r, bad, &err);
  CHECK_MSG(st == AFSIM_ERR_INPUT && strstr(err.msg, "/x"), "%d %s", st, err.msg);
  if (r) afsim_runreader_close(r);

  /* 5. without a checksum (older files), the cross-check against /t alone */
  CHECK(spit(bad, orig, n));
  f = H5Fopen(bad, H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "checkpoint/checksum", H5P_DEFAULT);
  d = H5Dopen2(f, "checkpoint/t", H5P_DEFAULT);
  double tv[2];
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, tv);
  tv[slot] += 0.05; /* the time of the next sample: a gap on resume */
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, tv);
  H5Dclose(d);
  H5Fclose(f);
  {
    afsim_runfile *rf = NULL;
    afsim_config cfg;
    afsim_checkpoint ck = {0};
    st = afsim_runfile_reopen(&rf, bad, &cfg, &ck, &err);
    CHECK_MSG(st == AFSIM_ERR_INPUT && strstr(err.msg, "sample"), "%d %s", st, err.msg);
  }

  /* 6. sample data carries a checksum (Fletcher-32 per chunk): a flipped byte in the last
   * chunk of /A, /I or /t is refused as corrupt data naming the dataset, never read as
   * other numbers; the intact file reads */
  const char *sampled[] = {"A", "I", "t"};
  int caught = 0;
  for (size_t k = 0; k < sizeof sampled / sizeof *sampled && copy; k++) {
    hid_t cf = H5Fopen(good, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t cd = H5Dopen2(cf, sampled[k], H5P_DEFAULT), cs = H5Dget_space(cd), pl = H5Dget_create_plist(cd);
    hsize_t nchunks = 0, coff[3], csize = 0;
    haddr_t caddr = HADDR_UNDEF;
    unsigned mask = 0;
    H5Dget_num_chunks(cd, cs, &nchunks);
    if (nchunks > 0) H5Dget_chunk_info(cd, cs, nchunks - 1, coff, &mask, &caddr, &csize);
    int has_sum = 0;
    for (int fi = 0; fi < H5Pget_nfilters(pl); fi++) {
      unsigned flags;
      size_t nv = 0;
      has_sum |= H5Pget_filter2(pl, (unsigned)fi, &flags, &nv, NULL, 0, NULL, NULL) == H5Z_FILTER_FLETCHER32;
    }
    H5Pclose(pl);
    H5Sclose(cs);
    H5Dclose(cd);
    H5Fclose(cf);
    CHECK_MSG(has_sum && caddr != HADDR_UNDEF && csize > 4, "/%s: Fletcher-32 %d, last chunk at %llu", sampled[k],
              has_sum, (unsigned long long)caddr);
    if (caddr == HADDR_UNDEF || csize <= 4) continue;
    memcpy(copy, orig, (size_t)n);
    copy[caddr + csize / 2] ^= 0x04;
    CHECK(spit(bad, copy, n));
    afsim_runreader *rr = NULL;
    st = afsim_runreader_open(&rr, bad, &err);
    CHECK_MSG(st == AFSIM_OK, "%s", err.msg);
    if (st != AFSIM_OK) continue;
    long nt = afsim_runreader_nt(rr);
    double *buf = malloc((size_t)nt * afsim_runreader_npoints(rr) * sizeof(double) + 8);
    st = sampled[k][0] == 't' ? afsim_runreader_times(rr, buf, &err)
                              : afsim_runreader_fields(rr, sampled[k], 0, nt, buf, &err);
    char want[32];
    snprintf(want, sizeof want, "corrupt data in /%s", sampled[k]);
    CHECK_MSG(st == AFSIM_ERR_INPUT && strstr(err.msg, want), "/%s flipped: %d %s", sampled[k], st, err.msg);
    caught += st == AFSIM_ERR_INPUT && strstr(err.msg, want) != NULL;
    free(buf);
    afsim_runreader_close(rr);
  }
  printf("sample chunks: %d of 3 flips refused as corrupt data\n", caught);

  free(copy);
  free(orig);
  unlink(good);
  unlink(bad);
  rmdir(dir);
  return TEST_SUMMARY();
}
