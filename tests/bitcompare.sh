#!/usr/bin/env bash
# Bit-identity check for refactorings: runs a fixed set of afsim commands (run with every
# scheme, 1D and 2D, resume and Lyapunov; analyze; sweep; lsa, boundary, phase; galerkin;
# bifurcation), small enough to take well under a minute, and turns every output into a
# canonical text: each HDF5 file by h5dump at 17 significant digits, each JSON printout, each
# CSV, and a SHA-256 of each figure. Only what differs between two executions of the same
# binary is left out: wall and CPU times, the afsim version, dates. Every command runs in the
# output folder with relative paths, so the paths stored in files are the same.
#
#   tests/bitcompare.sh produce AFSIM DIR [fast]   outputs and DIR/canon/*.txt
#   tests/bitcompare.sh compare BEFORE AFTER       both binaries, then every canonical text
#                                                  compared (diff of the first that differs)
#   tests/bitcompare.sh digest AFSIM [fast]        SHA-256 of each canonical text, one a line
#   tests/bitcompare.sh check AFSIM REF            digest (fast) against the committed list REF
#                                                  (tests/bitcompare.ref; the ctest form)
# "fast" drops the slower commands (2D, phase, bifurcation, figures) for the ctest form; it runs
# nothing under mpirun, so a tree built without MPI checks it against the same digests.
# Needs h5dump (hdf5-tools). Exit 0: identical; 1: a difference (listed); 2: usage.
set -u
export OMP_NUM_THREADS=1 LC_ALL=C
SRC=$(cd "$(dirname "$0")/.." && pwd)
EX=$SRC/examples

abspath() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }

# The commands. $A is the binary; every output in the current folder.
commands() {
  local fast=$1
  local R1="--set domain.L=40 --set domain.N=128 --set time.T=20 --set output.every=0.25 --quiet"
  run "$A" run "$EX/fig1b_pulsatory.ini" $R1 -o adaptive.h5 --json
  for s in imex-euler etdrk4 lawson-rk4; do
    run "$A" run "$EX/fig1b_pulsatory.ini" $R1 --set time.scheme=$s --set time.dt=0.005 -o $s.h5 --json
  done
  cp adaptive.h5 resumed.h5
  run "$A" run --resume resumed.h5 --set time.T=30 --quiet --json
  run "$A" run "$EX/fig1c_chimera.ini" --set domain.L=40 --set domain.N=128 --set time.T=60 --set output.every=0.25 --lyapunov \
    --quiet -o lyap.h5 --json
  run "$A" run --set Pe=12 --set L=25.132741228718345 --set N=64 --set T=80 --set output.every=0.25 \
    -o osc.h5 --quiet --json
  run "$A" analyze osc.h5 --all --json -o analyze_all.h5
  run "$A" analyze osc.h5 --psd --incoherence --tmin 40 --tmax 80 --site 10 --bin 8 --json
  run "$A" analyze lyap.h5 --json
  run "$A" analyze lyap.h5 --classify --peaks --json
  run "$A" sweep --set domain.N=64 --set domain.L=20 --set time.T=100 --set output.every=0.5 --quiet \
    --vary model.Pe=10,14,18 --vary R=0.25,1 --analyze incoherence,classify,psd,svd,lyapunov --jobs 1 \
    -o sweep.h5 --csv sweep.csv --points-csv sweep_points.csv --json
  run "$A" sweep --set domain.N=64 --set domain.L=20 --set time.T=60 --set output.every=0.5 --quiet \
    --set init.type=random --vary model.Pe=12,20 --seeds 2 --analyze incoherence --jobs 1 -o seeds.h5 \
    --csv seeds.csv --json
  run "$A" lsa "$EX/fig3.ini" --json
  run "$A" boundary --vary Pe --along R:0:4:11 --json
  run "$A" galerkin --modes 3 "$EX/fig14.ini" --set time.T=30 -o galerkin.h5 --json --quiet
  run "$A" galerkin --modes 2 --variant paper "$EX/fig14.ini" --set time.T=30 --json --quiet
  [ "$fast" = fast ] && return
  run "$A" run "$EX/fig12.ini" --set domain.Nx=64 --set domain.Ny=16 --set time.T=4 --set output.every=0.05 --set output.snapshots= \
    -o 2d.h5 --quiet --json
  run "$A" analyze 2d.h5 --json -o analyze_2d.h5
  # the distributed back-end (FFTW-MPI slabs); not in a binary built without MPI (its
  # --build-info says "mpi: no"), whose later commands keep their numbers
  if "$A" --build-info 2> /dev/null | grep -qx 'mpi: no'; then
    echo "bitcompare: skipped the distributed 2D run (mpirun -np 2): this afsim was built without MPI" >&2
    n=$((n + 1))
  elif command -v mpirun > /dev/null 2>&1; then
    local mpi="mpirun --oversubscribe -np 2"
    [ "$(id -u)" = 0 ] && mpi="mpirun --oversubscribe --allow-run-as-root -np 2"
    run $mpi "$A" run "$EX/fig12.ini" --set domain.Nx=64 --set domain.Ny=16 --set time.T=1 \
      --set time.scheme=etdrk4 --set time.dt=0.002 --set output.snapshots= -o 2d_mpi.h5 --quiet --json
  fi
  run "$A" phase --x R:0:4:21 --y Pe:0:160:21 -o phase.h5 --json
  run "$A" bifurcation --vary Pe:11:14:4 --set domain.N=64 --set time.T=60 --set L=25.132741228718345 \
    --set output.every=0.25 -o bif.h5 --json
  mkdir -p figs
  run "$A" run "$EX/fig1b_pulsatory.ini" $R1 -o fig.h5 --png figs/kymo.png
  run "$A" analyze osc.h5 --all --png-prefix figs/an
  run "$A" sweep --set domain.N=64 --set domain.L=20 --set time.T=100 --set output.every=0.5 --quiet \
    --vary model.Pe=10,14,18 --vary R=0.25,1 --analyze incoherence,classify --jobs 1 -o sweepfig.h5 \
    --png-prefix figs/sw_
}

# run CMD...: stdout to NN.out, the exit code to NN.rc
n=0
run() {
  n=$((n + 1))
  local tag
  tag=$(printf '%02d' $n)
  echo "$*" | sed "s|$A|afsim|; s|$SRC|SRC|g" > "cmd_$tag.txt"
  "$@" > "out_$tag.txt" 2> "err_$tag.txt"
  echo $? > "rc_$tag.txt"
}

# Volatile entries: wall/CPU times, versions, dates, elapsed times.
VOLATILE='wall|cpu_s|elapsed|eta|afsim_version|"version"|created|date|seconds|_s"'
canon_h5() {
  # attributes named like the volatile keys are dropped with their values (h5dump prints
  # ATTRIBUTE "name" { ... } blocks), and so is a run file's /checkpoint (written about once
  # a second of wall time: which states its two slots hold depends on the machine's speed;
  # the resumed run, which starts from it, is compared instead); the sweep tables' wall and CPU columns (named in the
  # columns dataset beside each table, which h5dump prints first) are blanked; everything
  # else one value a line at 17 significant digits
  h5dump -w 1 -m %.17g "$1" 2>&1 | awk -v pat="$VOLATILE" '
    /^ *GROUP "/ { group = $2 }
    /^ *DATASET "/ { dset = $2; if (dset == "\"columns\"") delete vol }
    /^ *ATTRIBUTE "/ { name = $2; if (name ~ pat) { skip = 1; depth = 0 } }
    /^ *GROUP "checkpoint"/ { skip = 1; depth = 0 }
    skip { depth += gsub(/\{/, "{"); depth -= gsub(/\}/, "}"); if (depth <= 0 && /\}/) skip = 0; next }
    dset == "\"columns\"" && /^ *\([0-9]+\): "(wall_s|cpu_s)/ { i = $1; gsub(/[():]/, "", i); vol[i] = 1 }
    dset == "\"table\"" && /^ *\([0-9]+,[0-9]+\):/ {
      c = $1; sub(/^\([0-9]+,/, "", c); sub(/\):$/, "", c); if (c in vol) { print $1, "(volatile)"; next } }
    { print }' | sed -E '/HDF5 "/d'
}
# JSON printouts: the values of volatile keys replaced, then one entry a line (for readable
# diffs; the numbers are afsim's own text, 17 significant digits).
canon_json() {
  sed -E 's/"([A-Za-z_]*(wall|cpu|elapsed|eta_s|per_s|version)[A-Za-z_]*)": ("[^"]*"|[-+0-9.eEnaif]+|null)/"\1": "(volatile)"/g; s/, "/,\n"/g' "$1"
}
canon_csv() {
  awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_s" || $i ~ /^cpu_s/ || $i ~ /^wall_s/) d[i] = 1 }
                    { for (i in d) $i = ""; print }' "$1"
}

produce() {
  A=$(abspath "$1")
  local dir=$2 fast=${3:-}
  rm -rf "$dir"
  mkdir -p "$dir"
  (
    cd "$dir" || exit 2
    commands "$fast"
    mkdir -p canon
    for f in cmd_*.txt rc_*.txt err_*.txt; do cp "$f" canon/; done
    for f in out_*.txt; do
      canon_json "$f" > "canon/$f"
    done
    for f in *.h5; do canon_h5 "$f" > "canon/h5_$f.txt"; done
    for f in *.csv; do canon_csv "$f" > "canon/csv_$f.txt"; done
    if [ -d figs ]; then (cd figs && sha256sum -- *.png) > canon/figures.txt; fi
  )
}

digest() { (cd "$1/canon" && sha256sum -- * | awk '{ print $2, $1 }'); }

case "${1:-}" in
  produce)
    [ $# -ge 3 ] || { echo "usage: $0 produce AFSIM DIR [fast]" >&2; exit 2; }
    produce "$2" "$3" "${4:-}"
    ;;
  compare)
    [ $# -ge 3 ] || { echo "usage: $0 compare BEFORE AFTER [DIR]" >&2; exit 2; }
    dir=${4:-$(mktemp -d "${TMPDIR:-/tmp}/bitcompare.XXXXXX")}
    produce "$2" "$dir/before" "${5:-}"
    produce "$3" "$dir/after" "${5:-}"
    files=$(cd "$dir/before/canon" && ls | wc -l)
    if diff -rq "$dir/before/canon" "$dir/after/canon"; then
      echo "identical: $files canonical outputs ($dir)"
    else
      first=$(diff -rq "$dir/before/canon" "$dir/after/canon" | head -1 | awk '{ print $2 }')
      diff "$first" "${first/before/after}" | head -20
      echo "DIFFERENT ($dir)"
      exit 1
    fi
    ;;
  digest)
    [ $# -ge 2 ] || { echo "usage: $0 digest AFSIM [fast]" >&2; exit 2; }
    dir=$(mktemp -d "${TMPDIR:-/tmp}/bitcompare.XXXXXX")
    produce "$2" "$dir/out" "${3:-}"
    digest "$dir/out"
    rm -rf "$dir"
    ;;
  check)
    [ $# -ge 3 ] || { echo "usage: $0 check AFSIM REF" >&2; exit 2; }
    dir=$(mktemp -d "${AFSIM_TEST_TMP:-${TMPDIR:-/tmp}}/bitcompare.XXXXXX")
    produce "$2" "$dir/out" fast
    digest "$dir/out" > "$dir/digest.txt"
    if diff "$3" "$dir/digest.txt"; then
      echo "identical: $(wc -l < "$3") canonical outputs"
      rm -rf "$dir"
    else
      echo "FAIL: outputs differ from $3 (canonical texts in $dir/out/canon). If the change is intended:"
      echo "  tests/bitcompare.sh digest AFSIM fast > tests/bitcompare.ref"
      exit 1
    fi
    ;;
  *)
    sed -n '2,18p' "$0" >&2
    exit 2
    ;;
esac
