"""feedcov tools: the outline files of `feedcov measure --outlines` (`x1 y1 x2 y2 ... :W
# IMAGE ID`, one particle a line), and the polygon geometry the scripts measure them with.
Imported by tools/outline_check.py and tools/nonconvex.sh. GPL-3.0-or-later."""
import math


def read(path):
    """The outlines of a file as lists of (x, y), in file order: '#' comments, blank lines
    and the weight token ':W' left out."""
    polys = []
    for line in open(path):
        v = [t for t in line.split('#')[0].split() if not t.startswith(':')]
        if v:
            polys.append(list(zip(map(float, v[0::2]), map(float, v[1::2]))))
    return polys


def area(p):
    return 0.5 * abs(sum(p[i][0] * p[i - 1][1] - p[i - 1][0] * p[i][1] for i in range(len(p))))


def perimeter(p):
    return sum(math.dist(p[i], p[i - 1]) for i in range(len(p)))


def hull(pts):
    """Convex hull (Andrew's monotone chain), counter-clockwise, no collinear points."""
    pts = sorted(set(pts))
    cr = lambda o, a, b: (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lo, up = [], []
    for p in pts:
        while len(lo) >= 2 and cr(lo[-2], lo[-1], p) <= 0:
            lo.pop()
        lo.append(p)
    for p in reversed(pts):
        while len(up) >= 2 and cr(up[-2], up[-1], p) <= 0:
            up.pop()
        up.append(p)
    return lo[:-1] + up[:-1]
