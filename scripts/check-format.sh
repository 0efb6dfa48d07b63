#!/usr/bin/env bash
# clang-format (the repo's .clang-format) over every tracked *.cpp, *.hpp and *.h in src/,
# components/, tests/, python/ and examples/: prints each file that is not formatted and fails
# if any is.
# Fix with: git ls-files -- 'src/*' ... | xargs clang-format -i  (see the line below).
# Exits 77 (ctest: skipped) when clang-format or a git checkout is missing.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
fmt="${CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format || true)}"
[ -n "$fmt" ] || { echo "check-format.sh: clang-format not found"; exit 77; }
cd "$root"
git rev-parse --git-dir >/dev/null 2>&1 || { echo "check-format.sh: not a git checkout"; exit 77; }
mapfile -t files < <(git ls-files -- 'src/*.cpp' 'src/*.hpp' 'src/*.h' 'components/*.cpp' \
  'components/*.hpp' 'components/*.h' 'tests/*.cpp' 'tests/*.hpp' 'tests/*.h' 'python/*.cpp' \
  'examples/*.cpp')
existing=()
for f in "${files[@]}"; do
  [ -f "$f" ] && existing+=("$f")  # a file deleted in the work tree is still in the index
done
# One clang-format call for all files; it names each unformatted file in its diagnostics.
mapfile -t bad < <("$fmt" --dry-run --Werror "${existing[@]}" 2>&1 |
  sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: .*clang-format.*/\1/p' | sort -u)
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not clang-formatted: %s\n' "${bad[@]}"
  echo "check-format.sh: ${#bad[@]} of ${#existing[@]} files; fix with: clang-format -i ${bad[*]}"
  exit 1
fi
echo "check-format.sh: ${#existing[@]} files formatted"
