#!/usr/bin/env bash
# The accuracy of feedcov measure --chessboard against the tilt (docs/accuracy.md): photos
# of two 6x4 boards of 4 mm squares and 40 ellipses (tools/synth/tilt.cpp: blur 0.8 px,
# noise 1 %, JPEG 92) at tilts 0-30 degrees, SEEDS seeds each, scored against their
# truth in tray mm; beside it the best single scale of each photo (the one that makes its
# median particle's area right). With TARGET aruco, four ArUco markers of 20 mm
# (dictionary 4X4_50) near the photo's corners instead of the boards, measured with
# --aruco 4X4_50:20. Usage: tools/tilt_accuracy.sh BUILD_DIR [SEEDS] [chessboard|aruco].
# GPL-3.0-or-later.
set -euo pipefail
B=${1:?usage: tilt_accuracy.sh BUILD_DIR [SEEDS] [chessboard|aruco]}
SEEDS=${2:-3}
TARGET=${3:-chessboard}
case "$TARGET" in
  chessboard) GEN=(--boards 2); OPT=(--chessboard 6x4:4 --boards 2) ;;
  aruco) GEN=(--boards 0 --markers 4); OPT=(--aruco 4X4_50:20 --boards 4) ;;
  *) echo "tilt_accuracy.sh: TARGET is chessboard or aruco" >&2; exit 2 ;;
esac
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
echo "| tilt (deg) | photos | particles found | area median abs. error | area 90th pct | hull perimeter median abs. error | single best scale: area median abs. error | tilt measured | residual px rms | boards disagree by |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for tilt in 0 5 10 15 20 25 30; do
  for s in $(seq 1 "$SEEDS"); do
    "$B/src/image/feedcov_tilt" "$W/t$tilt-$s.jpg" --tilt "$tilt" "${GEN[@]}" --seed $((100 * tilt + s)) \
      --truth "$W/t$tilt-$s.truth.csv"
    "$B/feedcov" measure "$W/t$tilt-$s.jpg" "${OPT[@]}" -q -o "$W/t$tilt-$s.csv"
  done
  /usr/bin/python3 - "$W" "$tilt" "$SEEDS" <<'PY'
import csv, math, re, sys
w, tilt, seeds = sys.argv[1], sys.argv[2], int(sys.argv[3])
ea, ep, e1, tilts, res, dis = [], [], [], [], [], []
found = total = 0
for s in range(1, seeds + 1):
    lines = open('%s/t%s-%d.csv' % (w, tilt, s)).read().splitlines()
    m = re.search(r'tilt ([0-9.]+) deg', ' '.join(l for l in lines if 'calibration' in l))
    tilts.append(float(m.group(1)))
    res.append(float(re.search(r'residual ([0-9.]+) px rms', ' '.join(lines)).group(1)))
    dis.append(float(re.search(r'boards disagree by ([0-9.]+)%', ' '.join(lines)).group(1)))
    rows = list(csv.DictReader(l for l in lines if not l.startswith('#')))
    truth = list(csv.DictReader(open('%s/t%s-%d.truth.csv' % (w, tilt, s))))
    ratio, here = [], []
    for t in truth:
        total += 1
        x, y = float(t['cx_px']), float(t['cy_px'])
        r = min(rows, key=lambda r: math.hypot(float(r['cx_px']) - x, float(r['cy_px']) - y))
        if math.hypot(float(r['cx_px']) - x, float(r['cy_px']) - y) > 3:
            continue
        found += 1
        ea.append(abs(float(r['area_mm2']) / float(t['area_mm2']) - 1))
        ep.append(abs(float(r['hull_perimeter_mm']) / float(t['hull_perimeter_mm']) - 1))
        ratio.append(float(t['area_mm2']) / float(r['area_px']))
    ratio.sort()
    k = ratio[len(ratio) // 2]
    e1 += [abs(k / q - 1) for q in ratio]
med = lambda v: sorted(v)[len(v) // 2]
p90 = lambda v: sorted(v)[int(0.9 * (len(v) - 1))]
print('| %s | %d | %d of %d | %.3f %% | %.3f %% | %.3f %% | %.1f %% | %s | %.3f | %.2f %% at most |' % (
    tilt, seeds, found, total, 100 * med(ea), 100 * p90(ea), 100 * med(ep), 100 * med(e1),
    ', '.join('%.1f' % t for t in tilts), med(res), max(dis)))
PY
done
