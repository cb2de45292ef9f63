#!/bin/bash
# Fault injection (issue #11): a small tmpfs made by the test, filled to many levels, under
# a new run (to a name that holds a good earlier run) and under a --resume; every promise:
#   - exit 0 (it fitted) or 1 (a write failed), never 2 and never a signal;
#   - the final name keeps the good earlier run unless the new run completed;
#   - a file left behind (.part of a new run, or the resumed file under its own name) says
#     "failed: disk full" or its old status, and holds only samples actually written:
#     /t, /A, /I of one length, /t on the sampling grid, no row of zeros;
#   - a resume reserves its disk space first, or refuses (exit 2) leaving the file's bytes
#     as they were; a resumed file keeps every sample it had; freed of the filler, --resume completes
#     it with samples identical to an uninterrupted run (h5diff);
#   - no .part is left beside a resumed file.
# Skips (exit 77) when a tmpfs cannot be mounted (not root, or no mount permission).
# Arguments: the afsim binary, the source tree.
AFSIM=$1
SRC=$2
. "$SRC/tests/clitest.sh"
TMP=${AFSIM_TEST_TMP:-/tmp}/reliability_diskfull.$$
mkdir -p "$TMP/fs"
if ! mount -t tmpfs -o size=1600k tmpfs "$TMP/fs" 2>/dev/null; then
  echo "SKIP: cannot mount a tmpfs at $TMP/fs (needs root and mount permission)"
  rmdir "$TMP/fs" "$TMP"
  exit 77
fi
trap 'umount "$TMP/fs" 2>/dev/null; rm -rf "$TMP"' EXIT
FS=$TMP/fs
# a small fixed grid (domain.refine = off): the samples' sizes must be known in advance
RUN=(run "$SRC/examples/fig1b_pulsatory.ini" --set model.Pe=10 --set domain.N=64 --set domain.refine=off --set time.scheme=etdrk4
     --set output.every=0.05 --quiet)

# consistent FILE [MIN_SAMPLES [UNEVEN]]: one length for /t, /A, /I; /t = k * 0.05; no row of
# zeros. UNEVEN (a run that failed on a full disk and may not have been able to cut every
# dataset back, as its message says): the datasets may differ in length; the samples that count
# are those present in all of them (what afsim's readers read), and those must be good.
consistent() {
  local f=$1 min=${2:-0} uneven=${3:-}
  local nt na ni n
  nt=$(h5ls "$f/t" 2>/dev/null | sed -n 's/.*{\([0-9]*\)\/.*/\1/p')
  na=$(h5ls "$f/A" 2>/dev/null | sed -n 's/.*{\([0-9]*\)\/.*/\1/p')
  ni=$(h5ls "$f/I" 2>/dev/null | sed -n 's/.*{\([0-9]*\)\/.*/\1/p')
  [ -n "$nt" ] && [ -n "$na" ] && [ -n "$ni" ] || return 1
  if [ -z "$uneven" ]; then [ "$nt" = "$na" ] && [ "$nt" = "$ni" ] || return 1; fi
  n=$nt; [ "$na" -lt "$n" ] && n=$na; [ "$ni" -lt "$n" ] && n=$ni
  [ "$n" -ge "$min" ] || return 1
  [ "$n" -eq 0 ] && return 0
  h5dump -A 0 -d /t -y -w 0 -m %.17g "$f" | sed -n '/DATA {/,/}/p' | tr ',' '\n' | grep -E '^ *-?[0-9]' | head -n "$n" |
    awk 'BEGIN{bad=0} {if ($1 < (NR-1)*0.05 - 1e-9 || $1 > (NR-1)*0.05 + 1e-9) bad=1} END{exit bad}' || return 1
  # A is near 1 everywhere (Pe = 10 decays to the homogeneous state): a zero means a missing row
  h5dump -A 0 -d /A -y -w 0 "$f" | sed -n '/DATA {/,/}/p' | tr ',' '\n' | grep -E '^ *-?[0-9]' | head -n $((n * 64)) |
    awk 'BEGIN{bad=0} {if ($1 < 0.5) bad=1} END{exit bad}'
}
nsamples() { h5ls "$1/t" 2>/dev/null | sed -n 's/.*{\([0-9]*\)\/.*/\1/p'; }
fill_to() { rm -f "$FS/filler"; local free; free=$(df -k --output=avail "$FS" | tail -1); [ "$free" -gt "$1" ] &&
  dd if=/dev/zero of="$FS/filler" bs=1k count=$((free - $1)) 2>/dev/null; true; }

# references, written outside the small file system
"$AFSIM" "${RUN[@]}" --set time.T=5 -o "$TMP/early.h5" 2>/dev/null
"$AFSIM" "${RUN[@]}" --set time.T=40 -o "$TMP/straight.h5" 2>/dev/null
"$AFSIM" "${RUN[@]}" --set time.T=20 -o "$TMP/half.h5" 2>/dev/null
check '[ "$(attr "$TMP/straight.h5" status)" = complete ] && consistent "$TMP/straight.h5" 801' "reference run"
early_sum=$(md5sum < "$TMP/early.h5")
half_sum=$(md5sum < "$TMP/half.h5")
refused=0

# 1. a new run (T = 40: one chunk of 801 samples per field) onto the name of a good run, with
#    --force: no pre-flight size check and no reservation, so the writes do fail
levels=0
for left in 0 8 24 64 128 256 384 512 768 1024 1200; do
  rm -f "$FS"/*
  cp "$TMP/early.h5" "$FS/run.h5"
  fill_to "$left"
  "$AFSIM" "${RUN[@]}" --set time.T=40 -o "$FS/run.h5" --force 2>"$TMP/err" # --force: no size check, no reservation
  rc=$?
  levels=$((levels + 1))
  if [ $rc -eq 0 ]; then
    check '[ "$(attr "$FS/run.h5" status)" = complete ] && consistent "$FS/run.h5" 801' "new run, $left kB left, rc 0"
    check '[ ! -e "$FS/run.h5.part" ]' "new run, $left kB left: .part after success"
  else
    check '[ $rc -eq 1 ]' "new run, $left kB left: exit $rc ($(tail -c 300 "$TMP/err"))"
    check '[ "$(md5sum < "$FS/run.h5")" = "$early_sum" ]' "new run, $left kB left: the good earlier run was touched"
    if [ -e "$FS/run.h5.part" ]; then
      s=$(attr "$FS/run.h5.part" status)
      check '[[ "$s" == "failed: disk full"* ]] || [ -z "$s" ]' "new run, $left kB left: status '$s'"
      uneven=; grep -q "could not cut the file back" "$TMP/err" && uneven=uneven
      if [ -n "$s" ]; then check 'consistent "$FS/run.h5.part" 1 $uneven' "new run, $left kB left: .part inconsistent"; fi
    fi
    check 'grep -q "disk full" "$TMP/err"' "new run, $left kB left: message $(tail -c 200 "$TMP/err")"
  fi
done

# 2. a resume (T = 20 -> 40) of a complete run on the small file system: refused before
#    anything changes (pre-flight estimate, or the reservation), or it goes through
for left in 0 32 256 512 768; do
  rm -f "$FS"/*
  cp "$TMP/half.h5" "$FS/res.h5"
  fill_to "$left"
  "$AFSIM" "${RUN[@]}" --set time.T=40 --resume "$FS/res.h5" 2>"$TMP/err"
  rc=$?
  levels=$((levels + 1))
  check '[ $rc -eq 0 ] || [ $rc -eq 1 ] || [ $rc -eq 2 ]' "resume, $left kB left: exit $rc ($(tail -c 300 "$TMP/err"))"
  if [ $rc -eq 2 ]; then # refused before writing: no room to reserve; the file as it was
    refused=$((refused + 1))
    check '[ "$(md5sum < "$FS/res.h5")" = "$half_sum" ] && grep -Eq "cannot reserve|are free" "$TMP/err"' \
      "resume, $left kB left: refused but changed ($(tail -c 200 "$TMP/err"))"
  fi
  check '[ -e "$FS/res.h5" ] && [ ! -e "$FS/res.h5.part" ]' "resume, $left kB left: the file moved"
  s=$(attr "$FS/res.h5" status)
  check '[ "$s" = complete ] || [[ "$s" == "failed: disk full"* ]]' "resume, $left kB left: status '$s'"
  check 'consistent "$FS/res.h5" 401' "resume, $left kB left: inconsistent or lost samples"
  check 'h5same "$FS/res.h5" "$TMP/half.h5" /x -q -d 0' "resume, $left kB left: grid changed"
  # freed of the filler, the resume completes it exactly
  rm -f "$FS/filler"
  "$AFSIM" "${RUN[@]}" --set time.T=40 --resume "$FS/res.h5" 2>"$TMP/err"
  check '[ $? -eq 0 ] && [ "$(attr "$FS/res.h5" status)" = complete ]' "resume, $left kB left, then freed ($(tail -c 300 "$TMP/err"))"
  check 'h5same "$FS/res.h5" "$TMP/straight.h5" /A -q && h5same "$FS/res.h5" "$TMP/straight.h5" /t -q' \
    "resume, $left kB left, then freed: samples differ from an uninterrupted run"
done

# 3. figures onto the full file system: a complete PNG or none, never a truncated one
png_ok() { [ "$(tail -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "49454e44ae426082" ]; }
for left in 0 4 12; do
  rm -f "$FS"/*
  fill_to "$left"
  "$AFSIM" "${RUN[@]}" --set time.T=5 -o "$TMP/fig.h5" --png "$FS/k.png" 2>"$TMP/err"
  rc=$?
  levels=$((levels + 1))
  check '[ $rc -eq 1 ] && [ ! -e "$FS/k.png" ] && grep -q "disk full" "$TMP/err"' "--png, $left kB left: exit $rc"
  "$AFSIM" analyze "$TMP/fig.h5" --png-prefix "$FS/an" >/dev/null 2>"$TMP/err"
  rc=$?
  check '[ $rc -ne 0 ] && [ $rc -ne 2 ]' "analyze --png-prefix, $left kB left: exit $rc"
  for f in "$FS"/*.png; do [ -e "$f" ] && check 'png_ok "$f"' "analyze --png-prefix, $left kB left: truncated $f"; done
  check '[ -z "$(ls "$FS" | grep -v filler | grep -v "\.png$")" ]' "figures, $left kB left: temporary files left: $(ls "$FS")"
done

echo "disk-full levels: $levels (resumes refused for want of space to reserve: $refused); $pass passed, $fail failed"
[ $fail -eq 0 ]
