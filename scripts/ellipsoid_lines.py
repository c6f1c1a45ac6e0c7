#!/usr/bin/env python3
"""Writes N grasps on the ellipsoid (x/3)^2 + (y/4)^2 + (z/3)^2 = 1 as JSON
Lines for `concur judge` (the throughput runs of docs/performance.md).

Three contacts on a random plane section, inward normals the gradient, mu in
[0.2, 1); numbers are doubles written in their shortest decimal form, ids
distinct.  Usage: scripts/ellipsoid_lines.py N [SEED] > grasps.jsonl
"""
import json
import math
import random
import sys


def grasp(rng, k):
    while True:
        n = [rng.gauss(0, 1) for _ in range(3)]
        ln = math.sqrt(sum(x * x for x in n))
        n = [x / ln for x in n]
        a = [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0]
        u = [n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]]
        lu = math.sqrt(sum(x * x for x in u))
        u = [x / lu for x in u]
        v = [n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]]
        off = rng.random() - 0.5
        angles = sorted(rng.random() * 2 * math.pi for _ in range(3))
        contacts = []
        for t in angles:
            d = [off * n[i] + math.cos(t) * u[i] + math.sin(t) * v[i] for i in range(3)]
            s = 1 / math.sqrt(d[0] ** 2 / 9 + d[1] ** 2 / 16 + d[2] ** 2 / 9)
            p = [s * x for x in d]
            contacts.append({"position": p, "normal": [-p[0] / 9, -p[1] / 16, -p[2] / 9]})
        if min(abs(angles[i] - angles[i - 1]) for i in range(3)) > 1e-3:
            return {"id": f"ellipsoid-{k}", "mu": 0.2 + 0.8 * rng.random(), "contacts": contacts}


def main():
    count = int(sys.argv[1])
    rng = random.Random(int(sys.argv[2]) if len(sys.argv) > 2 else 1)
    out = sys.stdout
    for k in range(count):
        out.write(json.dumps(grasp(rng, k), separators=(",", ":")) + "\n")


if __name__ == "__main__":
    main()
