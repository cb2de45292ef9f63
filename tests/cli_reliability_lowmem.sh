#!/bin/bash
# afsim sweep under an address-space limit (ulimit -v 80-200 MB, issue #11,
# docs/reliability.md): each run checks that FFTW's set-up and planning can get their
# memory before it starts (FFTW aborts on a failed allocation: "fftw: alloc.c:29:
# assertion failed: p" at 80 MB before), so a sweep completes or fails with exit 1 and an
# out-of-memory message; never an abort, never a hang (each within 60 s; one arena for all
# threads: 28 s instead of 0.4 s otherwise).
# Arguments: the afsim binary, the source tree.
AFSIM=$1
SRC=$2
. "$SRC/tests/clitest.sh"
TMP=$(mktemp -d "${AFSIM_TEST_TMP:-/tmp}/cli_lowmem.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
SWEEP=(sweep "$SRC/examples/fig9_sweep.ini" --set time.T=8 --set output.every=0.1 --set domain.N=512
       --vary model.Pe=10,20 --analyze incoherence,classify --quiet)

completed=0 refused=0
for jobs in 1 2; do
  for v in 80000 100000 150000 200000; do
    out=sw_${jobs}_$v.h5
    start=$SECONDS
    (ulimit -v $v; exec timeout -s KILL 60 "$AFSIM" "${SWEEP[@]}" --jobs $jobs -o $out >/dev/null 2>err)
    rc=$?
    took=$((SECONDS - start))
    if [ $rc -eq 127 ] && grep -q "error while loading shared libraries" err; then
      continue # too little even to load the program (below what this test is about)
    fi
    check '[ $rc -eq 0 ] || [ $rc -eq 1 ]' "(jobs $jobs, ulimit -v $v: exit $rc after $took s: $(tail -c 300 err))"
    check '! grep -q "assertion" err'
    if [ $rc -eq 0 ]; then
      completed=$((completed + 1))
      check '[ -s $out ]' "(jobs $jobs, ulimit -v $v: no $out)"
    elif [ $rc -eq 1 ]; then
      refused=$((refused + 1))
      check 'grep -qiE "memory|cannot start worker" err' "(jobs $jobs, ulimit -v $v: exit 1 without a reason: $(cat err))"
    fi
  done
done
# the highest limit is enough for these runs
check '[ $completed -ge 2 ]' "($completed completed, $refused refused)"
echo "ulimit -v sweeps: $completed completed, $refused refused with out of memory"

# afsim run of a 2D run that may refine to 2560 x 640 (185 MB of state buffers) under 250 MB:
# exit 1 before anything is written, the message naming the grid, the size and the cure
# (domain.N_max); with refinement off the same run fits
TWOD=(run "$SRC/examples/fig12.ini" --set time.T=0.2 --set output.every=0.1 --set output.snapshots= --quiet)
(ulimit -v 250000; exec timeout -s KILL 60 "$AFSIM" "${TWOD[@]}" -o r2d.h5 2>err)
rc=$?
check '[ $rc -eq 1 ] && [ ! -e r2d.h5 ] && [ ! -e r2d.h5.part ]' "(2D run under 250 MB: exit $rc $(ls r2d* 2>/dev/null))"
check 'grep -q "out of memory for the state buffers of a run that may refine to 2560 x 640 points (185 MB): lower domain.N_max" err' \
  "($(cat err))"
(ulimit -v 250000; exec timeout -s KILL 60 "$AFSIM" "${TWOD[@]}" --set domain.refine=off -o r2d.h5 2>err)
check '[ $? -eq 0 ] && [ -s r2d.h5 ]' "(the same run on its fixed grid under 250 MB: $(cat err))"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
