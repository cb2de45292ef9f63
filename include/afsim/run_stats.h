/* afsim/run_stats.h - the one list of a run's statistics: the attributes of a run file
 * (afsim_simulate), the keys of `afsim run --json`, the columns of a sweep's runs table, the
 * values `afsim paper` keeps of each run, and the Python module's result all walk it, in
 * this order. The resolution record of a refining run (domain.refine = auto; docs/numerics.md)
 * is part of it, so that every place that reports a run also says on what grid it was
 * resolved and how low I went. */
#ifndef AFSIM_RUN_STATS_H
#define AFSIM_RUN_STATS_H

#include <stddef.h>

#include "afsim/run.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Which runs have a statistic. */
typedef enum afsim_run_stat_scope {
  AFSIM_STAT_ALL = 0,     /* every run */
  AFSIM_STAT_REFINED,     /* runs with domain.refine = auto (afsim_run_result.refined) */
  AFSIM_STAT_REFINED_2D   /* refining 2D runs */
} afsim_run_stat_scope;

typedef struct afsim_run_stat {
  const char *name;                         /* "steps", "rejected", ... (attribute and column name) */
  const char *name_2d;                      /* its name in 2D where that differs ("Nx_used_max"), else NULL */
  int integer;                              /* 1: a count (steps, rejected, rhs_evals, refinements) */
  int wall;                                 /* 1: wall-clock time (differs between executions) */
  afsim_run_stat_scope scope;
  double (*get)(const afsim_run_result *r); /* its value */
} afsim_run_stat;

/* steps, rejected, rhs_evals, wall_s, t_end, A_min, A_max, I_mass_drift, tail_fraction_max, I_min,
 * then the resolution record: N_used_max (2D: Nx_used_max), Ny_used_max (2D), refinements,
 * coarsenings, solver_tail_max, solver_A_min, solver_I_min. */
size_t afsim_run_stat_count(void);
const afsim_run_stat *afsim_run_stat_at(size_t i); /* NULL when i >= count */

/* The statistic's name in a run of dimension dim (1 or 2). */
const char *afsim_run_stat_name(const afsim_run_stat *s, int dim);

/* 1 when a run of dimension dim with result r has the statistic (its scope), else 0: the
 * run file and the JSON summary leave it out; tables that have a column for it hold NAN. */
int afsim_run_stat_applies(const afsim_run_stat *s, const afsim_run_result *r, int dim);

/* The value, or NAN where the statistic does not apply. */
double afsim_run_stat_value(const afsim_run_stat *s, const afsim_run_result *r, int dim);

#ifdef __cplusplus
}
#endif
#endif
