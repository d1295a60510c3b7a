#!/usr/bin/env bash
# feedcov measure --pile: a pile of pebbles with no tray in view (torrey_pines.jpg, 379
# hand-edited outlines) parted along its gaps, scored one to one by IoU against the hand
# outlines (tools/score_photo.py); the threshold mode, for contrast, finds almost none.
# Usage: pile.sh FEEDCOV DATA_DIR TOOLS_DIR WORK_DIR. GPL-3.0-or-later.
set -u
FC=$1
DATA=$2
TOOLS=$3
W=$4
rm -rf "$W"
mkdir -p "$W"
source "$(dirname "$0")/ci.sh"
fails=0
pass=0
check() {
  if eval "$2"; then pass=$((pass + 1)); else echo "FAIL: $1"; fails=$((fails + 1)); fi
}
img=$DATA/torrey_pines.jpg
lab=$DATA/torrey_pines_labels_from_geojson.png
for mode in on off; do
  "$FC" measure "$img" --pile $mode -o "$W/$mode.csv" --outlines "$W/$mode.ol" -q 2>"$W/$mode.err"
  check "measure --pile $mode exits 0 ($(head -c 200 "$W/$mode.err"))" "[[ $? -eq 0 ]]"
done
check "the CSV says pile mode ran" "grep -q ': pile mode: [0-9]* particle cores' '$W/on.csv'"
check "no pile line without --pile on" "! grep -q ': pile mode:' '$W/off.csv'"
check "every particle has an area > 0" \
  "awk -F, '!/^#/ && NR > 2 && !(\$5 > 0) {bad = 1} END {exit bad}' '$W/on.csv'"
"$FC" measure "$img" --pile sometimes -o "$W/bad.csv" 2>"$W/bad.err"
check "--pile sometimes is a usage error (exit 2)" "[[ $? -eq 2 ]] && grep -q -- '--pile' '$W/bad.err' && [[ ! -e '$W/bad.csv' ]]"
if python3 -c 'import numpy, PIL, skimage' 2>/dev/null; then
  for mode in on off; do
    python3 "$TOOLS/score_photo.py" --labels "$lab" --outlines "$W/$mode.ol" \
      --measured "$W/$mode.csv" --json >"$W/$mode.json"
  done
  # measured: 73 % with --pile on, 0.8 % without
  check "pile mode matches >= 65 % of the hand outlines at IoU >= 0.5" \
    "python3 -c \"import json,sys; r=json.load(open('$W/on.json')); print('pile: recall %.1f %%, precision %.1f %%, IoU median %.3f' % (r['recall_pct'], r['precision_pct'], r['iou_median'])); sys.exit(not r['recall_pct'] >= 65)\""
  check "the threshold mode matches < 5 %" \
    "python3 -c \"import json,sys; sys.exit(not json.load(open('$W/off.json'))['recall_pct'] < 5)\""
else
  fc_missing "python3 with numpy, PIL and skimage (the scorer)" || fails=$((fails + 1))
fi
echo "pile: $pass passed, $fails failed"
[[ $fails -eq 0 ]]
