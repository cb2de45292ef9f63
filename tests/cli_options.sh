#!/usr/bin/env bash
# The option table of every subcommand (app/cli_opt.h) against its help: every option (and
# every other name) that `afsim help CMD` lists is accepted by the parser, a value option
# without its value says so, an unknown option exits 2 naming the nearest option, and the
# options echoed in JSON (boundary, phase, galerkin) carry the values given. So the table,
# the help and the parser cannot drift apart.
# usage: cli_options.sh AFSIM SRCDIR
set -u
AFSIM=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
TMP=$(mktemp -d "${AFSIM_TEST_TMP:-/tmp}/cli_options.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
source "$(dirname "$0")/clitest.sh"
cd "$TMP" || exit 1

COMMANDS="run sweep lsa boundary phase galerkin analyze bifurcation plot movie paper"
# every command of the dispatch table is here
"$AFSIM" --help | sed -n '/^commands:/,/^$/p' | awk 'NF > 1 { print $1 }' | sort > listed.txt
echo "$COMMANDS" | tr ' ' '\n' | sort > tested.txt
check "cmp -s listed.txt tested.txt" "(commands of afsim --help: $(tr '\n' ' ' < listed.txt))"

# The option lines of a help text: "NAME META main" (META "-" for a flag), then the other names
# of a row ("(also X, Y)" at the end of its text): "NAME META alias".
options_of() {
  awk '
    /^  -/ { name = $1; meta = ($2 != "" && substr($0, length("  " name) + 1, 2) == " " substr($2, 1, 1)) ? $2 : ""
             print name, (meta == "" ? "-" : meta), "main" }
    /\(also [^)]*\)$/ { s = $0; sub(/.*\(also /, "", s); sub(/\)$/, "", s); n = split(s, al, /, /)
                        for (k = 1; k <= n; k++) print al[k], (meta == "" ? "-" : meta), "alias" }' "$1"
}

for cmd in $COMMANDS; do
  "$AFSIM" help "$cmd" > help.txt 2>&1
  rc=$?
  "$AFSIM" "$cmd" --help > help2.txt 2>&1
  check "[ $rc -eq 0 ] && cmp -s help.txt help2.txt && grep -q '^usage: afsim $cmd' help.txt" "(help $cmd)"
  options_of help.txt > opts.txt
  check "[ \$(wc -l < opts.txt) -ge 3 ]" "($cmd: no options in its help)"
  flags=""
  while read -r name meta _; do
    if [ "$meta" = - ]; then
      flags="$flags $name"
      continue
    fi
    # a value option as the last argument: the parser knows it and asks for its value
    "$AFSIM" "$cmd" "$name" > out.txt 2> err.txt
    rc=$?
    check "[ $rc -eq 2 ] && [ \$(wc -l < err.txt) -eq 1 ] && grep -q -- '$name needs' err.txt" \
      "($cmd $name: exit $rc: $(cat err.txt))"
  done < opts.txt
  # every flag, then an unknown option: the error is about the unknown one
  # shellcheck disable=SC2086
  "$AFSIM" "$cmd" $flags --zz-no-such-option > out.txt 2> err.txt
  rc=$?
  check "[ $rc -eq 2 ] && grep -q \"unknown.* option '--zz-no-such-option'\" err.txt && ! grep -q 'did you mean' err.txt" \
    "($cmd$flags --zz-no-such-option: exit $rc: $(cat err.txt))"
  # each option's name with its last letter dropped: exit 2, "did you mean NAME?"
  while read -r name meta alias; do
    letters=${name##*-}
    [ "$alias" = main ] && [ ${#name} -ge 6 ] && [ ${#letters} -ge 2 ] || continue
    typo=${name%?}
    "$AFSIM" "$cmd" "$typo" > out.txt 2> err.txt
    rc=$?
    check "[ $rc -eq 2 ] && grep -q -- \"option '$typo'.*; did you mean $name?\$\" err.txt" \
      "($cmd $typo: exit $rc: $(cat err.txt))"
  done < opts.txt
done

# an unknown option under --json: {"error": ...} naming it, the hint in the message
"$AFSIM" lsa --nmaxx 3 --json > out.json 2> err.txt
check "[ $? -eq 2 ] && grep -q '\"key\": \"--nmaxx\".*did you mean --nmax?' out.json" "(lsa --nmaxx --json: $(cat out.json))"
# --name=value is the same as --name value
"$AFSIM" boundary --vary=Pe --scan=50 --tol=1e-6 --json > eq.json && "$AFSIM" boundary --vary Pe --scan 50 --tol 1e-6 --json > sp.json
check "[ -s eq.json ] && cmp -s <(sed 's/\"wall_s\": [^,}]*//' eq.json) <(sed 's/\"wall_s\": [^,}]*//' sp.json)" "(--name=value)"

# --- the JSON echo of options comes from the same table ---
"$AFSIM" boundary --vary Pe --from 1 --to 150 --scan 50 --tol 1e-6 --json > b.json
check "grep -q '\"from\": 1, \"to\": 150, \"tol\": 9.9999999999999995e-07, \"scan\": 50, \"rule\"' b.json" "(boundary echo: $(cat b.json))"
"$AFSIM" boundary --vary Pe --json > b0.json
check "grep -q '\"from\": 0, \"to\": 200, \"tol\": 1e-08, \"scan\": 200,' b0.json" "(boundary defaults echoed: $(cat b0.json))"
"$AFSIM" phase --x R:0:4:3 --y Pe:0:10:3 -o p.h5 --json > p.json
check "grep -q '\"file\": \"p.h5\", \"png\": null, \"wall_s\"' p.json" "(phase echo: $(cat p.json))"
"$AFSIM" galerkin --modes 2 --mean --set time.T=1 --json > g.json
check "grep -q '^{\"status\": \"complete\", \"modes\": 2, \"variant\": \"projected\", \"mean\": true, \"stress\"' g.json" \
  "(galerkin echo: $(head -c 200 g.json))"

echo "cli_options: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
