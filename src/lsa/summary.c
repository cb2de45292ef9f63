/* What the commands and the Python module report of a linear stability problem beyond its
 * modes (afsim/lsa_summary.h): the closed forms with the onset over the modes, and boundary
 * searches with their axis values, evaluations and time. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/lsa_summary.h"

void afsim_lsa_summarize(const afsim_lsa_problem *pb, afsim_lsa_summary *out) {
  afsim_lsa_analytic an;
  memset(out, 0, sizeof *out);
  out->kappa = afsim_lsa_kappa(pb);
  afsim_lsa_analytic_eval(&pb->model, out->kappa, &an);
  out->s = an.s;
  out->k2max_trace = an.k2max;
  out->kmax_trace = sqrt(an.k2max);
  out->trace_max = an.trace_max;
  out->pe_c_trace = an.pe_trace;
  out->k_c_trace = sqrt(an.k2_trace);
  out->pe_c_det = an.pe_det;
  out->k_c_det = sqrt(an.k2_det);
  out->pe_c = an.pe_c;
  out->pe_c_class = an.first_class;
  out->det_always_positive = an.det_positive;
  out->pe_eq13 = an.pe_eq13;
  out->pe_onset_modes = afsim_lsa_pe_onset(pb, &out->pe_onset_class, &out->pe_onset_n, &out->pe_onset_m);
}

double afsim_lsa_axis_value(const afsim_lsa_axis *a, size_t i) {
  if ((int)i == a->count - 1) return a->stop;
  return a->start + (a->stop - a->start) * (double)i / (a->count - 1);
}

afsim_status afsim_lsa_boundary_scan_run(const afsim_lsa_problem *pb, const afsim_lsa_search *s,
                                         const afsim_lsa_axis *along, afsim_lsa_boundary_scan *out,
                                         afsim_error *err) {
  memset(out, 0, sizeof *out);
  out->along = along ? (int)along->param : -1;
  out->count = along ? (size_t)along->count : 1;
  out->values = malloc(out->count * sizeof *out->values);
  out->b = malloc(out->count * sizeof *out->b);
  if (!out->values || !out->b) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  for (size_t i = 0; i < out->count; i++) out->values[i] = along ? afsim_lsa_axis_value(along, i) : NAN;
  double t0 = afsim_wall_time();
  afsim_status st;
  if (along)
    st = afsim_lsa_continue_boundary(pb, s, along->param, out->count, out->values, out->b, &out->fit_stable,
                                     &out->fit_oscillatory, err);
  else st = afsim_lsa_find_boundary(pb, s, out->b, err);
  out->wall_s = afsim_wall_time() - t0;
  for (size_t i = 0; st == AFSIM_OK && i < out->count; i++) out->evaluations += out->b[i].evaluations;
  return st;
}

void afsim_lsa_boundary_scan_free(afsim_lsa_boundary_scan *sc) {
  free(sc->values);
  free(sc->b);
  sc->values = NULL;
  sc->b = NULL;
}
