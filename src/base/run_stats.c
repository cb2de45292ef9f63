/* The one list of run statistics (afsim/run_stats.h). */
#include "afsim/run_stats.h"

#include <math.h>

static double steps(const afsim_run_result *r) { return (double)r->stats.steps; }
static double rejected(const afsim_run_result *r) { return (double)r->stats.rejected; }
static double rhs_evals(const afsim_run_result *r) { return (double)r->stats.rhs_evals; }
static double wall_s(const afsim_run_result *r) { return r->stats.wall_s; }
static double t_end(const afsim_run_result *r) { return r->stats.t_end; }
static double a_min(const afsim_run_result *r) { return r->A_min; }
static double a_max(const afsim_run_result *r) { return r->A_max; }
static double i_mass_drift(const afsim_run_result *r) { return r->I_mass_drift; }
static double tail_fraction_max(const afsim_run_result *r) { return r->tail_fraction_max; }
static double i_min(const afsim_run_result *r) { return r->I_min; }
static double n_used_max(const afsim_run_result *r) { return r->n_used_max[0]; }
static double ny_used_max(const afsim_run_result *r) { return r->n_used_max[1]; }
static double refinements(const afsim_run_result *r) { return (double)r->refinements; }
static double coarsenings(const afsim_run_result *r) { return (double)r->coarsenings; }
static double solver_tail_max(const afsim_run_result *r) { return r->solver_tail_max; }
static double solver_a_min(const afsim_run_result *r) { return r->solver_A_min; }
static double solver_i_min(const afsim_run_result *r) { return r->solver_I_min; }

static const afsim_run_stat stats[] = {
    {.name = "steps", .integer = 1, .get = steps},
    {.name = "rejected", .integer = 1, .get = rejected},
    {.name = "rhs_evals", .integer = 1, .get = rhs_evals},
    {.name = "wall_s", .wall = 1, .get = wall_s},
    {.name = "t_end", .get = t_end},
    {.name = "A_min", .get = a_min},
    {.name = "A_max", .get = a_max},
    {.name = "I_mass_drift", .get = i_mass_drift},
    {.name = "tail_fraction_max", .get = tail_fraction_max},
    {.name = "I_min", .get = i_min}, /* over the stored samples */
    /* the resolution record: the largest solver grid, how often the grid changed, and the
     * extremes the watch saw on the solver's own grid */
    {.name = "N_used_max", .name_2d = "Nx_used_max", .scope = AFSIM_STAT_REFINED, .get = n_used_max},
    {.name = "Ny_used_max", .scope = AFSIM_STAT_REFINED_2D, .get = ny_used_max},
    {.name = "refinements", .integer = 1, .scope = AFSIM_STAT_REFINED, .get = refinements},
    {.name = "coarsenings", .integer = 1, .scope = AFSIM_STAT_REFINED, .get = coarsenings},
    {.name = "solver_tail_max", .scope = AFSIM_STAT_REFINED, .get = solver_tail_max},
    {.name = "solver_A_min", .scope = AFSIM_STAT_REFINED, .get = solver_a_min},
    {.name = "solver_I_min", .scope = AFSIM_STAT_REFINED, .get = solver_i_min},
};

size_t afsim_run_stat_count(void) { return sizeof stats / sizeof stats[0]; }

const afsim_run_stat *afsim_run_stat_at(size_t i) { return i < afsim_run_stat_count() ? &stats[i] : NULL; }

const char *afsim_run_stat_name(const afsim_run_stat *s, int dim) {
  return dim == 2 && s->name_2d ? s->name_2d : s->name;
}

int afsim_run_stat_applies(const afsim_run_stat *s, const afsim_run_result *r, int dim) {
  switch (s->scope) {
    case AFSIM_STAT_REFINED: return r->refined != 0;
    case AFSIM_STAT_REFINED_2D: return r->refined != 0 && dim == 2;
    default: return 1;
  }
}

double afsim_run_stat_value(const afsim_run_stat *s, const afsim_run_result *r, int dim) {
  return afsim_run_stat_applies(s, r, dim) ? s->get(r) : NAN;
}
