#!/usr/bin/env bash
# The main job on the shipped sled: LaTeX of the derived equations to the terminal, the C++
# header to build/sled.hpp.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
build/maggi-gen models/sled.yaml --latex -o build/sled.hpp
echo "% header written to build/sled.hpp"
