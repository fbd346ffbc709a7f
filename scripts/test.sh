#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
# the whole suite builds the project's own code with warnings as errors (MAGGI_WERROR=OFF to relax)
MAGGI_WERROR="${MAGGI_WERROR:-ON}" scripts/setup.sh
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 900
