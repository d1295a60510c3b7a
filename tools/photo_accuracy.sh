#!/usr/bin/env bash
# feedcov: feedcov measure on the photo-like scenes of tools/photo_scenes.sh, scored
# against their exact truth by overlap (tools/score_photo.py): one line per scene and the
# mean over the scenes of each kind.
# Usage: tools/photo_accuracy.sh BUILD_DIR SCENE_DIR [SEEDS...] [-- MEASURE_OPTIONS]
# (seeds default 1 2 3; scenes rendered if missing). GPL-3.0-or-later.
set -euo pipefail
B=$1
S=$2
shift 2
seeds=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  seeds+=("$1")
  shift
done
[ "${1:-}" = "--" ] && shift
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
HERE=$(cd "$(dirname "$0")" && pwd)
PY=${PYTHON:-python3}
kinds="dense dense-grey flakes pale lowcontrast darkdark sparse"
for s in "${seeds[@]}"; do
  [ -s "$S/dense-$s.jpg" ] || bash "$HERE/photo_scenes.sh" "$B" "$S" "$s" >/dev/null
done
printf '%-16s %5s %5s %7s %7s  %7s %7s  %7s %7s  %7s %6s\n' scene truth det recall precis \
  area bias perim bias rho_free time
for k in $kinds; do
  for s in "${seeds[@]}"; do
    n=$k-$s
    t0=$(date +%s.%N)
    "$B/feedcov" measure "$S/$n.jpg" -o "$S/$n.m.csv" --outlines "$S/$n.m.ol" -q "$@" || true
    t1=$(date +%s.%N)
    $PY "$HERE/score_photo.py" --labels "$S/$n.labels.png" --outlines "$S/$n.m.ol" \
      --measured "$S/$n.m.csv" --truth "$S/$n.truth.csv" --feedcov "$B/feedcov" --json \
      >"$S/$n.score.json"
    $PY "$HERE/photo_table.py" line "$S/$n.score.json" "$n" "$(echo "$t1 - $t0" | bc)"
  done
done
# the mean over the seeds of each kind
$PY "$HERE/photo_table.py" mean "$S" .score.json "${seeds[@]}"
