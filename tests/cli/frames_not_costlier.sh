#!/usr/bin/env bash
# The frames vocabulary costs no operations (issue 16, "Performance"): every library model written
# with frames, points or joints has rhs operations after CSE (--stats ops_after_cse) at most those
# of the hand-written scalar model it reproduces (the pairs of tests/run/test_frames.cpp, which
# checks that their rhs agree). Every models/*_frames.yaml and *_joints.yaml must be in the list.
# Prints the table the README's frames section shows: scalar model, frames model, rhs, all kernels.
set -u
gen=$1 src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
field() { sed -E "s/.*\"$1\": ([0-9]+).*/\1/" "$2"; }
pairs="vehicle:vehicle_frames rolling_disk:rolling_disk_frames fourbar_cartesian:fourbar_frames
double_pendulum:double_pendulum_joints snakeboard_scalar:snakeboard"
for path in "$src"/models/*_frames.yaml "$src"/models/*_joints.yaml "$src"/models/snakeboard.yaml; do
  name=$(basename "$path" .yaml)
  case " $(echo $pairs) " in *":$name "*) ;; *) echo "FAIL: $name has no scalar pair in $0"; exit 1 ;; esac
done
for pair in $pairs; do
  hand=${pair%%:*} frames=${pair##*:}
  for m in "$hand" "$frames"; do
    "$gen" "$src/models/$m.yaml" -q -o "$dir/$m.hpp" --stats "$dir/$m.json" || { echo "FAIL: maggi-gen $m"; exit 1; }
  done
  h=$(field ops_after_cse "$dir/$hand.json") f=$(field ops_after_cse "$dir/$frames.json")
  ha=$(field ops_all_kernels "$dir/$hand.json") fa=$(field ops_all_kernels "$dir/$frames.json")
  echo "| $hand | $frames | $h | $f | $ha | $fa |"
  [ "$f" -le "$h" ] || { echo "FAIL: $frames: rhs $f operations, the scalar $hand $h"; exit 1; }
done
echo "frames: no pair costs more rhs operations than its scalar model"
