/* init.type = file: the initial fields from a sample of an afsim run file (afsim/init.h). */
#include <math.h>
#include <stdlib.h>

#include "afsim/init.h"
#include "afsim/io.h"

/* Index of the sample at time t (to 1e-9 relative), or the last one when t is NAN; -1 if none. */
static afsim_status pick_sample(afsim_runreader *r, long nt, double t, long *pick, afsim_error *err) {
  *pick = nt - 1;
  if (isnan(t)) return AFSIM_OK;
  double *times = malloc((size_t)nt * sizeof(double));
  if (!times) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  afsim_status st = afsim_runreader_times(r, times, err);
  *pick = -1;
  for (long k = 0; st == AFSIM_OK && k < nt; k++)
    if (fabs(times[k] - t) <= 1e-9 * fmax(1.0, fabs(times[k]))) *pick = k;
  free(times);
  return st;
}

afsim_status afsim_init_from_file(const afsim_config *cfg, afsim_pde *pde, double *A, double *Iv, afsim_error *err) {
  afsim_runreader *r;
  afsim_status st = afsim_runreader_open(&r, cfg->init.file, err);
  if (st != AFSIM_OK) return st;
  long nt = afsim_runreader_nt(r), pick = -1;
  if (nt < 1 || afsim_runreader_npoints(r) != afsim_pde_npoints(pde)) {
    afsim_error_set(err, AFSIM_ERR_INPUT, "init.file = %s: %s", cfg->init.file,
                    nt < 1 ? "has no samples" : "its grid differs from this run's domain");
    afsim_runreader_close(r);
    return AFSIM_ERR_INPUT;
  }
  if ((st = pick_sample(r, nt, cfg->init.time, &pick, err)) != AFSIM_OK) {
    afsim_runreader_close(r);
    return st;
  }
  if (pick < 0) {
    afsim_runreader_close(r);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "init.time = %g: no sample at that time in %s", cfg->init.time,
                           cfg->init.file);
  }
  st = afsim_runreader_fields(r, "A", pick, 1, A, err);
  if (st == AFSIM_OK) st = afsim_runreader_fields(r, "I", pick, 1, Iv, err);
  afsim_runreader_close(r);
  return st;
}
