#!/usr/bin/env bash
# feedcov: how far the convex theory is off for real, non-convex particle outlines (issue 5).
# For each sample: the outlines (from feedcov measure --outlines on the photos in data/images;
# hand-edited grain outlines from ../shared/data when present; synthetic flakes), deposited
# by feedcov simulate as they are and as their convex hulls, against the predictor with the
# particles' areas and hull perimeters (the paper's convex theory). Prints a Markdown table.
# Usage: tools/nonconvex.sh [BUILD_DIR] [WORK_DIR] [DROPS] [REPLICAS]. GPL-3.0-or-later.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
B=${1:-$root/build}
W=${2:-/tmp/feedcov-nonconvex}
DROPS=${3:-100000}
REPS=${4:-16}
FC=$B/feedcov
mkdir -p "$W"
img=$root/data/images
shared=$root/../shared/data
samples=()
for nf in rice:rice-count-50-640x480-IMG_7802.jpg beans:red-beans-count-31_640x480-IMG_7804.jpg \
  coins:coins.png; do
  name=${nf%%:*} f=${nf#*:}
  "$FC" measure "$img/$f" -o "$W/$name.csv" --outlines "$W/$name.ol" -q
  samples+=("$name, $f (feedcov measure):$W/$name.ol")
done
if [[ -f $shared/grains/torrey_pines_grains.geojson ]]; then
  python3 "$here/geojson_outlines.py" "$shared/grains/torrey_pines_grains.geojson" >"$W/torrey.ol" 2>/dev/null
  samples+=("torrey_pines pebbles (hand-edited):$W/torrey.ol")
fi
python3 "$here/flakes.py" 200 1 0.35 >"$W/flakes.ol"
samples+=("synthetic flakes (tools/flakes.py 200 1 0.35):$W/flakes.ol")

echo "Simulation: $DROPS drops x $REPS replicas per run, seed 1, omega grid 0.05..1 (20 points)."
echo
echo "| sample | particles | solidity (median) | omega | rho_free outlines (sim) | convex theory | difference | rho_free hulls (sim) | hull theory | rho_stick(1) outlines (sim) | convex theory | seconds outlines / hulls |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for s in "${samples[@]}"; do
  label=${s%%:*} file=${s#*:}
  t0=$(date +%s.%N)
  "$FC" simulate --particles "$file" --drops "$DROPS" --replicas "$REPS" --threads "$(nproc)" --seed 1 \
    --points 20 --omega-max 1 --json -o "$W/sim.json"
  t1=$(date +%s.%N)
  "$FC" simulate --particles "$file" --hull --drops "$DROPS" --replicas "$REPS" --threads "$(nproc)" --seed 1 \
    --points 20 --omega-max 1 --json -o "$W/simh.json"
  t2=$(date +%s.%N)
  PYTHONPATH="$here" python3 - "$label" "$file" "$W/sim.json" "$W/simh.json" "$t0" "$t1" "$t2" <<'PY'
import json, math, statistics, sys
from outlines import area, hull, read
label, path, fo, fh, t0, t1, t2 = sys.argv[1:]
o, h = json.load(open(fo)), json.load(open(fh))
sol = [area(p) / area(hull(p)) for p in read(path) if len(p) >= 3]
wopt = o['prediction']['omega_opt']
i = min(range(len(o['points'])), key=lambda k: abs(o['points'][k]['omega'] - wopt))
p, q = o['points'][i], h['points'][i]
e = p['pred_finite_rho_free']
d = p['rho_free'] - e
last = o['points'][-1]
print('| %s | %d | %.3f | %.2f | %.5f +- %.5f | %.5f | %+.2f%% (z %+.1f) | %.5f +- %.5f | %.5f | %.5f +- %.5f | %.5f | %.1f / %.1f |' % (
    label, len(o['types']), statistics.median(sol), p['omega'], p['rho_free'], p['rho_free_se'], e,
    100 * d / e, d / p['rho_free_se'], q['rho_free'], q['rho_free_se'], q['pred_finite_rho_free'],
    last['rho_stick'], last['rho_stick_se'], last['pred_finite_rho_stick'],
    float(t1) - float(t0), float(t2) - float(t1)))
PY
done
