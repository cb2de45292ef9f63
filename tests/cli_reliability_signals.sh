#!/bin/bash
# SIGTERM while opening a file (issue #11, docs/reliability.md): an input that blocks the
# open (a FIFO with no writer, so open(2) waits in the kernel) must not make afsim
# unkillable; SIGTERM ends it promptly with 143 and leaves no file behind. A FIFO given
# as a run file is refused at once (exit 2), before anything opens it.
# Arguments: the afsim binary, the source tree.
AFSIM=$1
SRC=$2
. "$SRC/tests/clitest.sh"
TMP=$(mktemp -d "${AFSIM_TEST_TMP:-/tmp}/cli_signals.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
mkfifo run.h5 config.ini || exit 1

# waited PID SECONDS: waits up to SECONDS for PID; rc = its exit code, or "running" (then it is killed)
waited() {
  local i
  for ((i = 0; i < $2 * 10; i++)); do
    if ! kill -0 "$1" 2>/dev/null; then
      wait "$1"
      rc=$?
      return
    fi
    sleep 0.1
  done
  kill -KILL "$1" 2>/dev/null
  wait "$1" 2>/dev/null
  rc=running
}
fifos_intact() { [ -p run.h5 ] && [ -p config.ini ]; }
only_fifos() { [ "$(ls -A | grep -v '^err$' | tr '\n' ' ')" = "config.ini run.h5 " ]; }

# 1. a FIFO as the run file of analyze and --resume: exit 2 at once, naming it
for cmd in "analyze run.h5" "run --resume run.h5 --quiet"; do
  # shellcheck disable=SC2086
  "$AFSIM" $cmd >/dev/null 2>err &
  waited $! 5
  check '[ "$rc" = 2 ] && grep -q "not a regular file" err && fifos_intact && only_fifos' "($cmd: exit $rc: $(cat err))"
done

# 2. blocked opening a FIFO configuration: SIGTERM ends the process within 2 s, exit 143,
#    no output (nor .part, nor journal) left
for cmd in "run config.ini -o out.h5 --quiet" "sweep config.ini --vary model.Pe=10,20 -o sw.h5 --quiet" \
           "lsa config.ini"; do
  # shellcheck disable=SC2086
  "$AFSIM" $cmd >/dev/null 2>err &
  pid=$!
  sleep 1
  blocked=0
  kill -0 $pid 2>/dev/null && blocked=1 # still in the open
  kill -TERM $pid 2>/dev/null
  waited $pid 2
  check '[ $blocked = 1 ]' "($cmd: ended before SIGTERM)"
  check '[ "$rc" = 143 ] && fifos_intact && only_fifos' "($cmd: exit $rc after SIGTERM: $(cat err); $(ls -A))"
done

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
