#!/usr/bin/env bash
# afsim run with domain.dim = 2 (paper Sec. 5) from the command line: file layout, figures,
# bad input, every scheme, blow-up, threads, SIGINT and --resume, the paper's example files,
# and the distributed run (mpirun -np 2) against the one-process run.
# usage: cli_2d.sh AFSIM SRCDIR
set -u
source "$(dirname "$0")/clitest.sh"
cli_setup cli_2d "$1" "$2"

SMALL="--set domain.refine=off --set domain.dim=2 --set domain.Nx=32 --set domain.Ny=24 --set domain.Lx=5 --set domain.Ly=4 \
       --set model.Pe=40 --set time.T=2 --set output.every=0.5 --quiet"

# --- bad input: exit 2, one line naming the key, no file ---
for spec in "domain.Nx=7" "domain.Nx=6" "domain.Ny=9" "domain.Ny=4" "domain.Lx=0" "domain.Ly=-1" "model.eps=-1" \
            "domain.Lx=nan" "output.snapshots=abc" "output.snapshots=1,x" "output.snapshots=1,-2" \
            "output.snapshots=1,5" "output.movie=$TMP/no/such/dir/frame"; do
  check_run_refused "$spec" $SMALL
done
# 2D-only keys in 1D
"$AFSIM" run --set domain.N=64 --set time.T=1 --set output.snapshots=0.5 -o "$TMP/bad1.h5" --quiet 2>"$TMP/err"
check "[ $? -eq 2 ] && [ ! -e '$TMP/bad1.h5' ] && grep -q snapshots '$TMP/err'"

# --- a run: layout [nt][Ny][Nx], /y, JSON; the figures ---
"$AFSIM" run $SMALL --set output.snapshots=0,1,2 --set output.movie="$TMP/frame" -o "$TMP/a.h5" \
  --png "$TMP/a_kymo.png" --json > "$TMP/a.json"
check "[ $? -eq 0 ] && [ -e '$TMP/a.h5' ] && [ ! -e '$TMP/a.h5.part' ]"
check "grep -q '\"status\": \"complete\"' '$TMP/a.json'"
check "grep -q '\"I_mass_drift\": 0' '$TMP/a.json' || grep -qE '\"I_mass_drift\": -?[0-9.]+e-1[3-9]' '$TMP/a.json'" \
  "($(cat "$TMP/a.json"))"
check "h5dump -H -d /A '$TMP/a.h5' | grep -q '( 5, 24, 32 )'" "(A is not [5][24][32])"
check "h5dump -H -d /I '$TMP/a.h5' | grep -q '( 5, 24, 32 )'"
check "h5dump -H -d /x '$TMP/a.h5' | grep -q '( 32 )' && h5dump -H -d /y '$TMP/a.h5' | grep -q '( 24 )'"
check "h5dump -d /y '$TMP/a.h5' | grep -q '0.166667'" "(y_j = j Ly / Ny)"
check "[ \"\$(attr '$TMP/a.h5' status)\" = complete ]"
check "h5dump -a domain.Nx '$TMP/a.h5' | grep -q 32 && h5dump -a model.eps '$TMP/a.h5' | grep -q 3"
check "is_png '$TMP/a_snapshots.png'" "(snapshot figure)"
check "is_png '$TMP/a_section.png'" "(section figure)"
check "is_png '$TMP/a_kymo.png'" "(kymograph)"
check "is_png '$TMP/frame00000.png' && is_png '$TMP/frame00004.png' && [ ! -e '$TMP/frame00005.png' ]" "(movie frames)"
# without output.png / --png there is no section figure; the resolution monitor warns (once)
# on this coarse grid (the bump of width 1 has energy in the top third of 32 x 24 modes)
"$AFSIM" run $SMALL --set domain.refine=off -o "$TMP/plain.h5" 2>"$TMP/err"
check "[ $? -eq 0 ] && [ ! -e '$TMP/plain_section.png' ] && [ ! -e '$TMP/plain_snapshots.png' ]"
check "[ \$(grep -c 'top third' '$TMP/err') -eq 1 ]" "(resolution warning: $(cat "$TMP/err"))"

# --- every scheme runs in 2D; threads = 2 equals one thread ---
for scheme in imex-euler etdrk4 adaptive; do
  dt=1e-3; [ $scheme = etdrk4 ] && dt=1e-2; [ $scheme = adaptive ] && dt=1e-3
  "$AFSIM" run $SMALL --set time.scheme=$scheme --set time.dt=$dt -o "$TMP/s_$scheme.h5"
  check "[ $? -eq 0 ] && [ \"\$(attr '$TMP/s_$scheme.h5' status)\" = complete ]" "($scheme)"
  "$AFSIM" run $SMALL --set time.scheme=$scheme --set time.dt=$dt --set fftw.threads=2 -o "$TMP/t_$scheme.h5"
  check "h5same '$TMP/s_$scheme.h5' '$TMP/t_$scheme.h5' /A -d 1e-12" "($scheme: 2 threads differ)"
done
# the schemes agree on the solution (loosely: imex-euler is first order)
check "h5same '$TMP/s_etdrk4.h5' '$TMP/s_adaptive.h5' /A -d 1e-6" "(etdrk4 vs adaptive)"
check "h5same '$TMP/s_imex-euler.h5' '$TMP/s_adaptive.h5' /A -d 1e-2" "(imex-euler vs adaptive)"

# --- blow-up: exit 1, the message names (x, y), the file keeps finite samples ---
"$AFSIM" run --set domain.dim=2 --set domain.Nx=32 --set domain.Ny=32 --set model.Pe=120 --set init.amp=0.3 \
  --set time.scheme=imex-euler --set time.dt=0.01 --set time.T=50 --quiet -o "$TMP/blow.h5" 2>"$TMP/err"
check_blowup blow-up $? "$TMP/blow.h5"
check "grep -q '(x, y) = (' '$TMP/err' && grep -qi 'dt' '$TMP/err'" "($(cat "$TMP/err"))"

# --- resume equals one uninterrupted run, bit for bit (fixed step) ---
check_resume etdrk4 1 2 $SMALL --set time.scheme=etdrk4 --set time.dt=1e-2

# --- SIGINT: closed as interrupted, exit 130, then resumable to a later T ---
signal_after 2 INT "$AFSIM" run --set domain.dim=2 --set domain.Nx=128 --set domain.Ny=128 --set model.Pe=40 \
  --set time.T=100000 --quiet --force -o "$TMP/int.h5"
check "[ $rc -eq 130 ]" "(SIGINT exit $rc)"
check "[ -e '$TMP/int.h5' ] && [ \"\$(attr '$TMP/int.h5' status)\" = interrupted ]"
t_end=$(attr "$TMP/int.h5" t_end)
"$AFSIM" run --resume "$TMP/int.h5" --set time.T=$(awk -v t="$t_end" 'BEGIN { print t + 1 }') --quiet
check "[ $? -eq 0 ] && [ \"\$(attr '$TMP/int.h5' status)\" = complete ]" "(resume after SIGINT from t = $t_end)"

# --- the paper's example files parse and run (shortened, coarser) ---
for ini in fig11_central fig11_two_random fig12 fig13_pe80 fig13_pe50; do
  f="$SRC/examples/$ini.ini"
  check "[ -e '$f' ]" "($ini.ini missing)"
  "$AFSIM" run "$f" --set time.T=0.5 --set output.every=0.25 --set output.snapshots=0,0.5 \
    --set domain.Nx=32 --set domain.Ny=32 -o "$TMP/$ini.h5" --quiet 2>"$TMP/err"
  check "[ $? -eq 0 ] && is_png '$TMP/${ini}_snapshots.png'" "($ini: $(cat "$TMP/err"))"
done

# --- distributed (MPI, P = 2): equals the one-process run; resume; agreed watchdog; 1D refused ---
if have_mpi "the distributed 2D runs (mpirun -np 2 against one process, resume, blow-up, 1D refused)"; then
  # the fixed-grid solver (refinement of distributed runs: cli_mpirefine.sh)
  PAR="$SMALL --set domain.Ny=26 --set init.type=gauss2 --set init.amp=0.2 --set time.T=2 --set domain.refine=off"
  for scheme in etdrk4 adaptive; do
    dt=1e-2; [ $scheme = adaptive ] && dt=1e-3
    "$AFSIM" run $PAR --set time.scheme=$scheme --set time.dt=$dt -o "$TMP/ser_$scheme.h5" 2>/dev/null
    $MPIRUN "$AFSIM" run $PAR --set time.scheme=$scheme --set time.dt=$dt -o "$TMP/mpi_$scheme.h5" \
      >"$TMP/mpi.out" 2>&1
    check "[ $? -eq 0 ] && [ \"\$(attr '$TMP/mpi_$scheme.h5' status)\" = complete ]" "(mpi $scheme: $(cat "$TMP/mpi.out"))"
    for d in /t /A /I; do
      check "h5same '$TMP/ser_$scheme.h5' '$TMP/mpi_$scheme.h5' $d -d 1e-12" "(mpi $scheme differs in $d)"
    done
    check "[ \"\$(attr '$TMP/ser_$scheme.h5' steps)\" = \"\$(attr '$TMP/mpi_$scheme.h5' steps)\" ]" "(mpi $scheme steps)"
  done
  # a distributed run resumed by a distributed run equals the uninterrupted one-process run
  $MPIRUN "$AFSIM" run $PAR --set time.scheme=etdrk4 --set time.dt=1e-2 --set time.T=1 -o "$TMP/mpi_part.h5" \
    >/dev/null 2>&1
  $MPIRUN "$AFSIM" run --resume "$TMP/mpi_part.h5" --set time.T=2 --quiet >/dev/null 2>&1
  check "[ $? -eq 0 ] && h5same '$TMP/ser_etdrk4.h5' '$TMP/mpi_part.h5' /A -d 1e-12" "(mpi resume)"
  # blow-up on process 1's slab: every process stops, process 0 reports the point
  BLOW="--set domain.dim=2 --set domain.Nx=32 --set domain.Ny=32 --set model.Pe=120 --set init.amp=0.3 \
        --set init.y0=4.2 --set time.scheme=imex-euler --set time.dt=0.01 --set time.T=50 --quiet --set domain.refine=off"
  "$AFSIM" run $BLOW -o "$TMP/bser.h5" 2>"$TMP/err_ser"
  $MPIRUN "$AFSIM" run $BLOW -o "$TMP/bmpi.h5" >"$TMP/err_mpi" 2>&1
  check "[ $? -ne 0 ] && grep -q \"\$(grep -o '(x, y) = ([0-9., ]*)' '$TMP/err_ser')\" '$TMP/err_mpi'" \
    "(mpi blow-up: $(cat "$TMP/err_mpi"))"
  check "attr '$TMP/bmpi.h5' status | grep -q '^failed' && h5same '$TMP/bser.h5' '$TMP/bmpi.h5' /t"
  # 1D cannot be distributed: exit 2, no file
  $MPIRUN "$AFSIM" run --set domain.N=64 --set time.T=1 -o "$TMP/mpi1d.h5" >"$TMP/err" 2>&1
  check "[ $? -ne 0 ] && grep -q 'domain.dim = 2' '$TMP/err' && [ ! -e '$TMP/mpi1d.h5' ]" "($(cat "$TMP/err"))"
fi

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
