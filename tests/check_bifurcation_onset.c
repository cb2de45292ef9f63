/* The Hopf onset of the diagram, `afsim bifurcation --vary Pe:11:14:13` with the
 * defaults (R = 1, beta = 3, alpha = 0.1, L = 150, N = 512, T = 200): the estimate from the
 * envelope growth rates comes within 2 % of the linear-stability threshold over the box's
 * modes (afsim/lsa.h, 11.1957), with an uncertainty that covers the difference (no warning);
 * the rates themselves match Re lambda of the leading linear mode within 10 % just above the
 * threshold; the runs are marked decaying / growing (unsaturated at T) / saturated. The
 * amplitude^2 fit through the first saturated values, the old estimate, is far off (10.25)
 * because near the threshold nothing saturates by T = 200: it is reported beside, not used.
 * About 30 s on one core (13 runs of 200 time units). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "afsim/analysis.h"
#include "afsim/lsa.h"
#include "testutil.h"

int main(void) {
  afsim_config cfg;
  afsim_error err;
  afsim_config_defaults(&cfg);
  CHECK(afsim_config_finalize(&cfg, &err) == AFSIM_OK);
  CHECK(cfg.model.R == 1 && cfg.model.beta == 3 && cfg.domain.L == 150 && cfg.time.T == 200);
  double values[13];
  for (int i = 0; i < 13; i++) values[i] = 11 + 0.25 * i;
  afsim_bifurcation_opts o = test_vary_pe(values, 13);
  afsim_bifurcation_result res;
  afsim_status rc = afsim_bifurcation_run(&cfg, &o, &res, &err);
  CHECK_MSG(rc == AFSIM_OK, "%s", err.msg);
  if (rc != AFSIM_OK) return TEST_SUMMARY();
  printf("onset %.5f +- %.4f (%s, %zu values), linear threshold %.5f (%+.3f %%); amplitude^2 fit %.4f\n", res.onset,
         res.onset_uncertainty, res.onset_method, res.onset_used, res.linear_threshold,
         100 * (res.onset - res.linear_threshold) / res.linear_threshold, res.onset_amplitude);
  CHECK_CLOSE(res.linear_threshold, 11.1957, 1e-3);
  CHECK(strncmp(res.onset_method, "growth-rate", 11) == 0); /* the envelope rates, with or without the amplitudes */
  CHECK_REL(res.onset_growth, res.linear_threshold, 0.02);
  CHECK_REL(res.onset, res.linear_threshold, 0.02);
  CHECK(isfinite(res.onset_uncertainty) && res.onset_uncertainty > 0 && res.onset_uncertainty < 0.2);
  CHECK(!res.onset_disagrees);
  CHECK(fabs(res.onset_amplitude - res.linear_threshold) > 0.5); /* the old fit, for the record */

  afsim_lsa_problem pb;
  afsim_lsa_problem_from_config(&pb, &cfg);
  for (size_t i = 0; i < res.npoints; i++) {
    const afsim_bifurcation_point *p = &res.points[i];
    afsim_lsa_problem q = pb;
    afsim_lsa_set(&q, AFSIM_LSA_PE, p->value);
    afsim_lsa_point lp;
    afsim_lsa_classify(&q, &lp);
    printf("  Pe = %-6g %-9s amplitude %-10.4g rate %-10.5g +- %-8.2g Re lambda %.5g (%s)\n", p->value, p->regime,
           p->amplitude, p->growth, p->growth_se, lp.growth, afsim_lsa_class_name(lp.cls));
    CHECK(!p->failed);
    if (p->value > 11.2 && p->value <= 12)
      CHECK_MSG(fabs(p->growth - lp.growth) < 0.1 * lp.growth, "Pe = %g: rate %g, Re lambda %g", p->value, p->growth,
                lp.growth);
  }
  CHECK(strcmp(res.points[0].regime, "decaying") == 0 && res.points[0].growth < 0);
  CHECK(strcmp(res.points[1].regime, "growing") == 0 && !res.points[1].saturated);
  CHECK(strcmp(res.points[12].regime, "saturated") == 0 && res.points[12].saturated);
  afsim_bifurcation_free(&res);
  return TEST_SUMMARY();
}
