/* Helpers shared by the afsim subcommands: configuration from [CONFIG.ini] and --set,
 * error reporting with the CLI's exit codes, and a tiny JSON writer for --json. */
#ifndef AFSIM_APP_CLI_H
#define AFSIM_APP_CLI_H

#include <signal.h>
#include <stdio.h>

#include "afsim/config.h"
#include "afsim/status.h"

/* Exit codes of the command. */
#define CLI_OK 0
#define CLI_RUN_FAILED 1
#define CLI_BAD_INPUT 2

/* The conventions every subcommand follows (docs/cli.md). cli_begin() is called first by
 * each subcommand: it notes the command's name and whether --json is among its arguments,
 * so that a failure found at any point (even before --json is parsed) is reported as JSON. */
void cli_begin(const char *cmd, int argc, char **argv);

/* Print "afsim CMD: message" on stderr and return the exit code for st. Under --json also
 * print {"error": {"code": C, "key": K, "message": M}} on stdout, K being the option or
 * configuration key the message names first (null if none). */
int cli_fail(const char *cmd, afsim_status st, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
int cli_fail_err(const char *cmd, const afsim_error *err);

/* After a command has printed its own JSON result (which carries its status), a later
 * cli_fail prints only the stderr line; on MPI ranks > 0 nothing is printed on stdout. */
void cli_json_done(void);

/* The 30-character bar of the progress lines (run, sweep, paper): '#' for the done fraction
 * frac (0..1), '.' for the rest; bar holds 31 chars. */
void cli_progress_bar(char bar[31], double frac);

/* Human summaries go to stderr unless --quiet; data (tables, JSON) to stdout. */
void cli_summary(int quiet, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* A KEY:start:stop:count value (of --x, --y, --along, --vary): if it has the form KEY:a:b
 * (the count missing) or too many fields, say so. Returns 0 or the exit code (printed).
 * Values without ':' (KEY=v1,v2 lists) pass. */
int cli_check_range_spec(const char *cmd, const char *opt, const char *spec, const char *example);

/* An output path checked before any work: not a directory, its directory exists and is
 * writable. what names the option ("-o", "--png"). Returns 0 or the exit code (printed). */
int cli_check_output(const char *cmd, const char *what, const char *path);
/* The same for a file prefix (--png-prefix P writes P_NAME.png). */
int cli_check_prefix(const char *cmd, const char *what, const char *prefix);

/* Accumulates the configuration options every subcommand shares. */
typedef struct cli_config_args {
  const char *config_path; /* first positional argument ending in .ini (or NULL) */
  const char *sets[256];   /* --set assignments in order */
  int nsets;
} cli_config_args;

/* Defaults, then the config file, then the --set assignments, then finalize. */
afsim_status cli_build_config(const cli_config_args *a, afsim_config *cfg, afsim_error *err);

/* Like cli_build_config but without finalize (for commands that change keys first). */
afsim_status cli_load_config(const cli_config_args *a, afsim_config *cfg, afsim_error *err);

/* Strict number parsing for option values: the whole text must be a finite number /
 * an integer (long). Return 1 on success. */
int cli_parse_double(const char *text, double *v);
int cli_parse_long(const char *text, long *v);

/* The directory part of a path or file prefix ("." if it has none) exists and is writable:
 * checked before long work, so that a bad output path is bad input, not a late failure. */
int cli_dir_writable(const char *path);

/* Minimal JSON writer on a FILE: objects, arrays, keys and scalars; commas are handled. */
typedef struct json_writer {
  FILE *f;
  int depth;
  int first[64];
  int after_key;
} json_writer;
void json_init(json_writer *j, FILE *f);
void json_begin_object(json_writer *j);
void json_end_object(json_writer *j);
void json_begin_array(json_writer *j);
void json_end_array(json_writer *j);
void json_key(json_writer *j, const char *key);
void json_double(json_writer *j, double v); /* non-finite values are written as null */
void json_long(json_writer *j, long long v);
void json_string(json_writer *j, const char *s);
void json_bool(json_writer *j, int v);
void json_null(json_writer *j);
void json_finish(json_writer *j); /* newline */
/* "key": value pairs; json_ks_or_null writes null for a NULL string */
void json_kd(json_writer *j, const char *key, double v);
void json_kl(json_writer *j, const char *key, long long v);
void json_ks(json_writer *j, const char *key, const char *v);
void json_kb(json_writer *j, const char *key, int v);
void json_ks_or_null(json_writer *j, const char *key, const char *v);

/* A file name ends in one of the extensions exts ("png svg pdf", space-separated); if not,
 * print "WHAT PATH: the WHAT_FILE must end in LIST" (LIST as in the old messages:
 * ".png, .svg or .pdf") and return the exit code; 0 if it does or path is NULL. */
int cli_check_extension(const char *cmd, const char *what, const char *path, const char *noun, const char *exts);
/* --png FILE of run, lsa, boundary, phase, bifurcation: .png, .svg or .pdf */
int cli_check_figure(const char *cmd, const char *path);

/* SIGINT and SIGTERM set cli_stop (the library's stop flag: runs stop within a step) and
 * cli_stop_signal (which one came). */
extern volatile sig_atomic_t cli_stop, cli_stop_signal;
void cli_catch_signals(void);
/* The exit code of an interrupted command: 143 after SIGTERM, else 130. */
int cli_interrupted_code(void);

/* A progress line on stderr: drawn only when enabled (a terminal, not --quiet); cli_progress_end
 * ends a drawn line. cli_eta_text writes "12 s" or "  -  " (unknown). */
typedef struct cli_progress {
  int enabled, drawn;
} cli_progress;
void cli_progress_end(cli_progress *p);
void cli_eta_text(char eta[32], double eta_s);

#include "cli_opt.h"

#endif
