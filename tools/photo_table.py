#!/usr/bin/env python3
"""The lines of tools/photo_accuracy.sh's and tools/imagej_photo.sh's tables, from the
scores tools/score_photo.py writes (--json).

Usage:
  photo_table.py line SCORE.json NAME SECONDS [MORE_SECONDS]
      one scene: truth, detections, recall, precision, area and hull perimeter (median
      abs. error, bias), rho_free_max error, the time (and a second time, if given)
  photo_table.py mean SCENE_DIR SUFFIX SEED...
      the mean over the seeds of each kind, from SCENE_DIR/KIND-SEED + SUFFIX
      (.score.json, .ij.score.json)
GPL-3.0-or-later."""
import json
import math
import sys

KINDS = 'dense dense-grey flakes pale lowcontrast darkdark sparse'.split()
NAN = float('nan')


def figures(r):
    """truth, detections, recall, precision, area |e|, bias, perimeter |e|, bias, rho."""
    a, p = r['area'] or {}, r['hull_perimeter'] or {}
    return [r['truth'], r['detections'], r['recall_pct'], r['precision_pct'],
            a.get('median_abs_pct', NAN), a.get('bias_pct', NAN),
            p.get('median_abs_pct', NAN), p.get('bias_pct', NAN),
            r.get('rho_free_max', {}).get('error_pct', NAN)]


ROW = '%-16s %5{n} %5{n} %6.2f%% %6.2f%%  %6.2f%% %+6.2f%%  %6.2f%% %+6.2f%%  %+6.2f%%'


def line(argv):
    r = json.load(open(argv[0]))
    out = ROW.format(n='d') % tuple([argv[1]] + figures(r)) + ' %5.2fs' % float(argv[2])
    if len(argv) > 3:
        out += ' %6.2fs' % float(argv[3] or 'nan')
    print(out)


def mean(argv):
    d, suffix, seeds = argv[0], argv[1], argv[2:]
    print('mean over seeds %s' % ' '.join(seeds))
    for k in KINDS:
        rows = []
        for s in seeds:
            try:
                rows.append(figures(json.load(open('%s/%s-%s%s' % (d, k, s, suffix)))))
            except (OSError, ValueError):
                pass
        if not rows:
            continue
        col = []
        for i in range(len(rows[0])):
            v = [x[i] for x in rows if x[i] is not None and not math.isnan(x[i])]
            col.append(sum(v) / len(v) if v else NAN)
        print(ROW.format(n='.0f') % tuple([k] + col))


if __name__ == '__main__':
    if len(sys.argv) < 2 or sys.argv[1] not in ('line', 'mean'):
        sys.exit('photo_table.py: give line or mean (see the docstring)')
    (line if sys.argv[1] == 'line' else mean)(sys.argv[2:])
