#!/usr/bin/env bash
# Every library model's --latex-doc compiles with pdflatex, contains its Maggi equations (one
# \tag{35b} per independent speed) and its reactions (one \tag{50} per constraint), and stays within
# the page budget 4 + 2 n (n coordinates): measured 2 pages for the sled, 26 for ntrailer_N16 and 36
# for ntrailer_N32 (n = 35) when the budget was set.
set -u
gen=$1 src=$2 pdflatex=$3
pdfinfo=$(command -v pdfinfo) || { echo "FAIL: pdfinfo (poppler-utils, scripts/setup.sh) is needed for the page budget"; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
count() { grep -o "$1" "$2" | wc -l; }
for path in "$src"/models/*.yaml "$src"/models/ntrailer/*.yaml; do
  name=$(basename "$path" .yaml)
  "$gen" "$path" --latex-doc >"$dir/$name.tex" || { echo "FAIL: maggi-gen $name"; exit 1; }
  (cd "$dir" && "$pdflatex" -interaction=nonstopmode -halt-on-error "$name.tex" >"$name.out" 2>&1) \
    || { echo "FAIL: pdflatex $name"; tail -20 "$dir/$name.out"; exit 1; }
  [ -s "$dir/$name.pdf" ] || { echo "FAIL: no PDF for $name"; exit 1; }
  # n, m, k from the summary line "n = 3 coordinates (...), m = 1 constraint, 2 independent speeds"
  summary=$("$gen" "$path" | sed -n 2p)
  n=$(echo "$summary" | sed -E 's/.*n = ([0-9]+) coordinate.*/\1/')
  m=$(echo "$summary" | sed -E 's/.*m = ([0-9]+) constraint.*/\1/')
  k=$(echo "$summary" | sed -E 's/.* ([0-9]+) independent speed.*/\1/')
  grep -q "section\*{Maggi's equations, Eq. (35b)}" "$dir/$name.tex" || { echo "FAIL: $name has no Maggi section"; exit 1; }
  [ "$(count '\\tag{35b}' "$dir/$name.tex")" -eq "$k" ] || { echo "FAIL: $name: not $k Maggi equations"; exit 1; }
  [ "$(count '\\tag{50}' "$dir/$name.tex")" -eq "$m" ] || { echo "FAIL: $name: not $m reactions"; exit 1; }
  [ "$(count '\\tag{20}' "$dir/$name.tex")" -eq "$n" ] || { echo "FAIL: $name: not $n kinematic equations"; exit 1; }
  if grep -q "too large for closed forms" "$dir/$name.tex"; then echo "FAIL: $name: equations left out"; exit 1; fi
  pages=$("$pdfinfo" "$dir/$name.pdf" | awk '/^Pages:/{print $2}')
  budget=$((4 + 2 * n))
  [ "$pages" -le "$budget" ] || { echo "FAIL: $name: $pages pages, budget $budget"; exit 1; }
  echo "$name: n = $n, $pages pages (budget $budget)"
done
# the null-space formulation's document (no completion, no inverse)
for model in sled_dependent ntrailer/ntrailer_N8 cartesian_pendulum; do
  name=$(basename "$model")_ns
  "$gen" "$src/models/$model.yaml" --formulation null_space --latex-doc >"$dir/$name.tex" \
    || { echo "FAIL: maggi-gen $model --formulation null_space"; exit 1; }
  (cd "$dir" && "$pdflatex" -interaction=nonstopmode -halt-on-error "$name.tex" >"$name.out" 2>&1) \
    || { echo "FAIL: pdflatex $model (null space)"; tail -20 "$dir/$name.out"; exit 1; }
done
echo "latex: all documents compiled"
