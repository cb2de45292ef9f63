#!/usr/bin/env bash
# afsim galerkin from the command line: bad input (exit 2, one line, no file), the HDF5
# layout and attributes, --json, figures, --init, --mean, the paper variant, a blow-up
# (exit 1, regime "diverged"), --pde, and the example files' comment commands.
# usage: cli_galerkin.sh AFSIM SRCDIR
set -u
source "$(dirname "$0")/clitest.sh"
cli_setup cli_galerkin "$1" "$2"

# --- bad input: exit 2, one line on stderr naming the problem, no file ---
while IFS='|' read -r args word; do
  out="$TMP/bad.h5"
  # shellcheck disable=SC2086
  "$AFSIM" galerkin $args -o "$out" --png-prefix "$TMP/badfig" >/dev/null 2>"$TMP/err"
  check_refused "$args" $? "$TMP/err" "$out" "$word"
  check "! ls '$TMP'/badfig* >/dev/null 2>&1" "($args left a figure)"
done <<'EOF'
--modes 0|1..64
--modes 65|1..64
--modes -3|1..64
--modes two|not an integer
--set model.Pe=20|--modes M is required
--modes 3 --variant paper|--modes 2
--modes 2 --variant paper --set model.A0=2|A0 = I0 = 1
--modes 2 --variant paper --mean|--mean
--modes 2 --variant printed|projected or paper
--modes 2 --set model.nosuch=1|nosuch
--modes 2 --set nosuch=1|nosuch
--modes 2 --set model.Pe=abc|Pe
--modes 2 --variant paper --set model.stress=saturating|linear stress
--modes 2 --set domain.dim=2|one-dimensional
--modes 2 --init b1=0.1|b1=0.1
--modes 2 --init a3=0.1|a3=0.1
--modes 2 --init a0=0.1|--mean
--modes 2 --init a1=x|a1=x
--modes 2 --transient -1|--transient
--modes 2 --pde-stress cubic|--pde-stress
--modes 2 --frobnicate|--frobnicate
EOF
"$AFSIM" galerkin --modes 2 --png-prefix "$TMP/no/such/dir/fig" >/dev/null 2>"$TMP/err"
check "[ $? -eq 2 ] && grep -q png-prefix '$TMP/err'"
"$AFSIM" galerkin --modes 2 --set time.T=1 -o "$TMP/no/such/dir/x.h5" >/dev/null 2>"$TMP/err"
check "[ $? -eq 2 ]" "(unwritable output: exit $?)"
check "[ \$(wc -l < '$TMP/err') -eq 1 ]" "($(cat "$TMP/err"))"
"$AFSIM" galerkin --help > "$TMP/help"
check "[ $? -eq 0 ] && grep -q -- '--variant' '$TMP/help' && grep -q -- '--mean' '$TMP/help'"
"$AFSIM" --help | grep -q galerkin
check "[ $? -eq 0 ]" "(galerkin is not listed in afsim --help)"

# --- a run: layout, attributes, JSON, figures (three modes: the attractor too) ---
"$AFSIM" galerkin --modes 3 --set model.Pe=11 --set model.beta=2 --set domain.L=25 --set time.T=20 \
  --set output.every=0.5 --init a1=0.01,i2=-0.002 -o "$TMP/a.h5" --png-prefix "$TMP/a" --json > "$TMP/a.json"
check "[ $? -eq 0 ] && [ -e '$TMP/a.h5' ] && [ ! -e '$TMP/a.h5.part' ]"
for d in t:41,1 a:41,3 i:41,3 eps:41,3 k:3 linear_eigenvalues:6,2; do
  name=${d%%:*} dims=${d#*:}
  check "h5dump -H -d /$name '$TMP/a.h5' | grep -q '( ${dims/,/, } )'" "(/$name is not [$dims])"
done
check "[ \"\$(attr '$TMP/a.h5' status)\" = complete ]"
check "[ \"\$(attr '$TMP/a.h5' galerkin.variant)\" = projected ]"
check "[ \"\$(attr '$TMP/a.h5' galerkin.init)\" = 'a1=0.01,i2=-0.002' ]" "($(attr "$TMP/a.h5" galerkin.init))"
check "h5dump -a model.Pe '$TMP/a.h5' | grep -q '(0): 11$' && h5dump -a domain.L '$TMP/a.h5' | grep -q '(0): 25$'"
check "[ -n \"\$(attr '$TMP/a.h5' regime)\" ] && [ -n \"\$(attr '$TMP/a.h5' steps)\" ]"
check "h5dump -d /a -s 0,0 -c 1,3 '$TMP/a.h5' | grep -q '0.01, 0, 0'" "(the first row is not the initial data)"
check "h5dump -d /i -s 0,0 -c 1,3 '$TMP/a.h5' | grep -q '0, -0.002, 0'"
for key in '"linear_eigenvalues": \[\[' '"final": {"t": 20' '"steps": [1-9]' '"regime": {"regime": "' \
           '"status": "complete"' '"k": \[0.2513'; do
  check "grep -q '$key' '$TMP/a.json'" "(JSON lacks $key: $(head -c 300 "$TMP/a.json"))"
done
# 2M pairs [re, im]: six for three modes
check "[ \$(sed 's/.*\"linear_eigenvalues\": \[\(.*\)\], \"final\".*/\1/' '$TMP/a.json' | grep -o '\[' | wc -l) -eq 6 ]"
for f in timeseries phase kymograph attractor; do
  check "is_png '$TMP/a_$f.png'" "($f figure)"
done
# the eigenvalues of mode 1 are those of the paper's Jacobian at k = 2 pi / 25 (afsim lsa is
# tested against Eq. 10; here: the first is a stable complex pair -0.3169 +- 0.3657 i)
check "grep -q '\"linear_eigenvalues\": \[\[-0.31689' '$TMP/a.json'" "($(grep -o '"linear_eigenvalues": [^]]*' "$TMP/a.json"))"

# two modes: no attractor figure; output.file set in the config is used without -o
"$AFSIM" galerkin --modes 2 --set time.T=5 --set output.file="$TMP/b.h5" --png-prefix "$TMP/b" --quiet
check "[ $? -eq 0 ] && [ -e '$TMP/b.h5' ] && is_png '$TMP/b_phase.png' && [ ! -e '$TMP/b_attractor.png' ]"
# no -o and no output.file: no file
(cd "$TMP" && "$AFSIM" galerkin --modes 1 --set time.T=5 --quiet && [ ! -e run.h5 ])
check "[ $? -eq 0 ]" "(a run without -o wrote a file)"

# --- --mean: /a0, a0 in JSON; the paper variant ---
"$AFSIM" galerkin --modes 2 --mean --init a1=0.01,a0=-0.1 --set time.T=10 -o "$TMP/m.h5" --json > "$TMP/m.json"
check "[ $? -eq 0 ] && h5dump -H -d /a0 '$TMP/m.h5' | grep -q '( 21, 1 )'"
check "h5dump -d /a0 -s 0,0 -c 1,1 '$TMP/m.h5' | grep -q -- '-0.1'"
check "grep -q '\"mean\": true' '$TMP/m.json' && grep -q '\"a0\": -[0-9]' '$TMP/m.json'" "($(cat "$TMP/m.json"))"
"$AFSIM" galerkin --modes 2 --variant paper --set model.Pe=20 --set model.beta=1.75 --set domain.L=50 \
  --set time.T=200 --json > "$TMP/p.json"
check "[ $? -eq 0 ] && grep -q '\"variant\": \"paper\"' '$TMP/p.json' && grep -q '\"regime\": {\"regime\": \"steady\"' '$TMP/p.json'" \
  "($(head -c 400 "$TMP/p.json"))"

# the saturating stress to second order (projected variant): runs, and says so
"$AFSIM" galerkin --modes 3 --set model.stress=saturating --set time.T=5 --json > "$TMP/s.json"
check "[ $? -eq 0 ] && grep -q '\"stress\": \"saturating, second order\"' '$TMP/s.json'"

# --- a blow-up of the truncation: exit 1, one line, regime diverged, file closed as failed ---
"$AFSIM" galerkin --modes 2 --set model.Pe=40 --set model.beta=1.75 --set domain.L=50 --set time.T=200 \
  -o "$TMP/d.h5" --png-prefix "$TMP/d" --json > "$TMP/d.json" 2>"$TMP/err"
check "[ $? -eq 1 ]" "(blow-up: exit $?)"
check "[ \$(wc -l < '$TMP/err') -eq 1 ]" "($(cat "$TMP/err"))"
check "grep -q '\"regime\": {\"regime\": \"diverged\"' '$TMP/d.json' && grep -q '\"status\": \"failed: ' '$TMP/d.json'"
check "attr '$TMP/d.h5' status | grep -q '^failed: ' && [ \"\$(attr '$TMP/d.h5' regime)\" = diverged ]"
check "is_png '$TMP/d_timeseries.png'" "(no figure of the blown-up run)"

# --- SIGINT: the run stops cleanly, exit 130, the file is closed as interrupted ---
signal_after 1 INT "$AFSIM" galerkin --modes 64 --mean --set model.Pe=11 --set model.beta=2 --set domain.L=25 \
  --set time.T=1e6 -o "$TMP/int.h5" --quiet 2>"$TMP/err"
check "[ $rc -eq 130 ]" "(SIGINT: exit $rc)"
check "[ -e '$TMP/int.h5' ] && [ \"\$(attr '$TMP/int.h5' status)\" = interrupted ]"
check "grep -q interrupted '$TMP/err'"

# --- --pde: the full PDE from the same data ---
"$AFSIM" galerkin --modes 3 --set model.Pe=11 --set model.beta=2 --set domain.L=25 --set domain.N=64 \
  --set time.T=10 --pde -o "$TMP/c.h5" --json > "$TMP/c.json"
check "[ $? -eq 0 ] && grep -q '\"pde\": {\"status\": \"complete\", \"N\": 64, \"stress\": \"linear\"' '$TMP/c.json'" \
  "($(grep -o '"pde": .*' "$TMP/c.json"))"
check "h5dump -H -d /pde/a '$TMP/c.h5' | grep -q '( 21, 3 )' && [ \"\$(attr '$TMP/c.h5' pde.stress)\" = linear ]"
# small data: the truncation and the PDE agree closely over t <= 10 (A_1 = 0.01 decays)
diff=$(grep -o '"max_rel_diff": [^,]*' "$TMP/c.json" | sed 's/.*: //')
check "awk 'BEGIN { exit !($diff < 1e-3) }'" "(max_rel_diff $diff)"

# --- the commands in the example files' comments run as written (short) ---
for ini in fig14 fig15 fig17; do
  cmd=$(grep -m1 '^#   afsim galerkin' "$SRC/examples/$ini.ini" | sed 's/^#   afsim galerkin //')
  check "[ -n '$cmd' ]" "($ini.ini has no afsim galerkin command)"
  # shellcheck disable=SC2086
  (cd "$TMP" && "$AFSIM" galerkin ${cmd//examples\//$SRC/examples/} --set time.T=2 --quiet > /dev/null 2>&1)
  rc=$?
  check "[ $rc -eq 0 ] || [ $rc -eq 1 ]" "($ini.ini command: exit $rc)"
done

echo "cli_galerkin: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
