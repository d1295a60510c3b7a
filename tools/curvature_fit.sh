#!/usr/bin/env bash
# feedcov: fits the curvature corrections' constants on synthetic ellipses and checks them
# on others: FC_IMAGE_CURVATURE_BETA for sharp outlines, FC_IMAGE_BLUR_CURVATURE_K for
# blurred ones. Not a test.
# Usage: tools/curvature_fit.sh [BUILD_DIR] [WORK_DIR]
# The fit scenes (seed 701 sharp; 801 blurred by 0.7, 1 and 1.5 px) and the check scenes (seeds
# 702 and 1011 sharp; 802 blurred by 0.7, 1 and 1.5 px, 1012 blurred by 1 px) are measured
# with and without the corrections (--no-curvature). For each outline whose hull the
# correction moved, g = (P_on - P_off) / constant_built is the perimeter the correction
# adds per unit of the constant; the fit is the least-squares constant of P_true - P_off =
# constant g over the fit scenes' ellipses (blurred: the factor K - C sigma, two constants,
# below). Then the bias of the hull perimeter by kind and size class, before and after, on
# the check scenes. GPL-3.0-or-later.
set -euo pipefail
B=${1:-build}
W=${2:-/tmp/feedcov-curvature}
mkdir -p "$W"
SYNTH=$B/src/image/feedcov_synth
scene() { # name seed ring synth-options... (ring: feedcov measure --ring)
  local name=$1 seed=$2 ring=$3
  shift 3
  [[ -s $W/$name.png ]] || "$SYNTH" -o "$W/$name.png" -t "$W/$name.csv" --seed "$seed" "$@" 2>/dev/null
  "$B/feedcov" measure "$W/$name.png" -o "$W/$name.on.csv" -q --min-area 10 --ring "$ring"
  "$B/feedcov" measure "$W/$name.png" -o "$W/$name.off.csv" -q --min-area 10 --ring "$ring" \
    --no-curvature
}
E="--count 1500 --ellipses 1 --area-median 300 --area-sigma 1.0 --min-area 30 --max-area 20000 --gap 6"
S="--count 1500 --area-median 400 --area-sigma 1.2 --min-area 30 --max-area 30000 --gap 6"
scene fit 701 2 $E
scene check 702 2 $E
scene sizes 1011 2 $S
# blurred: rings of at least 3 sigma (the README's advice)
scene bfit07 801 3 $E --blur 0.7
scene bfit10 801 4 $E --blur 1
scene bfit15 801 6 $E --blur 1.5
scene bcheck07 802 3 $E --blur 0.7
scene bcheck10 802 4 $E --blur 1
scene bcheck15 802 6 $E --blur 1.5
scene bsizes 1012 4 $S --blur 1
const() { sed -n "s/^#define $1 \([0-9.eE+-]*\).*/\1/p" "$(dirname "$0")/../include/feedcov/image.h"; }
python3 - "$W" "$(const FC_IMAGE_CURVATURE_BETA)" "$(const FC_IMAGE_BLUR_CURVATURE_K)" \
  "$(const FC_IMAGE_BLUR_CURVATURE_C)" <<'PY'
import csv, math, statistics, sys
W, beta0, k0, c0 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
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
# blurred: P_true - P_off = (K - C sigma) g, sigma the scene's blur, g the perimeter the
# built-in correction added per unit of its factor K - C sigma: linear least squares in K
# and C over the corrected ellipses at least 3 sigma in equivalent radius
X, Y = [], []
for n, sig in (('bfit07', 0.7), ('bfit10', 1.0), ('bfit15', 1.5)):
    for k, a, p, poff, pon in matched(n):
        if k != 'ellipse' or pon == poff or math.sqrt(a / math.pi) < 3 * sig:
            continue
        g = (pon - poff) / (k0 - c0 * sig)
        X.append((g, -g * sig))
        Y.append(p - poff)
sxx = [[sum(x[i] * x[j] for x in X) for j in range(2)] for i in range(2)]
sxy = [sum(x[i] * y for x, y in zip(X, Y)) for i in range(2)]
det = sxx[0][0] * sxx[1][1] - sxx[0][1] * sxx[1][0]
K = (sxy[0] * sxx[1][1] - sxx[0][1] * sxy[1]) / det
C = (sxx[0][0] * sxy[1] - sxx[1][0] * sxy[0]) / det
print('built-in K %.3f, C %.3f; fitted on %d corrected blurred ellipses (seed 801, blur 0.7, 1 and'
      ' 1.5 px): K %.3f, C %.3f' % (k0, c0, len(X), K, C))
print('hull perimeter bias (mean relative error) without -> with the built-in corrections:')
print('%-8s %-8s %-11s %5s %10s %10s' % ('scene', 'kind', 'area px^2', 'n', 'without', 'with'))
for name in ('check', 'sizes', 'bcheck07', 'bcheck10', 'bcheck15', 'bsizes'):
    d = matched(name)
    for kind in ('ellipse', 'polygon'):
        for lo, hi in ((0, 50), (50, 100), (100, 200), (200, 500), (500, 2000), (2000, 1e9)):
            s = [r for r in d if r[0] == kind and lo <= r[1] < hi]
            if len(s) < 5:
                continue
            print('%-8s %-8s %-11s %5d %+9.3f%% %+9.3f%%' % (
                name, kind, '%g-%s' % (lo, '' if hi > 1e8 else '%g' % hi), len(s),
                100 * statistics.mean((r[3] - r[2]) / r[2] for r in s),
                100 * statistics.mean((r[4] - r[2]) / r[2] for r in s)))
PY
