#!/usr/bin/env bash
# Issue 13, the path a user takes: every file in models/invalid/ through `maggi-gen MODEL -o` and
# every file in models/scenes/invalid/ through `maggi-gen simulate SCENE -o --plot`, from an empty
# compile cache. Each must exit 1 with `file:line:col: error:` and a hint, and leave every output as
# it was. Then the runtime limits and the all-or-none outputs of both commands.
set -u
gen=$1 src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export MAGGI_CACHE_DIR=$dir/cache  # empty: nothing a previous run compiled
fail() { echo "FAIL: $*"; exit 1; }
located() {  # FILE ERRFILE: the first error is FILE:LINE:COL: error: ... with a hint
  grep -qE "^$(printf '%s' "$1" | sed 's/[.[\*^$/]/\\&/g'):[0-9]+:[0-9]+: error: " "$2" || fail "$1: no located error: $(head -3 "$2")"
  grep -q "^  hint: ." "$2" || fail "$1: no hint: $(head -3 "$2")"
}

n=0
for f in "$src"/models/invalid/*.yaml; do
  echo keep >"$dir/out.hpp"
  timeout 120 "$gen" "$f" -o "$dir/out.hpp" --stats "$dir/out.json" -q 2>"$dir/err"
  code=$?
  [ $code -eq 1 ] || fail "$f: exit $code (expected 1): $(head -3 "$dir/err")"
  located "$f" "$dir/err"
  [ "$(cat "$dir/out.hpp")" = keep ] || fail "$f: the existing header was replaced"
  [ ! -e "$dir/out.json" ] || fail "$f: stats written on error"
  n=$((n + 1))
done
echo "models/invalid: $n files, each a located error with a hint"

n=0
for f in "$src"/models/scenes/invalid/*.yaml; do
  echo keep >"$dir/out.csv"
  timeout 300 "$gen" simulate "$f" -o "$dir/out.csv" --plot "$dir/out.svg" -q 2>"$dir/err"
  code=$?
  [ $code -eq 1 ] || fail "$f: exit $code (expected 1): $(head -3 "$dir/err")"
  located "$f" "$dir/err"
  [ "$(cat "$dir/out.csv")" = keep ] || fail "$f: the existing CSV was replaced"
  [ ! -e "$dir/out.svg" ] || fail "$f: a plot was written on error"
  n=$((n + 1))
done
echo "models/scenes/invalid: $n files, each a located error with a hint"

# All or none: an unwritable second output leaves the first as it was (and creates nothing).
# Unwritable: a folder that does not exist, or a folder in the way (read-only folders do not stop root).
mkdir "$dir/a_folder"
echo keep >"$dir/h.hpp"
"$gen" "$src/models/sled.yaml" -o "$dir/h.hpp" --stats "$dir/no_such_folder/s.json" -q 2>"$dir/err"
[ $? -eq 3 ] || fail "--stats into a missing folder: exit code is not 3"
[ "$(cat "$dir/h.hpp")" = keep ] || fail "-o h.hpp --stats /unwritable replaced h.hpp"
grep -q "nothing was written" "$dir/err" || fail "no reason given: $(cat "$dir/err")"
ls -A "$dir" | grep -q '\.tmp\.' && fail "a temporary was left behind"
scene=$src/models/scenes/sled_free.yaml
echo keep >"$dir/out.csv"
"$gen" simulate "$scene" -o "$dir/out.csv" --plot "$dir/a_folder" -q 2>"$dir/err"
[ $? -eq 1 ] || fail "simulate --plot onto a folder: exit code is not 1"
[ "$(cat "$dir/out.csv")" = keep ] || fail "simulate -o out.csv --plot /unwritable replaced out.csv"
grep -q "cannot write" "$dir/err" || fail "simulate gives no reason: $(cat "$dir/err")"
"$gen" simulate "$scene" -o "$dir/no_such_folder/x.csv" -q 2>"$dir/err"
grep -q "cannot write $dir/no_such_folder/x.csv" "$dir/err" || fail "simulate -o /unwritable gives no reason: $(cat "$dir/err")"

# Overrides are checked, not ignored.
for bad in "--rtol 0" "--rtol -1" "--atol 0" "--t-end nan" "--t-end inf" "--step -1"; do
  # shellcheck disable=SC2086
  "$gen" simulate "$scene" $bad -q 2>"$dir/err"
  [ $? -eq 2 ] || fail "simulate $bad: not a usage error"
  grep -q "hint:" "$dir/err" || fail "simulate $bad: no hint"
done

# rk4 with a step far below the span: the step limit stops it at once (no float-to-integer overflow,
# no endless run); the count is checked at every step.
for step in 1e-300 1e-12; do
  timeout 60 "$gen" simulate "$scene" --method rk4 --step $step -q 2>"$dir/err"
  code=$?
  [ $code -eq 4 ] || fail "rk4 --step $step: exit $code (expected 4): $(cat "$dir/err")"
  grep -q "step limit" "$dir/err" || fail "rk4 --step $step: $(cat "$dir/err")"
done

# A model without constraints and quasi-velocities (it crashed): derives, emits, compiles, runs.
cat >"$dir/particle.yaml" <<'YAML'
name: particle
coordinates: [x]
parameters: {m: 2.0, k: 8.0}
kinetic_energy: "m/2*x'^2"
potential_energy: "k/2*x^2"
YAML
cat >"$dir/particle_scene.yaml" <<'YAML'
model: particle.yaml
initial: {x: 1, x_dot: 0}
t_end: 1
output_interval: 0.5
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-12}
YAML
"$gen" "$dir/particle.yaml" -o "$dir/particle.hpp" -q || fail "a model without constraints fails"
"$gen" simulate "$dir/particle_scene.yaml" -o "$dir/particle.csv" -q || fail "simulating it fails"
# x = cos(2 t) (omega = sqrt(k/m) = 2): at t = 1, cos(2) = -0.4161468365; dopri5 at rtol 1e-10 is
# within 1e-8 of it
grep -v '^#' "$dir/particle.csv" | awk -F, 'NR == 4 { d = $2 + 0.4161468365471424; if (d < 0) d = -d; exit !(d < 1e-8) }' ||
  fail "particle x(1) is not cos(2): $(cat "$dir/particle.csv")"

# Tiny and long literals are emitted as long doubles (they failed as "a bug in maggi-gen").
sed 's|kinetic_energy: "m/2|kinetic_energy: "1e-18*x*x + 123456789012345678901234*x^2 + m/2|' \
  "$src/models/sled.yaml" >"$dir/literals.yaml"
"$gen" "$dir/literals.yaml" -o "$dir/literals.hpp" -q 2>"$dir/err" || fail "small literals: $(cat "$dir/err")"
grep -q "e-18L\|e+23L" "$dir/literals.hpp" || fail "the literals are not in the header"
# --namespace is checked as the model's name is: C macros, C library globals, C++ keywords, names
# reserved to the implementation and the emitted code's own are usage errors; a plain name compiles.
for ns in M_PI NAN INFINITY exit abs size_t std detail_ Scalar _x a__b class 1x; do
  echo keep >"$dir/ns.hpp"
  "$gen" "$src/models/sled.yaml" --namespace "$ns" -o "$dir/ns.hpp" -q 2>"$dir/err"
  code=$?
  [ $code -eq 2 ] || fail "--namespace $ns: exit $code (expected 2): $(cat "$dir/err")"
  grep -q "namespace '$ns'" "$dir/err" && grep -q "hint:" "$dir/err" || fail "--namespace $ns: $(cat "$dir/err")"
  [ "$(cat "$dir/ns.hpp")" = keep ] || fail "--namespace $ns: the header was replaced"
done
# names of the header's own members are fine as the namespace (rhs::rhs, Parameters::Parameters)
for ns in sled_v2 Parameters rhs; do
  "$gen" "$src/models/sled.yaml" --namespace $ns -o "$dir/ns.hpp" -q || fail "--namespace $ns fails"
  printf '#include "ns.hpp"\nint main() { double x[5] = {0}, d[5]; %s::Parameters p; %s::Inputs u; %s::rhs(0.0, x, p, u, d); return 0; }\n' \
    $ns $ns $ns >"$dir/ns.cpp"
  g++ -std=c++17 -Wall -Wextra -Wpedantic -Werror -fsyntax-only -I"$dir" "$dir/ns.cpp" 2>"$dir/err" ||
    fail "--namespace $ns: the header does not compile: $(head -5 "$dir/err")"
done

# max_steps bounds a whole CVODE run (CVODE's own limit counts the steps of one call, to the next
# output: it is set to what is left of the run's). The free sled takes about 10 steps per output
# interval of 0.1 at these tolerances, 200 intervals: 50 steps are far too few. cvode_bdf's
# message suggested cvode_bdf.
for method in cvode_adams cvode_bdf; do
  sed "s/^integrator:.*/integrator: {method: $method, rtol: 1e-6, atol: 1e-9, max_steps: 50}/" "$scene" >"$dir/limited.yaml"
  sed -i "s|^model: .*|model: $(cd "$src" && pwd)/models/sled.yaml|" "$dir/limited.yaml"
  grep -q "max_steps: 50" "$dir/limited.yaml" || fail "the limited scene has no max_steps"
  timeout 60 "$gen" simulate "$dir/limited.yaml" -q 2>"$dir/err"
  code=$?
  [ $code -eq 4 ] || fail "$method with max_steps 50: exit $code (expected 4): $(cat "$dir/err")"
  grep -q "step limit (50)" "$dir/err" || fail "$method max_steps: $(cat "$dir/err")"
  grep -q "try $method" "$dir/err" && fail "$method's step limit suggests $method: $(cat "$dir/err")"
done

# A mass matrix singular to working precision ([[1, 1], [1, 1 + k]], k = 2^-52: the LDL^T pivot
# rounds to 2.2e-16 > 0): a located error at initial: at once, for every method; cvode_bdf ran 2e7
# steps (94 s) and then suggested cvode_bdf.
cat >"$dir/nearsing.yaml" <<'YAML'
name: nearsing
coordinates: [x, y]
parameters: {k: 2.220446049250313e-16, g: 9.81}
kinetic_energy: "x'^2/2 + x'*y' + (1 + k)*y'^2/2"
potential_energy: "g*(1 - cos(x)) + g*(1 - cos(y))"
YAML
for method in cvode_bdf rk4 dopri5; do
  cat >"$dir/nearsing_scene.yaml" <<YAML
model: nearsing.yaml
initial: {x: 0.1, y: 0.2, x_dot: 0, y_dot: 0}
t_end: 2
output_interval: 0.1
integrator: {method: $method, step: 0.01}
YAML
  [ $method = cvode_bdf ] && sed -i 's/, step: 0.01//' "$dir/nearsing_scene.yaml"
  [ $method = dopri5 ] && sed -i 's/, step: 0.01//' "$dir/nearsing_scene.yaml"
  timeout 120 "$gen" simulate "$dir/nearsing_scene.yaml" -q 2>"$dir/err"
  code=$?
  [ $code -eq 1 ] || fail "singular mass matrix, $method: exit $code (expected 1): $(cat "$dir/err")"
  grep -q "^$dir/nearsing_scene.yaml:2:1: error: the equations are not defined at the initial state" "$dir/err" ||
    fail "singular mass matrix, $method: $(cat "$dir/err")"
done
# An input with a pole between output times (1/(t - 0.05), outputs every 0.1): rk4 lands on it, and
# the run names the input (it blamed the mass matrix).
cat >"$dir/pole.yaml" <<YAML
model: $(cd "$src" && pwd)/models/sled.yaml
inputs: {X: 0, M: "1/(t - 0.05)"}
initial: {x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}
t_end: 2
output_interval: 0.1
integrator: {method: rk4, step: 0.01}
YAML
grep -q "t - 0.05" "$dir/pole.yaml" || fail "the pole scene has no input"
timeout 60 "$gen" simulate "$dir/pole.yaml" -q 2>"$dir/err"
code=$?
[ $code -eq 4 ] || fail "input with a pole: exit $code (expected 4): $(cat "$dir/err")"
grep -q "the scene's input 'M' is inf there" "$dir/err" || fail "input with a pole: $(cat "$dir/err")"
echo "hostile inputs: all checks passed"
