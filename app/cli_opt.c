/* The option tables of the subcommands (cli_opt.h): parsing, --help and the JSON echo. */
#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"

/* ---- names ---- */

/* The n-th name of a row (its name, then each of its aliases) into buf; 0 past the last. */
static int opt_name(const cli_opt *o, int n, char *buf, size_t len) {
  if (n == 0) {
    snprintf(buf, len, "%s", o->name);
    return 1;
  }
  const char *p = o->alias;
  for (int k = 1; p && *p; k++) {
    p += strspn(p, " ");
    size_t w = strcspn(p, " ");
    if (!w) break;
    if (k == n) {
      snprintf(buf, len, "%.*s", (int)w, p);
      return 1;
    }
    p += w;
  }
  return 0;
}

static int takes_value(const cli_opt *o) { return o->kind != CLI_OPT_FLAG && o->kind != CLI_OPT_BIT; }

/* arg is a name of o ("--jobs") or "--name=value" (then *inline_value points at the value). */
static int opt_matches(const cli_opt *o, const char *arg, const char **inline_value) {
  char name[64];
  *inline_value = NULL;
  for (int q = 0; opt_name(o, q, name, sizeof name); q++) {
    size_t n = strlen(name);
    if (strcmp(arg, name) == 0) return 1;
    if (takes_value(o) && name[1] == '-' && strncmp(arg, name, n) == 0 && arg[n] == '=') {
      *inline_value = arg + n + 1;
      return 1;
    }
  }
  return 0;
}

/* Edit distance of two option names without their dashes, case-insensitive (at most 31
 * characters compared), for "did you mean". */
static int name_distance(const char *a, const char *b) {
  a += strspn(a, "-");
  b += strspn(b, "-");
  size_t na = strlen(a), nb = strlen(b);
  if (na > 31) na = 31;
  if (nb > 31) nb = 31;
  int row[32];
  for (size_t j = 0; j <= nb; j++) row[j] = (int)j;
  for (size_t i = 1; i <= na; i++) {
    int diag = row[0];
    row[0] = (int)i;
    for (size_t j = 1; j <= nb; j++) {
      int up = row[j], cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
      int best = diag + cost;
      if (up + 1 < best) best = up + 1;
      if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[nb];
}

/* The name of the table nearest to arg (its part before '='), "" if none is near: at most
 * 2 edits, 1 for names of up to 3 letters. */
static void nearest_option(const cli_opt *opts, size_t nopts, const char *arg, char *best, size_t len) {
  char given[64], name[64];
  snprintf(given, sizeof given, "%.*s", (int)strcspn(arg, "="), arg);
  int best_d = INT_MAX;
  best[0] = '\0';
  for (size_t k = 0; k < nopts; k++)
    for (int q = 0; opt_name(&opts[k], q, name, sizeof name); q++) {
      size_t letters = strlen(name) - strspn(name, "-");
      int d = name_distance(given, name);
      if (d <= (letters <= 3 ? 1 : 2) && d < best_d) {
        best_d = d;
        snprintf(best, len, "%s", name);
      }
    }
}

/* ---- values ---- */

static void opt_range_text(const cli_opt *o, char *buf, size_t len) {
  if (o->kind == CLI_OPT_DOUBLE) {
    if (o->max >= CLI_BIG && o->min <= -CLI_BIG) snprintf(buf, len, "a number");
    else if (o->max >= CLI_BIG && o->min > 0 && o->min < 1e-200) snprintf(buf, len, "a number > 0");
    else if (o->max >= CLI_BIG) snprintf(buf, len, "a number >= %g", o->min);
    else if (o->min <= -CLI_BIG) snprintf(buf, len, "a number <= %g", o->max);
    else snprintf(buf, len, "a number in [%g, %g]", o->min, o->max);
  } else if (o->max >= 1e18) {
    snprintf(buf, len, "an integer >= %.0f", o->min);
  } else {
    snprintf(buf, len, "an integer from %.0f to %.0f", o->min, o->max);
  }
}

/* A whole number: an integer, or a number without a fractional part ("8.0", "1e3"). */
static int parse_whole(const char *v, long *x) {
  double d;
  if (cli_parse_long(v, x)) return 1;
  if (!cli_parse_double(v, &d) || d != floor(d) || fabs(d) > 9007199254740992.0) return 0;
  *x = (long)d;
  return 1;
}

static int opt_bad(const char *cmd, const cli_opt *o, const char *given, const char *v) {
  char need[96];
  if (o->bad) return cli_fail(cmd, AFSIM_ERR_INPUT, "%s '%s': %s", given, v, o->bad);
  opt_range_text(o, need, sizeof need);
  return cli_fail(cmd, AFSIM_ERR_INPUT, "%s '%s': must be %s", given, v, need);
}

static int opt_take_whole(const char *cmd, const cli_opt *o, const char *given, const char *v) {
  long x;
  double lo = o->min, hi = o->max;
  if (o->kind == CLI_OPT_INT && lo < INT_MIN) lo = INT_MIN;
  if (o->kind == CLI_OPT_INT && hi > INT_MAX) hi = INT_MAX;
  if (o->kind == CLI_OPT_SIZE && lo < 0) lo = 0;
  if (!parse_whole(v, &x) || (double)x < lo || (double)x > hi) return opt_bad(cmd, o, given, v);
  if (o->kind == CLI_OPT_INT) *(int *)o->dest = (int)x;
  else if (o->kind == CLI_OPT_LONG) *(long *)o->dest = x;
  else *(size_t *)o->dest = (size_t)x;
  return 0;
}

static int opt_take(const char *cmd, const cli_opt *o, const char *given, const char *v) {
  if (o->seen) *o->seen = 1;
  switch (o->kind) {
    case CLI_OPT_FLAG: *(int *)o->dest = 1; return 0;
    case CLI_OPT_BIT: *(unsigned *)o->dest |= o->bit; return 0;
    case CLI_OPT_STRING: *(const char **)o->dest = v; return 0;
    case CLI_OPT_CUSTOM: return o->parse(cmd, given, v, o->dest);
    case CLI_OPT_DOUBLE: {
      double d;
      if (!cli_parse_double(v, &d) || d < o->min || d > o->max) return opt_bad(cmd, o, given, v);
      *(double *)o->dest = d;
      return 0;
    }
    case CLI_OPT_LIST: {
      cli_list *l = o->dest;
      if (l->n >= l->cap) return cli_fail(cmd, AFSIM_ERR_INPUT, l->too_many, l->cap);
      l->items[l->n++] = v;
      return 0;
    }
    case CLI_OPT_SET: {
      cli_config_args *ca = o->dest;
      if (ca->nsets >= (int)(sizeof ca->sets / sizeof ca->sets[0]))
        return cli_fail(cmd, AFSIM_ERR_INPUT, "--set needs SECTION.KEY=VALUE");
      ca->sets[ca->nsets++] = v;
      return 0;
    }
    default: return opt_take_whole(cmd, o, given, v);
  }
}

/* ---- parsing ---- */

/* argv[*i], an option: its row, its value (from "--name=value" or the next argument). */
static int parse_option(const cli_spec *s, int argc, char **argv, int *i) {
  const char *a = argv[*i], *v = NULL;
  const cli_opt *o = NULL;
  for (size_t k = 0; k < s->nopts && !o; k++)
    if (opt_matches(&s->opts[k], a, &v)) o = &s->opts[k];
  if (!o) {
    char near[64];
    nearest_option(s->opts, s->nopts, a, near, sizeof near);
    return cli_fail(s->cmd, AFSIM_ERR_INPUT, "%s '%s' (see afsim %s --help)%s%s%s", s->unknown ? s->unknown : "unknown option",
                    a, s->cmd, near[0] ? "; did you mean " : "", near, near[0] ? "?" : "");
  }
  if (takes_value(o) && !v) {
    if (*i + 1 >= argc) {
      if (o->kind == CLI_OPT_SET) return cli_fail(s->cmd, AFSIM_ERR_INPUT, "--set needs SECTION.KEY=VALUE");
      return cli_fail(s->cmd, AFSIM_ERR_INPUT, "%s needs a value %s", a, o->need ? o->need : o->meta);
    }
    v = argv[++*i];
  }
  char given[64];
  snprintf(given, sizeof given, "%.*s", (int)strcspn(a, "="), a);
  return opt_take(s->cmd, o, given, v);
}

int cli_parse(const cli_spec *s, int argc, char **argv, int *help) {
  *help = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    int rc;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      cli_print_help(stdout, s);
      *help = 1;
      return CLI_OK;
    }
    if (a[0] == '-' && a[1]) rc = parse_option(s, argc, argv, &i);
    else if (s->positional) rc = s->positional(s->cmd, s->positional_ctx, a);
    else rc = cli_fail(s->cmd, AFSIM_ERR_INPUT, "%s '%s' (see afsim %s --help)", s->unknown ? s->unknown : "unknown option",
                       a, s->cmd);
    if (rc) return rc;
  }
  return CLI_OK;
}

int cli_positional_config(const char *cmd, void *ctx, const char *arg) {
  cli_config_args *a = ctx;
  struct stat sb;
  int exists = stat(arg, &sb) == 0;
  if (!exists && strchr(arg, '=') && arg[0] != '=')
    return cli_fail(cmd, AFSIM_ERR_INPUT, "'%s' is not a config file: to set a key write --set %s", arg, arg);
  if (a->config_path)
    return cli_fail(cmd, AFSIM_ERR_INPUT, "unexpected argument '%s' (one config file at most; keys go in --set KEY=VALUE)",
                    arg);
  a->config_path = arg;
  return 0;
}

/* ---- help and JSON ---- */

void cli_opt_help(FILE *f, const cli_opt *opts, size_t nopts) {
  for (size_t k = 0; k < nopts; k++) {
    const cli_opt *o = &opts[k];
    char head[96], name[64];
    int w = snprintf(head, sizeof head, "  %s%s%s", o->name, o->meta ? " " : "", o->meta ? o->meta : "");
    if (w < 0) continue;
    fprintf(f, "%-22s", head);
    if ((size_t)w >= 21) fprintf(f, "\n%-22s", "");
    fputc(' ', f);
    for (const char *p = o->help; *p; p++) {
      fputc(*p, f);
      if (*p == '\n' && p[1]) fprintf(f, "%-23s", "");
    }
    for (int q = 1; opt_name(o, q, name, sizeof name); q++) fprintf(f, "%s%s", q == 1 ? " (also " : ", ", name);
    fputs(o->alias ? ")\n" : "\n", f);
  }
}

void cli_print_help(FILE *f, const cli_spec *s) {
  fputs(s->usage, f);
  fputs("\n\noptions:\n", f);
  cli_opt_help(f, s->opts, s->nopts);
  if (s->footer) fprintf(f, "\n%s\n", s->footer);
}

void cli_opt_json(json_writer *j, const cli_opt *opts, size_t nopts) {
  for (size_t k = 0; k < nopts; k++) {
    const cli_opt *o = &opts[k];
    if (!o->json) continue;
    switch (o->kind) {
      case CLI_OPT_FLAG: json_kb(j, o->json, *(const int *)o->dest); break;
      case CLI_OPT_STRING: json_ks_or_null(j, o->json, *(const char *const *)o->dest); break;
      case CLI_OPT_DOUBLE: json_kd(j, o->json, *(const double *)o->dest); break;
      case CLI_OPT_INT: json_kl(j, o->json, *(const int *)o->dest); break;
      case CLI_OPT_LONG: json_kl(j, o->json, *(const long *)o->dest); break;
      case CLI_OPT_SIZE: json_kl(j, o->json, (long long)*(const size_t *)o->dest); break;
      default: break; /* lists, --set and parsed values are echoed by the command */
    }
  }
}
