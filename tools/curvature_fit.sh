#!/usr/bin/env bash
# feedcov: fits the curvature correction's constant (FC_IMAGE_CURVATURE_BETA) on synthetic
# ellipses and checks it on others. Not a test.
# Usage: tools/curvature_fit.sh [BUILD_DIR] [WORK_DIR]
# The fit scene (seed 701) and the check scenes (seeds 702, 1011) are measured with and
# without the correction (--no-curvature). For each sharp outline whose hull the correction
# moved, g = (P_on - P_off) / beta_built is the perimeter the correction adds per unit of
# beta (about the integral of the curvature squared over the outline); the fit is the
# least-squares beta of P_true - P_off = beta g over the fit scene's ellipses. Then the
# bias of the hull perimeter by kind and size class, before and after, on the check scenes.
# GPL-3.0-or-later.
set -euo pipefail
B=${1:-build}
W=${2:-/tmp/feedcov-curvature}
mkdir -p "$W"
SYNTH=$B/src/image/feedcov_synth
scene() { # name seed synth-options...
  local name=$1 seed=$2
  shift 2
  [[ -s $W/$name.png ]] || "$SYNTH" -o "$W/$name.png" -t "$W/$name.csv" --seed "$seed" "$@" 2>/dev/null
  "$B/feedcov" measure "$W/$name.png" -o "$W/$name.on.csv" -q --min-area 10
  "$B/feedcov" measure "$W/$name.png" -o "$W/$name.off.csv" -q --min-area 10 --no-curvature
}
E="--count 1500 --ellipses 1 --area-median 300 --area-sigma 1.0 --min-area 30 --max-area 20000 --gap 6"
scene fit 701 $E
scene check 702 $E
scene sizes 1011 --count 1500 --area-median 400 --area-sigma 1.2 --min-area 30 --max-area 30000 --gap 6
beta=$(sed -n 's/^#define FC_IMAGE_CURVATURE_BETA \([0-9.eE+-]*\).*/\1/p' \
  "$(dirname "$0")/../include/feedcov/image.h")
python3 - "$W" "$beta" <<'PY'
import csv, math, statistics, sys
W, beta0 = sys.argv[1], float(sys.argv[2])
def rows(p):
    with open(p, newline='') as f:
        return list(csv.DictReader([l for l in f if not l.startswith('#') and l.strip()]))
def matched(name):
    """(kind, true area, true perimeter, P_off, P_on) per truth particle found."""
    on, off = rows('%s/%s.on.csv' % (W, name)), rows('%s/%s.off.csv' % (W, name))
    assert len(on) == len(off)
    grid = {}
    for a, b in zip(on, off):
        x, y = float(b['cx_px']), float(b['cy_px'])
        grid.setdefault((int(x // 16), int(y // 16)), []).append(
            (x, y, float(b['hull_perimeter_px']), float(a['hull_perimeter_px'])))
    out = []
    for t in rows('%s/%s.csv' % (W, name)):
        if t['border'] == '1':
            continue
        x, y, A = float(t['cx']), float(t['cy']), float(t['area'])
        best, bd = None, max(3.0, 0.35 * math.sqrt(A))
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                for m in grid.get((int(x // 16) + i, int(y // 16) + j), []):
                    d = math.hypot(m[0] - x, m[1] - y)
                    if d < bd:
                        best, bd = m, d
        if best:
            out.append((t['kind'], A, float(t['hull_perimeter']), best[2], best[3]))
    return out
fit = [r for r in matched('fit') if r[0] == 'ellipse']
g = [(pon - poff) / beta0 for k, a, p, poff, pon in fit]
y = [p - poff for k, a, p, poff, pon in fit]
beta = sum(gi * yi for gi, yi in zip(g, y)) / sum(gi * gi for gi in g)
print('built-in beta %.4f px; fitted on %d ellipses (seed 701): beta %.4f px' % (beta0, len(fit), beta))
print('hull perimeter bias (mean relative error) without -> with the built-in correction:')
print('%-6s %-8s %-11s %5s %10s %10s' % ('scene', 'kind', 'area px^2', 'n', 'without', 'with'))
for name in ('check', 'sizes'):
    d = matched(name)
    for kind in ('ellipse', 'polygon'):
        for lo, hi in ((0, 50), (50, 100), (100, 200), (200, 500), (500, 2000), (2000, 1e9)):
            s = [r for r in d if r[0] == kind and lo <= r[1] < hi]
            if len(s) < 5:
                continue
            print('%-6s %-8s %-11s %5d %+9.3f%% %+9.3f%%' % (
                name, kind, '%g-%s' % (lo, '' if hi > 1e8 else '%g' % hi), len(s),
                100 * statistics.mean((r[3] - r[2]) / r[2] for r in s),
                100 * statistics.mean((r[4] - r[2]) / r[2] for r in s)))
PY
