/* afsim lsa: the dispersion relation of one parameter point (paper Sec. 3, Fig. 3). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/lsa.h"
#include "afsim/lsa_summary.h"
#include "cli.h"
#include "lsa_options.h"
#include "commands.h"

#define MAX_PANELS 64

static const char usage[] =
    "usage: afsim lsa [CONFIG.ini] [--set SECTION.KEY=VALUE]... [--nmax N | --kmax K] [--continuous NK]\n"
    "                 [--class-rule leading|any-oscillatory] [--panel K=V[,K=V]...]... [--cols C]\n"
    "                 [-o FILE.h5|FILE.csv] [--png FILE] [--json] [--quiet]\n\n"
    "Linear stability of the homogeneous state (A0, I0), v = 0 (paper Sec. 3): both eigenvalues of the\n"
    "Jacobian of Eq. (10) for every allowed wavenumber, the leading one, the class of the point, and the\n"
    "paper's analytic pieces (Eqs. 11-13) with their exact continuous-k forms. domain.dim = 2 gives the\n"
    "2D model of Sec. 5: wave vectors (n, m) of the Lx x Ly box, kappa = 1 + eps.";

typedef struct lsa_args {
  cli_config_args ca;
  const char *output, *png;
  const char *panel_items[MAX_PANELS];
  cli_list panels;
  int json, quiet, cols;
  cli_lsa_modes modes;
  afsim_lsa_rule rule;
} lsa_args;

static size_t lsa_rows(lsa_args *a, cli_opt *rows) {
  size_t n = cli_lsa_mode_rows(rows, &a->modes, 0, NULL);
  const cli_opt table[] = {
      {.name = "--panel", .meta = "K=V,...", .kind = CLI_OPT_LIST, .dest = &a->panels,
       .help = "one figure panel (and JSON record) per --panel, each with these keys changed"},
      {.name = "--cols", .meta = "C", .kind = CLI_OPT_INT, .dest = &a->cols, .min = 1, .max = 1e18,
       .help = "panels per row of the figure (default 3)"},
      {.name = "-o", .alias = "--output", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->output,
       .help = "the dispersion relation as CSV (.csv) or HDF5 (.h5)"},
      {.name = "--png", .meta = "FILE", .kind = CLI_OPT_STRING, .dest = &a->png,
       .help = "figure: Re (blue) and Im (red) of the leading eigenvalue against k (.png/.svg/.pdf)"},
      CLI_ROW_JSON(&a->json, "print the result as JSON on stdout (otherwise as text on stdout; failures:\n"
                             "{\"error\": ...})"),
      CLI_ROW_QUIET(&a->quiet, "no \"wrote FILE\" lines on stderr"),
      CLI_ROW_SET(&a->ca),
  };
  return n + CLI_ROWS_COPY(rows + n, table);
}

/* Apply "K=V,K=V" to cfg. */
static afsim_status apply_panel(afsim_config *cfg, const char *spec, afsim_error *err) {
  char buf[1024];
  if (snprintf(buf, sizeof buf, "%s", spec) >= (int)sizeof buf)
    return afsim_error_set(err, AFSIM_ERR_INPUT, "--panel '%s': too long", spec);
  for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    afsim_status st = afsim_config_set(cfg, tok, err);
    if (st != AFSIM_OK) return st;
  }
  return AFSIM_OK;
}

/* Figure title of a panel: "Pe=9,beta=1.2" -> "Pe = 9, #gb = 1.2" (PLplot's Greek escapes). */
static void panel_title(const char *spec, char *out, size_t len) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", spec);
  out[0] = '\0';
  size_t used = 0;
  for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
    char *eq = strchr(tok, '=');
    const char *value = eq ? eq + 1 : "";
    if (eq) *eq = '\0';
    const char *key = strrchr(tok, '.') ? strrchr(tok, '.') + 1 : tok;
    if (!strcmp(key, "alpha")) key = "#ga";
    else if (!strcmp(key, "beta")) key = "#gb";
    else if (!strcmp(key, "eps")) key = "#ge";
    int w = snprintf(out + used, len - used, "%s%s = %s", used ? ", " : "", key, value);
    if (w < 0 || (size_t)w >= len - used) break;
    used += (size_t)w;
  }
}

static void json_analytic(json_writer *j, const afsim_lsa_problem *pb) {
  afsim_lsa_summary sum;
  afsim_lsa_summarize(pb, &sum);
  int onset = isfinite(sum.pe_onset_modes);
  json_begin_object(j);
  json_kd(j, "kappa", sum.kappa);
  json_kd(j, "s", sum.s);
  json_kd(j, "k2max_trace", sum.k2max_trace);
  json_kd(j, "kmax_trace", sum.kmax_trace);
  json_kd(j, "trace_max", sum.trace_max);
  json_kd(j, "pe_c_trace", sum.pe_c_trace);
  json_kd(j, "k_c_trace", sum.k_c_trace);
  json_kd(j, "pe_c_det", sum.pe_c_det);
  json_kd(j, "k_c_det", sum.k_c_det);
  json_kd(j, "pe_c", sum.pe_c);
  json_ks(j, "pe_c_class", afsim_lsa_class_name(sum.pe_c_class));
  json_kb(j, "det_always_positive", sum.det_always_positive);
  json_kd(j, "pe_eq13", sum.pe_eq13);
  json_kd(j, "pe_onset_modes", sum.pe_onset_modes);
  json_key(j, "pe_onset_class");
  if (onset) json_string(j, afsim_lsa_class_name(sum.pe_onset_class));
  else json_null(j);
  json_key(j, "pe_onset_n");
  if (onset) json_long(j, sum.pe_onset_n);
  else json_null(j);
  json_end_object(j);
}

static void json_record(json_writer *j, const afsim_lsa_problem *pb, const afsim_lsa_mode *modes, size_t nm,
                        const char *title) {
  afsim_lsa_point pt;
  afsim_lsa_classify(pb, &pt);
  int dim2 = pb->dim == 2 && !pb->continuous;
  json_begin_object(j);
  if (title) json_ks(j, "panel", title);
  json_key(j, "modes");
  json_begin_array(j);
  for (size_t i = 0; i < nm; i++) {
    json_begin_object(j);
    json_key(j, "n");
    if (pb->continuous) json_null(j);
    else json_long(j, modes[i].n);
    if (dim2) json_kl(j, "m", modes[i].m);
    json_kd(j, "k", modes[i].k);
    json_key(j, "re");
    json_begin_array(j);
    json_double(j, modes[i].re[0]);
    json_double(j, modes[i].re[1]);
    json_end_array(j);
    json_key(j, "im");
    json_begin_array(j);
    json_double(j, modes[i].im[0]);
    json_double(j, modes[i].im[1]);
    json_end_array(j);
    json_end_object(j);
  }
  json_end_array(j);
  json_key(j, "leading");
  json_begin_object(j);
  json_key(j, "n");
  if (pb->continuous) json_null(j);
  else json_long(j, pt.n);
  if (dim2) json_kl(j, "m", pt.m);
  json_kd(j, "k", pt.k);
  json_kd(j, "re", pt.growth);
  json_kd(j, "im", pt.frequency);
  json_end_object(j);
  json_ks(j, "class", afsim_lsa_class_name(pt.cls));
  json_ks(j, "rule", afsim_lsa_rule_name(pb->rule));
  json_ks(j, "class_leading", afsim_lsa_class_name(pt.cls_leading));
  json_ks(j, "class_any_oscillatory", afsim_lsa_class_name(pt.cls_any));
  json_kl(j, "growing", pt.growing);
  json_kl(j, "growing_real", pt.growing_real);
  json_kl(j, "growing_complex", pt.growing_complex);
  json_kb(j, "real_growing_while_leading_complex", pt.mixed);
  json_key(j, "analytic");
  json_analytic(j, pb);
  json_end_object(j);
}

static void text_record(const afsim_lsa_problem *pb, const char *title) {
  afsim_lsa_point pt;
  afsim_lsa_classify(pb, &pt);
  afsim_lsa_summary sum;
  afsim_lsa_summarize(pb, &sum);
  if (title) printf("[%s]\n", title);
  printf("class: %s (rule %s; leading: %s, any-oscillatory: %s)\n", afsim_lsa_class_name(pt.cls),
         afsim_lsa_rule_name(pb->rule), afsim_lsa_class_name(pt.cls_leading), afsim_lsa_class_name(pt.cls_any));
  if (pb->dim == 2 && !pb->continuous)
    printf("leading mode: (n, m) = (%d, %d), |k| = %.6g, lambda = %.6g %+.6g i\n", pt.n, pt.m, pt.k, pt.growth,
           pt.frequency);
  else
    printf("leading mode: n = %d, k = %.6g, lambda = %.6g %+.6g i\n", pt.n, pt.k, pt.growth, pt.frequency);
  printf("growing modes: %d (%d real, %d complex)%s\n", pt.growing, pt.growing_real, pt.growing_complex,
         pt.mixed ? "; a real mode grows while the leading one is complex" : "");
  printf("trace: max at k^2 = %.6g, max Tr = %.6g; Pe thresholds (continuous k): trace %.10g, det %.10g, "
         "Eq. (13) %.6g; over these modes: %.10g (%s)\n",
         sum.k2max_trace, sum.trace_max, sum.pe_c_trace, sum.pe_c_det, sum.pe_eq13, sum.pe_onset_modes,
         afsim_lsa_class_name(sum.pe_onset_class));
}

/* The rule, the output names and paths (lsa and boundary: .csv or .h5, a figure). */
static int lsa_validate(lsa_args *a) {
  afsim_error err;
  a->rule = AFSIM_LSA_RULE_LEADING;
  if (a->modes.rule_name && afsim_lsa_rule_parse(a->modes.rule_name, &a->rule, &err) != AFSIM_OK)
    return cli_fail_err("lsa", &err);
  if (cli_check_figure("lsa", a->png) || cli_check_extension("lsa", "-o", a->output, "output", "csv h5") ||
      cli_check_output("lsa", "-o", a->output) || cli_check_output("lsa", "--png", a->png))
    return CLI_BAD_INPUT;
  return CLI_OK;
}

/* One problem, or one per panel (each: the loaded config base, the panel's keys, finalize);
 * the panels may change model keys only. */
static int lsa_problems(const lsa_args *a, const afsim_config *base, const afsim_config *cfg, afsim_lsa_problem *pbs) {
  afsim_error err;
  const int npanels = a->panels.n, np = npanels ? npanels : 1;
  for (int p = 0; p < np; p++) {
    afsim_config c = npanels ? *base : *cfg;
    const char *panel = npanels ? a->panels.items[p] : NULL;
    if (panel && (apply_panel(&c, panel, &err) != AFSIM_OK || afsim_config_finalize(&c, &err) != AFSIM_OK))
      return cli_fail("lsa", AFSIM_ERR_INPUT, "--panel %s: %s", panel, err.msg);
    afsim_lsa_problem_from_config(&pbs[p], &c);
    pbs[p].rule = a->rule;
    if (afsim_lsa_problem_set_modes(&pbs[p], a->modes.nmax, a->modes.kmax, a->modes.nk, &err) != AFSIM_OK ||
        afsim_lsa_problem_check(&pbs[p], &err) != AFSIM_OK) {
      if (panel) return cli_fail("lsa", AFSIM_ERR_INPUT, "--panel %s: %s", panel, err.msg);
      return cli_fail_err("lsa", &err);
    }
    if (p > 0 && (afsim_lsa_mode_count(&pbs[p]) != afsim_lsa_mode_count(&pbs[0]) || pbs[p].dim != pbs[0].dim ||
                  pbs[p].L != pbs[0].L || pbs[p].Lx != pbs[0].Lx || pbs[p].Ly != pbs[0].Ly))
      return cli_fail("lsa", AFSIM_ERR_INPUT, "--panel %s changes the wavenumbers; panels may change model keys only",
                      panel);
  }
  return CLI_OK;
}

/* The file and the figure of the dispersion relation. */
static afsim_status lsa_files(const lsa_args *a, int np, const afsim_lsa_problem *pbs, const afsim_config *cfg,
                              afsim_error *err) {
  afsim_status st = AFSIM_OK;
  if (a->output) st = afsim_lsa_dispersion_write((size_t)np, pbs, cfg, a->output, err);
  static char titles[MAX_PANELS][256];
  const char *title_ptrs[MAX_PANELS];
  for (int p = 0; p < a->panels.n; p++) {
    panel_title(a->panels.items[p], titles[p], sizeof titles[p]);
    title_ptrs[p] = titles[p];
  }
  if (st == AFSIM_OK && a->png)
    st = afsim_lsa_dispersion_plot((size_t)np, pbs, a->panels.n ? title_ptrs : NULL, a->cols, a->png, err);
  return st;
}

/* The result on stdout (JSON or text), the "wrote" lines on stderr. */
static void lsa_report(const lsa_args *a, int np, const afsim_lsa_problem *pbs, afsim_lsa_mode *modes, size_t nm) {
  const int npanels = a->panels.n;
  if (a->json) {
    json_writer j;
    json_init(&j, stdout);
    if (npanels) {
      json_begin_object(&j);
      json_key(&j, "panels");
      json_begin_array(&j);
    }
    for (int p = 0; p < np; p++) {
      afsim_lsa_dispersion(&pbs[p], modes);
      json_record(&j, &pbs[p], modes, nm, npanels ? a->panels.items[p] : NULL);
    }
    if (npanels) {
      json_end_array(&j);
      json_end_object(&j);
    }
    json_finish(&j);
    return;
  }
  for (int p = 0; p < np; p++) text_record(&pbs[p], npanels ? a->panels.items[p] : NULL);
  if (a->output) cli_summary(a->quiet, "afsim lsa: wrote %s\n", a->output);
  if (a->png) cli_summary(a->quiet, "afsim lsa: wrote %s\n", a->png);
}

int cmd_lsa(int argc, char **argv) {
  lsa_args a = {.cols = 3, .modes = {.tol = 1e-8}};
  a.panels = (cli_list){.items = a.panel_items, .cap = MAX_PANELS, .too_many = "more than %d panels"};
  cli_opt rows[16];
  cli_spec spec = {.cmd = "lsa", .usage = usage, .opts = rows, .nopts = lsa_rows(&a, rows),
                   .footer = "exit codes: 0 ok, 1 failed, 2 bad input (nothing written)",
                   .unknown = "unknown or incomplete option", .positional = cli_positional_config,
                   .positional_ctx = &a.ca};
  int help;
  cli_begin(spec.cmd, argc, argv);
  int rc = cli_parse(&spec, argc, argv, &help);
  if (rc || help || (rc = lsa_validate(&a)) != CLI_OK) return rc;
  afsim_config base, cfg;
  afsim_error err;
  if (cli_load_config(&a.ca, &base, &err) != AFSIM_OK) return cli_fail_err(spec.cmd, &err);
  cfg = base;
  if (afsim_config_finalize(&cfg, &err) != AFSIM_OK) return cli_fail_err(spec.cmd, &err);
  int np = a.panels.n ? a.panels.n : 1;
  afsim_lsa_problem pbs[MAX_PANELS];
  if ((rc = lsa_problems(&a, &base, &cfg, pbs)) != CLI_OK) return rc;
  size_t nm = afsim_lsa_mode_count(&pbs[0]);
  afsim_lsa_mode *modes = malloc(nm * sizeof *modes);
  if (!modes) return cli_fail(spec.cmd, AFSIM_ERR_NOMEM, "out of memory for %zu modes", nm);
  if (lsa_files(&a, np, pbs, &cfg, &err) != AFSIM_OK) rc = cli_fail_err(spec.cmd, &err);
  else lsa_report(&a, np, pbs, modes, nm);
  free(modes);
  return rc;
}
