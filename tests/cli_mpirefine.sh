#!/usr/bin/env bash
# domain.refine = auto in distributed 2D runs (mpirun -np 2; issue 10): the watch and the grid
# changes in step on every process, so a distributed run equals the one-process run (etdrk4:
# bit for bit; adaptive: to round-off), refining Nx and Ny on their own, coarsening back,
# resumed across a refinement, stopped at N_max with the one-process run's message; and it
# agrees with a fixed fine-grid run. refine = off under MPI: cli_2d.sh and bitcompare.
# usage: cli_mpirefine.sh AFSIM SRCDIR
set -u
AFSIM=$1
TMP=$(mktemp -d "${AFSIM_TEST_TMP:-/tmp}/cli_mpirefine.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
source "$(dirname "$0")/clitest.sh"
# every check needs MPI: built without it, the whole test is skipped (exit 77: ctest's
# SKIP_RETURN_CODE, tests/CMakeLists.txt), reported "Skipped" by ctest
if ! have_mpi "cli_mpirefine, every check (refinement of distributed 2D runs)"; then
  [ "$fail" -eq 0 ] && exit 77
  exit 1
fi
# same FILE1 FILE2 [h5diff options] DATASET DATASET: h5diff finds no difference
same() { local a=$1 b=$2; shift 2; h5same "$a" "$b" "${@: -1}" "${@:1:$#-2}" 2>/dev/null; }

# --- etdrk4 on a box long in y, 16 x 16: Nx -> 32 for the initial data, then Ny -> 32
# (t = 0.34) and -> 64 (t = 0.84) during the run. Distributed, stopped at T = 0.5 (one
# refinement done) and resumed to T = 0.9: the one-process run, bit for bit ---
E="--set domain.dim=2 --set domain.Nx=16 --set domain.Ny=16 --set domain.Lx=4 --set domain.Ly=5 --set model.Pe=80
   --set init.type=gauss2 --set init.amp=0.2 --set output.every=0.1 --set domain.N_max=128
   --set time.scheme=etdrk4 --set time.dt=5e-3 --quiet"
"$AFSIM" run $E --set time.T=0.9 -o "$TMP/es.h5" 2>"$TMP/err"
check "[ $? -eq 0 ] && [ \"\$(attr '$TMP/es.h5' refinements)\" = 2 ]" "(serial etdrk4: $(cat "$TMP/err"))"
$MPIRUN "$AFSIM" run $E --set time.T=0.5 -o "$TMP/ep.h5" >"$TMP/out" 2>&1
check "[ $? -eq 0 ] && [ \"\$(attr '$TMP/ep.h5' refinements)\" = 1 ]" "(mpi etdrk4 to T = 0.5: $(cat "$TMP/out"))"
$MPIRUN "$AFSIM" run --resume "$TMP/ep.h5" --set time.T=0.9 --quiet >"$TMP/out" 2>&1
check "[ $? -eq 0 ] && [ \"\$(attr '$TMP/ep.h5' status)\" = complete ]" "(mpi resume: $(cat "$TMP/out"))"
for d in /t /A /I /resolution/t /resolution/Nx /resolution/Ny; do
  check "same '$TMP/es.h5' '$TMP/ep.h5' $d $d" "(mpi etdrk4, resumed, differs from the serial run in $d)"
done
check "[ \"\$(attr '$TMP/ep.h5' Ny_used_max)\" = 64 ] && [ \"\$(attr '$TMP/ep.h5' Nx_used_max)\" = 32 ] && [ \"\$(attr '$TMP/ep.h5' refinements)\" = 2 ]" \
  "(grids: Nx $(attr "$TMP/ep.h5" Nx_used_max), Ny $(attr "$TMP/ep.h5" Ny_used_max), $(attr "$TMP/ep.h5" refinements) refinements)"
# ... and agrees with the fixed grid it ended on, 32 x 64, and with one twice as fine in y
# (measured: 1.3e-4; A ranges over [0.38, 1.85], I over [0.14, 2.65])
for ny in 64 128; do
  "$AFSIM" run $E --set time.T=0.9 --set domain.refine=off --set domain.Nx=32 --set domain.Ny=$ny \
    --set output.Nx=16 --set output.Ny=16 -o "$TMP/ef$ny.h5" 2>/dev/null
  check "same '$TMP/ep.h5' '$TMP/ef$ny.h5' -d 3e-4 /A /A && same '$TMP/ep.h5' '$TMP/ef$ny.h5' -d 3e-4 /I /I" \
    "(mpi refined run vs fixed 32 x $ny: $(h5diff -d 3e-4 "$TMP/ep.h5" "$TMP/ef$ny.h5" /I /I | tail -1))"
done

# --- adaptive on a box long in x, N_max = 64: Nx refined twice and Ny once during the run,
# then not resolved at t = 1.05: exit 1 on both, the same samples (round-off), grids and message ---
N="--set domain.dim=2 --set domain.Nx=16 --set domain.Ny=16 --set domain.Lx=5 --set domain.Ly=4 --set model.Pe=80
   --set init.type=gauss2 --set init.amp=0.2 --set time.T=1.2 --set output.every=0.1 --quiet"
"$AFSIM" run $N -o "$TMP/ns.h5" 2>"$TMP/err_s"
check "[ $? -eq 1 ] && grep -q 'not resolved on the finest grid Nx x Ny = 64 x 64' '$TMP/err_s'" "(serial: $(cat "$TMP/err_s"))"
$MPIRUN "$AFSIM" run $N -o "$TMP/nm.h5" >"$TMP/err_m" 2>&1
rc=$?
where=$(grep -o 'at (x, y) = ([0-9., ]*)' "$TMP/err_s" | head -1)
check "[ $rc -ne 0 ] && [ -n '$where' ] && grep -q 'Nx x Ny = 64 x 64' '$TMP/err_m' && grep -qF '$where' '$TMP/err_m'" \
  "(mpi N_max stop, rc $rc: $(head -3 "$TMP/err_m"))"
check "attr '$TMP/nm.h5' status | grep -q '^failed: not resolved' && same '$TMP/ns.h5' '$TMP/nm.h5' -d 1e-12 /t /t" "(samples kept)"
for d in /A /I; do check "same '$TMP/ns.h5' '$TMP/nm.h5' -d 1e-10 $d $d" "(mpi adaptive differs in $d)"; done
for d in /resolution/Nx /resolution/Ny; do check "same '$TMP/ns.h5' '$TMP/nm.h5' $d $d" "(grids differ: $d)"; done
check "same '$TMP/ns.h5' '$TMP/nm.h5' -d 1e-8 /resolution/t /resolution/t" "(times of the grid changes)"
check "[ \"\$(attr '$TMP/nm.h5' steps)\" = \"\$(attr '$TMP/ns.h5' steps)\" ] && [ \"\$(attr '$TMP/nm.h5' refinements)\" = 3 ]"

# --- a narrow bump that diffuses (Pe = 5): made on 64 x 64, coarsened in x at t = 21 ---
C="--set domain.dim=2 --set domain.Nx=16 --set domain.Ny=16 --set domain.Lx=10 --set domain.Ly=10 --set model.Pe=5
   --set init.type=gauss --set init.width=0.5 --set init.amp=0.5 --set time.T=30 --set output.every=1 --quiet"
"$AFSIM" run $C -o "$TMP/cs.h5" 2>/dev/null
$MPIRUN "$AFSIM" run $C -o "$TMP/cm.h5" >"$TMP/out" 2>&1
check "[ $? -eq 0 ] && [ \"\$(attr '$TMP/cm.h5' coarsenings)\" = 1 ] && [ \"\$(attr '$TMP/cm.h5' Nx_used_max)\" = 64 ]" \
  "(mpi coarsening: $(cat "$TMP/out"); coarsenings $(attr "$TMP/cm.h5" coarsenings))"
for d in /A /I; do check "same '$TMP/cs.h5' '$TMP/cm.h5' -d 1e-12 $d $d" "(mpi coarsening run differs in $d)"; done
check "same '$TMP/cs.h5' '$TMP/cm.h5' /resolution/t /resolution/t && same '$TMP/cs.h5' '$TMP/cm.h5' /resolution/Nx /resolution/Nx"

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
