#!/usr/bin/env python3
"""Scores a segmentation of a photo against labelled truth by overlap (IoU), as grain
segmenters are scored: every measured outline is rasterised and matched one to one to the
truth particle it overlaps most, greedily by IoU, where IoU >= --iou (0.5).

Usage:
  score_photo.py --labels TRUTH_LABELS.png --outlines MEASURED.outlines
                 [--measured MEASURED.csv] [--truth TRUTH.csv] [--min-area A]
                 [--feedcov BUILD/feedcov] [--iou T] [--json]

TRUTH_LABELS.png: 16-bit, the id of the particle at each pixel centre, 0 background (as
feedcov_photo -l writes it, or a rasterised hand-made outline set). MEASURED.outlines:
feedcov measure --outlines (x1 y1 ... :W # IMAGE ID; px, image frame, pixel (i, j)
covering [i, i+1] x [j, j+1]); MEASURED.csv: the table of the same run (its area_px and
hull_perimeter_px, by id). TRUTH.csv: feedcov_photo's truth (id, area, hull_perimeter,
border): exact areas and hull perimeters and the particles cut by the border; without
it, truth particles touching the image edge are the border ones and the truth area is
the label's pixel count.

Recall = matched truth / truth (not cut by the border, area >= min-area); precision =
matched detections / detections, where detections whose pixels lie mostly (> 50 %) in a
truth particle that is cut by the border or below min-area are not counted (they are
neither right nor wrong at this size). Area and hull perimeter errors are relative,
(measured - truth) / truth, over the matched particles of at least min-area.
With --feedcov and both tables, rho_free_max (feedcov predict --particles) of the
measured table against that of the exact one (truth particles not cut by the border,
with the Miles-Lantuejoul weights of their boxes, as feedcov measure gives them).
GPL-3.0-or-later."""
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image
from skimage.draw import polygon as draw_polygon


def read_table(path):
    with open(path, newline='') as f:
        lines = [l for l in f if not l.startswith('#') and l.strip()]
    return list(csv.DictReader(lines))


def read_outlines(path):
    """{id: (xs, ys)} from feedcov's outline format."""
    out = {}
    with open(path) as f:
        for line in f:
            if line.startswith('#') or '#' not in line:
                continue
            body, tail = line.split('#', 1)
            pid = int(tail.split()[-1])
            nums = body.split(':')[0].split()
            xs = np.array([float(v) for v in nums[0::2]])
            ys = np.array([float(v) for v in nums[1::2]])
            if len(xs) >= 3:
                out[pid] = (xs, ys)
    return out


def stats(errs):
    if not errs:
        return None
    a = sorted(abs(e) for e in errs)
    return {'n': len(errs), 'median_abs_pct': 100 * statistics.median(a),
            'bias_pct': 100 * statistics.mean(errs), 'p95_abs_pct': 100 * a[int(0.95 * (len(a) - 1))]}


def rho_free_max(feedcov, table):
    r = subprocess.run([feedcov, 'predict', '--particles', table, '--json'], capture_output=True,
                       text=True)
    if r.returncode != 0:
        raise SystemExit('score_photo.py: feedcov predict failed on %s: %s' % (table, r.stderr.strip()))
    return json.loads(r.stdout)['rho_free_max']


def main(argv):
    args = {'--iou': '0.5', '--min-area': '500'}
    flags = set()
    i = 1
    while i < len(argv):
        a = argv[i]
        if a in ('--json',):
            flags.add(a)
            i += 1
        elif a in ('--labels', '--outlines', '--measured', '--truth', '--min-area', '--feedcov', '--iou'):
            if i + 1 >= len(argv):
                raise SystemExit('score_photo.py: %s needs a value' % a)
            args[a] = argv[i + 1]
            i += 2
        else:
            raise SystemExit('score_photo.py: unknown argument %s (see the docstring)' % a)
    if '--labels' not in args or '--outlines' not in args:
        raise SystemExit(__doc__)
    lab = np.array(Image.open(args['--labels'])).astype(np.int64)
    H, W = lab.shape
    min_area, thr = float(args['--min-area']), float(args['--iou'])
    nt = int(lab.max())
    tcount = np.bincount(lab.ravel(), minlength=nt + 1)
    truth = {}
    if '--truth' in args:
        for r in read_table(args['--truth']):
            truth[int(r['id'])] = r
    # truth particles' boxes (for border and weights)
    ys, xs = np.nonzero(lab)
    ids = lab[ys, xs]
    box = {}
    if len(ids):
        order = np.argsort(ids, kind='stable')
        ids_s, xs_s, ys_s = ids[order], xs[order], ys[order]
        starts = np.flatnonzero(np.r_[True, ids_s[1:] != ids_s[:-1]])
        ends = np.r_[starts[1:], len(ids_s)]
        for s, e in zip(starts, ends):
            box[int(ids_s[s])] = (xs_s[s:e].min(), ys_s[s:e].min(), xs_s[s:e].max(), ys_s[s:e].max())

    def t_area(t):
        return float(truth[t]['area']) if t in truth else float(tcount[t])

    def t_border(t):
        if t in truth:
            return truth[t].get('border', '0') == '1'
        b = box.get(t)
        return b is None or b[0] == 0 or b[1] == 0 or b[2] == W - 1 or b[3] == H - 1

    present = [t for t in range(1, nt + 1) if tcount[t] > 0 or t in truth]
    counted = {t for t in present if not t_border(t) and t_area(t) >= min_area}
    outl = read_outlines(args['--outlines'])
    meas = {}
    if '--measured' in args:
        for r in read_table(args['--measured']):
            meas[int(r['id'])] = r
    # overlaps of every detection with the truth labels
    cand = []
    det_pixels = {}
    excluded_det = set()
    for pid, (px, py) in outl.items():
        rr, cc = draw_polygon(py - 0.5, px - 0.5, shape=(H, W))
        n = len(rr)
        det_pixels[pid] = n
        if n == 0:
            continue
        hit = np.bincount(lab[rr, cc], minlength=nt + 1)
        for t in np.flatnonzero(hit):
            if t == 0:
                continue
            inter = int(hit[t])
            iou = inter / (n + tcount[t] - inter)
            cand.append((iou, pid, int(t), inter))
        tb = int(np.argmax(hit[1:]) + 1) if nt > 0 and hit[1:].max() > 0 else 0
        if tb and hit[tb] > 0.5 * n and tb not in counted:
            excluded_det.add(pid)
    cand.sort(reverse=True)
    mt, md = {}, {}
    for iou, pid, t, inter in cand:
        if iou < thr:
            break
        if pid in md or t in mt:
            continue
        mt[t] = (pid, iou)
        md[pid] = t
    matched = [t for t in counted if t in mt]
    # why the others were not matched: a truth particle is merged (one detection holds
    # more than half of it, and more than half of that detection is other particles or
    # background), fragmented (pieces of detections hold more than half of it) or missed;
    # a detection is a merge (more than half of each of two truth particles), a fragment
    # (more than half of it in one truth particle) or false (mostly background)
    on_t, on_d = {}, {}
    for iou, pid, t, inter in cand:
        on_t.setdefault(t, []).append((inter, pid))
        on_d.setdefault(pid, []).append((inter, t))
    why_t = {'merged': 0, 'fragmented': 0, 'missed': 0}
    for t in counted:
        if t in mt:
            continue
        hits = sorted(on_t.get(t, []), reverse=True)
        tot = sum(h[0] for h in hits)
        if hits and hits[0][0] > 0.5 * tcount[t]:
            why_t['merged'] += 1
        elif tot > 0.5 * tcount[t]:
            why_t['fragmented'] += 1
        else:
            why_t['missed'] += 1
    why_d = {'merge': 0, 'fragment': 0, 'false': 0}
    for pid in outl:
        if pid in md or pid in excluded_det:
            continue
        hits = on_d.get(pid, [])
        big = [t for inter, t in hits if inter > 0.5 * tcount[t]]
        if len(big) >= 2:
            why_d['merge'] += 1
        elif any(inter > 0.5 * det_pixels[pid] for inter, t in hits):
            why_d['fragment'] += 1
        else:
            why_d['false'] += 1
    res_why = {'truth_not_matched': why_t, 'detections_not_matched': why_d}
    ndet = sum(1 for pid in outl if pid not in excluded_det or pid in md and md[pid] in counted)
    nmatch_det = sum(1 for pid in md if md[pid] in counted)
    res = {'truth': len(counted), 'detections': ndet, 'matched': len(matched),
           'recall_pct': 100.0 * len(matched) / max(1, len(counted)),
           'precision_pct': 100.0 * nmatch_det / max(1, ndet),
           'iou_median': statistics.median([mt[t][1] for t in matched]) if matched else None}
    ea, ep = [], []
    for t in matched:
        pid = mt[t][0]
        if pid not in meas:
            continue
        m = meas[pid]
        ea.append(float(m['area_px']) / t_area(t) - 1)
        if t in truth:
            ep.append(float(m['hull_perimeter_px']) / float(truth[t]['hull_perimeter']) - 1)
    res.update(res_why)
    res['area'] = stats(ea)
    res['hull_perimeter'] = stats(ep)
    if '--feedcov' in args and '--measured' in args and truth:
        with tempfile.TemporaryDirectory() as d:
            tp = os.path.join(d, 'truth.csv')
            with open(tp, 'w') as f:
                f.write('area,hull_perimeter,weight\n')
                for t, r in truth.items():
                    if r.get('border', '0') == '1' or t not in box:
                        continue
                    b = box[t]
                    w, h = b[2] - b[0] + 1, b[3] - b[1] + 1
                    wt = (W * H) / ((W - w) * (H - h)) if w < W and h < H else 0
                    f.write('%s,%s,%.9g\n' % (r['area'], r['hull_perimeter'], wt))
            rt = rho_free_max(args['--feedcov'], tp)
            rm = rho_free_max(args['--feedcov'], args['--measured'])
            res['rho_free_max'] = {'measured': rm, 'exact': rt, 'error_pct': 100 * (rm / rt - 1)}
    if '--json' in flags:
        print(json.dumps(res, indent=1))
        return 0
    print('truth %d  detections %d  matched %d  recall %.2f%%  precision %.2f%%  median IoU %s' % (
        res['truth'], res['detections'], res['matched'], res['recall_pct'], res['precision_pct'],
        '%.3f' % res['iou_median'] if res['iou_median'] is not None else '-'))
    print('  truth not matched: %s; detections not matched: %s' % (
        ', '.join('%d %s' % (v, k) for k, v in res['truth_not_matched'].items()),
        ', '.join('%d %s' % (v, k) for k, v in res['detections_not_matched'].items())))
    for k in ('area', 'hull_perimeter'):
        s = res[k]
        if s:
            print('  %-15s n %5d  median |e| %7.3f%%  bias %+7.3f%%  p95 %7.3f%%' % (
                k, s['n'], s['median_abs_pct'], s['bias_pct'], s['p95_abs_pct']))
    if 'rho_free_max' in res:
        r = res['rho_free_max']
        print('  rho_free_max    measured %.5f  exact %.5f  error %+.2f%%' % (
            r['measured'], r['exact'], r['error_pct']))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
