#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <stdarg.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "afsim/fs.h"

static int json_errors = 0; /* --json was given: failures are reported as JSON on stdout too */

void cli_begin(const char *cmd, int argc, char **argv) {
  (void)cmd;
  json_errors = 0;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--json") == 0) json_errors = 1;
    /* skip the values of --set (a value could read "--json") */
    if (strcmp(argv[i], "--set") == 0) i++;
  }
}

void cli_json_done(void) { json_errors = 0; }

/* The option or configuration key a message is about, in buf ("" if none): an option the
 * message starts with ("--x R:0:4: ...", "-o x.h5: ..."), else the first SECTION.KEY of the
 * table it names, else a key it quotes ("unknown key 'nosuch'"), else the first option in it
 * (not --help, which messages cite as a reference). */
static size_t option_length(const char *p) {
  if (p[0] != '-') return 0;
  if (p[1] != '-') return isalpha((unsigned char)p[1]) && !isalnum((unsigned char)p[2]) ? 2 : 0;
  if (!isalpha((unsigned char)p[2])) return 0;
  size_t n = 2;
  while (isalnum((unsigned char)p[n]) || p[n] == '-') n++;
  return n;
}

static void message_key(const char *msg, char *buf, size_t len) {
  buf[0] = '\0';
  size_t n = option_length(msg);
  if (n) {
    snprintf(buf, len, "%.*s", (int)n, msg);
    return;
  }
  for (const char *p = msg; *p; p++) {
    if (p != msg && (isalnum((unsigned char)p[-1]) || p[-1] == '_' || p[-1] == '.')) continue;
    for (int i = 0; i < afsim_config_key_count(); i++) {
      const afsim_key_info *k = afsim_config_key(i);
      size_t ns = strlen(k->section), nn = strlen(k->name);
      if (strncmp(p, k->section, ns) == 0 && p[ns] == '.' && strncmp(p + ns + 1, k->name, nn) == 0 &&
          !(isalnum((unsigned char)p[ns + 1 + nn]) || p[ns + 1 + nn] == '_')) {
        snprintf(buf, len, "%s.%s", k->section, k->name);
        return;
      }
    }
  }
  const char *q = strstr(msg, "key '");
  if (q) {
    q += 5;
    snprintf(buf, len, "%.*s", (int)strcspn(q, "'"), q);
    return;
  }
  for (const char *p = msg; *p; p++) {
    if (p != msg && p[-1] != ' ' && p[-1] != '\'' && p[-1] != '(') continue;
    n = option_length(p);
    if (n && strncmp(p, "--help", 6) != 0) {
      snprintf(buf, len, "%.*s", (int)n, p);
      return;
    }
  }
}

int cli_fail(const char *cmd, afsim_status st, const char *fmt, ...) {
  char msg[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  fprintf(stderr, "afsim %s: %s\n", cmd, msg);
  int code = afsim_exit_code(st);
  if (json_errors) {
    char key[128];
    message_key(msg, key, sizeof key);
    json_writer j;
    json_init(&j, stdout);
    json_begin_object(&j);
    json_key(&j, "error");
    json_begin_object(&j);
    json_key(&j, "code");
    json_long(&j, code);
    json_key(&j, "key");
    if (key[0]) json_string(&j, key);
    else json_null(&j);
    json_key(&j, "message");
    json_string(&j, msg);
    json_end_object(&j);
    json_end_object(&j);
    json_finish(&j);
    json_errors = 0;
  }
  return code;
}

void cli_summary(int quiet, const char *fmt, ...) {
  if (quiet) return;
  va_list ap;
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
}

int cli_check_range_spec(const char *cmd, const char *opt, const char *spec, const char *example) {
  if (!spec || !strchr(spec, ':') || strchr(spec, '=')) return 0;
  int colons = 0;
  for (const char *p = spec; *p; p++) colons += *p == ':';
  if (colons == 3) return 0;
  return cli_fail(cmd, AFSIM_ERR_INPUT, "%s %s: %s (write KEY:start:stop:count, e.g. %s)", opt, spec,
                  colons == 2 ? "the count is missing" : "expected KEY:start:stop:count", example);
}

int cli_check_output(const char *cmd, const char *what, const char *path) {
  if (!path) return 0;
  if (!path[0]) return cli_fail(cmd, AFSIM_ERR_INPUT, "%s: empty file name", what);
  struct stat sb;
  size_t n = strlen(path);
  if ((stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)) || path[n - 1] == '/')
    return cli_fail(cmd, AFSIM_ERR_INPUT, "%s %s is a directory: give a file name in it (e.g. %s%sout.h5)", what, path,
                    path, path[n - 1] == '/' ? "" : "/");
  if (!cli_dir_writable(path))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "%s %s: its directory is missing or not writable", what, path);
  if (stat(path, &sb) == 0 && access(path, W_OK) != 0)
    return cli_fail(cmd, AFSIM_ERR_INPUT, "%s %s: the file exists and is not writable", what, path);
  return 0;
}

int cli_check_prefix(const char *cmd, const char *what, const char *prefix) {
  if (!prefix) return 0;
  if (!prefix[0]) return cli_fail(cmd, AFSIM_ERR_INPUT, "%s: empty prefix", what);
  size_t n = strlen(prefix);
  if (prefix[n - 1] == '/') {
    struct stat sb;
    if (stat(prefix, &sb) != 0 || !S_ISDIR(sb.st_mode) || access(prefix, W_OK) != 0)
      return cli_fail(cmd, AFSIM_ERR_INPUT, "%s %s: the directory is missing or not writable", what, prefix);
    return 0;
  }
  if (!cli_dir_writable(prefix))
    return cli_fail(cmd, AFSIM_ERR_INPUT, "%s %s: its directory is missing or not writable", what, prefix);
  return 0;
}

int cli_fail_err(const char *cmd, const afsim_error *err) { return cli_fail(cmd, err->status, "%s", err->msg); }

afsim_status cli_load_config(const cli_config_args *a, afsim_config *cfg, afsim_error *err) {
  afsim_status st;
  afsim_config_defaults(cfg);
  if (a->config_path && (st = afsim_config_load_file(cfg, a->config_path, err)) != AFSIM_OK) return st;
  for (int k = 0; k < a->nsets; k++)
    if ((st = afsim_config_set(cfg, a->sets[k], err)) != AFSIM_OK) return st;
  return AFSIM_OK;
}

afsim_status cli_build_config(const cli_config_args *a, afsim_config *cfg, afsim_error *err) {
  afsim_status st = cli_load_config(a, cfg, err);
  if (st != AFSIM_OK) return st;
  return afsim_config_finalize(cfg, err);
}

int cli_parse_double(const char *text, double *v) {
  char *end;
  errno = 0;
  *v = strtod(text, &end);
  return end != text && *end == '\0' && errno == 0 && isfinite(*v);
}

int cli_parse_long(const char *text, long *v) {
  char *end;
  errno = 0;
  *v = strtol(text, &end, 10);
  return end != text && *end == '\0' && errno == 0;
}

int cli_dir_writable(const char *path) { return afsim_dir_writable(path); }

/* ---- JSON ---- */

void json_init(json_writer *j, FILE *f) {
  memset(j, 0, sizeof *j);
  j->f = f;
  j->first[0] = 1;
}

static void json_sep(json_writer *j) {
  if (j->after_key) {
    j->after_key = 0;
    return;
  }
  if (!j->first[j->depth]) fputs(", ", j->f);
  j->first[j->depth] = 0;
}

void json_begin_object(json_writer *j) {
  json_sep(j);
  fputc('{', j->f);
  j->first[++j->depth] = 1;
}
void json_end_object(json_writer *j) {
  fputc('}', j->f);
  j->depth--;
}
void json_begin_array(json_writer *j) {
  json_sep(j);
  fputc('[', j->f);
  j->first[++j->depth] = 1;
}
void json_end_array(json_writer *j) {
  fputc(']', j->f);
  j->depth--;
}
static void json_quoted(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
    else if (c == '\n') fputs("\\n", f);
    else if (c < 0x20) fprintf(f, "\\u%04x", c);
    else fputc(c, f);
  }
  fputc('"', f);
}
void json_key(json_writer *j, const char *key) {
  json_sep(j);
  json_quoted(j->f, key);
  fputs(": ", j->f);
  j->after_key = 1;
}
void json_double(json_writer *j, double v) {
  json_sep(j);
  if (isfinite(v)) fprintf(j->f, "%.17g", v);
  else fputs("null", j->f);
}
void json_long(json_writer *j, long long v) {
  json_sep(j);
  fprintf(j->f, "%lld", v);
}
void json_string(json_writer *j, const char *s) {
  json_sep(j);
  json_quoted(j->f, s);
}
void json_bool(json_writer *j, int v) {
  json_sep(j);
  fputs(v ? "true" : "false", j->f);
}
void json_null(json_writer *j) {
  json_sep(j);
  fputs("null", j->f);
}
void json_finish(json_writer *j) {
  fputc('\n', j->f);
  fflush(j->f);
}

void cli_progress_bar(char bar[31], double frac) {
  int filled = (int)(frac * 30);
  for (int i = 0; i < 30; i++) bar[i] = i < filled ? '#' : '.';
  bar[30] = '\0';
}

void json_kd(json_writer *j, const char *key, double v) {
  json_key(j, key);
  json_double(j, v);
}
void json_kl(json_writer *j, const char *key, long long v) {
  json_key(j, key);
  json_long(j, v);
}
void json_ks(json_writer *j, const char *key, const char *v) {
  json_key(j, key);
  json_string(j, v);
}
void json_kb(json_writer *j, const char *key, int v) {
  json_key(j, key);
  json_bool(j, v);
}
void json_ks_or_null(json_writer *j, const char *key, const char *v) {
  json_key(j, key);
  if (v) json_string(j, v);
  else json_null(j);
}

/* ---- file names, signals, progress lines ---- */

int cli_check_extension(const char *cmd, const char *what, const char *path, const char *noun, const char *exts) {
  if (!path) return 0;
  const char *dot = strrchr(path, '.');
  size_t total = 0, count = 0, used = 0;
  for (const char *p = exts; *p; p += strspn(p, " ")) {
    total++;
    p += strcspn(p, " ");
  }
  char list[128] = ""; /* ".png, .svg or .pdf" */
  for (const char *p = exts; *p; p += strspn(p, " ")) {
    size_t n = strcspn(p, " ");
    if (dot && strlen(dot + 1) == n && strncmp(dot + 1, p, n) == 0) return 0;
    const char *sep = ++count == 1 ? "" : count == total ? " or " : ", ";
    int w = snprintf(list + used, sizeof list - used, "%s.%.*s", sep, (int)n, p);
    if (w > 0 && (size_t)w < sizeof list - used) used += (size_t)w;
    p += n;
  }
  return cli_fail(cmd, AFSIM_ERR_INPUT, "%s %s: the %s must end in %s", what, path, noun, list);
}

int cli_check_figure(const char *cmd, const char *path) {
  return cli_check_extension(cmd, "--png", path, "figure", "png svg pdf");
}

volatile sig_atomic_t cli_stop = 0, cli_stop_signal = 0;

static void on_stop_signal(int sig) {
  cli_stop_signal = sig;
  cli_stop = 1; /* the library finishes the current step and closes its files */
}

void cli_catch_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
}

int cli_interrupted_code(void) { return cli_stop_signal == SIGTERM ? 143 : 130; }

void cli_progress_end(cli_progress *p) {
  if (p->drawn) fputc('\n', stderr);
  p->drawn = 0;
}

void cli_eta_text(char eta[32], double eta_s) {
  if (isfinite(eta_s)) snprintf(eta, 32, "%.0f s", eta_s);
  else snprintf(eta, 32, "  -  ");
}
