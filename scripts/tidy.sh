#!/usr/bin/env bash
# clang-tidy (the repo's .clang-tidy) over fbsched's own translation units: every
# src/**/*.cpp and components/**/*.cpp in a build's compile_commands.json, and the project
# headers they include. Generated code in the build tree and tests are not checked.
# Fails on any warning.
#
#   scripts/tidy.sh [BUILD_DIR] [FILE_REGEX]
#
# BUILD_DIR defaults to build/ci (configure it first: cmake --preset ci); FILE_REGEX narrows
# the translation units (e.g. 'src/sim/'). The whole tree (62 units) took 620 s on 2 cores (Eigen-heavy
# units dominate), so it is a script and not a ctest test; ctest's style.clang_tidy runs it on
# a small set of units.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build/ci}"
filter="${2:-}"
tidy="${CLANG_TIDY:-$(command -v clang-tidy-14 || command -v clang-tidy || true)}"
if [ -z "$tidy" ]; then
  echo "tidy.sh: clang-tidy not found" >&2
  exit 2
fi
db="$build/compile_commands.json"
if [ ! -f "$db" ]; then
  echo "tidy.sh: $db not found (configure $build first)" >&2
  exit 2
fi
mapfile -t files < <(python3 - "$db" "$root" "$filter" <<'PY'
import json, re, sys
db, root, flt = sys.argv[1], sys.argv[2], sys.argv[3]
seen = set()
for e in json.load(open(db)):
    f = e["file"]
    rel = f[len(root) + 1:] if f.startswith(root + "/") else None
    if rel is None or not re.match(r"(src|components)/.*\.cpp$", rel):
        continue
    if flt and not re.search(flt, rel):
        continue
    if f not in seen:
        seen.add(f)
        print(f)
PY
)
if [ ${#files[@]} -eq 0 ]; then
  echo "tidy.sh: no translation units match" >&2
  exit 2
fi
jobs="${TIDY_JOBS:-$(nproc)}"
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
start=$(date +%s)
# The build uses GCC; -Wno-unknown-warning-option keeps GCC-only flags (-Wno-restrict) quiet.
printf '%s\n' "${files[@]}" |
  xargs -P "$jobs" -n 1 nice "$tidy" -p "$build" --quiet \
    --extra-arg=-Wno-unknown-warning-option >"$log" 2>/dev/null || true
warnings=$(grep -cE '^[^ ].*: (warning|error): ' "$log" || true)
cat "$log"
echo "tidy.sh: ${#files[@]} translation units, $warnings warnings, $(( $(date +%s) - start )) s"
[ "$warnings" -eq 0 ]
