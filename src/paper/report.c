/* The report of `afsim paper`: the claims judged from this invocation's values, DIR/claims.json
 * and DIR/index.html (self-contained: inline style, images are files next to it, no script). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "afsim/paper.h"
#include "afsim/run.h"
#include "paper_internal.h"

const char *paper_run_base(const char *id);

static void html(FILE *f, const char *s) {
  for (; s && *s; s++) switch (*s) {
    case '<': fputs("&lt;", f); break;
    case '>': fputs("&gt;", f); break;
    case '&': fputs("&amp;", f); break;
    case '"': fputs("&quot;", f); break;
    default: fputc(*s, f);
    }
}

static void json(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\')
      fprintf(f, "\\%c", c);
    else if (c < 0x20)
      fprintf(f, "\\u%04x", c);
    else
      fputc(c, f);
  }
  fputc('"', f);
}

/* Judge claim c: "not reproducible" when its figure failed, else the claim's function. */
static void judge(const paper_claim_def *c, const paper_values *v, paper_claim_result *r) {
  memset(r, 0, sizeof *r);
  char name[PAPER_NAME_LEN];
  snprintf(name, sizeof name, "f%d.failed", c->info.figure);
  const paper_value *failed = paper_values_get(v, name);
  if (failed) {
    snprintf(r->afsim, sizeof r->afsim, "(figure %d failed)", c->info.figure);
    r->verdict = AFSIM_PAPER_NOT_REPRODUCIBLE;
    snprintf(r->reason, sizeof r->reason, "figure %d failed: %.200s", c->info.figure, failed->text);
    return;
  }
  c->judge(v, r);
}

static const char *css =
    "body{font-family:sans-serif;margin:0 auto;max-width:72em;padding:0 1em;line-height:1.4;color:#222}"
    "h1{font-size:1.6em}h2{font-size:1.25em;border-top:1px solid #ccc;padding-top:.6em}"
    "table{border-collapse:collapse;width:100%;font-size:.92em}th,td{border:1px solid #ccc;padding:.3em;"
    "vertical-align:top;text-align:left}th{background:#f2f2f2}"
    ".tablewrap{overflow-x:auto}"
    ".reproduced{background:#d8f0d8}.differs{background:#f8e0c0}.notrep{background:#e8e8e8}"
    ".quick{background:#ffe680;padding:.1em .4em;border-radius:.3em;font-weight:bold}"
    ".failed{background:#f6c6c6;padding:.4em;border-radius:.3em}"
    "figure{margin:.6em 0}img{max-width:100%;height:auto;border:1px solid #ddd}"
    ".panels{display:flex;flex-wrap:wrap;gap:.5em}.panels figure{flex:1 1 22em;max-width:100%}"
    "figcaption{font-size:.85em;color:#444}code{font-size:.85em;word-break:break-all}"
    "blockquote{margin:.4em 0;padding:.2em .8em;border-left:3px solid #bbb;color:#333;font-size:.95em}"
    "@media (max-width:40em){body{padding:0 .4em}table{font-size:.8em}}";

/* The claim's four texts, escaped by esc, separated by seps[0..2] (the JSON keys or the
 * HTML cells between them). */
static void claim_fields(FILE *f, void (*esc)(FILE *, const char *), const char *const seps[3],
                         const afsim_paper_claim_info *ci, const paper_claim_result *r) {
  const char *texts[4] = {ci->statement, ci->paper, r->afsim, ci->criterion};
  for (int k = 0; k < 4; k++) {
    if (k) fputs(seps[k - 1], f);
    esc(f, texts[k]);
  }
}

/* Judge the claims of the selected figures (use[c] = 1 for those); counts in sum. */
static void judge_selected(const paper_report_data *d, paper_claim_result *res, int *use, afsim_paper_summary *sum) {
  for (size_t c = 0; c < paper_nclaims; c++) {
    for (size_t f = 0; f < d->nfig; f++)
      if (d->selected[f] && paper_figures[f].info.number == paper_claims[c].info.figure) use[c] = 1;
    if (!use[c]) continue;
    judge(&paper_claims[c], d->values, &res[c]);
    sum->claims++;
    if (res[c].verdict == AFSIM_PAPER_REPRODUCED) sum->reproduced++;
    else if (res[c].verdict == AFSIM_PAPER_DIFFERS) sum->differs++;
    else sum->not_reproducible++;
  }
}

/* Open DIR/name.tmp for writing (renamed to path = DIR/name by close_renamed). */
static FILE *open_tmp(const char *outdir, const char *name, char *path, size_t plen, char *tmp, size_t len,
                      afsim_error *err) {
  snprintf(path, plen, "%s/%s", outdir, name);
  snprintf(tmp, len, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) afsim_error_set(err, AFSIM_ERR_IO, "%s: %s", tmp, strerror(errno));
  return f;
}

static afsim_status close_renamed(FILE *f, const char *tmp, const char *path, afsim_error *err) {
  if (fclose(f) != 0 || rename(tmp, path) != 0) return afsim_error_set(err, AFSIM_ERR_IO, "%s: %s", path, strerror(errno));
  return AFSIM_OK;
}

static afsim_status write_claims_json(const paper_report_data *d, const paper_claim_result *res, const int *use,
                                      afsim_paper_summary *sum, afsim_error *err) {
  char tmp[AFSIM_PATH_LEN + 64];
  FILE *f = open_tmp(d->outdir, "claims.json", sum->claims_json, sizeof sum->claims_json, tmp, sizeof tmp, err);
  if (!f) return AFSIM_ERR_IO;
  static const char *const seps[3] = {", \"paper\": ", ", \"afsim\": ", ", \"criterion\": "};
  fputs("[\n", f);
  int first = 1;
  for (size_t c = 0; c < paper_nclaims; c++) {
    if (!use[c]) continue;
    const afsim_paper_claim_info *ci = &paper_claims[c].info;
    fprintf(f, "%s  {\"id\": ", first ? "" : ",\n");
    first = 0;
    json(f, ci->id);
    fprintf(f, ", \"figure\": %d, \"statement\": ", ci->figure);
    claim_fields(f, json, seps, ci, &res[c]);
    fputs(", \"verdict\": ", f);
    json(f, afsim_paper_verdict_name(res[c].verdict));
    fputs(", \"reason\": ", f);
    json(f, res[c].reason);
    fprintf(f, ", \"quick\": %s}", d->quick ? "true" : "false");
  }
  fputs("\n]\n", f);
  return close_renamed(f, tmp, sum->claims_json, err);
}

static void html_head(FILE *f, const paper_report_data *d, const afsim_paper_summary *sum, const char *qb) {
  fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
             "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
             "<title>afsim: From Order to Chimeras, regenerated%s</title>\n<style>%s</style></head><body>\n",
          d->quick ? " (quick)" : "", css);
  fprintf(f, "<h1>From Order to Chimeras, regenerated and judged by afsim %s%s</h1>\n", afsim_version(), qb);
  if (d->quick)
    fputs("<p class=\"quick\">Quick run: every simulation at reduced final time, on a fixed grid "
          "(domain.refine = off; 2D grids coarser) that need not resolve the field, not the grid and time "
          "the paper's figure needs. Figures and verdicts below are a smoke test, not the paper's "
          "results; run <code>afsim paper</code> without --quick for those.</p>\n",
          f);
  fprintf(f, "<p>Das, Chaudhuri &amp; Sinha, <em>From Order to Chimeras: Unraveling Dynamic Patterns in "
             "Active Fluids with Nonlinear Growth</em>. %zu figures (%zu failed); %zu claims: %zu reproduced, "
             "%zu differ, %zu not reproducible. Criteria: docs/paper.md.</p>\n",
          sum->figures, sum->figures_failed, sum->claims, sum->reproduced, sum->differs, sum->not_reproducible);
  fputs("<nav><h2 id=\"toc\">Contents</h2><ul><li><a href=\"#claims\">Claims</a></li>"
        "<li><a href=\"#timing\">Where the time goes</a></li>\n", f);
  for (size_t i = 0; i < d->nfig; i++) {
    if (!d->selected[i]) continue;
    const afsim_paper_figure_info *fi = &paper_figures[i].info;
    fprintf(f, "<li><a href=\"#fig%d\">Figure %d (<code>%s</code>): ", fi->number, fi->number, fi->label);
    html(f, fi->title);
    fprintf(f, "</a>%s</li>\n", d->fig_status[i] ? " &mdash; <strong>failed</strong>" : "");
  }
  fputs("</ul></nav>\n", f);
}

static void html_claims(FILE *f, const paper_report_data *d, const paper_claim_result *res, const int *use,
                        const afsim_paper_summary *sum, const char *qb) {
  static const char *const seps[3] = {"</td><td>", "</td><td>", "</td><td>"};
  fprintf(f, "<h2 id=\"claims\">Claims%s</h2>\n<div class=\"tablewrap\"><table id=\"claims-table\">"
             "<caption>%s%zu statements of the paper, judged from this run</caption>\n"
             "<thead><tr><th>id</th><th>fig.</th><th>the paper says</th><th>paper</th><th>afsim</th>"
             "<th>criterion</th><th>verdict</th><th>reason</th></tr></thead><tbody>\n",
          qb, d->quick ? "QUICK run: " : "", sum->claims);
  for (size_t c = 0; c < paper_nclaims; c++) {
    if (!use[c]) continue;
    const afsim_paper_claim_info *ci = &paper_claims[c].info;
    const char *cls = res[c].verdict == AFSIM_PAPER_REPRODUCED ? "reproduced"
                      : res[c].verdict == AFSIM_PAPER_DIFFERS  ? "differs"
                                                               : "notrep";
    fputs("<tr class=\"claim\"><td>", f);
    html(f, ci->id);
    fprintf(f, "</td><td><a href=\"#fig%d\">%d</a></td><td>", ci->figure, ci->figure);
    claim_fields(f, html, seps, ci, &res[c]);
    fprintf(f, "</td><td class=\"verdict %s\">%s%s</td><td>", cls, afsim_paper_verdict_name(res[c].verdict),
            d->quick ? " (quick)" : "");
    html(f, res[c].reason);
    fputs("</td></tr>\n", f);
  }
  fputs("</tbody></table></div>\n", f);
}

static void html_timing(FILE *f, const paper_report_data *d, const afsim_paper_summary *sum) {
  fputs("<h2 id=\"timing\">Where the time goes</h2>\n<div class=\"tablewrap\"><table id=\"timing-table\"><thead><tr>"
        "<th>figure</th><th>runs: CPU (s)</th><th>runs: wall (s)</th><th>drawing: wall (s)</th></tr></thead><tbody>\n",
        f);
  double tc = 0, tw = 0, td = 0;
  for (size_t i = 0; i < d->nfig; i++) {
    if (!d->selected[i]) continue;
    double w = isfinite(d->fig_wall[i]) ? d->fig_wall[i] : 0;
    fprintf(f, "<tr><td><a href=\"#fig%d\">%d</a></td><td>%.1f</td><td>%.1f</td><td>%.1f</td></tr>\n",
            paper_figures[i].info.number, paper_figures[i].info.number, d->fig_run_cpu[i], d->fig_run_wall[i], w);
    tc += d->fig_run_cpu[i], tw += d->fig_run_wall[i], td += w;
  }
  fprintf(f, "<tr><td>sum (a run shared by figures counts in each)</td><td>%.1f</td><td>%.1f</td><td>%.1f</td></tr>"
             "</tbody></table></div>\n<p>CPU seconds are those of each run's own process (load-independent); wall "
             "seconds depend on the machine's load. Cached runs keep the times of the call that computed them.</p>\n",
          tc, tw, td);
  fprintf(f, "<p id=\"cpu-total\">Every job of this report (runs and drawing, each counted once): %.1f CPU s, the "
             "longest %.1f s; computed by this call: %.1f CPU s in %.1f s wall. On %d idle cores (this call's "
             "--jobs) the scheduler's order replayed with these CPU times takes %.0f s.</p>\n",
          sum->cpu_all_s, sum->cpu_longest_s, sum->cpu_s, sum->wall_s, sum->quiet_slots, sum->quiet_estimate_s);
}

/* The grid the solver needed, from a run's meta values. */
static void run_grid(const paper_run_def *r, const paper_values *m, char *grid, size_t len) {
  if (r->kind != PAPER_SIM) return;
  double nmax = paper_val(m, "N_used_max"), nxmax = paper_val(m, "Nx_used_max"),
         tail = paper_val(m, "tail_fraction_max"), imin = paper_val(m, "I_min");
  if (isfinite(nxmax))
    snprintf(grid, len, "solver grid up to %g x %g (refine = auto, %g refinements); tail %.2g", nxmax,
             paper_val(m, "Ny_used_max"), paper_val(m, "refinements"), paper_val(m, "solver_tail_max"));
  else if (isfinite(nmax))
    snprintf(grid, len, "solver grid up to N = %g (refine = auto, %g refinements); tail %.2g", nmax,
             paper_val(m, "refinements"), paper_val(m, "solver_tail_max"));
  else if (isfinite(paper_val(m, "Nx")))
    snprintf(grid, len, "Nx x Ny = %g x %g (fixed); spectral tail %.2g", paper_val(m, "Nx"), paper_val(m, "Ny"),
             tail);
  else
    snprintf(grid, len, "N = %g (fixed); spectral tail %.2g", paper_val(m, "N"), tail);
  size_t used = strlen(grid);
  if (isfinite(imin) && used < len) snprintf(grid + used, len - used, "; lowest I in the samples %.2g", imin);
}

/* The grids a sweep's runs needed and how low I went in their samples, from the jobs' meta
 * values (the sweep table's columns); nothing when no job has them (an older cache). */
static void sweep_grid(const paper_run_def *r, size_t nj, int quick, char *grid, size_t len) {
  double nmax = NAN, imin = NAN;
  size_t refined = 0, negative = 0, have = 0;
  for (size_t jx = 0; jx < nj; jx++) {
    const paper_values *m = paper_run_meta(r->id, jx);
    if (!m || paper_val(m, "status") != 0) continue;
    double n = paper_val(m, "N_used_max"), i = paper_val(m, "I_min");
    if (!isfinite(i)) continue;
    have++;
    if (isfinite(n) && !(n <= nmax)) nmax = n;
    if (paper_val(m, "refinements") > 0) refined++;
    if (!(i >= imin)) imin = i;
    if (i < -AFSIM_NEGATIVE_TOL) negative++;
  }
  const char *how = quick ? "N = 512 (fixed) per run" : "from N = 512, refined per run as needed (domain.refine = auto)";
  if (!have) {
    snprintf(grid, len, "%s", how);
    return;
  }
  int n = isfinite(nmax) ? snprintf(grid, len, "%s: up to N = %g (%zu of %zu complete runs refined)", how, nmax, refined, have)
                         : snprintf(grid, len, "%s", how);
  if (n < 0 || (size_t)n >= len) return;
  snprintf(grid + n, len - (size_t)n, "; lowest I in the samples %.2g, %zu run(s) below -1e-6%s", imin, negative,
           !negative ? ""
           : quick   ? " (the fixed grid of --quick does not resolve them)"
                     : " (the time error of depleted fields at the sweep's tolerance, docs/numerics.md)");
}

/* A run's status over its jobs ("complete", the failure, or the sweep's count of failed runs). */
static void run_status(const paper_run_def *r, size_t nj, size_t nfail, char *status, size_t len) {
  if (!status[0]) snprintf(status, len, "%s", nj > 1 ? "all complete" : "complete");
  if (nj > 1 && nfail) {
    char s2[600];
    snprintf(s2, sizeof s2, "%zu of %zu jobs failed, e.g. %.400s", nfail, nj, status);
    snprintf(status, len, "%.500s", s2);
  } else if (nj > 1 && r->kind == PAPER_SWEEP) {
    size_t bad = 0;
    for (size_t jx = 0; jx < nj; jx++) {
      const paper_values *m = paper_run_meta(r->id, jx);
      if (m && paper_val(m, "status") != 0) bad++;
    }
    snprintf(status, len, "%zu runs, %zu of them failed (blow-up; recorded as results)", nj, bad);
  }
}

/* One row of a figure's run table: command, grid the solver needed, status, times, cache file. */
static void html_run_row(FILE *f, const paper_run_def *r, int quick) {
  char cmd[4096];
  paper_run_command(r, quick, cmd, sizeof cmd);
  size_t nj = paper_run_jobs(r->id), nfail = 0;
  double wall = 0, cpu = 0;
  char grid[512] = "", status[512] = "";
  for (size_t jx = 0; jx < nj; jx++) {
    const paper_values *m = paper_run_meta(r->id, jx);
    if (!m) {
      nfail++;
      snprintf(status, sizeof status, "not computed");
      continue;
    }
    double w = paper_val(m, "wall_s"), c = paper_val(m, "cpu_s");
    if (isfinite(w)) wall += w;
    if (isfinite(c)) cpu += c;
    const paper_value *fv = paper_values_get(m, "failed");
    if (fv && fv->x != 0) {
      nfail++;
      snprintf(status, sizeof status, "failed: %s", fv->text);
    }
    if (jx == 0) run_grid(r, m, grid, sizeof grid);
  }
  run_status(r, nj, nfail, status, sizeof status);
  /* a sweep's runs start at the configured N and, in the full report, refine as each needs
   * (domain.refine = auto; --quick keeps the grid fixed) */
  if (!grid[0] && r->kind == PAPER_SWEEP) sweep_grid(r, nj, quick, grid, sizeof grid);
  if (!grid[0]) snprintf(grid, sizeof grid, "-");
  const char *cells[4] = {r->id, cmd, grid, status};
  static const char *const open[4] = {"<tr><td>", "</td><td><code>", "</code></td><td>", "</td><td>"};
  for (int k = 0; k < 4; k++) {
    fputs(open[k], f);
    html(f, cells[k]);
  }
  const char *base = paper_run_base(r->id);
  const char *slash = base ? strrchr(base, '/') : NULL;
  fprintf(f, "</td><td>%.1f</td><td>%.1f</td><td><code>cache/%s%s</code></td></tr>\n", wall, cpu,
          slash ? slash + 1 : "?", nj > 1 ? "... (one per job)" : "");
}

static void html_figure(FILE *f, const paper_report_data *d, size_t i, const char *qb) {
  const paper_figure_def *fd = &paper_figures[i];
  const afsim_paper_figure_info *fi = &fd->info;
  const paper_fig_out *out = &d->outs[i];
  fprintf(f, "<section id=\"fig%d\"><h2>Figure %d (<code>%s</code>): ", fi->number, fi->number, fi->label);
  html(f, fi->title);
  fprintf(f, "%s</h2>\n", qb);
  if (d->fig_status[i]) {
    fputs("<p class=\"failed\"><strong>Failed:</strong> ", f);
    html(f, d->fig_status[i]);
    fputs("</p>\n", f);
  }
  fputs("<blockquote><strong>The paper's caption:</strong> ", f);
  html(f, fi->caption);
  fputs("</blockquote>\n<div class=\"panels\">\n", f);
  for (size_t p = 0; p < out->npanels; p++) {
    fputs("<figure><img src=\"", f);
    html(f, out->panels[p].file);
    fputs("\" alt=\"", f);
    html(f, out->panels[p].alt);
    if (d->quick) fputs(" (quick run)", f);
    fputs("\"><figcaption>", f);
    html(f, out->panels[p].alt);
    fprintf(f, "%s</figcaption></figure>\n", d->quick ? " <span class=\"quick\">QUICK</span>" : "");
  }
  fputs("</div>\n", f);
  if (out->notes[0]) {
    fputs("<p><strong>afsim:</strong> ", f);
    html(f, out->notes);
    fputs("</p>\n", f);
  }
  double dcpu = paper_val(&out->values, "draw_cpu_s"), dw = d->fig_wall[i];
  fprintf(f, "<p>Regenerate: <code>afsim paper --only %d%s -o DIR</code>. Wall time: runs %.1f s "
             "(shared runs counted in each figure; CPU %.1f s), drawing %.1f s (CPU %.1f s).</p>\n",
          fi->number, d->quick ? " --quick" : "", d->fig_run_wall[i], d->fig_run_cpu[i], isfinite(dw) ? dw : 0.0,
          isfinite(dcpu) ? dcpu : 0.0);
  if (fd->runs[0]) {
    fputs("<div class=\"tablewrap\"><table class=\"runs\"><thead><tr><th>run</th><th>command</th><th>grid the "
          "solver needed</th><th>status</th><th>wall (s)</th><th>CPU (s)</th><th>cache</th></tr></thead><tbody>\n",
          f);
    for (size_t k = 0; fd->runs[k]; k++) {
      const paper_run_def *r = paper_run_lookup(fd->runs[k]);
      if (r) html_run_row(f, r, d->quick);
    }
    fputs("</tbody></table></div>\n", f);
  }
  fputs("<p><a href=\"#toc\">contents</a> &middot; <a href=\"#claims\">claims</a></p></section>\n", f);
}

static afsim_status write_index(const paper_report_data *d, const paper_claim_result *res, const int *use,
                                afsim_paper_summary *sum, afsim_error *err) {
  char tmp[AFSIM_PATH_LEN + 64];
  FILE *f = open_tmp(d->outdir, "index.html", sum->index_html, sizeof sum->index_html, tmp, sizeof tmp, err);
  if (!f) return AFSIM_ERR_IO;
  const char *qb = d->quick ? " <span class=\"quick\">QUICK</span>" : "";
  html_head(f, d, sum, qb);
  html_claims(f, d, res, use, sum, qb);
  html_timing(f, d, sum);
  for (size_t i = 0; i < d->nfig; i++)
    if (d->selected[i]) html_figure(f, d, i, qb);
  fputs("<p>Grid column: the largest grid the solver used (domain.refine = auto refines until the spectral tail "
        "of A and I, the share of the energy in the top third of the wavenumbers, is below domain.refine_tol = "
        "1e-6 and I, A stay non-negative; samples are stored on the example's grid), or, for runs on a fixed grid "
        "(domain.refine = off), that grid with its largest spectral tail fraction.</p>\n</body></html>\n",
        f);
  return close_renamed(f, tmp, sum->index_html, err);
}

afsim_status paper_report_write(const paper_report_data *d, afsim_paper_summary *sum, afsim_error *err) {
  paper_claim_result *res = calloc(paper_nclaims, sizeof *res);
  int *use = calloc(paper_nclaims, sizeof *use);
  afsim_status st;
  if (!res || !use) {
    st = afsim_error_set(err, AFSIM_ERR_NOMEM, "paper: out of memory");
  } else {
    judge_selected(d, res, use, sum);
    st = write_claims_json(d, res, use, sum, err);
    if (st == AFSIM_OK) st = write_index(d, res, use, sum, err);
  }
  free(res);
  free(use);
  return st;
}
