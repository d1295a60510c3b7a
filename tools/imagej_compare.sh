#!/usr/bin/env bash
# feedcov: ImageJ's Analyze Particles and feedcov measure side by side on the same
# synthetic scenes: counts, accuracy against the exact truth, time.
# Usage: tools/imagej_compare.sh [BUILD_DIR] [WORK_DIR]   (needs Debian imagej, xvfb,
# a JDK; tools/deps.sh --tools installs them). GPL-3.0-or-later.
set -euo pipefail
B=${1:-build}
W=${2:-/tmp/feedcov-imagej}
HERE=$(cd "$(dirname "$0")" && pwd)
IJ=/usr/share/java/ij.jar
mkdir -p "$W/classes"
javac -cp "$IJ" -d "$W/classes" "$HERE/imagej/MeasureHull.java"
ij() { xvfb-run -a java -Xmx8g -cp "$IJ:$W/classes" MeasureHull "$@"; }
now() { date +%s.%N; }
summary() { # truth measured format
  python3 "$HERE/score.py" "$1" "$2" --format "$3" --min-area 500 --json | python3 -c '
import json, sys
r = json.load(sys.stdin); a = r["all"]
print("%5d %5d %7.2f%% %7.2f%%  %7.3f%% %+7.3f%%  %7.3f%% %+7.3f%%" % (r["truth"], r["detections"],
      r["recall_pct"], r["precision_pct"], a["area"]["median_abs_pct"], a["area"]["bias_pct"],
      a["hull_perimeter"]["median_abs_pct"], a["hull_perimeter"]["bias_pct"]))'
}
scene() { # name -- synth options
  local name=$1
  shift 2
  [[ -s $W/$name.png ]] || "$B/src/image/feedcov_synth" -o "$W/$name.png" -t "$W/$name.csv" "$@" 2>/dev/null
  local t0 t1 t2 t3 ijt
  t0=$(now)
  "$B/feedcov" measure "$W/$name.png" -o "$W/$name.fc.csv" -q
  t1=$(now)
  ijt=$(ij "$W/$name.png" Default "$W/$name.ij.csv" | sed -n 's/.*analyze \([0-9.]*\) s/\1/p')
  t2=$(now)
  printf '%-16s feedcov  %s  %6.2f s\n' "$name" "$(summary "$W/$name.csv" "$W/$name.fc.csv" feedcov)" \
    "$(echo "$t1 - $t0" | bc)"
  printf '%-16s ImageJ   %s  %6.2f s (Analyze Particles %s s)\n' "" \
    "$(summary "$W/$name.csv" "$W/$name.ij.csv" imagej)" "$(echo "$t2 - $t1" | bc)" "$ijt"
}
echo "particles >= 500 px^2; errors against exact truth; ImageJ: Default threshold, 8-connected,"
echo "edge particles excluded, Area = pixel count, hull = Roi.getConvexHull() (pixel corners)."
echo "scene                     truth  det.  recall  precis.  area|e|med   bias   hull-P|e|med  bias    wall time"
scene grey      -- --count 300 --seed 2001
scene grey-16bit -- --count 300 --seed 2002 --depth 16
scene touching  -- --count 300 --seed 2003 --touching 0.2
scene colour    -- --count 300 --seed 2004 --colour
