/* The tables of afsim paper (src/paper/): figures in the order of the paper's source with its
 * labels, claims that name an existing figure and are judged by code (synthetic values give
 * the verdicts the criteria say), the hash (FNV-1a 64 test vectors), the meta files (written
 * and read back) and the run table (every run builds a valid configuration). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsim/analysis.h"
#include "afsim/paper.h"
#include "paper/paper_internal.h"
#include "testutil.h"

static void judge_named(const char *id, const paper_values *v, paper_claim_result *r) {
  memset(r, 0, sizeof *r);
  r->verdict = (afsim_paper_verdict)-1;
  for (size_t i = 0; i < paper_nclaims; i++)
    if (strcmp(paper_claims[i].info.id, id) == 0) paper_claims[i].judge(v, r);
}

/* The configuration of simulation or sweep rd equals that of its examples/ file (the runs.c
 * table says "the same parameters"), key by key after finalizing, but for where the output
 * goes and the spacing of lists; *compared counts the runs compared. (A Galerkin run's
 * example is one of its figure's parameter points.) */
static void same_as_example(const paper_run_def *rd, const char *srcdir, int *compared) {
  if (!rd->example || !rd->example[0] || !srcdir || rd->kind == PAPER_GALERKIN) return;
  char path[1024];
  snprintf(path, sizeof path, "%s/examples/%s", srcdir, rd->example);
  afsim_config ex, run;
  afsim_error err;
  afsim_config_defaults(&ex);
  CHECK_MSG(afsim_config_load_file(&ex, path, &err) == AFSIM_OK && afsim_config_finalize(&ex, &err) == AFSIM_OK,
            "%s: %s", path, err.msg);
  CHECK(paper_run_config(rd, 0, &run, &err) == AFSIM_OK && afsim_config_finalize(&run, &err) == AFSIM_OK);
  char *a = afsim_config_to_ini(&ex), *b = afsim_config_to_ini(&run);
  CHECK(a && b);
  if (!a || !b) {
    free(a);
    free(b);
    return;
  }
  (*compared)++;
  /* line by line: "key = value", blanks removed; output.file and output.png name files */
  char *sa = NULL, *sb = NULL;
  for (char *la = strtok_r(a, "\n", &sa), *lb = strtok_r(b, "\n", &sb); la || lb;
       la = strtok_r(NULL, "\n", &sa), lb = strtok_r(NULL, "\n", &sb)) {
    char na[512] = "", nb[512] = "";
    size_t ka = 0, kb = 0;
    for (const char *c = la ? la : ""; *c && ka < sizeof na - 1; c++)
      if (*c != ' ') na[ka++] = *c;
    for (const char *c = lb ? lb : ""; *c && kb < sizeof nb - 1; c++)
      if (*c != ' ') nb[kb++] = *c;
    na[ka] = nb[kb] = 0;
    if (strncmp(na, "file=", 5) == 0 || strncmp(na, "png=", 4) == 0) continue;
    CHECK_MSG(strcmp(na, nb) == 0, "run %s against examples/%s: '%s' there, '%s' in the run", rd->id, rd->example, na,
              nb);
  }
  free(a);
  free(b);
}

int main(int argc, char **argv) {
  /* figures: the order of the figure environments of from-order-to-chimeras.tex */
  static const char *const labels[] = {"Pe_R", "Pe_beta", "dispersion", "attractors", "pe_increasing", "2regime",
                                       "3_regime_chimera", "robust_chimera", "incoherence", "merge", "2d_pulsatory",
                                       "band", "2d_chimera_kymo", "merge11", "merge0", "merge1", "merge28"};
  CHECK(afsim_paper_figure_count() == 17);
  for (size_t i = 0; i < 17 && i < afsim_paper_figure_count(); i++) {
    const afsim_paper_figure_info *f = afsim_paper_figure(i);
    CHECK_MSG(f->number == (int)i + 1 && strcmp(f->label, labels[i]) == 0, "figure %zu: %d %s", i, f->number, f->label);
    CHECK(strlen(f->caption) > 40 && strlen(f->title) > 5);
    for (size_t k = 0; paper_figures[i].runs[k]; k++)
      CHECK_MSG(paper_run_lookup(paper_figures[i].runs[k]) != NULL, "figure %d: unknown run %s", f->number,
                paper_figures[i].runs[k]);
  }
  /* claims: >= 30, unique ids, each names a figure, every judge turns missing values into
   * "not reproducible" (no verdict without a measurement) */
  CHECK(afsim_paper_claim_count() >= 30);
  paper_values empty = {0};
  for (size_t i = 0; i < paper_nclaims; i++) {
    const afsim_paper_claim_info *c = afsim_paper_claim(i);
    CHECK(c->figure >= 1 && c->figure <= 17 && c->statement[0] && c->paper[0] && c->criterion[0]);
    for (size_t j = 0; j < i; j++) CHECK_MSG(strcmp(c->id, paper_claims[j].info.id) != 0, "duplicate id %s", c->id);
    paper_claim_result r;
    paper_claims[i].judge(&empty, &r);
    CHECK_MSG(r.verdict == AFSIM_PAPER_NOT_REPRODUCIBLE, "claim %s judged without values", c->id);
  }
  /* criteria on synthetic values: both sides of each threshold */
  paper_values v = {0};
  paper_claim_result r;
  paper_values_put(&v, "f1.eq13_max_rel_dev_R1_4", 0.05, NULL);
  paper_values_put(&v, "f1.fit_os_slope_origin", 34.5, NULL);
  paper_values_put(&v, "f1.fit_os_slope", 27, NULL);
  paper_values_put(&v, "f1.fit_os_intercept", 33, NULL);
  paper_values_put(&v, "f9.S_R0.25_max", 0.0, NULL);
  paper_values_put(&v, "f1.class_pe35", AFSIM_CLASS_CHIMERA, "chimera");
  judge_named("eq13", &v, &r);
  CHECK(r.verdict == AFSIM_PAPER_REPRODUCED);
  judge_named("pe34R", &v, &r);
  CHECK(r.verdict == AFSIM_PAPER_REPRODUCED);
  judge_named("S-R0.25", &v, &r);
  CHECK(r.verdict == AFSIM_PAPER_REPRODUCED);
  judge_named("fig1c-chimera", &v, &r);
  CHECK(r.verdict == AFSIM_PAPER_REPRODUCED && strstr(r.afsim, "chimera"));
  paper_values_put(&v, "f1.eq13_max_rel_dev_R1_4", 0.15, NULL);
  paper_values_put(&v, "f1.fit_os_slope_origin", 39.2, NULL);
  paper_values_put(&v, "f9.S_R0.25_max", 0.3, NULL);
  paper_values_put(&v, "f1.class_pe35", AFSIM_CLASS_CHAOTIC, "chaotic");
  judge_named("eq13", &v, &r);
  CHECK(r.verdict == AFSIM_PAPER_DIFFERS);
  judge_named("pe34R", &v, &r);
  CHECK(r.verdict == AFSIM_PAPER_DIFFERS);
  judge_named("S-R0.25", &v, &r);
  CHECK(r.verdict == AFSIM_PAPER_DIFFERS && strstr(r.reason, "S at R = 0.25"));
  judge_named("fig1c-chimera", &v, &r);
  CHECK(r.verdict == AFSIM_PAPER_DIFFERS);
  CHECK(strcmp(afsim_paper_verdict_name(AFSIM_PAPER_NOT_REPRODUCIBLE), "not reproducible") == 0);

  /* FNV-1a 64: published test vectors */
  char h[17];
  paper_hash("", h);
  CHECK(strcmp(h, "cbf29ce484222325") == 0);
  paper_hash("a", h);
  CHECK(strcmp(h, "af63dc4c8601ec8c") == 0);
  paper_hash("foobar", h);
  CHECK(strcmp(h, "85944171f73967e8") == 0);

  /* meta files round trip (tabs and newlines in texts become spaces) */
  char path[512];
  snprintf(path, sizeof path, "%s/test_paper.meta", test_tmpdir());
  paper_values w = {0}, back = {0};
  paper_values_put(&w, "x", 0.1 + 0.2, "a\tb\nc");
  paper_values_put(&w, "inf", INFINITY, NULL);
  afsim_error err;
  CHECK(paper_meta_write(path, &w, &err) == AFSIM_OK);
  CHECK(paper_meta_read(path, &back, &err) == AFSIM_OK);
  CHECK(back.n == 2 && paper_val(&back, "x") == 0.1 + 0.2 && strcmp(paper_values_get(&back, "x")->text, "a b c") == 0);
  CHECK(isinf(paper_val(&back, "inf")) && isnan(paper_val(&back, "missing")));
  remove(path);

  /* every run builds a valid configuration, full and quick, and quick is cheaper; a run
   * with an examples/ file has its configuration */
  int compared = 0;
  for (size_t i = 0; i < paper_nruns; i++) {
    const paper_run_def *rd = &paper_runs[i];
    same_as_example(rd, argc > 1 ? argv[1] : NULL, &compared);
    afsim_config full, quick;
    CHECK_MSG(paper_run_config(rd, 0, &full, &err) == AFSIM_OK, "run %s: %s", rd->id, err.msg);
    CHECK_MSG(paper_run_config(rd, 1, &quick, &err) == AFSIM_OK, "run %s (quick): %s", rd->id, err.msg);
    CHECK_MSG(quick.time.T < full.time.T, "run %s: quick T %g, full %g", rd->id, quick.time.T, full.time.T);
    size_t nf, nq;
    CHECK(paper_run_count(rd, 0, &nf, &err) == AFSIM_OK && paper_run_count(rd, 1, &nq, &err) == AFSIM_OK && nq <= nf);
    for (size_t j = 0; j < i; j++) CHECK(strcmp(rd->id, paper_runs[j].id) != 0);
  }
  /* no two runs share a cache key (two jobs would write one file) */
  char hashes[64][17];
  size_t nh = 0;
  for (size_t i = 0; i < paper_nruns && nh < 64; i++) {
    char *key = paper_run_key_text(&paper_runs[i], 0, 0, &err);
    CHECK_MSG(key != NULL, "run %s: no key", paper_runs[i].id);
    if (!key) continue;
    paper_hash(key, hashes[nh]);
    free(key);
    for (size_t j = 0; j < nh; j++) CHECK_MSG(strcmp(hashes[j], hashes[nh]) != 0, "runs %zu and %zu share a key", j, i);
    nh++;
  }
  paper_values_free(&v);
  paper_values_free(&w);
  paper_values_free(&back);
  CHECK_MSG(argc < 2 || compared >= 20, "%d runs compared with their examples/ file", compared);
  return TEST_SUMMARY();
}
