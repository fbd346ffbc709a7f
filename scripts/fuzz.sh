#!/usr/bin/env bash
# Fuzzes the model and scene parsers (tests/fuzz/fuzz_parsers.cpp) for SECONDS (default 60) with
# libFuzzer (Debian's clang-14 and libclang-rt-14-dev), seeded with every shipped model and scene.
# Builds into build-fuzz/. A crash leaves crash-* in build-fuzz/ and exits nonzero: turn it into a
# file under models/invalid/ or models/scenes/invalid/ (and its table entry) before fixing it.
#   scripts/fuzz.sh 3600     # an hour
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/ccache_env.sh
seconds=${1:-60}
CXX=${FUZZ_CXX:-clang++-14}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$CXX" -DMAGGI_FUZZ=ON \
  -DBUILD_TESTING=OFF >/dev/null
cmake --build build-fuzz --target fuzz_parsers --parallel "$(nproc)"
corpus=build-fuzz/corpus
mkdir -p "$corpus"
# every shipped model and scene, named by its path (models/scenes/x.yaml -> models_scenes_x.yaml)
find models -name '*.yaml' | while read -r f; do cp "$f" "$corpus/${f//\//_}"; done
cd build-fuzz
# -rss_limit_mb: GiNaC's bignums stay far below it within the limits (src/parse/limits.hpp)
ASAN_OPTIONS=detect_leaks=0 ./fuzz_parsers -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=8192 -print_final_stats=1 corpus
