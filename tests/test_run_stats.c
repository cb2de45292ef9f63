/* The one list of run statistics (afsim/run_stats.h): every value comes from its own field of
 * the result, names are unique and take their 2D form in 2D, and the resolution record
 * applies to refining runs only (NAN elsewhere). */
#include <math.h>
#include <string.h>

#include "afsim/run_stats.h"
#include "testutil.h"

/* The statistic named name (in dimension dim), or NULL. */
static const afsim_run_stat *find(const char *name, int dim) {
  for (size_t i = 0; i < afsim_run_stat_count(); i++)
    if (strcmp(afsim_run_stat_name(afsim_run_stat_at(i), dim), name) == 0) return afsim_run_stat_at(i);
  return NULL;
}

/* A result whose every field has its own value. */
static afsim_run_result distinct_result(int refined) {
  afsim_run_result r;
  memset(&r, 0, sizeof r);
  r.stats.steps = 11, r.stats.rejected = 12, r.stats.rhs_evals = 13, r.stats.wall_s = 14.5, r.stats.t_end = 15.5;
  r.A_min = 16.5, r.A_max = 17.5, r.I_mass_drift = 18.5, r.tail_fraction_max = 19.5, r.I_min = -20.5;
  r.refined = refined, r.n_used_max[0] = 2048, r.n_used_max[1] = 512, r.refinements = 23, r.coarsenings = 24;
  r.solver_tail_max = 25.5, r.solver_A_min = 26.5, r.solver_I_min = -27.5;
  return r;
}

static void test_values(void) {
  const struct { const char *name; double value; int refined_only; } expect[] = {
      {"steps", 11, 0},          {"rejected", 12, 0},         {"rhs_evals", 13, 0},     {"wall_s", 14.5, 0},
      {"t_end", 15.5, 0},        {"A_min", 16.5, 0},          {"A_max", 17.5, 0},       {"I_mass_drift", 18.5, 0},
      {"tail_fraction_max", 19.5, 0}, {"I_min", -20.5, 0},    {"N_used_max", 2048, 1},  {"refinements", 23, 1},
      {"coarsenings", 24, 1},    {"solver_tail_max", 25.5, 1}, {"solver_A_min", 26.5, 1}, {"solver_I_min", -27.5, 1},
  };
  size_t n = sizeof expect / sizeof expect[0];
  CHECK(afsim_run_stat_count() == n + 1); /* and Ny_used_max */
  afsim_run_result on = distinct_result(1), off = distinct_result(0);
  for (size_t k = 0; k < n; k++) {
    const afsim_run_stat *s = find(expect[k].name, 1);
    CHECK_MSG(s != NULL, "%s missing", expect[k].name);
    if (!s) continue;
    CHECK_MSG(s->get(&on) == expect[k].value, "%s = %g", expect[k].name, s->get(&on));
    CHECK(afsim_run_stat_value(s, &on, 1) == expect[k].value);
    CHECK(afsim_run_stat_applies(s, &off, 1) == !expect[k].refined_only);
    CHECK(expect[k].refined_only ? isnan(afsim_run_stat_value(s, &off, 1))
                                 : afsim_run_stat_value(s, &off, 1) == expect[k].value);
  }
  /* the counts are integers, wall_s is the one wall-clock value */
  CHECK(find("steps", 1)->integer && find("refinements", 1)->integer && !find("I_min", 1)->integer);
  for (size_t i = 0; i < afsim_run_stat_count(); i++)
    CHECK(afsim_run_stat_at(i)->wall == (strcmp(afsim_run_stat_at(i)->name, "wall_s") == 0));
  CHECK(afsim_run_stat_at(afsim_run_stat_count()) == NULL);
}

static void test_dimensions(void) {
  afsim_run_result on = distinct_result(1);
  /* 2D: the grid is Nx_used_max and Ny_used_max; 1D has N_used_max and no Ny */
  CHECK(find("Nx_used_max", 2) && !find("N_used_max", 2) && !find("Nx_used_max", 1));
  const afsim_run_stat *ny = find("Ny_used_max", 2);
  CHECK(ny && ny->get(&on) == 512 && afsim_run_stat_applies(ny, &on, 2) && !afsim_run_stat_applies(ny, &on, 1));
  CHECK(find("Nx_used_max", 2)->get(&on) == 2048);
  for (int dim = 1; dim <= 2; dim++)
    for (size_t i = 0; i < afsim_run_stat_count(); i++)
      for (size_t j = 0; j < i; j++)
        CHECK_MSG(strcmp(afsim_run_stat_name(afsim_run_stat_at(i), dim), afsim_run_stat_name(afsim_run_stat_at(j), dim)),
                  "%s twice", afsim_run_stat_name(afsim_run_stat_at(i), dim));
}

int main(void) {
  test_values();
  test_dimensions();
  return TEST_SUMMARY();
}
