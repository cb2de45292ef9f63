/* `afsim paper`: the jobs (one per run of a simulation, sweep point, bifurcation value,
 * and one per figure), the cache under DIR/cache/, and the scheduler that runs them in
 * child processes (fork: HDF5 is not thread-safe, and a crash stays in its child), at
 * most `jobs` at once, longest expected first, each figure as soon as its runs are there. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "afsim/paper.h"
#include "paper_internal.h"


typedef enum job_state { JOB_WAITING = 0, JOB_RUNNING, JOB_DONE, JOB_FAILED } job_state;

typedef struct paper_job {
  const paper_run_def *run; /* NULL for a figure job */
  size_t index;             /* job of the run */
  size_t figure;            /* figure job: index in paper_figures */
  char hash[17];
  char base[AFSIM_PATH_LEN]; /* DIR/cache/HASH (runs) or DIR/cache/fig-HASH */
  char name[96];
  double cost;
  job_state state;
  int cached;
  pid_t pid;
  double t_start, wall;
  double cpu; /* user + sys seconds of its child (wait4) */
  char msg[AFSIM_MSG_LEN];
  paper_values meta;
} paper_job;

/* The session the draw functions of a figure child look their runs up in. */
static struct {
  paper_job *jobs;
  size_t njobs;
  const char *outdir;
  int quick;
} session;

/* ---- values and meta files ---- */

void paper_values_put(paper_values *vs, const char *name, double x, const char *text) {
  if (vs->n == vs->cap) {
    size_t cap = vs->cap ? 2 * vs->cap : 16;
    paper_value *v = realloc(vs->v, cap * sizeof *v);
    if (!v) return;
    vs->v = v;
    vs->cap = cap;
  }
  paper_value *p = &vs->v[vs->n++];
  snprintf(p->name, sizeof p->name, "%s", name);
  p->x = x;
  snprintf(p->text, sizeof p->text, "%s", text ? text : "");
  for (char *c = p->text; *c; c++)
    if (*c == '\n' || *c == '\t' || *c == '\r') *c = ' ';
}

const paper_value *paper_values_get(const paper_values *vs, const char *name) {
  for (size_t i = vs->n; i-- > 0;)
    if (strcmp(vs->v[i].name, name) == 0) return &vs->v[i];
  return NULL;
}

double paper_val(const paper_values *vs, const char *name) {
  const paper_value *p = paper_values_get(vs, name);
  return p ? p->x : NAN;
}

void paper_values_free(paper_values *vs) {
  free(vs->v);
  vs->v = NULL;
  vs->n = vs->cap = 0;
}

afsim_status paper_meta_write(const char *path, const paper_values *vs, afsim_error *err) {
  char tmp[AFSIM_PATH_LEN + 32];
  snprintf(tmp, sizeof tmp, "%s.tmp-%ld", path, (long)getpid());
  FILE *f = fopen(tmp, "w");
  if (!f) return afsim_error_set(err, AFSIM_ERR_IO, "%s: %s", tmp, strerror(errno));
  for (size_t i = 0; i < vs->n; i++) fprintf(f, "%s\t%.17g\t%s\n", vs->v[i].name, vs->v[i].x, vs->v[i].text);
  if (fclose(f) != 0 || rename(tmp, path) != 0) {
    remove(tmp);
    return afsim_error_set(err, AFSIM_ERR_IO, "%s: %s", path, strerror(errno));
  }
  return AFSIM_OK;
}

afsim_status paper_meta_read(const char *path, paper_values *vs, afsim_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) return afsim_error_set(err, AFSIM_ERR_IO, "%s: %s", path, strerror(errno));
  char line[1024];
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = '\0';
    char *t1 = strchr(line, '\t');
    if (!t1) continue;
    *t1 = '\0';
    char *t2 = strchr(t1 + 1, '\t');
    if (t2) *t2 = '\0';
    paper_values_put(vs, line, strtod(t1 + 1, NULL), t2 ? t2 + 1 : "");
  }
  fclose(f);
  return AFSIM_OK;
}

void paper_hash(const char *text, char out[17]) {
  unsigned long long h = 14695981039346656037ULL; /* FNV-1a 64 offset basis */
  for (const unsigned char *p = (const unsigned char *)text; *p; p++) {
    h ^= *p;
    h *= 1099511628211ULL;
  }
  snprintf(out, 17, "%016llx", h);
}

/* ---- lookups for draw functions ---- */

static paper_job *find_job(const char *id, size_t index) {
  for (size_t i = 0; i < session.njobs; i++)
    if (session.jobs[i].run && strcmp(session.jobs[i].run->id, id) == 0 && session.jobs[i].index == index)
      return &session.jobs[i];
  return NULL;
}

const char *paper_run_file(const char *id) {
  static char path[AFSIM_PATH_LEN + 16];
  paper_job *j = find_job(id, 0);
  if (!j) return NULL;
  snprintf(path, sizeof path, "%s.h5", j->base);
  return path;
}

const char *paper_run_base(const char *id);
const char *paper_run_base(const char *id) {
  paper_job *j = find_job(id, 0);
  return j ? j->base : NULL;
}

const paper_values *paper_run_meta(const char *id, size_t index) {
  paper_job *j = find_job(id, index);
  if (!j) return NULL;
  if (j->meta.n == 0) {
    char path[AFSIM_PATH_LEN + 16];
    snprintf(path, sizeof path, "%s.meta", j->base);
    afsim_error e;
    if (paper_meta_read(path, &j->meta, &e) != AFSIM_OK) return NULL;
  }
  return &j->meta;
}

size_t paper_run_jobs(const char *id) {
  size_t n = 0;
  for (size_t i = 0; i < session.njobs; i++)
    if (session.jobs[i].run && strcmp(session.jobs[i].run->id, id) == 0) n++;
  return n;
}

const char *paper_panel_path(paper_fig_out *out, const char *name, const char *alt) {
  static char path[AFSIM_PATH_LEN + 200];
  if (out->npanels < PAPER_MAX_PANELS) {
    paper_panel *p = &out->panels[out->npanels++];
    snprintf(p->file, sizeof p->file, "fig%02d_%s%s.png", out->number, name, out->quick ? "_quick" : "");
    snprintf(p->alt, sizeof p->alt, "%s", alt);
    snprintf(path, sizeof path, "%s/%s", out->outdir, p->file);
  } else {
    snprintf(path, sizeof path, "%s/fig%02d_overflow.png", out->outdir, out->number);
  }
  return path;
}

void paper_note(paper_fig_out *out, const char *fmt, ...) {
  size_t used = strlen(out->notes);
  if (used + 2 >= sizeof out->notes) return;
  if (used) out->notes[used++] = ' ', out->notes[used] = '\0';
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(out->notes + used, sizeof out->notes - used, fmt, ap);
  va_end(ap);
}

/* ---- figure output <-> meta ---- */

static afsim_status fig_out_write(const paper_fig_out *o, const char *path, afsim_error *err) {
  paper_values vs = {0};
  for (size_t i = 0; i < o->npanels; i++) {
    char name[PAPER_NAME_LEN];
    snprintf(name, sizeof name, "panel:%s", o->panels[i].file);
    paper_values_put(&vs, name, (double)i, o->panels[i].alt);
  }
  size_t len = strlen(o->notes);
  for (size_t k = 0; k < len; k += PAPER_TEXT_LEN - 1) {
    char chunk[PAPER_TEXT_LEN];
    snprintf(chunk, sizeof chunk, "%.*s", PAPER_TEXT_LEN - 1, o->notes + k);
    paper_values_put(&vs, "note:", 0, chunk);
  }
  for (size_t i = 0; i < o->values.n; i++) paper_values_put(&vs, o->values.v[i].name, o->values.v[i].x, o->values.v[i].text);
  afsim_status st = paper_meta_write(path, &vs, err);
  paper_values_free(&vs);
  return st;
}

static void fig_out_read(paper_fig_out *o, const paper_values *vs) {
  for (size_t i = 0; i < vs->n; i++) {
    const paper_value *v = &vs->v[i];
    if (strncmp(v->name, "panel:", 6) == 0 && o->npanels < PAPER_MAX_PANELS) {
      paper_panel *p = &o->panels[o->npanels++];
      snprintf(p->file, sizeof p->file, "%s", v->name + 6);
      snprintf(p->alt, sizeof p->alt, "%s", v->text);
    } else if (strcmp(v->name, "note:") == 0) {
      size_t used = strlen(o->notes);
      snprintf(o->notes + used, sizeof o->notes - used, "%s", v->text);
    } else {
      paper_values_put(&o->values, v->name, v->x, v->text);
    }
  }
}

/* ---- selection ---- */

static afsim_status parse_only(const char *only, int *selected, afsim_error *err) {
  for (size_t i = 0; i < paper_nfigures; i++) selected[i] = only == NULL;
  if (!only) return AFSIM_OK;
  char buf[512];
  snprintf(buf, sizeof buf, "%s", only);
  int any = 0;
  for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    int found = 0;
    char *end;
    long n = strtol(tok, &end, 10);
    for (size_t i = 0; i < paper_nfigures; i++)
      if ((*end == '\0' && end != tok && paper_figures[i].info.number == n) ||
          strcmp(paper_figures[i].info.label, tok) == 0)
        selected[i] = found = 1;
    if (!found)
      return afsim_error_set(err, AFSIM_ERR_INPUT,
                             "--only: no figure '%s' (figures are 1..%zu or their labels, e.g. Pe_R, merge)", tok,
                             paper_nfigures);
    any = 1;
  }
  if (!any) return afsim_error_set(err, AFSIM_ERR_INPUT, "--only: empty list");
  return AFSIM_OK;
}

static int make_dir(const char *path) { return mkdir(path, 0777) == 0 || errno == EEXIST; }

static int file_exists(const char *path) {
  struct stat s;
  return stat(path, &s) == 0;
}

/* ---- child processes ---- */

static void child_fail(const char *base, const char *msg) {
  char path[AFSIM_PATH_LEN + 16];
  snprintf(path, sizeof path, "%s.err", base);
  FILE *f = fopen(path, "w");
  if (f) {
    fputs(msg, f);
    fclose(f);
  }
}

static void run_child(paper_job *j) {
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  afsim_error err;
  afsim_error_clear(&err);
  afsim_status st;
  if (j->run) {
    st = paper_run_execute(j->run, j->index, session.quick, j->base, &err);
  } else {
    const paper_figure_def *fd = &paper_figures[j->figure];
    paper_fig_out *o = calloc(1, sizeof *o);
    if (!o) _exit(3);
    o->outdir = session.outdir;
    o->quick = session.quick;
    o->number = fd->info.number;
    double t0 = afsim_wall_time();
    st = fd->draw(o, &err);
    paper_values_put(&o->values, "draw_wall_s", afsim_wall_time() - t0, NULL);
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) == 0)
      paper_values_put(&o->values, "draw_cpu_s",
                       (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
                           1e-6 * (double)ru.ru_stime.tv_usec,
                       NULL);
    if (st == AFSIM_OK) {
      char path[AFSIM_PATH_LEN + 16];
      snprintf(path, sizeof path, "%s.meta", j->base);
      st = fig_out_write(o, path, &err);
    }
  }
  if (st != AFSIM_OK) {
    child_fail(j->base, err.msg[0] ? err.msg : "failed");
    _exit(1);
  }
  _exit(0);
}

static void read_err(paper_job *j, const char *fallback) {
  char path[AFSIM_PATH_LEN + 16];
  snprintf(path, sizeof path, "%s.err", j->base);
  FILE *f = fopen(path, "r");
  j->msg[0] = '\0';
  if (f) {
    size_t n = fread(j->msg, 1, sizeof j->msg - 1, f);
    j->msg[n] = '\0';
    fclose(f);
  }
  if (!j->msg[0]) snprintf(j->msg, sizeof j->msg, "%s", fallback);
}

static int deps_state(const paper_job *jobs, size_t njobs, const paper_job *fj, char *msg, size_t len) {
  /* 0 waiting, 1 ready, -1 a dependency failed */
  const paper_figure_def *fd = &paper_figures[fj->figure];
  int ready = 1;
  for (size_t r = 0; fd->runs[r]; r++)
    for (size_t i = 0; i < njobs; i++) {
      const paper_job *j = &jobs[i];
      if (!j->run || strcmp(j->run->id, fd->runs[r]) != 0) continue;
      if (j->state == JOB_FAILED) {
        snprintf(msg, len, "run %s: %.900s", j->run->id, j->msg);
        return -1;
      }
      if (j->state != JOB_DONE) ready = 0;
    }
  return ready;
}

static double now_s(void) { return afsim_wall_time(); }

static double rusage_cpu(const struct rusage *ru) {
  return (double)ru->ru_utime.tv_sec + 1e-6 * (double)ru->ru_utime.tv_usec + (double)ru->ru_stime.tv_sec +
         1e-6 * (double)ru->ru_stime.tv_usec;
}

/* ---- the job list ---- */

typedef struct job_list {
  paper_job *jobs;
  size_t n, cap;
  size_t nrun;          /* jobs[0 .. nrun) are runs, the rest figures */
  size_t fig_job[64];   /* figure f's job (selected figures only) */
} job_list;

/* A new zeroed job at the end of the list (NULL: out of memory, err set). */
static paper_job *job_add(job_list *l, afsim_error *err) {
  if (l->n == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 256;
    paper_job *nj = realloc(l->jobs, cap * sizeof *nj);
    if (!nj) {
      afsim_error_set(err, AFSIM_ERR_NOMEM, "paper: out of memory");
      return NULL;
    }
    memset(nj + l->cap, 0, (cap - l->cap) * sizeof *nj);
    l->jobs = nj;
    l->cap = cap;
  }
  return &l->jobs[l->n++];
}

static int run_needed(const paper_run_def *r, const int *selected) {
  for (size_t f = 0; f < paper_nfigures; f++)
    if (selected[f])
      for (size_t k = 0; paper_figures[f].runs[k]; k++)
        if (strcmp(paper_figures[f].runs[k], r->id) == 0) return 1;
  return 0;
}

/* One job per job of every run a selected figure needs, keyed by the hash of its key text. */
static afsim_status add_run_jobs(job_list *l, const char *cache, int quick, const int *selected, afsim_error *err) {
  for (size_t ri = 0; ri < paper_nruns; ri++) {
    const paper_run_def *r = &paper_runs[ri];
    if (!run_needed(r, selected)) continue;
    size_t count;
    afsim_status st = paper_run_count(r, quick, &count, err);
    if (st != AFSIM_OK) return st;
    for (size_t k = 0; k < count; k++) {
      paper_job *j = job_add(l, err);
      if (!j) return AFSIM_ERR_NOMEM;
      j->run = r;
      j->index = k;
      char *key = paper_run_key_text(r, k, quick, err);
      if (!key) return AFSIM_ERR_INPUT;
      paper_hash(key, j->hash);
      free(key);
      snprintf(j->base, sizeof j->base, "%.990s/%s", cache, j->hash);
      if (count > 1)
        snprintf(j->name, sizeof j->name, "%s[%zu]", r->id, k);
      else
        snprintf(j->name, sizeof j->name, "%s", r->id);
      j->cost = quick ? r->cost / 20 : r->cost;
    }
  }
  l->nrun = l->n;
  return AFSIM_OK;
}

/* One job per selected figure: hash of the figure, mode, version and its runs' hashes. */
static afsim_status add_figure_jobs(job_list *l, const char *cache, int quick, const int *selected, afsim_error *err) {
  for (size_t f = 0; f < paper_nfigures; f++) {
    if (!selected[f]) continue;
    paper_job *fj = job_add(l, err);
    if (!fj) return AFSIM_ERR_NOMEM;
    fj->figure = f;
    char key[8192];
    snprintf(key, sizeof key, "afsim %s figure %d quick %d", afsim_version(), paper_figures[f].info.number, quick);
    for (size_t k = 0; paper_figures[f].runs[k]; k++)
      for (size_t i = 0; i < l->nrun; i++)
        if (strcmp(l->jobs[i].run->id, paper_figures[f].runs[k]) == 0) {
          size_t used = strlen(key);
          snprintf(key + used, sizeof key - used, " %s", l->jobs[i].hash);
        }
    paper_hash(key, fj->hash);
    snprintf(fj->base, sizeof fj->base, "%.990s/fig-%s", cache, fj->hash);
    snprintf(fj->name, sizeof fj->name, "figure %d", paper_figures[f].info.number);
    fj->cost = 0.5;
    l->fig_job[f] = (size_t)(fj - l->jobs);
  }
  return AFSIM_OK;
}

/* Whether a job's results are in the cache (a figure also needs every panel file); clears
 * its old error file, and with force its meta file. */
static int job_cached(const paper_job *j, const char *outdir, int force) {
  char meta[AFSIM_PATH_LEN + 16], errf[AFSIM_PATH_LEN + 16];
  snprintf(meta, sizeof meta, "%s.meta", j->base);
  snprintf(errf, sizeof errf, "%s.err", j->base);
  remove(errf);
  if (force) {
    remove(meta);
    return 0;
  }
  if (!file_exists(meta)) return 0;
  if (j->run) return 1;
  paper_values vs = {0};
  afsim_error e;
  int ok = paper_meta_read(meta, &vs, &e) == AFSIM_OK;
  for (size_t k = 0; ok && k < vs.n; k++)
    if (strncmp(vs.v[k].name, "panel:", 6) == 0) {
      char p[AFSIM_PATH_LEN + 200];
      snprintf(p, sizeof p, "%s/%s", outdir, vs.v[k].name + 6);
      if (!file_exists(p)) ok = 0;
    }
  paper_values_free(&vs);
  return ok;
}

/* ---- the scheduler ---- */

typedef struct sched {
  paper_job *jobs;
  size_t njobs, nrun;
  int maxjobs;
  size_t done, failed, running, ncached;
  double est_done, act_done, last_report, t_begin;
  const char *last;
} sched;

/* Figures whose runs failed fail with the run's message. */
static void fail_blocked_figures(sched *s) {
  for (size_t i = s->nrun; i < s->njobs; i++) {
    paper_job *j = &s->jobs[i];
    if (j->state != JOB_WAITING) continue;
    char msg[AFSIM_MSG_LEN];
    if (deps_state(s->jobs, s->njobs, j, msg, sizeof msg) < 0) {
      j->state = JOB_FAILED;
      snprintf(j->msg, sizeof j->msg, "%s", msg);
      s->done++, s->failed++;
    }
  }
}

/* The next job: a ready figure first, else the waiting run of largest expected cost. */
static paper_job *pick_job(const sched *s) {
  for (size_t i = s->nrun; i < s->njobs; i++)
    if (s->jobs[i].state == JOB_WAITING && deps_state(s->jobs, s->njobs, &s->jobs[i], NULL, 0) == 1)
      return &s->jobs[i];
  paper_job *pick = NULL;
  for (size_t k = 0; k < s->nrun; k++)
    if (s->jobs[k].state == JOB_WAITING && (!pick || s->jobs[k].cost > pick->cost)) pick = &s->jobs[k];
  return pick;
}

static void start_jobs(sched *s) {
  while ((int)s->running < s->maxjobs) {
    paper_job *pick = pick_job(s);
    if (!pick) break;
    pid_t pid = fork();
    if (pid < 0) {
      pick->state = JOB_FAILED;
      snprintf(pick->msg, sizeof pick->msg, "fork: %s", strerror(errno));
      s->done++, s->failed++;
      continue;
    }
    if (pid == 0) run_child(pick);
    pick->pid = pid;
    pick->state = JOB_RUNNING;
    pick->t_start = now_s();
    s->running++;
  }
}

/* Reap one finished child, if any: its state, wall time and CPU seconds (user + sys of the
 * child and its threads, from wait4). Returns its pid, 0 if none finished. */
static pid_t reap_one(sched *s) {
  int status;
  struct rusage ru;
  pid_t pid = wait4(-1, &status, WNOHANG, &ru);
  if (pid <= 0) return 0;
  for (size_t i = 0; i < s->njobs; i++) {
    paper_job *j = &s->jobs[i];
    if (j->state != JOB_RUNNING || j->pid != pid) continue;
    j->wall = now_s() - j->t_start;
    j->cpu = rusage_cpu(&ru);
    s->running--;
    s->done++;
    s->last = j->name;
    s->est_done += j->cost;
    s->act_done += j->wall;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      j->state = JOB_DONE;
      continue;
    }
    j->state = JOB_FAILED;
    s->failed++;
    char why[128];
    if (WIFSIGNALED(status))
      snprintf(why, sizeof why, "killed by signal %d", WTERMSIG(status));
    else
      snprintf(why, sizeof why, "exit status %d", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    read_err(j, why);
  }
  return pid;
}

static void report_progress(sched *s, const afsim_paper_opts *o, int finished) {
  double t = now_s();
  if (!o->progress || (!finished && t - s->last_report < 0.2)) return;
  s->last_report = t;
  double rest = 0;
  for (size_t i = 0; i < s->njobs; i++)
    if (s->jobs[i].state == JOB_WAITING || s->jobs[i].state == JOB_RUNNING) rest += s->jobs[i].cost;
  double scale = s->est_done > 0 ? s->act_done / s->est_done : NAN;
  afsim_paper_progress p = {.total = s->njobs, .done = s->done, .running = s->running, .failed = s->failed,
                            .cached = s->ncached, .elapsed_s = t - s->t_begin,
                            .eta_s = isfinite(scale) ? rest * scale / s->maxjobs : NAN, .last = s->last};
  o->progress(o->ctx, &p);
}

static void stop_children(sched *s) {
  for (size_t i = 0; i < s->njobs; i++)
    if (s->jobs[i].state == JOB_RUNNING) kill(s->jobs[i].pid, SIGTERM);
  for (size_t i = 0; i < s->njobs; i++)
    if (s->jobs[i].state == JOB_RUNNING) waitpid(s->jobs[i].pid, NULL, 0);
}

/* Run every job not cached; 1 if stopped (the running children are terminated). */
static int run_jobs(sched *s, const afsim_paper_opts *o) {
  while (s->done < s->njobs) {
    if (o->stop && *o->stop) {
      stop_children(s);
      return 1;
    }
    fail_blocked_figures(s);
    start_jobs(s);
    pid_t pid = reap_one(s);
    if (!pid) {
      struct timespec ts = {0, 50 * 1000 * 1000};
      nanosleep(&ts, NULL);
    }
    report_progress(s, o, pid > 0);
  }
  return 0;
}

/* ---- collecting the figures' results ---- */

typedef struct collected {
  paper_fig_out *outs;
  const char **fig_status;
  char (*fig_msg)[AFSIM_MSG_LEN + 64];
  double *fig_wall, *fig_run_wall, *fig_run_cpu;
  paper_values values;
} collected;

static int collected_alloc(collected *c) {
  memset(c, 0, sizeof *c);
  c->outs = calloc(paper_nfigures, sizeof *c->outs);
  c->fig_status = calloc(paper_nfigures, sizeof *c->fig_status);
  c->fig_msg = calloc(paper_nfigures, sizeof *c->fig_msg);
  c->fig_wall = calloc(paper_nfigures, sizeof *c->fig_wall);
  c->fig_run_wall = calloc(paper_nfigures, sizeof *c->fig_run_wall);
  c->fig_run_cpu = calloc(paper_nfigures, sizeof *c->fig_run_cpu);
  return c->outs && c->fig_status && c->fig_msg && c->fig_wall && c->fig_run_wall && c->fig_run_cpu;
}

static void collected_free(collected *c) {
  if (c->outs)
    for (size_t f = 0; f < paper_nfigures; f++) paper_values_free(&c->outs[f].values);
  free(c->outs);
  free(c->fig_status);
  free(c->fig_msg);
  free(c->fig_wall);
  free(c->fig_run_wall);
  free(c->fig_run_cpu);
  paper_values_free(&c->values);
}

/* Wall and CPU seconds of figure f's runs (from their meta files: also for cached runs). */
static void figure_run_times(const job_list *l, size_t f, collected *c) {
  const paper_figure_def *fd = &paper_figures[f];
  for (size_t k = 0; fd->runs[k]; k++)
    for (size_t i = 0; i < l->nrun; i++)
      if (strcmp(l->jobs[i].run->id, fd->runs[k]) == 0) {
        const paper_values *m = paper_run_meta(l->jobs[i].run->id, l->jobs[i].index);
        double w = m ? paper_val(m, "wall_s") : NAN, cpu = m ? paper_val(m, "cpu_s") : NAN;
        if (isfinite(w)) c->fig_run_wall[f] += w;
        if (isfinite(cpu)) c->fig_run_cpu[f] += cpu;
      }
}

/* Figure f's panels, notes and values (prefixed fN.), or its failure. */
static void collect_figure(const job_list *l, size_t f, const afsim_paper_opts *o, collected *c) {
  const paper_job *fj = &l->jobs[l->fig_job[f]];
  paper_fig_out *out = &c->outs[f];
  out->number = paper_figures[f].info.number;
  out->quick = o->quick;
  out->outdir = o->outdir;
  figure_run_times(l, f, c);
  if (fj->state == JOB_DONE) {
    char meta[AFSIM_PATH_LEN + 16];
    snprintf(meta, sizeof meta, "%s.meta", fj->base);
    paper_values vs = {0};
    afsim_error e;
    if (paper_meta_read(meta, &vs, &e) == AFSIM_OK) {
      fig_out_read(out, &vs);
      c->fig_status[f] = NULL;
    } else {
      snprintf(c->fig_msg[f], sizeof c->fig_msg[f], "%s", e.msg);
      c->fig_status[f] = c->fig_msg[f];
    }
    paper_values_free(&vs);
    c->fig_wall[f] = paper_val(&out->values, "draw_wall_s");
    for (size_t k = 0; k < out->values.n; k++) {
      char name[PAPER_NAME_LEN];
      snprintf(name, sizeof name, "f%d.%.56s", out->number, out->values.v[k].name);
      paper_values_put(&c->values, name, out->values.v[k].x, out->values.v[k].text);
    }
  } else {
    snprintf(c->fig_msg[f], sizeof c->fig_msg[f], "%s", fj->msg[0] ? fj->msg : "not drawn");
    c->fig_status[f] = c->fig_msg[f];
  }
  if (c->fig_status[f]) {
    char name[PAPER_NAME_LEN];
    snprintf(name, sizeof name, "f%d.failed", out->number);
    paper_values_put(&c->values, name, 1, c->fig_status[f]);
  }
}

/* CPU seconds a job needed (this call's wait4, else what its meta file recorded). */
static double job_cpu(const paper_job *j) {
  if (!j->cached && j->cpu > 0) return j->cpu;
  const paper_values *m = j->run ? paper_run_meta(j->run->id, j->index) : NULL;
  if (j->run) return m ? paper_val(m, "cpu_s") : NAN;
  char meta[AFSIM_PATH_LEN + 16];
  snprintf(meta, sizeof meta, "%s.meta", j->base);
  paper_values vs = {0};
  afsim_error e;
  double x = paper_meta_read(meta, &vs, &e) == AFSIM_OK ? paper_val(&vs, "draw_cpu_s") : NAN;
  paper_values_free(&vs);
  return x;
}

/* The wall time of the whole report on `slots` quiet cores: the scheduler's own order
 * (a ready figure first, else the longest expected run) replayed with each job's CPU
 * seconds as its duration. */
static double quiet_estimate(const job_list *l, const double *cpu, int slots) {
  size_t n = l->n;
  double *finish = malloc(n * sizeof *finish), *slot = calloc((size_t)slots, sizeof *slot);
  sched s = {.jobs = malloc(n * sizeof *s.jobs), .njobs = n, .nrun = l->nrun};
  if (!finish || !slot || !s.jobs) {
    free(finish), free(slot), free(s.jobs);
    return NAN;
  }
  memcpy(s.jobs, l->jobs, n * sizeof *s.jobs);
  for (size_t i = 0; i < n; i++) s.jobs[i].state = JOB_WAITING, finish[i] = INFINITY;
  double t = 0, end = 0;
  for (size_t started = 0; started < n;) {
    /* jobs finished by t are done; a free slot takes the next job the scheduler would pick */
    for (size_t i = 0; i < n; i++)
      if (s.jobs[i].state == JOB_RUNNING && finish[i] <= t) s.jobs[i].state = JOB_DONE;
    int k = 0;
    for (int q = 1; q < slots; q++)
      if (slot[q] < slot[k]) k = q;
    paper_job *p = slot[k] <= t ? pick_job(&s) : NULL;
    if (p) {
      size_t i = (size_t)(p - s.jobs);
      p->state = JOB_RUNNING;
      finish[i] = t + (isfinite(cpu[i]) ? cpu[i] : 0);
      slot[k] = finish[i];
      end = fmax(end, finish[i]);
      started++;
      continue;
    }
    /* nothing to start now: advance to the next finish */
    double next = INFINITY;
    for (size_t i = 0; i < n; i++)
      if (s.jobs[i].state == JOB_RUNNING && finish[i] > t) next = fmin(next, finish[i]);
    if (!isfinite(next)) break;
    t = next;
  }
  free(s.jobs), free(finish), free(slot);
  return end;
}

static void sum_times(const job_list *l, int slots, afsim_paper_summary *sum) {
  double *cpu = malloc(l->n * sizeof *cpu);
  if (!cpu) return;
  for (size_t i = 0; i < l->n; i++) {
    cpu[i] = job_cpu(&l->jobs[i]);
    if (!l->jobs[i].cached && isfinite(l->jobs[i].cpu)) sum->cpu_s += l->jobs[i].cpu;
    if (isfinite(cpu[i])) sum->cpu_all_s += cpu[i];
    if (isfinite(cpu[i]) && cpu[i] > sum->cpu_longest_s) sum->cpu_longest_s = cpu[i];
  }
  sum->quiet_slots = slots;
  sum->quiet_estimate_s = quiet_estimate(l, cpu, slots);
  free(cpu);
}

static void job_list_free(job_list *l) {
  for (size_t i = 0; i < l->n; i++) paper_values_free(&l->jobs[i].meta);
  free(l->jobs);
  memset(&session, 0, sizeof session);
}

/* The jobs of the selected figures, before anything is written (bad tables are input errors). */
static afsim_status build_jobs(const afsim_paper_opts *o, const int *selected, const char *cache, job_list *l,
                               afsim_error *err) {
  memset(l, 0, sizeof *l);
  afsim_status st = add_run_jobs(l, cache, o->quick, selected, err);
  if (st == AFSIM_OK) st = add_figure_jobs(l, cache, o->quick, selected, err);
  if (st != AFSIM_OK) {
    free(l->jobs);
    l->jobs = NULL;
  }
  return st;
}

/* Collect every selected figure and write the report. */
static afsim_status write_results(const job_list *l, const afsim_paper_opts *o, const int *selected,
                                  afsim_paper_summary *sum, afsim_error *err) {
  collected c;
  afsim_status st;
  if (!collected_alloc(&c)) {
    st = afsim_error_set(err, AFSIM_ERR_NOMEM, "paper: out of memory");
  } else {
    for (size_t f = 0; f < paper_nfigures; f++) {
      if (!selected[f]) continue;
      sum->figures++;
      collect_figure(l, f, o, &c);
      if (c.fig_status[f]) sum->figures_failed++;
    }
    for (size_t i = 0; i < l->nrun; i++) {
      sum->runs++;
      if (l->jobs[i].cached) sum->runs_cached++;
      if (l->jobs[i].state == JOB_FAILED) sum->runs_failed++;
    }
    paper_report_data d = {.outdir = o->outdir, .quick = o->quick, .nfig = paper_nfigures, .selected = selected,
                           .outs = c.outs, .fig_status = c.fig_status, .fig_wall = c.fig_wall,
                           .fig_run_wall = c.fig_run_wall, .fig_run_cpu = c.fig_run_cpu, .values = &c.values};
    st = paper_report_write(&d, sum, err);
  }
  collected_free(&c);
  return st;
}

afsim_status afsim_paper_generate(const afsim_paper_opts *o, afsim_paper_summary *sum, afsim_error *err) {
  memset(sum, 0, sizeof *sum);
  double t_begin = now_s();
  if (!o->outdir || !*o->outdir) return afsim_error_set(err, AFSIM_ERR_INPUT, "paper: no output directory");
  int selected[64];
  afsim_status st = parse_only(o->only, selected, err);
  if (st != AFSIM_OK) return st;
  char cache[AFSIM_PATH_LEN + 16];
  snprintf(cache, sizeof cache, "%s/cache", o->outdir);
  job_list l;
  if ((st = build_jobs(o, selected, cache, &l, err)) != AFSIM_OK) return st;
  if (!make_dir(o->outdir) || !make_dir(cache)) {
    free(l.jobs);
    return afsim_error_set(err, AFSIM_ERR_IO, "%s: cannot create (%s)", cache, strerror(errno));
  }
  sched s = {.jobs = l.jobs, .njobs = l.n, .nrun = l.nrun, .t_begin = t_begin, .last = ""};
  for (size_t i = 0; i < l.n; i++)
    if (job_cached(&l.jobs[i], o->outdir, o->force)) l.jobs[i].state = JOB_DONE, l.jobs[i].cached = 1, s.ncached++;
  s.done = s.ncached;
  session.jobs = l.jobs;
  session.njobs = l.n;
  session.outdir = o->outdir;
  session.quick = o->quick;
  s.maxjobs = o->jobs > 0 ? o->jobs : (int)sysconf(_SC_NPROCESSORS_ONLN);
  if (s.maxjobs < 1) s.maxjobs = 1;
  if (run_jobs(&s, o)) {
    job_list_free(&l);
    return afsim_error_set(err, AFSIM_INTERRUPTED, "paper: interrupted (finished runs are cached)");
  }
  sum_times(&l, s.maxjobs, sum);
  sum->wall_s = now_s() - t_begin; /* for the report; the final value below */
  st = write_results(&l, o, selected, sum, err);
  sum->wall_s = now_s() - t_begin;
  if (st == AFSIM_OK && sum->figures_failed > 0)
    st = afsim_error_set(err, AFSIM_ERR_RUN, "paper: %zu of %zu figures failed (see %s)", sum->figures_failed,
                         sum->figures, sum->index_html);
  job_list_free(&l);
  return st;
}

/* ---- tables (read-only views) ---- */

const char *afsim_paper_verdict_name(afsim_paper_verdict v) {
  switch (v) {
  case AFSIM_PAPER_REPRODUCED: return "reproduced";
  case AFSIM_PAPER_DIFFERS: return "differs";
  case AFSIM_PAPER_NOT_REPRODUCIBLE: return "not reproducible";
  }
  return "?";
}

size_t afsim_paper_figure_count(void) { return paper_nfigures; }
const afsim_paper_figure_info *afsim_paper_figure(size_t i) { return i < paper_nfigures ? &paper_figures[i].info : NULL; }
size_t afsim_paper_claim_count(void) { return paper_nclaims; }
const afsim_paper_claim_info *afsim_paper_claim(size_t i) { return i < paper_nclaims ? &paper_claims[i].info : NULL; }
