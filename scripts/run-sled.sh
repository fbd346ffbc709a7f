#!/usr/bin/env bash
# The main job on the shipped sled: LaTeX of the derived equations to the terminal, the C++
# header to build/sled.hpp.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh maggi-gen >/dev/null  # the CLI only: the tests are built by scripts/test.sh
build/maggi-gen models/sled.yaml --latex -o build/sled.hpp
echo "% header written to build/sled.hpp"
