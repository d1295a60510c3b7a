#!/usr/bin/env bash
# feedcov: the ImageJ workflow users know (8-bit, Default auto-threshold with the dark/light
# side chosen from the image, Convert to Mask, Fill Holes, Watershed, Analyze Particles
# excluding edges, size >= 20 px as feedcov measure's --min-area; tools/imagej/
# PhotoParticles.java) on the photo-like scenes of tools/photo_scenes.sh, scored exactly as
# tools/photo_accuracy.sh scores feedcov measure (tools/score_photo.py, same columns): one
# line per scene and the mean over the seeds of each kind.
# Usage: tools/imagej_photo.sh BUILD_DIR SCENE_DIR [SEEDS...]   (seeds default 1 2 3;
# scenes rendered if missing; BUILD_DIR's feedcov is used for predict only). Writes
# SCENE_DIR/NAME.ij.{csv,ol,score.json}. Needs Debian imagej, xvfb, a JDK (tools/deps.sh
# --tools). time: the wall time of the ImageJ run (JVM start-up and reading the file
# included); analyze: ImageJ's own time from the 8-bit conversion to the hulls.
# GPL-3.0-or-later.
set -euo pipefail
B=$1
S=$2
shift 2
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
HERE=$(cd "$(dirname "$0")" && pwd)
PY=${PYTHON:-python3}
IJ=/usr/share/java/ij.jar
for c in xvfb-run java javac; do
  command -v $c >/dev/null || { echo "imagej_photo.sh: $c missing (apt-get install imagej xvfb default-jdk-headless)" >&2; exit 1; }
done
[ -r $IJ ] || { echo "imagej_photo.sh: $IJ missing (apt-get install imagej)" >&2; exit 1; }
C=$(mktemp -d)
trap 'rm -rf "$C"' EXIT
javac -cp "$IJ" -d "$C" "$HERE/imagej/MeasureHull.java" "$HERE/imagej/PhotoParticles.java"
kinds="dense dense-grey flakes pale lowcontrast darkdark sparse"
for s in "${seeds[@]}"; do
  [ -s "$S/dense-$s.jpg" ] || bash "$HERE/photo_scenes.sh" "$B" "$S" "$s" >/dev/null
done
printf '%-16s %5s %5s %7s %7s  %7s %7s  %7s %7s  %7s %6s %7s\n' scene truth det recall precis \
  area bias perim bias rho_free time analyze
for k in $kinds; do
  for s in "${seeds[@]}"; do
    n=$k-$s
    rm -f "$S/$n.ij.score.json"
    t0=$(date +%s.%N)
    log=$(xvfb-run -a java -Xmx2g -cp "$IJ:$C" PhotoParticles "$S/$n.jpg" "$S/$n.ij.csv" \
      "$S/$n.ij.ol" 20) || { echo "$n: ImageJ failed" >&2; continue; }
    t1=$(date +%s.%N)
    $PY "$HERE/score_photo.py" --labels "$S/$n.labels.png" --outlines "$S/$n.ij.ol" \
      --measured "$S/$n.ij.csv" --truth "$S/$n.truth.csv" --feedcov "$B/feedcov" --json \
      >"$S/$n.ij.score.json"
    $PY "$HERE/photo_table.py" line "$S/$n.ij.score.json" "$n" "$(echo "$t1 - $t0" | bc)" \
      "$(echo "$log" | sed -n 's/.*analyze \([0-9.]*\) s.*/\1/p')"
  done
done
# the mean over the seeds of each kind
$PY "$HERE/photo_table.py" mean "$S" .ij.score.json "${seeds[@]}"
