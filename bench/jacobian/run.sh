#!/usr/bin/env bash
# Jacobians side by side in one run: symbolic (`maggi-gen --jacobian symbolic`, where the derivation
# forms one), forward-mode AD of rhs's code (`--jacobian ad`), forward-mode AD on rhs's tape
# (`--jacobian tape`) and central differences of rhs (the shim's fallback), per model: accuracy against the long double AD Jacobian, time per call, header size,
# and g++ -O2 time and peak memory of every kernel of the header in double (bench/compile_tu.cpp).
#   bench/jacobian/run.sh [--maggi-gen BIN] [--outdir DIR] [MODEL ...]   (models relative to models/, no .yaml)
# Never passes or fails on time; the load average is printed with the table (the machine is shared).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$root/build/maggi-gen
out=$root/build/bench/jacobian
models=()
while [ $# -gt 0 ]; do
  case $1 in
    --maggi-gen) bin=$2; shift 2 ;;
    --outdir) out=$2; shift 2 ;;
    *) models+=("$1"); shift ;;
  esac
done
[ ${#models[@]} -gt 0 ] || models=(sled rolling_disk diff_drive ntrailer/ntrailer_N4 ntrailer/ntrailer_N8 ntrailer/ntrailer_N16
                                  ntrailer/ntrailer_N32)
mkdir -p "$out"
cxx="g++ -O2 -std=c++20"
echo "load before: $(uptime)"
printf '| model | n_state | ops rhs | ops symbolic J | auto picks | header KB sym / AD / tape | g++ -O2 s sym / AD / tape | peak MB sym / AD / tape | rhs us | J us sym / AD / tape / CD | AD/sym time | tape/AD time | CD/AD time | max rel err sym / AD / tape / CD |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n'
for m in "${models[@]}"; do
  stem=$(basename "$m")
  "$bin" "$root/models/$m.yaml" --quiet --jacobian ad --namespace "${stem}_ad" -o "$out/${stem}_ad.hpp"
  "$bin" "$root/models/$m.yaml" --quiet --jacobian tape --namespace "${stem}_tape" -o "$out/${stem}_tape.hpp"
  "$bin" "$root/models/$m.yaml" --quiet --jacobian symbolic --namespace "${stem}_sym" -o "$out/${stem}_sym.hpp"
  auto_kind=$("$bin" "$root/models/$m.yaml" -o "$out/${stem}_auto.hpp" | sed -n 's/^  jacobian: \([A-Za-z -]*\).*/\1/p' | sed 's/ of rhs//')
  ops_line=$(grep -m1 '^// Operations after' "$out/${stem}_ad.hpp")
  ops_rhs=$(sed 's/.*rhs \([0-9]*\),.*/\1/' <<<"$ops_line")
  ops_sym=$(grep -m1 '^// Operations after' "$out/${stem}_sym.hpp" | sed -n 's/.*, jacobian \([0-9]*\)$/\1/p')
  [ -n "$ops_sym" ] || ops_sym="not formed"
  variants=(ad tape)
  sym_def=()
  if grep -q 'jacobian_kind = "symbolic"' "$out/${stem}_sym.hpp"; then
    variants=(sym ad tape)
    sym_def=(-include "$out/${stem}_sym.hpp" "-DSYM_NS=${stem}_sym")
  fi
  declare -A kb=() secs=() mb=()
  for v in "${variants[@]}"; do
    h="$out/${stem}_${v}.hpp"
    kb[$v]=$(( $(wc -c <"$h") / 1024 ))
    /usr/bin/time -f "%e %M" -o "$out/${stem}_${v}.time" $cxx -include "$h" "-DMODEL_NS=${stem}_${v}" -c "$root/bench/compile_tu.cpp" -o "$out/${stem}_${v}.o"
    read -r s k <"$out/${stem}_${v}.time"
    secs[$v]=$s
    mb[$v]=$(( k / 1024 ))
  done
  $cxx -include "$out/${stem}_ad.hpp" "${sym_def[@]}" -include "$out/${stem}_tape.hpp" "-DTAPE_NS=${stem}_tape" \
    "-DAD_NS=${stem}_ad" "$root/bench/jacobian/jacobian_bench.cpp" -o "$out/${stem}_bench"
  line=$("$out/${stem}_bench")
  get() { sed -n "s/.*$1=\([^ ]*\).*/\1/p" <<<"$line"; }
  ns=$(get n_state); rhs=$(get rhs_us); sym=$(get sym_us); adt=$(get ad_us); tp=$(get tape_us); cd=$(get cd_us)
  se=$(get sym_err); ae=$(get ad_err); te=$(get tape_err); ce=$(get cd_err)
  ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a + 0 < 0 || b + 0 <= 0) print "-"; else printf "%.2f", a / b }'; }
  ad_over_sym=$(ratio "$adt" "$sym")
  if [ "$sym" = "-1" ]; then sym="-"; se="-"; ad_over_sym="-"; fi
  printf '| %s | %s | %s | %s | %s | %s / %s / %s | %s / %s / %s | %s / %s / %s | %s | %s / %s / %s / %s | %s | %s | %s | %s / %s / %s / %s |\n' \
    "$stem" "$ns" "$ops_rhs" "$ops_sym" "$auto_kind" "${kb[sym]:--}" "${kb[ad]}" "${kb[tape]}" "${secs[sym]:--}" "${secs[ad]}" \
    "${secs[tape]}" "${mb[sym]:--}" "${mb[ad]}" "${mb[tape]}" "$rhs" "$sym" "$adt" "$tp" "$cd" "$ad_over_sym" \
    "$(ratio "$tp" "$adt")" "$(ratio "$cd" "$adt")" "$se" "$ae" "$te" "$ce"
  unset kb secs mb
done
echo "load after: $(uptime)"
