#!/usr/bin/env python3
# feedcov: scores a feedcov measure CSV (or an ImageJ table) against feedcov_synth truth.
# GPL-3.0-or-later. Standard library only.
#
# Usage: tools/score.py truth.csv measured.csv [--format feedcov|imagej] [--min-area A]
#                       [--json]
# Besides the size classes, the errors are also given by kind (polygon, ellipse: the
# truth's `kind` column).
# Matching: each truth particle (not cut by the border) takes the nearest unmatched
# detection whose centroid is within max(3 px, 0.35 sqrt(area)) (greedy, nearest first).
# Recall = matched / truth, precision = matched / detections (detections whose centroid
# is not near a border-cut truth particle). Errors are relative: (measured - truth) / truth.
import csv, json, math, sys, statistics


def rows(path):
    with open(path, newline='') as f:
        lines = [l for l in f if not l.startswith('#') and l.strip()]
    return list(csv.DictReader(lines))


def load_measured(path, fmt):
    out = []
    for r in rows(path):
        if fmt == 'imagej':
            # ImageJ: Area, X, Y (centroid, pixel units), HullPerim (our macro) or Perim.
            a = float(r['Area'])
            p = float(r.get('HullPerim') or r.get('Perim.'))
            out.append((float(r['X']), float(r['Y']), a, p))
        else:
            if r.get('border', '0') == '1':
                continue
            out.append((float(r['cx_px']), float(r['cy_px']), float(r['area_px']),
                        float(r['hull_perimeter_px'])))
    return out


def stats(errs):
    if not errs:
        return None
    return {'n': len(errs), 'median_abs_pct': 100 * statistics.median(abs(e) for e in errs),
            'bias_pct': 100 * statistics.mean(errs), 'median_pct': 100 * statistics.median(errs),
            'p95_abs_pct': 100 * sorted(abs(e) for e in errs)[int(0.95 * (len(errs) - 1))]}


def main(argv):
    if len(argv) < 3:
        print(__doc__ or 'usage: score.py truth.csv measured.csv', file=sys.stderr)
        return 2
    fmt, min_area, as_json = 'feedcov', 0.0, False
    i = 3
    while i < len(argv):
        if argv[i] == '--format':
            fmt = argv[i + 1]; i += 2
        elif argv[i] == '--min-area':
            min_area = float(argv[i + 1]); i += 2
        elif argv[i] == '--json':
            as_json = True; i += 1
        else:
            print('score.py: unknown argument', argv[i], file=sys.stderr); return 2
    truth = rows(argv[1])
    meas = load_measured(argv[2], fmt)
    cut = [t for t in truth if t['border'] == '1']
    keep = [t for t in truth if t['border'] != '1' and float(t['area']) >= min_area]
    # candidate pairs
    cell = 64.0
    grid = {}
    for j, m in enumerate(meas):
        grid.setdefault((int(m[0] // cell), int(m[1] // cell)), []).append(j)
    pairs = []
    for ti, t in enumerate(keep):
        tx, ty, ta = float(t['cx']), float(t['cy']), float(t['area'])
        rad = max(3.0, 0.35 * math.sqrt(ta))
        gx, gy = int(tx // cell), int(ty // cell)
        k = int(rad // cell) + 1
        for dx in range(-k, k + 1):
            for dy in range(-k, k + 1):
                for j in grid.get((gx + dx, gy + dy), []):
                    d = math.hypot(meas[j][0] - tx, meas[j][1] - ty)
                    if d <= rad:
                        pairs.append((d, ti, j))
    pairs.sort()
    tm, mm = {}, set()
    for d, ti, j in pairs:
        if ti in tm or j in mm:
            continue
        tm[ti] = j
        mm.add(j)
    # detections near a border-cut particle, or matching a truth particle below min_area,
    # are not counted against precision
    excluded = set()
    small = [t for t in truth if t['border'] != '1' and float(t['area']) < min_area] + cut
    for j, m in enumerate(meas):
        if j in mm:
            continue
        for t in small:
            if math.hypot(m[0] - float(t['cx']), m[1] - float(t['cy'])) <= max(3.0, 0.5 * math.sqrt(float(t['area']))) or (
                    t['border'] == '1' and math.hypot(m[0] - float(t['cx']), m[1] - float(t['cy'])) <= math.sqrt(float(t['area']))):
                excluded.add(j)
                break
    ndet = len(meas) - len(excluded)
    bins = [(0, 100), (100, 500), (500, 2000), (2000, 10000), (10000, float('inf'))]
    res = {'truth': len(keep), 'detections': ndet, 'matched': len(tm),
           'recall_pct': 100.0 * len(tm) / max(1, len(keep)),
           'precision_pct': 100.0 * len(tm) / max(1, ndet)}
    groups = {'all': [], 'separate': [], 'touching': []}
    kinds = {}
    by_bin = {b: [] for b in bins}
    rec = {'separate': [0, 0], 'touching': [0, 0]}
    for ti, t in enumerate(keep):
        g = 'touching' if t['partner'] not in ('0', '') else 'separate'
        rec[g][1] += 1
        if ti not in tm:
            continue
        rec[g][0] += 1
        m = meas[tm[ti]]
        ea = (m[2] - float(t['area'])) / float(t['area'])
        ep = (m[3] - float(t['hull_perimeter'])) / float(t['hull_perimeter'])
        groups['all'].append((ea, ep))
        groups[g].append((ea, ep))
        kinds.setdefault(t.get('kind') or '-', []).append((ea, ep))
        for b in bins:
            if b[0] <= float(t['area']) < b[1]:
                by_bin[b].append((ea, ep))
    for g, v in groups.items():
        res[g] = {'area': stats([e[0] for e in v]), 'hull_perimeter': stats([e[1] for e in v])}
    for g, (a, n) in rec.items():
        res[g]['recall_pct'] = 100.0 * a / n if n else None
    res['by_kind'] = {k: {'n': len(v), 'area': stats([e[0] for e in v]),
                          'hull_perimeter': stats([e[1] for e in v])} for k, v in sorted(kinds.items())}
    res['by_size'] = []
    for b in bins:
        v = by_bin[b]
        if v:
            res['by_size'].append({'area_from': b[0], 'area_to': b[1], 'n': len(v),
                                   'area': stats([e[0] for e in v]),
                                   'hull_perimeter': stats([e[1] for e in v])})
    if as_json:
        print(json.dumps(res, indent=1))
        return 0
    print('truth %d  detections %d  matched %d  recall %.2f%%  precision %.2f%%' % (
        res['truth'], res['detections'], res['matched'], res['recall_pct'], res['precision_pct']))
    for g in ('separate', 'touching'):
        if res[g]['recall_pct'] is not None:
            print('  %-9s recall %.2f%%' % (g, res[g]['recall_pct']))
    print('%-18s %6s  %12s %10s  %12s %10s' % ('size px^2', 'n', 'area |e| med', 'bias', 'perim |e| med', 'bias'))
    def line(label, n, a, p):
        print('%-18s %6d  %11.3f%% %+9.3f%%  %11.3f%% %+9.3f%%' % (label, n, a['median_abs_pct'], a['bias_pct'], p['median_abs_pct'], p['bias_pct']))
    for b in res['by_size']:
        hi = '' if math.isinf(b['area_to']) else str(b['area_to'])
        line('%d-%s' % (b['area_from'], hi), b['n'], b['area'], b['hull_perimeter'])
    for g in ('all', 'separate', 'touching'):
        if res[g]['area']:
            line(g, res[g]['area']['n'], res[g]['area'], res[g]['hull_perimeter'])
    if len(res['by_kind']) > 1:
        for k, v in res['by_kind'].items():
            line(k, v['n'], v['area'], v['hull_perimeter'])
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
