#!/usr/bin/env python3
"""Synthetic non-convex flakes for `feedcov simulate --particles` (feedcov's outline format:
one particle per line, x1 y1 x2 y2 ...). Each flake is star-shaped about the origin with a
radius r(t) = 1 + sum of a few random Fourier modes, so its outline is simple but has
concavities. Deterministic for a seed. Usage: flakes.py N [SEED] [AMPLITUDE] > flakes.txt
GPL-3.0-or-later."""
import math
import random
import sys


def flake(rng, amp, nvert=48):
    modes = [(k, rng.uniform(0, amp) / k ** 0.5, rng.uniform(0, 2 * math.pi)) for k in (2, 3, 4, 5, 7)]
    scale = math.exp(rng.gauss(0.0, 0.3))
    pts = []
    for i in range(nvert):
        t = 2 * math.pi * i / nvert
        r = 1.0 + sum(a * math.cos(k * t + ph) for k, a, ph in modes)
        r = max(r, 0.15)
        pts.append((scale * r * math.cos(t), scale * r * math.sin(t)))
    return pts


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    amp = float(sys.argv[3]) if len(sys.argv) > 3 else 0.35
    rng = random.Random(seed)
    print(f"# {n} synthetic non-convex flakes, seed {seed}, amplitude {amp} (tools/flakes.py)")
    for _ in range(n):
        print(" ".join(f"{x:.6f} {y:.6f}" for x, y in flake(rng, amp)))


if __name__ == "__main__":
    main()
