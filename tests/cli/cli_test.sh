#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The command-line contract of one executable (or subcommand), docs/cli.md:
#   1. EXE PREFIX --help exits 0 with a usage line, and every option it lists has a description;
#   2. EXE --version exits 0, first line "<name> (fbsched) <version>";
#   3. EXE PREFIX --no-such-option exits 2 with exactly one line on stderr naming the option;
#   4. EXE PREFIX ARGS (which use --opt=value, if the command has options) exits EXPECT_RC with output matching EXPECT_REGEX.
# usage: cli_test.sh EXE EXPECT_RC EXPECT_REGEX [PREFIX...] -- ARGS...
# EXPECT_REGEX: extended regexes joined by " && ", each matching a line of the output.
# @TMP@ in PREFIX, ARGS or EXPECT_REGEX stands for a fresh temporary directory.
set -u
exe=$1 want_rc=$2 want=$3
shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=() args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do prefix+=("${1//@TMP@/$tmp}"); shift; done
[ $# -gt 0 ] && shift
for a in "$@"; do args+=("${a//@TMP@/$tmp}"); done
want=${want//@TMP@/$tmp}
name=$(basename "$exe")
fail=0
bad() { echo "FAIL $name ${prefix[*]:-}: $*"; fail=1; }

# 1. --help
out=$(timeout 20 "$exe" "${prefix[@]}" --help 2>"$tmp/err"); rc=$?
if [ $rc -ne 0 ]; then bad "--help exit $rc: $(cat "$tmp/err")"; fi
printf '%s\n' "$out" | grep -q '^Usage: ' || bad "--help has no 'Usage:' line: $out"
printf '%s\n' "$out" | grep -q '^Exit status: 0 success' || bad "--help does not give the exit codes"
# An option line is "  --name[ METAVAR]  description"; a long name may put the description on
# the next, indented line.
undescribed=$(printf '%s\n' "$out" | awk '
  pending { if ($0 !~ /^                    +[^ ]/) print pending; pending = "" }
  /^  -/ { line = $0; sub(/^  +/, "", line)
           if (line !~ /[^ ]  +[^ ]/) pending = $0 }
  END { if (pending) print pending }')
[ -z "$undescribed" ] || bad "options without a description: $undescribed"
noptions=$(printf '%s\n' "$out" | grep -c '^  -')
[ "$noptions" -ge 1 ] || bad "--help lists $noptions options: $out"

# 2. --version
out=$(timeout 20 "$exe" --version 2>&1); rc=$?
[ $rc -eq 0 ] || bad "--version exit $rc: $out"
first=$(printf '%s\n' "$out" | head -n 1)
[[ "$first" == "$name (fbsched) "* ]] || bad "--version first line '$first'"

# 3. an unknown option
out=$(timeout 20 "$exe" "${prefix[@]}" --no-such-option 2>"$tmp/err"); rc=$?
err=$(cat "$tmp/err")
[ $rc -eq 2 ] || bad "unknown option: exit $rc, want 2"
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || bad "unknown option: not one line on stderr: $err"
[[ "$err" == *--no-such-option* ]] || bad "unknown option: the error does not name it: $err"
[ -z "$out" ] || bad "unknown option: printed on stdout: $out"

# 4. --opt=value
# (A command without options of its own, such as `fbsched policies`, gives no ARGS.)
if [ ${#args[@]} -gt 0 ]; then
  printf '%s\n' "${args[@]}" | grep -q '^--[a-z-]*=' || bad "the case gives no --opt=value"
fi
out=$(cd "$tmp" && timeout 60 "$exe" "${prefix[@]}" "${args[@]}" 2>&1); rc=$?
[ $rc -eq "$want_rc" ] || bad "${args[*]}: exit $rc, want $want_rc: $out"
while IFS= read -r pattern; do
  printf '%s\n' "$out" | grep -Eq -- "$pattern" || bad "${args[*]}: no line matches /$pattern/: $out"
done < <(printf '%s\n' "$want" | sed 's/ && /\n/g')

[ $fail -eq 0 ] && echo "ok $name ${prefix[*]:-}"
exit $fail
