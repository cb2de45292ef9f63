#!/usr/bin/env bash
# afsim paper --quick: the whole report at reduced T (the run the browser test then loads),
# claims.json's form, every image there, the cache (a second call reuses every run), bad input
# (exit 2, nothing written), and one failing figure (exit 1, the others drawn, the failure
# and its message in the report).
# usage: paper_quick.sh AFSIM SRCDIR OUTDIR
AFSIM=$1
SRC=$2
OUT=$3
. "$SRC/tests/clitest.sh"
PY=/usr/bin/python3
rm -rf "$OUT" "$OUT.fail"
mkdir -p "$(dirname "$OUT")"

# --- bad input: exit 2, nothing written ---
"$AFSIM" paper -o "$OUT" --only 99 --quiet > /dev/null 2> "$OUT.err"
check "[ $? -eq 2 ] && [ ! -e '$OUT' ]" "(--only 99: $(cat "$OUT.err"))"
check "grep -q 'no figure' '$OUT.err'"
"$AFSIM" paper -o "$OUT" --jobs 0 --quiet > /dev/null 2>&1
check "[ $? -eq 2 ] && [ ! -e '$OUT' ]" "(--jobs 0)"
"$AFSIM" paper --bogus > /dev/null 2>&1
check "[ $? -eq 2 ]" "(unknown option)"

# --- the quick report ---
t0=$(date +%s.%N)
"$AFSIM" paper --quick -o "$OUT" --jobs 2 > "$OUT.log" 2>&1
rc=$?
t1=$(date +%s.%N)
check "[ $rc -eq 0 ]" "(afsim paper --quick exit $rc: $(tail -3 "$OUT.log"))"
echo "paper --quick: $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s; $(head -1 "$OUT.log")"
check "[ -s '$OUT/index.html' ] && [ -s '$OUT/claims.json' ]"
# claims.json: a list of >= 30 objects with the keys of the issue, verdicts from the three words
"$PY" - "$OUT" "$SRC" <<'PYEOF'
import json, os, re, sys
d = sys.argv[1]
claims = json.load(open(os.path.join(d, "claims.json")))
keys = {"id", "figure", "statement", "paper", "afsim", "criterion", "verdict", "reason"}
bad = [c.get("id") for c in claims if not keys <= set(c) or c["verdict"] not in ("reproduced", "differs", "not reproducible")]
assert len(claims) >= 30, len(claims)
assert not bad, bad
assert len({c["id"] for c in claims}) == len(claims), "duplicate ids"
assert all(c.get("quick") is True for c in claims)
assert all(1 <= c["figure"] <= 17 and c["afsim"] and c["reason"] for c in claims)
html = open(os.path.join(d, "index.html")).read()
# every figure of the paper, in the source's order, with its label; quick marked on every figure
labels = ["Pe_R", "Pe_beta", "dispersion", "attractors", "pe_increasing", "2regime", "3_regime_chimera",
          "robust_chimera", "incoherence", "merge", "2d_pulsatory", "band", "2d_chimera_kymo", "merge11", "merge0",
          "merge1", "merge28"]
for n, lab in enumerate(labels, 1):
    m = re.search(r'<section id="fig%d"><h2>Figure %d \(<code>%s</code>\)[^\n]*QUICK' % (n, n, lab), html)
    assert m, "figure %d (%s) missing or not marked quick" % (n, lab)
assert "Failed:" not in html, "a figure failed in the quick run"
imgs = re.findall(r'<img src="([^"]+)" alt="([^"]*)"', html)
assert len(imgs) >= 60, len(imgs)
for src, alt in imgs:
    p = os.path.join(d, src)
    assert os.path.getsize(p) > 1000 and open(p, "rb").read(4) == b"\x89PNG", src
    assert alt.strip(), src
    assert "_quick" in src, src
assert "<script" not in html and "http://" not in html and "https://" not in html
# the claims table comes first, after the contents
assert html.index('id="claims"') < html.index('id="fig1"')
# every claim's criterion is written down in docs/paper.md
doc = open(os.path.join(sys.argv[2], "docs", "paper.md")).read()
missing = [c["id"] for c in claims if "| `%s` |" % c["id"] not in doc]
assert not missing, "claims not in docs/paper.md: %s" % missing
# CPU totals and the quiet-machine estimate: every job's CPU counted; the replayed schedule on
# the --jobs cores lasts at least the longest job and at least the total over the cores, and at
# most the total over the cores plus the longest chain (a run and its figure)
m = re.search(r'id="cpu-total">Every job of this report \(runs and drawing, each counted once\): ([0-9.]+) CPU s, '
              r'the longest ([0-9.]+) s; computed by this call: ([0-9.]+) CPU s in ([0-9.]+) s wall\. On (\d+) idle '
              r'cores[^.]* takes ([0-9.]+) s', html)
assert m, "no CPU totals in index.html"
total, longest, call, wall, cores, est = (float(x) for x in m.groups())
assert total > 10 and 0 < longest <= total and call > 0 and cores == 2, m.groups()
assert max(longest, total / cores) - 1 <= est <= total / cores + 2 * longest + 1, m.groups()  # Graham
# every simulation's row names the lowest I of its samples, every sweep's row the lowest over its
# runs and how many went below -1e-6 (consistent with each other; --quick: the fixed grid's doing)
sweeps = re.findall(r'N = 512 \(fixed\) per run; lowest I in the samples (-?[0-9.e+-]+), (\d+) run\(s\) below -1e-6'
                    r'( \(the fixed grid of --quick does not resolve them\))?', html)
assert len(sweeps) >= 2, sweeps
assert all((float(v) < -1e-6) == (int(k) > 0) == bool(why) for v, k, why in sweeps), sweeps
assert len(re.findall(r'\(fixed\); spectral tail [^;<]*; lowest I in the samples -?[0-9]', html)) >= 16
print("claims", len(claims), "images", len(imgs), "CPU", total, "estimate on 2 cores", est)
PYEOF
check "[ $? -eq 0 ]" "(claims.json / index.html checks)"

# --- the cache: a second call reuses every run and figure, in seconds ---
t0=$(date +%s.%N)
"$AFSIM" paper --quick -o "$OUT" --jobs 2 > "$OUT.log2" 2>&1
rc=$?
t1=$(date +%s.%N)
dt=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
runs=$(sed -n 's/.* \([0-9]*\) runs (\([0-9]*\) cached.*/\1 \2/p' "$OUT.log2")
check "[ $rc -eq 0 ]" "(second call exit $rc)"
check "[ -n '$runs' ] && [ \$(echo $runs | cut -d' ' -f1) = \$(echo $runs | cut -d' ' -f2) ]" "(second call: runs/cached $runs)"
check "awk 'BEGIN { exit !($dt < 10) }'" "(second call took $dt s)"
echo "second call: $dt s ($runs runs/cached)"
# --force recomputes (one cheap figure)
"$AFSIM" paper --quick -o "$OUT" --only dispersion --force > "$OUT.log3" 2>&1
check "[ $? -eq 0 ] && grep -q '1 figures (0 failed)' '$OUT.log3'" "($(cat "$OUT.log3"))"
# the whole report again (all cached), for the failure test below and the browser test
"$AFSIM" paper --quick -o "$OUT" --jobs 2 > "$OUT.log4" 2>&1
check "[ $? -eq 0 ] && grep -q '17 figures (0 failed)' '$OUT.log4'" "($(cat "$OUT.log4"))"

# --- one failing figure: a damaged cached run fails Fig. 6, Fig. 3 is still drawn, exit 1 ---
cp -r "$OUT" "$OUT.fail"
h=$(sed -n 's/.*<td>b12pe13<\/td>.*<code>cache\/\([0-9a-f]*\)<\/code>.*/\1/p' "$OUT.fail/index.html" | head -1)
check "[ -n '$h' ] && [ -e '$OUT.fail/cache/$h.h5' ]" "(cache file of run b12pe13 not found)"
echo "not an HDF5 file" > "$OUT.fail/cache/$h.h5"
rm -f "$OUT.fail"/cache/fig-*.meta
"$AFSIM" paper --quick -o "$OUT.fail" --only 3,6 > "$OUT.fail.log" 2>&1
rc=$?
check "[ $rc -eq 1 ]" "(failing figure: exit $rc)"
"$PY" - "$OUT.fail" <<'PYEOF'
import json, os, re, sys
d = sys.argv[1]
html = open(os.path.join(d, "index.html")).read()
f6 = html[html.index('<section id="fig6">'):]
assert "Failed:" in f6[:f6.index("</section>")] and "b12pe13" in f6[:f6.index("</section>")]
f3 = html[html.index('<section id="fig3">'):html.index('<section id="fig6">')]
assert "Failed:" not in f3 and "<img" in f3
claims = json.load(open(os.path.join(d, "claims.json")))
assert {c["figure"] for c in claims} == {3, 6}
assert all(c["verdict"] == "not reproducible" and "failed" in c["reason"] for c in claims if c["figure"] == 6)
assert any(c["verdict"] == "reproduced" for c in claims if c["figure"] == 3)
PYEOF
check "[ $? -eq 0 ]" "(failing figure report)"
rm -rf "$OUT.fail"

echo "paper_quick: $pass passed, $fail failed"
[ $fail -eq 0 ]
