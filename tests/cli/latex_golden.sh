#!/usr/bin/env bash
# The sled's LaTeX (maggi-gen models/sled.yaml --latex) against the golden file: text is the product
# here. Its Maggi equations and reaction are the paper's quasi-velocity forms (Sec. V), v the forward
# speed and w = phi', K = X cos(phi) + Y sin(phi) (79), N = -X sin(phi) + Y cos(phi) (77):
#   (85) m v' - m s phi'^2 = K,  (86) m s v phi' + I phi'' = M,  (84) N^(r) = m v phi' + m s phi'' - N.
# MAGGI_REGENERATE_GOLDEN=1 rewrites the golden file (then review the diff) instead of comparing.
set -u
gen=$1 src=$2
golden=$src/tests/emit/golden/sled.tex
out=$(mktemp)
trap 'rm -f "$out"' EXIT
"$gen" "$src/models/sled.yaml" --latex >"$out" || { echo "FAIL: maggi-gen sled --latex"; exit 1; }
if [ "${MAGGI_REGENERATE_GOLDEN:-0}" = 1 ]; then
  cp "$out" "$golden"
  echo "regenerated $golden"
fi
diff -u "$golden" "$out" || { echo "FAIL: the sled's LaTeX differs from $golden (MAGGI_REGENERATE_GOLDEN=1 to accept)"; exit 1; }
for line in 'm \dot{v} - w^{2} m s &= X \cos \phi + Y \sin \phi \tag{35b}' \
            'I \dot{w} + w v m s &= M \tag{35b}' \
            '\lambda_{w,1} &= \dot{w} m s + X \sin \phi - Y \cos \phi + w v m \tag{50}' \
            '\dot{x} &= v \cos \phi \tag{20}' '\dot{y} &= v \sin \phi \tag{20}' '\dot{\phi} &= w \tag{20}'; do
  grep -qF -- "$line" "$golden" || { echo "FAIL: the golden file lacks the paper's equation: $line"; exit 1; }
done
echo "latex golden: the sled's equations are (84)-(86)"
