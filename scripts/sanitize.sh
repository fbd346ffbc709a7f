#!/usr/bin/env bash
# The sanitizer stage (issue 13): the CLI and the parse, derive and emit tests built with
# AddressSanitizer and UndefinedBehaviorSanitizer (float-cast-overflow included; any report is
# fatal) into build-asan/, then run: those tests, and the CLI checks that drive every must-fail
# model and scene, simulate, the runtime limits and the all-or-none outputs through the binary.
# The runtime's own Catch2 suite (test_run) is left to the normal build: it spends its time
# compiling models, which an instrumented build would not check more.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/ccache_env.sh
# No -Werror here: GCC 12 under -fsanitize=address reports -Wmaybe-uninitialized inside libstdc++'s
# own <regex>/<functional> (false positives of the instrumented code); the normal build of
# scripts/test.sh is the warnings-as-errors gate for the project's code.
# -O1 -g1 (line tables only): instrumented -O2 -g takes 2.3x the compile time (src/run/linearize.cpp:
# 221 s CPU against 95 s with g++ 12); -O1 is what the ASan documentation recommends, and reports keep
# their frames and lines.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" -DMAGGI_SANITIZE=ON \
  -DMAGGI_WERROR=OFF >/dev/null
cmake --build build-asan --target maggi-gen test_parse test_derive test_emit --parallel "$(nproc)"
# leaks: GiNaC keeps its flyweights until exit, which LeakSanitizer would report
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
cd build-asan
# test_derive without its [large] case (the n-trailers N >= 16: most of the stage's time under ASan,
# and the same code paths as N = 8); test_emit without [term_order] (exact strings in GiNaC's
# canonical order, which follows the address layout, and ASan's layout is not the normal build's).
# Both run in full in the normal build.
./test_derive '~[large]'
./test_emit '~[term_order]'
ctest --output-on-failure --timeout 900 -R '^(test_parse|cli_errors_leave_no_output|cli_hostile_inputs)$'
