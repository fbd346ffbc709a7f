#!/usr/bin/env bash
# Installs what is missing (Debian packages, idempotent) and builds into build/: the given targets
# (scripts/run-sled.sh: the CLI only), or everything (scripts/test.sh). Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/ccache_env.sh

packages=(g++ cmake ninja-build pkg-config libginac-dev libcln-dev libeigen3-dev libfmt-dev catch2
          libyaml-cpp-dev libcli11-dev libboost-dev libsundials-dev texlive-latex-base poppler-utils
          clang-14 libclang-rt-14-dev  # clang: the fuzzing stage of .ci/run (scripts/fuzz.sh)
          libopenmpi-dev openmpi-bin   # optional: maggi-gen sweep under mpirun (issue 17)
          ccache)                      # the compiler launcher when present (scripts/ccache_env.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# MAGGI_WERROR=ON (set by .ci/run): warnings in the project's own code are errors
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMAGGI_WERROR="${MAGGI_WERROR:-OFF}" >/dev/null
# scripts/setup.sh TARGET...: only those (run-sled.sh builds the CLI alone); no argument: everything
cmake --build build --parallel "$(nproc)" ${1:+--target "$@"}
