/* Peaks of A(x, t) above a prominence threshold, linked from sample to sample, and the
 * merging / emerging events of the paper's Fig. 10. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/analysis.h"

void afsim_peak_defaults(afsim_peak_opts *o) {
  o->prominence = 0.1;
  o->max_jump = 1.0;
  o->merge_radius = 2.0;
}

/* Prominence of the local maximum at j on a periodic row: walk each way until a point
 * higher than row[j] (or all the way round), keeping the lowest value met. */
static double prominence_at(const double *row, size_t np, size_t j) {
  double h = row[j], left_min = h, right_min = h;
  int left_higher = 0, right_higher = 0;
  for (size_t s = 1; s < np; s++) {
    double v = row[(j + np - s) % np];
    if (v > h) {
      left_higher = 1;
      break;
    }
    if (v < left_min) left_min = v;
  }
  for (size_t s = 1; s < np; s++) {
    double v = row[(j + s) % np];
    if (v > h) {
      right_higher = 1;
      break;
    }
    if (v < right_min) right_min = v;
  }
  if (!left_higher && !right_higher) {
    /* the global maximum (or one of equal ones): its height above the global minimum */
    double lo = h;
    for (size_t s = 0; s < np; s++)
      if (row[s] < lo) lo = row[s];
    return h - lo;
  }
  /* a side that wraps round without a higher point has seen the whole row: use the other */
  if (!left_higher) return h - right_min;
  if (!right_higher) return h - left_min;
  return h - fmax(left_min, right_min);
}

size_t afsim_find_peaks(const double *row, size_t np, double min_prominence, size_t *idx, double *prominence) {
  size_t n = 0;
  if (np < 3) return 0;
  for (size_t j = 0; j < np; j++) {
    double left = row[(j + np - 1) % np], here = row[j];
    if (!(here > left)) continue;
    /* here > left: a maximum if the row then stays level and falls (first point of a plateau) */
    size_t s = 1;
    while (s < np && row[(j + s) % np] == here) s++;
    if (s == np || !(row[(j + s) % np] < here)) continue;
    double p = prominence_at(row, np, j);
    if (p < min_prominence) continue;
    if (idx) idx[n] = j;
    if (prominence) prominence[n] = p;
    n++;
  }
  return n;
}

/* Periodic distance between positions a and b on [0, L). */
static double ring_distance(double a, double b, double length) {
  double d = fabs(a - b);
  d = fmod(d, length);
  return d > 0.5 * length ? length - d : d;
}

/* For each of the na positions a, the index of the nearest of the nb positions b (or -1). */
static void nearest(const double *a, size_t na, const double *b, size_t nb, double length, long *near, double *dist) {
  for (size_t i = 0; i < na; i++) {
    near[i] = -1;
    dist[i] = INFINITY;
    for (size_t j = 0; j < nb; j++) {
      double d = ring_distance(a[i], b[j], length);
      if (d < dist[i]) {
        dist[i] = d;
        near[i] = (long)j;
      }
    }
  }
}

typedef struct tracker {
  afsim_peak_event *events;
  size_t max_events, n_events;
  afsim_peak_stats *st;
} tracker;

static void record(tracker *tr, long sample, double x, afsim_peak_event_kind kind) {
  switch (kind) {
    case AFSIM_PEAK_MERGE: tr->st->merging++; break;
    case AFSIM_PEAK_BIRTH: tr->st->emerging++; break;
    case AFSIM_PEAK_SPLIT: tr->st->splitting++; break;
    case AFSIM_PEAK_DEATH: tr->st->vanishing++; break;
  }
  if (tr->events && tr->n_events < tr->max_events)
    tr->events[tr->n_events] = (afsim_peak_event){.sample = sample, .x = x, .kind = kind};
  tr->n_events++;
}

/* The work buffers of the tracking, cap peaks each: the peaks' indices, the positions of two
 * consecutive rows, and each row's nearest peak in the other (index and distance). */
typedef struct links {
  size_t *idx;
  double *pos[2];
  long *near_fw, *near_bw;
  double *dist_fw, *dist_bw;
} links;

static void links_free(links *l) {
  free(l->idx);
  free(l->pos[0]);
  free(l->pos[1]);
  free(l->near_fw);
  free(l->near_bw);
  free(l->dist_fw);
  free(l->dist_bw);
}

static int links_alloc(links *l, size_t cap) {
  l->idx = malloc(cap * sizeof(size_t));
  l->pos[0] = malloc(cap * sizeof(double));
  l->pos[1] = malloc(cap * sizeof(double));
  l->near_fw = malloc(cap * sizeof(long));
  l->near_bw = malloc(cap * sizeof(long));
  l->dist_fw = malloc(cap * sizeof(double));
  l->dist_bw = malloc(cap * sizeof(double));
  if (l->idx && l->pos[0] && l->pos[1] && l->near_fw && l->near_bw && l->dist_fw && l->dist_bw) return 1;
  links_free(l);
  return 0;
}

afsim_status afsim_track_peaks(const double *kymo, size_t nt, size_t np, double length, const afsim_peak_opts *o_in,
                               afsim_peak_stats *st, long *counts, afsim_peak_event *events, size_t max_events,
                               size_t *n_events, afsim_error *err) {
  afsim_peak_opts o;
  if (o_in) o = *o_in;
  else afsim_peak_defaults(&o);
  if (nt == 0 || np < 3) return afsim_error_set(err, AFSIM_ERR_INPUT, "peaks: empty kymograph");
  if (!(length > 0) || !(o.max_jump > 0) || !(o.prominence >= 0) || !(o.merge_radius >= 0))
    return afsim_error_set(err, AFSIM_ERR_INPUT,
                           "peaks: need length > 0, max_jump > 0, prominence >= 0, merge_radius >= 0");
  links lk;
  if (!links_alloc(&lk, np / 2 + 1)) return afsim_error_set(err, AFSIM_ERR_NOMEM, "peaks: out of memory");
  size_t *idx = lk.idx;
  double *const *pos = lk.pos;
  long *near_fw = lk.near_fw, *near_bw = lk.near_bw;
  double *dist_fw = lk.dist_fw, *dist_bw = lk.dist_bw;
  memset(st, 0, sizeof *st);
  tracker tr = {events, max_events, 0, st};
  const double dx = length / (double)np;
  size_t nprev = 0;
  double total = 0;
  for (size_t i = 0; i < nt; i++) {
    double *cur = pos[i % 2], *prev = pos[(i + 1) % 2];
    size_t ncur = afsim_find_peaks(kymo + i * np, np, o.prominence, idx, NULL);
    for (size_t p = 0; p < ncur; p++) cur[p] = (double)idx[p] * dx;
    total += (double)ncur;
    if (counts) counts[i] = (long)ncur;
    if (i == 0 || (long)ncur < st->min_count) st->min_count = (long)ncur;
    if (i == 0 || (long)ncur > st->max_count) st->max_count = (long)ncur;
    if (i > 0) {
      nearest(prev, nprev, cur, ncur, length, near_fw, dist_fw);
      nearest(cur, ncur, prev, nprev, length, near_bw, dist_bw);
      /* prev peak a and cur peak b are linked when mutual nearest and close enough */
      for (size_t a = 0; a < nprev; a++) {
        long b = near_fw[a];
        int linked = b >= 0 && near_bw[b] == (long)a && dist_fw[a] <= o.max_jump;
        if (linked) continue;
        record(&tr, (long)i, prev[a], b >= 0 && dist_fw[a] <= o.merge_radius ? AFSIM_PEAK_MERGE : AFSIM_PEAK_DEATH);
      }
      for (size_t b = 0; b < ncur; b++) {
        long a = near_bw[b];
        int linked = a >= 0 && near_fw[a] == (long)b && dist_bw[b] <= o.max_jump;
        if (linked) continue;
        record(&tr, (long)i, cur[b], a >= 0 && dist_bw[b] <= o.merge_radius ? AFSIM_PEAK_SPLIT : AFSIM_PEAK_BIRTH);
      }
    }
    nprev = ncur;
  }
  st->rows = (long)nt;
  st->mean_count = total / (double)nt;
  if (n_events) *n_events = tr.n_events;
  links_free(&lk);
  return AFSIM_OK;
}
