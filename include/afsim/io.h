/* afsim/io.h - HDF5 run files: written incrementally, crash-safe, resumable; and read back.
 *
 * Layout of a run file (1D; 2D adds /y and stores fields as [nt][Ny][Nx]):
 *   /t   [nt]        sample times, extendible
 *   /x   [N]         grid (x_j = j L / N)          /y [Ny] in 2D
 *   /A   [nt][N]     species A, chunked, extendible
 *   /I   [nt][N]     species I
 *   /checkpoint/     what an exact --resume needs: u [2][len] (spectral state), t [2],
 *                    step_index [2], sample_count [2], h [2] (adaptive step) in two
 *                    slots, active (the valid slot, -1 before the first checkpoint),
 *                    attribute scheme; a checkpoint is written into the other slot and
 *                    only then made active (docs/io.md); grid [2][2]: the solver's grid
 *                    (nx, ny) of each slot (domain.refine = auto; 0, 0 otherwise)
 *   /resolution/     domain.refine = auto: t [n], N [n] (2D: Nx, Ny): the solver's grid from
 *                    each time on (written at close; docs/numerics.md)
 * Root attributes: every configuration key by its dotted name ("model.Pe", ...; numbers as
 * doubles or integers, strings as strings), "afsim_version", "config" (the resolved INI
 * text), "status" ("running" while written; then "complete", "interrupted" or
 * "failed: <message>") and the run statistics (steps, rejected, rhs_evals, wall_s, ...).
 *
 * A file is written under PATH.part and renamed to PATH by afsim_runfile_close(), so no
 * half-written file appears under the final name. Samples are flushed (HDF5 SWMR mode, so
 * the .part file stays readable) at least once per second of wall time and at every
 * checkpoint: a run killed outright keeps its flushed samples under PATH.part, which
 * afsim_runfile_reopen() accepts. One process writes a file at a time (creating or
 * resuming a file another live process writes is AFSIM_ERR_INPUT). Memory use does not
 * grow with the number of samples. Layout and guarantees in detail: docs/io.md. */
#ifndef AFSIM_IO_H
#define AFSIM_IO_H

#include <stddef.h>

#include "afsim/config.h"
#include "afsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* State needed to continue a run exactly. */
typedef struct afsim_checkpoint {
  size_t len;             /* doubles in u */
  double *u;              /* spectral state (caller-owned buffer of len doubles) */
  double t;               /* time of the state */
  long long step_index;   /* fixed-step schemes: steps taken since t = 0 */
  long sample_count;      /* samples in the file up to and including the one at t */
  double h;               /* adaptive schemes: the step to try next */
  size_t used;            /* values of u that hold the state (0: all len); the rest are zeros: a
                             refining run's state on a grid coarser than its finest. Only these
                             are written; a reopened checkpoint sets it and zeroes the rest */
} afsim_checkpoint;

typedef struct afsim_runfile afsim_runfile;

/* Create PATH.part for writing: datasets, the grid (x; y NULL in 1D), every key of cfg as
 * an attribute, afsim_version, config_text, status "running". Fails with AFSIM_ERR_INPUT
 * when the directory is not writable (nothing is left behind). state_len is the length
 * of the checkpoint state. */
afsim_status afsim_runfile_create(afsim_runfile **rf, const char *path, const afsim_config *cfg,
                                  const char *config_text, const double *x, const double *y, size_t state_len,
                                  afsim_error *err);

/* Open an existing run (PATH, or PATH.part, or a path ending in .part) to append to it:
 * the file is moved to PATH.part, its samples after the checkpoint are dropped, and the
 * checkpoint is returned (ck->u must have room for ck->len doubles; call with ck->u NULL
 * first to learn len: then everything but the state is filled and the file is not
 * touched). cfg receives the configuration stored in the file. The checkpoint is checked
 * first (its checksum, its sample count and time against /t, its step against time.dt):
 * an inconsistent one is AFSIM_ERR_INPUT naming what is inconsistent, and the file is
 * left exactly as it was. */
afsim_status afsim_runfile_reopen(afsim_runfile **rf, const char *path, afsim_config *cfg, afsim_checkpoint *ck,
                                  afsim_error *err);

/* Append one sample (A and I, npoints each). */
afsim_status afsim_runfile_append(afsim_runfile *rf, double t, const double *A, const double *Iv, afsim_error *err);

/* Append one sample with the velocity: vel holds dim * npoints doubles, the x component
 * then (2D) the y component, as afsim_pde_velocity() gives them; it may be NULL only
 * when the file stores no velocity (output.fields). afsim_runfile_append is this with
 * vel NULL. */
afsim_status afsim_runfile_append_velocity(afsim_runfile *rf, double t, const double *A, const double *Iv,
                                           const double *vel, afsim_error *err);
/* 1 if the file stores the velocity (output.fields has v, u or velocity). */
int afsim_runfile_stores_velocity(const afsim_runfile *rf);
/* Dataset name of velocity component c (0: x, 1: y): "v" in 1D, "u" / "v" in 2D. */
const char *afsim_run_velocity_name(int dim, int component);

/* The XDMF sidecar of a run file: RUN.h5 (or RUN.h5.part, RUN.hdf5) -> RUN.xmf, into buf.
 * Every run file has one, rewritten as samples are flushed (naming RUN.h5.part while the
 * run is written) and at close (naming RUN.h5); see docs/io.md. Returns 0 if it does not fit. */
int afsim_xdmf_sidecar_name(const char *run_path, char *buf, size_t len);

/* Store the checkpoint (overwrites the previous one) and flush. */
afsim_status afsim_runfile_checkpoint(afsim_runfile *rf, const afsim_checkpoint *ck, afsim_error *err);

/* Solver grid stored with the following checkpoints (domain.refine = auto: the state u of a
 * checkpoint holds the 4 nmodes values of this grid first, zeros after; len is the room for
 * the finest grid). afsim_runfile_checkpoint_grid gives the grid of the checkpoint that
 * afsim_runfile_reopen returned (0, 0: not recorded, older files: the configured grid). */
void afsim_runfile_set_checkpoint_grid(afsim_runfile *rf, int nx, int ny);
void afsim_runfile_checkpoint_grid(const afsim_runfile *rf, int *nx, int *ny);

/* The resolution record of a run (domain.refine): n entries (t_i, nx_i, ny_i), the solver
 * grid from t_i on (ny NULL or 1 in 1D), written at close as /resolution/t and
 * /resolution/N (1D) or /resolution/Nx, /resolution/Ny (2D). Replaces an earlier record. */
afsim_status afsim_runfile_set_resolution(afsim_runfile *rf, size_t n, const double *t, const int *nx, const int *ny,
                                          afsim_error *err);
/* Reserve disk space (fallocate, keeping the file's size) for `more` samples beyond those
 * written, with room for the chunks, the index and the attributes to come, so that a
 * disk filled meanwhile (by anyone) cannot fail the run's writes; given back at close.
 * AFSIM_ERR_INPUT naming the bytes when the file system has not that much free; AFSIM_OK
 * without reserving where the file system cannot reserve. Call before the run starts:
 * the file is not changed otherwise. */
afsim_status afsim_runfile_reserve(afsim_runfile *rf, long more, afsim_error *err);

/* Number of samples written so far. */
long afsim_runfile_samples(const afsim_runfile *rf);

/* Root attributes to store (written by close at the latest; setting one again replaces it). */
afsim_status afsim_runfile_set_attr_double(afsim_runfile *rf, const char *name, double value, afsim_error *err);
afsim_status afsim_runfile_set_attr_string(afsim_runfile *rf, const char *name, const char *value, afsim_error *err);

/* Set "status", write pending attributes, close, and rename PATH.part to PATH.
 * final_path (may be NULL) receives the final name. */
afsim_status afsim_runfile_close(afsim_runfile *rf, const char *status, char *final_path, size_t final_len,
                                 afsim_error *err);

/* Give up on the file without writing anything more. A file made by
 * afsim_runfile_create is deleted (the run never started). A file opened by
 * afsim_runfile_reopen is kept under its previous name and status; if nothing was
 * appended or checkpointed since the reopen, it is exactly as it was (reopen defers
 * dropping the samples after the checkpoint to the first append, checkpoint or close). */
void afsim_runfile_discard(afsim_runfile *rf);

/* ---- reading ---- */

typedef struct afsim_runreader afsim_runreader;

/* Read every string attribute of every object of the HDF5 file at path as afsim's readers
 * read strings, each variable-length one after checking that the global heap collection
 * holding it is as HDF5 writes it (HDF5 1.10 trusts its sizes, and a flipped byte there
 * crashes H5HG_read). For callers that read a whole file with the HDF5 API themselves (the
 * Python module) and for tests of damaged files. AFSIM_ERR_INPUT "PATH: corrupt file: ..."
 * (an object or attribute that cannot be opened or read) or "cannot open". */
afsim_status afsim_h5_check_strings(const char *path, afsim_error *err);

/* Open a run file for reading. AFSIM_ERR_INPUT if it is not an afsim run (no
 * afsim_version attribute or missing /t, /A, /I), naming what is missing. */
afsim_status afsim_runreader_open(afsim_runreader **r, const char *path, afsim_error *err);
void afsim_runreader_close(afsim_runreader *r);

long afsim_runreader_nt(const afsim_runreader *r);                 /* samples */
size_t afsim_runreader_npoints(const afsim_runreader *r);          /* points per sample */
int afsim_runreader_dim(const afsim_runreader *r);                 /* 1 or 2 */
void afsim_runreader_shape(const afsim_runreader *r, int *nx, int *ny); /* ny = 1 in 1D */
/* The configuration stored in the file (parsed from its "config" attribute, finalized). */
const afsim_config *afsim_runreader_config(const afsim_runreader *r);

/* 1 if the file has field name ("A", "I", and when stored "v", 2D "u"). */
int afsim_runreader_has_field(const afsim_runreader *r, const char *name);

/* All sample times (nt doubles). */
afsim_status afsim_runreader_times(afsim_runreader *r, double *t, afsim_error *err);
/* Grid coordinates x (nx doubles) and, in 2D, y (ny doubles; y may be NULL). */
afsim_status afsim_runreader_grid(afsim_runreader *r, double *x, double *y, afsim_error *err);
/* Samples [first, first + count) of field "A" or "I" (or a stored velocity "v", 2D "u")
 * as count * npoints doubles. */
afsim_status afsim_runreader_fields(afsim_runreader *r, const char *name, long first, long count, double *out,
                                    afsim_error *err);
/* Row iy of field name ("A" or "I") for the samples first, first + stride, ...
 * (count of them): count * nx doubles. In 2D the row is the horizontal section
 * y = y[iy]; in 1D iy must be 0 and the row is the whole sample. Memory is that of
 * the selected rows (plus HDF5's small chunk cache), so long runs can be read in blocks
 * or decimated in time (HDF5 still reads every chunk that holds a selected row). */
afsim_status afsim_runreader_section(afsim_runreader *r, const char *name, int iy, long first, long stride,
                                     long count, double *out, afsim_error *err);
/* The time series of field name at point index site (nt doubles). */
afsim_status afsim_runreader_series(afsim_runreader *r, const char *name, size_t site, double *out,
                                    afsim_error *err);
/* A root string attribute (e.g. "status"); AFSIM_ERR_INPUT if absent. */
afsim_status afsim_runreader_attr_string(afsim_runreader *r, const char *name, char *buf, size_t len,
                                         afsim_error *err);
/* A root numeric attribute; AFSIM_ERR_INPUT if absent. */
afsim_status afsim_runreader_attr_double(afsim_runreader *r, const char *name, double *value, afsim_error *err);
/* The resolution record (afsim_runfile_set_resolution): at most cap entries into t, nx,
 * ny (ny may be NULL); *n = 0 for files without one (refine = off, older files). */
afsim_status afsim_runreader_resolution(afsim_runreader *r, size_t cap, size_t *n, double *t, int *nx, int *ny,
                                        afsim_error *err);
/* The checkpoint (as afsim_runfile_reopen; ck->u NULL: only len). */
afsim_status afsim_runreader_checkpoint(afsim_runreader *r, afsim_checkpoint *ck, afsim_error *err);

/* ---- small result files (phase diagrams, Galerkin runs, analyses) ----
 * Written under PATH.part and renamed at close, like run files. Datasets are written
 * whole; attributes at any time before close. */
typedef struct afsim_h5out afsim_h5out;

/* Create the file; with cfg (may be NULL) every key of cfg is stored as a root attribute,
 * with afsim_version always, and config_text (may be NULL) as "config". */
afsim_status afsim_h5out_create(afsim_h5out **o, const char *path, const afsim_config *cfg, const char *config_text,
                                afsim_error *err);
/* A double dataset of rank 1..3 with the given dimensions (name may contain groups: "svd/sigma"). */
afsim_status afsim_h5out_doubles(afsim_h5out *o, const char *name, int rank, const size_t *dims, const double *data,
                                 afsim_error *err);
/* An int8 dataset (class maps). */
afsim_status afsim_h5out_int8(afsim_h5out *o, const char *name, int rank, const size_t *dims, const signed char *data,
                              afsim_error *err);
/* A dataset of strings (n entries). */
afsim_status afsim_h5out_strings(afsim_h5out *o, const char *name, size_t n, const char *const *values,
                                 afsim_error *err);
/* Append one row of ncols doubles to the extendible, chunked 2D dataset name ([rows][ncols],
 * created on the first call), so long time series keep memory flat. */
afsim_status afsim_h5out_append_row(afsim_h5out *o, const char *name, size_t ncols, const double *row,
                                    afsim_error *err);
/* units and long_name attributes of dataset name (written at close). Every dataset not
 * described gets units "1" (the model is dimensionless; not string datasets) and a
 * long_name at close. */
afsim_status afsim_h5out_describe(afsim_h5out *o, const char *name, const char *units, const char *long_name,
                                  afsim_error *err);
/* Make the 1D dataset scale an HDF5 dimension scale of dimension dim of dataset (at
 * close, so either may be written later); xarray and h5dump then name the axis. */
afsim_status afsim_h5out_scale(afsim_h5out *o, const char *dataset, unsigned dim, const char *scale,
                               afsim_error *err);
/* Flush what was written so far to disk. */
afsim_status afsim_h5out_flush(afsim_h5out *o, afsim_error *err);
/* Root attributes. */
afsim_status afsim_h5out_attr_double(afsim_h5out *o, const char *name, double value, afsim_error *err);
afsim_status afsim_h5out_attr_string(afsim_h5out *o, const char *name, const char *value, afsim_error *err);
/* Close and rename to the final name; on error the temporary file is removed. */
afsim_status afsim_h5out_close(afsim_h5out *o, afsim_error *err);
/* Close and delete without renaming. */
void afsim_h5out_discard(afsim_h5out *o);

#ifdef __cplusplus
}
#endif
#endif
