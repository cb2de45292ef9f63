#!/usr/bin/env bash
# -DAFSIM_MPI=OFF (cmake/mpi.cmake): configure and build a tree without MPI in a scratch
# directory (once, -j2), check that nothing of MPI is compiled in or linked, run its whole
# ctest (every test passes or, cli_mpirefine, is skipped; the checks that need MPI are skipped
# one by one inside the others: have_mpi in tests/clitest.sh), and check that what needs MPI
# is refused with "this afsim was built without MPI" (exit 2) while a plain run works.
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
# everything its ctest needs (the command, the tests, the Python module)
nice cmake --build "$B" -j2 >"$B/build.log" 2>&1
check "[ $? -eq 0 ] && ! grep -q 'warning' '$B/build.log'" "($(grep -E 'error|warning' "$B/build.log" | head -5))"
t1=$(date +%s)
echo "MPI=OFF tree: configured and built in $((t1 - t0)) s"
# no MPI in the build: neither mpi.h / fftw3-mpi on a compile line nor MPI in the binary
check "! grep -qiE 'openmpi|mpich|fftw3-mpi|spectral_mpi\\.c|run_mpi\\.c' '$B/compile_commands.json'"
check "grep -q 'spectral_nompi.c' '$B/compile_commands.json' && grep -q 'run_nompi.c' '$B/compile_commands.json'"
check "! ldd '$B/afsim' | grep -qiE 'libmpi|fftw3_mpi'"
check "! nm -u '$B/afsim' | grep -qE ' MPI_|fftw_mpi_'"
check "'$B/afsim' --build-info | grep -qx 'mpi: no'"
# its whole ctest (a plain ctest: not build_nompi itself, configuration slow): all pass, none
# disabled, cli_mpirefine skipped (exit 77) and no other; the MPI checks skipped inside are listed
(cd "$B" && OMP_NUM_THREADS=1 ctest -j2 --output-on-failure -V >"$B/ctest.log" 2>&1)
check "[ $? -eq 0 ]" "($(grep -E '\*\*\*Failed|\(Failed\)|tests passed' "$B/ctest.log"))"
check "grep -q '100% tests passed' '$B/ctest.log' && ! grep -q '(Disabled)' '$B/ctest.log'"
check "[ \"\$(grep -E 'Test +#[0-9]+: .*Skipped' '$B/ctest.log' | awk '{print \$4}')\" = cli_mpirefine ]" \
  "($(grep -E 'Skipped' "$B/ctest.log"))"
grep -E 'tests passed|Total Test time' "$B/ctest.log"
grep -E '^[0-9]+: skipped: ' "$B/ctest.log" | sort -u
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
