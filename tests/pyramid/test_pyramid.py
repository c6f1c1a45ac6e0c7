"""The pyramid model (contact "edges"), checked against independent exact
computations in rationals (fractions only, nothing from concur):

- the wedge a pyramid leaves in the contact plane, from the pyramid's face
  planes (its H-representation), against concur's sector existence,
  tangency and boundary directions;
- force closure by the 6-D wrench test on the same edges (the wrenches
  positively span R^6: rank 6 and a strictly positive combination summing
  to zero, found by an exact simplex), against concur's force closure;
- the CLI contract: messages naming the field, --outward-normals, generate
  --pyramid, the float reference, critical_mu refused.

Run by ctest with CONCUR_CLI set to the program."""

import json
import os
import random
import subprocess
from fractions import Fraction as Q

CLI = os.environ["CONCUR_CLI"]


def run(args, stdin=""):
    return subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True, timeout=600)


def judge_lines(records, *args):
    r = run(["judge", *args], "".join(json.dumps(x) + "\n" for x in records))
    out = [json.loads(l) for l in r.stdout.splitlines()]
    assert len(out) == len(records), r.stderr
    return out


# ---------------------------------------------------------------- vectors

def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def comb(*terms):
    out = [Q(0)] * 3
    for c, v in terms:
        out = [o + c * x for o, x in zip(out, v)]
    return out


def same_direction(a, b):
    return all(x == 0 for x in cross(a, b)) and dot(a, b) > 0


# ------------------------------------------- the wedge from the face planes

def facet_normals(edges):
    """Normals h with P = {x : h.x >= 0 for all h}: the planes through pairs
    of edges that support the (solid, pointed) pyramid."""
    hs = []
    for a in range(len(edges)):
        for b in range(a + 1, len(edges)):
            h = cross(edges[a], edges[b])
            if all(x == 0 for x in h):
                continue
            s = [dot(h, e) for e in edges]
            if all(x >= 0 for x in s):
                hs.append(h)
            elif all(x <= 0 for x in s):
                hs.append([-x for x in h])
    return hs


def wedge(edges, k, u):
    """P ∩ K^perp from the H-representation, in the plane basis (u, w = K x u)
    whose orientation is K's.  Returns (exists, tangent, [b-, b+] in 3-D)."""
    w = cross(k, u)
    hs = facet_normals(edges)
    rows = [(dot(h, u), dot(h, w)) for h in hs]  # (h.u) s + (h.w) t >= 0
    cands = []
    for a, b in rows:
        for d in ((-b, a), (b, -a)):
            if all(p * d[0] + q * d[1] >= 0 for p, q in rows):
                cands.append(d)
    if not cands:
        return False, False, None
    cr = lambda x, y: x[0] * y[1] - x[1] * y[0]
    lo = hi = cands[0]
    for d in cands:
        if cr(hi, d) > 0:
            hi = d
        if cr(d, lo) > 0:
            lo = d
    mid = (lo[0] + hi[0], lo[1] + hi[1])
    exists = cr(lo, hi) > 0 and all(p * mid[0] + q * mid[1] > 0 for p, q in rows)
    to3 = lambda d: comb((d[0], u), (d[1], w))
    return exists, not exists, [to3(lo), to3(hi)] if exists else None


# ------------------------------------------------ the 6-D wrench test

def rank(rows):
    m = [list(r) for r in rows]
    r = 0
    for c in range(len(m[0]) if m else 0):
        p = next((i for i in range(r, len(m)) if m[i][c] != 0), None)
        if p is None:
            continue
        m[r], m[p] = m[p], m[r]
        for i in range(len(m)):
            if i != r and m[i][c] != 0:
                f = m[i][c] / m[r][c]
                m[i] = [x - f * y for x, y in zip(m[i], m[r])]
        r += 1
    return r


def feasible(a, b):
    """Whether {x >= 0 : A x = b} is non-empty: phase 1 of the simplex method
    in exact rationals, Bland's rule (no cycling)."""
    m, n = len(a), len(a[0])
    t = []
    for i in range(m):
        row = list(a[i]) + [Q(0)] * m + [b[i]]
        if row[-1] < 0:
            row = [-x for x in row]
        row[n + i] = Q(1)
        t.append(row)
    basis = [n + i for i in range(m)]
    # Minimise the sum of the artificials (costs c_j = 1 for j >= n): the
    # reduced costs z_j = c_j - sum of column j over the rows whose basic
    # variable is artificial.
    while True:
        z = [Q(1 if j >= n else 0) - sum(t[i][j] for i in range(m) if basis[i] >= n) for j in range(n + m)]
        enter = next((j for j in range(n + m) if z[j] < 0), None)
        if enter is None:
            break
        ratios = [(t[i][-1] / t[i][enter], basis[i], i) for i in range(m) if t[i][enter] > 0]
        _, _, leave = min(ratios)
        piv = t[leave][enter]
        t[leave] = [x / piv for x in t[leave]]
        for i in range(m):
            if i != leave and t[i][enter] != 0:
                f = t[i][enter]
                t[i] = [x - f * y for x, y in zip(t[i], t[leave])]
        basis[leave] = enter
    return sum(t[i][-1] for i in range(m) if basis[i] >= n) == 0


def force_closure_6d(positions, edges):
    """The wrenches (e, r x e) of every edge positively span R^6."""
    cols = [list(e) + cross(r, e) for r, es in zip(positions, edges) for e in es]
    a = [[c[d] for c in cols] for d in range(6)]
    if rank(a) < 6:
        return False
    # lambda = 1 + x with x >= 0: A x = -A 1.
    b = [-sum(row) for row in a]
    return feasible(a, b)


# ------------------------------------------------------------- the corpus

def corpus(seed, count):
    """Grasps with pyramids of small integers, rich in exact coincidences:
    edges exactly in the contact plane, planes through a face or touching
    an edge, wedges whose boundaries pass through other apexes."""
    rng = random.Random(seed)
    out = []
    while len(out) < count:
        pos = [[Q(rng.randint(-4, 4)) for _ in range(3)] for _ in range(3)]
        if rng.random() < 0.5:
            for p in pos:
                p[2] = Q(0)
        k = cross(sub(pos[1], pos[0]), sub(pos[2], pos[1]))
        if all(x == 0 for x in k):
            continue
        u = sub(pos[1], pos[0])
        w = cross(k, u)
        centroid = [sum(p[d] for p in pos) / 3 for d in range(3)]
        contacts, edges_all, ok = [], [], True
        for i in range(3):
            n = sub(centroid, pos[i])
            n = comb((Q(rng.randint(1, 3)), n), (Q(rng.randint(-1, 1), 4 * max(abs(x) for x in k)), k))
            if all(x == 0 for x in n):
                ok = False
                break
            style = rng.choice(["cross", "cross", "inplane", "tangent", "face", "miss"])
            edges = []
            tries = 0
            while len(edges) < rng.randint(3, 6) and tries < 200:
                tries += 1
                a, b = Q(rng.randint(-3, 3)), Q(rng.randint(-3, 3))
                if style == "cross":
                    c = Q(rng.randint(-3, 3))
                elif style == "inplane":
                    c = Q(rng.choice([-2, 0, 0, 2]))
                elif style == "tangent":
                    c = Q(rng.randint(1, 3)) if edges else Q(0)
                elif style == "face":
                    c = Q(0) if len(edges) < 2 else Q(rng.randint(1, 3))
                else:
                    c = Q(rng.randint(1, 3))
                # e = t n + a u + b w / |u|^2 + c K / max|K_d|: parts of like size.
                e = comb((Q(rng.randint(2, 5)), n), (a, u), (b / dot(u, u), w), (c / max(abs(x) for x in k), k))
                if c == 0:  # exactly in the plane
                    e = sub(e, comb((dot(e, k) / dot(k, k), k)))
                if dot(e, n) > 0 and not any(all(x == 0 for x in cross(e, f)) for f in edges):
                    edges.append(e)
            if len(edges) < 3:
                ok = False
                break
            plane = cross(edges[0], edges[1])
            if all(dot(plane, e) == 0 for e in edges):
                ok = False  # flat: concur rejects it (tested below)
                break
            contacts.append(n)
            edges_all.append(edges)
        if not ok:
            continue
        mu = Q(rng.randint(1, 6), 4)
        rec = {"id": f"pyr-{seed}-{len(out)}", "mu": str(mu), "contacts": []}
        for i in range(3):
            c = {"position": [str(x) for x in pos[i]], "normal": [str(x) for x in contacts[i]],
                 "edges": [[str(x) for x in e] for e in edges_all[i]]}
            if rng.random() < 0.2:
                del c["edges"]  # a circular cone beside pyramids
            rec["contacts"].append(c)
        out.append(rec)
    return out


def parsed(rec):
    pos = [[Q(x) for x in c["position"]] for c in rec["contacts"]]
    edges = [[[Q(x) for x in e] for e in c.get("edges", [])] for c in rec["contacts"]]
    return pos, edges


# ------------------------------------------------------------------ tests

def test_wedges_match_the_face_planes():
    recs = corpus(1, 250)
    got = judge_lines(recs, "--fast")
    counts = {"exists": 0, "tangent": 0, "none": 0, "edge_boundary": 0}
    for rec, j in zip(recs, got):
        assert "error" not in j, j
        pos, edges = parsed(rec)
        k = cross(sub(pos[1], pos[0]), sub(pos[2], pos[1]))
        u = sub(pos[1], pos[0])
        for i in range(3):
            s = j["sectors"][i]
            if not edges[i]:
                assert "model" not in s
                continue
            assert s["model"] == "pyramid" and s["edges"] == len(edges[i])
            exists, tangent, bounds = wedge(edges[i], k, u)
            assert (s["exists"], s["tangent"]) == (exists, tangent), (rec["id"], i)
            if exists:
                mine = [[Q(x) for x in b] for b in s["boundary"]]
                assert same_direction(mine[0], bounds[0]) and same_direction(mine[1], bounds[1]), (rec["id"], i)
                counts["edge_boundary"] += any(same_direction(b, e) for b in mine for e in edges[i])
            else:
                assert s["boundary"] is None
            counts["exists" if exists else "tangent" if tangent else "none"] += 1
    # The corpus reaches every case, and boundaries along given edges.
    assert min(counts.values()) >= 10, counts


def test_force_closure_matches_the_6d_wrench_test():
    recs = corpus(2, 200)
    for r in recs:  # the 6-D test needs every contact a pyramid
        for i, c in enumerate(r["contacts"]):
            if "edges" not in c:
                n = c["normal"]
                c["edges"] = corpus_edges_around(n, i)
    got = judge_lines(recs)
    agree, closures = 0, 0
    for rec, j in zip(recs, got):
        assert "error" not in j, (rec["id"], j)
        pos, edges = parsed(rec)
        want = force_closure_6d(pos, edges)
        assert j["force_closure"] == want, rec["id"]
        agree += 1
        closures += want
    assert agree == len(recs) and 10 <= closures <= len(recs) - 10, closures


def corpus_edges_around(n, i):
    """A square pyramid around an integer normal n: n +- a, n +- b."""
    nq = [Q(x) for x in n]
    axis = [Q(1), Q(0), Q(0)] if abs(nq[0]) <= max(abs(nq[1]), abs(nq[2])) else [Q(0), Q(1), Q(0)]
    a = cross(nq, axis)
    b = cross(nq, a)
    scale = dot(nq, nq)
    a = [x * scale / (2 * max(abs(y) for y in a)) for x in a]
    b = [x * scale / (2 * max(abs(y) for y in b)) for x in b]
    big = [x * scale for x in nq]
    return [[str(x) for x in comb((Q(1), big), (s, v))] for s in (Q(1), Q(-1)) for v in (a, b)]


PLANAR = {"id": "p", "mu": "1/2", "contacts": [
    {"position": [0, 0, 0], "normal": [1, 1, 0]},
    {"position": [4, 0, 0], "normal": [-1, 1, 0]},
    {"position": [2, 3, 0], "normal": [0, -1, 0]}]}


IDS = iter(range(10**9))


def with_edges(i, edges, base=PLANAR):
    rec = json.loads(json.dumps(base))
    rec["id"] = f"p{next(IDS)}"
    rec["contacts"][i]["edges"] = edges
    return rec


def test_hand_derived_wedges():
    # Normal (1,1,0) in the plane z = 0 (K = +z): the four edges n +- z and
    # n +- (1,-1,0)/2 leave the wedge between (3,1,0)/2 and (1,3,0)/2, the
    # circular cone's sector at mu = 1/2 (half-angle atan(1/2)).
    [j] = judge_lines([with_edges(0, [[2, 2, 1], [2, 2, -1], [3, 1, 0], [1, 3, 0]])])
    s = j["sectors"][0]
    assert s["boundary"] == [["3", "1", "0"], ["1", "3", "0"]]
    assert abs(s["half_angle_deg"] - 26.56505117707799) < 1e-9 and abs(s["cone_half_angle_deg"] - 26.56505117707799) < 1e-9
    # The same square turned by 45 degrees: corners n + (+-1/2)(1,-1,0) + (+-1/2)z
    # cross the plane at n +- (1,-1,0)/2 too.
    [j] = judge_lines([with_edges(0, [[3, 1, 1], [3, 1, -1], [1, 3, 1], [1, 3, -1]])])
    assert j["sectors"][0]["boundary"] == [["3", "1", "0"], ["1", "3", "0"]]
    # An inscribed square (corners on the cone, at n + (1/2)(+-(1,-1,0)/sqrt2 +- z/sqrt2)
    # scaled rationally): the wedge is narrower than the cone's, tan psi = 1/2 / sqrt2... here
    # the corners n + (1/4)(+-(1,-1,0)) +- (1/4) sqrt2 z with sqrt2 ~ 7/5: crossing at n +- (1,-1,0)/4.
    [j] = judge_lines([with_edges(0, [[20, 20, 7], [20, 20, -7], [25, 15, 7], [25, 15, -7]])])
    # Edges (20,20,+-7) cross the plane at (20,20,0); (25,15,+-7) at (25,15,0).
    assert j["sectors"][0]["boundary"] == [["5", "3", "0"], ["1", "1", "0"]]
    # The plane touches the pyramid along one edge (all others above): tangent.
    [j] = judge_lines([with_edges(0, [[1, 1, 1], [2, 1, 0], [1, 2, 1], [1, 1, 2]])])
    assert (j["sectors"][0]["exists"], j["sectors"][0]["tangent"]) == (False, True)
    # The plane holds a face (two edges in it, the rest above): tangent, no sector.
    [j] = judge_lines([with_edges(0, [[2, 1, 0], [1, 2, 0], [1, 1, 1]])])
    assert (j["sectors"][0]["exists"], j["sectors"][0]["tangent"]) == (False, True)
    # Entirely above the plane: no sector, not tangent.
    [j] = judge_lines([with_edges(0, [[2, 1, 1], [1, 2, 1], [1, 1, 1]])])
    assert (j["sectors"][0]["exists"], j["sectors"][0]["tangent"], j["exists"]) == (False, False, False)


def test_bad_pyramids_name_the_field():
    cases = [
        ([[2, 2, 1], [2, 2, -1]], "contacts[0].edges: a pyramid needs 3 to 64 edges, got 2"),
        ([[2, 2, 1], [2, 2, -1], [-1, 0, 0]], "contacts[0].edges[2]: edge (-1, 0, 0) does not point into the object"),
        ([[1, 0, 0], [0, 1, 0], [1, 1, 0]], "contacts[0].edges: the edges lie in one plane"),
        ([[2, 2, 1], [0, 0, 0], [1, 2, 0]], "contacts[0].edges[1]: edge must be non-zero"),
        ([[2, 2, 1], [2, 2], [1, 2, 0]], "contacts[0].edges[1]: expected an array of 3 numbers"),
        ([[2, 2, 1], [2, "x", 3], [1, 2, 0]], "contacts[0].edges[1][1]: not a number"),
        ("none", "contacts[0].edges: expected an array of [x, y, z] edge directions"),
        ([[1, 2, 3]] * 65, "contacts[0].edges: a pyramid needs 3 to 64 edges, got 65"),
    ]
    recs = [with_edges(0, e) for e, _ in cases] + [PLANAR]
    r = run(["judge"], "".join(json.dumps(x) + "\n" for x in recs))
    out = [json.loads(l) for l in r.stdout.splitlines()]
    assert len(out) == len(recs) and r.returncode == 1
    for (_, msg), j in zip(cases, out):
        assert j["error"].startswith(msg), (j["error"], msg)
    assert "error" not in out[-1]


def test_outward_normals_flip_the_edges_too():
    recs = corpus(3, 40)
    flipped = json.loads(json.dumps(recs))
    for r in flipped:
        for c in r["contacts"]:
            c["normal"] = [str(-Q(x)) for x in c["normal"]]
            if "edges" in c:
                c["edges"] = [[str(-Q(x)) for x in e] for e in c["edges"]]
    assert judge_lines(flipped, "--outward-normals") == judge_lines(recs)
    # Edges inward with outward normals are caught, naming the edge.
    wrong = with_edges(0, [[2, 2, 1], [2, 2, -1], [3, 1, 0]])
    for c in wrong["contacts"]:
        c["normal"] = [-x for x in c["normal"]]
    [j] = judge_lines([wrong], "--outward-normals")
    # (checked as written, before the flip: the values in the message are the file's)
    assert j["error"].startswith("contacts[0].edges[0]: edge (2, 2, 1) does not point into the object")


def test_generate_pyramid_and_the_float_reference():
    r = run(["generate", "--kind", "random", "--count", "60", "--pyramid", "8", "--as-double"])
    assert r.returncode == 0, r.stderr
    recs = [json.loads(l) for l in r.stdout.splitlines()]
    assert len(recs) == 60
    for rec in recs:
        for c in rec["contacts"]:
            assert len(c["edges"]) == 8
            for e in c["edges"]:  # doubles written exactly as their shortest decimals
                assert all(isinstance(x, (int, float)) for x in e)
                assert dot([Q(x) for x in e], [Q(x) for x in c["normal"]]) > 0
        # certified is the judgment of the pyramid as written
        assert all(s.get("model") == "pyramid" for s in rec["certified"]["sectors"])
    stripped = []
    for rec in recs:
        cert = rec.pop("certified")
        stripped.append((rec, cert))
    got = judge_lines([x for x, _ in stripped], "--as-double")
    for (rec, cert), j in zip(stripped, got):
        j.pop("id")
        assert j == cert
    # The float reference takes the pyramid too: on this corpus it agrees
    # with the exact verdicts except within its epsilon of a tie.
    flo = judge_lines([x for x, _ in stripped], "--as-double", "--engine", "float")
    agree = sum(f["criterion"]["verdict"] == c["criterion"]["verdict"] and f["force_closure"] == c["force_closure"]
                for f, (_, c) in zip(flo, stripped))
    assert agree >= 57, agree
    # A pyramid narrows the sector: inscribed edges give a smaller angle than the cone's.
    narrowed = [s for (_, c) in stripped for s in c["sectors"] if s["exists"] and s["cone_half_angle_deg"] is not None]
    assert narrowed and all(s["half_angle_deg"] <= s["cone_half_angle_deg"] + 1e-9 for s in narrowed)
    assert any(s["half_angle_deg"] < s["cone_half_angle_deg"] - 1e-3 for s in narrowed)
    # fc-tie is a circular cones' construction.
    r = run(["generate", "--kind", "fc-tie", "--pyramid", "8"])
    assert r.returncode == 2 and "--pyramid" in r.stderr


def test_critical_mu_is_refused_for_pyramids():
    r = run(["judge", "--critical-mu"], json.dumps(with_edges(1, [[-2, 2, 1], [-2, 2, -1], [-1, 3, 0]])) + "\n")
    [j] = [json.loads(l) for l in r.stdout.splitlines()]
    text = json.dumps(j["critical_mu"])
    assert "contacts[1].edges: the critical friction coefficient is defined for circular cones" in text


def rotation(a, b, c, d):
    """The rotation of the quaternion (a, b, c, d), exactly rational."""
    s = Q(a * a + b * b + c * c + d * d)
    return [[(a * a + b * b - c * c - d * d) / s, 2 * (b * c - a * d) / s, 2 * (b * d + a * c) / s],
            [2 * (b * c + a * d) / s, (a * a - b * b + c * c - d * d) / s, 2 * (c * d - a * b) / s],
            [2 * (b * d - a * c) / s, 2 * (c * d + a * b) / s, (a * a - b * b - c * c + d * d) / s]]


def rotated(rec, r):
    out = json.loads(json.dumps(rec))
    out["id"] = f"r{next(IDS)}"
    turn = lambda v: [str(dot(row, [Q(x) for x in v])) for row in r]
    for c in out["contacts"]:
        c["position"], c["normal"] = turn(c["position"]), turn(c["normal"])
        c["edges"] = [turn(e) for e in c["edges"]]
    return out


def test_hand_derived_force_closure_tie():
    # Contacts (0,0), (4,0), (2,3) in z = 0; wedges whose counter-clockwise
    # boundaries all run through p = (2,1), each wedge clockwise of its line:
    # the inward normals (1,-2), (1,2), (-2,0) of the three half-planes at p
    # positively span the plane, so S1 ∩ S2 ∩ S3 = {p}, and the only internal
    # forces, along p - r_i, lie on the wedges' boundaries: not force
    # closure, exactly at the tie.  Turning contact 3's boundary a little
    # (to (1,-20)) opens T into a polygon: force closure.
    tie = {"id": "tie", "mu": "1", "contacts": [
        {"position": [0, 0, 0], "normal": [1, 0, 0], "edges": [[2, 1, 0], [1, -1, 0], ["3/2", 0, 1], ["3/2", 0, -1]]},
        {"position": [4, 0, 0], "normal": [-3, 2, 0], "edges": [[-2, 1, 0], [-1, 1, 0], [-3, 2, 1], [-3, 2, -1]]},
        {"position": [2, 3, 0], "normal": [-1, -4, 0], "edges": [[0, -1, 0], [-1, -2, 0], [-1, -4, 1], [-1, -4, -1]]}]}
    opened = json.loads(json.dumps(tie))
    opened["contacts"][2]["edges"][0] = [1, -20, 0]
    recs = []
    for q in [(1, 0, 0, 0), (1, 2, 3, 4), (5, -1, 2, 7)]:
        recs += [rotated(tie, rotation(*q)), rotated(opened, rotation(*q))]
    got = judge_lines(recs)
    for n, (rec, j) in enumerate(zip(recs, got)):
        closed = n % 2 == 1
        pos, edges = parsed(rec)
        assert force_closure_6d(pos, edges) == closed  # the independent judge
        assert j["force_closure"] == closed, rec
        assert j["polygon"]["kind"] == ("polygon" if closed else "point"), j["polygon"]


def test_validate_reports_how_much_pyramids_narrow_the_sectors(tmp_path):
    import math
    # Normals in the contact plane (delta = 0): an inscribed 8-edge pyramid's
    # cut lies between the inscribed octagon's inradius and the cone, so each
    # half-angle is in [atan(mu cos(pi/8)), atan(mu)].
    mu = 0.5
    base = {"mu": mu, "contacts": [
        {"position": [0, 0, 0], "normal": [1, 1, 0]},
        {"position": [4, 0, 0], "normal": [-1, 1, 0]},
        {"position": [2, 3, 0], "normal": [0, -1, 0]}]}
    src = tmp_path / "g.jsonl"
    lines = []
    for n in range(5):  # turned in the plane: other cuts of the octagon
        g = json.loads(json.dumps(base))
        g["id"] = f"turn{n}"
        g["contacts"][0]["normal"] = [1, 1 + n / 4, 0]
        lines.append(json.dumps(g))
    src.write_text("\n".join(lines) + "\n")
    # generate --pyramid builds the pyramids of generated grasps only; these
    # use the same construction through a tiny corpus: take a generated
    # corpus for the report, and check the bound on hand-built ones below.
    corpus = run(["generate", "--kind", "random", "--count", "80", "--pyramid", "8", "--as-double"]).stdout
    (tmp_path / "c.jsonl").write_text(corpus)
    verdicts = run(["judge", "--engine", "float", "--as-double", str(tmp_path / "c.jsonl")]).stdout
    (tmp_path / "v.jsonl").write_text(verdicts)
    rep = run(["validate", str(tmp_path / "c.jsonl"), str(tmp_path / "v.jsonl"), "--as-double", "--json"])
    report = json.loads(rep.stdout)
    p = report["pyramid"]
    sectors = [s for l in corpus.splitlines() for s in json.loads(l)["certified"]["sectors"]
               if s["exists"] and s["cone_half_angle_deg"] is not None]
    assert p["sectors"] == len(sectors) > 0
    ratios = [1 - s["half_angle_deg"] / s["cone_half_angle_deg"] for s in sectors]
    assert abs(p["narrowing_mean"] - sum(ratios) / len(ratios)) < 1e-12
    assert abs(p["narrowing_max"] - max(ratios)) < 1e-12 and 0 < p["narrowing_max"] < 1
    text = run(["validate", str(tmp_path / "c.jsonl"), str(tmp_path / "v.jsonl"), "--as-double"]).stdout
    assert f"pyramids: {len(sectors)} sectors beside their circular cones'" in text
    # No pyramids, no "pyramid" key (the report's bytes stay as they were).
    plain = run(["generate", "--kind", "random", "--count", "5"]).stdout
    (tmp_path / "p.jsonl").write_text(plain)
    (tmp_path / "pv.jsonl").write_text(run(["judge", str(tmp_path / "p.jsonl")]).stdout)
    rep = json.loads(run(["validate", str(tmp_path / "p.jsonl"), str(tmp_path / "pv.jsonl"), "--json"]).stdout)
    assert "pyramid" not in rep
    # The bound, on in-plane normals with 8-edge pyramids built as generate builds them.
    import random as _r
    for line in lines:
        g = json.loads(line)
        for c in g["contacts"]:
            n = [float(x) for x in c["normal"]]
            ln = math.sqrt(sum(x * x for x in n))
            n = [x / ln for x in n]
            a = [0.0, 0.0, 1.0]  # across n, in this plane: z and z x n
            b = [n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2], n[0] * a[1] - n[1] * a[0]]
            phase = _r.Random(line).random()
            c["edges"] = [[n[d] + mu * (math.cos(2 * math.pi * (j + phase) / 8) * a[d]
                                        + math.sin(2 * math.pi * (j + phase) / 8) * b[d]) for d in range(3)]
                          for j in range(8)]
        [j] = judge_lines([g])
        lo, hi = math.degrees(math.atan(mu * math.cos(math.pi / 8))), math.degrees(math.atan(mu))
        for s in j["sectors"]:
            assert lo - 1e-6 <= s["half_angle_deg"] <= hi + 1e-6, (s, lo, hi)
            assert abs(s["cone_half_angle_deg"] - hi) < 1e-9
