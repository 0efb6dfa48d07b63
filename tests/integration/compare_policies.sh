#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# scripts/compare-policies.sh on a tiny configuration (a few seeds, two noise
# levels, one calibration row), so that its machinery cannot rot: every
# stage runs, every table and plot is written, and the scenario variants it
# generates are what they claim to be.
# usage: compare_policies.sh BIN_DIR SOURCE_DIR
set -u
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
die() { echo "FAIL $*"; fail=1; }

cd "$src" || exit 1
if ! scripts/compare-policies.sh --seeds 4 --table-seeds 2 --calibration-seeds 1 --noise 0,0.2 \
  --table-noise 0.1 --calibration-rows paper --out "$tmp/out" --img "$tmp/img" --bin "$bin" \
  >"$tmp/log" 2>&1; then
  cat "$tmp/log"
  echo "FAIL: compare-policies.sh exited non-zero"
  exit 1
fi
out=$tmp/out
policies=$("$bin/fbsched" policies --names | wc -l)

# Stats files: a header and one line per cell. Open and ideal run once, the
# others at each noise level.
cells=$((2 + (policies - 2) * 2))
for h in assigned measured; do
  f=$out/tails/h-$h-stats.csv
  [ "$(wc -l <"$f")" -eq $((cells + 1)) ] || die "$f: $(wc -l <"$f") lines, expected $((cells + 1))"
  [ "$(wc -l <"$out/tails/h-$h-runs.csv")" -eq $((cells * 4 + 1)) ] || die "$h runs: wrong line count"
  grep -q '^ffs,0.2,4,' "$f" || die "$f: no ffs r=0.2 cell over 4 seeds"
  grep -q '^ideal,0,4,' "$f" || die "$f: no ideal cell over 4 seeds"
done
grep -q 'h: measured' "$out/scenarios/paper-h-measured.yaml" || die "the measured-h variant does not set pid.h"
# The PID's h matters to ideal at r = 0: the two sweeps must differ.
a=$(grep '^ideal,' "$out/tails/h-assigned-stats.csv" | cut -d, -f4)
m=$(grep '^ideal,' "$out/tails/h-measured-stats.csv" | cut -d, -f4)
[ "$a" != "$m" ] || die "h assigned and measured give the same ideal error ($a): the variant had no effect"
# The load profiles: the paper's and each shipped variant of paper.yaml.
for p in paper step ramp150 bursty slow-cpu; do
  [ -s "$out/table/$p-stats.csv" ] || die "no table for the load profile $p"
  grep -q "^\*\*$p\*\* " "$out/tables.md" || die "tables.md has no section for the load profile $p"
done
# A run that diverges (the open loop on the step profile stops at diverge_above)
# is shown as such, never as the mean over the time it reached.
grep -q '^open,0,2,.*,2,0$' "$out/table/step-stats.csv" || die "step: open loop's 2 runs not counted as diverged (runs_diverged 2, runs_degraded 0)"
grep -q '^| open | – | diverged (2 of 2) | ' "$out/tables.md" || die "tables.md: step's open loop not shown as diverged"
for f in "$out/table/paper-stats.csv" "$out/calibration/zero_0.7_0.07_error-stats.csv" \
  "$out/calibration/bumpless_0.7_0.07_error-stats.csv"; do
  [ -s "$f" ] || die "$f is missing"
done

# The tables: every section, a row per cell.
t=$out/tables.md
for section in "Tail statistics" "Policies x load profiles" "Calibration" "Claims"; do
  grep -q "^## $section" "$t" || die "tables.md has no '$section' section"
done
grep -q '^| ffs | 0.2 | ' "$t" || die "tables.md: no ffs r=0.2 tail row"
grep -q '^| zero | 0.7 | 0.07 | error | ' "$t" || die "tables.md: no zero-start calibration row"
grep -q '^| bumpless | 0.7 | 0.07 | error | ' "$t" || die "tables.md: no bumpless calibration row"
grep -qwE 'nan|inf' "$t" && die "tables.md prints a non-finite number as digits"

# The plots: the tail plots, the comparison and Figs 5-8 per policy.
for p in tails-quantiles tails-above tails-survival compare-profiles policy-error-comparison; do
  [ -s "$tmp/img/$p.png" ] || die "$p.png is missing"
done
for p in $("$bin/fbsched" policies --names); do
  [ -s "$tmp/img/policy-$p-trajectory.png" ] || die "policy-$p-trajectory.png is missing"
  [ -s "$tmp/img/policy-$p-periods.png" ] || die "policy-$p-periods.png is missing"
done

# An unchanged variant (only renamed) runs the same bytes as the scenario it
# comes from, written elsewhere: its relative paths were resolved.
echo "$tmp/v/paper.yaml paper" | /usr/bin/python3 tools/compare.py variants deploy/scenarios/paper.yaml
"$bin/fbsched" simulate deploy/scenarios/paper.yaml --policy ffs-online --noise 0.1 --out "$tmp/r1" --quiet
"$bin/fbsched" simulate "$tmp/v/paper.yaml" --policy ffs-online --noise 0.1 --out "$tmp/r2" --quiet
cmp -s "$tmp/r1/trajectory.csv" "$tmp/r2/trajectory.csv" || die "the unchanged variant runs differently"

# Bad options fail with a message.
scripts/compare-policies.sh --calibration-rows some --bin "$bin" >"$tmp/err" 2>&1 && die "a bad option exited 0"
grep -q "calibration-rows must be all or paper" "$tmp/err" || die "no message for a bad option: $(cat "$tmp/err")"

[ $fail -eq 0 ] && echo "ok: compare-policies.sh on a tiny configuration ($(tail -n 1 "$tmp/log"))"
exit $fail
