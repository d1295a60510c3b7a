#!/usr/bin/env python3
"""Where measured outlines lie against the exact ones: a strip of enlarged crops of matched
particles, the truth's boundary in red and the measured outline in green, for the
particles at a chosen rank of the area error.

Usage:
  photo_outlines.py --labels TRUTH_LABELS.png --outlines MEASURED.outlines
                    --image SCENE.jpg -o STRIP.png [--at Q] [--count N] [--min-area A]

Each measured outline of at least --min-area px (500) is rasterised and matched to the
truth particle it overlaps most, where IoU >= 0.5; the matches are sorted by their area
error (outline area / truth pixel count - 1) and the --count (6) at quantile --at (0.25;
0: the most negative, 1: the most positive) are drawn, 3x enlarged. Prints the quantiles
of the error and one line per particle drawn. GPL-3.0-or-later."""
import os
import sys

import numpy as np
from PIL import Image, ImageDraw
from skimage.draw import polygon as draw_polygon

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from score_photo import read_outlines  # noqa: E402


def parse(argv):
    args = {'--at': '0.25', '--count': '6', '--min-area': '500'}
    i = 1
    while i < len(argv):
        a = argv[i]
        if a in ('--labels', '--outlines', '--image', '-o', '--at', '--count', '--min-area'):
            if i + 1 >= len(argv):
                raise SystemExit('photo_outlines.py: %s needs a value' % a)
            args[a] = argv[i + 1]
            i += 2
        else:
            raise SystemExit('photo_outlines.py: unknown argument %s (see the docstring)' % a)
    for need in ('--labels', '--outlines', '--image', '-o'):
        if need not in args:
            raise SystemExit(__doc__)
    return args


def matches(lab, outlines, min_area):
    H, W = lab.shape
    tc = np.bincount(lab.ravel())
    rows = []
    for d, (xs, ys) in outlines.items():
        rr, cc = draw_polygon(ys - 0.5, xs - 0.5, shape=(H, W))
        if len(rr) < min_area:
            continue
        b = np.bincount(lab[rr, cc], minlength=len(tc))
        t = int(np.argmax(b[1:]) + 1)
        if b[t] / (len(rr) + tc[t] - b[t]) < 0.5:
            continue
        area = 0.5 * abs(np.dot(xs, np.roll(ys, 1)) - np.dot(ys, np.roll(xs, 1)))
        rows.append((area / tc[t] - 1, d, t, xs, ys))
    rows.sort(key=lambda r: r[0])
    return rows


def crop(im, lab, t, xs, ys):
    m = lab == t
    edge = m & ~(np.roll(m, 1, 0) & np.roll(m, -1, 0) & np.roll(m, 1, 1) & np.roll(m, -1, 1))
    py, px = np.nonzero(m)
    x0, x1, y0, y1 = px.min() - 15, px.max() + 15, py.min() - 15, py.max() + 15
    arr = np.array(im)
    arr[edge] = (255, 0, 0)
    c = Image.fromarray(arr)
    ImageDraw.Draw(c).line(list(zip(xs, ys)) + [(xs[0], ys[0])], fill=(0, 255, 0), width=1)
    c = c.crop((x0, y0, x1, y1))
    return c.resize((c.width * 3, c.height * 3), Image.NEAREST)


def main(argv):
    a = parse(argv)
    lab = np.array(Image.open(a['--labels'])).astype(np.int64)
    im = Image.open(a['--image']).convert('RGB')
    rows = matches(lab, read_outlines(a['--outlines']), float(a['--min-area']))
    if not rows:
        raise SystemExit('photo_outlines.py: no outline matches a particle at IoU >= 0.5')
    e = np.array([r[0] for r in rows])
    print('matched %d; area error quantiles 10/25/50/75/90 %%: %s' %
          (len(e), ' '.join('%+.1f' % (100 * q) for q in np.percentile(e, [10, 25, 50, 75, 90]))))
    n = min(int(a['--count']), len(rows))
    at = min(max(float(a['--at']), 0.0), 1.0)
    k = min(int(at * len(rows)), len(rows) - n)
    tiles = []
    for err, d, t, xs, ys in rows[k:k + n]:
        print('outline %s, truth %d: area %+.1f %%' % (d, t, 100 * err))
        tiles.append(crop(im, lab, t, xs, ys))
    strip = Image.new('RGB', (sum(t.width for t in tiles), max(t.height for t in tiles)))
    x = 0
    for t in tiles:
        strip.paste(t, (x, 0))
        x += t.width
    strip.save(a['-o'])


if __name__ == '__main__':
    main(sys.argv)
