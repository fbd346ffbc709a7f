#!/usr/bin/env bash
# Scene specialization benchmark: ops after CSE and rhs time per call, specialized vs full model,
# for every shipped scene, side by side in one run (bench/scenes/bench_scenes.cpp). Not a test.
#   bench/scenes/run.sh [--build-dir build] [--batches N] [--min-batch SECONDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build
if [ "${1:-}" = "--build-dir" ]; then build=$2; shift 2; fi
cmake --build "$build" --target bench_scenes --parallel 2 >/dev/null
export MAGGI_CACHE_DIR=${MAGGI_CACHE_DIR:-$build/bench/scenes-cache}
exec "$build/bench_scenes" "$@"
