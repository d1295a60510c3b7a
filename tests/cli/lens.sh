#!/usr/bin/env bash
# feedcov calibrate and measure/analyze --camera (issue 19): six photos through a radial
# lens distortion (k1 -0.15, k2 0.05; tools/synth/tilt.cpp) calibrated into a camera file,
# a distorted photo at a tilt of 20 degrees measured with and without it against its
# truth; the camera in the CSV comment, summary.json and the report.
# Usage: lens.sh FEEDCOV TILT WORK_DIR. GPL-3.0-or-later.
set -u
FC=$1
TILT=$2
W=$3
rm -rf "$W"
mkdir -p "$W"
fails=0
pass=0
check() {
  if eval "$2"; then pass=$((pass + 1)); else echo "FAIL: $1"; fails=$((fails + 1)); fi
}
D=(--k1 -0.15 --k2 0.05 --particles 0)
"$TILT" "$W/c1.png" "${D[@]}" --tilt 20 --board1 0.2,0.24 --seed 1
"$TILT" "$W/c2.png" "${D[@]}" --tilt 10 --roll 15 --yaw 30 --board1 0.8,0.22 --seed 2
"$TILT" "$W/c3.png" "${D[@]}" --tilt 25 --roll -10 --yaw -20 --board1 0.22,0.78 --seed 3
"$TILT" "$W/c4.png" "${D[@]}" --tilt 0 --roll 20 --yaw 60 --board1 0.5,0.5 --seed 4
"$TILT" "$W/c5.png" "${D[@]}" --tilt 15 --roll -20 --yaw 100 --board1 0.8,0.5 --seed 5
"$TILT" "$W/m.jpg" --k1 -0.15 --k2 0.05 --tilt 20 --seed 9 --truth "$W/m.truth.csv"

"$FC" calibrate "$W"/c?.png --chessboard 6x4:4 -o "$W/cam.json" >"$W/cal.txt" 2>"$W/cal.err"
check "calibrate exits 0" "[ \$? -eq 0 ] && [ ! -s $W/cal.err ]"
check "a line per photo, then the camera" "[ \$(grep -c ': 2 board(s), rms 0.0[0-9]* px' $W/cal.txt) -eq 5 ] && grep -q '^camera: 1280 x 960 px, 10 views' $W/cal.txt"
check "the camera file: k1 and fx near the truth" "/usr/bin/python3 - '$W/cam.json' <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
k, d = c['camera_matrix'], c['distortion']
print('cam.json: fx %.2f fy %.2f k1 %.5f k2 %.5f rms %.4f px' % (k['fx'], k['fy'], d['k1'], d['k2'], c['rms_px']))
ok = (c['format'] == 'feedcov-camera' and c['version'] == 1 and c['width'] == 1280 and c['views'] == 10
      and abs(d['k1'] + 0.15) < 0.005 and abs(k['fx'] / 1500 - 1) < 0.005 and 0 < c['rms_px'] < 0.1)
sys.exit(0 if ok else 1)
PY"

"$FC" measure "$W/m.jpg" --chessboard 6x4:4 --boards 2 -q -o "$W/plain.csv"
"$FC" measure "$W/m.jpg" --chessboard 6x4:4 --boards 2 --camera "$W/cam.json" -q -o "$W/lens.csv"
check "the camera in the CSV comment" "grep -q '^# camera: .*cam.json: calibrated on 1280 x 960 photos from 10 views' $W/lens.csv && grep -q '^# lens: corners and outlines undistorted' $W/lens.csv && ! grep -q '^# lens' $W/plain.csv"
check "areas: with the camera within 0.5 %, without over 1.5 %" "/usr/bin/python3 - '$W' <<'PY'
import csv, math, sys
w = sys.argv[1]
truth = list(csv.DictReader(open(w + '/m.truth.csv')))
def err(name):
    rows = list(csv.DictReader(l for l in open(w + '/' + name) if not l.startswith('#')))
    e = []
    for t in truth:
        x, y = float(t['cx_px']), float(t['cy_px'])
        r = min(rows, key=lambda r: math.hypot(float(r['cx_px']) - x, float(r['cy_px']) - y))
        if math.hypot(float(r['cx_px']) - x, float(r['cy_px']) - y) <= 3:
            e.append(abs(float(r['area_mm2']) / float(t['area_mm2']) - 1))
    e.sort()
    return len(e), e[len(e) // 2]
(n0, e0), (n1, e1) = err('plain.csv'), err('lens.csv')
print('m.jpg: median |area error| %.3f %% without the camera (%d found), %.3f %% with it (%d)' % (100 * e0, n0, 100 * e1, n1))
sys.exit(0 if n0 == n1 == len(truth) and e1 < 0.005 and e0 > 0.015 else 1)
PY"

"$FC" analyze "$W/m.jpg" --chessboard 6x4:4 --camera "$W/cam.json" --bootstrap 20 --gof-resamples 19 \
  --no-plots -q -o "$W/rep"
check "summary.json says the camera" "/usr/bin/python3 -c \"
import json, sys
c = json.load(open('$W/rep/summary.json'))['images'][0]['calibration']
sys.exit(0 if c['lens_corrected'] and c['camera_file'].endswith('cam.json') and 0 < c['camera_rms_px'] < 0.1 else 1)\""
check "the report says the camera" "grep -q 'lens undone with the camera file [^ ]*cam.json (rms 0.0[0-9]* px)' $W/rep/report.html"
check "particles.csv of analyze says the camera" "grep -q '^# camera: ' $W/rep/particles.csv"

echo "lens.sh: $pass passed, $fails failed"
[[ $fails -eq 0 ]]
