#!/usr/bin/env bash
# afsim run from the command line: bad input, determinism, resume, blow-up, signals.
# usage: cli_run.sh AFSIM SRCDIR
set -u
source "$(dirname "$0")/clitest.sh"
cli_setup cli_run "$1" "$2"

SMALL="--set domain.N=64 --set domain.L=20 --set time.T=4 --set output.every=0.5 --quiet"

# --- bad input: exit 2, one line naming the key, no file ---
for spec in "model.alpha=0" "model.alpha=-1" "domain.L=0" "domain.N=7" "domain.N=6" "time.T=-1" "time.dt=0" \
            "time.rtol=0" "output.every=0" "init.amp=-1" "model.Pe=nan" "model.Pe=inf" "model.nope=1" \
            "nosuch.key=1" "domain.N=abc" "time.scheme=euler"; do
  check_run_refused "$spec" $SMALL
done
"$AFSIM" run "$TMP/missing.ini" -o "$TMP/m.h5" 2>"$TMP/err"; check "[ $? -eq 2 ] && grep -q missing.ini '$TMP/err'"
printf '[model]\nPe = 18\nfoo = 1\n' > "$TMP/bad.ini"
"$AFSIM" run "$TMP/bad.ini" -o "$TMP/m.h5" 2>"$TMP/err"; check "[ $? -eq 2 ] && grep -q 'bad.ini:3' '$TMP/err'" "($(cat "$TMP/err"))"
"$AFSIM" run $SMALL -o "$TMP/no/such/dir/x.h5" 2>"$TMP/err"; check "[ $? -eq 2 ]" "(unwritable output)"
check "[ ! -e '$TMP/no' ]"
"$AFSIM" run $SMALL --png "$TMP/x.gif" -o "$TMP/x.h5" 2>/dev/null; check "[ $? -eq 2 ] && [ ! -e '$TMP/x.h5' ]"

# --- help and version ---
"$AFSIM" --help | grep -q "imex-euler"; check "[ $? -eq 0 ]"
"$AFSIM" run --help | grep -q -- "--resume"; check "[ $? -eq 0 ]"
"$AFSIM" --version | grep -q "afsim [0-9]"; check "[ $? -eq 0 ]"
# --build-info: the --version line, then whether MPI is built in, as the binary's libraries say
"$AFSIM" --build-info > "$TMP/info"
check "[ $? -eq 0 ] && [ \"\$(head -1 '$TMP/info')\" = \"\$('$AFSIM' --version)\" ]" "($(cat "$TMP/info"))"
mpi_linked=no
ldd "$AFSIM" | grep -q 'libmpi' && mpi_linked=yes
check "grep -qx 'mpi: $mpi_linked' '$TMP/info'" "(ldd says MPI $mpi_linked: $(cat "$TMP/info"))"

# --- a run: file layout, attributes, JSON ---
"$AFSIM" run $SMALL -o "$TMP/a.h5" --json > "$TMP/a.json"
check "[ $? -eq 0 ] && [ -e '$TMP/a.h5' ] && [ ! -e '$TMP/a.h5.part' ]"
check "grep -q '\"status\": \"complete\"' '$TMP/a.json'"
for key in t_end steps rejected rhs_evals wall_s A_min A_max I_mass_drift output; do
  check "grep -q '\"$key\"' '$TMP/a.json'" "(JSON lacks $key)"
done
check "[ \"\$(attr '$TMP/a.h5' status)\" = complete ]"
check "h5dump -a model.Pe '$TMP/a.h5' | grep -q 18"
check "h5dump -a afsim_version '$TMP/a.h5' | grep -q '[0-9]\\.[0-9]'"
check "h5dump -a config '$TMP/a.h5' | grep -q 'scheme = adaptive'"
check "h5dump -H '$TMP/a.h5' | grep -q 'DATASET \"A\"'"
check "h5dump -d /t '$TMP/a.h5' | grep -q '( 9 )'" "(9 samples expected)"

# --- init.type = file: start from the last sample, or from the sample at init.time ---
row() { h5dump -d /A -s "$2,0" -c "1,64" "$1" | sed -n '/DATA {/,/}/p' | sed 's/([0-9, ]*)://' ; }
"$AFSIM" run $SMALL --set init.type=file --set init.file="$TMP/a.h5" -o "$TMP/c.h5"
check "[ $? -eq 0 ] && [ \"\$(row '$TMP/a.h5' 8)\" = \"\$(row '$TMP/c.h5' 0)\" ]" "(init from file: last sample)"
"$AFSIM" run $SMALL --set init.type=file --set init.file="$TMP/a.h5" --set init.time=2 -o "$TMP/c2.h5"
check "[ $? -eq 0 ] && [ \"\$(row '$TMP/a.h5' 4)\" = \"\$(row '$TMP/c2.h5' 0)\" ]" "(init from file at t = 2)"
"$AFSIM" run $SMALL --set init.type=file --set init.file="$TMP/a.h5" --set init.time=2.1 -o "$TMP/c3.h5" 2>/dev/null
check "[ $? -eq 2 ] && [ ! -e '$TMP/c3.h5' ]" "(init.time with no sample)"

# --- determinism: the same configuration gives identical datasets ---
"$AFSIM" run $SMALL -o "$TMP/b.h5"
check "h5same '$TMP/a.h5' '$TMP/b.h5' /A && h5same '$TMP/a.h5' '$TMP/b.h5' /I && h5same '$TMP/a.h5' '$TMP/b.h5' /t"

# --- resume equals one uninterrupted run, bit for bit, for fixed-step schemes ---
for scheme in imex-euler etdrk4; do
  dt=1e-3; [ $scheme = etdrk4 ] && dt=1e-2
  check_resume $scheme 2 4 --set domain.N=64 --set domain.L=20 --set output.every=0.5 --set time.scheme=$scheme \
    --set time.dt=$dt --quiet
done
# resume may not change the model
"$AFSIM" run --resume "$TMP/part_etdrk4.h5" --set time.T=5 --set model.Pe=20 --quiet 2>"$TMP/err"
check "[ $? -eq 2 ] && grep -q 'model.Pe' '$TMP/err'"

# --- blow-up: exit 1, readable file, every stored sample finite, status failed ---
"$AFSIM" run --set model.Pe=48 --set domain.N=256 --set time.scheme=imex-euler --set time.dt=1e-3 \
  --set time.T=200 --quiet -o "$TMP/blow.h5" 2>"$TMP/err"
check_blowup blow-up $? "$TMP/blow.h5"
check "[ -e '$TMP/blow.h5' ] && [ ! -e '$TMP/blow.h5.part' ]"
check "grep -q 't = ' '$TMP/err' && grep -qi 'dt' '$TMP/err'" "($(cat "$TMP/err"))"
check "h5dump -d /t '$TMP/blow.h5' | grep -q 'DATASPACE'"

# --- SIGINT: the file is closed with status interrupted, exit 130; then resumable ---
LONG="--set domain.N=64 --set domain.L=20 --set time.T=100000 --quiet"
signal_after 2 INT "$AFSIM" run $LONG -o "$TMP/int.h5"
check "[ $rc -eq 130 ]" "(SIGINT exit $rc)"
check "[ -e '$TMP/int.h5' ] && [ \"\$(attr '$TMP/int.h5' status)\" = interrupted ]"
signal_after 2 TERM "$AFSIM" run $LONG -o "$TMP/term.h5"
check "[ $rc -eq 143 ]" "(SIGTERM exit $rc)"

# --- kill -9: samples survive under the temporary name, and --resume continues them ---
signal_after 4 KILL "$AFSIM" run $LONG --set output.every=0.01 --force -o "$TMP/k.h5"
check "[ ! -e '$TMP/k.h5' ] && [ -e '$TMP/k.h5.part' ]"
signal_after 1 INT "$AFSIM" run --resume "$TMP/k.h5" --set time.T=100000 --quiet --force 2>"$TMP/err"
check "[ $rc -eq 130 ] && [ -e '$TMP/k.h5' ] && [ ! -e '$TMP/k.h5.part' ]" "(resume of a killed run: $(cat "$TMP/err"))"
check "[ \"\$(attr '$TMP/k.h5' status)\" = interrupted ]"
check "h5dump -d /t '$TMP/k.h5' | grep -q 'DATASPACE'"
# continue the interrupted run to a T just past it: the sampling grid is intact (one sample
# per output.every from t = 0, none lost or repeated at either restart)
nt=$(h5dump -H -d /t "$TMP/k.h5" | sed -n 's/.*SIMPLE { ( \([0-9]*\) ).*/\1/p' | head -1)
T2=$(( (nt + 300) / 100 ))
"$AFSIM" run --resume "$TMP/k.h5" --set time.T=$T2 --quiet 2>"$TMP/err"
check "[ $? -eq 0 ] && [ \"\$(attr '$TMP/k.h5' status)\" = complete ]" "($(cat "$TMP/err"))"
nt2=$(h5dump -H -d /t "$TMP/k.h5" | sed -n 's/.*SIMPLE { ( \([0-9]*\) ).*/\1/p' | head -1)
check "[ '$nt2' = $((T2 * 100 + 1)) ]" "(samples after two restarts: $nt2, expected $((T2 * 100 + 1)))"
check "h5dump -d /t -s $((T2 * 100)) -c 1 '$TMP/k.h5' | grep -q '): $T2\$'" "(last sample time)"

# --- demo config and kymograph figure ---
"$AFSIM" run "$SRC/examples/fig1b_pulsatory.ini" --set time.T=10 -o "$TMP/f.h5" --png "$TMP/f.png" --quiet
check "[ $? -eq 0 ] && [ -s '$TMP/f.png' ] && head -c 4 '$TMP/f.png' | grep -q PNG"

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
