"""Printed areas and vertices of generated grasps whose sector boundaries
are irrational (sqrt D not rational), against a second computation written
here from the definitions alone (mpmath at 200 digits, nothing from
concur): the contact plane's orthonormal frame, each sector as the friction
cone's trace in it (half-angle acos(|n| cos(atan mu) / |n_p|) about the
normal's projection n_p), T clipped out of a box, its shoelace area.  Every
printed area and coordinate must be a faithful rounding of those values
(docs/cli.md): one of the two doubles around it.  A printed 0 is concur's
exact zero (docs/math.md 8); there the second computation, whose
cancellation error shrinks as its precision grows, must be below 10^-150.

Run by ctest with CONCUR_CLI set to the program."""

import json
import math
import os
import subprocess

import mpmath
from mpmath import mpf

from test_area import clip

CLI = os.environ["CONCUR_CLI"]
mpmath.mp.dps = 200


def num(x):
    if isinstance(x, str):
        if "/" in x:
            p, q = x.split("/")
            return mpf(int(p)) / mpf(int(q))
        return mpf(x)
    return mpf(float(x))  # a JSON double, exactly


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def scale(a, s):
    return [x * s for x in a]


def norm(a):
    return mpmath.sqrt(dot(a, a))


def faithful(printed, x):
    if printed == 0.0:
        return abs(x) < mpf(10) ** -150
    if mpf(printed) == x:
        return True
    return mpf(math.nextafter(printed, -math.inf)) < x < mpf(math.nextafter(printed, math.inf))


def polygon(rec):
    """T's vertices in 3-space and its area, or None (a sector missing, T
    unbounded)."""
    cs = rec["contacts"]
    r = [[num(v) for v in c["position"]] for c in cs]
    n = [[num(v) for v in c["normal"]] for c in cs]
    mus = [num(c.get("mu", rec.get("mu"))) for c in cs]
    k = cross(sub(r[1], r[0]), sub(r[2], r[0]))
    kh = scale(k, 1 / norm(k))
    e1 = scale(sub(r[1], r[0]), 1 / norm(sub(r[1], r[0])))
    e2 = cross(kh, e1)
    plane = lambda p: (dot(sub(p, r[0]), e1), dot(sub(p, r[0]), e2))
    halfplanes = []
    for i in range(3):
        npl = sub(n[i], scale(kh, dot(n[i], kh)))
        c0 = norm(n[i]) * mpmath.cos(mpmath.atan(mus[i])) / norm(npl)
        if c0 >= 1:
            return None
        psi = mpmath.acos(c0)
        u = (dot(npl, e1) / norm(npl), dot(npl, e2) / norm(npl))
        turn = lambda v, a: (v[0] * mpmath.cos(a) - v[1] * mpmath.sin(a), v[0] * mpmath.sin(a) + v[1] * mpmath.cos(a))
        dm, dp = turn(u, -psi), turn(u, psi)
        halfplanes += [(plane(r[i]), dm), (plane(r[i]), (-dp[0], -dp[1]))]  # cross(d, x - p) >= 0
    box = mpf(10) ** 30
    poly = [(-box, -box), (box, -box), (box, box), (-box, box)]
    for p, d in halfplanes:
        poly = clip(poly, p, d)  # test_area's Sutherland-Hodgman step, here over mpf
        if not poly:
            return None
    if any(abs(x) == box or abs(y) == box for x, y in poly):
        return None
    twice = sum(poly[j][0] * poly[(j + 1) % len(poly)][1] - poly[j][1] * poly[(j + 1) % len(poly)][0]
                for j in range(len(poly)))
    return [[r[0][q] + x * e1[q] + y * e2[q] for q in range(3)] for x, y in poly], abs(twice) / 2


def test_areas_and_vertices_are_faithful_on_irrational_sectors():
    areas = coordinates = zeros = 0
    for kind in ("random", "degenerate", "near", "fc-tie"):
        gen = subprocess.run([CLI, "generate", "--kind", kind, "--count", "150", "--seed", "9"],
                             capture_output=True, text=True, check=True).stdout
        for flags in ((), ("--fast",)):
            out = subprocess.run([CLI, "judge", *flags], input=gen, capture_output=True, text=True).stdout.splitlines()
            assert len(out) == 150
            for line, o in zip(gen.splitlines(), out):
                rec, j = json.loads(line), json.loads(o)
                p = j["polygon"]
                if p["kind"] != "polygon" or not p["bounded"]:
                    continue
                exact = polygon(rec)
                assert exact is not None, rec["id"]
                vertices, area = exact
                assert len(vertices) >= len(p["vertices"]) >= 3, rec["id"]
                assert faithful(p["area"], area), (rec["id"], p["area"], mpmath.nstr(area, 20))
                areas += 1
                for v in p["vertices"]:
                    e = min(vertices, key=lambda w: sum((mpf(v[q]) - w[q]) ** 2 for q in range(3)))
                    for q in range(3):
                        assert faithful(v[q], e[q]), (rec["id"], v, [mpmath.nstr(x, 20) for x in e])
                        coordinates += 1
                        zeros += v[q] == 0.0
    assert areas > 500 and coordinates > 6000, (areas, coordinates)
