#!/usr/bin/env bash
# Work-precision benchmark, maggi-gen vs the SciPy baseline, side by side in one run.
#   bench/work_precision/run.sh [--scene sled_free|stiff|sled_long] [--outdir DIR] [--repeats N]
#                               [--maggi-gen build/maggi-gen] [--methods LIST]
# sled_free (default): runs `"$maggi" work-precision models/scenes/sled_free.yaml` and
# shared/anchors/scipy/work_precision_sled.py on the same scene (free Chaplygin sleigh, closed-form
# reference). stiff, sled_long: `"$maggi" work-precision models/scenes/SCENE.yaml --reference-out`
# and bench/work_precision/scipy_scene.py against that same reference. Then prints the time to
# reach a max error of 1e-4, 1e-8, 1e-12 per method and the ratios. maggi-gen runs --backend
# compiled (waits for the compile on a cold cache): the timings are of the compiled object.
# Installs the Debian packages it needs when missing (idempotent). A benchmark: it prints what it
# measured and never passes or fails on time.
set -euo pipefail
cd "$(dirname "$0")/../.."

outdir=build/bench/work_precision
repeats=5
maggi=build/maggi-gen
scene=sled_free
methods=()
while [ $# -gt 0 ]; do
  case "$1" in
    --scene) scene=$2; shift 2 ;;
    --methods) methods=(--methods "$2"); shift 2 ;;
    --outdir) outdir=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --maggi-gen) maggi=$2; shift 2 ;;
    *) echo "usage: $0 [--scene sled_free|stiff|sled_long] [--outdir DIR] [--repeats N] [--maggi-gen PATH] [--methods LIST]" >&2; exit 2 ;;
  esac
done

need=()
for p in python3-scipy python3-numpy python3-mpmath; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if ((${#need[@]})); then
  echo "installing: ${need[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
[ -x "$maggi" ] || scripts/setup.sh  # builds build/maggi-gen

if [ "$scene" != sled_free ]; then
  case "$scene" in stiff|sled_long) ;; *) echo "error: unknown scene $scene (sled_free, stiff, sled_long)" >&2; exit 2 ;; esac
  outdir=$outdir/$scene
  mkdir -p "$outdir/maggi" "$outdir/scipy"
  echo "== maggi-gen work-precision models/scenes/$scene.yaml (compile once, then integration only is timed)"
  "$maggi" work-precision "models/scenes/$scene.yaml" -o "$outdir/maggi" --repeats "$repeats" "${methods[@]}" --backend compiled \
    --reference-out "$outdir/maggi/reference.csv" | tee "$outdir/maggi/work-precision.txt"
  echo
  echo "== SciPy solve_ivp (bench/work_precision/scipy_scene.py $scene, against maggi-gen's reference)"
  /usr/bin/python3 bench/work_precision/scipy_scene.py "$scene" "$outdir/maggi/reference.csv" --out "$outdir/scipy" \
    --repeats "$repeats" | tee "$outdir/scipy/scipy_$scene.txt"
  echo
  /usr/bin/python3 bench/work_precision/compare.py "$outdir/maggi/work-precision.csv" "$outdir/scipy/scipy_$scene.csv" \
    | tee "$outdir/comparison.md"
  echo
  uptime
  exit 0
fi

# the SciPy script sits beside the repository (shared/anchors/scipy), possibly read-only
scipy_script=""
for d in ../shared ../../shared /work/shared; do
  if [ -f "$d/anchors/scipy/work_precision_sled.py" ]; then scipy_script="$d/anchors/scipy/work_precision_sled.py"; break; fi
done
[ -n "$scipy_script" ] || { echo "error: shared/anchors/scipy/work_precision_sled.py not found" >&2; exit 1; }

mkdir -p "$outdir/maggi" "$outdir/scipy"
echo "== maggi-gen work-precision (compile once, then integration only is timed)"
"$maggi" work-precision models/scenes/sled_free.yaml -o "$outdir/maggi" --repeats "$repeats" --backend compiled \
  | tee "$outdir/maggi/work-precision.txt"
echo
echo "== SciPy solve_ivp ($scipy_script)"
/usr/bin/python3 "$scipy_script" --out "$outdir/scipy" --repeats "$repeats" | tee "$outdir/scipy/work_precision_sled.txt"
echo
/usr/bin/python3 bench/work_precision/compare.py "$outdir/maggi/work-precision.csv" \
  "$outdir/scipy/work_precision_sled.csv" | tee "$outdir/comparison.md"
