#!/usr/bin/env bash
# afsim sweep from the command line: bad specifications, the same table serially, with 2 jobs
# and under mpirun -np 2, kill -9 / SIGINT and resume without repeating finished runs, a
# blowing-up run recorded as failed, figures and kept run files.
# usage: cli_sweep.sh AFSIM SRCDIR
set -u
source "$(dirname "$0")/clitest.sh"
cli_setup cli_sweep "$1" "$2"
json() { sed -n "s/.*\"$2\": \([^,}]*\).*/\1/p" "$1"; }
# the runs table without its wall and CPU times (the columns that differ between executions)
table() {
  awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "wall_s") w = i; if ($i == "cpu_s") c = i } }
                    { $w = ""; $c = ""; print }' "$1"
}
records() { if [ -e "$1" ]; then echo $(( $(wc -l < "$1") - 1 )); else echo 0; fi; }

# Six runs of about 0.3 s each: Pe from homogeneous to pulsatory and beyond, incoherence and classification.
TINY="--set domain.N=64 --set domain.L=20 --set time.T=100 --set output.every=0.5 --quiet"
SIX="$TINY --vary model.Pe=10,14,18 --vary R=0.25,1 --analyze incoherence,classify"

# --- bad specifications: exit 2 before any run, one line naming the problem, no file ---
i=0
while IFS='|' read -r args word; do
  i=$((i + 1))
  out="$TMP/bad$i.h5"
  eval "\"$AFSIM\" sweep $TINY $args -o '$out'" >/dev/null 2>"$TMP/err"
  check_refused "bad spec $i '$args'" $? "$TMP/err" "$out" "$word"
  check "[ ! -e '$out.journal' ]" "(bad spec $i left a journal)"
done <<'EOF'
--vary model.nokey=1,2|nokey
--vary Pe=|empty
--vary Pe=1,,2|empty
--vary Pe:10:20:0|count
--vary Pe:10:20|count
--vary Pe=10,20 --vary model.Pe=30|twice
--set Pe=12 --vary Pe=10,20|conflicts
--vary Pe=10,20 --seeds 3|init.type
--vary init.amp=0.01,-1|init.amp
--vary Pe=10 --analyze classify,chaos|chaos
--vary Pe=10 --seeds 0|seeds
--vary Pe=10 --jobs 0|jobs
--vary Pe=10 --transient 99 --analyze classify|samples
--vary Pe=10,20 --png-prefix x --plot nosuch|nosuch
--vary Pe=10,20 --frobnicate|frobnicate
EOF
"$AFSIM" sweep $TINY --vary Pe=10,20 -o "$TMP/no/such/dir/s.h5" 2>"$TMP/err"
check "[ $? -eq 2 ] && [ ! -e '$TMP/no' ]" "(unwritable output: $(cat "$TMP/err"))"
"$AFSIM" sweep --help | grep -q -- "--vary KEY:start:stop:count"; check "[ $? -eq 0 ]"
"$AFSIM" --help | grep -q "sweep"; check "[ $? -eq 0 ]"

# --- serially, with 2 jobs, under mpirun -np 2: the same table ---
"$AFSIM" sweep $SIX --jobs 1 -o "$TMP/s1.h5" --csv "$TMP/s1.csv" --points-csv "$TMP/p1.csv" --json > "$TMP/s1.json"
check "[ $? -eq 0 ] && [ -e '$TMP/s1.h5' ] && [ -e '$TMP/s1.h5.journal' ]" "(serial sweep)"
check "[ \"\$(json '$TMP/s1.json' runs_total)\" = 6 ] && [ \"\$(json '$TMP/s1.json' runs_executed)\" = 6 ]"
check "[ \$(wc -l < '$TMP/s1.csv') -eq 7 ] && [ \$(wc -l < '$TMP/p1.csv') -eq 7 ]"
check "head -1 '$TMP/s1.csv' | grep -q '^run,model.Pe,model.R,seed,status,wall_s,.*,S,.*,class,.*,message$'"
# every run complete, Pe = 10, R = 1 is homogeneous (class 0) with S = 0 (linearly stable: Pe_c > 10 at R = 1)
check "[ \$(awk -F, 'NR > 1 && \$5 != 0' '$TMP/s1.csv' | wc -l) -eq 0 ]" "(a run failed)"
check "awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[\$i] = i } NR == 3 { exit !(\$c[\"class\"] == 0 && \$c[\"S\"] == 0) }' '$TMP/s1.csv'"
check "h5dump -H '$TMP/s1.h5' | grep -q 'DATASET \"table\"'"
check "h5dump -d /runs/columns '$TMP/s1.h5' | grep -q '\"S\"'"
check "h5dump -a command '$TMP/s1.h5' | grep -q 'sweep'"

"$AFSIM" sweep $SIX --jobs 2 -o "$TMP/s2.h5" --csv "$TMP/s2.csv" --json > "$TMP/s2.json"
check "[ $? -eq 0 ] && [ \"\$(json '$TMP/s2.json' jobs)\" = 2 ]" "(2 jobs)"
check "[ \"\$(table '$TMP/s1.csv')\" = \"\$(table '$TMP/s2.csv')\" ]" "(2 jobs give another table)"
check "h5same '$TMP/s1.h5' '$TMP/s2.h5' /runs/message" "(messages differ)"

if have_mpi "the sweep under mpirun -np 2 (the same table; bad input refused)"; then
  $MPIRUN "$AFSIM" sweep $SIX -o "$TMP/m.h5" --csv "$TMP/m.csv" --json > "$TMP/m.json" 2>"$TMP/m.err"
  check "[ $? -eq 0 ] && [ \"\$(json '$TMP/m.json' ranks)\" = 2 ]" "(mpirun -np 2: $(cat "$TMP/m.err"))"
  check "[ \$(grep -c runs_total '$TMP/m.json') -eq 1 ]" "(only rank 0 reports)"
  check "[ \"\$(table '$TMP/s1.csv')\" = \"\$(table '$TMP/m.csv')\" ]" "(mpirun -np 2 gives another table)"
  check "h5same '$TMP/s1.h5' '$TMP/m.h5' /points/columns"
  # bad input under MPI: exit 2, nothing written
  $MPIRUN "$AFSIM" sweep $TINY --vary Pe= -o "$TMP/mb.h5" >/dev/null 2>&1
  check "[ $? -ne 0 ] && [ ! -e '$TMP/mb.h5.journal' ]" "(bad spec under mpirun)"
fi

# --- kill -9 after some runs, then the same command: the same table, finished runs not repeated ---
"$AFSIM" sweep $SIX --jobs 1 -o "$TMP/k.h5" --csv "$TMP/k.csv" --json > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 300); do [ "$(records "$TMP/k.h5.journal")" -ge 2 ] && break; sleep 0.02; done
# while it runs, a second sweep on the same journal is refused
"$AFSIM" sweep $SIX --jobs 1 -o "$TMP/k.h5" > /dev/null 2>"$TMP/err"
rc=$?
kill -9 $pid 2>/dev/null
{ wait $pid; } 2>/dev/null
check "[ $rc -eq 2 ] && grep -q 'in use' '$TMP/err'" "(second sweep on a busy journal: exit $rc, $(cat "$TMP/err"))"
done_before=$(records "$TMP/k.h5.journal")
check "[ $done_before -ge 2 ] && [ $done_before -lt 6 ]" "(killed after $done_before runs)"
check "[ ! -e '$TMP/k.h5' ]" "(a killed sweep wrote its results file)"
"$AFSIM" sweep $SIX --jobs 1 -o "$TMP/k.h5" --csv "$TMP/k.csv" --json > "$TMP/k.json"
check "[ $? -eq 0 ]" "(resumed sweep)"
check "[ \"\$(json '$TMP/k.json' runs_in_journal)\" = $done_before ]" "($(cat "$TMP/k.json"))"
check "[ \"\$(json '$TMP/k.json' runs_executed)\" = $((6 - done_before)) ]" "(finished runs repeated: $(cat "$TMP/k.json"))"
check "[ \$(records '$TMP/k.h5.journal') -eq 6 ]"
check "[ \"\$(table '$TMP/s1.csv')\" = \"\$(table '$TMP/k.csv')\" ]" "(resumed table differs)"
# once complete, the same command runs nothing and rewrites the same table
"$AFSIM" sweep $SIX -o "$TMP/k.h5" --csv "$TMP/k2.csv" --json > "$TMP/k2.json"
check "[ \"\$(json '$TMP/k2.json' runs_executed)\" = 0 ] && cmp -s '$TMP/k.csv' '$TMP/k2.csv'"
# another sweep with the same output refuses the journal; --fresh starts over
"$AFSIM" sweep $TINY --vary Pe=10,20 -o "$TMP/k.h5" 2>"$TMP/err"
check "[ $? -eq 2 ] && grep -q 'another sweep' '$TMP/err'" "($(cat "$TMP/err"))"
"$AFSIM" sweep $TINY --vary Pe=10,20 -o "$TMP/k.h5" --fresh --json > "$TMP/k3.json"
check "[ $? -eq 0 ] && [ \"\$(json '$TMP/k3.json' runs_executed)\" = 2 ]"

# --- SIGINT: exit 130, the journal keeps the finished runs, the rerun completes ---
"$AFSIM" sweep $SIX --jobs 1 -o "$TMP/i.h5" --csv "$TMP/i.csv" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 300); do [ "$(records "$TMP/i.h5.journal")" -ge 1 ] && break; sleep 0.02; done
kill -INT $pid
wait $pid
rc=$?
n_int=$(records "$TMP/i.h5.journal")
check "[ $rc -eq 130 ] && [ $n_int -ge 1 ] && [ $n_int -lt 6 ] && [ ! -e '$TMP/i.h5' ]" "(SIGINT: exit $rc, $n_int runs)"
"$AFSIM" sweep $SIX --jobs 2 -o "$TMP/i.h5" --csv "$TMP/i.csv" --json > "$TMP/i.json"
check "[ \"\$(json '$TMP/i.json' runs_executed)\" = $((6 - n_int)) ]" "($(cat "$TMP/i.json"))"
check "[ \"\$(table '$TMP/s1.csv')\" = \"\$(table '$TMP/i.csv')\" ]" "(table after SIGINT differs)"

# --- one run blows up (Pe = 48, N = 256, imex-euler, dt = 1e-3): recorded as failed, the others finish ---
BLOW="--set domain.N=256 --set domain.refine=off --set time.scheme=imex-euler --set time.dt=1e-3 --set time.T=4 --quiet"
"$AFSIM" sweep $BLOW --vary Pe=10,48,12 -o "$TMP/b.h5" --csv "$TMP/b.csv" --json > "$TMP/b.json"
check "[ $? -eq 0 ]" "(a sweep with a failed run is still a complete sweep)"
check "[ \"\$(json '$TMP/b.json' runs_failed)\" = 1 ] && [ \"\$(json '$TMP/b.json' runs_complete)\" = 2 ]" "($(cat "$TMP/b.json"))"
check "sed -n 3p '$TMP/b.csv' | grep -q '^1,48,1,1,.*failed: t = '" "($(sed -n 3p "$TMP/b.csv"))"
check "[ \$(awk -F, 'NR > 1 && \$4 == 0' '$TMP/b.csv' | wc -l) -eq 2 ]" "(the other runs)"
check "[ \$(records '$TMP/b.h5.journal') -eq 3 ]"

# --- figures and kept runs: Fig. 9 style (S against Pe, one curve per R, error bars over 2 seeds) ---
"$AFSIM" sweep $TINY --set init.type=random --vary R=1,0.25 --vary Pe=10,18 --seeds 2 --analyze incoherence,classify \
  -o "$TMP/f.h5" --png-prefix "$TMP/fig" --keep-runs "$TMP/runs" --json > "$TMP/f.json"
check "[ $? -eq 0 ] && [ -s '$TMP/fig_S.png' ] && [ -s '$TMP/fig_classes.png' ]" "(figures)"
check "[ \"\$(json '$TMP/f.json' figures)\" = 2 ] && [ \$(ls '$TMP/runs' | grep -c '^run_.*\\.h5$') -eq 8 ]"
check "h5dump -a model.Pe '$TMP/runs/run_000007.h5' | grep -q 18"

# --- the resolution record in the table: each run's grid and lowest I as its run file has them
# (to h5dump's 6 digits) ---
col() { awk -F, -v k="$2" -v r="$3" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i } NR == r + 2 { print $c[k] }' "$1"; }
"$AFSIM" sweep --set domain.L=40 --set domain.N=64 --set time.T=20 --set output.every=0.5 --set time.rtol=1e-4 \
  --set time.atol=1e-6 --vary Pe=12,24 --jobs 1 --quiet -o "$TMP/r.h5" --csv "$TMP/r.csv" --keep-runs "$TMP/rruns" \
  --json > "$TMP/r.json" 2> "$TMP/r.err"
check "[ $? -eq 0 ]" "(refining sweep: $(cat "$TMP/r.err"))"
check "head -1 '$TMP/r.csv' | grep -q ',tail_fraction_max,I_min,N_used_max,Ny_used_max,refinements,coarsenings,solver_tail_max,solver_A_min,solver_I_min,'"
for r in 0 1; do
  f="$TMP/rruns/run_00000$r.h5"
  for k in N_used_max refinements I_min solver_I_min; do
    check "awk -v a=\"\$(col '$TMP/r.csv' $k $r)\" -v b=\"\$(attr '$f' $k)\" 'BEGIN { exit !(a != \"\" && a != \"nan\" && (a - b) ^ 2 <= (1e-5 * a) ^ 2) }'" \
      "(run $r: $k in the table $(col "$TMP/r.csv" $k $r), in its file $(attr "$f" $k))"
  done
  check "[ \"\$(col '$TMP/r.csv' Ny_used_max $r)\" = nan ]" "(1D: no Ny)"
done
check "[ \"\$(col '$TMP/r.csv' N_used_max 1)\" -gt 64 ]" "(Pe = 24 refines: N $(col "$TMP/r.csv" N_used_max 1))"
# a fixed grid has no resolution record (NAN), but its lowest I
"$AFSIM" sweep --set domain.L=40 --set domain.N=128 --set domain.refine=off --set time.T=40 --set output.every=0.5 \
  --vary Pe=12,24 --jobs 1 --quiet -o "$TMP/n.h5" --csv "$TMP/n.csv" --json > "$TMP/n.json" 2> "$TMP/n.err"
check "[ $? -eq 0 ] && [ \"\$(col '$TMP/n.csv' N_used_max 0)\" = nan ] && [ \"\$(col '$TMP/n.csv' refinements 1)\" = nan ]"
# Pe = 24 on N = 128 (refine off) goes negative: counted, warned about even under --quiet, run and value named
check "[ \"\$(json '$TMP/n.json' runs_negative_I)\" = 1 ] && [ \"\$(json '$TMP/n.json' runs_failed)\" = 0 ]" "($(cat "$TMP/n.json"))"
check "awk -v a=\"\$(json '$TMP/n.json' I_min)\" -v b=\"\$(col '$TMP/n.csv' I_min 1)\" 'BEGIN { exit !(a == b && a < -1e-6) }'"
check "grep -q 'warning: 1 complete run(s) have I < -1e-06 in their stored samples (lowest .*, run 1; column I_min)' '$TMP/n.err'" \
  "($(cat "$TMP/n.err"))"
check "[ \"\$(json '$TMP/r.json' runs_negative_I)\" = 0 ] || grep -q warning '$TMP/r.err'"
check "[ \"\$(json '$TMP/s1.json' runs_negative_I)\" = 0 ] && ! grep -q 'I < ' '$TMP/err'"

echo "cli_sweep: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
