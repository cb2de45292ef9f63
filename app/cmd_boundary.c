/* afsim boundary: phase boundaries by root-finding, and their continuation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/lsa.h"
#include "afsim/lsa_summary.h"
#include "cli.h"
#include "lsa_options.h"
#include "commands.h"

static const char usage[] =
    "usage: afsim boundary [CONFIG.ini] --vary KEY [--from A --to B] [--along KEY2:start:stop:count]\n"
    "                      [--set SECTION.KEY=VALUE]... [--nmax N | --kmax K] [--continuous NK]\n"
    "                      [--class-rule leading|any-oscillatory] [--scan M] [--tol T]\n"
    "                      [-o FILE.csv|FILE.h5] [--png FILE] [--json] [--quiet]\n\n"
    "Finds where the class of the homogeneous state changes as KEY goes from A to B: the first\n"
    "stable <-> unstable and the first oscillatory <-> stationary transition (a scan of M intervals, then\n"
    "bisection to T in KEY). With --along, once per value of KEY2, with least-squares lines of both\n"
    "boundaries against KEY2 (also through the origin). --nmax, --kmax, --continuous, --class-rule: the\n"
    "modes and class rule, as in afsim lsa.";

typedef struct boundary_args {
  cli_config_args ca;
  const char *output, *png, *vary, *along_spec;
  int json, quiet, scan, have_from, have_to;
  double from, to;
  cli_lsa_modes modes;
  afsim_lsa_search s;
  const char *vary_name, *along_name;
  afsim_lsa_axis along;
} boundary_args;

/* Table order is the order of the JSON echo: from, to, tol, scan. */
static size_t boundary_rows(boundary_args *a, cli_opt *rows) {
  const cli_opt head[] = {
      {.name = "--vary", .meta = "KEY", .kind = CLI_OPT_STRING, .dest = &a->vary,
       .help = "Pe, R, alpha, beta, A0, I0, AS, IS, eps, L, Lx, Ly"},
      {.name = "--from", .meta = "A", .kind = CLI_OPT_DOUBLE, .dest = &a->from, .min = -CLI_BIG, .max = CLI_BIG,
       .bad = "not a number", .seen = &a->have_from, .json = "from",
       .help = "start of the range (default for Pe: 0 to 200; required for other keys)"},
      {.name = "--to", .meta = "B", .kind = CLI_OPT_DOUBLE, .dest = &a->to, .min = -CLI_BIG, .max = CLI_BIG,
       .bad = "not a number", .seen = &a->have_to, .json = "to", .help = "its end"},
      {.name = "--along", .meta = "SPEC", .kind = CLI_OPT_STRING, .dest = &a->along_spec,
       .help = "KEY2:start:stop:count (count >= 2 values, start and stop included)"},
  };
  size_t n = CLI_ROWS_COPY(rows, head);
  n += cli_lsa_mode_rows(rows + n, &a->modes, 1, "tol");
  const cli_opt tail[] = {
      {.name = "--scan", .meta = "M", .kind = CLI_OPT_INT, .dest = &a->scan, .min = 1, .max = 1e18, .json = "scan",
       .help = "intervals of the bracketing scan (default 200)"},
      {.name = "-o", .alias = "--output", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->output,
       .help = "the boundaries as CSV (.csv) or HDF5 (.h5)"},
      {.name = "--png", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->png,
       .help = "figure (.png/.svg/.pdf): the leading eigenvalue against KEY, or with --along the\n"
               "boundaries against KEY2 with their fits"},
      CLI_ROW_JSON(&a->json, "print the result as JSON on stdout (otherwise one row per boundary on stdout,\n"
                             "the summary on stderr; failures: {\"error\": ...})"),
      CLI_ROW_QUIET(&a->quiet, "no summary line on stderr"),
      CLI_ROW_SET(&a->ca),
  };
  return n + CLI_ROWS_COPY(rows + n, tail);
}

/* The fields every boundary record has (the format). */
static void json_boundary_fields(json_writer *j, const afsim_lsa_boundary *b) {
  json_kd(j, "stable_to_unstable", b->stable_to_unstable);
  json_key(j, "first_unstable_class");
  if (isfinite(b->stable_to_unstable)) json_string(j, afsim_lsa_class_name(b->first_unstable_class));
  else json_null(j);
  json_kd(j, "oscillatory_to_stationary", b->oscillatory_to_stationary);
}

static void json_fit(json_writer *j, const char *name, const afsim_lsa_fit *f) {
  json_key(j, name);
  json_begin_object(j);
  json_kl(j, "points", f->points);
  json_kd(j, "intercept", f->intercept);
  json_kd(j, "slope", f->slope);
  json_kd(j, "rms", f->rms);
  json_kd(j, "slope_through_origin", f->slope_origin);
  json_kd(j, "rms_through_origin", f->rms_origin);
  json_end_object(j);
}

static void print_value(const char *label, double v) {
  if (isfinite(v)) printf("%s%.12g", label, v);
  else printf("%snone", label);
}

/* The search (KEY and its range), --along, the rule, the output names and paths. */
static int boundary_validate(boundary_args *a, afsim_lsa_rule *rule) {
  static const char *const cmd = "boundary";
  afsim_error err;
  if (!a->vary) return cli_fail(cmd, AFSIM_ERR_INPUT, "--vary KEY is required (e.g. --vary Pe)");
  a->s = (afsim_lsa_search){.scan = a->scan, .tol = a->modes.tol};
  if (afsim_lsa_param_lookup(a->vary, &a->s.param, &a->vary_name, &err) != AFSIM_OK) return cli_fail_err(cmd, &err);
  if (a->have_from != a->have_to) return cli_fail(cmd, AFSIM_ERR_INPUT, "give both --from and --to");
  if (!a->have_from) {
    if (a->s.param != AFSIM_LSA_PE)
      return cli_fail(cmd, AFSIM_ERR_INPUT, "--vary %s needs --from and --to (only Pe has a default range)",
                      a->vary_name);
    a->from = 0;
    a->to = 200;
  }
  if (!(a->from < a->to)) return cli_fail(cmd, AFSIM_ERR_INPUT, "--from %g --to %g: need from < to", a->from, a->to);
  a->s.from = a->from;
  a->s.to = a->to;
  if (cli_check_range_spec(cmd, "--along", a->along_spec, "R:0:4:41")) return CLI_BAD_INPUT;
  if (a->along_spec) {
    if (afsim_lsa_axis_parse(a->along_spec, &a->along, &err) != AFSIM_OK)
      return cli_fail(cmd, AFSIM_ERR_INPUT, "--along %s", err.msg);
    a->along_name = afsim_lsa_param_name(a->along.param);
    if (a->along.param == a->s.param)
      return cli_fail(cmd, AFSIM_ERR_INPUT, "--along %s: the same parameter as --vary", a->along_name);
  }
  *rule = AFSIM_LSA_RULE_LEADING;
  if (a->modes.rule_name && afsim_lsa_rule_parse(a->modes.rule_name, rule, &err) != AFSIM_OK)
    return cli_fail_err(cmd, &err);
  if (cli_check_figure(cmd, a->png) || cli_check_extension(cmd, "-o", a->output, "output", "csv h5") ||
      cli_check_output(cmd, "-o", a->output) || cli_check_output(cmd, "--png", a->png))
    return CLI_BAD_INPUT;
  return CLI_OK;
}

static void boundary_json(const boundary_args *a, const cli_opt *rows, size_t nrows, const afsim_lsa_problem *pb,
                          const afsim_lsa_boundary_scan *r) {
  json_writer j;
  json_init(&j, stdout);
  json_begin_object(&j);
  json_ks(&j, "vary", a->vary_name);
  if (!a->along_spec) {
    json_boundary_fields(&j, r->b);
    if (a->s.param == AFSIM_LSA_PE) {
      /* exact closed forms beside the root-finding (docs/lsa.md) */
      afsim_lsa_summary sum;
      afsim_lsa_summarize(pb, &sum);
      json_kd(&j, "pe_onset_modes", sum.pe_onset_modes);
      json_kd(&j, "pe_c_continuous", sum.pe_c);
      json_kd(&j, "pe_eq13", sum.pe_eq13);
    }
  } else {
    json_ks(&j, "along", a->along_name);
    json_key(&j, "records");
    json_begin_array(&j);
    for (size_t i = 0; i < r->count; i++) {
      json_begin_object(&j);
      json_kd(&j, a->along_name, r->values[i]);
      json_boundary_fields(&j, &r->b[i]);
      json_end_object(&j);
    }
    json_end_array(&j);
    json_key(&j, "fits");
    json_begin_object(&j);
    json_fit(&j, "stable_to_unstable", &r->fit_stable);
    json_fit(&j, "oscillatory_to_stationary", &r->fit_oscillatory);
    json_end_object(&j);
  }
  cli_opt_json(&j, rows, nrows); /* from, to, tol, scan */
  json_ks(&j, "rule", afsim_lsa_rule_name(pb->rule));
  json_kl(&j, "modes", (long long)afsim_lsa_mode_count(pb));
  json_kl(&j, "evaluations", r->evaluations);
  json_kd(&j, "wall_s", r->wall_s);
  json_end_object(&j);
  json_finish(&j);
}

static void boundary_text(const boundary_args *a, const afsim_lsa_boundary_scan *r) {
  const char *vary_name = a->vary_name, *along_name = a->along_name;
  for (size_t i = 0; i < r->count; i++) {
    if (a->along_spec) printf("%s = %-10.6g ", along_name, r->values[i]);
    print_value("stable|unstable at ", r->b[i].stable_to_unstable);
    if (isfinite(r->b[i].stable_to_unstable))
      printf(" (first unstable: %s)", afsim_lsa_class_name(r->b[i].first_unstable_class));
    print_value("; oscillatory|stationary at ", r->b[i].oscillatory_to_stationary);
    printf("  [%s]\n", vary_name);
  }
  const afsim_lsa_fit *fs = &r->fit_stable, *fo = &r->fit_oscillatory;
  if (a->along_spec) {
    printf("fit stable|unstable:          %s = %.6g + %.6g %s (rms %.3g); through 0: %.6g %s (rms %.3g)\n", vary_name,
           fs->intercept, fs->slope, along_name, fs->rms, fs->slope_origin, along_name, fs->rms_origin);
    printf("fit oscillatory|stationary:   %s = %.6g + %.6g %s (rms %.3g); through 0: %.6g %s (rms %.3g)\n",
           vary_name, fo->intercept, fo->slope, along_name, fo->rms, fo->slope_origin, along_name, fo->rms_origin);
  }
  cli_summary(a->quiet, "afsim boundary: %ld classifications in %.3g s%s%s%s%s\n", r->evaluations, r->wall_s,
              a->output ? " -> " : "", a->output ? a->output : "", a->png ? (a->output ? ", " : " -> ") : "",
              a->png ? a->png : "");
}

/* The root-finding (once, or along KEY2 with the fits: afsim_lsa_boundary_scan_run), then the
 * file and the figure. */
static afsim_status boundary_compute(const boundary_args *a, const afsim_lsa_problem *pb, const afsim_config *cfg,
                                     afsim_lsa_boundary_scan *r, afsim_error *err) {
  afsim_status st = afsim_lsa_boundary_scan_run(pb, &a->s, a->along_spec ? &a->along : NULL, r, err);
  const afsim_lsa_fit *fs = a->along_spec ? &r->fit_stable : NULL, *fo = a->along_spec ? &r->fit_oscillatory : NULL;
  if (st == AFSIM_OK && a->output)
    st = afsim_lsa_boundary_write(a->output, cfg, &a->s, r->along, r->count, r->values, r->b, fs, fo, err);
  if (st == AFSIM_OK && a->png)
    st = afsim_lsa_boundary_plot(a->png, pb, &a->s, r->along, r->count, r->values, r->b, fs, fo, err);
  return st;
}

int cmd_boundary(int argc, char **argv) {
  boundary_args a = {.scan = 200, .modes = {.tol = 1e-8}};
  cli_opt rows[24];
  cli_spec spec = {.cmd = "boundary", .usage = usage, .opts = rows, .nopts = boundary_rows(&a, rows),
                   .footer = "exit codes: 0 ok, 1 failed, 2 bad input (nothing written)",
                   .unknown = "unknown or incomplete option", .positional = cli_positional_config,
                   .positional_ctx = &a.ca};
  int help;
  afsim_lsa_rule rule;
  cli_begin(spec.cmd, argc, argv);
  int rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help || (rc = boundary_validate(&a, &rule)) != CLI_OK) return rc;
  afsim_config cfg;
  afsim_error err;
  if (cli_build_config(&a.ca, &cfg, &err) != AFSIM_OK) return cli_fail_err(spec.cmd, &err);
  afsim_lsa_problem pb;
  afsim_lsa_problem_from_config(&pb, &cfg);
  pb.rule = rule;
  if (afsim_lsa_problem_set_modes(&pb, a.modes.nmax, a.modes.kmax, a.modes.nk, &err) != AFSIM_OK)
    return cli_fail_err(spec.cmd, &err);
  afsim_lsa_boundary_scan r;
  if (boundary_compute(&a, &pb, &cfg, &r, &err) != AFSIM_OK) rc = cli_fail_err(spec.cmd, &err);
  else if (a.json) boundary_json(&a, rows, spec.nopts, &pb, &r);
  else boundary_text(&a, &r);
  afsim_lsa_boundary_scan_free(&r);
  return rc;
}
