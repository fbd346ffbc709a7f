#!/usr/bin/env bash
# maggi-gen sweep (issue 17), through the CLI: CASE is one of
#   simulate  a sweep row equals a single `simulate` of that point bit for bit (the final state as
#             the shortest text that reads back to the same double: equal text = equal doubles)
#   threads   --threads 1 and --threads 2 write the same table, byte for byte but the wall_s column
#   failing   a run that fails in the middle is recorded with its error; the others complete
#   design    LHS strata, log grids, the product's order, the normal draws' moments
#   errors    malformed sweep: sections give located errors (file:line:col, a hint), exit 1
#   mpi       mpirun -n 2 gives the 1-thread table byte for byte but the wall_s column (and the
#             --linearize table too)
#   linearize_point      sweep --linearize: a row's eigenvalues equal `maggi-gen linearize` of that
#                        point bit for bit (its -o CSV, the same shortest round-trip text)
#   linearize_threshold  the rolling disk's upright stability threshold (2.55734237050889, README
#                        "Linear stability") lies between the sweep's last unstable and first
#                        non-unstable row
#   linearize_threads    --threads 1, 2 and 5 give the same --linearize table
#   linearize_failing    a point that is not a steady motion is recorded with linearize's message;
#                        the others complete
# Usage: sweep.sh CASE MAGGI_GEN SOURCE_DIR [MPIRUN]
set -u
case=$1 gen=$2 src=$3 mpirun=${4:-mpirun}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export MAGGI_CACHE_DIR=${MAGGI_TEST_CACHE_DIR:-$dir/cache}
fail() { echo "FAIL: $*"; exit 1; }
# the table without its last column (wall_s, this run's time)
strip_wall() { sed 's/,[^,]*$//' "$1"; }

# A sled scene (the force-free sleigh of sled_free.yaml, t = 0 .. 5) with the given parameters:
# and initial: lines, and the sweep: section from stdin if any.
scene() {  # scene FILE PARAMETERS INITIAL
  cat >"$1" <<EOF
model: $src/models/sled.yaml
effects: []
parameters: $2
initial: $3
t_end: 5
output_interval: 0.1
outputs: [state, energy, residuals]
integrator: {method: dopri5, rtol: 1e-10, atol: 1e-13}
EOF
  [ -t 0 ] || cat >>"$1"
}

# The thin disk rolling upright (rolling_disk_upright.yaml) at lean THETA and spin SPIN, with the
# sweep: section from stdin if any.
disk_scene() {  # disk_scene FILE THETA SPIN
  cat >"$1" <<EOF
model: $src/models/rolling_disk.yaml
parameters: {m: 1.0, r: 0.5, g: 9.81}
operating_point:
  coordinates: {x: 0, y: 0, psi: 0, theta: $2, phi: 0}
  speeds: {yaw_rate: 0, lean_rate: 0, spin_rate: $3}
EOF
  [ -t 0 ] || cat >>"$1"
}

disk_sweep_scene() {  # spin rates across the threshold, two radii (the threshold is sqrt(g / (3 r)))
  disk_scene "$dir/disk.yaml" 0 10 <<EOF
sweep:
  parameters:
    r: {values: [0.5, 0.4]}
  operating_point:
    spin_rate: {from: 2.5, to: 2.6, n: 11}
EOF
}

sweep_scene() {
  scene "$dir/sweep.yaml" "{m: 1.0, I: 0.4, s: 0.25}" "{x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}" <<EOF
sweep:
  parameters:
    m: {from: 0.5, to: 2, n: 3}
    I: {values: [0.3, 0.4]}
  initial:
    w: {normal: {mean: 2, sd: 0.2}}
    v: {uniform: [0.2, 0.4]}
  samples: 2
  seed: 7
  design: lhs
EOF
}

case $case in
simulate)
  sweep_scene
  for backend in interpreted compiled; do
    "$gen" sweep "$dir/sweep.yaml" --backend $backend --threads 2 -o "$dir/t.csv" -q || fail "sweep --backend $backend"
    rows=$(grep -vc '^#' "$dir/t.csv")
    [ "$rows" -eq 13 ] || fail "expected 12 runs and a header row, got $rows lines"
    header=$(grep -v '^#' "$dir/t.csv" | head -1)
    [ "$header" = "run,m,I,initial.w,initial.v,status,final.x,final.y,final.phi,final.v,final.w,max_residual,energy_drift,rhs_evals,steps,wall_s" ] ||
      fail "header row: $header"
    for run in 0 5 11; do
      line=$(grep -v '^#' "$dir/t.csv" | awk -F, -v r=$run '$1 == r')
      IFS=, read -r id m I w v status fx fy fphi fv fw rest <<<"$line"
      [ "$status" = ok ] || fail "run $run: $line"
      # the same point as a scene of its own, the values as the table prints them
      scene "$dir/one.yaml" "{m: $m, I: $I, s: 0.25}" "{x: 0, y: 0, phi: 0, v: $v, w: $w}" </dev/null
      "$gen" simulate "$dir/one.yaml" --backend $backend -o "$dir/one.csv" -q || fail "simulate of run $run"
      last=$(grep -v '^#' "$dir/one.csv" | tail -1)
      IFS=, read -r t x y phi sv sw rest <<<"$last"
      [ "$fx,$fy,$fphi,$fv,$fw" = "$x,$y,$phi,$sv,$sw" ] ||
        fail "$backend run $run: sweep final $fx,$fy,$fphi,$fv,$fw, simulate $x,$y,$phi,$sv,$sw"
    done
  done
  # speeds from velocities: (each run's state bound as a scene, before the workers) and a swept
  # input (the constant of every run): sled_forced.yaml's point s = 0.3, Y = 0.125
  sed "s|model: ../sled.yaml|model: $src/models/sled.yaml|" "$src/models/scenes/sled_forced.yaml" >"$dir/forced.yaml"
  cp "$dir/forced.yaml" "$dir/forced_sweep.yaml"
  printf 'sweep:\n  parameters:\n    s: {values: [0.1, 0.3]}\n  inputs:\n    Y: {values: [0.125]}\n' >>"$dir/forced_sweep.yaml"
  "$gen" sweep "$dir/forced_sweep.yaml" --backend interpreted --threads 2 -o "$dir/f.csv" -q || fail "sweep of sled_forced"
  final=$(grep -v '^#' "$dir/f.csv" | awk -F, '$1 == 1 { print $5 "," $6 "," $7 "," $8 "," $9 }')
  sed 's/s: 0.25/s: 0.3/; s/^  Y: 0$/  Y: 0.125/' "$dir/forced.yaml" >"$dir/forced_one.yaml"
  grep -q '^  Y: 0.125$' "$dir/forced_one.yaml" || fail "the scene's Y line moved"
  "$gen" simulate "$dir/forced_one.yaml" --backend interpreted -o "$dir/fo.csv" -q || fail "simulate of sled_forced"
  last=$(grep -v '^#' "$dir/fo.csv" | tail -1 | cut -d, -f2-6)
  [ "$final" = "$last" ] || fail "sled_forced: sweep final $final, simulate $last"
  echo "sweep rows equal simulate bit for bit (both backends, runs 0, 5, 11; speeds from velocities:, a swept input)"
  ;;
threads)
  # one backend throughout (auto would switch to the compiled object once its background compile ends)
  sweep_scene
  "$gen" sweep "$dir/sweep.yaml" --backend interpreted --threads 1 -o "$dir/t1.csv" -q || fail "--threads 1"
  "$gen" sweep "$dir/sweep.yaml" --backend interpreted --threads 2 -o "$dir/t2.csv" -q || fail "--threads 2"
  "$gen" sweep "$dir/sweep.yaml" --backend interpreted --threads 5 -o "$dir/t5.csv" -q || fail "--threads 5"
  diff <(strip_wall "$dir/t1.csv") <(strip_wall "$dir/t2.csv") || fail "1 and 2 threads differ"
  diff <(strip_wall "$dir/t1.csv") <(strip_wall "$dir/t5.csv") || fail "1 and 5 threads differ"
  [ "$(grep -c ',ok,' "$dir/t1.csv")" -eq 12 ] || fail "not every run is ok: $(cat "$dir/t1.csv")"
  # the seed matters, and the design is reproducible from it
  sed -i 's/seed: 7/seed: 8/' "$dir/sweep.yaml"
  "$gen" sweep "$dir/sweep.yaml" --backend interpreted --threads 2 -o "$dir/s8.csv" -q || fail "seed 8"
  ! diff -q <(strip_wall "$dir/t1.csv") <(strip_wall "$dir/s8.csv") >/dev/null || fail "seed 8 gives seed 7's draws"
  # without -o: the table on stdout, the summary on stderr
  sed -i 's/seed: 8/seed: 7/' "$dir/sweep.yaml"
  "$gen" sweep "$dir/sweep.yaml" --backend interpreted --threads 2 >"$dir/stdout.csv" 2>"$dir/err" || fail "stdout table"
  diff <(strip_wall "$dir/t1.csv") <(strip_wall "$dir/stdout.csv") || fail "the stdout table differs"
  grep -q "runs      12 (12 ok, 0 failed)" "$dir/err" || fail "summary: $(cat "$dir/err")"
  # --trajectories: one CSV per run, the scene's outputs
  "$gen" sweep "$dir/sweep.yaml" --backend interpreted --threads 2 -o "$dir/t.csv" --trajectories "$dir/traj" -q || fail "--trajectories"
  [ "$(ls "$dir/traj" | wc -l)" -eq 12 ] || fail "expected 12 trajectory files: $(ls "$dir/traj")"
  head -6 "$dir/traj/run_000003.csv" | grep -q '^t,x,y,phi,v,w,energy' || fail "trajectory columns: $(head -6 "$dir/traj/run_000003.csv")"
  echo "tables identical for 1, 2 and 5 threads"
  ;;
failing)
  # I = 0 makes the sleigh's mass matrix singular (the rhs divides by I + m s^2 - m s^2 ... = I):
  # run 1 of 3 fails, runs 0 and 2 complete
  scene "$dir/fail.yaml" "{m: 1.0, I: 0.4, s: 0}" "{x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}" <<EOF
sweep:
  parameters:
    I: {values: [0.4, 0, 0.5]}
EOF
  "$gen" sweep "$dir/fail.yaml" --threads 2 -o "$dir/f.csv" >"$dir/out" 2>"$dir/err"
  code=$?
  [ $code -eq 0 ] || fail "exit $code with one failed run of 3: $(cat "$dir/err")"
  grep -q 'warning: 1 of 3 runs failed' "$dir/err" || fail "no warning: $(cat "$dir/err")"
  grep -v '^#' "$dir/f.csv" | awk -F, 'NR == 2 && $3 == "ok" { a = 1 } NR == 3 && $3 ~ /^"error: / { b = 1 }
    NR == 4 && $3 == "ok" { c = 1 } END { exit !(a && b && c) }' || fail "rows: $(cat "$dir/f.csv")"
  echo "the failing run is recorded: $(grep -v '^#' "$dir/f.csv" | sed -n 3p | cut -c1-120)"
  ;;
design)
  # Latin hypercube: 20 draws of uniform [0, 1] take each stratum [k/20, (k+1)/20) once per grid
  # point; a log grid keeps its ends exactly; the Cartesian product varies the last axis fastest
  scene "$dir/d.yaml" "{m: 1.0, I: 0.4, s: 0.25}" "{x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}" <<EOF
sweep:
  parameters:
    m: {from: 0.01, to: 100, n: 5, spacing: log}
    I: {values: [0.3, 0.4]}
  initial:
    x: {uniform: [0, 1]}
  samples: 20
  seed: 3
  design: lhs
EOF
  sed -i 's/t_end: 5/t_end: 0.1/' "$dir/d.yaml"
  "$gen" sweep "$dir/d.yaml" -o "$dir/d.csv" -q || fail "lhs sweep"
  grep -v '^#' "$dir/d.csv" | awk -F, 'NR > 1 { g = int($1 / 20); seen[g "," int($4 * 20)]++; m[$1] = $2; I[$1] = $3 }
    END { for (g = 0; g < 10; ++g) for (k = 0; k < 20; ++k) if (seen[g "," k] != 1) { print "grid point " g " stratum " k; bad = 1 }
          if (m[0] != 0.01 || m[199] != 100 || (m[40] - 0.1) ^ 2 > 1e-30 || I[0] != 0.3 || I[20] != 0.4 || m[20] != 0.01) { print "grid order"; bad = 1 }
          exit bad }' || fail "design: $(head -30 "$dir/d.csv")"
  # random normal draws: 2000 of N(2, 0.2); the sample mean is within 4 standard errors
  # (4 * 0.2 / sqrt(2000) = 0.018) and the sample sd within 10 % (its standard error is 1.6 %)
  scene "$dir/n.yaml" "{m: 1.0, I: 0.4, s: 0.25}" "{x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}" <<EOF
sweep:
  initial:
    w: {normal: {mean: 2, sd: 0.2}}
  samples: 2000
  seed: 11
EOF
  sed -i 's/t_end: 5/t_end: 0.1/' "$dir/n.yaml"
  "$gen" sweep "$dir/n.yaml" -o "$dir/n.csv" -q || fail "normal sweep"
  grep -v '^#' "$dir/n.csv" | awk -F, 'NR > 1 { s += $2; q += $2 * $2; n++ }
    END { mu = s / n; sd = sqrt(q / n - mu * mu); print "mean " mu ", sd " sd;
          exit !(n == 2000 && mu > 2 - 0.018 && mu < 2 + 0.018 && sd > 0.18 && sd < 0.22) }' || fail "normal draws"
  echo "design: LHS strata, log grid, product order, normal moments"
  ;;
errors)
  # each case: the sweep: section, the expected line:col, a piece of the message
  check() {  # check SWEEP LINECOL MESSAGE
    scene "$dir/bad.yaml" "{m: 1.0, I: 0.4, s: 0.25}" "{x: 0, y: 0, phi: 0, v: 0.3, w: 2.0}" <<<"$1"
    "$gen" sweep "$dir/bad.yaml" -o "$dir/bad.csv" -q >"$dir/out" 2>&1
    code=$?
    [ $code -eq 1 ] || fail "exit $code for: $1 ($(cat "$dir/out"))"
    grep -q "bad.yaml:$2: error: .*$3" "$dir/out" || fail "expected bad.yaml:$2: error: ...$3, got: $(cat "$dir/out")"
    grep -q "  hint: " "$dir/out" || fail "no hint: $(cat "$dir/out")"
    [ ! -e "$dir/bad.csv" ] || fail "a table was written for: $1"
  }
  check $'sweep:\n  parameters:\n    mass: {from: 1, to: 2, n: 3}' 11:5 "unknown parameter 'mass'"
  check $'sweep:\n  parameters:\n    m: {from: 1, to: 2}' 11:8 "has no n:"
  check $'sweep:\n  parameters:\n    m: {from: 1, to: 2, n: 0}' 11:28 "n must be a whole number"
  check $'sweep:\n  parameters:\n    m: {from: -1, to: 2, n: 3, spacing: log}' 11:41 "log grid needs positive ends"
  check $'sweep:\n  initial:\n    w: {normal: {mean: 2, sd: 0.1}}' 10:3 "no samples:"
  check $'sweep:\n  initial:\n    w: {normal: {mean: 2, sd: -1}}\n  samples: 4' 11:31 "sd must not be negative"
  check $'sweep:\n  initial:\n    w: {uniform: [2, 1]}\n  samples: 4' 11:18 "lower end is above the upper"
  check $'sweep:\n  initial:\n    q: {values: [1, 2]}' 11:5 "'q' is not a state"
  check $'sweep:\n  inputs:\n    X: {values: [1, 2]}' 11:5 "input 'X' is used only by effects this scene disables"
  check $'sweep:\n  parameters:\n    m: {values: [1, two]}' 11:21 "expected a number, got 'two'"
  check $'sweep:\n  parameters:\n    m: {value: [1, 2]}' 11:8 "none of the known forms"
  check $'sweep:\n  designs: lhs' 10:3 "unknown key 'designs' in sweep"
  check $'sweep:\n  parameters:\n    m: {values: [1]}\n  design: latin' 12:11 "design must be random or lhs"
  check '' 1:1 "no sweep: section"
  echo "malformed sweeps give located errors"
  ;;
mpi)
  sweep_scene
  "$gen" sweep "$dir/sweep.yaml" --backend compiled --threads 1 -o "$dir/t1.csv" -q || fail "--threads 1"
  "$mpirun" -n 2 --oversubscribe --allow-run-as-root "$gen" sweep "$dir/sweep.yaml" --backend compiled --threads 1 -o "$dir/mpi.csv" \
    >"$dir/out" 2>&1 || fail "mpirun -n 2: $(cat "$dir/out")"
  grep -q "on 2 ranks x 1 thread" "$dir/out" || fail "not 2 ranks: $(cat "$dir/out")"
  diff <(strip_wall "$dir/t1.csv") <(strip_wall "$dir/mpi.csv") || fail "2 ranks and 1 thread differ"
  # 3 ranks over 12 runs with a thread pool each: the same table again
  "$mpirun" -n 3 --oversubscribe --allow-run-as-root "$gen" sweep "$dir/sweep.yaml" --backend compiled --threads 2 -o "$dir/mpi3.csv" \
    >"$dir/out" 2>&1 || fail "mpirun -n 3: $(cat "$dir/out")"
  diff <(strip_wall "$dir/t1.csv") <(strip_wall "$dir/mpi3.csv") || fail "3 ranks and 1 thread differ"
  # sweep --linearize: the same
  disk_sweep_scene
  "$gen" sweep "$dir/disk.yaml" --linearize --backend compiled --threads 1 -o "$dir/l1.csv" -q || fail "--linearize --threads 1"
  "$mpirun" -n 2 --oversubscribe --allow-run-as-root "$gen" sweep "$dir/disk.yaml" --linearize --backend compiled --threads 1 \
    -o "$dir/lmpi.csv" >"$dir/out" 2>&1 || fail "mpirun -n 2 --linearize: $(cat "$dir/out")"
  diff <(strip_wall "$dir/l1.csv") <(strip_wall "$dir/lmpi.csv") || fail "--linearize: 2 ranks and 1 thread differ"
  echo "mpirun -n 2 and -n 3 give the 1-thread table (and -n 2 the --linearize one)"
  ;;
linearize_point)
  # compile once (the linearize command takes the backend auto: then the cached object)
  disk_sweep_scene
  "$gen" sweep "$dir/disk.yaml" --linearize --backend compiled --threads 2 -o "$dir/l.csv" -q || fail "sweep --linearize"
  header=$(grep -v '^#' "$dir/l.csv" | head -1)
  [ "$header" = "run,r,operating_point.spin_rate,status,stability,max_re,n_eigenvalues,re_1,im_1,re_2,im_2,re_3,im_3,re_4,im_4,wall_s" ] ||
    fail "header row: $header"
  [ "$(grep -vc '^#' "$dir/l.csv")" -eq 23 ] || fail "expected 22 runs and a header: $(cat "$dir/l.csv")"
  for run in 0 5 13 21; do
    line=$(grep -v '^#' "$dir/l.csv" | awk -F, -v r=$run '$1 == r')
    IFS=, read -r id r spin status stab maxre n eig <<<"$line"
    [ "$status" = ok ] || fail "run $run: $line"
    eig=${eig%,*}  # without wall_s
    # the same point as a scene of its own; linearize's sweep CSV starts at the scene's point itself
    # (a speed sweep scales the point's speeds by v / spin_rate = 1: the same doubles)
    disk_scene "$dir/one.yaml" 0 "$spin" </dev/null
    sed -i "s/r: 0.5,/r: $r,/" "$dir/one.yaml"
    end=$(awk -v v="$spin" 'BEGIN { printf "%.17g", v + 1 }')
    "$gen" linearize "$dir/one.yaml" -q --sweep "spin_rate=$spin:$end:2" -o "$dir/one.csv" >"$dir/out" 2>&1 ||
      fail "linearize of run $run: $(cat "$dir/out")"
    first=$(grep -v '^#' "$dir/one.csv" | sed -n 2p)
    [ "${first%%,*}" = "$spin" ] || fail "linearize's first point ${first%%,*} is not $spin"
    [ "$eig" = "${first#*,}" ] || fail "run $run: sweep $eig, linearize ${first#*,}"
    [ "$maxre" = "${eig%%,*}" ] || fail "run $run: max_re $maxre is not re_1 of $eig"
    [ "$n" = 4 ] || fail "run $run: $n eigenvalues"
  done
  echo "sweep --linearize rows equal linearize bit for bit (runs 0, 5, 13, 21)"
  ;;
linearize_threshold)
  disk_sweep_scene
  "$gen" sweep "$dir/disk.yaml" --linearize --threads 2 -o "$dir/l.csv" -q || fail "sweep --linearize"
  # r = 0.5 (runs 0..10): every row below the threshold unstable (a real eigenvalue > 0), every row
  # above it marginal (the conservative disk's undamped oscillation: Re = 0 to rounding, within the
  # 1e-6 |lambda| of the classification); the bracket is one grid step (0.01) wide
  grep -v '^#' "$dir/l.csv" | awk -F, -v c=2.55734237050889 'NR > 1 && $2 == 0.5 {
      if ($5 == "unstable") { n_u++; if ($3 > lo) lo = $3; if ($3 > c) bad = 1 }
      else if ($5 == "marginal") { n_m++; if (hi == "" || $3 < hi) hi = $3; if ($3 < c) bad = 1 }
      else bad = 1 }
    END { print "unstable up to " lo ", marginal from " hi " (threshold " c ")";
          exit !(!bad && n_u == 6 && n_m == 5 && lo < c && c < hi && hi - lo < 0.0100001) }' ||
    fail "threshold not bracketed: $(cat "$dir/l.csv")"
  # r = 0.4: the threshold moves to sqrt(9.81 / 1.2) = 2.859, above the whole grid: all unstable
  [ "$(grep -v '^#' "$dir/l.csv" | awk -F, '$2 == 0.4 && $5 == "unstable"' | wc -l)" -eq 11 ] ||
    fail "r = 0.4 rows: $(grep ',0.4,' "$dir/l.csv")"
  echo "the rolling disk's threshold 2.55734237050889 lies between the unstable and marginal rows"
  ;;
linearize_threads)
  disk_sweep_scene
  for t in 1 2 5; do
    "$gen" sweep "$dir/disk.yaml" --linearize --backend interpreted --threads $t -o "$dir/t$t.csv" -q || fail "--threads $t"
  done
  diff <(strip_wall "$dir/t1.csv") <(strip_wall "$dir/t2.csv") || fail "1 and 2 threads differ"
  diff <(strip_wall "$dir/t1.csv") <(strip_wall "$dir/t5.csv") || fail "1 and 5 threads differ"
  [ "$(grep -c ',ok,' "$dir/t1.csv")" -eq 22 ] || fail "not every run is ok: $(cat "$dir/t1.csv")"
  echo "--linearize tables identical for 1, 2 and 5 threads"
  ;;
linearize_failing)
  # leaning by 0.3 without turning is no steady motion (the disk falls): run 1 of 3 fails with
  # linearize's message, runs 0 and 2 (upright) complete; an initial: axis is refused under --linearize
  disk_scene "$dir/fail.yaml" 0 10 <<EOF
sweep:
  operating_point:
    theta: {values: [0, 0.3, 0]}
    spin_rate: {values: [10]}
EOF
  "$gen" sweep "$dir/fail.yaml" --linearize --threads 2 -o "$dir/f.csv" >"$dir/out" 2>"$dir/err"
  code=$?
  [ $code -eq 0 ] || fail "exit $code with one failed run of 3: $(cat "$dir/err")"
  grep -q 'warning: 1 of 3 runs failed' "$dir/err" || fail "no warning: $(cat "$dir/err")"
  grep -v '^#' "$dir/f.csv" | awk -F, 'NR == 2 && $4 == "ok" { a = 1 }
    NR == 3 && $4 ~ /^"error: the operating point is not a steady motion: / { b = 1 }
    NR == 4 && $4 == "ok" && $5 == "marginal" { c = 1 } END { exit !(a && b && c) }' || fail "rows: $(cat "$dir/f.csv")"
  disk_scene "$dir/bad.yaml" 0 10 <<EOF
sweep:
  initial:
    spin_rate: {values: [10]}
EOF
  "$gen" sweep "$dir/bad.yaml" --linearize -o "$dir/bad.csv" -q >"$dir/out" 2>&1
  [ $? -eq 1 ] && grep -q "bad.yaml:8:5: error: initial value 'spin_rate': sweep --linearize has no initial state" "$dir/out" ||
    fail "initial: under --linearize: $(cat "$dir/out")"
  echo "the failing point is recorded: $(grep -v '^#' "$dir/f.csv" | sed -n 3p | cut -c1-140)"
  ;;
*) fail "unknown case $case" ;;
esac
