/* Executing a sweep: worker threads on every process, MPI ranks with dynamic scheduling,
 * the journal, and the results files once every run is recorded.
 *
 * Every process runs `jobs` worker threads that take run indices from a local queue and
 * put outcomes on a local ring; its main thread alone talks to the rest (MPI is used in
 * MPI_THREAD_FUNNELED style). On rank 0 the main thread is the scheduler: it fills its own
 * queue from the list of runs the journal lacks, answers each request of another rank with
 * the next run index (or -1 when none is left), and appends every outcome to the journal.
 * On the other ranks the main thread keeps one request in flight per idle worker and
 * forwards outcomes to rank 0. Requests go out one run at a time, so long and short runs
 * mix without any rank idling while work is left. */
#include <cblas.h>
#include <errno.h>
#include <malloc.h>
#include <math.h>
#ifdef AFSIM_HAVE_MPI /* -DAFSIM_MPI=OFF: no MPI engine (cmake/mpi.cmake) */
#include <mpi.h>
#endif
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "afsim/fs.h"
#include "afsim/run.h"
#include "afsim/sweep.h"

enum { TAG_TO_ROOT = 7101, TAG_ASSIGN = 7102, TAG_STOP = 7103, TAG_FINAL = 7104 };
enum { MSG_REQUEST = 1, MSG_RESULT = 2, MSG_DONE = 3 };

/* What a worker hands back for one assignment. */
typedef struct outcome {
  afsim_status st; /* of afsim_sweep_run_one: OK (rec is a result), INTERRUPTED, or trouble (err) */
  afsim_sweep_record rec;
  char err[AFSIM_MSG_LEN];
} outcome;

/* A message to rank 0 (sent as bytes: every rank runs the same binary). */
typedef struct wire_msg {
  int32_t kind;
  int32_t st;
  outcome oc;
} wire_msg;

typedef struct engine {
  const afsim_sweep_plan *plan;
  const afsim_sweep_opts *o;
  volatile sig_atomic_t stop; /* every run polls this */
  pthread_mutex_t mu;
  pthread_cond_t work_cv, main_cv;
  size_t *queue, qcap, qhead, qlen; /* assignments for the workers */
  outcome *ring;
  size_t rcap, rhead, rlen;         /* outcomes for the main thread */
  int no_more;
  int jobs;
  size_t outstanding; /* assigned to local workers and not yet taken back (main thread) */
} engine;

/* Rank 0's bookkeeping of the table. */
typedef struct root_state {
  const afsim_sweep_plan *plan;
  double *table;
  char **messages;
  unsigned char *have;
  size_t recorded, failed, in_journal, executed, not_run;
  double run_wall, run_cpu;
  size_t *todo, ntodo, next;
  afsim_sweep_journal *journal;
  afsim_status fatal;
  afsim_error fatal_err;
  char not_run_msg[AFSIM_MSG_LEN];
} root_state;

/* ---- workers ---- */

static void *worker_main(void *arg) {
  engine *e = arg;
  outcome *oc = malloc(sizeof *oc);
  for (;;) {
    pthread_mutex_lock(&e->mu);
    while (e->qlen == 0 && !e->no_more) pthread_cond_wait(&e->work_cv, &e->mu);
    if (e->qlen == 0) {
      pthread_mutex_unlock(&e->mu);
      break;
    }
    size_t run = e->queue[e->qhead];
    e->qhead = (e->qhead + 1) % e->qcap;
    e->qlen--;
    pthread_mutex_unlock(&e->mu);

    afsim_error err;
    afsim_error_clear(&err);
    if (oc) {
      oc->st = afsim_sweep_run_one(e->plan, run, e->o->keep_runs, &e->stop, &oc->rec, &err);
      oc->rec.run = run;
      snprintf(oc->err, sizeof oc->err, "%s", err.msg);
    }
    pthread_mutex_lock(&e->mu);
    /* room is guaranteed: at most `outstanding` <= rcap outcomes exist at once */
    outcome *slot = &e->ring[(e->rhead + e->rlen) % e->rcap];
    if (oc) {
      *slot = *oc;
    } else {
      memset(slot, 0, sizeof *slot);
      slot->st = AFSIM_ERR_NOMEM;
      slot->rec.run = run;
      snprintf(slot->err, sizeof slot->err, "run %zu: out of memory", run);
    }
    e->rlen++;
    pthread_cond_signal(&e->main_cv);
    pthread_mutex_unlock(&e->mu);
  }
  free(oc);
  return NULL;
}

static void assign_local(engine *e, size_t run) {
  pthread_mutex_lock(&e->mu);
  e->queue[(e->qhead + e->qlen) % e->qcap] = run;
  e->qlen++;
  e->outstanding++;
  pthread_cond_signal(&e->work_cv);
  pthread_mutex_unlock(&e->mu);
}

/* Take the outcomes the workers finished (n <= rcap) into out. */
static size_t take_outcomes(engine *e, outcome *out, double wait_s) {
  pthread_mutex_lock(&e->mu);
  if (e->rlen == 0 && wait_s > 0) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    long ns = ts.tv_nsec + (long)(wait_s * 1e9);
    ts.tv_sec += ns / 1000000000L;
    ts.tv_nsec = ns % 1000000000L;
    pthread_cond_timedwait(&e->main_cv, &e->mu, &ts);
  }
  size_t n = 0;
  while (e->rlen > 0) {
    out[n++] = e->ring[e->rhead];
    e->rhead = (e->rhead + 1) % e->rcap;
    e->rlen--;
  }
  e->outstanding -= n;
  pthread_mutex_unlock(&e->mu);
  return n;
}

/* Under an address-space limit (ulimit -v), glibc cannot reserve the 64 MB heap of a
 * thread's own malloc arena; every allocation of a worker then tries and fails that
 * mmap first: measured, a sweep of two 1D runs took 28 s instead of 1 s under 100-200 MB
 * (200000 mmap calls, half failing). One arena for all threads avoids it; threads then
 * share the main arena's lock, which the workers, allocating only between runs, do not
 * feel. The process-wide setting is made only when such a limit is set. */
static void one_arena_under_limit(void) {
#ifdef M_ARENA_MAX
  struct rlimit rl;
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) mallopt(M_ARENA_MAX, 1);
#endif
}

static afsim_status engine_start(engine *e, pthread_t *threads, afsim_error *err) {
  one_arena_under_limit();
  pthread_condattr_t ca;
  pthread_condattr_init(&ca);
  pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
  pthread_mutex_init(&e->mu, NULL);
  pthread_cond_init(&e->work_cv, NULL);
  pthread_cond_init(&e->main_cv, &ca);
  pthread_condattr_destroy(&ca);
  e->qcap = e->rcap = (size_t)e->jobs;
  e->queue = malloc(e->qcap * sizeof *e->queue);
  e->ring = malloc(e->rcap * sizeof *e->ring);
  if (!e->queue || !e->ring) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  for (int t = 0; t < e->jobs; t++) {
    int rc = pthread_create(&threads[t], NULL, worker_main, e); /* returns the error; errno is not set */
    if (rc != 0) {
      e->jobs = t;
      return afsim_error_set(err, AFSIM_ERR_NOMEM, "cannot start worker thread %d: %s", t + 1, strerror(rc));
    }
  }
  return AFSIM_OK;
}

static void engine_stop(engine *e, pthread_t *threads) {
  pthread_mutex_lock(&e->mu);
  e->no_more = 1;
  pthread_cond_broadcast(&e->work_cv);
  pthread_mutex_unlock(&e->mu);
  for (int t = 0; t < e->jobs; t++) pthread_join(threads[t], NULL);
  pthread_mutex_destroy(&e->mu);
  pthread_cond_destroy(&e->work_cv);
  pthread_cond_destroy(&e->main_cv);
  free(e->queue);
  free(e->ring);
}

/* ---- rank 0: the table and the journal ---- */

static void store_record(root_state *r, const afsim_sweep_record *rec) {
  const afsim_sweep_plan *plan = r->plan;
  if (rec->run >= plan->nruns) return;
  if (r->have[rec->run]) {
    r->failed -= r->table[rec->run * plan->ncols + (size_t)plan->col_status] != AFSIM_OK;
    r->recorded--;
  }
  memcpy(r->table + rec->run * plan->ncols, rec->values, plan->ncols * sizeof(double));
  r->table[rec->run * plan->ncols + (size_t)plan->col_status] = rec->status;
  free(r->messages[rec->run]);
  r->messages[rec->run] = strdup(rec->message);
  r->have[rec->run] = 1;
  r->recorded++;
  r->failed += rec->status != AFSIM_OK;
}

static void on_journal_record(void *ctx, const afsim_sweep_record *rec) {
  root_state *r = ctx;
  store_record(r, rec);
}

/* An outcome reaches rank 0: record it (journal first, so that a crash right after
 * cannot lose it), or count it as not run. */
static void root_outcome(root_state *r, engine *e, const outcome *oc) {
  if (oc->st == AFSIM_INTERRUPTED) return;
  if (oc->st != AFSIM_OK) {
    if (!r->not_run) snprintf(r->not_run_msg, sizeof r->not_run_msg, "%s", oc->err);
    r->not_run++;
    return;
  }
  if (r->fatal == AFSIM_OK && afsim_sweep_journal_append(r->journal, &oc->rec, &r->fatal_err) != AFSIM_OK) {
    r->fatal = r->fatal_err.status;
    e->stop = 1;
    return;
  }
  store_record(r, &oc->rec);
  r->executed++;
  r->run_wall += oc->rec.values[r->plan->col_wall];
  r->run_cpu += oc->rec.values[r->plan->col_cpu];
}

static void report(const afsim_sweep_opts *o, const root_state *r, double t0) {
  if (!o->progress) return;
  afsim_sweep_progress p = {.total = r->plan->nruns, .done = r->recorded, .failed = r->failed,
                            .executed = r->executed, .elapsed_s = afsim_wall_time() - t0, .eta_s = NAN};
  if (r->executed > 0) p.eta_s = (double)(p.total - p.done) * p.elapsed_s / (double)r->executed;
  o->progress(o->ctx, &p);
}

/* Everything rank 0 checks before the first run; nothing is created on failure except
 * the journal (which is the first thing a sweep writes) and the --keep-runs directory. */
static afsim_status root_prepare(root_state *r, const afsim_sweep_opts *o, const char *journal_path,
                                 afsim_error *err) {
  const afsim_sweep_plan *plan = r->plan;
  if (!o->output || !o->output[0]) return afsim_error_set(err, AFSIM_ERR_INPUT, "no results file given (-o FILE.h5)");
  const char *outs[3] = {o->csv, o->points_csv, o->png_prefix};
  const char *what[3] = {"--csv", "--points-csv", "--png-prefix"};
  if (!afsim_dir_writable(o->output))
    return afsim_error_set(err, AFSIM_ERR_INPUT, "-o %s: the directory is not writable", o->output);
  for (int i = 0; i < 3; i++)
    if (outs[i] && !afsim_dir_writable(outs[i]))
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s %s: the directory is not writable", what[i], outs[i]);
  afsim_status st;
  if (o->png_prefix && (st = afsim_sweep_plot_check(plan, o->plot, o->nplot, err)) != AFSIM_OK) return st;
  if (o->keep_runs) {
    if (mkdir(o->keep_runs, 0755) != 0 && errno != EEXIST)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "--keep-runs %s: cannot create the directory: %s", o->keep_runs,
                             strerror(errno));
    if (access(o->keep_runs, W_OK) != 0)
      return afsim_error_set(err, AFSIM_ERR_INPUT, "--keep-runs %s: the directory is not writable", o->keep_runs);
  }
  size_t n = plan->nruns, nc = plan->ncols;
  r->table = malloc(n * nc * sizeof(double));
  r->messages = calloc(n, sizeof(char *));
  r->have = calloc(n, 1);
  r->todo = malloc(n * sizeof(size_t));
  if (!r->table || !r->messages || !r->have || !r->todo)
    return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory for a table of %zu runs", n);
  for (size_t i = 0; i < n * nc; i++) r->table[i] = NAN;
  if ((st = afsim_sweep_journal_open(&r->journal, journal_path, plan, o->fresh, on_journal_record, r, err)) !=
      AFSIM_OK)
    return st;
  r->in_journal = r->recorded;
  for (size_t i = 0; i < n; i++)
    if (!r->have[i]) r->todo[r->ntodo++] = i;
  return AFSIM_OK;
}

static void root_free(root_state *r) {
  if (r->messages)
    for (size_t i = 0; i < r->plan->nruns; i++) free(r->messages[i]);
  free(r->messages);
  free(r->table);
  free(r->have);
  free(r->todo);
  afsim_sweep_journal_close(r->journal);
}

static afsim_status write_results(const root_state *r, const afsim_sweep_opts *o, int *figures, afsim_error *err) {
  const afsim_sweep_plan *plan = r->plan;
  afsim_sweep_points pts;
  afsim_status st = afsim_sweep_aggregate(plan, r->table, &pts, err);
  if (st != AFSIM_OK) return st;
  const char *const *msgs = (const char *const *)r->messages;
  st = afsim_sweep_write_h5(plan, r->table, msgs, &pts, o->output, o->command, err);
  if (st == AFSIM_OK && o->csv) st = afsim_sweep_write_csv(plan, r->table, msgs, o->csv, err);
  if (st == AFSIM_OK && o->points_csv) st = afsim_sweep_write_points_csv(plan, &pts, o->points_csv, err);
  if (st == AFSIM_OK && o->png_prefix) st = afsim_sweep_plot(plan, &pts, o->png_prefix, o->plot, o->nplot, figures, err);
  afsim_sweep_points_free(&pts);
  return st;
}

/* ---- the main loops ---- */

typedef struct mpi_ctx {
  int on, rank, size;
} mpi_ctx;

static void root_loop(engine *e, root_state *r, const mpi_ctx *m, double t0) {
  const afsim_sweep_opts *o = e->o;
  outcome *got = malloc((size_t)e->jobs * sizeof *got);
  wire_msg *msg = m->on ? malloc(sizeof *msg) : NULL;
  unsigned char *done = m->on ? calloc((size_t)m->size, 1) : NULL;
  int ndone = 0, stop_sent = 0;
  double last_report = 0;
  if (!got || (m->on && (!msg || !done))) {
    r->fatal = afsim_error_set(&r->fatal_err, AFSIM_ERR_NOMEM, "out of memory");
    e->stop = 1;
  }
  report(o, r, t0);
  for (;;) {
    if (o->stop && *o->stop) e->stop = 1;
#ifdef AFSIM_HAVE_MPI
    if (e->stop && m->on && !stop_sent) {
      for (int k = 1; k < m->size; k++)
        if (!done[k]) MPI_Send(NULL, 0, MPI_BYTE, k, TAG_STOP, MPI_COMM_WORLD);
      stop_sent = 1;
    }
#else
    (void)stop_sent;
#endif
    while (!e->stop && r->next < r->ntodo && e->outstanding < (size_t)e->jobs) assign_local(e, r->todo[r->next++]);

    size_t n = got ? take_outcomes(e, got, 0) : 0;
    int changed = n > 0;
    for (size_t i = 0; i < n; i++) root_outcome(r, e, &got[i]);

#ifdef AFSIM_HAVE_MPI
    if (m->on && msg) {
      int flag;
      MPI_Status ms;
      for (;;) {
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_TO_ROOT, MPI_COMM_WORLD, &flag, &ms);
        if (!flag) break;
        MPI_Recv(msg, (int)sizeof *msg, MPI_BYTE, ms.MPI_SOURCE, TAG_TO_ROOT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (msg->kind == MSG_REQUEST) {
          int64_t run = -1;
          if (!e->stop && r->next < r->ntodo) run = (int64_t)r->todo[r->next++];
          MPI_Send(&run, 1, MPI_INT64_T, ms.MPI_SOURCE, TAG_ASSIGN, MPI_COMM_WORLD);
        } else if (msg->kind == MSG_RESULT) {
          root_outcome(r, e, &msg->oc);
          changed = 1;
        } else if (msg->kind == MSG_DONE && !done[ms.MPI_SOURCE]) {
          done[ms.MPI_SOURCE] = 1;
          ndone++;
          MPI_Send(NULL, 0, MPI_BYTE, ms.MPI_SOURCE, TAG_FINAL, MPI_COMM_WORLD);
        }
      }
    }
#endif
    double now = afsim_wall_time();
    if (changed || now - last_report >= 0.2) {
      report(o, r, t0);
      last_report = now;
    }
    int local_idle = e->outstanding == 0 && (e->stop || r->next >= r->ntodo);
    if (local_idle && (!m->on || ndone == m->size - 1)) break;
    if (got) {
      /* sleep until a worker finishes, briefly when other ranks may be asking */
      size_t k = take_outcomes(e, got, m->on ? 0.002 : 0.05);
      for (size_t i = 0; i < k; i++) root_outcome(r, e, &got[i]);
      if (k) report(o, r, t0);
    }
  }
  free(got);
  free(msg);
  free(done);
}

#ifdef AFSIM_HAVE_MPI
static void worker_rank_loop(engine *e) {
  const afsim_sweep_opts *o = e->o;
  outcome *got = malloc((size_t)e->jobs * sizeof *got);
  wire_msg *msg = calloc(1, sizeof *msg);
  size_t requests = 0;
  int no_more = 0;
  if (!got || !msg) no_more = 1; /* ask for nothing; report done */
  for (;;) {
    if (o->stop && *o->stop) e->stop = 1;
    while (msg && !no_more && !e->stop && e->outstanding + requests < (size_t)e->jobs) {
      msg->kind = MSG_REQUEST;
      MPI_Send(msg, (int)sizeof *msg, MPI_BYTE, 0, TAG_TO_ROOT, MPI_COMM_WORLD);
      requests++;
    }
    int flag;
    MPI_Status ms;
    for (;;) {
      MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &ms);
      if (!flag) break;
      if (ms.MPI_TAG == TAG_ASSIGN) {
        int64_t run;
        MPI_Recv(&run, 1, MPI_INT64_T, 0, TAG_ASSIGN, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        requests--;
        if (run < 0) no_more = 1;
        else if (!e->stop) assign_local(e, (size_t)run); /* stopping: dropped, rank 0 reruns it next time */
      } else {
        MPI_Recv(NULL, 0, MPI_BYTE, 0, ms.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (ms.MPI_TAG == TAG_STOP) e->stop = 1;
      }
    }
    size_t n = got ? take_outcomes(e, got, 0.002) : 0;
    for (size_t i = 0; i < n; i++) {
      msg->kind = MSG_RESULT;
      msg->oc = got[i];
      MPI_Send(msg, (int)sizeof *msg, MPI_BYTE, 0, TAG_TO_ROOT, MPI_COMM_WORLD);
    }
    if ((no_more || e->stop) && requests == 0 && e->outstanding == 0) break;
    if (!got) usleep(2000);
  }
  /* done: tell rank 0, then wait for its last word (a STOP may still be on its way) */
  wire_msg done_msg = {.kind = MSG_DONE};
  MPI_Send(&done_msg, (int)sizeof done_msg, MPI_BYTE, 0, TAG_TO_ROOT, MPI_COMM_WORLD);
  for (;;) {
    MPI_Status ms;
    int flag;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &ms);
    if (!flag) {
      usleep(2000);
      continue;
    }
    if (ms.MPI_TAG == TAG_ASSIGN) {
      int64_t run;
      MPI_Recv(&run, 1, MPI_INT64_T, 0, TAG_ASSIGN, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      continue;
    }
    MPI_Recv(NULL, 0, MPI_BYTE, 0, ms.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (ms.MPI_TAG == TAG_FINAL) break;
  }
  free(got);
  free(msg);
}
#endif

/* Rank 0's verdict on the start, shared with every rank. */
typedef struct start_msg {
  int32_t st;
  char msg[AFSIM_MSG_LEN];
} start_msg;

/* Whether this sweep runs over MPI ranks (o->mpi and more than one rank), and this rank's place. */
static afsim_status mpi_setup(const afsim_sweep_opts *o, mpi_ctx *m, afsim_error *err) {
  if (o->mpi) {
#ifdef AFSIM_HAVE_MPI
    m->on = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &m->rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m->size);
    if (m->size == 1) m->on = 0;
#else
    (void)m;
    return afsim_error_set(err, AFSIM_ERR_INPUT, "this afsim was built without MPI (-DAFSIM_MPI=OFF): no MPI sweeps");
#endif
  }
  (void)err;
  return AFSIM_OK;
}

/* The worker threads of this rank: o->jobs, or one per core (one per rank under MPI), at most one per run. */
static int choose_jobs(const afsim_sweep_plan *plan, const afsim_sweep_opts *o, const mpi_ctx *m) {
  int jobs = o->jobs;
  if (jobs <= 0) {
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    jobs = m->on ? 1 : (ncpu > 0 ? (int)ncpu : 1);
  }
  if ((size_t)jobs > plan->nruns) jobs = plan->nruns > 0 ? (int)plan->nruns : 1;
  return jobs;
}

/* Rank 0 prepares the sweep (root_prepare) and tells every rank its verdict; on failure r is freed. */
static afsim_status start_everywhere(root_state *r, const afsim_sweep_opts *o, const char *journal, const mpi_ctx *m,
                                     afsim_error *err) {
  start_msg sm = {0};
  if (m->rank == 0) {
    afsim_error e;
    afsim_error_clear(&e);
    afsim_status st = root_prepare(r, o, journal, &e);
    sm.st = st;
    snprintf(sm.msg, sizeof sm.msg, "%s", e.msg);
  }
#ifdef AFSIM_HAVE_MPI
  if (m->on) MPI_Bcast(&sm, (int)sizeof sm, MPI_BYTE, 0, MPI_COMM_WORLD);
#endif
  if (sm.st != AFSIM_OK) {
    root_free(r);
    return afsim_error_set(err, (afsim_status)sm.st, "%s", sm.msg);
  }
  return AFSIM_OK;
}

/* Start the worker threads and run this rank's loop until the sweep ends; returns a failed start. */
static afsim_status run_rank(engine *e, root_state *r, const mpi_ctx *m, double t0, afsim_error *err) {
  afsim_status st;
  pthread_t *threads = calloc((size_t)e->jobs, sizeof *threads);
  if (!threads) st = afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  else st = engine_start(e, threads, err);
  if (st != AFSIM_OK) {
    /* still take part, so that no rank waits for this one */
    e->stop = 1;
  }
#ifdef AFSIM_HAVE_MPI
  if (m->rank != 0) worker_rank_loop(e);
  else
#endif
    root_loop(e, r, m, t0);
  if (threads) engine_stop(e, threads);
  free(threads);
  return st;
}

/* The complete runs recorded so far whose stored samples have I < -AFSIM_NEGATIVE_TOL. */
static void negative_runs(const root_state *r, afsim_sweep_summary *sum) {
  const afsim_sweep_plan *plan = r->plan;
  int col = afsim_sweep_column(plan, "I_min");
  sum->runs_negative_I = 0;
  sum->I_min = NAN;
  sum->I_min_run = 0;
  if (col < 0) return;
  for (size_t run = 0; run < plan->nruns; run++) {
    const double *row = r->table + run * plan->ncols;
    if (!r->have[run] || row[plan->col_status] != AFSIM_OK) continue;
    double v = row[col];
    if (!isfinite(v)) continue;
    if (v < -AFSIM_NEGATIVE_TOL) sum->runs_negative_I++;
    if (!(v >= sum->I_min)) {
      sum->I_min = v;
      sum->I_min_run = run;
    }
  }
}

/* Rank 0 after the last run: the summary, and the results if every run is recorded (else why not). */
static afsim_status root_finish(const root_state *r, const afsim_sweep_opts *o, afsim_sweep_summary *sum,
                                afsim_error *err) {
  const afsim_sweep_plan *plan = r->plan;
  afsim_status st;
  sum->runs_executed = r->executed;
  sum->runs_failed = r->failed;
  sum->runs_complete = r->recorded - r->failed;
  negative_runs(r, sum);
  sum->run_wall_s = r->run_wall;
  sum->run_cpu_s = r->run_cpu;
  if (r->fatal != AFSIM_OK) {
    *err = r->fatal_err;
    st = r->fatal;
  } else if (r->recorded == plan->nruns) {
    st = write_results(r, o, &sum->figures, err);
    sum->written = st == AFSIM_OK;
  } else if (r->not_run > 0 && !(o->stop && *o->stop)) {
    st = afsim_error_set(err, AFSIM_ERR_IO,
                         "%zu run(s) could not be executed (first: %s); the journal keeps the %zu recorded runs: run "
                         "the same command again to retry",
                         r->not_run, r->not_run_msg, r->recorded);
  } else {
    st = afsim_error_set(err, AFSIM_INTERRUPTED, "interrupted with %zu of %zu runs recorded in %s", r->recorded,
                         plan->nruns, sum->journal);
  }
  return st;
}

afsim_status afsim_sweep_execute(const afsim_sweep_plan *plan, const afsim_sweep_opts *o, afsim_sweep_summary *sum,
                                 afsim_error *err) {
  double t0 = afsim_wall_time();
  memset(sum, 0, sizeof *sum);
  mpi_ctx m = {0, 0, 1};
  afsim_status st = mpi_setup(o, &m, err);
  if (st != AFSIM_OK) return st;
  sum->rank = m.rank;
  sum->ranks = m.size;
  sum->runs_total = plan->nruns;
  sum->points = plan->npoints;
  snprintf(sum->journal, sizeof sum->journal, "%s.journal", o->output ? o->output : "");

  int jobs = choose_jobs(plan, o, &m);
  sum->jobs = jobs;
  /* each run single-threaded: OpenBLAS (the SVD's dgesdd) would otherwise start a thread per
   * core inside every worker */
  if (plan->analyses & AFSIM_SWEEP_SVD) openblas_set_num_threads(1);

  root_state r = {.plan = plan};
  if ((st = start_everywhere(&r, o, sum->journal, &m, err)) != AFSIM_OK) return st;
  sum->runs_in_journal = r.in_journal;

  engine e = {.plan = plan, .o = o, .jobs = jobs};
  if ((st = run_rank(&e, &r, &m, t0, err)) != AFSIM_OK) {
    root_free(&r);
    return st;
  }

  sum->wall_s = afsim_wall_time() - t0;
  if (m.rank != 0) return AFSIM_OK;
  st = root_finish(&r, o, sum, err);
  sum->wall_s = afsim_wall_time() - t0;
  root_free(&r);
  return st;
}
