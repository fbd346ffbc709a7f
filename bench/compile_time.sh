#!/usr/bin/env bash
# g++ -O2 time and peak memory of every kernel of an emitted header in double (bench/compile_tu.cpp,
# as the runtime's shim instantiates them) against its operation count, for several --split-at
# values and Jacobian forms, one after the other in one run:
#   bench/compile_time.sh [--maggi-gen BIN] [--outdir DIR] [--split "1500 300"] [--jacobian "auto symbolic"] MODEL...
# MODEL is a path to a model file (tools/gen_ntrailer.py --n 64 --outdir DIR writes ntrailer_N64.yaml).
# Never passes or fails on time; prints the load average before and after.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/maggi-gen
out=$root/build/bench/compile
splits="1500"
jacobians="auto"
models=()
while [ $# -gt 0 ]; do
  case $1 in
    --maggi-gen) bin=$2; shift 2 ;;
    --outdir) out=$2; shift 2 ;;
    --split) splits=$2; shift 2 ;;
    --jacobian) jacobians=$2; shift 2 ;;
    *) models+=("$1"); shift ;;
  esac
done
mkdir -p "$out"
echo "load before: $(uptime)"
printf '| model | --jacobian | --split-at | ops (all kernels) | jacobian | header KB | g++ -O2 s | peak MB | s per 1k ops |\n|---|---|---|---|---|---|---|---|---|\n'
for m in "${models[@]}"; do
  stem=$(basename "$m" .yaml)
  for j in $jacobians; do
    for s in $splits; do
      h="$out/${stem}_${j}_${s}.hpp"
      "$bin" "$m" --quiet --jacobian "$j" --split-at "$s" --namespace "$stem" -o "$h" --stats "$h.json"
      ops=$(sed -n 's/.*"ops_all_kernels": \([0-9]*\).*/\1/p' "$h.json")
      kind=$(sed -n 's/.*"jacobian_kind": "\([^"]*\)".*/\1/p' "$h.json")
      /usr/bin/time -f "%e %M" -o "$h.time" g++ -O2 -std=c++20 -include "$h" "-DMODEL_NS=$stem" -c "$root/bench/compile_tu.cpp" -o "$h.o"
      read -r secs kb <"$h.time"
      printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$stem" "$j" "$s" "$ops" "$kind" $(( $(wc -c <"$h") / 1024 )) \
        "$secs" $(( kb / 1024 )) "$(awk -v a="$secs" -v b="$ops" 'BEGIN { printf "%.3f", a / (b / 1000) }')"
    done
  done
done
echo "load after: $(uptime)"
