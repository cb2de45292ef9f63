#!/usr/bin/env python3
"""Functions over 80 lines outside tests/ (issue #12: "no function over 80 lines outside
tests"). Counts from a top-level signature line to the closing brace of its body, for every
.c file git tracks (or every .c file below the folder when it is not a checkout).
Usage: funclen.py SOURCE_DIR [LIMIT]. Exit 1 and a list when one is longer, else 0."""
import os
import re
import subprocess
import sys

SIG = re.compile(r'^(static\s+|inline\s+)*[A-Za-z_][\w\s\*]*\b(\w+)\s*\(')


def c_files(src):
    try:
        out = subprocess.run(["git", "-C", src, "ls-files", "*.c"], capture_output=True, text=True, check=True)
        files = out.stdout.split()
    except (OSError, subprocess.CalledProcessError):
        files = [os.path.relpath(os.path.join(d, f), src) for d, _, fs in os.walk(src) for f in fs if f.endswith(".c")]
    return [f for f in files if not f.startswith(("tests/", "build"))]


def long_functions(path, limit):
    lines = open(path, errors="replace").read().split("\n")
    i, found = 0, []
    while i < len(lines):
        line = lines[i]
        m = SIG.match(line)
        if not m or line.rstrip().endswith(";") or line.startswith(("typedef", "struct ", "#")) or \
                "=" in line.split("(")[0]:
            i += 1
            continue
        j, body = i, False
        while j < len(lines) and j < i + 8:  # the signature may span lines; its body opens with {
            if lines[j].rstrip().endswith(";"):
                break
            if lines[j].rstrip().endswith("{") or lines[j].strip() == "{":
                body = True
                break
            j += 1
        if not body:
            i += 1
            continue
        depth, k = 0, j
        for k in range(j, len(lines)):
            depth += lines[k].count("{") - lines[k].count("}")
            if depth <= 0:
                break
        if k - i + 1 > limit:
            found.append((k - i + 1, m.group(2), i + 1))
        i = k + 1
    return found


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "."
    limit = int(sys.argv[2]) if len(sys.argv) > 2 else 80
    bad = [(n, f, line, name) for f in c_files(src) for n, name, line in long_functions(os.path.join(src, f), limit)]
    for n, f, line, name in sorted(bad, reverse=True):
        print(f"{f}:{line}: {name}: {n} lines (limit {limit})")
    print(f"{len(bad)} function(s) over {limit} lines outside tests/")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
