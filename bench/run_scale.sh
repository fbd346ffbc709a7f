#!/usr/bin/env bash
# Scaling benchmark, maggi-gen vs the SymPy baseline, side by side in one run (see bench/README.md).
#   bench/run_scale.sh [--sympy-n8] [--outdir build/bench] [--maggi-gen build/maggi-gen]
#                      [--sympy-n N...] [--maggi-n N...] [--no-sympy] [--no-maggi] [--reuse-sympy]
# Installs the Debian packages it needs when they are missing (idempotent), then runs bench/scale.py.
# Prints ratios measured in this run; never passes or fails on time.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
/usr/bin/python3 -c 'import sympy' 2>/dev/null || need+=(python3-sympy)
/usr/bin/python3 -c 'import numpy' 2>/dev/null || need+=(python3-numpy)
/usr/bin/python3 -c 'import scipy' 2>/dev/null || need+=(python3-scipy)
/usr/bin/python3 -c 'import yaml' 2>/dev/null || need+=(python3-yaml)
[ -x /usr/bin/time ] || need+=(time)
[ -d /usr/include/eigen3 ] || need+=(libeigen3-dev)
command -v g++ >/dev/null || need+=(g++)
command -v gcc >/dev/null || need+=(gcc)
if ((${#need[@]})); then
  echo "installing: ${need[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get install -y "${need[@]}"
fi
exec /usr/bin/python3 bench/scale.py "$@"
