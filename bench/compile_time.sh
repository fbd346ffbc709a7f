#!/usr/bin/env bash
# g++ -O2 time and peak memory of every kernel of an emitted header in double (bench/compile_tu.cpp,
# as the runtime's shim instantiates them) against its operation count, for several --split-at
# values and Jacobian forms, one after the other in one run:
#   bench/compile_time.sh [--maggi-gen BIN] [--outdir DIR] [--split "1500 300"] [--jacobian "auto symbolic"]
#                         [--time-report] MODEL...
# MODEL is a path to a model file (tools/gen_ntrailer.py --n 64 --outdir DIR writes ntrailer_N64.yaml).
# ops (all kernels): the operations the header spells out (reactions' own only where it calls a split
# rhs's part functions; rhs on the Dual type is not counted again).
# Columns: wall and CPU (user + sys) seconds of g++, its peak RSS (/usr/bin/time), and the 1-min load
# average before each compile: on a loaded machine the CPU seconds are the figure to compare (the
# wall time then mostly measures the other processes). --time-report keeps g++'s -ftime-report in
# OUTDIR/*.time-report (where g++ spends its time). Never passes or fails on time.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/maggi-gen
out=$root/build/bench/compile
splits="1500"
jacobians="auto"
report=""
models=()
while [ $# -gt 0 ]; do
  case $1 in
    --maggi-gen) bin=$2; shift 2 ;;
    --outdir) out=$2; shift 2 ;;
    --split) splits=$2; shift 2 ;;
    --jacobian) jacobians=$2; shift 2 ;;
    --time-report) report=1; shift ;;
    *) models+=("$1"); shift ;;
  esac
done
mkdir -p "$out"
echo "load before: $(uptime)"
printf '| model | --jacobian | --split-at | ops (all kernels) | jacobian | header KB | g++ -O2 wall s | CPU s (user+sys) | peak MB | CPU s per 1k ops | load |\n|---|---|---|---|---|---|---|---|---|---|---|\n'
for m in "${models[@]}"; do
  stem=$(basename "$m" .yaml)
  for j in $jacobians; do
    for s in $splits; do
      h="$out/${stem}_${j}_${s}.hpp"
      "$bin" "$m" --quiet --jacobian "$j" --split-at "$s" --namespace "$stem" -o "$h" --stats "$h.json"
      ops=$(sed -n 's/.*"ops_all_kernels": \([0-9]*\).*/\1/p' "$h.json")
      kind=$(sed -n 's/.*"jacobian_kind": "\([^"]*\)".*/\1/p' "$h.json")
      load=$(cut -d' ' -f1 /proc/loadavg)
      extra=()
      [ -z "$report" ] || extra=(-ftime-report)
      /usr/bin/time -f "%e %U %S %M" -o "$h.time" g++ -O2 -std=c++20 "${extra[@]}" -include "$h" "-DMODEL_NS=$stem" \
        -c "$root/bench/compile_tu.cpp" -o "$h.o" 2>"$h.time-report"
      [ -n "$report" ] || rm -f "$h.time-report"
      read -r secs user sys kb <"$h.time"
      cpu=$(awk -v a="$user" -v b="$sys" 'BEGIN { printf "%.2f", a + b }')
      printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$stem" "$j" "$s" "$ops" "$kind" $(( $(wc -c <"$h") / 1024 )) \
        "$secs" "$cpu" $(( kb / 1024 )) "$(awk -v a="$cpu" -v b="$ops" 'BEGIN { printf "%.3f", a / (b / 1000) }')" "$load"
    done
  done
done
echo "load after: $(uptime)"
