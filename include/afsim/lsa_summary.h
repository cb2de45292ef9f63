/* afsim/lsa_summary.h - what `afsim lsa`, `afsim boundary` and the Python module report of a
 * linear stability problem beyond its modes, computed once for every caller: the closed forms
 * of the homogeneous state's thresholds with the onset over the allowed modes
 * (afsim_lsa_summarize), and a boundary search over one parameter, alone or continued along an
 * axis of a second one (afsim_lsa_boundary_scan_run). The field names are the names of the
 * commands' --json output. */
#ifndef AFSIM_LSA_SUMMARY_H
#define AFSIM_LSA_SUMMARY_H

#include <stddef.h>

#include "afsim/lsa.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The object "analytic" of `afsim lsa --json` (docs/lsa.md): afsim_lsa_analytic at the
 * problem's kappa, with square roots taken where the command reports wavenumbers, and the
 * exact onset over the allowed modes (afsim_lsa_pe_onset). */
typedef struct afsim_lsa_summary {
  double kappa;                  /* afsim_lsa_kappa */
  double s, k2max_trace, kmax_trace, trace_max; /* an.s, an.k2max and its square root, an.trace_max */
  double pe_c_trace, k_c_trace;  /* an.pe_trace, sqrt(an.k2_trace) */
  double pe_c_det, k_c_det;      /* an.pe_det, sqrt(an.k2_det) */
  double pe_c;                   /* an.pe_c */
  afsim_lsa_class pe_c_class;    /* an.first_class */
  int det_always_positive;       /* an.det_positive */
  double pe_eq13;                /* the paper's Eq. (13) */
  double pe_onset_modes;         /* afsim_lsa_pe_onset (INFINITY: no mode turns unstable) */
  afsim_lsa_class pe_onset_class; /* the class above the onset, and its mode: */
  int pe_onset_n, pe_onset_m;    /* meaningful where pe_onset_modes is finite */
} afsim_lsa_summary;

void afsim_lsa_summarize(const afsim_lsa_problem *pb, afsim_lsa_summary *out);

/* The i-th of the axis's count values: start + (stop - start) i / (count - 1), exactly stop
 * at the last (as the phase diagram's axes). */
double afsim_lsa_axis_value(const afsim_lsa_axis *a, size_t i);

/* A boundary search (afsim_lsa_find_boundary) or its continuation along an axis
 * (afsim_lsa_continue_boundary), with what `afsim boundary` reports of it. */
typedef struct afsim_lsa_boundary_scan {
  int along;                     /* the continued afsim_lsa_param, or -1 for a single search */
  size_t count;                  /* records: 1, or the along axis's count */
  double *values;                /* count: the along values (NAN for a single search) */
  afsim_lsa_boundary *b;         /* count */
  afsim_lsa_fit fit_stable, fit_oscillatory; /* lines against the along values (along >= 0 only) */
  long evaluations;              /* classifications, summed over the records */
  double wall_s;                 /* wall time of the search */
} afsim_lsa_boundary_scan;

/* Search s over pb; along NULL: once, else at each value of the axis along (its parameter
 * must differ from s->param). AFSIM_ERR_INPUT as the search; AFSIM_ERR_NOMEM. Allocates
 * out->values and out->b: free with afsim_lsa_boundary_scan_free (also after a failure). */
afsim_status afsim_lsa_boundary_scan_run(const afsim_lsa_problem *pb, const afsim_lsa_search *s,
                                         const afsim_lsa_axis *along, afsim_lsa_boundary_scan *out,
                                         afsim_error *err);
void afsim_lsa_boundary_scan_free(afsim_lsa_boundary_scan *sc);

#ifdef __cplusplus
}
#endif
#endif
