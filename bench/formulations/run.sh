#!/usr/bin/env bash
# Cost of the formulations, side by side in one run: for each model, the right-hand side of
# Maggi's equations (the model's own formulation: quasi-velocities, or the Hadamard form) and of
# the null-space formulation (QR of a^T at each evaluation), both emitted by maggi-gen, compiled
# into one program and timed with the same loop. Prints operations after CSE (from --stats), the
# median time per call and the ratio null space / maggi; writes OUTDIR/formulations.csv.
#   bench/formulations/run.sh [--outdir build-bench/formulations] [--maggi-gen build/maggi-gen]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
outdir=$root/build-bench/formulations
gen=$root/build/maggi-gen
while [ $# -gt 0 ]; do
  case $1 in
    --outdir) outdir=$2; shift 2 ;;
    --maggi-gen) gen=$2; shift 2 ;;
    *) echo "usage: $0 [--outdir DIR] [--maggi-gen PATH]" >&2; exit 2 ;;
  esac
done
mkdir -p "$outdir"
models="sled sled_dependent cartesian_pendulum double_pendulum rolling_disk diff_drive ntrailer/ntrailer_N4 ntrailer/ntrailer_N8 ntrailer/ntrailer_N16"
includes="" table=""
for m in $models; do
  stem=$(basename "$m")
  for f in maggi null_space; do
    "$gen" "$root/models/$m.yaml" --formulation "$f" --namespace "${stem}_$f" -q \
      -o "$outdir/${stem}_$f.hpp" --stats "$outdir/${stem}_$f.json"
    includes+="#include \"${stem}_$f.hpp\"\n"
  done
  table+="  MAGGI_PAIR(${stem}),\n"
done
printf "%b" "$includes" > "$outdir/models.inc"
printf "%b" "$table" > "$outdir/pairs.inc"
c++ -std=c++20 -O2 -I"$outdir" -o "$outdir/formulations" "$root/bench/formulations/formulations.cpp"
"$outdir/formulations" "$outdir" | tee "$outdir/formulations.txt"
