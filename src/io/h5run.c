/* Run files (include/afsim/io.h, afsim_runfile_* and afsim_runreader_*); the layout
 * and the guarantees are described in docs/io.md.
 *
 * Writing: every object and attribute is created first, then the file switches to HDF5
 * SWMR ("single writer, multiple readers") mode, in which only raw data and dataset
 * extents change: samples are appended with H5Dset_extent + a hyperslab write and
 * flushed at most once per second and at every checkpoint, so a reader (or a resume
 * after kill -9) always finds a consistent file. The checkpoint has two slots: a new
 * one is written into the inactive slot, flushed, and only then made active, so a
 * crash in the middle of a checkpoint leaves the previous one intact. Attributes set
 * during the run (statistics, final status) are kept in memory and written at close,
 * after the file has been reopened outside SWMR mode. */
#define _GNU_SOURCE /* F_OFD_SETLK: open-file-description locks (Linux) */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <time.h>
#include <unistd.h>

#include <hdf5_hl.h> /* dimension scales (H5DS) */

#include "afsim/io.h"
#include "afsim/stepper.h"
#include "io/h5util.h"
#include "io/xdmf.h"

#define CHUNK_TARGET_BYTES (512 * 1024) /* chunk of whole samples: ~512 KiB, at least one sample */
#define CHUNK_MAX_ROWS 1024
#define TIME_CHUNK 1024             /* samples per chunk of /t */
#define FLUSH_INTERVAL_S 1.0
#define RESERVE_MARGIN (256.0 * 1024) /* metadata, attributes and the checkpoint's flushes */

/* fallocate(FALLOC_FL_KEEP_SIZE): disk blocks for [off, off + len) without changing the
 * file's size, so that HDF5's later writes there cannot fail for want of space. Returns
 * 0 or an errno value. */
static int posix_fallocate_keep(int fd, off_t off, off_t len) {
  return fallocate(fd, FALLOC_FL_KEEP_SIZE, off, len) == 0 ? 0 : errno;
}

/* An attribute to write at close. */
typedef struct pending_attr {
  char *name;
  char *text;   /* NULL: numeric */
  double value;
  struct pending_attr *next;
} pending_attr;

struct afsim_runfile {
  char path[AFSIM_PATH_LEN];       /* final name */
  char part[AFSIM_PATH_LEN + 8];   /* PATH.part, written */
  hid_t file, t, A, I;
  hid_t vel[2];                    /* velocity datasets (output.fields), or -1 */
  hid_t ck_u, ck_t, ck_step, ck_count, ck_h, ck_active, ck_sum;
  hid_t ck_grid;                   /* solver grid (nx, ny) per slot (refining runs); -1 in older files */
  hid_t ck_used;                   /* values of u each slot holds (refining runs); -1: the whole row */
  size_t slot_used[2];             /* ... as written (what a shorter state must zero beyond itself) */
  int grid[2];                     /* solver grid of the next checkpoint / the one reopened */
  size_t res_n;                    /* resolution record to write at close (afsim_runfile_set_resolution) */
  double *res_t;
  long long *res_nx, *res_ny;
  hid_t sample_space;              /* memory space of one sample */
  int dim;
  hsize_t nx, ny;
  size_t npoints, state_len;
  long samples;
  int active_slot;                 /* checkpoint slot in use (-1: none yet) */
  double last_flush;               /* afsim_wall_time() seconds */
  double last_append;
  pending_attr *attrs;
  int lock_fd;                     /* descriptor holding the writer's lock on the file, or -1 */
  int writing;                     /* SWMR writing started (reopen defers it to the first change) */
  int resumed;                     /* opened by afsim_runfile_reopen */
  int moved;                       /* ... which renamed PATH to PATH.part */
  char old_status[AFSIM_MSG_LEN];  /* ... and found this status */
  long xdmf_listed;                /* samples the XDMF sidecar lists (-1: none written yet) */
  long flushed;                    /* samples on disk at the last successful flush */
  int failed;                      /* a write or flush failed: nothing more is written */
  int fail_errno;                  /* errno seen then (ENOSPC, EIO, ...; 0 if unknown) */
  long orig_samples;               /* reopened: the samples it continues from */
  hsize_t rows;                    /* samples per chunk of /A and /I */
  int reserved;                    /* disk space was reserved (afsim_runfile_reserve) */
};

struct afsim_runreader {
  char path[AFSIM_PATH_LEN];
  hid_t file, t, A, I;
  hid_t vel[2];                    /* velocity datasets, opened when first read (-1) */
  int dim;
  hsize_t nx, ny;
  size_t npoints;
  long nt;
  afsim_config cfg;
};

/* Modification time of p in nanoseconds, or -1 if it does not exist. */
static long long mtime_ns(const char *p) {
  struct stat sb;
  if (stat(p, &sb) != 0) return -1;
  return (long long)sb.st_mtim.tv_sec * 1000000000LL + sb.st_mtim.tv_nsec;
}

static int ends_with(const char *s, const char *suffix) {
  size_t n = strlen(s), m = strlen(suffix);
  return n >= m && strcmp(s + n - m, suffix) == 0;
}

/* File access: the latest format (required by SWMR), file locking where the file
 * system has it, and (for writers reopening a file whose writer was killed) clearing
 * the superblock's "open for writing" flags, as the h5clear tool does through the same
 * file-access property. */
static hid_t make_fapl(int clear_flags) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) return -1;
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  H5Pset_file_locking(fapl, 1, 1);
  if (clear_flags) {
    hbool_t clear = 1;
    if (H5Pexist(fapl, "clear_status_flags") > 0) H5Pset(fapl, "clear_status_flags", &clear);
  }
  return fapl;
}

/* Dataset access with a chunk cache holding two chunks of chunk_bytes: enough for an
 * append or a block read, and memory does not depend on the number of samples. */
static hid_t make_dapl(size_t chunk_bytes) {
  hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
  if (dapl >= 0) H5Pset_chunk_cache(dapl, 101, 2 * chunk_bytes + 64 * 1024, 1.0);
  return dapl;
}

/* Rows of whole samples per chunk of /A and /I: about CHUNK_TARGET_BYTES, at least one
 * sample, and at most CHUNK_MAX_ROWS (small grids: a short run stays a small file). */
static hsize_t chunk_rows(size_t npoints) {
  size_t bytes = npoints * sizeof(double);
  size_t rows = CHUNK_TARGET_BYTES / (bytes ? bytes : 1);
  if (rows > CHUNK_MAX_ROWS) rows = CHUNK_MAX_ROWS;
  return rows ? rows : 1;
}

static void close_id(hid_t *id, herr_t (*fn)(hid_t)) {
  if (*id >= 0) fn(*id);
  *id = -1;
}

static void free_attrs(afsim_runfile *rf) {
  for (pending_attr *a = rf->attrs, *next; a; a = next) {
    next = a->next;
    free(a->name);
    free(a->text);
    free(a);
  }
  rf->attrs = NULL;
}

/* Close every HDF5 object of rf (not the memory). Returns 0 if something failed. */
static int close_objects(afsim_runfile *rf) {
  int ok = 1;
  hid_t *dsets[] = {&rf->t, &rf->A, &rf->I, &rf->vel[0], &rf->vel[1], &rf->ck_u, &rf->ck_t, &rf->ck_step, &rf->ck_count, &rf->ck_h,
                    &rf->ck_active, &rf->ck_grid, &rf->ck_sum, &rf->ck_used};
  for (size_t i = 0; i < sizeof dsets / sizeof *dsets; i++) {
    if (*dsets[i] >= 0 && H5Dclose(*dsets[i]) < 0) ok = 0;
    *dsets[i] = -1;
  }
  close_id(&rf->sample_space, H5Sclose);
  if (rf->file >= 0 && h5u_fclose(rf->file) < 0) ok = 0;
  rf->file = -1;
  return ok;
}

static afsim_runfile *new_runfile(void) {
  afsim_runfile *rf = calloc(1, sizeof *rf);
  if (!rf) return NULL;
  rf->file = rf->t = rf->A = rf->I = -1;
  rf->vel[0] = rf->vel[1] = -1;
  rf->xdmf_listed = -1;
  rf->ck_u = rf->ck_t = rf->ck_step = rf->ck_count = rf->ck_h = rf->ck_active = -1;
  rf->ck_grid = rf->ck_sum = rf->ck_used = -1;
  rf->sample_space = -1;
  rf->active_slot = -1;
  rf->lock_fd = -1;
  return rf;
}

/* One writer per run file. HDF5 drops its own file lock once SWMR writing starts (so
 * that readers may open the file), so the writer holds an open-file-description lock
 * of its own on the file for as long as it writes; it is released when the descriptor
 * is closed or the process dies, even by SIGKILL. HDF5 locks with flock(), which does
 * not interact with these locks, so readers are not affected. With create, the file is
 * created if needed and emptied once locked. Returns the descriptor in *fd. */
static afsim_status lock_run_file(const char *file, int create, int *fd, afsim_error *err) {
  *fd = open(file, O_RDWR | O_CLOEXEC | (create ? O_CREAT : 0), 0666);
  if (*fd < 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: cannot %s the file (%s)", file, create ? "create" : "open",
                           strerror(errno));
  struct flock lk = {.l_type = F_WRLCK, .l_whence = SEEK_SET, .l_start = 0, .l_len = 0};
  if (fcntl(*fd, F_OFD_SETLK, &lk) != 0 && errno != EINVAL) { /* EINVAL: no such locks here; go on */
    int e = errno;
    close(*fd);
    *fd = -1;
    if (e == EAGAIN || e == EACCES)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: another process is writing this run file", file);
    return afsim_error_set(err, AFSIM_ERR_IO, "%s: cannot lock the file (%s)", file, strerror(e));
  }
  if (create && ftruncate(*fd, 0) != 0) {
    int e = errno;
    close(*fd);
    *fd = -1;
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: cannot empty the file (%s)", file, strerror(e));
  }
  return AFSIM_OK;
}

static void unlock_run_file(afsim_runfile *rf) {
  if (rf->lock_fd >= 0) close(rf->lock_fd);
  rf->lock_fd = -1;
}

/* ------------------------------------------------------------------ creation */

/* A dataset with fixed dims, its storage allocated now (so that nothing structural
 * happens once SWMR writing has started). */
static hid_t fixed_dataset(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims) {
  hid_t space = H5Screate_simple(rank, dims, NULL);
  hid_t dcpl = h5u_ocpl(H5P_DATASET_CREATE);
  if (dcpl >= 0) H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY);
  hid_t d = space >= 0 && dcpl >= 0 ? H5Dcreate2(loc, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT) : -1;
  if (dcpl >= 0) H5Pclose(dcpl);
  if (space >= 0) H5Sclose(space);
  return d;
}

/* An extendible dataset [0][sample...] chunked by (rows, whole sample). */
static hid_t growing_dataset(hid_t loc, const char *name, int rank, const hsize_t *sample, hsize_t rows,
                             size_t chunk_bytes, int deflate) {
  hsize_t dims[3] = {0, 0, 0}, maxdims[3] = {H5S_UNLIMITED, 0, 0}, chunk[3] = {rows, 0, 0};
  for (int k = 1; k < rank; k++) dims[k] = maxdims[k] = chunk[k] = sample[k - 1];
  hid_t space = H5Screate_simple(rank, dims, maxdims);
  hid_t dcpl = h5u_ocpl(H5P_DATASET_CREATE);
  hid_t dapl = make_dapl(chunk_bytes);
  if (dcpl >= 0) H5Pset_chunk(dcpl, rank, chunk);
  /* output.compress: byte shuffle then deflate (docs/io.md has the measurement behind the default) */
  if (dcpl >= 0 && deflate > 0) H5Pset_shuffle(dcpl), H5Pset_deflate(dcpl, (unsigned)deflate);
  /* a Fletcher-32 checksum per chunk (of the stored, compressed bytes: the last filter), so
   * that a reader refuses an altered chunk instead of analysing other numbers; the values
   * are unchanged (docs/reliability.md has its cost) */
  if (dcpl >= 0) H5Pset_fletcher32(dcpl);
  hid_t d = space >= 0 && dcpl >= 0 ? H5Dcreate2(loc, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, dapl) : -1;
  if (dapl >= 0) H5Pclose(dapl);
  if (dcpl >= 0) H5Pclose(dcpl);
  if (space >= 0) H5Sclose(space);
  return d;
}

static afsim_status write_all(hid_t d, hid_t type, const void *buf, const char *file, const char *name,
                              afsim_error *err) {
  if (H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
    return h5u_fail(err, AFSIM_ERR_IO, file, "cannot write %s", name);
  return AFSIM_OK;
}

/* The checkpoint state of a refining run: [2][state_len] (the finest grid's state), in
 * chunks allocated when first written, so that a state on a coarser grid costs its own
 * size on disk and at each checkpoint rather than the finest grid's (59 MB a slot for
 * 480^2 refinable to 1920^2); /checkpoint/used says how many values each slot holds. */
#define CK_CHUNK_DOUBLES ((hsize_t)131072) /* 1 MiB */

static hid_t state_dataset(hid_t g, hsize_t len) {
  hsize_t dims[2] = {2, len}, chunk[2] = {1, len < CK_CHUNK_DOUBLES ? len : CK_CHUNK_DOUBLES};
  hid_t space = H5Screate_simple(2, dims, NULL);
  hid_t dcpl = h5u_ocpl(H5P_DATASET_CREATE);
  if (dcpl >= 0) H5Pset_chunk(dcpl, 2, chunk), H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_INCR);
  hid_t d = space >= 0 && dcpl >= 0 ? H5Dcreate2(g, "u", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT) : -1;
  if (dcpl >= 0) H5Pclose(dcpl);
  if (space >= 0) H5Sclose(space);
  return d;
}

/* Create the checkpoint group: two slots of (u, t, step_index, sample_count, h) and
 * the index of the active slot (-1: no checkpoint yet); refining, the values used. */
static afsim_status create_checkpoint(afsim_runfile *rf, const char *scheme, int refining, afsim_error *err) {
  hid_t gcpl = h5u_ocpl(H5P_GROUP_CREATE);
  hid_t g = H5Gcreate2(rf->file, "checkpoint", H5P_DEFAULT, gcpl, H5P_DEFAULT);
  if (gcpl >= 0) H5Pclose(gcpl);
  if (g < 0) return h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot create group /checkpoint");
  hsize_t ud[2] = {2, rf->state_len}, two = 2, one = 1;
  rf->ck_u = refining ? state_dataset(g, rf->state_len) : fixed_dataset(g, "u", H5T_IEEE_F64LE, 2, ud);
  if (refining) rf->ck_used = fixed_dataset(g, "used", H5T_STD_I64LE, 1, &two);
  rf->ck_t = fixed_dataset(g, "t", H5T_IEEE_F64LE, 1, &two);
  rf->ck_step = fixed_dataset(g, "step_index", H5T_STD_I64LE, 1, &two);
  rf->ck_count = fixed_dataset(g, "sample_count", H5T_STD_I64LE, 1, &two);
  rf->ck_h = fixed_dataset(g, "h", H5T_IEEE_F64LE, 1, &two);
  rf->ck_active = fixed_dataset(g, "active", H5T_STD_I64LE, 1, &one);
  hsize_t gd[2] = {2, 2};
  rf->ck_grid = fixed_dataset(g, "grid", H5T_STD_I64LE, 2, gd);
  rf->ck_sum = fixed_dataset(g, "checksum", H5T_STD_U64LE, 1, &two); /* of each slot, see check_checkpoint */
  afsim_status st = AFSIM_OK;
  if (rf->ck_u < 0 || rf->ck_t < 0 || rf->ck_step < 0 || rf->ck_count < 0 || rf->ck_h < 0 || rf->ck_active < 0 ||
      rf->ck_grid < 0 || rf->ck_sum < 0 || (refining && rf->ck_used < 0))
    st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot create the /checkpoint datasets");
  int64_t zero2[2] = {0, 0};
  if (st == AFSIM_OK && refining)
    st = write_all(rf->ck_used, H5T_NATIVE_INT64, zero2, rf->part, "/checkpoint/used", err);
  int64_t none[2] = {-1, -1};
  double nan2[2] = {NAN, NAN};
  if (st == AFSIM_OK) st = write_all(rf->ck_active, H5T_NATIVE_INT64, none, rf->part, "/checkpoint/active", err);
  if (st == AFSIM_OK) st = write_all(rf->ck_count, H5T_NATIVE_INT64, none, rf->part, "/checkpoint/sample_count", err);
  if (st == AFSIM_OK) st = write_all(rf->ck_t, H5T_NATIVE_DOUBLE, nan2, rf->part, "/checkpoint/t", err);
  if (st == AFSIM_OK) st = h5u_attr_string(g, "scheme", scheme, rf->part, err);
  H5Gclose(g);
  return st;
}

static void set_shape(afsim_runfile *rf, const afsim_config *cfg) {
  rf->dim = cfg->domain.dim == 2 ? 2 : 1;
  rf->nx = (hsize_t)afsim_config_output_n(cfg, 0); /* the output grid (output.N, Nx, Ny) */
  rf->ny = (hsize_t)(rf->dim == 2 ? afsim_config_output_n(cfg, 1) : 1);
  rf->npoints = (size_t)(rf->nx * rf->ny);
}

/* Memory space of one sample, [1][N] or [1][Ny][Nx]. */
static afsim_status make_sample_space(afsim_runfile *rf, afsim_error *err) {
  hsize_t d[3] = {1, rf->dim == 2 ? rf->ny : rf->nx, rf->nx};
  rf->sample_space = H5Screate_simple(rf->dim + 1, d, NULL);
  if (rf->sample_space < 0) return h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot make a dataspace");
  return AFSIM_OK;
}

static afsim_status start_swmr(afsim_runfile *rf, afsim_error *err) {
  if (H5Fstart_swmr_write(rf->file) < 0)
    return h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot start SWMR writing");
  rf->last_flush = rf->last_append = afsim_wall_time();
  rf->writing = 1;
  return AFSIM_OK;
}

static afsim_status truncate_samples(afsim_runfile *rf, long n, afsim_error *err);

/* A reopened file is changed only when the run really continues (first append,
 * checkpoint or close): then the samples after the checkpoint are dropped, the status
 * becomes "running" and SWMR writing starts. Until then discard leaves it untouched. */
static afsim_status start_writing(afsim_runfile *rf, afsim_error *err) {
  if (rf->writing) return AFSIM_OK;
  afsim_status st = truncate_samples(rf, rf->samples, err);
  if (st == AFSIM_OK) st = h5u_attr_string(rf->file, "status", "running", rf->part, err);
  if (st == AFSIM_OK) st = start_swmr(rf, err);
  return st;
}

const char *afsim_run_velocity_name(int dim, int component) {
  if (dim == 2) return component == 0 ? "u" : "v";
  return "v";
}

/* What each dataset is, for tools that show it (h5dump, xarray, ParaView): every
 * quantity of the model is dimensionless (paper Eqs. 7-9: x in units of the
 * hydrodynamic length l = sqrt(eta/gamma), t in units of l^2/D, v in units of D/l), so
 * units is "1" (the UDUNITS / CF spelling of dimensionless) and long_name says what the
 * scale is. */
static const struct dataset_doc {
  const char *name, *units, *long_name;
} run_docs[] = {
    {"t", "1", "time t (in units of l^2/D, l = sqrt(eta/gamma))"},
    {"x", "1", "position x (in units of l = sqrt(eta/gamma))"},
    {"y", "1", "position y (in units of l = sqrt(eta/gamma))"},
    {"A", "1", "concentration of species A"},
    {"I", "1", "concentration of species I"},
    {"checkpoint/u", "1", "spectral state (A_hat, I_hat) of the checkpoint slots, for --resume"},
    {"checkpoint/t", "1", "time of each checkpoint slot"},
    {"checkpoint/step_index", "1", "steps since t = 0 (fixed-step schemes) of each slot"},
    {"checkpoint/sample_count", "1", "samples up to and including the checkpoint, per slot"},
    {"checkpoint/h", "1", "adaptive schemes: the step to try next, per slot"},
    {"checkpoint/active", "1", "the valid checkpoint slot (-1: none yet)"},
    {"checkpoint/grid", "1", "solver grid (Nx, Ny; Ny = 1 in 1D) of each checkpoint slot's state"},
    {"checkpoint/used", "1", "refining runs: values of u each slot holds (its grid's state; zeros follow)"},
    {"checkpoint/checksum", "1", "FNV-1a checksum of each slot (every two-slot checkpoint dataset), checked on --resume"},
};

static afsim_status describe(hid_t loc, const char *name, const char *units, const char *long_name, const char *file,
                             afsim_error *err) {
  hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
  if (d < 0) return h5u_fail(err, AFSIM_ERR_IO, file, "cannot open /%s to describe it", name);
  afsim_status st = h5u_attr_string(d, "units", units, file, err);
  if (st == AFSIM_OK) st = h5u_attr_string(d, "long_name", long_name, file, err);
  H5Dclose(d);
  return st;
}

/* units and long_name on every dataset, and /t, /x (, /y) as HDF5 dimension scales of
 * the fields (dims [t][x], 2D [t][y][x]), so that xarray, netCDF tools, h5dump and
 * ParaView name the axes. Attributes only: done before SWMR writing starts. */
static afsim_status annotate_datasets(afsim_runfile *rf, afsim_error *err) {
  afsim_status st = AFSIM_OK;
  for (size_t i = 0; i < sizeof run_docs / sizeof *run_docs && st == AFSIM_OK; i++)
    if (H5Lexists(rf->file, run_docs[i].name, H5P_DEFAULT) > 0)
      st = describe(rf->file, run_docs[i].name, run_docs[i].units, run_docs[i].long_name, rf->part, err);
  for (int c = 0; c < rf->dim && st == AFSIM_OK; c++)
    if (rf->vel[c] >= 0) {
      char what[96];
      snprintf(what, sizeof what, "%s (in units of D/l, l = sqrt(eta/gamma))",
               rf->dim == 1 ? "flow velocity v" : c == 0 ? "flow velocity, x component u" : "flow velocity, y component v");
      st = describe(rf->file, afsim_run_velocity_name(rf->dim, c), "1", what, rf->part, err);
    }
  hid_t x = H5Dopen2(rf->file, "x", H5P_DEFAULT), y = rf->dim == 2 ? H5Dopen2(rf->file, "y", H5P_DEFAULT) : -1;
  if (st == AFSIM_OK && (x < 0 || (rf->dim == 2 && y < 0) || H5DSset_scale(rf->t, "t") < 0 ||
                         H5DSset_scale(x, "x") < 0 || (y >= 0 && H5DSset_scale(y, "y") < 0)))
    st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot make /t, /x, /y dimension scales");
  hid_t fields[] = {rf->A, rf->I, rf->vel[0], rf->vel[1]};
  for (size_t f = 0; f < sizeof fields / sizeof *fields && st == AFSIM_OK; f++) {
    if (fields[f] < 0) continue;
    if (H5DSattach_scale(fields[f], rf->t, 0) < 0 || H5DSattach_scale(fields[f], x, (unsigned)rf->dim) < 0 ||
        (y >= 0 && H5DSattach_scale(fields[f], y, 1) < 0))
      st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot attach the dimension scales to the fields");
  }
  if (x >= 0) H5Dclose(x);
  if (y >= 0) H5Dclose(y);
  return st;
}

/* A write error while the file was being made: say "disk full" when that is the cause
 * (errno 28 in HDF5's message, or under 1 MB free where the file is), since the run
 * never started and nothing was kept. */
static afsim_status creation_failed(const char *file, afsim_status st, afsim_error *err) {
  if (st != AFSIM_ERR_IO || !err) return st;
  char dir[AFSIM_PATH_LEN + 8];
  snprintf(dir, sizeof dir, "%s", file);
  char *slash = strrchr(dir, '/');
  if (slash) *(slash == dir ? slash + 1 : slash) = '\0';
  else snprintf(dir, sizeof dir, ".");
  struct statvfs vs;
  int full = strstr(err->msg, "errno = 28") != NULL ||
             (statvfs(dir, &vs) == 0 && vs.f_bavail * (unsigned long long)vs.f_frsize < 1024 * 1024);
  if (!full) return st;
  afsim_error e = *err;
  return afsim_error_set(err, st, "%s: disk full (%s) while creating the run file; nothing was kept (%.700s)", file,
                         strerror(ENOSPC), e.msg);
}

/* The grid datasets /x (and /y in 2D) of a new run file. */
static afsim_status create_grid(afsim_runfile *rf, const double *x, const double *y, afsim_error *err) {
  afsim_status st;
  hid_t gx = fixed_dataset(rf->file, "x", H5T_IEEE_F64LE, 1, &rf->nx);
  if (gx < 0) st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot create /x");
  else st = write_all(gx, H5T_NATIVE_DOUBLE, x, rf->part, "/x", err), H5Dclose(gx);
  if (st == AFSIM_OK && rf->dim == 2) {
    hid_t gy = fixed_dataset(rf->file, "y", H5T_IEEE_F64LE, 1, &rf->ny);
    if (gy < 0) st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot create /y");
    else st = write_all(gy, H5T_NATIVE_DOUBLE, y, rf->part, "/y", err), H5Dclose(gy);
  }
  return st;
}

/* The growing sample datasets /t, /A, /I and the velocity of a new run file, chunked by
 * whole samples. */
static afsim_status create_sample_datasets(afsim_runfile *rf, const afsim_config *cfg, afsim_error *err) {
  afsim_status st;
  hsize_t sample[2] = {rf->dim == 2 ? rf->ny : rf->nx, rf->nx};
  hsize_t rows = chunk_rows(rf->npoints);
  /* a short run gets short chunks (at least 8 samples, for runs resumed to a later T):
   * HDF5 writes whole chunks, and a 2-sample run should not write 1 MB */
  double expected = cfg->output.every > 0 ? floor(cfg->time.T / cfg->output.every) + 2 : 1;
  if (expected < 8) expected = 8;
  if ((double)rows > expected) rows = (hsize_t)expected;
  /* Compressed fields: one sample per chunk. A chunk of several samples is recompressed
   * at every append and, its compressed size changing, moved in the file each time
   * (measured: 128-sample chunks at level 1 took 9x the write time of level 0 and saved
   * 3 %, one-sample chunks 2.7x and 13 %; docs/io.md). */
  if (cfg->output.compress > 0) rows = 1;
  size_t chunk_bytes = (size_t)rows * rf->npoints * sizeof(double);
  rf->rows = rows;
  unsigned fields = AFSIM_FIELD_A | AFSIM_FIELD_I;
  st = afsim_output_fields(cfg->output.fields, rf->dim, &fields, err);
  int level = cfg->output.compress;
  if (st == AFSIM_OK) {
    rf->t = growing_dataset(rf->file, "t", 1, NULL, TIME_CHUNK, TIME_CHUNK * sizeof(double), 0);
    rf->A = growing_dataset(rf->file, "A", rf->dim + 1, sample, rows, chunk_bytes, level);
    if (fields & AFSIM_FIELD_I) rf->I = growing_dataset(rf->file, "I", rf->dim + 1, sample, rows, chunk_bytes, level);
    if (rf->t < 0 || rf->A < 0 || (rf->I < 0 && (fields & AFSIM_FIELD_I)))
      st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot create /t, /A, /I");
  }
  for (int c = 0; c < rf->dim && st == AFSIM_OK; c++) {
    unsigned bit = c == 0 ? AFSIM_FIELD_VX : AFSIM_FIELD_VY;
    if (!(fields & bit)) continue;
    const char *name = afsim_run_velocity_name(rf->dim, c);
    rf->vel[c] = growing_dataset(rf->file, name, rf->dim + 1, sample, rows, chunk_bytes, level);
    if (rf->vel[c] < 0) st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot create /%s", name);
  }
  return st;
}

afsim_status afsim_runfile_create(afsim_runfile **rfp, const char *path, const afsim_config *cfg,
                                  const char *config_text, const double *x, const double *y, size_t state_len,
                                  afsim_error *err) {
  h5u_quiet();
  *rfp = NULL;
  if (!cfg || !x || (cfg->domain.dim == 2 && !y))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: run file needs the configuration and the grid",
                           path ? path : "");
  afsim_runfile *rf = new_runfile();
  if (!rf) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  afsim_status st = h5u_part_name(path, rf->part, sizeof rf->part, err);
  if (st == AFSIM_OK && strlen(path) >= sizeof rf->path)
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: path too long", path);
  if (st == AFSIM_OK) st = lock_run_file(rf->part, 1, &rf->lock_fd, err);
  if (st != AFSIM_OK) {
    free(rf);
    return st;
  }
  snprintf(rf->path, sizeof rf->path, "%s", path);
  set_shape(rf, cfg);
  rf->state_len = state_len;

  hid_t fcpl = h5u_fcpl(), fapl = make_fapl(0);
  rf->file = H5Fcreate(rf->part, H5F_ACC_TRUNC, fcpl, fapl);
  if (fcpl >= 0) H5Pclose(fcpl);
  if (fapl >= 0) H5Pclose(fapl);
  if (rf->file < 0) {
    st = creation_failed(rf->part, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot create the HDF5 file"), err);
    unlink(rf->part);
    unlock_run_file(rf);
    free(rf);
    return st;
  }

  st = create_grid(rf, x, y, err);
  if (st == AFSIM_OK) st = create_sample_datasets(rf, cfg, err);
  if (st == AFSIM_OK) st = make_sample_space(rf, err);
  if (st == AFSIM_OK) st = create_checkpoint(rf, cfg->time.scheme, strcmp(cfg->domain.refine, "auto") == 0, err);
  if (st == AFSIM_OK) st = annotate_datasets(rf, err);

  /* Attributes, all before SWMR writing starts. Without config_text, the resolved
   * configuration is stored, since readers and --resume rebuild cfg from it. */
  char *own_text = NULL;
  if (st == AFSIM_OK && !config_text) {
    own_text = afsim_config_to_ini(cfg);
    if (!own_text) st = afsim_error_set(err, AFSIM_ERR_NOMEM, "%s: out of memory", rf->part);
    config_text = own_text;
  }
  if (st == AFSIM_OK) st = h5u_config_attrs(rf->file, cfg, config_text, rf->part, err);
  free(own_text);
  if (st == AFSIM_OK) st = h5u_attr_string(rf->file, "status", "running", rf->part, err);
  if (st == AFSIM_OK) st = start_swmr(rf, err);
  if (st != AFSIM_OK) {
    afsim_runfile_discard(rf);
    return creation_failed(path, st, err);
  }
  *rfp = rf;
  return AFSIM_OK;
}

/* ------------------------------------------------------------------ writing */

static afsim_status refresh_sidecar(afsim_runfile *rf, const char *h5_path, int final, afsim_error *err);
/* A write or flush failed (full disk, I/O error): remember it and errno, so that nothing
 * more is written and close leaves a file that says so (finish_failed). Returns st. */
static afsim_status write_failed(afsim_runfile *rf, afsim_status st) {
  if (!rf->failed) rf->fail_errno = errno;
  rf->failed = 1;
  return st;
}

static afsim_status checkpoint_checksum(hid_t f, int slot, uint64_t *sum, const char *path, afsim_error *err);

static afsim_status flush(afsim_runfile *rf, afsim_error *err) {
  if (rf->failed) return afsim_error_set(err, AFSIM_ERR_IO, "%s: an earlier write failed", rf->part);
  errno = 0;
  if (H5Fflush(rf->file, H5F_SCOPE_LOCAL) < 0)
    return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot flush"));
  rf->last_flush = afsim_wall_time();
  rf->flushed = rf->samples;
  /* The XDMF sidecar lists the flushed samples; rewritten whenever their number has grown
   * by half (and at close), so all rewrites together cost at most ~3 final sidecars. */
  if (rf->samples > 0 && (rf->xdmf_listed < 0 || 2 * rf->samples >= 3 * rf->xdmf_listed)) {
    /* The sidecar is a view of the HDF5 file, not data: failing to refresh it (a full disk
     * whose space the run reserved for its samples) must not fail the run; the next flush
     * and the close try again. */
    afsim_error e;
    if (refresh_sidecar(rf, rf->part, 0, &e) != AFSIM_OK) rf->xdmf_listed = rf->samples;
  }
  return AFSIM_OK;
}

/* Write one sample row of dataset d at index row (the extent already covers it). */
static herr_t write_row(hid_t d, hsize_t row, hid_t mem_space, const void *buf) {
  hid_t fs = H5Dget_space(d);
  if (fs < 0) return -1;
  hsize_t start[3] = {row, 0, 0}, count[3];
  H5Sget_simple_extent_dims(mem_space, count, NULL);
  herr_t rc = H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
  if (rc >= 0) rc = H5Dwrite(d, H5T_NATIVE_DOUBLE, mem_space, fs, H5P_DEFAULT, buf);
  H5Sclose(fs);
  return rc;
}

afsim_status afsim_runfile_append(afsim_runfile *rf, double t, const double *A, const double *I, afsim_error *err) {
  return afsim_runfile_append_velocity(rf, t, A, I, NULL, err);
}

int afsim_runfile_stores_velocity(const afsim_runfile *rf) { return rf && (rf->vel[0] >= 0 || rf->vel[1] >= 0); }

afsim_status afsim_runfile_append_velocity(afsim_runfile *rf, double t, const double *A, const double *I,
                                           const double *vel, afsim_error *err) {
  h5u_quiet();
  if (rf->failed) return afsim_error_set(err, AFSIM_ERR_IO, "%s: an earlier write failed", rf->part);
  if (!vel && afsim_runfile_stores_velocity(rf))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: the file stores the velocity, but none was given", rf->part);
  afsim_status st = start_writing(rf, err);
  if (st != AFSIM_OK) return st;
  errno = 0;
  hsize_t row = (hsize_t)rf->samples;
  hsize_t dims[3] = {row + 1, rf->dim == 2 ? rf->ny : rf->nx, rf->nx};
  hsize_t one = 1, tdim = row + 1;
  if (H5Dset_extent(rf->A, dims) < 0 || (rf->I >= 0 && H5Dset_extent(rf->I, dims) < 0) ||
      (rf->vel[0] >= 0 && H5Dset_extent(rf->vel[0], dims) < 0) ||
      (rf->vel[1] >= 0 && H5Dset_extent(rf->vel[1], dims) < 0) || H5Dset_extent(rf->t, &tdim) < 0)
    return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot extend /t, /A, /I to %llu samples",
                                     (unsigned long long)row + 1));
  if (write_row(rf->A, row, rf->sample_space, A) < 0)
    return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot write sample %llu of /A",
                                     (unsigned long long)row));
  if (rf->I >= 0 && write_row(rf->I, row, rf->sample_space, I) < 0)
    return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot write sample %llu of /I",
                                     (unsigned long long)row));
  for (int c = 0; c < rf->dim; c++)
    if (rf->vel[c] >= 0 && write_row(rf->vel[c], row, rf->sample_space, vel + (size_t)c * rf->npoints) < 0)
      return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot write sample %llu of /%s",
                                       (unsigned long long)row, afsim_run_velocity_name(rf->dim, c)));
  hid_t ts = H5Screate_simple(1, &one, NULL);
  herr_t rc = ts >= 0 ? write_row(rf->t, row, ts, &t) : -1;
  if (ts >= 0) H5Sclose(ts);
  if (rc < 0)
    return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot write sample %llu of /t",
                                     (unsigned long long)row));
  rf->samples++;
  /* Flush once a second; and every sample when samples come slowly (more than half
   * the interval apart), so that none waits long for the next append to reach the disk. */
  double now = afsim_wall_time(), since_append = now - rf->last_append;
  rf->last_append = now;
  if (now - rf->last_flush >= FLUSH_INTERVAL_S || since_append >= 0.5 * FLUSH_INTERVAL_S) return flush(rf, err);
  return AFSIM_OK;
}

int afsim_xdmf_sidecar_name(const char *run_path, char *buf, size_t len) {
  size_t n = strlen(run_path);
  if (ends_with(run_path, ".part")) n -= 5;
  if (n >= 3 && strncmp(run_path + n - 3, ".h5", 3) == 0) n -= 3;
  else if (n >= 5 && strncmp(run_path + n - 5, ".hdf5", 5) == 0) n -= 5;
  return snprintf(buf, len, "%.*s.xmf", (int)n, run_path) < (int)len;
}

/* Rewrite the XDMF sidecar RUN.xmf of rf listing its rf->samples samples, naming the
 * HDF5 file h5_path (the .part while the run is written, the final name at close) by
 * its base name, so that the pair can be moved together. Reads the times back from /t. */
static afsim_status refresh_sidecar(afsim_runfile *rf, const char *h5_path, int final, afsim_error *err) {
  char xmf[AFSIM_PATH_LEN + 16];
  if (!afsim_xdmf_sidecar_name(rf->path, xmf, sizeof xmf))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: path too long for the XDMF sidecar", rf->path);
  long nt = rf->samples;
  double *t = malloc((size_t)(nt > 0 ? nt : 1) * sizeof *t);
  if (!t) return afsim_error_set(err, AFSIM_ERR_NOMEM, "%s: out of memory", rf->part);
  afsim_status st = AFSIM_OK;
  if (nt > 0) {
    hsize_t start = 0, count = (hsize_t)nt;
    hid_t fs = H5Dget_space(rf->t), ms = H5Screate_simple(1, &count, NULL);
    herr_t rc = fs >= 0 && ms >= 0 ? H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, NULL, &count, NULL) : -1;
    if (rc >= 0) rc = H5Dread(rf->t, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, t);
    if (ms >= 0) H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    if (rc < 0) st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot read /t for the XDMF sidecar");
  }
  const char *names[4];
  int nf = 0;
  names[nf++] = "A";
  if (rf->I >= 0) names[nf++] = "I";
  for (int c = 0; c < rf->dim; c++)
    if (rf->vel[c] >= 0) names[nf++] = afsim_run_velocity_name(rf->dim, c);
  const char *base = strrchr(h5_path, '/');
  base = base ? base + 1 : h5_path;
  afsim_xdmf_run run = {.h5_name = base, .dim = rf->dim, .nx = (size_t)rf->nx, .ny = (size_t)rf->ny, .nt = nt,
                        .extent = nt, .t = t, .fields = names, .nfields = nf};
  if (st == AFSIM_OK) st = afsim_xdmf_write(xmf, &run, err);
  free(t);
  if (st == AFSIM_OK) rf->xdmf_listed = final ? nt : (nt > 0 ? nt : 1);
  return st;
}

/* Write value(s) at index slot of a [2] or [2][len] checkpoint dataset, from column at of
 * its row (0 for a [2] dataset). */
static herr_t write_slot_at(hid_t d, int slot, size_t at, size_t len, hid_t mem_type, const void *buf) {
  hid_t fs = H5Dget_space(d);
  if (fs < 0) return -1;
  int rank = H5Sget_simple_extent_ndims(fs);
  hsize_t start[2] = {(hsize_t)slot, at}, count[2] = {1, len};
  hsize_t n = rank == 2 ? len : 1;
  hid_t ms = H5Screate_simple(1, &n, NULL);
  herr_t rc = ms >= 0 ? H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) : -1;
  if (rc >= 0 && n > 0) rc = H5Dwrite(d, mem_type, ms, fs, H5P_DEFAULT, buf);
  if (ms >= 0) H5Sclose(ms);
  H5Sclose(fs);
  return rc;
}

static herr_t write_slot(hid_t d, int slot, size_t len, hid_t mem_type, const void *buf) {
  return write_slot_at(d, slot, 0, len, mem_type, buf);
}

/* The first `used` values of slot's state, and zeros over what the slot held beyond them
 * (a coarser state after a finer one: rare, so the zeros are allocated; a file without
 * /checkpoint/used, from an older afsim, gets them at every checkpoint). */
static herr_t write_state(afsim_runfile *rf, int slot, size_t used, const double *u) {
  herr_t rc = write_slot(rf->ck_u, slot, used, H5T_NATIVE_DOUBLE, u);
  size_t had = rf->ck_used >= 0 ? rf->slot_used[slot] : rf->state_len;
  if (rc >= 0 && had > used) {
    double *zeros = calloc(had - used, sizeof(double));
    rc = zeros ? write_slot_at(rf->ck_u, slot, used, had - used, H5T_NATIVE_DOUBLE, zeros) : -1;
    free(zeros);
  }
  if (rc >= 0) rf->slot_used[slot] = used;
  return rc;
}

afsim_status afsim_runfile_checkpoint(afsim_runfile *rf, const afsim_checkpoint *ck, afsim_error *err) {
  h5u_quiet();
  if (ck->len != rf->state_len || (ck->len && !ck->u))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: checkpoint of %zu doubles, file expects %zu", rf->part,
                           ck->len, rf->state_len);
  if (ck->sample_count < 0 || ck->sample_count > rf->samples)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: checkpoint after sample %ld, but %ld samples written",
                           rf->part, ck->sample_count, rf->samples);
  if (rf->failed) return afsim_error_set(err, AFSIM_ERR_IO, "%s: an earlier write failed", rf->part);
  afsim_status st = start_writing(rf, err);
  if (st != AFSIM_OK) return st;
  errno = 0;
  /* The samples the checkpoint refers to, and the new slot, reach the file before the
   * slot becomes the active one. */
  int slot = rf->active_slot == 0 ? 1 : 0;
  int64_t step = ck->step_index, count = ck->sample_count, active = slot;
  size_t used = ck->used > 0 && ck->used < rf->state_len ? ck->used : rf->state_len;
  int64_t used64 = (int64_t)used;
  if (write_state(rf, slot, used, ck->u) < 0 ||
      (rf->ck_used >= 0 && write_slot(rf->ck_used, slot, 1, H5T_NATIVE_INT64, &used64) < 0) ||
      write_slot(rf->ck_t, slot, 1, H5T_NATIVE_DOUBLE, &ck->t) < 0 ||
      write_slot(rf->ck_step, slot, 1, H5T_NATIVE_INT64, &step) < 0 ||
      write_slot(rf->ck_count, slot, 1, H5T_NATIVE_INT64, &count) < 0 ||
      write_slot(rf->ck_h, slot, 1, H5T_NATIVE_DOUBLE, &ck->h) < 0)
    return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot write /checkpoint"));
  int64_t grid[2] = {rf->grid[0], rf->grid[1]};
  if (rf->ck_grid >= 0 && write_slot(rf->ck_grid, slot, 2, H5T_NATIVE_INT64, grid) < 0)
    return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot write /checkpoint/grid"));
  if (rf->ck_sum >= 0) { /* files from before checksums have none */
    uint64_t sum;
    if ((st = checkpoint_checksum(rf->file, slot, &sum, rf->part, err)) != AFSIM_OK) return write_failed(rf, st);
    if (write_slot(rf->ck_sum, slot, 1, H5T_NATIVE_UINT64, &sum) < 0)
      return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot write /checkpoint/checksum"));
  }
  st = flush(rf, err);
  if (st != AFSIM_OK) return st;
  if (H5Dwrite(rf->ck_active, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &active) < 0)
    return write_failed(rf, h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot write /checkpoint/active"));
  rf->active_slot = slot;
  return flush(rf, err);
}

long afsim_runfile_samples(const afsim_runfile *rf) { return rf ? rf->samples : 0; }

/* Chunks of `per` samples that samples [have, have + more) allocate beyond those allocated. */
static double new_chunks(long have, long more, double per) {
  return ceil((double)(have + more) / per) - ceil((double)have / per);
}

afsim_status afsim_runfile_reserve(afsim_runfile *rf, long more, afsim_error *err) {
  if (!rf || more <= 0 || rf->lock_fd < 0) return AFSIM_OK;
  struct stat sb;
  if (fstat(rf->lock_fd, &sb) != 0) return AFSIM_OK;
  double rows = (double)(rf->rows ? rf->rows : 1);
  double bytes = 2 * new_chunks(rf->samples, more, rows) * rows * (double)rf->npoints * sizeof(double) +
                 new_chunks(rf->samples, more, TIME_CHUNK) * TIME_CHUNK * sizeof(double) + RESERVE_MARGIN;
  /* a refining run's checkpoint allocates its chunks as the grid grows */
  if (rf->ck_used >= 0) bytes += 2.0 * (double)rf->state_len * sizeof(double);
  if (bytes > 9e18) bytes = 9e18;
  int e = posix_fallocate_keep(rf->lock_fd, sb.st_size, (off_t)bytes);
  if (e == 0) {
    rf->reserved = 1;
    return AFSIM_OK;
  }
  if (e == EOPNOTSUPP || e == ENOSYS || e == EINVAL) return AFSIM_OK; /* the file system cannot: go on */
  char b[32];
  snprintf(b, sizeof b, "%.3g MB", bytes / 1e6);
  return afsim_error_set(err, e == ENOSPC || e == EDQUOT || e == EFBIG ? AFSIM_ERR_INPUT : AFSIM_ERR_IO,
                         "%s: cannot reserve %s of disk space for %ld more samples (%s)", rf->part, b, more,
                         strerror(e));
}

/* Give back what the reservation holds beyond the end of the file (KEEP_SIZE blocks stay
 * allocated past EOF until the file is cut there). */
static void release_reserve(afsim_runfile *rf) {
  if (!rf->reserved || rf->lock_fd < 0) return;
  struct stat sb;
  if (fstat(rf->lock_fd, &sb) == 0 && ftruncate(rf->lock_fd, sb.st_size + 1) == 0 &&
      ftruncate(rf->lock_fd, sb.st_size) != 0) {
    /* the file is one byte longer: harmless for HDF5 (end of file past end of allocation) */
  }
  rf->reserved = 0;
}

static afsim_status pending(afsim_runfile *rf, const char *name, const char *text, double value, afsim_error *err) {
  if (!name || !*name) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: empty attribute name", rf->part);
  pending_attr *a = rf->attrs;
  while (a && strcmp(a->name, name) != 0) a = a->next;
  char *t = NULL;
  if (text) {
    t = malloc(strlen(text) + 1);
    if (!t) return afsim_error_set(err, AFSIM_ERR_NOMEM, "%s: out of memory", rf->part);
    strcpy(t, text);
  }
  if (!a) {
    a = calloc(1, sizeof *a);
    if (a) a->name = malloc(strlen(name) + 1);
    if (!a || !a->name) {
      free(a);
      free(t);
      return afsim_error_set(err, AFSIM_ERR_NOMEM, "%s: out of memory", rf->part);
    }
    strcpy(a->name, name);
    a->next = rf->attrs;
    rf->attrs = a;
  }
  free(a->text);
  a->text = t;
  a->value = value;
  return AFSIM_OK;
}

afsim_status afsim_runfile_set_attr_double(afsim_runfile *rf, const char *name, double value, afsim_error *err) {
  return pending(rf, name, NULL, value, err);
}

afsim_status afsim_runfile_set_attr_string(afsim_runfile *rf, const char *name, const char *value, afsim_error *err) {
  return pending(rf, name, value ? value : "", 0, err);
}

static long long first_extent(hid_t d);

void afsim_runfile_set_checkpoint_grid(afsim_runfile *rf, int nx, int ny) {
  rf->grid[0] = nx;
  rf->grid[1] = ny;
}

void afsim_runfile_checkpoint_grid(const afsim_runfile *rf, int *nx, int *ny) {
  *nx = rf->grid[0];
  *ny = rf->grid[1];
}

/* ---- resolution record (domain.refine): /resolution/t, /resolution/N (1D) or Nx, Ny (2D) ---- */

static void free_resolution(afsim_runfile *rf) {
  free(rf->res_t);
  free(rf->res_nx);
  free(rf->res_ny);
  rf->res_t = NULL;
  rf->res_nx = rf->res_ny = NULL;
  rf->res_n = 0;
}

afsim_status afsim_runfile_set_resolution(afsim_runfile *rf, size_t n, const double *t, const int *nx, const int *ny,
                                          afsim_error *err) {
  free_resolution(rf);
  if (!n) return AFSIM_OK;
  rf->res_t = malloc(n * sizeof(double));
  rf->res_nx = malloc(n * sizeof(long long));
  rf->res_ny = malloc(n * sizeof(long long));
  if (!rf->res_t || !rf->res_nx || !rf->res_ny) {
    free_resolution(rf);
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  }
  for (size_t i = 0; i < n; i++) {
    rf->res_t[i] = t[i];
    rf->res_nx[i] = nx[i];
    rf->res_ny[i] = ny ? ny[i] : 1;
  }
  rf->res_n = n;
  return AFSIM_OK;
}

/* Outside SWMR mode (at close): replace the group /resolution. */
static afsim_status write_resolution(afsim_runfile *rf, afsim_error *err) {
  if (H5Lexists(rf->file, "resolution", H5P_DEFAULT) > 0) H5Ldelete(rf->file, "resolution", H5P_DEFAULT);
  hid_t g = H5Gcreate2(rf->file, "resolution", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) return h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot create group /resolution");
  hsize_t n = rf->res_n;
  hid_t dt = fixed_dataset(g, "t", H5T_IEEE_F64LE, 1, &n);
  hid_t dx = fixed_dataset(g, rf->dim == 2 ? "Nx" : "N", H5T_STD_I64LE, 1, &n);
  hid_t dy = rf->dim == 2 ? fixed_dataset(g, "Ny", H5T_STD_I64LE, 1, &n) : -1;
  afsim_status st = AFSIM_OK;
  if (dt < 0 || dx < 0 || (rf->dim == 2 && dy < 0) ||
      H5Dwrite(dt, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rf->res_t) < 0 ||
      H5Dwrite(dx, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, rf->res_nx) < 0 ||
      (dy >= 0 && H5Dwrite(dy, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, rf->res_ny) < 0))
    st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot write /resolution");
  if (st == AFSIM_OK) st = describe(rf->file, "resolution/t", "1", "time of each change of the solver's grid", rf->part, err);
  if (st == AFSIM_OK)
    st = describe(rf->file, rf->dim == 2 ? "resolution/Nx" : "resolution/N", "1",
                  rf->dim == 2 ? "solver grid points in x from that time on" : "solver grid points from that time on",
                  rf->part, err);
  if (st == AFSIM_OK && rf->dim == 2)
    st = describe(rf->file, "resolution/Ny", "1", "solver grid points in y from that time on", rf->part, err);
  if (dt >= 0) H5Dclose(dt);
  if (dx >= 0) H5Dclose(dx);
  if (dy >= 0) H5Dclose(dy);
  H5Gclose(g);
  return st;
}

afsim_status afsim_runreader_resolution(afsim_runreader *r, size_t cap, size_t *n, double *t, int *nx, int *ny,
                                        afsim_error *err) {
  h5u_quiet();
  *n = 0;
  if (H5Lexists(r->file, "resolution", H5P_DEFAULT) <= 0) return AFSIM_OK;
  hid_t dt = H5Dopen2(r->file, "resolution/t", H5P_DEFAULT);
  hid_t dx = H5Dopen2(r->file, r->dim == 2 ? "resolution/Nx" : "resolution/N", H5P_DEFAULT);
  hid_t dy = r->dim == 2 ? H5Dopen2(r->file, "resolution/Ny", H5P_DEFAULT) : -1;
  afsim_status st = AFSIM_OK;
  long long len = dt >= 0 ? first_extent(dt) : -1;
  if (dt < 0 || dx < 0 || (r->dim == 2 && dy < 0) || len < 0 || first_extent(dx) != len)
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: incomplete /resolution group", r->path);
  if (st == AFSIM_OK && (size_t)len > cap)
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: /resolution has %lld entries, room for %zu", r->path, len, cap);
  if (st == AFSIM_OK && len > 0) {
    long long *bx = malloc((size_t)len * sizeof *bx), *by = malloc((size_t)len * sizeof *by);
    if (!bx || !by) st = afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
    else if (H5Dread(dt, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t) < 0 ||
             H5Dread(dx, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, bx) < 0 ||
             (dy >= 0 && H5Dread(dy, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, by) < 0))
      st = h5u_fail(err, AFSIM_ERR_IO, r->path, "cannot read /resolution");
    if (st == AFSIM_OK)
      for (long long i = 0; i < len; i++) {
        nx[i] = (int)bx[i];
        if (ny) ny[i] = dy >= 0 ? (int)by[i] : 1;
      }
    free(bx);
    free(by);
    if (st == AFSIM_OK) *n = (size_t)len;
  }
  if (dt >= 0) H5Dclose(dt);
  if (dx >= 0) H5Dclose(dx);
  if (dy >= 0) H5Dclose(dy);
  return st;
}

/* What stopped the writing, for the status and the message: "disk full (...)" or
 * "write error (...)". */
static void failure_reason(const afsim_runfile *rf, char *buf, size_t len) {
  int e = rf->fail_errno;
  int full = e == ENOSPC || e == EDQUOT || e == EFBIG;
  if (!full && !e) {
    /* HDF5 may overwrite errno while unwinding: ask the file system */
    struct statvfs vs;
    char dir[AFSIM_PATH_LEN + 8];
    snprintf(dir, sizeof dir, "%s", rf->part);
    char *slash = strrchr(dir, '/');
    if (slash) *(slash == dir ? slash + 1 : slash) = '\0';
    else snprintf(dir, sizeof dir, ".");
    full = statvfs(dir, &vs) == 0 && vs.f_bavail * (unsigned long long)vs.f_frsize < 1024 * 1024;
    if (full) e = ENOSPC;
  }
  snprintf(buf, len, "%s (%s)", full ? "disk full" : "write error", e ? strerror(e) : "unknown cause");
}

/* Close after a failed write or flush (full disk, I/O error): the file keeps exactly the
 * samples that reached the disk at the last successful flush (the extents are cut back to
 * them, so no row reads back as zeros), and its status says why it stopped, where that
 * can still be written. A new run stays under PATH.part, so the final name (and a good
 * earlier run there) is not touched; a resumed run goes back to its own name, holding
 * every sample it had plus those written since. Never renames a half-written file to
 * the final name of a new run. */
static afsim_status finish_failed(afsim_runfile *rf, char *final_path, size_t final_len, afsim_error *err) {
  char why[160];
  failure_reason(rf, why, sizeof why);
  close_objects(rf);
  H5Eclear2(H5E_DEFAULT);
  hid_t fapl = make_fapl(1);
  hid_t f = fapl >= 0 ? H5Fopen(rf->part, H5F_ACC_RDWR, fapl) : -1;
  if (fapl >= 0) H5Pclose(fapl);
  int fixed = 0, noted = 0;
  if (f >= 0) {
    hsize_t dims[3] = {(hsize_t)rf->flushed, rf->dim == 2 ? rf->ny : rf->nx, rf->nx}, tdim = (hsize_t)rf->flushed;
    hid_t t = H5Dopen2(f, "t", H5P_DEFAULT), A = H5Dopen2(f, "A", H5P_DEFAULT);
    hid_t I = H5Lexists(f, "I", H5P_DEFAULT) > 0 ? H5Dopen2(f, "I", H5P_DEFAULT) : -1; /* output.fields may omit I */
    fixed = t >= 0 && A >= 0 && H5Dset_extent(t, &tdim) >= 0 && H5Dset_extent(A, dims) >= 0 &&
            (I < 0 || H5Dset_extent(I, dims) >= 0);
    for (int c = 0; c < rf->dim && fixed; c++) { /* the velocity (output.fields) likewise */
      const char *vn = afsim_run_velocity_name(rf->dim, c);
      hid_t v = H5Lexists(f, vn, H5P_DEFAULT) > 0 ? H5Dopen2(f, vn, H5P_DEFAULT) : -1;
      if (v >= 0) {
        fixed = H5Dset_extent(v, dims) >= 0;
        if (H5Dclose(v) < 0) fixed = 0;
      }
    }
    hid_t all[] = {t, A, I};
    for (int k = 0; k < 3; k++)
      if (all[k] >= 0 && H5Dclose(all[k]) < 0) fixed = 0;
    char status[AFSIM_MSG_LEN];
    if (rf->resumed && rf->flushed <= rf->orig_samples) /* nothing new kept: as it was */
      snprintf(status, sizeof status, "%s", rf->old_status);
    else
      snprintf(status, sizeof status, "failed: %s after %ld samples; the file holds those", why, rf->flushed);
    noted = h5u_attr_string(f, "status", status, rf->part, NULL) == AFSIM_OK;
    if (h5u_fclose(f) < 0) fixed = noted = 0;
  }
  H5Eclear2(H5E_DEFAULT);
  release_reserve(rf);
  free_resolution(rf);
  const char *where = rf->part;
  if (rf->moved && rename(rf->part, rf->path) == 0) where = rf->path;
  if (!rf->resumed && rf->flushed == 0 && unlink(rf->part) == 0) { /* nothing reached the disk: nothing to keep */
    if (final_path && final_len) final_path[0] = '\0';
    afsim_status st = afsim_error_set(err, AFSIM_ERR_IO, "%s: %s before any sample reached the disk; nothing was "
                                      "kept and the final name was not touched", rf->part, why);
    unlock_run_file(rf);
    free_attrs(rf);
    free(rf);
    return st;
  }
  if (final_path && final_len) snprintf(final_path, final_len, "%s", where);
  afsim_status st = afsim_error_set(err, AFSIM_ERR_IO, "%s: %s: %s %ld samples%s%s", where, why,
                                    fixed ? "the file holds the" : "could not cut the file back to the",
                                    rf->flushed, noted ? "" : " (its status could not be updated)",
                                    rf->resumed ? "" : "; the final name was not touched");
  unlock_run_file(rf);
  free_attrs(rf);
  free(rf);
  return st;
}

afsim_status afsim_runfile_close(afsim_runfile *rf, const char *status, char *final_path, size_t final_len,
                                 afsim_error *err) {
  if (!rf) return AFSIM_OK;
  h5u_quiet();
  afsim_status st = rf->failed ? AFSIM_ERR_IO : start_writing(rf, err);
  if (st == AFSIM_OK) st = flush(rf, err);
  if (rf->failed) return finish_failed(rf, final_path, final_len, err);
  /* The sidecar names the final file from now on; it becomes right with the rename below.
   * A sidecar that cannot be written (full disk) is removed rather than left stale: the
   * data are in the HDF5 file either way, and losing them over the sidecar is wrong. */
  if (st == AFSIM_OK) {
    afsim_error e;
    char xmf[AFSIM_PATH_LEN + 16];
    if (refresh_sidecar(rf, rf->path, 1, &e) != AFSIM_OK && afsim_xdmf_sidecar_name(rf->path, xmf, sizeof xmf))
      unlink(xmf);
  }
  if (!close_objects(rf) && st == AFSIM_OK) {
    write_failed(rf, AFSIM_ERR_IO);
    return finish_failed(rf, final_path, final_len, err);
  }
  if (st == AFSIM_OK) {
    /* Outside SWMR mode, attributes may be created and replaced. */
    hid_t fapl = make_fapl(0);
    rf->file = H5Fopen(rf->part, H5F_ACC_RDWR, fapl);
    if (fapl >= 0) H5Pclose(fapl);
    if (rf->file < 0) st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot reopen to finish");
  }
  if (st == AFSIM_OK)
    st = h5u_attr_string(rf->file, "status", status && *status ? status : "complete", rf->part,
                               err);
  for (pending_attr *a = rf->attrs; a && st == AFSIM_OK; a = a->next)
    st = a->text ? h5u_attr_string(rf->file, a->name, a->text, rf->part, err)
                 : h5u_attr_double(rf->file, a->name, a->value, rf->part, err);
  if (st == AFSIM_OK && rf->res_n) st = write_resolution(rf, err);
  errno = 0;
  if (rf->file >= 0 && h5u_fclose(rf->file) < 0 && st == AFSIM_OK)
    st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot close");
  rf->file = -1;
  if (st == AFSIM_ERR_IO) { /* the attributes did not reach the disk: never under the final name */
    write_failed(rf, st);
    return finish_failed(rf, final_path, final_len, err);
  }
  release_reserve(rf);
  if (st == AFSIM_OK && rename(rf->part, rf->path) != 0)
    st = afsim_error_set(err, AFSIM_ERR_IO, "%s: cannot rename to %s (%s)", rf->part, rf->path, strerror(errno));
  if (final_path && final_len) snprintf(final_path, final_len, "%s", st == AFSIM_OK ? rf->path : rf->part);
  unlock_run_file(rf);
  free_attrs(rf);
  free_resolution(rf);
  free(rf);
  return st;
}

void afsim_runfile_discard(afsim_runfile *rf) {
  if (!rf) return;
  h5u_quiet();
  close_objects(rf);
  release_reserve(rf);
  if (rf->resumed) {
    /* Never delete a run that existed before: put back its status and its name. */
    hid_t fapl = rf->writing ? make_fapl(0) : -1;
    hid_t f = rf->writing ? H5Fopen(rf->part, H5F_ACC_RDWR, fapl) : -1;
    if (fapl >= 0) H5Pclose(fapl);
    if (f >= 0) {
      h5u_attr_string(f, "status", rf->old_status, rf->part, NULL);
      h5u_fclose(f);
    }
    if (rf->moved) rename(rf->part, rf->path);
  } else {
    unlink(rf->part);
    char xmf[AFSIM_PATH_LEN + 16];
    if (rf->xdmf_listed >= 0 && afsim_xdmf_sidecar_name(rf->path, xmf, sizeof xmf)) unlink(xmf);
  }
  H5Eclear2(H5E_DEFAULT);
  unlock_run_file(rf);
  free_attrs(rf);
  free_resolution(rf);
  free(rf);
}

/* ------------------------------------------------------------------ reading */

/* Metadata read attempts of an SWMR reader. HDF5's default (100, with a doubling sleep
 * between attempts) makes a corrupted file hang a reader for about an hour; a few
 * attempts cover a read that races the live writer's flush. */
#define SWMR_READ_ATTEMPTS 6

/* Open path read-only: plainly first (a closed file; one metadata read attempt, so a
 * corrupted file fails at once), else as an SWMR reader with a bounded number of
 * attempts (a .part file being written, or left by a killed writer). */
static hid_t open_readonly(const char *path) {
  hid_t fapl = make_fapl(0);
  if (fapl >= 0) H5Pset_metadata_read_attempts(fapl, 1);
  hid_t f = fapl >= 0 ? H5Fopen(path, H5F_ACC_RDONLY, fapl) : -1;
  if (f < 0) {
    H5Eclear2(H5E_DEFAULT);
    if (fapl >= 0) H5Pset_metadata_read_attempts(fapl, SWMR_READ_ATTEMPTS);
    f = fapl >= 0 ? H5Fopen(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl) : -1;
  }
  if (fapl >= 0) H5Pclose(fapl);
  return f;
}

/* H5Ewalk2 callback: does an error of the stack come from the Fletcher-32 filter? */
static herr_t is_checksum_error(unsigned n, const H5E_error2_t *e, void *data) {
  (void)n;
  if (e->desc && strstr(e->desc, "Fletcher32")) *(int *)data = 1;
  return 0;
}

/* Right after a failed H5Dread (the next API call clears HDF5's error stack): did HDF5's
 * Fletcher-32 filter find a chunk altered since it was written? */
static int checksum_failed(void) {
  int found = 0;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, is_checksum_error, &found);
  return found;
}

/* A failed read of what (e.g. "samples [0, 10)") of dataset /name: bad input either way,
 * "corrupt data in /NAME (WHAT): ..." when checksum (checksum_failed()) says so. */
static afsim_status read_failed(afsim_error *err, const char *path, const char *name, const char *what,
                                int checksum) {
  if (checksum) {
    H5Eclear2(H5E_DEFAULT);
    return afsim_error_set(err, AFSIM_ERR_INPUT,
                           "%s: corrupt data in /%s (%s): its checksum does not match (changed since it was written)",
                           path, name, what);
  }
  return h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot read %s of /%s", what, name);
}

/* Read the hyperslab (start, stride, count, block; NULL stride/block: 1) of dataset d into
 * out, whose memory space has mrank dimensions mdims. Returns < 0 on failure, with *bad_sum
 * set when a checksum did not match (read_failed's message). */
static herr_t read_hyperslab(hid_t d, const hsize_t *start, const hsize_t *stride, const hsize_t *cnt,
                             const hsize_t *block, int mrank, const hsize_t *mdims, double *out, int *bad_sum) {
  hid_t fs = d >= 0 ? H5Dget_space(d) : -1, ms = H5Screate_simple(mrank, mdims, NULL);
  herr_t rc = fs >= 0 && ms >= 0 ? H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, stride, cnt, block) : -1;
  if (rc >= 0) rc = H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, out);
  *bad_sum = rc < 0 && checksum_failed();
  if (ms >= 0) H5Sclose(ms);
  if (fs >= 0) H5Sclose(fs);
  return rc;
}

/* A run file is a regular file: a FIFO or a device would block the open (until a writer
 * comes) or be read as a stream, which HDF5 cannot do; refused at once instead. */
static afsim_status check_regular(const char *path, afsim_error *err) {
  struct stat sb;
  if (stat(path, &sb) != 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: cannot read the file (%s)", path, strerror(errno));
  if (!S_ISREG(sb.st_mode)) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: not a regular file", path);
  return AFSIM_OK;
}

/* Check that f is an afsim run file (errors name what is missing). */
static afsim_status check_run_file(hid_t f, const char *path, afsim_error *err) {
  if (H5Aexists(f, "afsim_version") <= 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: not an afsim run file (no afsim_version attribute)", path);
  const char *need[] = {"t", "A", "x"}; /* /I may be left out (output.fields) */
  for (size_t i = 0; i < sizeof need / sizeof *need; i++)
    if (H5Lexists(f, need[i], H5P_DEFAULT) <= 0)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: not an afsim run file (no /%s dataset)", path, need[i]);
  return AFSIM_OK;
}

/* The stored "config" text (written by afsim_config_to_ini: "[section]" lines, "key =
 * value" lines, ";" comment lines) into cfg, line by line whatever the line length (a
 * libinih parse would split lines over its 200-character limit, so a long path in
 * fftw.wisdom or output.png made the file unreadable). */
static afsim_status parse_stored_config(afsim_config *cfg, char *text, afsim_error *err) {
  char section[64] = "";
  int line = 0;
  for (char *p = text; p && *p;) {
    char *nl = strchr(p, '\n');
    if (nl) *nl = '\0';
    line++;
    char *s = p;
    p = nl ? nl + 1 : NULL;
    while (*s == ' ' || *s == '\t' || *s == '\r') s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r')) s[--n] = '\0';
    if (n == 0 || s[0] == ';' || s[0] == '#') continue;
    if (s[0] == '[') {
      char *close = strchr(s, ']');
      if (!close || (size_t)(close - s - 1) >= sizeof section)
        return afsim_error_set(err, AFSIM_ERR_INPUT, "<config>:%d: bad section line", line);
      snprintf(section, sizeof section, "%.*s", (int)(close - s - 1), s + 1);
      continue;
    }
    char *eq = strchr(s, '=');
    if (!eq) return afsim_error_set(err, AFSIM_ERR_INPUT, "<config>:%d: expected key = value", line);
    char *kend = eq;
    while (kend > s && (kend[-1] == ' ' || kend[-1] == '\t')) kend--;
    char key[160];
    snprintf(key, sizeof key, "%s.%.*s", section, (int)(kend - s), s);
    char *value = eq + 1;
    while (*value == ' ' || *value == '\t') value++;
    afsim_error e;
    if (afsim_config_set_value(cfg, key, value, &e) != AFSIM_OK)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "<config>:%d: %s", line, e.msg);
    /* a stored configuration, not user input: its keys are not checked for effect again */
    int ki = afsim_config_find_key(key, &e);
    if (ki >= 0) cfg->is_set[ki] = 2;
  }
  return AFSIM_OK;
}

/* The stored configuration: defaults, the "config" text, finalize. */
static afsim_status read_config(hid_t f, const char *path, afsim_config *cfg, afsim_error *err) {
  char *text;
  afsim_status st = h5u_read_attr_string_alloc(f, "config", &text, path, err);
  if (st != AFSIM_OK) return st;
  afsim_config_defaults(cfg);
  afsim_error e;
  st = parse_stored_config(cfg, text, &e);
  if (st == AFSIM_OK) st = afsim_config_finalize(cfg, &e);
  free(text);
  if (st != AFSIM_OK) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: stored configuration: %s", path, e.msg);
  return AFSIM_OK;
}

/* Extent of a dataset's first dimension, or -1. */
static long long first_extent(hid_t d) {
  hid_t s = H5Dget_space(d);
  if (s < 0) return -1;
  hsize_t dims[H5S_MAX_RANK];
  int r = H5Sget_simple_extent_dims(s, dims, NULL);
  H5Sclose(s);
  return r >= 1 ? (long long)dims[0] : -1;
}

/* The samples present in every sample dataset (t, A, and I and the velocity where they
 * exist, hid < 0 otherwise): a file left by a killed writer may have one extended further
 * than the others. */
static long long common_extent(hid_t t, hid_t A, hid_t I, const hid_t vel[2]) {
  long long n = first_extent(t), na = first_extent(A), ni = I >= 0 ? first_extent(I) : n;
  if (na < n) n = na;
  if (ni < n) n = ni;
  for (int c = 0; c < 2; c++)
    if (vel[c] >= 0 && first_extent(vel[c]) < n) n = first_extent(vel[c]);
  return n;
}

/* Dimensions of dataset d (rank, or -1), at most H5S_MAX_RANK. */
static int dataset_dims(hid_t d, hsize_t *dims) {
  hid_t s = H5Dget_space(d);
  if (s < 0) return -1;
  int r = H5Sget_simple_extent_ndims(s);
  if (r >= 0 && r <= H5S_MAX_RANK) r = H5Sget_simple_extent_dims(s, dims, NULL);
  else r = -1;
  H5Sclose(s);
  return r;
}

/* Class of dataset d's type (H5T_NO_CLASS if it cannot be read). */
static H5T_class_t dataset_class(hid_t d) {
  hid_t t = H5Dget_type(d);
  if (t < 0) return H5T_NO_CLASS;
  H5T_class_t c = H5Tget_class(t);
  H5Tclose(t);
  return c;
}

/* Every dataset's shape against the others, before anything is read into buffers sized
 * from them: /t [nt], /A and /I [nt][N] or [nt][Ny][Nx] with the same sample shape, /x
 * [Nx] and in 2D /y [Ny], all floating point; a corrupted or foreign file is bad input
 * naming the dataset, never a read past a buffer. */
static afsim_status check_shapes(hid_t f, const char *path, hid_t t, hid_t A, hid_t I, int dim, hsize_t nx,
                                 hsize_t ny, afsim_error *err) {
  hsize_t da[H5S_MAX_RANK] = {0}, di[H5S_MAX_RANK] = {0}, dt[H5S_MAX_RANK] = {0}, dx[H5S_MAX_RANK] = {0};
  /* I < 0: a file stored without I (output.fields = A) */
  int ra = dataset_dims(A, da), ri = I >= 0 ? dataset_dims(I, di) : ra, rt = dataset_dims(t, dt);
  if (nx == 0 || ny == 0 || nx > ((hsize_t)1 << 31) || ny > ((hsize_t)1 << 31) || nx * ny > ((hsize_t)1 << 34))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: /A has an implausible sample shape %llu x %llu", path,
                           (unsigned long long)ny, (unsigned long long)nx);
  if (ri != ra) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: /I has rank %d but /A rank %d", path, ri, ra);
  for (int k = 1; k < ra && I >= 0; k++)
    if (di[k] != da[k])
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: /I has %llu in dimension %d but /A %llu", path,
                             (unsigned long long)di[k], k, (unsigned long long)da[k]);
  if (rt != 1) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: /t has rank %d (expected 1)", path, rt);
  hid_t sets[] = {t, A, I};
  const char *names[] = {"/t", "/A", "/I"};
  for (int k = 0; k < 3; k++)
    if (sets[k] >= 0 && dataset_class(sets[k]) != H5T_FLOAT)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: %s is not floating point", path, names[k]);
  const char *axes[] = {"x", "y"};
  hsize_t want[] = {nx, ny};
  for (int k = 0; k < dim; k++) {
    hid_t d = H5Lexists(f, axes[k], H5P_DEFAULT) > 0 ? H5Dopen2(f, axes[k], H5P_DEFAULT) : -1;
    int r = d >= 0 ? dataset_dims(d, dx) : -1;
    H5T_class_t c = d >= 0 ? dataset_class(d) : H5T_NO_CLASS;
    if (d >= 0) H5Dclose(d);
    H5Eclear2(H5E_DEFAULT);
    if (r != 1 || dx[0] != want[k] || c != H5T_FLOAT)
      return afsim_error_set(err, AFSIM_ERR_INPUT,
                             "%s: /%s does not match /A (%s%llu points, /A has %llu; rank %d)", path, axes[k],
                             c != H5T_FLOAT && r == 1 ? "not floating point, " : "",
                             (unsigned long long)(r == 1 ? dx[0] : 0), (unsigned long long)want[k], r);
  }
  return AFSIM_OK;
}

static afsim_status open_sample_datasets(hid_t f, const char *path, hid_t *t, hid_t *A, hid_t *I, int *dim,
                                         hsize_t *nx, hsize_t *ny, afsim_error *err) {
  *t = H5Dopen2(f, "t", H5P_DEFAULT);
  hid_t probe = H5Dopen2(f, "A", H5P_DEFAULT);
  if (*t < 0 || probe < 0) {
    if (probe >= 0) H5Dclose(probe);
    return h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot open /t and /A");
  }
  hid_t s = H5Dget_space(probe);
  hsize_t dims[H5S_MAX_RANK] = {0};
  int rank = s >= 0 ? H5Sget_simple_extent_dims(s, dims, NULL) : -1;
  if (s >= 0) H5Sclose(s);
  H5Dclose(probe);
  if (rank != 2 && rank != 3)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: /A has rank %d (expected 2 or 3)", path, rank);
  *dim = rank - 1;
  *nx = rank == 2 ? dims[1] : dims[2];
  *ny = rank == 2 ? 1 : dims[1];
  size_t chunk_bytes = (size_t)chunk_rows((size_t)(*nx * *ny)) * (size_t)(*nx * *ny) * sizeof(double);
  hid_t dapl = make_dapl(chunk_bytes);
  *A = H5Dopen2(f, "A", dapl);
  int have_I = H5Lexists(f, "I", H5P_DEFAULT) > 0;
  *I = have_I ? H5Dopen2(f, "I", dapl) : -1;
  if (dapl >= 0) H5Pclose(dapl);
  if (*A < 0 || (have_I && *I < 0)) return h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot open /A and /I");
  return check_shapes(f, path, *t, *A, *I, *dim, *nx, *ny, err);
}

/* The velocity datasets of a file that stores them (output.fields), else -1. */
static afsim_status open_velocity(hid_t f, const char *path, int dim, hid_t vel[2], afsim_error *err) {
  for (int c = 0; c < 2; c++) {
    vel[c] = -1;
    if (c >= dim) continue;
    const char *name = afsim_run_velocity_name(dim, c);
    if (H5Lexists(f, name, H5P_DEFAULT) <= 0) continue;
    if ((vel[c] = H5Dopen2(f, name, H5P_DEFAULT)) < 0) return h5u_fail(err, AFSIM_ERR_IO, path, "cannot open /%s", name);
  }
  return AFSIM_OK;
}

/* ---- checkpoint checksum ----
 * FNV-1a (64 bit) over, in name order, every dataset of /checkpoint with two slots
 * (first dimension 2) except "checksum": its name and the bytes of its row `slot` in
 * the native form of its type. Whatever fields the checkpoint has (state, time, step,
 * sample count, step size, and any added later) are covered without listing them. */
#define FNV_OFFSET 1469598103934665603ULL
#define FNV_PRIME 1099511628211ULL

static uint64_t fnv1a(uint64_t h, const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * FNV_PRIME;
  return h;
}

typedef struct ck_hash {
  int slot;
  hsize_t u_len; /* values of /checkpoint/u the slot holds (/checkpoint/used; 0: the whole row) */
  uint64_t h;
  int failed;
  char what[96];
} ck_hash;

static herr_t hash_member(hid_t g, const char *name, const H5L_info_t *info, void *data) {
  (void)info;
  ck_hash *c = data;
  if (strcmp(name, "checksum") == 0 || strcmp(name, "active") == 0) return 0;
  hid_t d = H5Dopen2(g, name, H5P_DEFAULT); /* fails (and is skipped) for anything but a dataset */
  hsize_t dims[H5S_MAX_RANK] = {0};
  int rank = d >= 0 ? dataset_dims(d, dims) : -1;
  if (rank < 1 || dims[0] != 2) {
    if (d >= 0) H5Dclose(d);
    H5Eclear2(H5E_DEFAULT);
    return 0;
  }
  hsize_t n = 1, start[H5S_MAX_RANK] = {(hsize_t)c->slot}, cnt[H5S_MAX_RANK] = {1};
  for (int k = 1; k < rank; k++) n *= dims[k], cnt[k] = dims[k];
  if (strcmp(name, "u") == 0 && rank == 2 && c->u_len > 0 && c->u_len < dims[1]) n = cnt[1] = c->u_len;
  hid_t ftype = H5Dget_type(d);
  hid_t mtype = ftype >= 0 ? H5Tget_native_type(ftype, H5T_DIR_ASCEND) : -1;
  size_t esize = mtype >= 0 ? H5Tget_size(mtype) : 0;
  void *buf = esize && n < ((hsize_t)1 << 32) ? malloc((size_t)n * esize + 1) : NULL;
  hid_t fs = H5Dget_space(d), ms = H5Screate_simple(1, &n, NULL);
  herr_t rc = buf && fs >= 0 && ms >= 0 ? H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) : -1;
  if (rc >= 0) rc = H5Dread(d, mtype, ms, fs, H5P_DEFAULT, buf);
  if (rc >= 0) {
    c->h = fnv1a(c->h, name, strlen(name) + 1);
    c->h = fnv1a(c->h, buf, (size_t)n * esize);
  } else {
    c->failed = 1;
    snprintf(c->what, sizeof c->what, "/checkpoint/%s", name);
  }
  free(buf);
  if (ms >= 0) H5Sclose(ms);
  if (fs >= 0) H5Sclose(fs);
  if (mtype >= 0) H5Tclose(mtype);
  if (ftype >= 0) H5Tclose(ftype);
  H5Dclose(d);
  return rc >= 0 ? 0 : -1;
}

/* /checkpoint/used of file f into used: 1 read, 0 absent (fixed grids, older files), -1
 * present but not a readable [2]. */
static int read_used(hid_t f, int64_t used[2]) {
  if (H5Lexists(f, "checkpoint/used", H5P_DEFAULT) <= 0) return 0;
  hid_t d = H5Dopen2(f, "checkpoint/used", H5P_DEFAULT);
  hsize_t dims[H5S_MAX_RANK] = {0};
  int ok = d >= 0 && dataset_dims(d, dims) == 1 && dims[0] == 2 &&
           H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, used) >= 0;
  if (d >= 0) H5Dclose(d);
  H5Eclear2(H5E_DEFAULT);
  return ok ? 1 : -1;
}

/* Checksum of checkpoint slot `slot` of file f as stored now; what names a dataset
 * that could not be read. */
static afsim_status checkpoint_checksum(hid_t f, int slot, uint64_t *sum, const char *path, afsim_error *err) {
  hid_t g = H5Gopen2(f, "checkpoint", H5P_DEFAULT);
  if (g < 0) return h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot open /checkpoint");
  ck_hash c = {.slot = slot, .h = FNV_OFFSET};
  int64_t used[2] = {0, 0};
  int have = read_used(f, used);
  if (have < 0 || used[slot] < 0) c.failed = 1, snprintf(c.what, sizeof c.what, "/checkpoint/used");
  c.u_len = have > 0 && used[slot] > 0 ? (hsize_t)used[slot] : 0;
  hsize_t idx = 0;
  herr_t rc = c.failed ? -1 : H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, hash_member, &c);
  H5Gclose(g);
  if (rc < 0 || c.failed)
    return h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot read %s for its checksum", c.failed ? c.what : "/checkpoint");
  *sum = c.h;
  return AFSIM_OK;
}

/* Samples present in all of /t, /A, /I of f (-1 if unreadable). */
static long long samples_in(hid_t f) {
  hid_t d[3] = {H5Dopen2(f, "t", H5P_DEFAULT), H5Dopen2(f, "A", H5P_DEFAULT), H5Dopen2(f, "I", H5P_DEFAULT)};
  long long n = -1;
  for (int k = 0; k < 3; k++) {
    long long e = d[k] >= 0 ? first_extent(d[k]) : -1;
    if (k == 0 || e < n) n = e;
    if (d[k] >= 0) H5Dclose(d[k]);
  }
  H5Eclear2(H5E_DEFAULT);
  return n;
}

/* Dataset name of group g with exactly the given rank and dimensions; -1 (and err set,
 * naming it) otherwise. */
static hid_t open_shaped(hid_t f, const char *name, int rank, const hsize_t *want, const char *path,
                         afsim_error *err) {
  hid_t d = H5Lexists(f, name, H5P_DEFAULT) > 0 ? H5Dopen2(f, name, H5P_DEFAULT) : -1;
  H5Eclear2(H5E_DEFAULT);
  hsize_t dims[H5S_MAX_RANK] = {0};
  int r = d >= 0 ? dataset_dims(d, dims) : -1;
  int ok = r == rank;
  for (int k = 0; ok && k < rank; k++) ok = want[k] == 0 ? dims[k] > 0 : dims[k] == want[k];
  if (!ok) {
    if (d >= 0) H5Dclose(d);
    if (r < 0) afsim_error_set(err, AFSIM_ERR_INPUT, "%s: no readable /%s (incomplete checkpoint)", path, name);
    else afsim_error_set(err, AFSIM_ERR_INPUT, "%s: /%s has the wrong shape (rank %d, first dimension %llu)", path,
                         name, r, (unsigned long long)dims[0]);
    return -1;
  }
  return d;
}

/* The checkpoint of slot against the rest of the file: its checksum (when the file has
 * one), its sample count and time against /t, its step index against time.dt
 * (fixed-step schemes), and finite values. Names the first thing inconsistent. */
static afsim_status check_checkpoint(hid_t f, const char *path, const afsim_config *cfg, int slot,
                                     const afsim_checkpoint *ck, afsim_error *err) {
  afsim_status st;
  if (H5Lexists(f, "checkpoint/checksum", H5P_DEFAULT) > 0) {
    hsize_t two = 2;
    hid_t d = open_shaped(f, "checkpoint/checksum", 1, &two, path, err);
    if (d < 0) return AFSIM_ERR_INPUT;
    uint64_t stored[2] = {0, 0}, sum = 0;
    herr_t rc = H5Dread(d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, stored);
    H5Dclose(d);
    if (rc < 0) return h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot read /checkpoint/checksum");
    if ((st = checkpoint_checksum(f, slot, &sum, path, err)) != AFSIM_OK) return st;
    if (sum != stored[slot])
      return afsim_error_set(err, AFSIM_ERR_INPUT,
                             "%s: inconsistent checkpoint: slot %d fails its checksum (stored %016llx, computed "
                             "%016llx); the file is corrupted and was left as it is",
                             path, slot, (unsigned long long)stored[slot], (unsigned long long)sum);
  }
  H5Eclear2(H5E_DEFAULT);
  long long nt = samples_in(f);
  if (ck->sample_count < 1 || ck->sample_count > nt)
    return afsim_error_set(err, AFSIM_ERR_INPUT,
                           "%s: inconsistent checkpoint: sample count %ld, but the file holds %lld samples", path,
                           ck->sample_count, nt);
  if (!isfinite(ck->t) || !(ck->h >= 0) || !isfinite(ck->h) || ck->step_index < 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: inconsistent checkpoint: t = %g, step %lld, h = %g", path,
                           ck->t, ck->step_index, ck->h);
  double ts = NAN;
  hid_t td = H5Dopen2(f, "t", H5P_DEFAULT);
  hsize_t at = (hsize_t)(ck->sample_count - 1), one = 1;
  int bad_sum;
  herr_t rc = read_hyperslab(td, &at, NULL, &one, NULL, 1, &one, &ts, &bad_sum);
  if (td >= 0) H5Dclose(td);
  if (rc < 0) {
    char what[64];
    snprintf(what, sizeof what, "sample %ld", ck->sample_count - 1);
    return read_failed(err, path, "t", what, bad_sum);
  }
  if (ts != ck->t)
    return afsim_error_set(err, AFSIM_ERR_INPUT,
                           "%s: inconsistent checkpoint: time %.17g, but sample %ld of /t is at %.17g", path, ck->t,
                           ck->sample_count - 1, ts);
  const afsim_stepper_type *type = cfg ? afsim_stepper_lookup(cfg->time.scheme) : NULL;
  if (type && type->embedded_order == 0 && cfg->time.dt > 0 && ck->step_index != llround(ck->t / cfg->time.dt))
    return afsim_error_set(err, AFSIM_ERR_INPUT,
                           "%s: inconsistent checkpoint: step %lld at t = %g, but time.dt = %g gives step %lld", path,
                           ck->step_index, ck->t, cfg->time.dt, llround(ck->t / cfg->time.dt));
  for (size_t i = 0; i < ck->len; i++)
    if (!isfinite(ck->u[i]))
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: inconsistent checkpoint: state value %zu is not finite",
                             path, i);
  return AFSIM_OK;
}

/* Values of /checkpoint/u slot holds: /checkpoint/used (refining runs), else all len;
 * an unreadable or implausible record counts as all (the checksum then refuses it). */
static size_t slot_used(hid_t f, int slot, size_t len) {
  int64_t used[2] = {0, 0};
  int have = read_used(f, used);
  if (have == 0) return len;
  if (have > 0 && used[slot] == 0) return 0; /* never written: fill values (zeros) */
  return have > 0 && used[slot] > 0 && (uint64_t)used[slot] < len ? (size_t)used[slot] : len;
}

/* Read the active checkpoint slot of file f into ck and check it against the file
 * (check_checkpoint; cfg: the file's configuration). ck->u NULL: everything but the
 * state is filled (the checks still run, on a buffer of their own). */
static afsim_status read_checkpoint(hid_t f, const char *path, const afsim_config *cfg, afsim_checkpoint *ck,
                                    afsim_error *err) {
  if (H5Lexists(f, "checkpoint", H5P_DEFAULT) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: no /checkpoint group", path);
  }
  hsize_t two = 2, one = 1, udims[2] = {2, 0};
  afsim_status st = AFSIM_OK;
  hid_t u = -1, active = -1, t = -1, step = -1, count = -1, h = -1;
  if ((u = open_shaped(f, "checkpoint/u", 2, udims, path, err)) < 0 ||
      (active = open_shaped(f, "checkpoint/active", 1, &one, path, err)) < 0 ||
      (t = open_shaped(f, "checkpoint/t", 1, &two, path, err)) < 0 ||
      (step = open_shaped(f, "checkpoint/step_index", 1, &two, path, err)) < 0 ||
      (count = open_shaped(f, "checkpoint/sample_count", 1, &two, path, err)) < 0 ||
      (h = open_shaped(f, "checkpoint/h", 1, &two, path, err)) < 0)
    st = AFSIM_ERR_INPUT;
  size_t len = 0;
  if (st == AFSIM_OK) {
    hsize_t dims[2] = {0, 0};
    dataset_dims(u, dims);
    len = (size_t)dims[1];
    if (dims[1] > ((hsize_t)1 << 34))
      st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: /checkpoint/u has an implausible length %llu", path,
                           (unsigned long long)dims[1]);
  }
  int64_t slot = -1;
  if (st == AFSIM_OK && H5Dread(active, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &slot) < 0)
    st = h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot read /checkpoint/active");
  if (st == AFSIM_OK && slot != 0 && slot != 1)
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: the run has no checkpoint yet (nothing to resume from)", path);
  if (st == AFSIM_OK && ck->u && ck->len != len)
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: checkpoint holds %zu doubles, buffer has room for %zu", path,
                         len, ck->len);
  afsim_checkpoint got = {.len = len, .u = ck->u};
  if (st == AFSIM_OK && !got.u && !(got.u = malloc((len ? len : 1) * sizeof(double))))
    st = afsim_error_set(err, AFSIM_ERR_NOMEM, "%s: out of memory", path);
  if (st == AFSIM_OK) {
    double tv[2], hv[2];
    int64_t sv[2], cv[2];
    if (H5Dread(t, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, tv) < 0 ||
        H5Dread(h, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, hv) < 0 ||
        H5Dread(step, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, sv) < 0 ||
        H5Dread(count, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, cv) < 0)
      st = h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot read /checkpoint");
    got.used = st == AFSIM_OK ? slot_used(f, (int)slot, len) : len;
    if (got.used == 0) got.used = len;
    if (st == AFSIM_OK && len > 0) {
      memset(got.u + got.used, 0, (len - got.used) * sizeof(double));
      hsize_t start[2] = {(hsize_t)slot, 0}, cnt[2] = {1, got.used}, n = got.used;
      int bad_sum;
      if (read_hyperslab(u, start, NULL, cnt, NULL, 1, &n, got.u, &bad_sum) < 0)
        st = h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot read /checkpoint/u");
    }
    if (st == AFSIM_OK) {
      got.t = tv[slot];
      got.h = hv[slot];
      got.step_index = sv[slot];
      got.sample_count = cv[slot] > LONG_MAX || cv[slot] < 0 ? -1 : (long)cv[slot];
      st = check_checkpoint(f, path, cfg, (int)slot, &got, err);
    }
    if (st == AFSIM_OK) {
      double *mine = ck->u ? NULL : got.u;
      *ck = got;
      if (mine) ck->u = NULL;
      free(mine);
    } else if (!ck->u) {
      free(got.u);
    }
  }
  hid_t all[] = {u, active, t, step, count, h};
  for (size_t i = 0; i < sizeof all / sizeof *all; i++)
    if (all[i] >= 0) H5Dclose(all[i]);
  H5Eclear2(H5E_DEFAULT);
  return st;
}

afsim_status afsim_runreader_open(afsim_runreader **rp, const char *path, afsim_error *err) {
  h5u_quiet();
  *rp = NULL;
  if (!path || !*path) return afsim_error_set(err, AFSIM_ERR_INPUT, "empty run file name");
  if (access(path, R_OK) != 0)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: cannot read the file (%s)", path, strerror(errno));
  afsim_status rst = check_regular(path, err);
  if (rst != AFSIM_OK) return rst;
  if (H5Fis_hdf5(path) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: not an HDF5 file", path);
  }
  afsim_runreader *r = calloc(1, sizeof *r);
  if (!r) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  r->t = r->A = r->I = -1;
  r->vel[0] = r->vel[1] = -1;
  snprintf(r->path, sizeof r->path, "%s", path);
  r->file = open_readonly(path);
  afsim_status st = AFSIM_OK;
  if (r->file < 0) st = h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot open the HDF5 file");
  if (st == AFSIM_OK) st = check_run_file(r->file, path, err);
  if (st == AFSIM_OK) st = open_sample_datasets(r->file, path, &r->t, &r->A, &r->I, &r->dim, &r->nx, &r->ny, err);
  if (st == AFSIM_OK) st = open_velocity(r->file, path, r->dim, r->vel, err);
  if (st == AFSIM_OK) st = read_config(r->file, path, &r->cfg, err);
  if (st == AFSIM_OK) {
    /* A file left by a killed writer may have one dataset extended further than the
     * others; only samples present in all of them count. */
    long long nt = common_extent(r->t, r->A, r->I, r->vel);
    if (nt < 0) st = h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot read the extents of /t, /A, /I");
    r->nt = (long)nt;
    r->npoints = (size_t)(r->nx * r->ny);
  }
  if (st != AFSIM_OK) {
    afsim_runreader_close(r);
    return st;
  }
  *rp = r;
  return AFSIM_OK;
}

void afsim_runreader_close(afsim_runreader *r) {
  if (!r) return;
  h5u_quiet();
  close_id(&r->t, H5Dclose);
  close_id(&r->A, H5Dclose);
  close_id(&r->I, H5Dclose);
  close_id(&r->vel[0], H5Dclose);
  close_id(&r->vel[1], H5Dclose);
  if (r->file >= 0) h5u_fclose(r->file);
  free(r);
}

long afsim_runreader_nt(const afsim_runreader *r) { return r->nt; }
size_t afsim_runreader_npoints(const afsim_runreader *r) { return r->npoints; }
int afsim_runreader_dim(const afsim_runreader *r) { return r->dim; }
void afsim_runreader_shape(const afsim_runreader *r, int *nx, int *ny) {
  if (nx) *nx = (int)r->nx;
  if (ny) *ny = (int)r->ny;
}
const afsim_config *afsim_runreader_config(const afsim_runreader *r) { return &r->cfg; }

afsim_status afsim_runreader_times(afsim_runreader *r, double *t, afsim_error *err) {
  h5u_quiet();
  if (r->nt == 0) return AFSIM_OK;
  hsize_t start = 0, count = (hsize_t)r->nt;
  int bad_sum;
  if (read_hyperslab(r->t, &start, NULL, &count, NULL, 1, &count, t, &bad_sum) < 0)
    return read_failed(err, r->path, "t", "the times", bad_sum);
  return AFSIM_OK;
}

static afsim_status read_whole(hid_t f, const char *name, double *out, const char *path, afsim_error *err) {
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  herr_t rc = d >= 0 ? H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) : -1;
  if (d >= 0) H5Dclose(d);
  if (rc < 0) return h5u_fail(err, AFSIM_ERR_INPUT, path, "cannot read /%s", name);
  return AFSIM_OK;
}

afsim_status afsim_runreader_grid(afsim_runreader *r, double *x, double *y, afsim_error *err) {
  h5u_quiet();
  afsim_status st = x ? read_whole(r->file, "x", x, r->path, err) : AFSIM_OK;
  if (st == AFSIM_OK && y && r->dim == 2) st = read_whole(r->file, "y", y, r->path, err);
  return st;
}

static hid_t field_dataset(afsim_runreader *r, const char *name) {
  if (name && strcmp(name, "A") == 0) return r->A;
  if (name && strcmp(name, "I") == 0) return r->I;
  if (name && strcmp(name, "v") == 0) return r->vel[r->dim == 2 ? 1 : 0];
  if (name && strcmp(name, "u") == 0 && r->dim == 2) return r->vel[0];
  return -1;
}

int afsim_runreader_has_field(const afsim_runreader *r, const char *name) {
  return field_dataset((afsim_runreader *)r, name) >= 0;
}

afsim_status afsim_runreader_fields(afsim_runreader *r, const char *name, long first, long count, double *out,
                                    afsim_error *err) {
  h5u_quiet();
  hid_t d = field_dataset(r, name);
  if (d < 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: no field '%s' in this file (A, I, and v (2D: u, v) when stored)", r->path, name ? name : "");
  if (first < 0 || count < 0 || first + count > r->nt)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: samples [%ld, %ld) of /%s outside [0, %ld)", r->path, first,
                           first + count, name, r->nt);
  if (count == 0) return AFSIM_OK;
  hsize_t start[3] = {(hsize_t)first, 0, 0}, cnt[3] = {(hsize_t)count, r->dim == 2 ? r->ny : r->nx, r->nx};
  int bad_sum;
  if (read_hyperslab(d, start, NULL, cnt, NULL, r->dim + 1, cnt, out, &bad_sum) < 0) {
    char what[96];
    snprintf(what, sizeof what, "samples [%ld, %ld)", first, first + count);
    return read_failed(err, r->path, name, what, bad_sum);
  }
  return AFSIM_OK;
}

afsim_status afsim_runreader_series(afsim_runreader *r, const char *name, size_t site, double *out,
                                    afsim_error *err) {
  h5u_quiet();
  hid_t d = field_dataset(r, name);
  if (d < 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: no field '%s' in this file (A, I, and v (2D: u, v) when stored)", r->path, name ? name : "");
  if (site >= r->npoints)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: point %zu outside the %zu grid points", r->path, site,
                           r->npoints);
  if (r->nt == 0) return AFSIM_OK;
  hsize_t start[3], cnt[3] = {(hsize_t)r->nt, 1, 1}, n = (hsize_t)r->nt;
  start[0] = 0;
  if (r->dim == 2) start[1] = site / r->nx, start[2] = site % r->nx;
  else start[1] = site;
  int bad_sum;
  if (read_hyperslab(d, start, NULL, cnt, NULL, 1, &n, out, &bad_sum) < 0) {
    char what[96];
    snprintf(what, sizeof what, "the series at point %zu", site);
    return read_failed(err, r->path, name, what, bad_sum);
  }
  return AFSIM_OK;
}

afsim_status afsim_runreader_section(afsim_runreader *r, const char *name, int iy, long first, long stride,
                                     long count, double *out, afsim_error *err) {
  h5u_quiet();
  hid_t d = field_dataset(r, name);
  if (d < 0) return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: no field '%s' in this file (A, I, and v (2D: u, v) when stored)", r->path, name ? name : "");
  if (iy < 0 || (hsize_t)iy >= r->ny)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: row %d outside the %llu rows", r->path, iy,
                           (unsigned long long)r->ny);
  if (stride < 1 || first < 0 || count < 0 || (count > 0 && first + (count - 1) * stride >= r->nt))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s: samples %ld + %ld k (k < %ld) of /%s outside [0, %ld)",
                           r->path, first, stride, count, name, r->nt);
  if (count == 0) return AFSIM_OK;
  hsize_t start[3] = {(hsize_t)first, 0, 0}, step[3] = {(hsize_t)stride, 1, 1};
  hsize_t cnt[3] = {(hsize_t)count, 1, r->nx}, block[3] = {1, 1, 1};
  if (r->dim == 2) start[1] = (hsize_t)iy;
  else cnt[1] = r->nx;
  hsize_t mdim[2] = {(hsize_t)count, r->nx};
  int bad_sum;
  if (read_hyperslab(d, start, step, cnt, block, 2, mdim, out, &bad_sum) < 0) {
    char what[96];
    if (r->dim == 2) snprintf(what, sizeof what, "row %d of samples %ld to %ld", iy, first, first + (count - 1) * stride);
    else snprintf(what, sizeof what, "samples %ld to %ld", first, first + (count - 1) * stride);
    return read_failed(err, r->path, name, what, bad_sum);
  }
  return AFSIM_OK;
}

afsim_status afsim_runreader_attr_string(afsim_runreader *r, const char *name, char *buf, size_t len,
                                         afsim_error *err) {
  h5u_quiet();
  return h5u_read_attr_string(r->file, name, buf, len, r->path, err);
}

afsim_status afsim_runreader_attr_double(afsim_runreader *r, const char *name, double *value, afsim_error *err) {
  h5u_quiet();
  return h5u_read_attr_double(r->file, name, value, r->path, err);
}

afsim_status afsim_runreader_checkpoint(afsim_runreader *r, afsim_checkpoint *ck, afsim_error *err) {
  h5u_quiet();
  return read_checkpoint(r->file, r->path, &r->cfg, ck, err);
}

/* ------------------------------------------------------------------ resuming */

/* Truncate /t, /A, /I (and the velocity) to n samples (later samples came after the checkpoint). */
static afsim_status truncate_samples(afsim_runfile *rf, long n, afsim_error *err) {
  hsize_t dims[3] = {(hsize_t)n, rf->dim == 2 ? rf->ny : rf->nx, rf->nx}, tdim = (hsize_t)n;
  if (H5Dset_extent(rf->t, &tdim) < 0 || H5Dset_extent(rf->A, dims) < 0 ||
      (rf->I >= 0 && H5Dset_extent(rf->I, dims) < 0) || (rf->vel[0] >= 0 && H5Dset_extent(rf->vel[0], dims) < 0) ||
      (rf->vel[1] >= 0 && H5Dset_extent(rf->vel[1], dims) < 0))
    return h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot truncate /t, /A, /I to %ld samples", n);
  rf->samples = n;
  return AFSIM_OK;
}

static afsim_status open_for_append(afsim_runfile *rf, afsim_config *cfg, afsim_checkpoint *ck, afsim_error *err) {
  hid_t fapl = make_fapl(1);
  rf->file = H5Fopen(rf->part, H5F_ACC_RDWR, fapl);
  if (fapl >= 0) H5Pclose(fapl);
  if (rf->file < 0) return h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot open for appending");
  afsim_status st = check_run_file(rf->file, rf->part, err);
  if (st == AFSIM_OK) st = read_config(rf->file, rf->part, cfg, err);
  if (st == AFSIM_OK) st = read_checkpoint(rf->file, rf->part, cfg, ck, err);
  if (st != AFSIM_OK) return st;
  set_shape(rf, cfg);
  rf->state_len = ck->len;
  int dim;
  hsize_t nx, ny;
  st = open_sample_datasets(rf->file, rf->part, &rf->t, &rf->A, &rf->I, &dim, &nx, &ny, err);
  if (st == AFSIM_OK) st = open_velocity(rf->file, rf->part, dim, rf->vel, err);
  if (st == AFSIM_OK && (dim != rf->dim || nx != rf->nx || ny != rf->ny))
    st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: /A does not match the stored grid", rf->part);
  if (st == AFSIM_OK) {
    hid_t dcpl = H5Dget_create_plist(rf->A);
    hsize_t cd[3] = {1, 1, 1};
    rf->rows = dcpl >= 0 && H5Pget_chunk(dcpl, 3, cd) >= 1 && cd[0] > 0 ? cd[0] : CHUNK_MAX_ROWS;
    if (dcpl >= 0) H5Pclose(dcpl);
  }
  rf->ck_u = H5Dopen2(rf->file, "checkpoint/u", H5P_DEFAULT);
  rf->ck_t = H5Dopen2(rf->file, "checkpoint/t", H5P_DEFAULT);
  rf->ck_step = H5Dopen2(rf->file, "checkpoint/step_index", H5P_DEFAULT);
  rf->ck_count = H5Dopen2(rf->file, "checkpoint/sample_count", H5P_DEFAULT);
  rf->ck_h = H5Dopen2(rf->file, "checkpoint/h", H5P_DEFAULT);
  rf->ck_active = H5Dopen2(rf->file, "checkpoint/active", H5P_DEFAULT);
  if (H5Lexists(rf->file, "checkpoint/grid", H5P_DEFAULT) > 0) rf->ck_grid = H5Dopen2(rf->file, "checkpoint/grid", H5P_DEFAULT);
  rf->ck_sum = H5Lexists(rf->file, "checkpoint/checksum", H5P_DEFAULT) > 0
                   ? H5Dopen2(rf->file, "checkpoint/checksum", H5P_DEFAULT) : -1;
  if (H5Lexists(rf->file, "checkpoint/used", H5P_DEFAULT) > 0) {
    rf->ck_used = H5Dopen2(rf->file, "checkpoint/used", H5P_DEFAULT);
    for (int k = 0; k < 2; k++) rf->slot_used[k] = slot_used(rf->file, k, rf->state_len);
  }
  int64_t slot = -1;
  if (st == AFSIM_OK && H5Dread(rf->ck_active, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &slot) < 0)
    st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot read /checkpoint/active");
  int64_t gv[4] = {0, 0, 0, 0};
  if (st == AFSIM_OK && rf->ck_grid >= 0 && (slot == 0 || slot == 1)) {
    if (H5Dread(rf->ck_grid, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, gv) < 0)
      st = h5u_fail(err, AFSIM_ERR_IO, rf->part, "cannot read /checkpoint/grid");
    rf->grid[0] = (int)gv[2 * slot];
    rf->grid[1] = (int)gv[2 * slot + 1];
  }
  rf->active_slot = (int)slot;
  if (st == AFSIM_OK && h5u_read_attr_string(rf->file, "status", rf->old_status, sizeof rf->old_status, rf->part,
                                             NULL) != AFSIM_OK)
    snprintf(rf->old_status, sizeof rf->old_status, "interrupted");
  H5Eclear2(H5E_DEFAULT);
  if (st == AFSIM_OK) {
    /* Samples after the checkpoint are dropped when writing starts (start_writing). */
    long long have = common_extent(rf->t, rf->A, rf->I, rf->vel);
    if (have < ck->sample_count)
      st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: checkpoint after sample %ld, but the file holds %lld samples",
                           rf->part, ck->sample_count, have);
    rf->samples = rf->flushed = rf->orig_samples = ck->sample_count;
  }
  if (st == AFSIM_OK) st = make_sample_space(rf, err);
  return st;
}

afsim_status afsim_runfile_reopen(afsim_runfile **rfp, const char *path, afsim_config *cfg, afsim_checkpoint *ck,
                                  afsim_error *err) {
  h5u_quiet();
  *rfp = NULL;
  if (!path || !*path) return afsim_error_set(err, AFSIM_ERR_INPUT, "empty run file name");
  afsim_runfile *rf = new_runfile();
  if (!rf) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  /* Final name and .part name, whichever was given. */
  afsim_status st = AFSIM_OK;
  size_t n = strlen(path);
  if (n >= sizeof rf->path) st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: path too long", path);
  else if (ends_with(path, ".part")) {
    snprintf(rf->path, sizeof rf->path, "%.*s", (int)(n - 5), path);
    snprintf(rf->part, sizeof rf->part, "%s", path);
  } else {
    snprintf(rf->path, sizeof rf->path, "%s", path);
    snprintf(rf->part, sizeof rf->part, "%s.part", path);
  }
  /* Where the run is now: under the final name (it was closed: complete, interrupted or
   * failed) or under the .part name (its process was killed). Both exist only when a
   * later run to the same name was killed, so the newer file is the one to continue. */
  const char *source = NULL;
  if (st == AFSIM_OK) {
    long long t_final = mtime_ns(rf->path), t_part = mtime_ns(rf->part);
    if (t_part >= 0 && t_part >= t_final) source = rf->part;
    else if (t_final >= 0) source = rf->path;
    else st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: no such run file (nor %s)", rf->path, rf->part);
  }
  /* Refuse a file that a live process is writing (HDF5 alone would let this open go
   * through once that writer is in SWMR mode). */
  if (st == AFSIM_OK) st = check_regular(source, err);
  if (st == AFSIM_OK) st = lock_run_file(source, 0, &rf->lock_fd, err);
  if (st == AFSIM_OK && !ck->u) {
    /* First call: the length of the state, and the configuration; nothing changes. */
    unlock_run_file(rf);
    afsim_runreader *r;
    st = afsim_runreader_open(&r, source, err);
    if (st == AFSIM_OK) {
      st = afsim_runreader_checkpoint(r, ck, err);
      if (st == AFSIM_OK) *cfg = r->cfg;
      afsim_runreader_close(r);
    }
    free(rf);
    return st;
  }
  int moved = 0;
  if (st == AFSIM_OK && source == rf->path) {
    if (rename(rf->path, rf->part) != 0)
      st = afsim_error_set(err, AFSIM_ERR_IO, "%s: cannot rename to %s (%s)", rf->path, rf->part, strerror(errno));
    else moved = 1;
  }
  if (st == AFSIM_OK) st = open_for_append(rf, cfg, ck, err);
  if (st != AFSIM_OK) {
    close_objects(rf);
    H5Eclear2(H5E_DEFAULT);
    if (moved) rename(rf->part, rf->path); /* leave the file where it was */
    unlock_run_file(rf);
    free(rf);
    return st;
  }
  rf->resumed = 1;
  rf->moved = moved;
  *rfp = rf;
  return AFSIM_OK;
}
