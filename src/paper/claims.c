/* The claims of `afsim paper`: one entry per checkable statement of the paper, with its
 * words, its value, the criterion and the function that judges it from the values the
 * figures measured in this invocation (src/paper/figures.c). docs/paper.md lists them. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "afsim/analysis.h"
#include "afsim/galerkin.h"
#include "afsim/lsa.h"
#include "paper_internal.h"

static void say(char *buf, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void say(char *buf, size_t len, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, len, fmt, ap);
  va_end(ap);
}
#define AFSIM(...) say(r->afsim, sizeof r->afsim, __VA_ARGS__)
#define REASON(...) say(r->reason, sizeof r->reason, __VA_ARGS__)

/* A value the claim needs; missing -> "not reproducible" (the figure measured nothing). */
#define NEED(var, name)                                                                                        \
  double var = paper_val(v, name);                                                                             \
  if (!isfinite(var) && !isinf(var)) {                                                                         \
    AFSIM("(not measured)");                                                                                   \
    r->verdict = AFSIM_PAPER_NOT_REPRODUCIBLE;                                                                 \
    REASON("%s was not measured in this run", name);                                                           \
    return;                                                                                                    \
  }

static void verdict(paper_claim_result *r, int ok) { r->verdict = ok ? AFSIM_PAPER_REPRODUCED : AFSIM_PAPER_DIFFERS; }

static const char *text_of(const paper_values *v, const char *name) {
  const paper_value *p = paper_values_get(v, name);
  return p ? p->text : "";
}

/* a simulated pattern class against the paper's name */
static void judge_class(const paper_values *v, paper_claim_result *r, const char *name, afsim_pattern_class want) {
  NEED(c, name);
  char sname[PAPER_NAME_LEN + 4];
  snprintf(sname, sizeof sname, "%s_S", name);
  double S = paper_val(v, sname);
  AFSIM("%s (S = %.3g)", text_of(v, name), S);
  verdict(r, (int)c == (int)want);
  REASON("afsim_classify on the window: %s%s", text_of(v, name),
         (int)c == (int)want ? ", as the paper" : "; the paper names another pattern");
}

#define CLASS_CLAIM(fn, name, cls)                                                                             \
  static void fn(const paper_values *v, paper_claim_result *r) { judge_class(v, r, name, cls); }

/* ---- Fig. 1 ---- */

static void c_eq13_fit(const paper_values *v, paper_claim_result *r) {
  NEED(d, "f1.eq13_max_rel_dev_R1_4");
  AFSIM("largest |Pe_c - Eq. 13| / Pe_c over R in [1, 4]: %.1f %% (Pe_c(R=1) = %.4g, Eq. 13: %.4g)", 100 * d,
        paper_val(v, "f1.pe_c_R1"), 16.0 / 3.0 * 2.1);
  verdict(r, d <= 0.10);
  REASON(d <= 0.10 ? "Eq. 13 is within 10 %% of the exact boundary for R >= 1"
                   : "Eq. 13 misses the exact boundary by more than 10 %% for some R in [1, 4]");
}

static void c_eq13_r0(const paper_values *v, paper_claim_result *r) {
  NEED(x, "f1.eq13_R0");
  AFSIM("(16/3) x 1.1 = %.4g", x);
  verdict(r, fabs(x - 5.87) <= 0.01);
  REASON("Eq. 13 evaluated at R = 0");
}

static void c_pec_r0(const paper_values *v, paper_claim_result *r) {
  NEED(c, "f1.pe_c_R0_continuous");
  NEED(d, "f1.pe_c_R0_discrete");
  AFSIM("exact threshold at R -> 0: %.4g (continuous k), %.4g (modes of L = 150)", c, d);
  double want = 8 * 1.1 / 3;
  verdict(r, fabs(c - want) / want <= 0.05);
  REASON("closed form sup_k Tr = 0 at R -> 0 against 8(1+alpha)/3 = %.4g (5 %%)", want);
}

static void c_kmax(const paper_values *v, paper_claim_result *r) {
  NEED(k, "f1.kmax_pe11_7_numeric");
  AFSIM("k maximising Tr(J) at Pe = 11.7: %.4f", k);
  verdict(r, fabs(k - 1) <= 0.05);
  REASON("dense scan of Tr(J(k)) on k in (0, 3]; |k - 1| <= 0.05");
}

static void c_kmax_formula(const paper_values *v, paper_claim_result *r) {
  NEED(kc, "f1.kmax_pe11_7_closed");
  NEED(kn, "f1.kmax_pe11_7_numeric");
  AFSIM("closed form %.5f, scan %.5f", kc, kn);
  verdict(r, fabs(kc - kn) <= 2e-4);
  REASON("the formula against the maximum found by a scan with step 1e-4");
}

static void c_34R(const paper_values *v, paper_claim_result *r) {
  NEED(s, "f1.fit_os_slope_origin");
  NEED(s1, "f1.fit_os_slope");
  NEED(c1, "f1.fit_os_intercept");
  double s6 = paper_val(v, "f1.fit_os_slope_origin_R0_6");
  AFSIM("through the origin on the figure's R in [0, 4]: Pe = %.3g R (on [0, 6]: %.3g R); with an intercept: Pe = "
        "%.3g + %.3g R", s, s6, c1, s1);
  verdict(r, fabs(s - 34) / 34 <= 0.10);
  REASON(fabs(s - 34) / 34 <= 0.10 ? "slope within 10 %% of 34 on the figure's range"
                                   : "on the figure's range the line through the origin is steeper; the boundary "
                                     "does not pass through the origin (a line with an intercept fits it)");
}

static void c_stable_grows(const paper_values *v, paper_claim_result *r) {
  NEED(m, "f1.pe_c_monotone_in_R");
  AFSIM("Pe_c(R) %s: %.4g (R=1), %.4g (R=2), %.4g (R=4)", m ? "increases" : "does not increase",
        paper_val(v, "f1.pe_c_R1"), paper_val(v, "f1.pe_c_R2"), paper_val(v, "f1.pe_c_R4"));
  verdict(r, m != 0);
  REASON("the exact stability threshold at every R of the continuation");
}

static void c_osc_grows(const paper_values *v, paper_claim_result *r) {
  NEED(w, "f1.osc_width_grows_with_R");
  AFSIM("oscillatory band Pe_os - Pe_c: %.4g (R=1), %.4g (R=4)",
        paper_val(v, "f1.pe_os_R1") - paper_val(v, "f1.pe_c_R1"), paper_val(v, "f1.pe_os_R4") - paper_val(v, "f1.pe_c_R4"));
  verdict(r, w != 0);
  REASON("width of the oscillatory band grows at every step of R > 0.2");
}

static void c_slopes(const paper_values *v, paper_claim_result *r) {
  NEED(a, "f1.fit_su_slope");
  NEED(b, "f1.fit_os_slope");
  AFSIM("slopes: stable-oscillatory %.3g, oscillatory-stationary %.3g", a, b);
  verdict(r, a < b);
  REASON("least-squares slopes of the exact boundaries against R");
}

static void c_sequence(const paper_values *v, paper_claim_result *r) {
  NEED(c, "f1.class_R1");
  NEED(pc, "f1.pe_c_R1");
  NEED(po, "f1.pe_os_R1");
  AFSIM("R = 1: stable below Pe = %.4g, then %s, stationary above Pe = %.4g", pc,
        afsim_lsa_class_name((afsim_lsa_class)c), po);
  verdict(r, (int)c == AFSIM_LSA_OSCILLATORY && po > pc);
  REASON("classes of the exact boundaries along Pe at R = 1, beta = 3");
}

static void c_hopf_range(const paper_values *v, paper_claim_result *r) {
  NEED(on, "f1.hopf_onset");
  NEED(lin, "f1.hopf_linear");
  AFSIM("Hopf onset from the amplitudes: Pe = %.4g; linear threshold Pe = %.4g", on, lin);
  verdict(r, on >= 11 && on <= 14 && lin >= 11 && lin <= 14);
  REASON("onset estimate (amplitude^2 ~ Pe - Pe_c) and exact threshold both inside [11, 14]");
}

static void c_hopf_super(const paper_values *v, paper_claim_result *r) {
  NEED(on, "f1.hopf_onset");
  NEED(lin, "f1.hopf_linear");
  NEED(below, "f1.hopf_oscillating_below_linear");
  NEED(n, "f1.hopf_points");
  AFSIM("linear class %s; onset fit %.4g vs threshold %.4g (%g points); %g oscillating runs below it",
        text_of(v, "f1.hopf_linear_class"), on, lin, n, below);
  int ok = strcmp(text_of(v, "f1.hopf_linear_class"), "oscillatory") == 0 && fabs(on - lin) <= 0.3 && below == 0 &&
           n >= 2;
  verdict(r, ok);
  REASON(ok ? "complex pair crosses; amplitude^2 grows linearly from the linear threshold, no oscillation below it"
            : "the amplitudes do not grow continuously from the linear threshold (or too few points)");
}

CLASS_CLAIM(c_f1b, "f1.class_pe18", AFSIM_CLASS_PULSATORY)
CLASS_CLAIM(c_f1c, "f1.class_pe35", AFSIM_CLASS_CHIMERA)
CLASS_CLAIM(c_f1d, "f1.class_pe48", AFSIM_CLASS_CHAOTIC)

static void c_trace_beta(const paper_values *v, paper_claim_result *r) {
  NEED(a, "f2.trace_s_min");
  NEED(b, "f2.trace_s_max");
  AFSIM("f_A + f_I over beta in [0, 3]: from %.15g to %.15g", a, b);
  verdict(r, fabs(a - 0.375) < 1e-12 && fabs(b - 0.375) < 1e-12);
  REASON("A0 fA + I0 fI of the Jacobian at A0 = I0 = 1, AS = IS = 3");
}

/* ---- Fig. 2 ---- */

static void c_no_osc_low_beta(const paper_values *v, paper_claim_result *r) {
  NEED(a, "f2.osc_points_beta_below1_R0.25");
  NEED(b, "f2.osc_points_beta_below1_R1");
  NEED(c, "f2.osc_points_beta_below1_R4");
  AFSIM("oscillatory points with beta < 1: %g (R = 0.25), %g (R = 1), %g (R = 4)", a, b, c);
  verdict(r, a == 0 && b == 0 && c == 0);
  REASON("classes of the (Pe, beta) phase diagrams, Pe in [0, 40]");
}

static void c_three_phases(const paper_values *v, paper_claim_result *r) {
  NEED(a, "f2.three_phases_beta_above1_R1");
  NEED(b, "f2.three_phases_beta_above1_R4");
  AFSIM("all three classes with beta > 1: %s (R = 1), %s (R = 4)", a ? "yes" : "no", b ? "yes" : "no");
  verdict(r, a && b);
  REASON("classes of the (Pe, beta) phase diagrams, Pe in [0, 40]");
}

static void c_beta_indep(const paper_values *v, paper_claim_result *r) {
  NEED(lo, "f2.onset_beta1.3_3_min");
  NEED(hi, "f2.onset_beta1.3_3_max");
  AFSIM("exact onset over beta in [1.3, 3]: Pe from %.5g to %.5g", lo, hi);
  verdict(r, (hi - lo) / lo <= 0.01);
  REASON("relative spread of the threshold <= 1 %% (the trace does not depend on beta; Det > 0 there)");
}

CLASS_CLAIM(c_f2b, "f2.class_b05pe5", AFSIM_CLASS_STATIONARY)
CLASS_CLAIM(c_f2c, "f2.class_b175pe14", AFSIM_CLASS_PULSATORY)

static void c_chimera_beta(const paper_values *v, paper_claim_result *r) {
  NEED(low, "f2.sim_chimera_points_beta_le1");
  NEED(all, "f2.sim_chimera_points");
  NEED(failed, "f2.sim_failed_runs");
  AFSIM("simulated chimeras: %g points in all, %g with beta <= 1 (%g runs failed)", all, low, failed);
  verdict(r, low == 0 && all > 0);
  REASON(all == 0 ? "no simulated point was classified chimera" : "most frequent class per point of the sweep");
}

/* ---- Fig. 3 ---- */

static void judge_pair(const paper_values *v, paper_claim_result *r, const char *a, const char *b, int ca, int cb,
                       const char *what) {
  NEED(x, a);
  NEED(y, b);
  AFSIM("%s -> %s", text_of(v, a), text_of(v, b));
  verdict(r, (int)x == ca && (int)y == cb);
  REASON("class of the leading eigenvalue over the modes of L = 150 (k <= 3): %s", what);
}

static void c_disp_top(const paper_values *v, paper_claim_result *r) {
  judge_pair(v, r, "f3.class_0", "f3.class_2", AFSIM_LSA_STABLE, AFSIM_LSA_OSCILLATORY, "Pe = 9 and 15, beta = 1.2");
}
static void c_disp_mid(const paper_values *v, paper_claim_result *r) {
  judge_pair(v, r, "f3.class_3", "f3.class_5", AFSIM_LSA_STABLE, AFSIM_LSA_STATIONARY, "beta = 1.1 and 0.7, Pe = 6");
}
static void c_disp_bottom(const paper_values *v, paper_claim_result *r) {
  judge_pair(v, r, "f3.class_6", "f3.class_8", AFSIM_LSA_OSCILLATORY, AFSIM_LSA_STATIONARY,
             "Pe = 13 and 20, beta = 1.2");
}

/* ---- Figs. 4-8 ---- */

CLASS_CLAIM(c_f4_top, "f4.class_top", AFSIM_CLASS_PULSATORY)
CLASS_CLAIM(c_f4_bottom, "f4.class_bottom", AFSIM_CLASS_CHAOTIC)
CLASS_CLAIM(c_f5_pe27, "f5.early_class_pe27", AFSIM_CLASS_CHIMERA)
CLASS_CLAIM(c_f5_pe48, "f5.class_pe48", AFSIM_CLASS_CHAOTIC)

static void c_dx512(const paper_values *v, paper_claim_result *r) {
  NEED(failed, "f5.n512_failed");
  double tail = paper_val(v, "f5.n512_tail"), tend = paper_val(v, "f5.n512_t_end");
  if (failed != 0)
    AFSIM("N = 512 at Pe = 35 fails at t = %.4g: %s", tend, text_of(v, "f5.n512_failed"));
  else
    AFSIM("N = 512 at Pe = 35 completes; largest spectral tail fraction %.2g (N = 1024, 2/3: %.2g)", tail,
          paper_val(v, "f5.n1024_tail"));
  int ok = failed == 0 && tail <= 1e-6;
  verdict(r, ok);
  REASON(ok ? "resolved by the monitor's criterion (tail <= 1e-6)"
            : "the paper's grid does not resolve this run (blow-up or tail above 1e-6)");
}

CLASS_CLAIM(c_f6, "f6.class", AFSIM_CLASS_CHIMERA)

static void c_f6_mu(const paper_values *v, paper_claim_result *r) {
  NEED(lo, "f6.mu_min");
  NEED(hi, "f6.mu_max");
  AFSIM("local mean mu from %.3g to %.3g", lo, hi);
  verdict(r, hi - lo >= 0.1);
  REASON("spread of the time-averaged A over the sites >= 0.1 (A0 = 1)");
}

CLASS_CLAIM(c_f7_late, "f7.class_late", AFSIM_CLASS_PULSATORY)
CLASS_CLAIM(c_f7_early, "f7.class_early", AFSIM_CLASS_CHIMERA)

static void c_f8(const paper_values *v, paper_claim_result *r) {
  NEED(all, "f8.chimera_all_windows");
  AFSIM("classes of the four windows: %s, %s, %s, %s", text_of(v, "f8.class_w0"), text_of(v, "f8.class_w1"),
        text_of(v, "f8.class_w2"), text_of(v, "f8.class_w3"));
  verdict(r, all != 0);
  REASON("afsim_classify on each quarter of t in [400, 1100]: chimera in all four");
}

/* ---- Fig. 9 ---- */

static void c_s_r025(const paper_values *v, paper_claim_result *r) {
  NEED(s, "f9.S_R0.25_max");
  AFSIM("largest S at R = 0.25: %.3g", s);
  verdict(r, s <= 0.02);
  if (s <= 0.02) REASON("S <= 0.02 at every Pe of the sweep (mean over seeds)");
  else
    REASON("S > 0.02 at some Pe (mean over seeds): S counts sites whose local time mean is outside the densest "
           "band of half-width delta = 0.05, and the pinned standing waves of R = 0.25 have mu varying more along x "
           "(docs/analysis.md, S at R = 0.25)");
}

static void c_s_low_pe(const paper_values *v, paper_claim_result *r) {
  NEED(a, "f9.S_R1_Pe_le11_max");
  NEED(b, "f9.S_R1_Pe12_15_max");
  AFSIM("largest S at R = 1: %.3g for Pe <= 11, %.3g for Pe in (11, 15]", a, b);
  verdict(r, a <= 0.02 && b <= 0.02);
  REASON("S <= 0.02 up to Pe = 15");
}

static void c_s_high_pe(const paper_values *v, paper_claim_result *r) {
  NEED(f, "f9.S_R1_Pe_gt15_fraction_in_0_1");
  NEED(lo, "f9.S_R1_Pe_gt15_min");
  NEED(hi, "f9.S_R1_Pe_gt15_max");
  AFSIM("R = 1, Pe > 15: S from %.3g to %.3g; %.0f %% of the points have 0 < S < 1", lo, hi, 100 * f);
  verdict(r, f >= 0.5 && lo > 0);
  REASON("S > 0 at every Pe > 15 and inside (0, 1) at most of them");
}

/* ---- Fig. 10 ---- */

static void c_merge(const paper_values *v, paper_claim_result *r) {
  NEED(c, "f10.class");
  NEED(m, "f10.merging");
  NEED(e, "f10.emerging");
  AFSIM("%s; %g merging and %g emerging events", text_of(v, "f10.class"), m, e);
  verdict(r, (int)c == AFSIM_CLASS_MERGING_EMERGING);
  REASON("afsim_classify (peak tracking) on the second half of the run");
}

static void c_merge_lsa(const paper_values *v, paper_claim_result *r) {
  NEED(c, "f10.lsa_class");
  AFSIM("linear stability at Pe = 20, beta = 1.2: %s", text_of(v, "f10.lsa_class"));
  verdict(r, (int)c == AFSIM_LSA_STATIONARY);
  REASON("class of the leading eigenvalue where the merging-emerging example lives");
}

/* ---- 2D ---- */

CLASS_CLAIM(c_f11, "f11.class_central", AFSIM_CLASS_PULSATORY)

static void c_f12(const paper_values *v, paper_claim_result *r) {
  NEED(q, "f12.y_over_x_spread");
  AFSIM("spread of A along y / along x at the last sample: %.3g", q);
  verdict(r, q <= 0.2);
  REASON("synchronized vertical domains: variation along y at most a fifth of that along x");
}

static void c_f13(const paper_values *v, paper_claim_result *r) {
  NEED(a, "f13.std_ratio_c2d_pe80");
  NEED(b, "f13.std_ratio_c2d_pe50");
  AFSIM("temporal std at the two marked points, ratio: %.3g (Pe = 80), %.3g (Pe = 50); classes %s, %s", a, b,
        text_of(v, "f13.class_c2d_pe80"), text_of(v, "f13.class_c2d_pe50"));
  verdict(r, a >= 3 && b >= 3);
  REASON("two regimes with distinct amplitudes: oscillation at one point at least 3 x that at the other");
}

/* ---- Appendix ---- */

static void c_printed(const paper_values *v, paper_claim_result *r) {
  NEED(d, "f14.printed_vs_projected_rel");
  NEED(d0, "f14.printed_vs_projected_rel_small");
  AFSIM("printed vs projected right-hand sides: relative difference %.3g (%.3g at A_1 = 0.01)", d, d0);
  verdict(r, d <= 1e-8);
  REASON(d <= 1e-8 ? "the printed equations are the projection"
                   : "the printed two-mode equations are not the Galerkin projection of Eqs. 7-9 (docs/galerkin.md)");
}

static void c_g2_captures(const paper_values *v, paper_claim_result *r) {
  static const int pes[5] = {20, 40, 50, 58, 68};
  int steady = 0, osc = 0, div = 0;
  char list[PAPER_TEXT_LEN - 32] = "";
  for (int i = 0; i < 5; i++) {
    char nm[64];
    snprintf(nm, sizeof nm, "f14.regime_g2_pe%d_paper", pes[i]);
    double g = paper_val(v, nm);
    if (!isfinite(g)) continue;
    if ((int)g == AFSIM_REGIME_STEADY) steady++;
    if ((int)g == AFSIM_REGIME_PERIODIC || (int)g == AFSIM_REGIME_APERIODIC) osc++;
    if ((int)g == AFSIM_REGIME_DIVERGED) div++;
    size_t u = strlen(list);
    snprintf(list + u, sizeof list - u, "%sPe %d %.12s", u ? ", " : "", pes[i], text_of(v, nm));
  }
  if (!list[0]) {
    AFSIM("(not measured)");
    r->verdict = AFSIM_PAPER_NOT_REPRODUCIBLE;
    REASON("no two-mode run measured");
    return;
  }
  AFSIM("printed equations: %s", list);
  verdict(r, steady > 0 && osc > 0);
  REASON("needs at least one steady and one oscillating (bounded) regime among the five Pe");
}

static void c_g2_negative(const paper_values *v, paper_claim_result *r) {
  static const int pes[5] = {20, 40, 50, 58, 68};
  double amin = INFINITY;
  for (int i = 0; i < 5; i++) {
    char nm[64];
    snprintf(nm, sizeof nm, "f14.Amin_g2_pe%d_paper", pes[i]);
    double a = paper_val(v, nm);
    if (isfinite(a)) amin = fmin(amin, a);
  }
  if (!isfinite(amin)) {
    AFSIM("(not measured)");
    r->verdict = AFSIM_PAPER_NOT_REPRODUCIBLE;
    REASON("no two-mode run measured");
    return;
  }
  AFSIM("smallest reconstructed A over the two-mode runs: %.3g", amin);
  verdict(r, amin < 0);
  REASON("A = A0 + A_p rebuilt from the modes goes below 0");
}

static void judge_regime(const paper_values *v, paper_claim_result *r, const char *name, int want1, int want2,
                         const char *what) {
  NEED(g, name);
  AFSIM("regime of the reduced model: %s", text_of(v, name));
  verdict(r, (int)g == want1 || (int)g == want2);
  REASON("afsim_regime_classify of the amplitudes after the transient; the paper: %s", what);
}

static void c_g15a(const paper_values *v, paper_claim_result *r) {
  judge_regime(v, r, "f15.regime_g15a_paper", AFSIM_REGIME_PERIODIC, AFSIM_REGIME_PERIODIC, "pulsatory (periodic)");
}
static void c_g15d(const paper_values *v, paper_claim_result *r) {
  judge_regime(v, r, "f15.regime_g3_pe12", AFSIM_REGIME_STEADY, AFSIM_REGIME_STEADY, "stationary");
}

static void c_g3_chimera(const paper_values *v, paper_claim_result *r) {
  NEED(g, "f15.regime_g3_pe11");
  AFSIM("regime of the three-mode model: %s", text_of(v, "f15.regime_g3_pe11"));
  if ((int)g == AFSIM_REGIME_DIVERGED || (int)g == AFSIM_REGIME_STEADY) {
    r->verdict = AFSIM_PAPER_DIFFERS;
    REASON("a chimera needs a bounded, time-dependent state; the three-mode model is %s", text_of(v, "f15.regime_g3_pe11"));
  } else {
    r->verdict = AFSIM_PAPER_NOT_REPRODUCIBLE;
    REASON("time-dependent, but three cosines cannot hold two domains of distinct dynamics: the paper gives no "
           "measure to decide 'chimera' here");
  }
}

static void c_svd_y1(const paper_values *v, paper_claim_result *r) {
  NEED(y, "f16.Y1_pe15_beta3");
  AFSIM("Y_1 = %.4f (raw kymograph, second half)", y);
  verdict(r, y >= 0.99);
  REASON("energy of the first SVD mode >= 0.99");
}

static void c_svd_97(const paper_values *v, paper_claim_result *r) {
  NEED(y, "f16.Y123_pe13_beta1.2");
  NEED(yc, "f16.Y123_centered_pe13_beta1.2");
  AFSIM("Y_1 + Y_2 + Y_3 = %.4f raw, %.4f with the mean removed", y, yc);
  verdict(r, y >= 0.97);
  REASON("first three modes of the raw kymograph hold >= 97 %% of the energy (the mean counts: raw is the paper's A(x,t))");
}

static void c_svd_200(const paper_values *v, paper_claim_result *r) {
  NEED(n, "f16.modes99_centered_pe18_beta1.2");
  NEED(nr, "f16.modes99_pe18_beta1.2");
  AFSIM("modes for 99 %% of the energy: %g (mean removed), %g (raw)", n, nr);
  verdict(r, n >= 50 && n <= 400);
  REASON("the order of 200 modes: 50 to 400 modes for 99 %% of the fluctuation energy");
}

static void c_g3_attractor(const paper_values *v, paper_claim_result *r) {
  judge_regime(v, r, "f17.regime_g3_pe11", AFSIM_REGIME_APERIODIC, AFSIM_REGIME_APERIODIC,
               "folding and stretching, quasi-periodic or aperiodic");
}

/* ---- the table ---- */

const paper_claim_def paper_claims[] = {
    {{"eq13", 1, "Pe_c = (16/3)(1.1 + R) ... this approximate expression fits results from stability analysis over a "
                 "large range of R", "Eq. 13", "max relative deviation from the exact threshold over R in [1, 4] <= 10 %"},
     c_eq13_fit},
    {{"eq13-R0", 1, "Pe_c = 5.87 for R -> 0, from Eqn. 13", "5.87", "Eq. 13 at R = 0 within 0.01 of 5.87"}, c_eq13_r0},
    {{"pec-R0", 1, "with Pe_c = 8(1+alpha)/3 = 8.8/3 ~ 3 for R -> 0 ... completely consistent with the phase diagram",
      "2.93", "exact continuous-k threshold at R -> 0 within 5 % of 8(1+alpha)/3"},
     c_pec_r0},
    {{"kmax", 1, "for alpha = 0.1, the maximum of the sum of the eigenvalues occurs around k_max ~ 1 for Pe ~ 11.7",
      "k_max = 1", "k maximising Tr(J) at Pe = 11.7 within 0.05 of 1"},
     c_kmax},
    {{"kmax-formula", 1, "the maximum value of Tr(J) occurring at k_max^2 = sqrt(3 Pe / (8(1+alpha))) - 1",
      "closed form", "formula within 2e-4 of a scan of Tr(J(k))"},
     c_kmax_formula},
    {{"pe34R", 1, "the best-fit linear boundary, Pe ~ 34 R, between the regime of oscillatory instability and "
                  "stationary instability", "slope 34", "least-squares slope through the origin over the figure's R in [0, 4] within 10 % of 34"},
     c_34R},
    {{"R-stabilises", 1, "the parameter space occupied by the homogeneous steady state is enlarged under increasing R",
      "Pe_c increases with R", "exact Pe_c strictly increasing along R in (0, 4]"},
     c_stable_grows},
    {{"R-oscillatory", 1, "increasing the magnitude of the nonlinear growth term also increases the parameter region "
                          "supporting oscillatory states", "band widens with R",
      "Pe_os - Pe_c increasing along R > 0.2"},
     c_osc_grows},
    {{"slopes", 1, "The slope of the ... boundary ... between the homogeneous steady state and the oscillatory state is "
                   "gentler than that of the boundary between the stationary instability and oscillatory instability",
      "slope_su < slope_os", "least-squares slopes compared"},
     c_slopes},
    {{"sequence", 1, "as the Peclet number increases beyond a critical value, the homogeneous steady state gets "
                     "destabilized, giving way to oscillatory instability. On further increase ... stationary",
      "stable -> oscillatory -> stationary", "classes of the exact boundaries at R = 1"},
     c_sequence},
    {{"hopf-range", 1, "bifurcation diagram, with Pe varying from 11 to 14 ... the transition from homogeneous steady "
                       "states to oscillatory regime", "onset in [11, 14]",
      "onset estimate and exact threshold inside [11, 14]"},
     c_hopf_range},
    {{"hopf-supercritical", 1, "through a supercritical Hopf bifurcation", "supercritical Hopf",
      "complex pair at the threshold; amplitude^2 linear fit onset within 0.3 of it; no oscillating run below it"},
     c_hopf_super},
    {{"fig1b-pulsatory", 1, "(b) Pe = 18 (regular pulsatory state)", "pulsatory", "afsim_classify: pulsatory"}, c_f1b},
    {{"fig1c-chimera", 1, "(c) Pe = 35 (chimera state)", "chimera", "afsim_classify on t in [20, 100]: chimera"}, c_f1c},
    {{"fig1d-chaos", 1, "(d) Pe = 48 (spatiotemporal chaos)", "chaotic", "afsim_classify: chaotic"}, c_f1d},
    {{"trace-beta", 2, "the Trace is actually independent of beta, as (f_A + f_I) = 3/8", "3/8",
      "f_A + f_I = 0.375 to 1e-12 for beta in [0, 3]"},
     c_trace_beta},
    {{"no-osc-beta-lt-1", 2, "When beta is low (beta < 1), no regime of oscillatory instability exists for any value of "
                             "the Peclet number", "none", "no oscillatory point with beta < 1 (R = 0.25, 1, 4)"},
     c_no_osc_low_beta},
    {{"three-phases", 2, "for beta greater than 1, all three dynamical regimes are possible", "three",
      "stable, oscillatory and stationary points with beta > 1 (R = 1, 4)"},
     c_three_phases},
    {{"beta-independence", 2, "the independence of the phase boundary on the asymmetry parameter beta, after beta ~ 1",
      "constant Pe_c", "relative spread of the exact onset over beta in [1.3, 3] <= 1 %"},
     c_beta_indep},
    {{"fig2b-stationary", 2, "(b) beta = 0.5, Pe = 5 (stationary patterns)", "stationary", "afsim_classify: stationary"},
     c_f2b},
    {{"fig2c-pulsatory", 2, "(c) beta = 1.75, Pe = 14 (pulsatory pattern)", "pulsatory", "afsim_classify: pulsatory"},
     c_f2c},
    {{"chimera-beta-gt-1", 2, "the asymmetry parameter beta needs to be larger than 1 to obtain chimeras",
      "chimeras only for beta > 1", "no simulated chimera point with beta <= 1, at least one with beta > 1"},
     c_chimera_beta},
    {{"disp-top", 3, "transition from the stable homogeneous steady state to the oscillatory instability, as Pe "
                     "increases from 9 to 15, for beta = 1.2", "stable -> oscillatory",
      "classes at Pe = 9 and Pe = 15"},
     c_disp_top},
    {{"disp-middle", 3, "transition from the stable homogeneous steady state to stationary instability as beta decreases "
                        "from 1.1 to 0.7 for fixed Pe = 6", "stable -> stationary", "classes at beta = 1.1 and 0.7"},
     c_disp_mid},
    {{"disp-bottom", 3, "transition from oscillatory instability to stationary instability, as Pe increases from 13 to "
                        "20, for beta = 1.2", "oscillatory -> stationary", "classes at Pe = 13 and 20"},
     c_disp_bottom},
    {{"fig4-limit-cycle", 4, "(b) and (c) display regular limit cycle behaviour (Pe = 13, beta = 1.5)", "pulsatory",
      "afsim_classify: pulsatory"},
     c_f4_top},
    {{"fig4-chaotic", 4, "(f) and (g) display a chaotic attractor (Pe = 48, beta = 3)", "chaotic",
      "afsim_classify: chaotic"},
     c_f4_bottom},
    {{"fig5-transient-chimera", 5, "transient Chimera states ... (a) Pe = 27", "chimera (transient)",
      "afsim_classify on t in [20, 100]: chimera"},
     c_f5_pe27},
    {{"fig5-irregular", 5, "to irregular arrhythmic spatiotemporal patterns ... (d) Pe = 48", "chaotic",
      "afsim_classify: chaotic"},
     c_f5_pe48},
    {{"dx-L/512", 5, "we consider L = 150, Delta x = L/512 ... the emergent patterns are qualitatively robust",
      "N = 512 suffices", "Pe = 35 at N = 512 completes with spectral tail <= 1e-6"},
     c_dx512},
    {{"fig6-chimera", 6, "Long-lived two-regime transient chimera state (beta = 1.2, Pe = 13)", "chimera",
      "afsim_classify on the second half: chimera"},
     c_f6},
    {{"fig6-local-mean", 6, "the mean value mu ... showing markedly different values in the distinct spatial domains",
      "distinct mu", "range of mu over the sites >= 0.1"},
     c_f6_mu},
    {{"fig7-transient", 7, "Three-regime transient chimera state (Pe = 32, beta = 3)", "chimera",
      "afsim_classify on t in [0.1 T, 0.6 T]: chimera"},
     c_f7_early},
    {{"fig7-asymptotic", 7, "the asymptotic state of the system is pulsatory", "pulsatory",
      "afsim_classify on the last fifth: pulsatory"},
     c_f7_late},
    {{"fig8-robust", 8, "robust multi-head chimera states (Pe = 21, beta = 2), time from 400 to 1100", "chimera",
      "chimera in each of the four windows"},
     c_f8},
    {{"S-R0.25", 9, "Clearly, S = 0 when R is low (specifically R = 0.25)", "S = 0", "S <= 0.02 at every Pe"}, c_s_r025},
    {{"S-below-15", 9, "a homogeneous steady state till Pe ~ 11 (with S = 0), a regular pulsatory state for Pe ~ 12-15 "
                       "(with S = 0)", "S = 0", "S <= 0.02 for Pe <= 15 at R = 1"},
     c_s_low_pe},
    {{"S-above-15", 9, "chimeras beyond Pe ~ 15 (with 0 < S < 1)", "0 < S < 1",
      "S > 0 at every Pe > 15 and in (0, 1) at >= half of them (R = 1)"},
     c_s_high_pe},
    {{"fig10-merging", 10, "Merging-emerging spatiotemporal dynamics (Pe = 20, R = 1, beta = 1.2)", "merging-emerging",
      "afsim_classify: merging-emerging"},
     c_merge},
    {{"merging-stationary-regime", 10, "These patterns are most predominant in the regime of stationary instability",
      "stationary", "linear class at Pe = 20, beta = 1.2: stationary"},
     c_merge_lsa},
    {{"2d-pulsatory", 11, "Pulsatory spatiotemporal patterns under perturbation at one central site (Pe = 40)",
      "pulsatory", "afsim_classify of the horizontal section: pulsatory"},
     c_f11},
    {{"2d-bands", 12, "the system displays synchronized vertical domains, and splits into multi-clusters along the "
                      "horizontal axis", "bands", "spread of A along y <= 0.2 x that along x"},
     c_f12},
    {{"2d-chimera", 13, "Chimera state in two-dimensional systems ... two distinct domains", "two regimes",
      "temporal std at the two marked points differs by >= 3 x (both runs)"},
     c_f13},
    {{"galerkin-printed", 14, "the evolution equations for the amplitudes A_i, I_i are derived as [Eqs. A4-A9]",
      "printed equations", "printed right-hand sides equal the projection to 1e-8"},
     c_printed},
    {{"galerkin-2mode-captures", 14, "This two-mode truncation captures key qualitative features of the system, "
                                     "including steady states, oscillations", "steady and oscillating",
      "printed model: a steady and a bounded oscillating regime among Pe = 20 ... 68"},
     c_g2_captures},
    {{"galerkin-negative", 14, "unphysical negative concentration values may arise in the reduced model", "A < 0",
      "smallest rebuilt A of the two-mode runs < 0"},
     c_g2_negative},
    {{"galerkin-pulsatory", 15, "(a) Kymograph of Pulsatory patterns of the perturbation (Pe = 27, mode 2 coupling)",
      "periodic", "printed two-mode model at Pe = 27: periodic"},
     c_g15a},
    {{"galerkin-3mode-chimera", 15, "chimera states are observed for Pe = 11, beta = 2, R = 1, alpha = 0.1, L = 25 in "
                                    "the three-mode model", "chimera", "bounded and time-dependent at least"},
     c_g3_chimera},
    {{"galerkin-3mode-stationary", 15, "(d) multi-valued Stationary states for Pe = 12, beta = 2, L = 40 (3 mode "
                                       "truncation)", "steady", "three-mode model at Pe = 12: steady"},
     c_g15d},
    {{"svd-pulsatory", 16, "in regimes of simple pulsatory dynamics (Pe = 15, beta = 3), the first mode dominates "
                           "(Y_1 ~ 1)", "Y_1 ~ 1", "Y_1 >= 0.99"},
     c_svd_y1},
    {{"svd-chimera-97", 16, "for chimera states (Pe = 13, beta = 1.2), the first three modes capture over 97% of the "
                            "energy", "> 97 %", "Y_1 + Y_2 + Y_3 >= 0.97"},
     c_svd_97},
    {{"svd-chaos-200", 16, "for ... spatio-temporal chaos or merging-emerging patterns (Pe = 18, beta = 1.2), up to ~200 "
                           "modes may be required", "~200 modes", "50 to 400 modes for 99 % (mean removed)"},
     c_svd_200},
    {{"galerkin-3mode-attractor", 17, "Phase portraits ... exhibit a mix of regular and complex (folding and "
                                      "stretching) structures, indicating quasi-periodic or aperiodic behavior",
      "aperiodic", "three-mode model at Pe = 11: aperiodic"},
     c_g3_attractor},
};
const size_t paper_nclaims = sizeof paper_claims / sizeof paper_claims[0];
