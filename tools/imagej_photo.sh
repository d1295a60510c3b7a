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
javac -cp "$IJ" -d "$C" "$HERE/imagej/PhotoParticles.java"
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
    $PY - "$S/$n.ij.score.json" "$n" "$(echo "$t1 - $t0" | bc)" \
      "$(echo "$log" | sed -n 's/.*analyze \([0-9.]*\) s.*/\1/p')" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
a, p = r['area'] or {}, r['hull_perimeter'] or {}
rf = r.get('rho_free_max', {}).get('error_pct', float('nan'))
print('%-16s %5d %5d %6.2f%% %6.2f%%  %6.2f%% %+6.2f%%  %6.2f%% %+6.2f%%  %+6.2f%% %5.2fs %6.2fs' % (
    sys.argv[2], r['truth'], r['detections'], r['recall_pct'], r['precision_pct'],
    a.get('median_abs_pct', float('nan')), a.get('bias_pct', float('nan')),
    p.get('median_abs_pct', float('nan')), p.get('bias_pct', float('nan')), rf,
    float(sys.argv[3]), float(sys.argv[4] or 'nan')))
PY
  done
done
# the mean over the seeds of each kind
$PY - "$S" "${seeds[@]}" <<'PY'
import json, math, sys
S, seeds = sys.argv[1], sys.argv[2:]
print('mean over seeds %s' % ' '.join(seeds))
for k in 'dense dense-grey flakes pale lowcontrast darkdark sparse'.split():
    rs = []
    for s in seeds:
        try:
            rs.append(json.load(open('%s/%s-%s.ij.score.json' % (S, k, s))))
        except (OSError, ValueError):
            pass
    if not rs:
        continue
    def m(f):
        v = [f(r) for r in rs]
        v = [x for x in v if x is not None and not math.isnan(x)]
        return sum(v) / len(v) if v else float('nan')
    print('%-16s %5.0f %5.0f %6.2f%% %6.2f%%  %6.2f%% %+6.2f%%  %6.2f%% %+6.2f%%  %+6.2f%%' % (
        k, m(lambda r: r['truth']), m(lambda r: r['detections']), m(lambda r: r['recall_pct']),
        m(lambda r: r['precision_pct']), m(lambda r: (r['area'] or {}).get('median_abs_pct')),
        m(lambda r: (r['area'] or {}).get('bias_pct')),
        m(lambda r: (r['hull_perimeter'] or {}).get('median_abs_pct')),
        m(lambda r: (r['hull_perimeter'] or {}).get('bias_pct')),
        m(lambda r: r.get('rho_free_max', {}).get('error_pct'))))
PY
