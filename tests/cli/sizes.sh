#!/usr/bin/env bash
# feedcov analyze's size distributions (issue 19): two photos at a tilt with ArUco
# markers (tools/synth/tilt.cpp), analyzed with --aruco and --sieves; summary.json's
# D10/D50/D90 (Q0, Q2, Q3) of the equivalent and minimum Feret diameters against the
# exact ones of the rendered ellipses (sqrt(a b) and 2 min(a, b) doubled; the same
# weighted Hazen definition, computed here in Python), within 1 %; the sieves' passing
# shares against the truth's, within one particle; the report's table; bad --sieves.
# Usage: sizes.sh FEEDCOV TILT WORK_DIR. GPL-3.0-or-later.
set -u
FC=$1
TILT=$2
W=$3
rm -rf "$W"
mkdir -p "$W"
fails=0
pass=0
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

for s in 1 2; do
  "$TILT" "$W/p$s.jpg" --tilt 15 --boards 0 --markers 4 --particles 60 --seed $((40 + s)) \
    --truth "$W/p$s.truth.csv"
done
expect 0 "" -- "$FC" analyze "$W/p1.jpg" "$W/p2.jpg" --aruco 4X4_50:20 --sieves 3,4,5,6 \
  --bootstrap 50 --gof-resamples 19 --no-plots -q -o "$W/rep"
check "D-values and sieves against the truth" "/usr/bin/python3 - '$W' <<'PY'
import csv, json, sys
w = sys.argv[1]
import math
rows = [r for r in csv.DictReader(l for l in open(w + '/rep/particles.csv') if not l.startswith('#'))]
truth = []
for s in (1, 2):
    mine = [r for r in rows if r['image'].endswith('p%d.jpg' % s)]
    for t in csv.DictReader(open('%s/p%d.truth.csv' % (w, s))):
        # each particle's sampling weight (Miles-Lantuejoul, from its box in the photo)
        # from the measured row at its place: the weights are not sizes
        x, y = float(t['cx_px']), float(t['cy_px'])
        m = min(mine, key=lambda r: math.hypot(float(r['cx_px']) - x, float(r['cy_px']) - y))
        assert math.hypot(float(m['cx_px']) - x, float(m['cy_px']) - y) < 3
        t['weight'] = float(m['weight'])
        truth.append(t)
sd = json.load(open(w + '/rep/summary.json'))['size_distribution']
W = None
def quantile(x, r, p):
    # the weighted Hazen definition of include/feedcov/sizes.h, independently
    x, wt = zip(*sorted(zip(x, W)))
    v = [g * t ** r for t, g in zip(x, wt)]
    tot = sum(v)
    mid, below = [], 0.0
    for t in v:
        mid.append((below + 0.5 * t) / tot)
        below += t
    if p <= mid[0]:
        return x[0]
    for k in range(1, len(x)):
        if mid[k] >= p:
            return x[k - 1] + (p - mid[k - 1]) / (mid[k] - mid[k - 1]) * (x[k] - x[k - 1])
    return x[-1]
bad = 0
assert sd['n_particles'] == len(truth), (sd['n_particles'], len(truth))
W = [t['weight'] for t in truth]
for m, col in (('eq_diameter', 'eq_diameter_mm'), ('feret_min', 'feret_min_mm')):
    x = [float(r[col]) for r in truth]
    for r in (0, 2, 3):
        q = sd['measures'][m]['Q%d' % r]
        for p, k in ((0.1, 'D10'), (0.5, 'D50'), (0.9, 'D90')):
            e = quantile(x, r, p)
            err = q[k] / e - 1
            lo, hi = q[k + '_ci']
            ok = abs(err) < 0.01 and lo <= q[k] <= hi
            print('%s Q%d %s: %.4f mm, exact %.4f (%+.3f %%), interval %.4f-%.4f' % (m, r, k, q[k], e, 100 * err, lo, hi))
            bad += not ok
x = [float(r['feret_min_mm']) for r in truth]
s = sd['sieves']
assert s['measure'] == 'feret_min' and s['apertures_mm'] == [3, 4, 5, 6]
for j, a in enumerate(s['apertures_mm']):
    t0 = sum(g for t, g in zip(x, W) if t < a) / sum(W)
    t3 = sum(g * t ** 3 for t, g in zip(x, W) if t < a) / sum(g * t ** 3 for t, g in zip(x, W))
    big = max(g * t ** 3 for t, g in zip(x, W)) / sum(g * t ** 3 for t, g in zip(x, W))
    print('sieve %g: passing %.4f (truth %.4f) by number, %.4f (%.4f) by volume' % (a, s['passing_Q0'][j], t0, s['passing_Q3'][j], t3))
    bad += abs(s['passing_Q0'][j] - t0) > 1.01 * max(W) / sum(W) or abs(s['passing_Q3'][j] - t3) > big
    bad += j > 0 and s['passing_Q0'][j] < s['passing_Q0'][j - 1]
sys.exit(1 if bad else 0)
PY"
check "report's size table" "grep -q 'Size distribution' $W/rep/report.html && grep -q 'D50' $W/rep/report.html && grep -q 'passing' $W/rep/report.html"
# no --sieves: the D-values, no sieves entry
expect 0 "" -- "$FC" analyze "$W/p1.jpg" --aruco 4X4_50:20 --bootstrap 20 --gof-resamples 19 \
  --no-plots -q -o "$W/rep2"
check "no sieves without --sieves" "/usr/bin/python3 -c \"import json,sys; s=json.load(open('$W/rep2/summary.json'))['size_distribution']; sys.exit(0 if 'sieves' not in s and s['measures']['feret_min']['Q0']['D50'] > 0 else 1)\""
# bad lists: exit 3, the item named, no report folder
expect 3 "feedcov analyze: --sieves: sieve 2 \(1\) is not larger than the one before it \(2\)" -- \
  "$FC" analyze "$W/p1.jpg" --aruco 4X4_50:20 --sieves 2,1 -o "$W/bad"
expect 3 "feedcov analyze: --sieves: sieve 2 \('x'\) is not a number" -- \
  "$FC" analyze "$W/p1.jpg" --aruco 4X4_50:20 --sieves 1,x -o "$W/bad"
expect 3 "feedcov analyze: --sieves: sieve 1 is 0: apertures must be > 0" -- \
  "$FC" analyze "$W/p1.jpg" --aruco 4X4_50:20 --sieves 0 -o "$W/bad"
check "no report for a bad --sieves" "[ ! -e $W/bad ]"

# compare: each batch's D-values are its own summary's (the same table), with its intervals
# when seed and resamples agree (batch 1's resamples are the figures'); a report against
# itself differs by 0 with an interval around 0; the same photo with markers claimed 1.5
# times larger gives sizes 1.5 times larger, a positive difference whose interval excludes 0
expect 0 "" -- "$FC" analyze "$W/p1.jpg" --aruco 4X4_50:30 --bootstrap 20 --gof-resamples 19 \
  --no-plots -q -o "$W/rep3"
expect 0 "" -- "$FC" compare "$W/rep2" "$W/rep2" -o "$W/cmp-self" --bootstrap 20 --permutations 19 --no-plots -q
expect 0 "" -- "$FC" compare "$W/rep2" "$W/rep3" -o "$W/cmp" --bootstrap 20 --permutations 19 --no-plots -q
check "compare's size distributions and differences" "/usr/bin/python3 - '$W' <<'PY'
import json, sys
W = sys.argv[1]
bad = 0
def say(msg):
    global bad
    print('  ' + msg)
    bad += 1
def summary(d):
    return json.load(open(W + '/' + d + '/summary.json'))['size_distribution']['measures']
def close(a, b):
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b), 1e-12)
for cmpdir, dirs in (('cmp-self', ('rep2', 'rep2')), ('cmp', ('rep2', 'rep3'))):
    bs = json.load(open(W + '/' + cmpdir + '/compare.json'))['batches']
    for i, b in enumerate(bs):
        own = summary(dirs[i])
        sd = b['size_distribution']
        if sd['unit'] != 'mm':
            say('%s batch %d: unit %s' % (cmpdir, i, sd['unit']))
        for m in ('eq_diameter', 'feret_min'):
            for t in ('Q0', 'Q2', 'Q3'):
                for k in ('D10', 'D50', 'D90'):
                    v, ref = sd['measures'][m][t][k], own[m][t][k]
                    lo, hi = sd['measures'][m][t][k + '_ci']
                    if not close(v, ref):
                        say('%s batch %d %s %s %s: %r, its summary %r' % (cmpdir, i, m, t, k, v, ref))
                    if not lo <= hi:
                        say('%s batch %d %s %s %s: interval %r %r' % (cmpdir, i, m, t, k, lo, hi))
                    if i == 0 and [lo, hi] != own[m][t][k + '_ci']:
                        say('%s batch 1 %s %s %s: interval %r, its summary %r' % (cmpdir, m, t, k, [lo, hi], own[m][t][k + '_ci']))
        if i == 0:
            if 'size_difference' in b:
                say('%s: the first batch has a size_difference' % cmpdir)
            continue
        d = b['size_difference']['measures']
        for m in ('eq_diameter', 'feret_min'):
            for t in ('Q0', 'Q2', 'Q3'):
                for k in ('D10', 'D50', 'D90'):
                    v, (lo, hi) = d[m][t][k], d[m][t][k + '_ci']
                    a, c = summary(dirs[0])[m][t][k], own[m][t][k]
                    if cmpdir == 'cmp-self' and not (v == 0 and lo < 0 < hi):
                        say('self %s %s %s: %r [%r, %r]' % (m, t, k, v, lo, hi))
                    if cmpdir == 'cmp' and not (close(v, c - a) and abs(c - 1.5 * a) <= 1e-6 * c and 0 < lo <= v <= hi):
                        say('1.5x %s %s %s: %r [%r, %r], summaries %r %r' % (m, t, k, v, lo, hi, a, c))
sys.exit(1 if bad else 0)
PY"
check "compare.html: the curves overlaid and the differences" "grep -q '<h2>Size distributions</h2>' $W/cmp/compare.html && [ \$(grep -c '<polyline' $W/cmp/compare.html) -eq 8 ] && grep -q 'minus batch 1' $W/cmp/compare.html"
# a batch measured without a scale (its table in px) is not compared with one in mm: a note
# in compare.json and on the page, no differences, no curves
cp -r "$W/rep2" "$W/reppx"
sed -i '1s/.*/# feedcov measure 0; scale none (area and hull_perimeter in px^2 and px); sub-pixel measurement/' "$W/reppx/particles.csv"
expect 0 "" -- "$FC" compare "$W/rep2" "$W/reppx" -o "$W/cmp-px" --bootstrap 20 --permutations 19 --no-plots -q
note="size distributions not compared: this batch's sizes are in px, the first batch's in mm"
check "different units: a note, no size_difference" "grep -q '\"size_note\"' $W/cmp-px/compare.json && grep -qF \"$note\" $W/cmp-px/compare.json && ! grep -q size_difference $W/cmp-px/compare.json && grep -qF \"$note\" $W/cmp-px/compare.html && grep -q 'diameter (px)' $W/cmp-px/compare.html && ! grep -q '<polyline' $W/cmp-px/compare.html"

echo "sizes.sh: $pass passed, $fails failed"
[[ $fails -eq 0 ]]
