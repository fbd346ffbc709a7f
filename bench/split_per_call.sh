#!/usr/bin/env bash
# rhs and reactions per call of MODEL emitted with --split-at A and --split-at B, in one program:
#   bench/split_per_call.sh MODEL A B        e.g. models/ntrailer/ntrailer_N16.yaml 1500 500
# Prints B/A per-call ratios (bench/split_per_call.cpp). Never passes or fails on time.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$root/build/bench/split
mkdir -p "$out"
"$root/build/maggi-gen" "$1" --quiet --split-at "$2" --namespace split_a -o "$out/a.hpp"
"$root/build/maggi-gen" "$1" --quiet --split-at "$3" --namespace split_b -o "$out/b.hpp"
echo "load: $(uptime)"
g++ -O2 -std=c++20 "-DHEADER_A=\"$out/a.hpp\"" "-DHEADER_B=\"$out/b.hpp\"" "$root/bench/split_per_call.cpp" -o "$out/split_per_call"
"$out/split_per_call"
