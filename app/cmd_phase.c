/* afsim phase: phase diagrams from the linear stability analysis (paper Figs. 1a, 2a). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/lsa.h"
#include "cli.h"
#include "commands.h"
#include "lsa_options.h"

static const char usage[] =
    "usage: afsim phase [CONFIG.ini] --x KEY:start:stop:count --y KEY:start:stop:count\n"
    "                   [--set SECTION.KEY=VALUE]... -o FILE.h5 [options]\n\n"
    "The class (stable, oscillatory, stationary) of every point of a grid in two parameters, with the\n"
    "boundaries refined by bisection along every row and column.";

typedef struct phase_args {
  cli_config_args ca;
  const char *output, *png, *xspec, *yspec;
  int json, quiet;
  long threads;
  cli_lsa_modes modes;
  afsim_lsa_axis xa, ya;
  afsim_lsa_rule rule;
} phase_args;

static size_t phase_rows(phase_args *p, cli_opt *rows) {
  const cli_opt table[] = {
      {.name = "--x", .meta = "SPEC", .kind = CLI_OPT_STRING, .dest = &p->xspec,
       .help = "KEY:start:stop:count; KEY one of Pe, R, alpha, beta, A0, I0, AS, IS, eps, L, Lx, Ly"},
      {.name = "--y", .meta = "SPEC", .kind = CLI_OPT_STRING, .dest = &p->yspec, .help = "the same for the y axis"},
      {.name = "-o", .alias = "--output", .meta = "FILE.h5", .kind = CLI_OPT_STRING, .dest = &p->output, .json = "file",
       .help = "/class int8 [ny][nx] (0 stable, 1 oscillatory, 2 stationary), /growth, /frequency\n"
               "(leading eigenvalue), /mixed, /x, /y, /boundary/*, every parameter as an attribute"},
      {.name = "--png", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &p->png, .json = "png",
       .help = "figure in the paper's colours with the boundaries and, when an axis is Pe, the\n"
               "paper's Eq. (13) (dashed)"},
      CLI_ROW_JOBS(&p->threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)"),
  };
  size_t n = CLI_ROWS_COPY(rows, table);
  n += cli_lsa_mode_rows(rows + n, &p->modes, 1, NULL);
  const cli_opt tail[] = {
      CLI_ROW_JSON(&p->json, "print a summary as JSON on stdout (failures: {\"error\": ...})"),
      CLI_ROW_QUIET(&p->quiet, "no summary line on stderr"),
      CLI_ROW_SET(&p->ca),
  };
  return n + CLI_ROWS_COPY(rows + n, tail);
}

static int phase_validate(phase_args *p) {
  static const char *const cmd = "phase";
  afsim_error err;
  if (!p->xspec || !p->yspec) return cli_fail(cmd, AFSIM_ERR_INPUT, "--x and --y are required (KEY:start:stop:count)");
  if (!p->output) return cli_fail(cmd, AFSIM_ERR_INPUT, "-o FILE.h5 is required");
  if (cli_check_extension(cmd, "-o", p->output, "output", "h5") || cli_check_figure(cmd, p->png) ||
      cli_check_output(cmd, "-o", p->output) || cli_check_output(cmd, "--png", p->png))
    return CLI_BAD_INPUT;
  /* KEY:start:stop:count: name what is missing before the parser reads a count as the stop */
  if (cli_check_range_spec(cmd, "--x", p->xspec, "R:0:4:161") || cli_check_range_spec(cmd, "--y", p->yspec, "Pe:0:160:321"))
    return CLI_BAD_INPUT;
  if (afsim_lsa_axis_parse(p->xspec, &p->xa, &err) != AFSIM_OK) return cli_fail(cmd, AFSIM_ERR_INPUT, "--x %s", err.msg);
  if (afsim_lsa_axis_parse(p->yspec, &p->ya, &err) != AFSIM_OK) return cli_fail(cmd, AFSIM_ERR_INPUT, "--y %s", err.msg);
  p->rule = AFSIM_LSA_RULE_LEADING;
  if (p->modes.rule_name && afsim_lsa_rule_parse(p->modes.rule_name, &p->rule, &err) != AFSIM_OK)
    return cli_fail_err(cmd, &err);
  return CLI_OK;
}

static void phase_report(const phase_args *p, const cli_opt *rows, size_t nrows, const afsim_lsa_phase *ph,
                         const afsim_lsa_problem *pb) {
  if (!p->json) {
    cli_summary(p->quiet,
                "afsim phase: %zu x %zu points, %zu modes: %ld stable, %ld oscillatory, %ld stationary (%ld with a real "
                "growing mode under a complex leading one), %.3g s -> %s%s%s\n",
                ph->nx, ph->ny, afsim_lsa_mode_count(pb), ph->counts[0], ph->counts[1], ph->counts[2], ph->mixed_count,
                ph->wall_s, p->output, p->png ? ", " : "", p->png ? p->png : "");
    return;
  }
  json_writer j;
  json_init(&j, stdout);
  json_begin_object(&j);
  json_ks(&j, "x", afsim_lsa_param_name(p->xa.param));
  json_ks(&j, "y", afsim_lsa_param_name(p->ya.param));
  json_kl(&j, "nx", (long long)ph->nx);
  json_kl(&j, "ny", (long long)ph->ny);
  json_kl(&j, "modes", (long long)afsim_lsa_mode_count(pb));
  json_ks(&j, "rule", afsim_lsa_rule_name(pb->rule));
  json_key(&j, "counts");
  json_begin_object(&j);
  for (int c = 0; c < 3; c++) json_kl(&j, afsim_lsa_class_name((afsim_lsa_class)c), ph->counts[c]);
  json_end_object(&j);
  json_kl(&j, "real_growing_while_leading_complex", ph->mixed_count);
  cli_opt_json(&j, rows, nrows); /* file, png */
  json_kd(&j, "wall_s", ph->wall_s);
  json_end_object(&j);
  json_finish(&j);
}

int cmd_phase(int argc, char **argv) {
  phase_args p = {.modes = {.tol = 1e-8}};
  cli_opt rows[24];
  cli_spec spec = {.cmd = "phase", .usage = usage, .opts = rows, .nopts = phase_rows(&p, rows),
                   .footer = "exit codes: 0 ok, 1 failed, 2 bad input (nothing written)",
                   .positional = cli_positional_config, .positional_ctx = &p.ca};
  int help;
  cli_begin(spec.cmd, argc, argv);
  int rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help || (rc = phase_validate(&p)) != CLI_OK) return rc;
  afsim_config cfg;
  afsim_error err;
  if (cli_build_config(&p.ca, &cfg, &err) != AFSIM_OK) return cli_fail_err(spec.cmd, &err);
  afsim_lsa_problem pb;
  afsim_lsa_problem_from_config(&pb, &cfg);
  pb.rule = p.rule;
  if (afsim_lsa_problem_set_modes(&pb, p.modes.nmax, p.modes.kmax, p.modes.nk, &err) != AFSIM_OK)
    return cli_fail_err(spec.cmd, &err);
  afsim_lsa_phase *ph;
  afsim_status st = afsim_lsa_phase_compute(&pb, &p.xa, &p.ya, (int)p.threads, p.modes.tol, &ph, &err);
  if (st != AFSIM_OK) return cli_fail_err(spec.cmd, &err);
  st = afsim_lsa_phase_write(ph, &pb, &cfg, p.output, &err);
  if (st == AFSIM_OK && p.png) st = afsim_lsa_phase_plot(ph, &pb, p.png, &err);
  if (st == AFSIM_OK) phase_report(&p, rows, spec.nopts, ph, &pb);
  else rc = cli_fail_err(spec.cmd, &err);
  afsim_lsa_phase_free(ph);
  return rc;
}
