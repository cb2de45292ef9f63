#!/usr/bin/env bash
# Every command of README.md runs as written: each line of its ```sh blocks that starts with
# build/afsim, mpirun or export is run (in that order, in a scratch directory holding build/afsim
# and examples/) and must exit 0. The long ones are shortened by the arguments listed in SHORTEN
# below (time.T; output.every to keep 32 samples in the analysis window; a coarser grid for the
# 2D run; --json for the sweeps, whose summary is checked), appended to the line; each entry must match exactly one README line, so the list
# follows the README. Lines starting with `make` are the set-up and this suite itself: skipped.
# Also: mpirun as root works with the variables the README gives, and with --allow-run-as-root.
# usage: cli_readme.sh AFSIM SRCDIR
set -u
source "$(dirname "$0")/clitest.sh"
cli_setup cli_readme "$1" "$2"

mkdir -p "$TMP/build"
ln -s "$AFSIM" "$TMP/build/afsim"
ln -s "$SRC/examples" "$TMP/examples"
# two ranks on a one-core machine too (the README's command lines stay as written)
export OMPI_MCA_rmaps_base_oversubscribe=1

# SHORTEN: 'the start of a README line|arguments appended to it'
SHORTEN=$(cat <<'EOF'
build/afsim run examples/fig1b_pulsatory.ini -o run.h5|--set time.T=30
build/afsim run --set Pe=35 --set domain.N=1024|--set time.T=4
build/afsim run --resume run.h5 --set time.T=400|--set time.T=66
build/afsim galerkin --modes 32 --mean examples/fig17.ini|--set time.T=20
build/afsim bifurcation --vary Pe:11:14:31|--set time.T=16
build/afsim sweep --vary Pe:10:30:21 --vary R=0.25,1 --seeds 4|--set time.T=1.5 --set output.every=0.02 --json
build/afsim movie run.h5 -o run.mp4|--max-frames 40
build/afsim paper -o figures|--quick --only 3
mpirun -np 2 build/afsim sweep --vary Pe:10:30:21|--set time.T=1.5 --set output.every=0.02 --json
mpirun -np 2 build/afsim run examples/fig12.ini|--set time.T=0.05 --set output.snapshots=0.05 --set Nx=160 --set Ny=40
EOF
)

# the command lines, comments stripped
mapfile -t lines < <(awk '/^```sh/ {on = 1; next} /^```/ {on = 0} on' "$SRC/README.md" |
  sed 's/[[:space:]]#.*$//; s/[[:space:]]*$//' | grep -v '^[[:space:]]*$')
count=0
declare -A used
for line in "${lines[@]}"; do
  case "$line" in
    make\ *) continue ;;
    build/afsim*|mpirun\ *|export\ *) ;;
    *) bad "README line not understood by this test: '$line'"; continue ;;
  esac
  extra=""
  while IFS='|' read -r pattern args; do
    [ -z "$pattern" ] && continue
    if [[ "$line" == "$pattern"* ]]; then
      extra=$args
      used[$pattern]=$(( ${used[$pattern]:-0} + 1 ))
    fi
  done <<< "$SHORTEN"
  count=$((count + 1))
  case "$line" in mpirun\ *) have_mpi "README line '$line'" || continue ;; esac
  start=$(date +%s.%N)
  (cd "$TMP" && eval "$line $extra") > "$TMP/out_$count.txt" 2> "$TMP/err.txt"
  rc=$?
  case "$line" in *" -o sw.h5"*) cp "$TMP/out_$count.txt" "$TMP/sw.json" ;; *" -o sw_mpi.h5"*) cp "$TMP/out_$count.txt" "$TMP/sw_mpi.json" ;; esac
  # `export` must act on the later lines: run it in this shell too
  case "$line" in export\ *) eval "$line" ;; esac
  took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  echo "readme: exit $rc, ${took} s: $line $extra"
  check "[ $rc -eq 0 ]" "(README: '$line' $extra: exit $rc: $(tail -3 "$TMP/err.txt"))"
done
check "[ $count -ge 14 ]" "(only $count README commands found)"
while IFS='|' read -r pattern args; do
  [ -z "$pattern" ] && continue
  check "[ '${used[$pattern]:-0}' -eq 1 ]" "(SHORTEN entry '$pattern' matches ${used[$pattern]:-0} README lines, not 1)"
done <<< "$SHORTEN"

# what the commands wrote
check "[ -s '$TMP/run.h5' ] && [ -s '$TMP/kymo.png' ] && [ -s '$TMP/chimera.h5' ]"
check "[ -s '$TMP/pd.h5' ] && is_png '$TMP/pd.png' && is_png '$TMP/g_timeseries.png' && [ -s '$TMP/bif.h5' ]"
check "[ -s '$TMP/sw.h5' ]"
check "[ \"\$(attr '$TMP/run.h5' status)\" = complete ]" "(resumed run.h5: status $(attr "$TMP/run.h5" status))"

# the sweep shown works: every run complete, on threads and on 2 MPI ranks (their --json)
sweep_done() {
  check "grep -q '\"runs_total\": 168' '$TMP/$1.json' && grep -q '\"runs_failed\": 0' '$TMP/$1.json'" \
    "($1: $(cat "$TMP/$1.json" 2>/dev/null))"
}
sweep_done sw
if have_mpi "what the README's mpirun lines wrote (sw_mpi.h5: every run complete, on 2 ranks; fig12.h5)"; then
  check "[ -s '$TMP/sw_mpi.h5' ] && [ -s '$TMP/fig12.h5' ]"
  sweep_done sw_mpi
  check "grep -q '\"ranks\": 2' '$TMP/sw_mpi.json'" "(the MPI sweep did not run on 2 ranks)"
fi

# mpirun as root: the flag works as well as the variables (and without either it is refused)
if [ "$(id -u)" -eq 0 ] && have_mpi "mpirun as root (--allow-run-as-root; refused without it)"; then
  (cd "$TMP" && env -u OMPI_ALLOW_RUN_AS_ROOT -u OMPI_ALLOW_RUN_AS_ROOT_CONFIRM mpirun --allow-run-as-root -np 2 \
    build/afsim sweep --vary Pe=10,12 --set time.T=1 -o flag.h5 --quiet) > /dev/null 2> "$TMP/err.txt"
  check "[ $? -eq 0 ] && [ -s '$TMP/flag.h5' ]" "(mpirun --allow-run-as-root: $(tail -2 "$TMP/err.txt"))"
  (cd "$TMP" && env -u OMPI_ALLOW_RUN_AS_ROOT -u OMPI_ALLOW_RUN_AS_ROOT_CONFIRM mpirun -np 2 \
    build/afsim sweep --vary Pe=10,12 --set time.T=1 -o refused.h5 --quiet) > /dev/null 2>&1
  check "[ $? -ne 0 ] && [ ! -e '$TMP/refused.h5' ]" "(mpirun as root without the variables was not refused)"
fi

echo "cli_readme: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
