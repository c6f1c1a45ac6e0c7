"""The concurrent polygon's area against exact areas computed here with
fractions alone (nothing from concur):

- planar grasps (contact plane z = 0, in-plane normals, rational mu) have
  rational sector boundaries n +- mu Jn, so T is a rational polygon: it is
  clipped out of a box exactly (Sutherland-Hodgman over Q) and its shoelace
  area is exact.  concur's printed area must be a faithful rounding of it
  (one of the two doubles around it, docs/cli.md), and so must every vertex
  coordinate, in the default and the --fast path alike, with the same bytes
  in both;
- the same grasps turned by rational rotations (the area is unchanged);
- thin and tiny polygons: the issue's sliver (exact area 6.658e-21 where a
  double shoelace printed 3.951e-13), slivers of ever smaller mu, and
  positions scaled by 2^+-300 (area exactly scaled by 2^+-600) and
  10^+-200 (areas beyond binary64, printed as decimal strings).

Run by ctest with CONCUR_CLI set to the program."""

import json
import math
import os
import random
import subprocess
from fractions import Fraction as Q

CLI = os.environ["CONCUR_CLI"]


def faithful(printed, exact):
    """Whether the printed double is one of the two doubles around the exact
    rational (exact when that is a double itself)."""
    if isinstance(printed, str):
        return False
    if Q(printed) == exact:
        return True
    return Q(math.nextafter(printed, -math.inf)) < exact < Q(math.nextafter(printed, math.inf))


def judge(records, *flags):
    r = subprocess.run([CLI, "judge", *flags], input="".join(json.dumps(x) + "\n" for x in records),
                       capture_output=True, text=True, timeout=600)
    out = [json.loads(l) for l in r.stdout.splitlines()]
    assert len(out) == len(records), r.stderr
    return out


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def sector_halfplanes(r, n, mu):
    """The sector {r + a (n + mu Jn) + b (n - mu Jn)} as two half-planes (p, d): cross(d, x - p) >= 0."""
    jn = (-n[1], n[0])
    d1 = (n[0] - mu * jn[0], n[1] - mu * jn[1])
    d2 = (n[0] + mu * jn[0], n[1] + mu * jn[1])
    assert cross(d1, d2) > 0
    return [(r, d1), (r, (-d2[0], -d2[1]))]  # cross(d1, v) >= 0 and cross(v, d2) >= 0


def clip(poly, p, d):
    out = []
    side = lambda x: cross(d, (x[0] - p[0], x[1] - p[1]))
    for k in range(len(poly)):
        a, b = poly[k], poly[(k + 1) % len(poly)]
        sa, sb = side(a), side(b)
        if sa >= 0:
            out.append(a)
        if (sa > 0 > sb) or (sa < 0 < sb):
            t = sa / (sa - sb)
            out.append((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))
    return out


def exact_area(contacts, mu, box):
    poly = exact_vertices(contacts, mu, box)
    if poly is None:
        return None
    twice = sum(cross(poly[k], poly[(k + 1) % len(poly)]) for k in range(len(poly)))
    return abs(twice) / 2


def exact_vertices(contacts, mu, box):
    """T's distinct vertices, counter-clockwise (None when empty or reaching the box)."""
    poly = [(-box, -box), (box, -box), (box, box), (-box, box)]
    for r, n in contacts:
        for p, d in sector_halfplanes(r, n, mu):
            poly = clip(poly, p, d)
            if not poly:
                return None
    if any(abs(x) == box or abs(y) == box for x, y in poly):
        return None  # reaches the box: unbounded (or too large for it)
    out = []
    for v in poly:
        if v not in out:
            out.append(v)
    return out


def record(name, contacts, mu):
    return {"id": name, "mu": str(mu),
            "contacts": [{"position": [str(r[0]), str(r[1]), "0"], "normal": [str(n[0]), str(n[1]), "0"]}
                         for r, n in contacts]}


def area_value(p):
    a = p["area"]
    return Q(a) if isinstance(a, str) else Q(a)  # a decimal string beyond binary64, else a double


def random_planar(rng):
    while True:
        pos = [(Q(rng.randint(-6, 6)), Q(rng.randint(-6, 6))) for _ in range(3)]
        if cross((pos[1][0] - pos[0][0], pos[1][1] - pos[0][1]), (pos[2][0] - pos[0][0], pos[2][1] - pos[0][1])) == 0:
            continue
        cx = sum(p[0] for p in pos) / 3
        cy = sum(p[1] for p in pos) / 3
        normals = [(cx - p[0] + rng.randint(-2, 2), cy - p[1] + rng.randint(-2, 2)) for p in pos]
        if any(n == (0, 0) for n in normals):
            continue
        mu = rng.choice([Q(1, 3), Q(1, 2), Q(3, 4), Q(1), Q(2), Q(1, 10)])
        return list(zip(pos, normals)), mu


def planar_cases(seed, count, prefix):
    """`count` random planar grasps whose T is a 2-dimensional bounded polygon:
    (records, [(exact vertices, exact area, r_1)])."""
    rng = random.Random(seed)
    recs, exact = [], []
    while len(recs) < count:
        contacts, mu = random_planar(rng)
        vs = exact_vertices(contacts, mu, Q(10 ** 6))
        a = exact_area(contacts, mu, Q(10 ** 6))
        if vs and len(vs) >= 3 and a:
            recs.append(record(f"{prefix}{len(recs)}", contacts, mu))
            exact.append((vs, a, contacts[0][0]))
    return recs, exact


def test_areas_of_rational_polygons_match_the_exact_shoelace():
    recs, cases = planar_cases(5, 150, "p")
    exact = [a for _, a, _ in cases]
    default, fast = judge(recs), judge(recs, "--fast")
    for j, f, a in zip(default, fast, exact):
        assert j["polygon"]["kind"] == "polygon" and j["polygon"]["bounded"], j["id"]
        assert j["polygon"] == f["polygon"]  # the same numbers in both paths
        assert faithful(j["polygon"]["area"], a), (j["id"], j["polygon"]["area"], float(a))


def rotation(a, b, c, d):
    s = Q(a * a + b * b + c * c + d * d)
    return [[(a * a + b * b - c * c - d * d) / s, 2 * (b * c - a * d) / s, 2 * (b * d + a * c) / s],
            [2 * (b * c + a * d) / s, (a * a - b * b + c * c - d * d) / s, 2 * (c * d - a * b) / s],
            [2 * (b * d - a * c) / s, 2 * (c * d + a * b) / s, (a * a - b * b - c * c + d * d) / s]]


def transformed(rec, turn=None, scale=Q(1)):
    out = json.loads(json.dumps(rec))
    for c in out["contacts"]:
        for key, s in (("position", scale), ("normal", Q(1))):
            v = [Q(x) for x in c[key]]
            if turn:
                v = [sum(row[k] * v[k] for k in range(3)) for row in turn]
            c[key] = [str(s * x) for x in v]
    return out


def test_rotations_keep_the_area():
    recs, cases = planar_cases(8, 60, "q")
    exact = [a for _, a, _ in cases]
    for q in [(1, 2, 3, 4), (5, -1, 2, 7)]:
        turned = [transformed(r, rotation(*q)) for r in recs]
        for j, a in zip(judge(turned), exact):
            assert faithful(j["polygon"]["area"], a), j["id"]


SLIVER = {"id": "angles-narrow-28", "mu": "1/1099511627776", "contacts": [
    {"position": ["1935/8", "-227/4", "0"], "normal": ["-43980465111031", "9895604650024", "0"]},
    {"position": ["-265/8", "-59/4", "0"], "normal": ["38482906972148", "13194139533347", "0"]},
    {"position": ["-209/8", "169/4", "0"], "normal": ["30786325577773", "-49478023249892", "0"]}]}


def contacts_of(rec):
    return [((Q(c["position"][0]), Q(c["position"][1])), (Q(c["normal"][0]), Q(c["normal"][1])))
            for c in rec["contacts"]], Q(rec["mu"])


def test_thin_and_tiny_polygons():
    contacts, mu = contacts_of(SLIVER)
    a = exact_area(contacts, mu, Q(10 ** 6))
    assert abs(float(a) / 6.6581693696864714e-21 - 1) < 1e-15  # the exact value
    recs, exact = [SLIVER], [a]
    # Slivers: the same grasp with ever narrower cones (area ~ mu^2 there).
    for k in (20, 30, 50, 60):
        r = json.loads(json.dumps(SLIVER))
        r["id"], r["mu"] = f"mu-2^-{k}", f"1/{2 ** k}"
        e = exact_area(contacts, Q(1, 2 ** k), Q(10 ** 6))
        if e:
            recs.append(r)
            exact.append(e)
    assert len(recs) >= 3
    for flags in ((), ("--fast",)):
        for j, e in zip(judge(recs, *flags), exact):
            got = area_value(j["polygon"])
            assert got > 0 and faithful(j["polygon"]["area"], e), (j["id"], j["polygon"]["area"], float(e))


def test_scaled_positions_scale_the_area():
    recs, cases = planar_cases(11, 30, "s")
    exact = [a for _, a, _ in cases]
    for s in (Q(2) ** 300, Q(2) ** -300):
        # The exact area scales by s^2; the printed one is within the bound
        # of it (the same double when both scales take the same setup: the
        # small-integer grasps take the double setup, the scaled ones the
        # integer setup, whose intervals differ).
        for j, a in zip(judge([transformed(r, scale=s) for r in recs]), exact):
            assert faithful(j["polygon"]["area"], a * s * s), j["id"]
    for s in (Q(10) ** 200, Q(10) ** -200):
        for flags in ((), ("--fast",)):
            out = judge([transformed(r, scale=s) for r in recs], *flags)
            for j, a in zip(out, exact):
                text = j["polygon"]["area"]
                assert isinstance(text, str) and "e" in text, text  # beyond binary64: a decimal string
                assert abs(Q(text) / (a * s * s) - 1) <= Q(1, 10 ** 15), (j["id"], text)


def test_default_and_fast_print_the_same_bytes_on_every_generated_kind():
    # Both paths print the exact vertices' approximations in one order and
    # the certified area: whole lines must be identical (docs/cli.md).
    kinds = [(k, ()) for k in ("random", "degenerate", "near", "tangent", "fc-tie")]
    kinds += [(k, ("--pyramid", "8")) for k in ("random", "degenerate", "near")]
    kinds += [("random", ("--as-double",)), ("near", ("--as-double",)), ("near", ("--outward-normals",))]
    polygons = 0
    for seed, (kind, flags) in enumerate(kinds, start=21):
        gen = subprocess.run([CLI, "generate", "--kind", kind, "--count", "300", "--seed", str(seed), *flags],
                             capture_output=True, text=True, check=True).stdout
        read = [f for f in flags if f in ("--as-double", "--outward-normals")]
        runs = [subprocess.run([CLI, "judge", *read, *mode], input=gen, capture_output=True, text=True).stdout
                for mode in ((), ("--fast",))]
        assert runs[0].count("\n") == 300
        for a, b in zip(runs[0].splitlines(), runs[1].splitlines()):
            assert a == b, (kind, flags, a[:120])
        polygons += runs[0].count('"kind":"polygon","bounded":true')
    assert polygons > 1000



def test_vertices_are_within_their_stated_bound_of_the_exact_ones():
    # docs/cli.md: each coordinate a faithful rounding of the exact one (exact
    # zeros print as 0), also when the grasp is turned into 3-space.
    recs, cases = planar_cases(13, 200, "v")
    exact = [(vs, r1) for vs, _, r1 in cases]
    recs.append(SLIVER)
    contacts, mu = contacts_of(SLIVER)
    exact.append((exact_vertices(contacts, mu, Q(10 ** 6)), contacts[0][0]))
    for j, (vs, r1) in zip(judge(recs), exact):
        printed = j["polygon"]["vertices"]
        assert len(printed) == len(vs), j["id"]
        for p in printed:
            assert p[2] == 0.0
            v = min(vs, key=lambda e: (Q(p[0]) - e[0]) ** 2 + (Q(p[1]) - e[1]) ** 2)
            for k in range(2):
                assert faithful(p[k], v[k]), (j["id"], p, [float(x) for x in v])
    turn = rotation(1, 2, 3, 4)
    for flags in ((), ("--fast",)):
        for j, (vs, r1) in zip(judge([transformed(r, turn=turn) for r in recs], *flags), exact):
            turned = [tuple(sum(row[k] * (v[0], v[1], Q(0))[k] for k in range(3)) for row in turn) for v in vs]
            for p in j["polygon"]["vertices"]:
                v = min(turned, key=lambda e: sum((Q(p[k]) - e[k]) ** 2 for k in range(3)))
                assert all(faithful(p[k], v[k]) for k in range(3)), (j["id"], p, [float(x) for x in v])


def test_polygons_start_at_their_exact_lowest_vertex():
    # docs/cli.md: a bounded polygon's vertices run counter-clockwise about K
    # from its lowest, then leftmost, vertex in the plane's frame (x along
    # u = C2 - C1, y along K x u), compared exactly.  Small integer positions
    # make exact ties common: the equilibrium polygon (T within the triangle)
    # often has two vertices on the edge C1C2, of height 0 both.
    rng = random.Random(17)
    recs, expected = [], []
    while len(recs) < 150:
        contacts, mu = random_planar(rng)
        (r1, _), (r2, _), (r3, _) = contacts
        u = (r2[0] - r1[0], r2[1] - r1[1])
        kz = cross(u, (r3[0] - r2[0], r3[1] - r2[1]))  # K = (0, 0, kz)
        v = (-kz * u[1], kz * u[0])  # K x u
        key = lambda p: ((p[0] - r1[0]) * v[0] + (p[1] - r1[1]) * v[1], (p[0] - r1[0]) * u[0] + (p[1] - r1[1]) * u[1])
        t = exact_vertices(contacts, mu, Q(10 ** 6))
        if not t or len(t) < 3:
            continue
        tri = [r1, r2, r3] if kz > 0 else [r1, r3, r2]  # counter-clockwise in x, y
        e = t
        for k in range(3):
            a, b = tri[k], tri[(k + 1) % 3]
            e = clip(e, a, (b[0] - a[0], b[1] - a[1])) if e else e
        e = [x for k, x in enumerate(e) if x not in e[:k]] if e else e
        def cycle(vs):  # counter-clockwise about K from the lowest, then leftmost
            vs = vs if kz > 0 else vs[::-1]
            k = min(range(len(vs)), key=lambda i: key(vs[i]))
            return vs[k:] + vs[:k]
        e = cycle(e) if e and len(e) >= 3 else None
        tie = e is not None and key(e[0])[0] == key(e[1])[0]  # the next one has the same height
        recs.append(record(f"o{len(recs)}", contacts, mu))
        expected.append((cycle(t), e, tie))
    ties = 0
    for flags in ((), ("--fast",)):
        for j, (t, e, tie) in zip(judge(recs, *flags), expected):
            for name, want in (("polygon", t), ("equilibrium_polygon", e)):
                p = j[name]
                if want is None or p["kind"] != "polygon":
                    continue
                got = p["vertices"]
                assert len(got) == len(want), (j["id"], name)
                for g, w in zip(got, want):
                    nearest = min(want, key=lambda x: (Q(g[0]) - x[0]) ** 2 + (Q(g[1]) - x[1]) ** 2)
                    assert nearest == w, (j["id"], name, got, [[float(c) for c in x] for x in want])
                ties += name == "equilibrium_polygon" and tie
    assert ties > 20  # exact ties in height were exercised


def test_angles_are_within_their_stated_bound():
    # docs/cli.md: delta_deg and half_angle_deg within 2^-44 relatively of the
    # exact angles, from the exact tan^2 delta = c^2 / (N k - c^2) and
    # tan^2 psi = (mu^2 (N k - c^2) - c^2) / (N k) (docs/math.md 2), where
    # c = n.K, N = |n|^2, k = |K|^2.  The reference here rounds tan^2 once
    # (fractions to float) before atan: its own error is a few ulps.
    # Rationals, and the same corpora as doubles (judge --as-double: the lazy
    # setup from exact doubles, whose intervals must be as tight as stated).
    checked = 0
    for flags in ((), ("--as-double",)):
        checked += angles_checked(flags)
    assert checked > 1000


def angles_checked(flags):
    import math
    recs = []
    for kind, seed in (("random", 3), ("near", 4), ("degenerate", 5)):
        gen = subprocess.run([CLI, "generate", "--kind", kind, "--count", "100", "--seed", str(seed), *flags],
                             capture_output=True, text=True, check=True).stdout
        recs += [json.loads(l) for l in gen.splitlines()]
    # As doubles, each number is the double its shortest decimal names.
    Q_ = (lambda x: Q(float(x))) if flags else (lambda x: Q(str(x)))
    checked = 0
    for rec, j in zip(recs, judge(recs, *flags)):
        pos = [[Q_(x) for x in c["position"]] for c in rec["contacts"]]
        a = [pos[1][d] - pos[0][d] for d in range(3)]
        b = [pos[2][d] - pos[1][d] for d in range(3)]
        K = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        k = sum(x * x for x in K)
        for c, s in zip(rec["contacts"], j["sectors"]):
            n = [Q_(x) for x in c["normal"]]
            mu = Q_(c.get("mu", rec["mu"]))
            cn = sum(x * y for x, y in zip(n, K))
            N = sum(x * x for x in n)
            perp = N * k - cn * cn
            if perp == 0:
                continue
            delta = math.degrees(math.atan(math.sqrt(float(cn * cn / perp))))
            assert abs(s["delta_deg"] - delta) <= 2 ** -44 * delta + 1e-300, (rec["id"], s["delta_deg"], delta)
            num = mu * mu * perp - cn * cn
            if s["half_angle_deg"] is not None and num > 0:
                psi = math.degrees(math.atan(math.sqrt(float(num / (N * k)))))
                assert abs(s["half_angle_deg"] - psi) <= 2 ** -44 * psi, (rec["id"], s["half_angle_deg"], psi)
                checked += 1
    assert checked > 500
    return checked


def test_beyond_binary64_vertices_points_and_areas_are_decimal_strings():
    # Positions x 10^+-400: every nonzero coordinate is beyond binary64, so the
    # area and the vertex and meeting-point coordinates are decimal strings
    # (docs/cli.md), within their bounds of the exact values scaled; the
    # witness forces are unit as at any scale.
    recs, exact = planar_cases(17, 20, "b")
    for s in (Q(10) ** 400, Q(10) ** -400):
        out = judge([transformed(r, scale=s) for r in recs])
        for j, (vs, a, r1) in zip(out, exact):
            assert "error" not in j, j
            assert isinstance(j["polygon"]["area"], str)
            assert abs(Q(j["polygon"]["area"]) / (a * s * s) - 1) <= Q(1, 10 ** 15)
            for p in j["polygon"]["vertices"]:
                assert p[2] == 0.0
                got = [Q(x) if isinstance(x, str) else Q(x) for x in p[:2]]
                assert all(isinstance(x, str) or x == 0.0 for x in p[:2]), p
                v = min(vs, key=lambda e: (got[0] - e[0] * s) ** 2 + (got[1] - e[1] * s) ** 2)
                # 17 significant digits, the last within one unit: relatively
                # within 10^-15 of each coordinate (exact zeros 0).
                assert all(abs(got[k] - v[k] * s) <= abs(v[k] * s) / 10 ** 15 for k in range(2)), (j["id"], p)
            w = j["internal_force"]
            if w is not None:
                assert w["forces"] is not None
                longest = max(sum(x * x for x in f) for f in w["forces"])
                assert abs(longest - 1) < 1e-12
                if w["point"] is not None:
                    assert any(isinstance(x, str) for x in w["point"]), w["point"]
