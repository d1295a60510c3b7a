#!/usr/bin/env python3
"""Converts the polygons of a GeoJSON FeatureCollection (for instance hand-edited grain
outlines, such as segmenteverygrain's) to feedcov's outline format, as `feedcov measure
--outlines` writes it and `feedcov simulate --particles` reads it: one particle per line,
x1 y1 x2 y2 ... (the exterior ring; the closing vertex dropped; holes ignored), then
'# FILE INDEX'. Multi-polygons give one line per part. Usage:
geojson_outlines.py FILE.geojson [SCALE] > outlines.txt (coordinates times SCALE, default 1).
GPL-3.0-or-later."""
import json
import sys


def rings(geom):
    if geom is None:
        return
    if geom["type"] == "Polygon":
        yield geom["coordinates"][0]
    elif geom["type"] == "MultiPolygon":
        for poly in geom["coordinates"]:
            yield poly[0]


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: geojson_outlines.py FILE.geojson [SCALE]")
    path = sys.argv[1]
    scale = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
    with open(path) as f:
        data = json.load(f)
    feats = data["features"] if data.get("type") == "FeatureCollection" else [data]
    print(f"# outlines from {path} (tools/geojson_outlines.py), scale {scale}")
    n = 0
    for i, feat in enumerate(feats):
        for ring in rings(feat.get("geometry")):
            pts = [(float(p[0]), float(p[1])) for p in ring]
            if len(pts) > 1 and pts[0] == pts[-1]:
                pts.pop()
            if len(pts) < 3:
                continue
            print(" ".join(f"{scale * x:.9g} {scale * y:.9g}" for x, y in pts), f"# {path} {i + 1}")
            n += 1
    print(f"{n} outlines", file=sys.stderr)


if __name__ == "__main__":
    main()
