#!/usr/bin/env python3
"""What a segmentation of a photo-like scene gets wrong, by kind, and what each kind costs
the user's number (rho_free_max).

Usage:
  photo_errors.py --labels TRUTH_LABELS.png --outlines MEASURED.outlines
                  --truth TRUTH.csv --measured MEASURED.csv [--feedcov BUILD/feedcov]
                  [--min-area A]

Each detection (a measured outline, rasterised) is one of: background (more than half of
its pixels outside every particle: a shadow, the tray's texture), merge (it covers more than
a fifth of two particles or more), fragment (it covers less than half of the particle it
overlaps most), or whole. Each truth particle of at least --min-area px (500) not cut by
the border is: missed (less than 30 % of it covered by detections), fragmented (two
detections cover a fifth of it each, or none covers 60 %), or whole. With --feedcov,
rho_free_max (feedcov predict --particles) of the measured table, and of the table without
the detections of each kind, which says which kind of error moves the prediction most.
GPL-3.0-or-later."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image
from skimage.draw import polygon as draw_polygon

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from score_photo import read_outlines, read_table  # noqa: E402


def classify(lab, outl, tcount):
    """{detection id: kind}, and per truth id the detections' overlaps [(id, px)]."""
    H, W = lab.shape
    nt = len(tcount) - 1
    kind, cover = {}, {}
    for d, (xs, ys) in outl.items():
        rr, cc = draw_polygon(ys - 0.5, xs - 0.5, shape=(H, W))
        if len(rr) == 0:
            kind[d] = 'background'
            continue
        b = np.bincount(lab[rr, cc], minlength=nt + 1)
        for t in np.nonzero(b[1:])[0] + 1:
            cover.setdefault(int(t), []).append((d, int(b[t])))
        if b[0] > 0.5 * len(rr):
            kind[d] = 'background'
            continue
        big = [t for t in range(1, nt + 1) if b[t] > 0 and b[t] > 0.2 * tcount[t]]
        t0 = int(np.argmax(b[1:]) + 1)
        kind[d] = 'merge' if len(big) >= 2 else ('fragment' if b[t0] < 0.5 * tcount[t0] else 'whole')
    return kind, cover


def rho_free_max(feedcov, lines, drop, kind, idc):
    with tempfile.NamedTemporaryFile('w', suffix='.csv', delete=False) as f:
        header_seen = False
        for l in lines:
            if l.startswith('#') or not header_seen:
                header_seen = header_seen or not l.startswith('#')
                f.write(l)
                continue
            if kind.get(int(l.split(',')[idc]), 'whole') in drop:
                continue
            f.write(l)
        name = f.name
    r = subprocess.run([feedcov, 'predict', '--particles', name, '--json'], capture_output=True,
                       text=True)
    os.unlink(name)
    if r.returncode != 0:
        return None
    return json.loads(r.stdout)['rho_free_max']


def main(argv):
    args = {'--min-area': '500'}
    i = 1
    while i < len(argv):
        if argv[i] not in ('--labels', '--outlines', '--truth', '--measured', '--feedcov',
                           '--min-area') or i + 1 >= len(argv):
            raise SystemExit(__doc__)
        args[argv[i]] = argv[i + 1]
        i += 2
    for k in ('--labels', '--outlines', '--truth', '--measured'):
        if k not in args:
            raise SystemExit(__doc__)
    lab = np.array(Image.open(args['--labels'])).astype(np.int64)
    tcount = np.bincount(lab.ravel(), minlength=int(lab.max()) + 1)
    truth = {int(r['id']): r for r in read_table(args['--truth'])}
    outl = read_outlines(args['--outlines'])
    kind, cover = classify(lab, outl, tcount)
    tk = {'missed': 0, 'fragmented': 0, 'whole': 0}
    for t in range(1, len(tcount)):
        if tcount[t] < float(args['--min-area']) or truth.get(t, {}).get('border', '0') == '1':
            continue
        c = cover.get(t, [])
        if sum(v for _, v in c) < 0.3 * tcount[t]:
            tk['missed'] += 1
        elif len([v for _, v in c if v > 0.2 * tcount[t]]) >= 2 or max(v for _, v in c) < 0.6 * tcount[t]:
            tk['fragmented'] += 1
        else:
            tk['whole'] += 1
    dk = {k: sum(1 for v in kind.values() if v == k) for k in ('background', 'fragment', 'merge', 'whole')}
    print('truth particles: ' + ', '.join('%s %d' % kv for kv in tk.items()))
    print('detections: ' + ', '.join('%s %d' % kv for kv in dk.items()))
    if '--feedcov' in args:
        with open(args['--measured']) as f:
            lines = f.readlines()
        hdr = next(l for l in lines if not l.startswith('#')).strip().split(',')
        idc = hdr.index('id')
        for drop in ((), ('background',), ('fragment',), ('merge',), ('background', 'fragment', 'merge')):
            v = rho_free_max(args['--feedcov'], lines, drop, kind, idc)
            print('rho_free_max without %-32s %s' % ('+'.join(drop) or 'nothing', '-' if v is None else '%.5f' % v))


if __name__ == '__main__':
    main(sys.argv)
