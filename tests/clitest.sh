# Helpers sourced by the tests/cli_*.sh scripts (not itself a test: its name is outside that glob): pass/fail counting and HDF5 look-ups.
# check 'SHELL CONDITION' ['context']: counts a pass, or prints the failure with its context.
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }
check() { if eval "$1"; then ok; else bad "$1 ${2:-}"; fi; }
# attr FILE NAME: a root attribute's value (strings lose HDF5's NUL padding)
attr() { h5dump -a "$2" "$1" 2>/dev/null | sed 's/\\000//g' | sed -n 's/.*(0): "\(.*\)".*/\1/p; s/.*(0): \([-0-9.e+]*\)$/\1/p' | head -1; }
is_png() { [ -s "$1" ] && head -c 4 "$1" | grep -q PNG; }

# cli_setup NAME AFSIM SRCDIR: AFSIM and SRC as absolute paths, TMP a fresh folder (NAME.XXXXXX under
# AFSIM_TEST_TMP or /tmp) removed on exit.
cli_setup() {
  AFSIM=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
  SRC=$(cd "$3" && pwd)
  TMP=$(mktemp -d "${AFSIM_TEST_TMP:-/tmp}/$1.XXXXXX")
  trap 'rm -rf "$TMP"' EXIT
}

# check_refused LABEL RC ERRFILE OUT WORD: a command refused as bad input: its exit status RC is 2,
# it left neither OUT nor OUT.part, and its stderr (ERRFILE) is one line that holds WORD.
check_refused() {
  local label=$1 rc=$2 err=$3 out=$4 word=$5
  check "[ $rc -eq 2 ]" "($label: exit $rc)"
  check "[ ! -e '$out' ] && [ ! -e '$out.part' ]" "($label left a file)"
  check "[ \$(wc -l < '$err') -eq 1 ]" "($label: stderr not one line: $(cat "$err"))"
  check "grep -q -- '$word' '$err'" "($label: message lacks '$word': $(cat "$err"))"
}

# check_run_refused SPEC ARGS...: afsim run ARGS --set SPEC is refused (check_refused), its message
# naming the key (the last part of SPEC's KEY).
check_run_refused() {
  local spec=$1 key=${1%%=*}
  shift
  "$AFSIM" run "$@" --set "$spec" -o "$TMP/bad.h5" 2>"$TMP/err" >/dev/null
  check_refused "$spec" $? "$TMP/err" "$TMP/bad.h5" "${key##*.}"
}

# check_blowup LABEL RC FILE: a run that blew up: exit status RC is 1, FILE's status is failed, and
# every sample of /A it kept is finite.
check_blowup() {
  check "[ $2 -eq 1 ]" "($1: exit $2)"
  check "attr '$3' status | grep -q '^failed'" "($1: status)"
  check "! h5dump -d /A '$3' | grep -qiE 'nan|inf'" "($1: a sample not finite)"
}

# h5same A B DATASET [H5DIFF-OPTION...]: DATASET has the same extent in files A and B, and h5diff finds no
# difference in it (h5diff alone exits 0 on datasets of different extents, "not comparable").
h5same() {
  local a=$1 b=$2 d=$3
  shift 3
  [ "$(h5dump -H -d "$d" "$a" | grep -m1 DATASPACE)" = "$(h5dump -H -d "$d" "$b" | grep -m1 DATASPACE)" ] &&
    h5diff "$@" "$a" "$b" "$d" "$d" >/dev/null
}

# check_resume NAME T_PART T ARGS...: afsim run ARGS to T_PART (TMP/part_NAME.h5) resumed to T equals
# one run of ARGS to T (TMP/full_NAME.h5) in /t, /A and /I, bit for bit.
check_resume() {
  local name=$1 tpart=$2 t=$3 d
  shift 3
  "$AFSIM" run "$@" --set time.T="$t" -o "$TMP/full_$name.h5"
  "$AFSIM" run "$@" --set time.T="$tpart" -o "$TMP/part_$name.h5"
  "$AFSIM" run --resume "$TMP/part_$name.h5" --set time.T="$t" --quiet
  check "[ $? -eq 0 ]" "($name: resume failed)"
  for d in /t /A /I; do
    check "h5same '$TMP/full_$name.h5' '$TMP/part_$name.h5' $d" "($name resume differs in $d)"
  done
}

# signal_after SECONDS SIGNAL COMMAND...: runs COMMAND in the background, sends it SIGNAL after
# SECONDS and waits for it; its exit status in rc.
signal_after() {
  local delay=$1 sig=$2 pid
  shift 2
  "$@" &
  pid=$!
  sleep "$delay"
  kill -"$sig" $pid
  wait $pid 2>/dev/null
  rc=$?
}

# have_mpi WHAT: whether the MPI checks WHAT can run: AFSIM was built with MPI (afsim --build-info
# says "mpi: yes") and mpirun is there; then MPIRUN is set (2 ranks; as root with
# --allow-run-as-root). Built without MPI (-DAFSIM_MPI=OFF): prints "skipped: WHAT (...)" and
# fails, so `if have_mpi WHAT; then ...; fi` skips exactly those checks. Built with MPI but no
# mpirun, or --build-info not saying either: a failure (bad), not a skip.
have_mpi() {
  local built
  built=$("$AFSIM" --build-info | sed -n 's/^mpi: //p')
  if [ "$built" = no ]; then
    echo "skipped: $1 (this afsim was built without MPI: -DAFSIM_MPI=OFF)"
    return 1
  fi
  if [ "$built" != yes ]; then
    bad "afsim --build-info does not say whether it was built with MPI ('$built'): $1 not tested"
    return 1
  fi
  if ! command -v mpirun >/dev/null 2>&1; then
    bad "mpirun not found, though this afsim was built with MPI: $1 not tested"
    return 1
  fi
  MPIRUN="mpirun --oversubscribe -np 2"
  [ "$(id -u)" = 0 ] && MPIRUN="mpirun --oversubscribe --allow-run-as-root -np 2"
  return 0
}
