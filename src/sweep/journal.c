/* The journal of a sweep: one text line per finished run, appended by one write(2) and
 * made durable by fsync before the next run is counted as done, so that a sweep killed
 * at any moment (SIGINT, kill -9, power loss) resumes with exactly the runs it lacks.
 *
 *   # afsim sweep journal 2 fingerprint=<16 hex> runs=<n> columns=<c>
 *   <run>\t<status>\t<value 0>\t...\t<value c-1>\t<message>\t*<16 hex>\n
 *
 * The last field is a checksum (FNV-1a, 64 bit) of the record before it, so a record
 * edited or damaged on disk is refused instead of read as a result. Journals of version 1
 * (no checksums) are still read, and their new records get checksums.
 *
 * Values are written as the shortest text that reads back to the same double, so the
 * results written from a resumed journal equal those of an uninterrupted sweep. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "afsim/sweep.h"

#define JOURNAL_MAGIC "# afsim sweep journal 2"
#define JOURNAL_MAGIC_V1 "# afsim sweep journal 1"

/* FNV-1a over n bytes. */
static unsigned long long record_sum(const char *p, size_t n) {
  unsigned long long h = 1469598103934665603ULL;
  for (size_t i = 0; i < n; i++) h = (h ^ (unsigned char)p[i]) * 1099511628211ULL;
  return h;
}

/* Split off and check the trailing "\t*<16 hex>" of line: 1 if it is there and matches
 * (the line is cut before it), 0 if it is absent, -1 if it does not match. */
static int check_sum(char *line) {
  char *tab = strrchr(line, '\t');
  if (!tab || tab[1] != '*') return 0;
  char *end;
  unsigned long long want = strtoull(tab + 2, &end, 16);
  if (end != tab + 18 || *end) return -1;
  if (record_sum(line, (size_t)(tab - line)) != want) return -1;
  *tab = '\0';
  return 1;
}

struct afsim_sweep_journal {
  int fd;
  size_t ncols;
  char path[AFSIM_PATH_LEN + 16];
};

static void number_text(double v, char *buf, size_t len) {
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(buf, len, "%.*g", prec, v);
    if (strtod(buf, NULL) == v || isnan(v)) return;
  }
}

static int write_all(int fd, const char *buf, size_t n) {
  /* one write(2) for a line; a short write (disk full) is finished, and the line then
   * counts only once it ends with its newline */
  while (n > 0) {
    ssize_t w = write(fd, buf, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    buf += w;
    n -= (size_t)w;
  }
  return 0;
}

static void header_line(const afsim_sweep_plan *plan, char *buf, size_t len, const char *magic) {
  snprintf(buf, len, "%s fingerprint=%016llx runs=%zu columns=%zu\n", magic, plan->fingerprint, plan->nruns,
           plan->ncols);
}

/* Parse one record line (without its newline). */
static int parse_record(char *line, const afsim_sweep_plan *plan, afsim_sweep_record *rec) {
  memset(rec, 0, sizeof *rec);
  char *p = line, *end;
  unsigned long long run = strtoull(p, &end, 10);
  if (end == p || *end != '\t' || run >= plan->nruns) return -1;
  rec->run = (size_t)run;
  p = end + 1;
  long status = strtol(p, &end, 10);
  if (end == p || *end != '\t' || status < 0 || status > AFSIM_INTERRUPTED) return -1;
  rec->status = (afsim_status)status;
  p = end + 1;
  for (size_t c = 0; c < plan->ncols; c++) {
    rec->values[c] = strtod(p, &end);
    if (end == p || *end != '\t') return -1;
    p = end + 1;
  }
  snprintf(rec->message, sizeof rec->message, "%s", p);
  return 0;
}

/* Open (creating) j's file at path for appending and take its lock; on failure free j. */
static afsim_status journal_open_locked(afsim_sweep_journal *j, const char *path, afsim_error *err) {
  j->fd = open(path, O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (j->fd < 0) {
    afsim_status st = afsim_error_set(err, AFSIM_ERR_INPUT, "%s: cannot create the sweep journal: %s", path,
                                      strerror(errno));
    free(j);
    return st;
  }
  /* one sweep per journal: a second one would interleave its runs with ours (the lock goes
   * with the process, also when it is killed) */
  if (flock(j->fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
    afsim_sweep_journal_close(j);
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s is in use by another running sweep", path);
  }
  return AFSIM_OK;
}

/* The first size bytes of fd in a new NUL-terminated buffer (NULL: out of memory); *got: the bytes read. */
static char *read_whole(int fd, size_t size, size_t *got_out) {
  char *text = malloc(size + 1);
  if (!text) return NULL;
  size_t got = 0;
  while (got < size) {
    ssize_t r = pread(fd, text + got, size - got, (off_t)got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += (size_t)r;
  }
  text[got] = '\0';
  *got_out = got;
  return text;
}

/* Check that text starts with this sweep's header (version 2, or version 1: *legacy = 1). */
static afsim_status check_header(const char *text, size_t got, const char *header, const char *header_v1,
                                 const char *path, int *legacy_out, afsim_error *err) {
  size_t hlen = strlen(header);
  int legacy = got >= hlen && memcmp(text, header_v1, hlen) == 0; /* same length as header */
  *legacy_out = legacy;
  if (legacy || (got >= hlen && memcmp(text, header, hlen) == 0)) return AFSIM_OK;
  int ours = strncmp(text, JOURNAL_MAGIC, strlen(JOURNAL_MAGIC)) == 0 ||
             strncmp(text, JOURNAL_MAGIC_V1, strlen(JOURNAL_MAGIC_V1)) == 0;
  if (!ours)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "%s exists and is not an afsim sweep journal: use another -o", path);
  return afsim_error_set(err, AFSIM_ERR_INPUT,
                         "%s belongs to another sweep (other base configuration, values, seeds or analyses): use "
                         "another -o, or --fresh to discard it and start over",
                         path);
}

/* Check each complete record after the header (hlen bytes) and hand it to on_record; *good: their end. */
static afsim_status replay_records(char *text, size_t got, size_t hlen, int legacy, const afsim_sweep_plan *plan,
                                   const char *path, void (*on_record)(void *ctx, const afsim_sweep_record *rec),
                                   void *ctx, size_t *good_out, afsim_error *err) {
  /* every complete line is a record; a torn last line (no newline: killed while
   * writing) is cut off so that the next record starts on a line of its own */
  size_t pos = hlen, good = hlen;
  while (pos < got) {
    char *nl = memchr(text + pos, '\n', got - pos);
    if (!nl) break;
    *nl = '\0';
    afsim_sweep_record rec;
    int sum = check_sum(text + pos);
    if (sum < 0 || (sum == 0 && !legacy) || parse_record(text + pos, plan, &rec) != 0) {
      long line = 2;
      for (size_t i = hlen; i < pos; i++) line += text[i] == '\0';
      return afsim_error_set(err, AFSIM_ERR_INPUT, "%s:%ld: %s (remove the file, or --fresh)", path, line,
                             sum < 0 ? "the record fails its checksum (edited or damaged)"
                                     : sum == 0 && !legacy ? "a record without its checksum"
                                                           : "not a record of this sweep");
    }
    if (on_record) on_record(ctx, &rec);
    pos = (size_t)(nl - text) + 1;
    good = pos;
  }
  *good_out = good;
  return AFSIM_OK;
}

/* Read j's existing file (size bytes), check its header and replay its records (*good, *got: see above). */
static afsim_status journal_replay(const afsim_sweep_journal *j, const char *path, const afsim_sweep_plan *plan,
                                   size_t size, void (*on_record)(void *ctx, const afsim_sweep_record *rec),
                                   void *ctx, size_t *good, size_t *got, afsim_error *err) {
  char header[256], header_v1[256];
  header_line(plan, header, sizeof header, JOURNAL_MAGIC);
  header_line(plan, header_v1, sizeof header_v1, JOURNAL_MAGIC_V1);
  /* read it whole (about 20 bytes per value) */
  char *text = read_whole(j->fd, size, got);
  if (!text) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory reading %s", path);
  int legacy;
  afsim_status st = check_header(text, *got, header, header_v1, path, &legacy, err);
  if (st == AFSIM_OK)
    st = replay_records(text, *got, strlen(header), legacy, plan, path, on_record, ctx, good, err);
  free(text);
  return st;
}

afsim_status afsim_sweep_journal_open(afsim_sweep_journal **out, const char *path, const afsim_sweep_plan *plan,
                                      int fresh, void (*on_record)(void *ctx, const afsim_sweep_record *rec),
                                      void *ctx, afsim_error *err) {
  *out = NULL;
  afsim_sweep_journal *j = calloc(1, sizeof *j);
  if (!j) return afsim_error_set(err, AFSIM_ERR_NOMEM, "out of memory");
  snprintf(j->path, sizeof j->path, "%s", path);
  j->ncols = plan->ncols;
  afsim_status st = journal_open_locked(j, path, err);
  if (st != AFSIM_OK) return st;
  if (fresh && ftruncate(j->fd, 0) != 0) goto io_fail;
  struct stat sb;
  if (fstat(j->fd, &sb) != 0) goto io_fail;
  if (sb.st_size == 0) {
    char header[256];
    header_line(plan, header, sizeof header, JOURNAL_MAGIC);
    if (write_all(j->fd, header, strlen(header)) != 0 || fsync(j->fd) != 0) goto io_fail;
    *out = j;
    return AFSIM_OK;
  }
  /* an existing journal */
  size_t good = 0, got = 0;
  if ((st = journal_replay(j, path, plan, (size_t)sb.st_size, on_record, ctx, &good, &got, err)) != AFSIM_OK) {
    afsim_sweep_journal_close(j);
    return st;
  }
  if (good < got && ftruncate(j->fd, (off_t)good) != 0) goto io_fail;
  *out = j;
  return AFSIM_OK;
io_fail:
  st = afsim_error_set(err, AFSIM_ERR_IO, "%s: %s", path, strerror(errno));
  afsim_sweep_journal_close(j);
  return st;
}

afsim_status afsim_sweep_journal_append(afsim_sweep_journal *j, const afsim_sweep_record *rec, afsim_error *err) {
  /* the whole line is built first: one write(2) puts it in the file */
  char line[AFSIM_SWEEP_MAX_COLS * 32 + AFSIM_SWEEP_MSG_LEN + 64];
  size_t n = (size_t)snprintf(line, sizeof line, "%zu\t%d", rec->run, (int)rec->status);
  for (size_t c = 0; c < j->ncols; c++) {
    char v[40];
    number_text(rec->values[c], v, sizeof v);
    n += (size_t)snprintf(line + n, sizeof line - n, "\t%s", v);
  }
  n += (size_t)snprintf(line + n, sizeof line - n, "\t");
  for (const char *m = rec->message; *m && n + 24 < sizeof line; m++)
    line[n++] = (*m == '\n' || *m == '\t' || *m == '\r') ? ' ' : *m;
  n += (size_t)snprintf(line + n, sizeof line - n, "\t*%016llx", record_sum(line, n));
  line[n++] = '\n';
  if (write_all(j->fd, line, n) != 0 || fsync(j->fd) != 0)
    return afsim_error_set(err, AFSIM_ERR_IO, "%s: cannot append to the sweep journal: %s", j->path, strerror(errno));
  return AFSIM_OK;
}

void afsim_sweep_journal_close(afsim_sweep_journal *j) {
  if (!j) return;
  close(j->fd);
  free(j);
}
