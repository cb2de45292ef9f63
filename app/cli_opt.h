/* The option table of a subcommand: one row per option (name, other names, argument, kind
 * or parser, destination, allowed range, help text, JSON key). The same table drives the
 * parsing of argv (cli_parse), the option lines of --help and `afsim help CMD`
 * (cli_print_help), and the echo of options in the command's JSON result (cli_opt_json), so
 * the three cannot drift apart; tests/cli_options.sh checks that every option --help lists
 * is accepted. Included by cli.h. */
#ifndef AFSIM_APP_CLI_OPT_H
#define AFSIM_APP_CLI_OPT_H

#include <stddef.h>
#include <stdio.h>
#include <string.h>

#define CLI_BIG 1e308   /* "no bound" of a number option's range */
#define CLI_TINY 1e-300 /* min = CLI_TINY: a number > 0 */

typedef enum cli_opt_kind {
  CLI_OPT_FLAG,   /* int *dest = 1 */
  CLI_OPT_BIT,    /* unsigned *dest |= bit (a flag among several that set bits of one mask) */
  CLI_OPT_STRING, /* const char **dest = the argument (the last one given wins) */
  CLI_OPT_DOUBLE, /* double *dest, a finite number in [min, max] */
  CLI_OPT_INT,    /* int *dest, a whole number in [min, max] ("8" or "8.0" or "1e3") */
  CLI_OPT_LONG,   /* long *dest, likewise */
  CLI_OPT_SIZE,   /* size_t *dest, likewise */
  CLI_OPT_LIST,   /* cli_list *dest: each occurrence appended (a repeatable option) */
  CLI_OPT_SET,    /* cli_config_args *dest: --set SECTION.KEY=VALUE (repeatable) */
  CLI_OPT_CUSTOM  /* parse(cmd, given, value, dest) */
} cli_opt_kind;

/* The values of a repeatable option, in order; too_many is the message (a printf format
 * with one %d, the capacity) when more than cap are given. */
typedef struct cli_list {
  const char **items;
  int n, cap;
  const char *too_many;
} cli_list;

/* A parser of one option value: given is the name as written ("--threads"); returns 0, or
 * the exit code after printing why the value is bad (cli_fail). */
typedef int (*cli_opt_parser)(const char *cmd, const char *given, const char *value, void *dest);

typedef struct cli_opt {
  const char *name;  /* "--vary" */
  const char *alias; /* other accepted names, space-separated ("--threads -j"), or NULL */
  const char *meta;  /* the argument in --help ("KEY:A:B:N"); NULL for a flag */
  cli_opt_kind kind;
  void *dest;
  double min, max;      /* numbers: the allowed range, inclusive */
  const char *help;     /* text for --help (may hold newlines; continuation lines are indented) */
  const char *bad;      /* a bad value: "OPT 'VALUE': BAD" (default: "must be" and the range) */
  const char *need;     /* a missing value: "OPT needs a value NEED" (default: meta) */
  cli_opt_parser parse; /* CLI_OPT_CUSTOM */
  int *seen;            /* if not NULL, set to 1 when the option is given */
  const char *json;     /* cli_opt_json echoes the value under this key (NULL: not echoed) */
  unsigned bit;         /* CLI_OPT_BIT */
} cli_opt;

/* The rows every command shares (docs/cli.md). */
#define CLI_ROW_JOBS(dst, text)                                                                               \
  {.name = "--jobs", .alias = "--threads -j", .meta = "N", .kind = CLI_OPT_LONG, .dest = (dst), .min = 1,      \
   .max = 4096, .need = "N (runs or threads at once)", .help = (text)}
#define CLI_ROW_TRANSIENT(aliases, dst, text)                                                                 \
  {.name = "--transient", .alias = (aliases), .meta = "T0", .kind = CLI_OPT_DOUBLE, .dest = (dst), .min = 0,   \
   .max = CLI_BIG, .need = "T0 (start of the analysis window)",                                                \
   .bad = "must be a number >= 0 (start of the analysis window)", .help = (text)}
#define CLI_ROW_QUIET(dst, text) {.name = "--quiet", .alias = "-q", .kind = CLI_OPT_FLAG, .dest = (dst), .help = (text)}
#define CLI_ROW_JSON(dst, text) {.name = "--json", .kind = CLI_OPT_FLAG, .dest = (dst), .help = (text)}
#define CLI_ROW_SET(ca)                                                                                       \
  {.name = "--set", .meta = "SECTION.KEY=VALUE", .kind = CLI_OPT_SET, .dest = (ca),                           \
   .help = "a configuration key on top of CONFIG.ini (a bare KEY=VALUE where one section\n"                   \
           "has the key); repeatable, the last of a key wins; keys: afsim --help"}

/* Copy a command's table (an array) into rows; the number of rows. */
#define CLI_ROWS_COPY(rows, table) (memcpy((rows), (table), sizeof(table)), sizeof(table) / sizeof((table)[0]))

struct cli_config_args;

/* What a command parses: its table, its --help text around the option lines, the wording of
 * its unknown-option message, and where positional arguments go. */
typedef struct cli_spec {
  const char *cmd;     /* "sweep" */
  const char *usage;   /* --help before the options: usage lines and what the command does */
  const char *footer;  /* --help after them (exit codes) */
  const cli_opt *opts;
  size_t nopts;
  const char *unknown; /* "unknown option" (default) or "unknown or incomplete option" */
  /* a positional argument: 0 when taken, else the exit code (printed); NULL: none allowed */
  int (*positional)(const char *cmd, void *ctx, const char *arg);
  void *positional_ctx;
} cli_spec;

/* Parse argv[1..] against the table. Returns 0 when parsed; *help is set when --help (-h)
 * was seen and the help has been printed on stdout (the command then exits 0); else the
 * exit code after printing why (an unknown option gets the nearest name of the table). */
int cli_parse(const cli_spec *s, int argc, char **argv, int *help);

/* The whole --help of a command: usage, one line per option (name, argument, help, other
 * names), footer. */
void cli_print_help(FILE *f, const cli_spec *s);

/* The option rows of a table alone, as --help prints them. */
void cli_opt_help(FILE *f, const cli_opt *opts, size_t nopts);

/* Positional arguments: the config file (ctx: the cli_config_args; KEY=VALUE refused with
 * the --set hint, and a second file). */
int cli_positional_config(const char *cmd, void *ctx, const char *arg);

/* Echo, in table order, every option with a JSON key: flags as booleans, strings (null when
 * not given), numbers. */
struct json_writer;
void cli_opt_json(struct json_writer *j, const cli_opt *opts, size_t nopts);

#endif
