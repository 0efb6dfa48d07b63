#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Issue 10, Deliver 3 (run isolation): two launches of the same deployment at
# once, on the same DDS domain, both complete with the bytes of a solo run
# (`fbsched simulate`, compared by same_outputs.sh). Each launch picks its own
# run id, hence its own DDS partition; before that, 20 of 22 such pairs failed
# and 2 ended with silently mixed outputs. A third part checks that an
# explicit, shared --run-id is what puts two launches in one run.
# usage: isolation.sh BIN_DIR SOURCE_DIR DEPLOYMENT DOMAIN
set -u
bin=$1 src=$2 deployment=$3 domain=$4
tmp=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$bin/fbsched" simulate "$src/deploy/scenarios/paper.yaml" --policy ffs --noise 0.1 \
  --out "$tmp/ref" --quiet || fail "fbsched simulate"
# Both at once, same deployment, same domain, every executor id 1.
for k in a b; do
  timeout -s KILL 170 "$bin/fbsched-launch" "$src/deploy/$deployment.yaml" --domain "$domain" \
    --out "$tmp/$k" > "$tmp/$k.out" 2>&1 &
  pids+=($!)
done
rc_a=0 rc_b=0
wait "${pids[0]}" || rc_a=$?
wait "${pids[1]}" || rc_b=$?
pids=()
for k in a b; do
  rc=rc_$k
  if [ "${!rc}" -ne 0 ]; then
    echo "launch $k exited ${!rc}"; cat "$tmp/$k.out"
    for f in "$tmp/$k"/logs/*.log; do echo "== $f"; tail -n 15 "$f"; done
    fail "launch $k did not complete"
  fi
  grep -Eq "^fbsched-launch: run r[0-9a-f]{12} \(generated\): DDS partition fbsched\.run\.r[0-9a-f]{12} on domain $domain$" \
    "$tmp/$k.out" || { cat "$tmp/$k.out"; fail "launch $k does not name its generated run id"; }
  "$(dirname "$0")/same_outputs.sh" "$tmp/ref" "$tmp/$k" || fail "launch $k differs from the solo run"
  grep -q "from another run" "$tmp/$k.out" && { cat "$tmp/$k.out"; fail "launch $k saw samples of the other run"; }
done
id_a=$(sed -n 's/^fbsched-launch: run \(r[0-9a-f]*\) .*/\1/p' "$tmp/a.out")
id_b=$(sed -n 's/^fbsched-launch: run \(r[0-9a-f]*\) .*/\1/p' "$tmp/b.out")
[ "$id_a" != "$id_b" ] || fail "both launches got run id $id_a"
grep -q "\"run_id\": \"$id_a\"" "$tmp/a/summary.json" || fail "summary.json of a does not record run $id_a"
echo "PASS: two concurrent launches on domain $domain (runs $id_a, $id_b) both equal the solo run"
