/* Private to the measures (src/analysis/measure_*.c, measures.c, report.c, figures.c): the
 * table's entries, the figures they draw (figures.c) and small writing helpers. */
#ifndef AFSIM_MEASURE_IMPL_H
#define AFSIM_MEASURE_IMPL_H

#include "afsim/measures.h"

extern const afsim_measure afsim_measure_psd;
extern const afsim_measure afsim_measure_svd;
extern const afsim_measure afsim_measure_incoherence;
extern const afsim_measure afsim_measure_peaks;
extern const afsim_measure afsim_measure_classify;
extern const afsim_measure afsim_measure_lyapunov;
extern const afsim_measure afsim_measure_moments;

/* Position of an entry in the table (the index of its slot in afsim_analysis.result). */
size_t afsim_measure_index(const afsim_measure *m);

/* figures.c: PREFIX_psd.png, _localmean, _peaks, _svd_raw and _svd_centered */
afsim_status afsim_figure_psd(const afsim_analysis *a, const char *prefix, afsim_error *err);
afsim_status afsim_figure_localmean(const afsim_analysis *a, const char *prefix, afsim_error *err);
afsim_status afsim_figure_peaks(const afsim_analysis *a, const char *prefix, afsim_error *err);
afsim_status afsim_figure_svd(const afsim_analysis *a, int centered, const char *prefix, afsim_error *err);

/* A 1D (n) or 2D (n0 x n1) dataset of doubles. */
afsim_status afsim_measure_put1(afsim_h5out *h, const char *name, size_t n, const double *v, afsim_error *err);
afsim_status afsim_measure_put2(afsim_h5out *h, const char *name, size_t n0, size_t n1, const double *v,
                                afsim_error *err);

/* An entry's scalar columns: the array and its length (designated initializers of afsim_measure). */
#define AFSIM_MEASURE_COLUMNS(array) .columns = (array), .ncolumns = sizeof(array) / sizeof((array)[0])

/* Run the calls in order, stopping at the first that does not return AFSIM_OK. */
#define AFSIM_TRY(rc, call)                                                                                            \
  do {                                                                                                                 \
    if ((rc) == AFSIM_OK) (rc) = (call);                                                                               \
  } while (0)

#endif
