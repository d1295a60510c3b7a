#!/usr/bin/env bash
# feedcov measure and analyze --chessboard and --aruco (issue 19): a tilted photo measured in mm on
# the tray plane against its truth; the refusals' exit codes and one-line messages, with
# nothing written. Usage: calib.sh FEEDCOV TILT WORK_DIR. GPL-3.0-or-later.
set -u
FC=$1
TILT=$2
W=$3
rm -rf "$W"
mkdir -p "$W"
fails=0
pass=0

# expect CODE PATTERN -- command...: the exit code, and stderr matching PATTERN on one line
expect() {
  local code=$1 pat=$2
  shift 3
  "$@" >"$W/out" 2>"$W/err"
  local rc=$?
  if [[ $rc -ne $code ]] || { [[ -n $pat ]] && ! grep -Eq -- "$pat" "$W/err"; }; then
    echo "FAIL: $* -> exit $rc (want $code), stderr: $(head -c 300 "$W/err") (want /$pat/)"
    fails=$((fails + 1))
  else
    pass=$((pass + 1))
  fi
}
check() {
  if eval "$2"; then pass=$((pass + 1)); else echo "FAIL: $1"; fails=$((fails + 1)); fi
}

"$TILT" "$W/t20.jpg" --tilt 20 --boards 2 --seed 3 --truth "$W/t20.truth.csv"
"$TILT" "$W/none.jpg" --tilt 12 --boards 0 --seed 4
"$TILT" "$W/one.jpg" --tilt 12 --boards 1 --seed 5
"$TILT" "$W/disagree.jpg" --tilt 12 --boards 2 --square2 4.4 --seed 6

# a tilted photo: measured, in mm on the plane, the calibration said in the CSV
expect 0 "2 chessboard\(s\), residual [0-9.]+ px rms, tilt (19|20)\.[0-9] deg" -- \
  "$FC" measure "$W/t20.jpg" --chessboard 6x4:4 --boards 2 -o "$W/t20.csv"
check "scale comment" "grep -q '^# feedcov measure .*scale from 6x4 chessboards of 4 mm squares' $W/t20.csv"
check "calibration comment" "grep -Eq '^# .*t20.jpg: calibration: 2 chessboard\(s\), 48 corners; .*tilt (19|20)\.[0-9]+ deg' $W/t20.csv"
# every particle's area within 1 % of the truth (median within 0.5 %), matched by position
check "areas against the truth" "/usr/bin/python3 - '$W/t20.csv' '$W/t20.truth.csv' <<'PY'
import csv, sys, math
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#'))]
truth = list(csv.DictReader(open(sys.argv[2])))
errs = []
for t in truth:
    x, y = float(t['cx_px']), float(t['cy_px'])
    r = min(rows, key=lambda r: math.hypot(float(r['cx_px']) - x, float(r['cy_px']) - y))
    if math.hypot(float(r['cx_px']) - x, float(r['cy_px']) - y) > 3:
        sys.exit('particle at %.0f,%.0f not found' % (x, y))
    errs.append(abs(float(r['area_mm2']) / float(t['area_mm2']) - 1))
errs.sort()
med = errs[len(errs) // 2]
print('t20: %d particles (%d rows), median |area error| %.3f %%, largest %.3f %%' % (len(errs), len(rows), 100 * med, 100 * errs[-1]))
sys.exit(0 if len(rows) == len(truth) and med < 0.005 and errs[-1] < 0.01 else 1)
PY"
# the outlines in mm on the tray
expect 0 "" -- "$FC" measure "$W/t20.jpg" --chessboard 6x4:4 -q -o "$W/t20b.csv" --outlines "$W/t20.outlines"
check "outlines in mm" "grep -q 'mm' $W/t20.outlines && [ \$(grep -vc '^#' $W/t20.outlines) -eq 40 ]"

# refusals: exit 12, the reason on one line, no table written
expect 12 "none.jpg: calibration target refused: no 6x4 chessboard found" -- \
  "$FC" measure "$W/none.jpg" --chessboard 6x4:4 -o "$W/none.csv"
check "no table for a refused photo" "[ ! -e $W/none.csv ]"
expect 12 "one.jpg: calibration target refused: 1 6x4 chessboard found, 2 expected" -- \
  "$FC" measure "$W/one.jpg" --chessboard 6x4:4 --boards 2 -o "$W/one.csv"
expect 12 "disagree.jpg: calibration target refused: the chessboards disagree: board 2" -- \
  "$FC" measure "$W/disagree.jpg" --chessboard 6x4:4 -o "$W/disagree.csv"
check "no table for disagreeing boards" "[ ! -e $W/disagree.csv ]"
# several photos: the refused one skipped and reported, the exit code its
expect 12 "none.jpg: calibration target refused" -- \
  "$FC" measure "$W/t20.jpg" "$W/none.jpg" --chessboard 6x4:4 -q -o "$W/two.csv"
check "the good photo written" "grep -q '^# .*none.jpg: calibration: chessboard refused (0 found)' $W/two.csv && [ \$(grep -c 't20.jpg,' $W/two.csv) -eq 40 ]"

# bad values
expect 2 "--chessboard: '6x4' is not COLSxROWS:SQUARE_MM" -- "$FC" measure "$W/t20.jpg" --chessboard 6x4
expect 2 "--chessboard: 'x4:4' is not COLSxROWS:SQUARE_MM" -- "$FC" measure "$W/t20.jpg" --chessboard x4:4
expect 2 "--chessboard \(square size\)" -- "$FC" measure "$W/t20.jpg" --chessboard 6x4:four
expect 3 "--chessboard: 1x4 inner corners: each must be 2..64" -- "$FC" measure "$W/t20.jpg" --chessboard 1x4:4
expect 3 "--chessboard: square size 0 mm must be > 0" -- "$FC" measure "$W/t20.jpg" --chessboard 6x4:0
expect 3 "--chessboard: border -1 mm must be >= 0" -- "$FC" measure "$W/t20.jpg" --chessboard 6x4:4:-1
expect 2 "--chessboard or --aruco gives the scale: no --scale or --dpi with it" -- \
  "$FC" measure "$W/t20.jpg" --chessboard 6x4:4 --scale 0.1
expect 2 "--boards: give --chessboard or --aruco too" -- "$FC" measure "$W/t20.jpg" --boards 2 --scale 0.1
expect 3 "--boards: 9 is outside 1..8" -- "$FC" measure "$W/t20.jpg" --chessboard 6x4:4 --boards 9

# analyze: the calibration in summary.json; a refused photo listed with its reason
expect 12 "none.jpg: calibration target refused" -- \
  "$FC" analyze "$W/t20.jpg" "$W/none.jpg" --chessboard 6x4:4 --bootstrap 20 --gof-resamples 19 \
  --no-plots -o "$W/rep"
check "summary.json calibration" "/usr/bin/python3 - '$W/rep/summary.json' <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
a, b = s['images']
c = a['calibration']
ok = (c['boards'] == 2 and c['corners'] == 48 and not c['refused'] and 19 < c['tilt_deg'] < 21
      and 0 < c['area_uncertainty_max'] < 0.01 and c['mm_per_px_min'] < c['mm_per_px_centre'] < c['mm_per_px_max']
      and len(c['homography_px_to_mm']) == 9 and b['status'] == 'failed' and b['exit_code'] == 12
      and b['calibration']['refused'] and 'no 6x4 chessboard' in b['calibration']['reason'])
sys.exit(0 if ok else 1)
PY"
check "report gives the calibration" "grep -q 'units from 2 chessboard(s)</b>, 48 corners' $W/rep/report.html"
expect 2 "images need a scale: give --scale MM_PER_PX, --dpi DPI or --chessboard" -- \
  "$FC" analyze "$W/t20.jpg" -o "$W/rep2"
expect 2 "--chessboard or --aruco gives the scale" -- "$FC" analyze "$W/t20.jpg" --chessboard 6x4:4 --dpi 300 -o "$W/rep2"
check "no report folder for usage errors" "[ ! -e $W/rep2 ]"

# ArUco markers (4X4_50, 20 mm) instead of boards: measured, the refusals, bad values
"$TILT" "$W/m20.jpg" --tilt 20 --boards 0 --markers 4 --seed 7 --truth "$W/m20.truth.csv"
"$TILT" "$W/m1.jpg" --tilt 12 --boards 0 --markers 1 --seed 8
"$TILT" "$W/mcut.jpg" --tilt 12 --boards 0 --markers 2 --marker1 0.08,0.5 --seed 9
"$TILT" "$W/mdis.jpg" --tilt 12 --boards 0 --markers 4 --marker-size2 22 --seed 10
expect 0 "4 ArUco marker\(s\), residual [0-9.]+ px rms, tilt (19|20)\.[0-9] deg" -- \
  "$FC" measure "$W/m20.jpg" --aruco 4X4_50:20 --boards 4 -o "$W/m20.csv"
check "aruco scale comment" "grep -q '^# feedcov measure .*scale from ArUco markers of 20 mm (dictionary 0' $W/m20.csv"
check "aruco calibration comment" "grep -Eq '^# .*m20.jpg: calibration: 4 ArUco marker\(s\), 16 corners; .*tilt (19|20)\.[0-9]+ deg' $W/m20.csv"
check "aruco areas against the truth" "/usr/bin/python3 - '$W/m20.csv' '$W/m20.truth.csv' <<'PY'
import csv, sys, math
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#'))]
truth = list(csv.DictReader(open(sys.argv[2])))
ea, ep = [], []
for t in truth:
    x, y = float(t['cx_px']), float(t['cy_px'])
    r = min(rows, key=lambda r: math.hypot(float(r['cx_px']) - x, float(r['cy_px']) - y))
    if math.hypot(float(r['cx_px']) - x, float(r['cy_px']) - y) > 3:
        sys.exit('particle at %.0f,%.0f not found' % (x, y))
    ea.append(abs(float(r['area_mm2']) / float(t['area_mm2']) - 1))
    ep.append(abs(float(r['hull_perimeter_mm']) / float(t['hull_perimeter_mm']) - 1))
ea.sort(); ep.sort()
print('m20: %d particles (%d rows), median |area error| %.3f %%, |perimeter error| %.3f %%' % (len(ea), len(rows), 100 * ea[len(ea) // 2], 100 * ep[len(ep) // 2]))
sys.exit(0 if len(rows) == len(truth) and ea[len(ea) // 2] < 0.005 and ep[len(ep) // 2] < 0.005 else 1)
PY"
expect 12 "none.jpg: calibration target refused: no ArUco marker of dictionary 4X4_50 found" -- \
  "$FC" measure "$W/none.jpg" --aruco 4X4_50:20 -o "$W/mnone.csv"
check "no table without markers" "[ ! -e $W/mnone.csv ]"
expect 12 "m1.jpg: calibration target refused: only one ArUco marker \(id 0\) found: at least 2" -- \
  "$FC" measure "$W/m1.jpg" --aruco 4X4_50:20 -o "$W/m1.csv"
expect 12 "mcut.jpg: calibration target refused: ArUco marker 1 \(id 0\) is cut by the image frame" -- \
  "$FC" measure "$W/mcut.jpg" --aruco 4X4_50:20 -o "$W/mcut.csv"
expect 12 "mdis.jpg: calibration target refused: the ArUco markers disagree" -- \
  "$FC" measure "$W/mdis.jpg" --aruco 4X4_50:20 -o "$W/mdis.csv"
expect 12 "m20.jpg: calibration target refused: 4 ArUco markers of dictionary 4X4_50 found, 3 expected" -- \
  "$FC" measure "$W/m20.jpg" --aruco 4X4_50:20 --boards 3 -o "$W/m3.csv"
check "no tables for refused markers" "[ ! -e $W/m1.csv ] && [ ! -e $W/mcut.csv ] && [ ! -e $W/mdis.csv ] && [ ! -e $W/m3.csv ]"
expect 2 "--aruco: '4X4_50' is not DICT:SIZE_MM" -- "$FC" measure "$W/m20.jpg" --aruco 4X4_50
expect 3 "--aruco: '4X4_51' is not one of OpenCV's dictionaries" -- "$FC" measure "$W/m20.jpg" --aruco 4X4_51:20
expect 2 "--aruco \(marker side\)" -- "$FC" measure "$W/m20.jpg" --aruco 4X4_50:big
expect 3 "--aruco: marker side 0 mm must be > 0" -- "$FC" measure "$W/m20.jpg" --aruco 4X4_50:0
expect 3 "--aruco: margin -2 mm must be >= 0" -- "$FC" measure "$W/m20.jpg" --aruco 4X4_50:20:-2
expect 2 "--chessboard, --aruco: give one calibration target" -- \
  "$FC" measure "$W/m20.jpg" --aruco 4X4_50:20 --chessboard 6x4:4
expect 12 "" -- "$FC" analyze "$W/m20.jpg" "$W/m1.jpg" --aruco 4X4_50:20 --bootstrap 20 \
  --gof-resamples 19 --no-plots -o "$W/mrep"
check "summary.json aruco calibration" "/usr/bin/python3 - '$W/mrep/summary.json' <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
a, b = s['images']
c = a['calibration']
ok = (c['target'] == 'aruco' and c['boards'] == 4 and c['corners'] == 16 and 19 < c['tilt_deg'] < 21
      and b['calibration']['refused'] and 'only one ArUco marker' in b['calibration']['reason'])
sys.exit(0 if ok else 1)
PY"
check "report gives the markers" "grep -q 'units from 4 ArUco marker(s)</b>, 16 corners' $W/mrep/report.html"

echo "calib.sh: $pass passed, $fails failed"
[[ $fails -eq 0 ]]
