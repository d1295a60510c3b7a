#!/usr/bin/env bash
# feedcov: accuracy of feedcov measure against exact truth on synthetic scenes.
# Usage: tools/accuracy.sh [BUILD_DIR] [WORK_DIR] [SEED_BASE]. Prints one line per scene
# (seeds SEED_BASE+1 ..., default 1000) and a table of error against particle size.
# GPL-3.0-or-later.
set -euo pipefail
B=${1:-build}
W=${2:-/tmp/feedcov-accuracy}
SB=${3:-1000}
FC=$B/feedcov
SYNTH=$B/src/image/feedcov_synth
SCORE="python3 $(dirname "$0")/score.py"
mkdir -p "$W"
run() { # name measure-options -- synth-options
  local name=$1 mopt=$2
  shift 3
  "$SYNTH" -o "$W/$name.png" -t "$W/$name.csv" "$@" 2>/dev/null
  local t0 t1
  t0=$(date +%s.%N)
  "$FC" measure "$W/$name.png" -o "$W/$name.m.csv" -q $mopt || true
  t1=$(date +%s.%N)
  $SCORE "$W/$name.csv" "$W/$name.m.csv" --min-area 500 --json >"$W/$name.json"
  python3 - "$W/$name.json" "$name" "$(echo "$t1 - $t0" | bc)" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); a = r['all']
t = r['touching']['recall_pct']
print('%-22s %5d %7.2f%% %7.2f%% %8s  %7.3f%% %+7.3f%%  %7.3f%% %+7.3f%%  %5.2f s' % (
    sys.argv[2], r['truth'], r['recall_pct'], r['precision_pct'],
    '-' if t is None else '%.2f%%' % t,
    a['area']['median_abs_pct'], a['area']['bias_pct'],
    a['hull_perimeter']['median_abs_pct'], a['hull_perimeter']['bias_pct'], float(sys.argv[3])))
PY
}
echo "scene (2000x1500, >=500 px^2) truth  recall  precis. touching  area|e|med   bias   perim|e|med  bias   time"
S="--count 300 --seed"
run grey               ""          -- $S $((SB + 1))
run grey-pixel-counts  "--pixel"   -- $S $((SB + 1))
run grey-16bit         ""          -- $S $((SB + 2)) --depth 16
run grey-dark-bg       ""          -- $S $((SB + 3)) --dark
run colour-incl-pale   ""          -- $S $((SB + 4)) --colour
run noise-3pct         ""          -- $S $((SB + 5)) --noise 0.03
run blur-1px           ""          -- $S $((SB + 6)) --blur 1
run blur-1.5px         ""          -- $S $((SB + 12)) --blur 1.5
run lighting-40pct     ""          -- $S $((SB + 7)) --lighting 0.4
run touching-20pct     ""          -- $S $((SB + 8)) --touching 0.2
run touching-colour    ""          -- $S $((SB + 9)) --touching 0.2 --colour
run border-cut-30      ""          -- $S $((SB + 10)) --border-cut 30
echo
echo "error against particle size (grey, noise 1%, 2000x1500, lognormal areas 30-30000 px^2)"
"$SYNTH" -o "$W/sizes.png" -t "$W/sizes.csv" --count 1500 --seed $((SB + 11)) --area-median 400 \
  --area-sigma 1.2 --min-area 30 --max-area 30000 --gap 6 2>/dev/null
"$FC" measure "$W/sizes.png" -o "$W/sizes.m.csv" -q --min-area 10
"$FC" measure "$W/sizes.png" -o "$W/sizes.p.csv" -q --min-area 10 --pixel
echo "sub-pixel (feedcov measure):"
$SCORE "$W/sizes.csv" "$W/sizes.m.csv"
echo "pixel counts and pixel-centre hulls (feedcov measure --pixel):"
$SCORE "$W/sizes.csv" "$W/sizes.p.csv"
