/* The classifier on real runs of the paper's named cases, and the Lyapunov exponent of
 * whole runs (afsim_simulate with opts.lyapunov = 1):
 *   Pe = 18, beta = 3         pulsatory (Fig. 1b)           L = 150, N = 512, t in [150, 300]
 *   Pe = 13, beta = 1.2       chimera (Fig. 6)              L = 150, N = 512, t in [150, 300]
 *   Pe = 20, beta = 1.2       merging-emerging (Fig. 10)     L = 75, N = 512, 2/3 dealiasing, t in [150, 300]
 *   Pe = 48, beta = 3         chaotic (Figs. 4e-h, 1d)      L = 75, N = 512, 2/3 dealiasing, t in [100, 200]
 *   Pe = 8, beta = 3          decays: lambda_max < 0 (domain.refine = auto; the others: off, see main)
 * R = 1, alpha = 0.1, a Gaussian bump at the centre, samples every 0.2. Pe = 20 and 48
 * need dx = L / 512 at L = 75 (the paper's dx at N = 1024) or they blow up; half the
 * paper's L keeps their patterns (docs/analysis.md shows both sizes). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/analysis.h"
#include "afsim/lsa.h"
#include "afsim/run.h"
#include "testutil.h"

/* Run one case and classify its window; returns the class (-1 on failure). */
static int run_case(const char *name, const char *sets, double tmin, int lyapunov, double *lambda) {
  afsim_config cfg;
  afsim_error err;
  afsim_config_defaults(&cfg);
  char buf[512];
  snprintf(buf, sizeof buf, "%s", sets);
  for (char *tok = strtok(buf, " "); tok; tok = strtok(NULL, " "))
    if (afsim_config_set(&cfg, tok, &err) != AFSIM_OK) {
      fprintf(stderr, "%s: %s\n", name, err.msg);
      return -1;
    }
  if (afsim_config_finalize(&cfg, &err) != AFSIM_OK) return -1;
  size_t np = (size_t)cfg.domain.N;
  test_collector c = {.tmin = tmin, .cap = (size_t)((cfg.time.T - tmin) / cfg.output.every) + 2};
  c.kymo = malloc(c.cap * np * sizeof(double));
  afsim_run_opts ro = {.no_file = 1, .png = "", .on_sample = test_collect, .sample_ctx = &c, .lyapunov = lyapunov,
                       .lyapunov_transient = tmin / 2};
  afsim_run_result res;
  afsim_status rc = afsim_simulate(&cfg, &ro, &res, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s: %s", name, err.msg);
  int cls = -1;
  if (rc == AFSIM_OK) {
    afsim_classification out;
    if (lambda) *lambda = res.lyapunov;
    rc = afsim_classify(c.kymo, c.nt, np, cfg.output.every, cfg.domain.L, lyapunov ? res.lyapunov : NAN, NULL, &out,
                        &err);
    CHECK_MSG(rc == AFSIM_OK, "%s: %s", name, err.msg);
    if (rc == AFSIM_OK) {
      cls = (int)out.cls;
      printf("%-22s %-17s lambda %-9.4g recurrence %.3f S %.3f [%.3f, %.3f] domain %.3f persistence %.2f merging %ld "
             "emerging %ld rate %.3f (%.1f s)\n",
             name, afsim_class_name(out.cls), res.lyapunov, out.recurrence, out.S_paper, out.S_min, out.S_max,
             out.domain_fraction, out.persistence, out.merging, out.emerging, out.event_rate, res.stats.wall_s);
    }
  }
  free(c.kymo);
  return cls;
}

int main(void) {
  /* The reference fields of the four patterns are the fixed-grid runs the criteria were set on
   * (domain.refine = off). Under domain.refine = auto (measured, afsim run with these settings,
   * 2 cores shared by about eight sessions; this test's fixed-grid runs took 26, 4, 12 and 36 s
   * there): Pe = 18 keeps its class (pulsatory, recurrence 0.861, lambda -0.0006) on grids 512,
   * 1024 (t = 6.5), 2048 (t = 20) in 214 s; Pe = 13 keeps its class and parts (chimera, S_paper
   * 0.377-0.486, domain >= 0.119 L) on 512, 1024 (t = 35.8), 2048 (t = 77.9) in 113 s; Pe = 20
   * needs N = 4096 from t = 15.7 and got to t = 98 of 300 in 600 s; Pe = 48 needs 4096 from
   * t = 1.2 and got to t = 3 of 200 in 370 s. Resolved references would take well over 1300 s
   * against this test's 80 s; they stay fixed-grid runs (their numbers: docs/analysis.md). The decaying
   * case is cheap either way and runs at the default (auto): its Gaussian needs N = 512 at t = 0
   * (the fixed N = 128 has 11 % of its energy in the top third there), coarsened to 256 at t = 21
   * and 128 at t = 41. */
  const char *common = "R=1 alpha=0.1 output.every=0.2 domain.refine=off";
  char sets[512];
  double lambda = NAN;
  snprintf(sets, sizeof sets, "%s Pe=18 beta=3 L=150 N=512 T=300", common);
  CHECK(run_case("Pe=18 beta=3", sets, 150, 1, &lambda) == AFSIM_CLASS_PULSATORY);
  CHECK(fabs(lambda) < 0.01); /* a regular state: no exponential separation */
  snprintf(sets, sizeof sets, "%s Pe=13 beta=1.2 L=150 N=512 T=300", common);
  CHECK(run_case("Pe=13 beta=1.2", sets, 150, 0, NULL) == AFSIM_CLASS_CHIMERA);
  snprintf(sets, sizeof sets, "%s Pe=20 beta=1.2 L=75 N=512 dealias=2/3 T=300", common);
  CHECK(run_case("Pe=20 beta=1.2", sets, 150, 0, NULL) == AFSIM_CLASS_MERGING_EMERGING);
  snprintf(sets, sizeof sets, "%s Pe=48 beta=3 L=75 N=512 dealias=2/3 T=200", common);
  CHECK(run_case("Pe=48 beta=3", sets, 100, 1, &lambda) == AFSIM_CLASS_CHAOTIC);
  CHECK(lambda > 0.1);
  /* below the threshold (Pe_c = 11.2): the state decays, the twin trajectory closes in */
  snprintf(sets, sizeof sets, "R=1 alpha=0.1 output.every=0.2 Pe=8 beta=3 L=150 N=128 T=200");
  CHECK(run_case("Pe=8 beta=3 (decays)", sets, 100, 1, &lambda) == AFSIM_CLASS_HOMOGENEOUS);
  CHECK(lambda < 0);
  /* the decay rate of the least stable mode, for comparison (docs/analysis.md: the run layer's
   * twin also drifts along the conserved mean of I, which pulls its estimate towards 0) */
  afsim_config cfg;
  afsim_error err;
  afsim_config_defaults(&cfg);
  afsim_config_set(&cfg, "Pe=8", &err);
  afsim_config_set(&cfg, "N=128", &err);
  afsim_config_finalize(&cfg, &err);
  afsim_lsa_problem pb;
  afsim_lsa_problem_from_config(&pb, &cfg);
  afsim_lsa_point pt;
  afsim_lsa_classify(&pb, &pt);
  printf("Pe = 8: run-level lambda %.5f, least stable linear mode %.5f (n = %d)\n", lambda, pt.growth, pt.n);
  return TEST_SUMMARY();
}
