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
    $PY - "$S/$n.score.json" "$n" "$(echo "$t1 - $t0" | bc)" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
a, p = r['area'] or {}, r['hull_perimeter'] or {}
rf = r.get('rho_free_max', {}).get('error_pct', float('nan'))
print('%-16s %5d %5d %6.2f%% %6.2f%%  %6.2f%% %+6.2f%%  %6.2f%% %+6.2f%%  %+6.2f%% %5.2fs' % (
    sys.argv[2], r['truth'], r['detections'], r['recall_pct'], r['precision_pct'],
    a.get('median_abs_pct', float('nan')), a.get('bias_pct', float('nan')),
    p.get('median_abs_pct', float('nan')), p.get('bias_pct', float('nan')), rf,
    float(sys.argv[3])))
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
            rs.append(json.load(open('%s/%s-%s.score.json' % (S, k, s))))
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
