/* The one list of run statistics (afsim/run_stats.h). */
#include "afsim/run_stats.h"

static double steps(const afsim_run_result *r) { return (double)r->stats.steps; }
static double rejected(const afsim_run_result *r) { return (double)r->stats.rejected; }
static double rhs_evals(const afsim_run_result *r) { return (double)r->stats.rhs_evals; }
static double wall_s(const afsim_run_result *r) { return r->stats.wall_s; }
static double t_end(const afsim_run_result *r) { return r->stats.t_end; }
static double a_min(const afsim_run_result *r) { return r->A_min; }
static double a_max(const afsim_run_result *r) { return r->A_max; }
static double i_mass_drift(const afsim_run_result *r) { return r->I_mass_drift; }
static double tail_fraction_max(const afsim_run_result *r) { return r->tail_fraction_max; }

static const afsim_run_stat stats[] = {
    {"steps", 1, 0, steps},
    {"rejected", 1, 0, rejected},
    {"rhs_evals", 1, 0, rhs_evals},
    {"wall_s", 0, 1, wall_s},
    {"t_end", 0, 0, t_end},
    {"A_min", 0, 0, a_min},
    {"A_max", 0, 0, a_max},
    {"I_mass_drift", 0, 0, i_mass_drift},
    {"tail_fraction_max", 0, 0, tail_fraction_max},
};

size_t afsim_run_stat_count(void) { return sizeof stats / sizeof stats[0]; }

const afsim_run_stat *afsim_run_stat_at(size_t i) { return i < afsim_run_stat_count() ? &stats[i] : NULL; }
