"""`concur judge --certificate` and the independent verifier
(examples/verify_certificate.py, fractions only, no concur import):

- the round trip: every certificate on generated corpora of every kind
  (circular and pyramid cones, outward normals, binary64 input), and on the
  same grasps rotated by rational quaternions and scaled by 2^+-300 and
  10^+-200, is accepted, and its kind matches the verdict;
- tampered certificates are rejected (each tampering breaks a stated
  condition; the expected rejection is reasoned out, not observed);
- hand-derived cases: a missing sector's rotation about the other two
  contacts' line, the exact pyramid tie whose only rigid motion turns about
  the tie point, and the issue's near-tie grasp;
- the CLI contract: refused with the float engine, N lines in and out.

Run by ctest with CONCUR_CLI set to the program."""

import copy
import importlib.util
import json
import os
import subprocess
import sys
from fractions import Fraction as Q
from pathlib import Path

CLI = os.environ["CONCUR_CLI"]
ROOT = Path(__file__).resolve().parents[2]

spec = importlib.util.spec_from_file_location("verify_certificate", ROOT / "examples" / "verify_certificate.py")
verify = importlib.util.module_from_spec(spec)
spec.loader.exec_module(verify)


def run(args, stdin=""):
    return subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True, timeout=900)


def generate(kind, count, seed, *extra):
    r = run(["generate", "--kind", kind, "--count", str(count), "--seed", str(seed), *extra])
    assert r.returncode == 0, r.stderr
    return r.stdout.splitlines()


def judged(lines, *flags):
    r = run(["judge", "--certificate", *flags], "".join(l + "\n" for l in lines))
    out = r.stdout.splitlines()
    assert len(out) == len(lines), r.stderr
    return out


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def velocities(grasp_line, cert):
    contacts = verify.read_grasp(grasp_line)
    v = [Q(x) for x in cert["velocity"]]
    w = [Q(x) for x in cert["angular_velocity"]]
    return [add(v, cross(w, list(r))) for r, _, _, _ in contacts], contacts


# ------------------------------------------------------------ round trip

CORPORA = [(k, flags) for k in ["random", "degenerate", "near", "tangent", "fc-tie"] for flags in [(), ("--outward-normals",)]]
CORPORA += [(k, ("--pyramid", "8")) for k in ["random", "degenerate", "near", "tangent"]]
CORPORA += [("random", ("--pyramid", "3")), ("near", ("--as-double",)), ("random", ("--as-double",))]


def test_every_certificate_on_generated_corpora_is_verified():
    kinds = set()
    for seed, (kind, flags) in enumerate(CORPORA, start=11):
        lines = generate(kind, 150, seed, *flags)
        read_flags = [f for f in flags if f in ("--outward-normals", "--as-double")]
        out = judged(lines, *read_flags)
        reports = verify.verify_lines(lines, out, "--outward-normals" in flags, "--as-double" in flags)
        assert reports == ["ok"] * len(lines), (kind, flags, [r for r in reports if r != "ok"][:3])
        for line in out:
            j = json.loads(line)
            kinds.add((j["certificate"]["kind"], j["force_closure"], j["certificate"].get("missing_sector") is not None))
    # Both verdicts, and both reasons for "not force closure", occur.
    assert kinds == {("internal_forces", True, False), ("rigid_motion", False, True), ("rigid_motion", False, False)}


def rotation(a, b, c, d):
    """The rotation of the quaternion (a, b, c, d), exactly rational."""
    s = Q(a * a + b * b + c * c + d * d)
    return [[(a * a + b * b - c * c - d * d) / s, 2 * (b * c - a * d) / s, 2 * (b * d + a * c) / s],
            [2 * (b * c + a * d) / s, (a * a - b * b + c * c - d * d) / s, 2 * (c * d - a * b) / s],
            [2 * (b * d - a * c) / s, 2 * (c * d + a * b) / s, (a * a - b * b - c * c + d * d) / s]]


def transformed(line, turn, scale):
    g = json.loads(line)
    apply = lambda v, s: [str(s * dot(row, [Q(str(x)) for x in v])) for row in turn]
    for c in g["contacts"]:
        c["position"] = apply(c["position"], scale)
        c["normal"] = apply(c["normal"], 1)
        if c.get("edges"):
            c["edges"] = [apply(e, 1) for e in c["edges"]]
    return json.dumps(g)


def test_rotations_and_huge_and_tiny_scales_keep_verdict_and_certificate():
    base = generate("near", 40, 5) + generate("degenerate", 40, 6) + generate("fc-tie", 30, 7)
    base += generate("random", 30, 8, "--pyramid", "6")
    verdicts = [json.loads(l)["force_closure"] for l in judged(base)]
    for q, scale in [((1, 2, 3, 4), Q(2) ** 300), ((5, -1, 2, 7), Q(2) ** -300), ((3, 1, -1, 2), Q(10) ** 200),
                     ((1, 0, 0, 0), Q(10) ** -200)]:
        lines = [transformed(l, rotation(*q), scale) for l in base]
        out = judged(lines)
        assert [json.loads(l)["force_closure"] for l in out] == verdicts
        assert verify.verify_lines(lines, out) == ["ok"] * len(lines)


def with_redundant_edges(line):
    """Each pyramid contact with more edges spanning the same cone: twice its
    first edge (a repeated direction), the sum of its first two (on a facet
    when they are neighbours, inside otherwise) and the sum of all (inside)."""
    g = json.loads(line)
    for c in g["contacts"]:
        e = [[Q(str(x)) for x in v] for v in c.get("edges") or []]
        if not e:
            continue
        extra = [[2 * x for x in e[0]], add(e[0], e[1]), [sum(v[d] for v in e) for d in range(3)]]
        c["edges"] = [[str(x) for x in v] for v in e + extra]
    return json.dumps(g)


def test_redundant_pyramid_edges_change_neither_verdict_nor_certificate_validity():
    # The same cones with repeated, on-facet and interior edges: the witness
    # check's facets and the certificate's weights (the hull's fan) must
    # leave them out and still find a strictly positive combination.
    base = generate("random", 40, 11, "--pyramid", "4") + generate("near", 30, 12, "--pyramid", "7")
    base += generate("degenerate", 30, 13, "--pyramid", "3")
    lines = [with_redundant_edges(l) for l in base]
    before, after = judged(base), judged(lines)
    assert [json.loads(l)["force_closure"] for l in after] == [json.loads(l)["force_closure"] for l in before]
    assert verify.verify_lines(lines, after) == ["ok"] * len(lines)
    assert sum(json.loads(l)["force_closure"] for l in after) > 30


# ------------------------------------------------------------ tampering

def rejected(line, judged_line):
    return verify.verify_lines([line], [judged_line])[0].startswith("FAIL")


def test_tampered_certificates_are_rejected():
    lines = generate("random", 60, 3) + generate("near", 60, 4) + generate("random", 40, 9, "--pyramid", "5")
    out = judged(lines)
    counts = {"forces": 0, "motion": 0, "weights": 0}
    for line, o in zip(lines, out):
        j = json.loads(o)
        c = j["certificate"]
        t = copy.deepcopy(j)  # the verdict claimed the other way
        t["force_closure"] = not j["force_closure"]
        assert rejected(line, json.dumps(t))
        if c["kind"] == "internal_forces":
            counts["forces"] += 1
            # Doubling one (non-zero) force breaks the balance of forces.
            t = copy.deepcopy(j)
            t["certificate"]["forces"][1] = [str(2 * Q(x)) for x in c["forces"][1]]
            assert rejected(line, json.dumps(t))
            # Negating all keeps the balance but points f.n < 0 (or out of a pyramid).
            t = copy.deepcopy(j)
            t["certificate"]["forces"] = [[str(-Q(x)) for x in f] for f in c["forces"]]
            if not any(c["edge_weights"]):
                assert rejected(line, json.dumps(t))
            for i, w in enumerate(c["edge_weights"]):
                if w:
                    counts["weights"] += 1
                    t = copy.deepcopy(j)  # a zero weight is not positive
                    t["certificate"]["edge_weights"][i][0] = "0"
                    assert rejected(line, json.dumps(t))
                    t = copy.deepcopy(j)  # one weight more: the weights no longer give the force
                    t["certificate"]["edge_weights"][i][-1] = str(Q(w[-1]) + 1)
                    assert rejected(line, json.dumps(t))
        else:
            counts["motion"] += 1
            u, contacts = velocities(line, c)
            # The opposite motion: -u_i is in the dual too only if u_i is 0 or
            # (mu_i = 0 for a circular cone) u_i . n_i = 0; a pointed dual otherwise.
            if any(any(x != 0 for x in ui) and (edges is not None or mu > 0)
                   for ui, (_, _, mu, edges) in zip(u, contacts)):
                t = copy.deepcopy(j)
                t["certificate"]["velocity"] = [str(-Q(x)) for x in c["velocity"]]
                t["certificate"]["angular_velocity"] = [str(-Q(x)) for x in c["angular_velocity"]]
                assert rejected(line, json.dumps(t))
            t = copy.deepcopy(j)  # the zero motion proves nothing
            t["certificate"]["velocity"] = ["0", "0", "0"]
            t["certificate"]["angular_velocity"] = ["0", "0", "0"]
            assert rejected(line, json.dumps(t))
            if c["missing_sector"] is not None:  # blaming another contact: the rotation moves it
                t = copy.deepcopy(j)
                t["certificate"]["missing_sector"] = (c["missing_sector"] + 1) % 3
                assert rejected(line, json.dumps(t))
    assert min(counts.values()) >= 10, counts


# ------------------------------------------------------------ hand-derived

def test_missing_sector_is_a_rotation_about_the_other_two_contacts():
    # Contact 0's normal (-1, 0, 5) leaves the plane z = 0 at tan(delta) = 5 > mu = 1/10:
    # no sector.  The rotation about the line through contacts 1 and 2 moves
    # contact 0 alone, along +-K = +-z, and the cone at contact 0 lies in z >= 0
    # (its axis has z > 0 and it is narrow), so u_0 must point along +z.
    g = {"id": "miss", "mu": "1/10", "contacts": [{"position": [1, 0, 0], "normal": [-1, 0, 5]},
                                                  {"position": [-1, 1, 0], "normal": [1, -1, 0]},
                                                  {"position": [-1, -1, 0], "normal": [1, 1, 0]}]}
    line = json.dumps(g)
    [o] = judged([line])
    j = json.loads(o)
    assert j["force_closure"] is False and j["certificate"]["missing_sector"] == 0
    u, _ = velocities(line, j["certificate"])
    assert u[1] == [0, 0, 0] and u[2] == [0, 0, 0]
    assert u[0][0] == 0 and u[0][1] == 0 and u[0][2] > 0
    assert verify.verify_lines([line], [o]) == ["ok"]


def test_pyramid_tie_rotates_about_the_tie_point():
    # tests/pyramid's exact tie: the wedges' boundaries all run through
    # p = (2, 1, 0) and T = {p}.  Forces along p - r_i are the only balanced
    # ones in the closed wedges, so the rigid motion's in-plane velocities
    # must annihilate them: u_i . (p - r_i) = 0, a rotation about p.  The
    # opened variant is force closure.
    tie = {"id": "tie", "mu": "1", "contacts": [
        {"position": [0, 0, 0], "normal": [1, 0, 0], "edges": [[2, 1, 0], [1, -1, 0], ["3/2", 0, 1], ["3/2", 0, -1]]},
        {"position": [4, 0, 0], "normal": [-3, 2, 0], "edges": [[-2, 1, 0], [-1, 1, 0], [-3, 2, 1], [-3, 2, -1]]},
        {"position": [2, 3, 0], "normal": [-1, -4, 0], "edges": [[0, -1, 0], [-1, -2, 0], [-1, -4, 1], [-1, -4, -1]]}]}
    opened = copy.deepcopy(tie)
    opened["contacts"][2]["edges"][0] = [1, -20, 0]
    opened["id"] = "opened"
    lines = [json.dumps(tie), json.dumps(opened)]
    out = judged(lines)
    t, o = (json.loads(x) for x in out)
    assert t["force_closure"] is False and t["certificate"]["kind"] == "rigid_motion"
    assert t["certificate"]["missing_sector"] is None
    u, contacts = velocities(lines[0], t["certificate"])
    p = [2, 1, 0]
    for ui, (r, _, _, _) in zip(u, contacts):
        assert dot(ui[:2], sub(p, list(r))[:2]) == 0
    assert any(ui[:2] != [0, 0] for ui in u)
    assert o["force_closure"] is True and o["certificate"]["kind"] == "internal_forces"
    assert verify.verify_lines(lines, out) == ["ok", "ok"]


def test_the_issues_near_tie_grasp():
    # Force closure is true there (a double witness strictly inside exists);
    # the certificate must say so in exact rationals.
    g = {"id": "near-40m-9", "mu": "1/3", "contacts": [
        {"position": ["-977/75", "256/75", "0"], "normal": ["1", "-4/15", "1/5"]},
        {"position": ["1/3", "8/5", "0"],
         "normal": ["-13/15", "29999999999999999999999999999999999999997/50000000000000000000000000000000000000000", "0"]},
        {"position": ["-91/15", "52/15", "0"], "normal": ["13/15", "-3/5", "0"]}]}
    line = json.dumps(g)
    [o] = judged([line])
    j = json.loads(o)
    assert j["force_closure"] is True and j["certificate"]["kind"] == "internal_forces"
    assert verify.verify_lines([line], [o]) == ["ok"]


# ------------------------------------------------------------ CLI contract

def test_cli_contract(tmp_path):
    r = run(["judge", "--certificate", "--engine", "float"], "")
    assert r.returncode == 2 and "--certificate needs the exact engine" in r.stderr
    good = generate("random", 2, 1)
    lines = [good[0], "{not json", "", good[1]]
    r = run(["judge", "--certificate", "--critical-mu"], "".join(l + "\n" for l in lines))
    out = [json.loads(l) for l in r.stdout.splitlines()]
    assert len(out) == 4 and "error" in out[1] and "error" in out[2]
    for k in (0, 3):
        assert "critical_mu" in out[k] and out[k]["certificate"]["kind"] in ("internal_forces", "rigid_motion")
    reports = verify.verify_lines(lines, r.stdout.splitlines())
    assert reports[0] == reports[3] == "ok" and reports[1] == reports[2] == "error"
    # The script itself: exit status 0 on the pair, 1 on a tampered or short file.
    (tmp_path / "g.jsonl").write_text("".join(l + "\n" for l in lines))
    (tmp_path / "j.jsonl").write_text(r.stdout)
    script = [sys.executable, str(ROOT / "examples" / "verify_certificate.py"), str(tmp_path / "g.jsonl")]
    assert subprocess.run(script + [str(tmp_path / "j.jsonl")], capture_output=True).returncode == 0
    bad = r.stdout.splitlines()
    j = json.loads(bad[0])
    j["force_closure"] = not j["force_closure"]
    bad[0] = json.dumps(j)
    (tmp_path / "bad.jsonl").write_text("".join(l + "\n" for l in bad))
    assert subprocess.run(script + [str(tmp_path / "bad.jsonl")], capture_output=True).returncode == 1
    (tmp_path / "short.jsonl").write_text("".join(l + "\n" for l in r.stdout.splitlines()[:3]))
    assert subprocess.run(script + [str(tmp_path / "short.jsonl")], capture_output=True).returncode == 1
