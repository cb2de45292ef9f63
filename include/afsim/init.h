/* afsim/init.h - initial conditions (init.type): THE registry of named initial conditions.
 *
 * Each entry is a name (the value of init.type), a one-line summary, the init.* keys it
 * reads, an optional check (run by afsim_config_finalize, so a bad combination is refused
 * before anything is computed) and the function that fills the fields A and I on the grid
 * of a model. The configuration table takes the allowed names of init.type from here
 * (afsim_init_name), and refuses an init.* key that the chosen type does not read.
 * Adding an initial condition is one function and one line in the table of src/core/init.c
 * (docs/architecture.md, "A new initial condition"). Part of the run layer: it sits above
 * the model (it fills a model's state) and reads run files (init.type = file). */
#ifndef AFSIM_INIT_H
#define AFSIM_INIT_H

#include "afsim/config.h"
#include "afsim/pde.h"
#include "afsim/rng.h"
#include "afsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct afsim_init_type {
  const char *name;    /* init.type = NAME */
  const char *summary; /* one line for --help and the documentation */
  const char *keys;    /* the init.* keys it reads (besides init.amp), comma-separated, e.g. "n,m" */
  /* Checks of the finalized configuration that only this type needs (NULL: none). */
  afsim_status (*check)(const afsim_config *cfg, afsim_error *err);
  /* Fill A and I (npoints of pde each, physical space) from cfg. */
  afsim_status (*fill)(const afsim_config *cfg, afsim_pde *pde, double *A, double *Iv, afsim_error *err);
} afsim_init_type;

/* Number of registered initial conditions, entry i (NULL when i >= count), and the one
 * named NAME (NULL if none). */
int afsim_init_count(void);
const afsim_init_type *afsim_init_at(int i);
const afsim_init_type *afsim_init_lookup(const char *name);

/* Name of entry i, NULL past the last: the list of allowed values of init.type. */
const char *afsim_init_name(int i);

/* 1 if init.type = type reads the key init.KEY (KEY without "init."). */
int afsim_init_reads(const afsim_init_type *type, const char *key);

/* Fill the spectral state u of pde with cfg's initial condition (init.type). */
afsim_status afsim_initial_condition(const afsim_config *cfg, afsim_pde *pde, double *u, afsim_error *err);

/* init.type = file: read the fields A and I (npoints of pde each) of the sample of
 * init.file at init.time (last sample when unset); src/core/init_file.c. */
afsim_status afsim_init_from_file(const afsim_config *cfg, afsim_pde *pde, double *A, double *Iv, afsim_error *err);

#ifdef __cplusplus
}
#endif
#endif
