#!/usr/bin/env bash
# --latex-doc produces a document that pdflatex compiles, for the small and the large models.
set -u
gen=$1 src=$2 pdflatex=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
for model in sled sled_dependent ntrailer/ntrailer_N2 ntrailer/ntrailer_N8 \
    sled_bodies cartesian_pendulum double_pendulum turntable_ball rolling_disk diff_drive; do
  name=$(basename "$model")
  "$gen" "$src/models/$model.yaml" --latex-doc >"$dir/$name.tex" || { echo "FAIL: maggi-gen $model"; exit 1; }
  (cd "$dir" && "$pdflatex" -interaction=nonstopmode -halt-on-error "$name.tex" >"$name.out" 2>&1) \
    || { echo "FAIL: pdflatex $model"; tail -20 "$dir/$name.out"; exit 1; }
  [ -s "$dir/$name.pdf" ] || { echo "FAIL: no PDF for $model"; exit 1; }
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
