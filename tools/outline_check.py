#!/usr/bin/env python3
"""Compares the outlines of `feedcov measure --outlines` with the same run's CSV and, when a
feedcov_synth truth table is given, with the exact areas and hull perimeters (convex
particles of 500 px^2 and more, matched by centroid within 2 px). Prints medians and biases.
Usage: outline_check.py MEASURED.csv OUTLINES.txt [TRUTH.csv]. GPL-3.0-or-later."""
import csv
import math
import statistics as st
import sys

from outlines import area, hull, perimeter, read


def rows(path):
    return [r for r in csv.DictReader(l for l in open(path) if not l.startswith('#'))]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    meas = rows(sys.argv[1])
    polys = read(sys.argv[2])
    if len(polys) != len(meas):
        sys.exit(f"{len(polys)} outlines for {len(meas)} CSV rows")
    pct = lambda x: '%+.3f %%' % (100 * x)
    ra = [area(p) / float(r['area_px']) - 1 for r, p in zip(meas, polys)]
    rp = [perimeter(hull(p)) / float(r['hull_perimeter_px']) - 1 for r, p in zip(meas, polys)]
    print(f"{len(polys)} outlines against the CSV: area / area_px - 1 median {pct(st.median(ra))}, "
          f"hull perimeter / hull_perimeter_px - 1 median {pct(st.median(rp))}, vertices median "
          f"{st.median(len(p) for p in polys):.0f}")
    if len(sys.argv) > 3:
        truth = [t for t in rows(sys.argv[3]) if t.get('border', '0') == '0']
        ea, ep = [], []
        for r, p in zip(meas, polys):
            cx, cy = float(r['cx_px']), float(r['cy_px'])
            t = min(truth, key=lambda t: (float(t['cx']) - cx) ** 2 + (float(t['cy']) - cy) ** 2)
            if math.hypot(float(t['cx']) - cx, float(t['cy']) - cy) > 2 or float(t['area']) < 500:
                continue
            ea.append(area(p) / float(t['area']) - 1)
            ep.append(perimeter(hull(p)) / float(t['hull_perimeter']) - 1)
        med = lambda x: '%.3f %%' % (100 * st.median(map(abs, x)))
        print(f"{len(ea)} outlines against the truth: area median |error| {med(ea)}, bias "
              f"{pct(st.mean(ea))}; hull perimeter median |error| {med(ep)}, bias {pct(st.mean(ep))}")


if __name__ == '__main__':
    main()
