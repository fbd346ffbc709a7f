#!/bin/sh
# Linearize + eigenvalues and a 1000-point sweep with maggi-gen, beside SymPy's Linearizer
# (KanesMethod.linearize, the anchors' n-trailer model) in the same run; README "Linear stability".
#   bench/linearize/run.sh [N ...]        (default: 1 2 4 8 32; SymPy is tried for N <= 8)
# The operating point: the train running straight ahead at v = 1 with F = tau = 0 (steady: no
# dissipation). maggi-gen's times are its own (the header compiled and cached beforehand: the
# first run of a model compiles it); SymPy's are derivation + linearization + evaluation at the
# point, bounded by SYMPY_TIMEOUT seconds (default 300).
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$root/build/bench-linearize
mkdir -p "$out"
gen=$root/build/maggi-gen
timeout_s=${SYMPY_TIMEOUT:-300}
[ $# -gt 0 ] || set -- 1 2 4 8 32
/usr/bin/python3 -c "import sympy, numpy" 2>/dev/null ||
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-sympy python3-numpy python3-scipy >/dev/null
echo "machine load: $(uptime)"
for N in "$@"; do
  scene=$out/ntrailer_N$N.yaml
  printf 'model: %s/models/ntrailer/ntrailer_N%s.yaml\noperating_point:\n  speeds: {v: 1, w: 0}\n' "$root" "$N" > "$scene"
  "$gen" linearize "$scene" -q > /dev/null 2>&1 || "$gen" linearize "$scene"   # compile (cached)
  lin=$("$gen" linearize "$scene" | sed -n 's/^  time *\([0-9.]*\) ms.*/\1/p')
  states=$("$gen" linearize "$scene" | sed -n 's/^  state .*(\([0-9]*\) of \([0-9]*\)).*/\1 of \2/p')
  sweep=$("$gen" linearize "$scene" -q --sweep v=0.1:2:1000 | sed -n 's/^  sweep .*: \([0-9.]*\) s$/\1/p')
  ops=$(sed -n 's|^// Operations after common-subexpression elimination: \(rhs [0-9]*\).*|\1 ops|p' \
    "$(ls -t "${MAGGI_CACHE_DIR:-$HOME/.cache/maggi-gen}"/ntrailer_N$N-*/model.hpp | head -1)" 2>/dev/null | head -1 || true)
  sym="-"
  if [ "$N" -le 8 ]; then
    sym=$(timeout "$timeout_s" /usr/bin/python3 "$root/bench/linearize/sympy_linearize.py" "$N" 2>&1 | tail -1 || true)
    [ -n "$sym" ] || sym="did not finish in ${timeout_s} s"
  fi
  echo "N = $N: reduced state $states; maggi-gen linearize + eigenvalues ${lin} ms, 1000-point sweep ${sweep} s, $ops, SymPy: $sym"
done
echo "machine load: $(uptime)"
