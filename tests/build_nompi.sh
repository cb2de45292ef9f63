#!/usr/bin/env bash
# -DAFSIM_MPI=OFF (cmake/mpi.cmake): configure and build a tree without MPI in a scratch
# directory (once, -j2: the command and the unit tests), check that nothing of MPI is compiled
# in or linked, run its unit tests, and check that what needs MPI is refused with "this afsim
# was built without MPI" (exit 2) while a plain run works.
# Usage: build_nompi.sh SOURCE_DIR   (ctest entry build_nompi, label slow: tests/layer.cmake)
set -u
SRC=$(cd "${1:?source dir}" && pwd)
FAILS=0
check() { if eval "$1"; then echo "ok: $1"; else echo "FAIL: $1 ${2:-}"; FAILS=$((FAILS + 1)); fi; }
TMPROOT=${AFSIM_TEST_TMP:-${TMPDIR:-/tmp}}
mkdir -p "$TMPROOT"
B=$(mktemp -d "$TMPROOT/nompi.XXXXXX")
trap 'rm -rf "$B"' EXIT
t0=$(date +%s)
cmake -S "$SRC" -B "$B" -DCMAKE_BUILD_TYPE=Release -DAFSIM_MPI=OFF >"$B/configure.log" 2>&1
check "[ $? -eq 0 ] && grep -q 'afsim: MPI OFF' '$B/configure.log'" "($(tail -5 "$B/configure.log"))"
# the unit tests and the command, nothing else (checks, benchmarks, the Python module)
UNITS=$(cd "$B" && ctest -N -L unit | awk '/Test +#/ {print $3}')
check "[ -n \"\$UNITS\" ]"
nice cmake --build "$B" -j2 --target afsim_cli $UNITS >"$B/build.log" 2>&1
check "[ $? -eq 0 ]" "($(grep -E 'error|warning' "$B/build.log" | head -5))"
t1=$(date +%s)
echo "MPI=OFF tree: configured and built in $((t1 - t0)) s"
# no MPI in the build: neither mpi.h / fftw3-mpi on a compile line nor MPI in the binary
check "! grep -qiE 'openmpi|mpich|fftw3-mpi|spectral_mpi\\.c|run_mpi\\.c' '$B/compile_commands.json'"
check "grep -q 'spectral_nompi.c' '$B/compile_commands.json' && grep -q 'run_nompi.c' '$B/compile_commands.json'"
check "! ldd '$B/afsim' | grep -qiE 'libmpi|fftw3_mpi'"
check "! nm -u '$B/afsim' | grep -qE ' MPI_|fftw_mpi_'"
(cd "$B" && OMP_NUM_THREADS=1 ctest -L unit -j2 >"$B/unit.log" 2>&1)
check "[ $? -eq 0 ]" "($(grep -E 'Failed|tests passed' "$B/unit.log"))"
grep -E 'tests passed' "$B/unit.log"
# a plain run works; what needs MPI is refused, exit 2, nothing written
cd "$B"
./afsim run --set domain.N=64 --set time.T=0.5 -o "$B/plain.h5" --quiet >/dev/null 2>&1
check "[ $? -eq 0 ] && [ -s '$B/plain.h5' ]"
OMPI_COMM_WORLD_SIZE=2 ./afsim run --set domain.dim=2 --set domain.Nx=16 --set domain.Ny=16 --set time.T=0.1 \
  -o "$B/mpi.h5" >"$B/err_run" 2>&1
check "[ $? -eq 2 ] && grep -q 'this afsim was built without MPI' '$B/err_run' && [ ! -e '$B/mpi.h5' ]" "($(cat "$B/err_run"))"
OMPI_COMM_WORLD_SIZE=2 ./afsim sweep --vary model.Pe=10,20 --set time.T=0.1 -o "$B/sw.h5" >"$B/err_sweep" 2>&1
check "[ $? -eq 2 ] && grep -q 'this afsim was built without MPI' '$B/err_sweep' && [ ! -e '$B/sw.h5' ]" "($(cat "$B/err_sweep"))"
echo "build_nompi: $FAILS failure(s) in $(( $(date +%s) - t0 )) s"
[ "$FAILS" -eq 0 ]
