#!/usr/bin/env bash
# The path a user takes through `maggi-gen simulate` (issue 11 item 1, issue 13 "cache damage"):
# a cold cache runs the tape evaluator at once and leaves the compiled object behind (a
# detached background compile); the next run uses it; both write the same CSV to the scene's
# tolerance; a truncated or garbage model.so, header memo or tape memo is detected, rebuilt and
# named in the output, never exit 3.
set -u
gen=$1 src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export MAGGI_CACHE_DIR=$dir/cache
fail() { echo "FAIL: $*"; exit 1; }
scene=$src/models/scenes/sled_free.yaml

"$gen" simulate "$scene" -o "$dir/cold.csv" >"$dir/out" 2>&1 || fail "cold run: $(cat "$dir/out")"
grep -q "backend   interpreted: auto: no compiled object" "$dir/out" || fail "cold run is not interpreted: $(cat "$dir/out")"
# the background compile fills the cache (wait up to 5 minutes on a loaded machine)
for _ in $(seq 300); do
  ls "$dir"/cache/sled-*/model.so >/dev/null 2>&1 && break
  sleep 1
done
so=$(ls "$dir"/cache/sled-*/model.so) || fail "the background compile left no model.so"
"$gen" simulate "$scene" -o "$dir/warm.csv" >"$dir/out" 2>&1 || fail "warm run: $(cat "$dir/out")"
grep -q "backend   compiled: auto: the cached object" "$dir/out" || fail "warm run is not compiled: $(cat "$dir/out")"
# the two CSVs agree to the scene's tolerance (rtol 1e-10: columns within 1e-8 absolute here,
# states of order 1-20)
paste -d, "$dir/cold.csv" "$dir/warm.csv" | awk -F, 'NR > 1 { h = NF / 2; for (i = 1; i <= h; ++i) {
  d = $i - $(i + h); if (d < 0) d = -d; if (d > 1e-8) { print "row " NR " column " i ": " $i " vs " $(i + h); bad = 1 } } }
  END { exit bad }' || fail "interpreted and compiled trajectories differ"

"$gen" simulate "$scene" --backend interpreted -q || fail "--backend interpreted"
"$gen" simulate "$scene" --backend nonsense -q 2>/dev/null
[ $? -eq 2 ] || fail "an unknown backend is not a usage error"

# damage: a truncated object
head -c 1000 "$so" >"$dir/half" && cp "$dir/half" "$so"
"$gen" simulate "$scene" --backend compiled >"$dir/out" 2>&1 || fail "exit $? on a truncated model.so: $(cat "$dir/out")"
grep -q "was damaged (cannot load" "$dir/out" || fail "a truncated model.so is not reported: $(cat "$dir/out")"
"$gen" simulate "$scene" --backend compiled >"$dir/out" 2>&1 || fail "after the rebuild"
grep -q "backend   compiled: the cached object" "$dir/out" || fail "the rebuilt object is not reused: $(cat "$dir/out")"
# garbage object, seen by auto: the evaluator runs, the object is rebuilt in the background
echo garbage >"$so"
"$gen" simulate "$scene" >"$dir/out" 2>&1 || fail "exit $? on a garbage model.so: $(cat "$dir/out")"
grep -q "was damaged" "$dir/out" || fail "a garbage model.so is not reported: $(cat "$dir/out")"
# damaged memos of the header and the tape
for f in "$dir"/cache/headers/*; do echo garbage >"$f"; done
"$gen" simulate "$scene" --backend interpreted >"$dir/out" 2>&1 || fail "exit $? on damaged memos: $(cat "$dir/out")"
grep -q "warning: damaged cache entry" "$dir/out" || fail "damaged memos are not reported: $(cat "$dir/out")"
"$gen" simulate "$scene" --backend interpreted >"$dir/out" 2>&1 || fail "after re-deriving"
grep -q "damaged" "$dir/out" && fail "the memos were not replaced: $(cat "$dir/out")"
# two scene files that differ in initial state, inputs, t_end, tolerances and name: one object,
# also when the second run derives its header anew (its memo removed)
mkdir "$dir/scenes"
sed "s|^model: .*|model: $src/models/sled.yaml|" "$scene" >"$dir/scenes/one.yaml"
sed -e "s|^model: .*|model: $src/models/sled.yaml|" -e "s|^initial: .*|initial: {x: 1, y: 2, phi: 0.5, v: 0.7, w: 1.0}|" \
    -e "s|^t_end: .*|t_end: 3|" -e "s|rtol: 1e-10|rtol: 1e-8|" "$scene" >"$dir/scenes/two.yaml"
cmp -s "$dir/scenes/one.yaml" "$dir/scenes/two.yaml" && fail "the two scenes are the same"
"$gen" simulate "$dir/scenes/one.yaml" --backend compiled >"$dir/out" 2>&1 || fail "scene one: $(cat "$dir/out")"
rm -rf "$dir/cache/headers"
"$gen" simulate "$dir/scenes/two.yaml" --backend compiled >"$dir/out" 2>&1 || fail "scene two: $(cat "$dir/out")"
grep -q "backend   compiled: the cached object" "$dir/out" || fail "scene two compiled again: $(cat "$dir/out")"
echo "ok"
