"""Printed sector angles (delta_deg, half_angle_deg, a pyramid's
cone_half_angle_deg) against a second computation from the definitions
(docs/cli.md, docs/math.md 8c), nothing from concur: exact rationals
(fractions) for what decides 0 and 90, mpmath at 200 digits for the rest.

  delta = asin(|n.K| / (|n| |K|)), K = (r2 - r1) x (r3 - r1);
  psi   = acos(cos(atan mu) / cos delta), cos delta = |n x K| / (|n| |K|);
  a pyramid's wedge between the printed exact boundaries a, b:
          half = acos(a.b / (|a| |b|)) / 2.

Each printed angle must be a faithful rounding of the value: one of the
two doubles around it, the value itself when it is a double (0 exactly when
n.K = 0, 90 when n x K = 0, 45 for the hand-made cases below); a decimal
string, for an angle below binary64's normal range, within one unit of its
17th digit.

Run by ctest with CONCUR_CLI set to the program."""

import json
import math
import os
import subprocess
from fractions import Fraction

import mpmath
from mpmath import mpf

from test_irrational import cross, dot, sub  # vector helpers, over fractions here

CLI = os.environ["CONCUR_CLI"]
mpmath.mp.dps = 200


def frac(x):
    if isinstance(x, str):
        return Fraction(x)
    return Fraction(x)  # a JSON double, exactly


def m(q):
    return mpf(q.numerator) / mpf(q.denominator)


def degrees(x):
    return x * 180 / mpmath.pi


def faithful(printed, x):
    """printed is a faithful rounding of the real x >= 0 (an mpf, or an exact
    0 / 90 given as a Fraction)."""
    if isinstance(printed, str):
        d = mpf(printed)
        return 0 < x < mpf(2) ** -1022 and abs(d - x) <= abs(x) * mpf(10) ** -16
    if isinstance(x, Fraction):
        return Fraction(printed) == x
    if printed == 0.0 and 0 < x < mpf(2) ** -1022:
        return False  # below binary64's normal range the decimal is printed
    return mpf(math.nextafter(printed, -math.inf)) < x < mpf(math.nextafter(printed, math.inf))


def exact_angles(rec):
    """[(delta, psi or None)] per contact from the definitions."""
    cs = rec["contacts"]
    r = [[frac(v) for v in c["position"]] for c in cs]
    n = [[frac(v) for v in c["normal"]] for c in cs]
    mus = [frac(c.get("mu", rec.get("mu"))) for c in cs]
    k = cross(sub(r[1], r[0]), sub(r[2], r[0]))
    out = []
    for i in range(3):
        c, perp = dot(n[i], k), dot(cross(n[i], k), cross(n[i], k))
        nk = mpmath.sqrt(m(dot(n[i], n[i]))) * mpmath.sqrt(m(dot(k, k)))
        if c == 0:
            delta = Fraction(0)
        elif perp == 0:
            delta = Fraction(90)
        else:
            delta = degrees(mpmath.asin(abs(m(c)) / nk))
        psi = None
        if perp != 0:
            cos_delta = mpmath.sqrt(m(perp)) / nk
            cos_psi = mpmath.cos(mpmath.atan(m(mus[i]))) / cos_delta
            if cos_psi < 1:
                psi = degrees(mpmath.acos(cos_psi))
        out.append((delta, psi))
    return out


def check(gen, flags, pyramid=False):
    """Judge gen's lines with flags; check every printed angle.  Returns the
    number checked."""
    out = subprocess.run([CLI, "judge", *flags], input=gen, capture_output=True, text=True).stdout.splitlines()
    lines = gen.splitlines()
    assert len(out) == len(lines)
    checked = 0
    for line, o in zip(lines, out):
        rec, j = json.loads(line), json.loads(o)
        assert "error" not in j, (rec["id"], j)
        for s, (delta, psi) in zip(j["sectors"], exact_angles(rec)):
            assert faithful(s["delta_deg"], delta), (rec["id"], s["delta_deg"], mpmath.nstr(delta, 25))
            checked += 1
            if pyramid:
                cone = s["cone_half_angle_deg"]
                assert (cone is None) == (psi is None), (rec["id"], cone)
                if cone is not None:
                    assert faithful(cone, psi), (rec["id"], cone, mpmath.nstr(psi, 25))
                    checked += 1
                if s["boundary"] is not None:
                    a, b = ([m(Fraction(x)) for x in v] for v in s["boundary"])
                    half = degrees(mpmath.acos(dot(a, b) / mpmath.sqrt(dot(a, a) * dot(b, b)))) / 2
                    assert faithful(s["half_angle_deg"], half), (rec["id"], s["half_angle_deg"], mpmath.nstr(half, 25))
                    checked += 1
                continue
            assert (s["half_angle_deg"] is None) == (not s["exists"]), rec["id"]
            if s["exists"]:
                assert psi is not None, rec["id"]
                assert faithful(s["half_angle_deg"], psi), (rec["id"], s["half_angle_deg"], mpmath.nstr(psi, 25))
                checked += 1
    return checked


def generate(*args):
    return subprocess.run([CLI, "generate", *args], capture_output=True, text=True, check=True).stdout


def test_generated_angles_are_faithful_in_every_mode():
    checked = 0
    for kind in ("random", "degenerate", "near", "tangent", "fc-tie"):
        gen = generate("--kind", kind, "--count", "80", "--seed", "5")
        for flags in ((), ("--fast",)):
            checked += check(gen, flags)
        if kind == "fc-tie":
            continue  # mu* is irrational: no binary64 form
        # Binary64 inputs: the angles straight from the doubles (the lazy setup).
        gen = generate("--kind", kind, "--count", "80", "--seed", "6", "--as-double")
        for flags in (("--as-double",), ("--as-double", "--fast")):
            checked += check(gen, flags)
    assert checked > 4000, checked


def test_pyramid_angles_are_faithful():
    checked = 0
    for m_edges in ("3", "4", "7"):
        for kind in ("random", "near"):
            gen = generate("--kind", kind, "--count", "60", "--seed", "7", "--pyramid", m_edges)
            checked += check(gen, (), pyramid=True)
    assert checked > 1000, checked


def grasp(normals, mu="1", positions=(("0", "0", "0"), ("4", "0", "0"), ("0", "3", "0"))):
    return json.dumps({"id": "g", "mu": mu,
                       "contacts": [{"position": list(p), "normal": list(n)} for p, n in zip(positions, normals)]})


def judge_one(line, *flags):
    return json.loads(subprocess.run([CLI, "judge", *flags], input=line + "\n", capture_output=True, text=True).stdout)


def test_hand_derived_angles():
    # Normals in the plane z = 0 and mu = 1: delta 0, psi = alpha = 45 exactly.
    j = judge_one(grasp([("1", "1", "0"), ("-1", "0", "0"), ("0", "-1", "0")]))
    assert [s["delta_deg"] for s in j["sectors"]] == [0.0, 0.0, 0.0]
    assert [s["half_angle_deg"] for s in j["sectors"]] == [45.0, 45.0, 45.0]
    # (1, 0, 1): delta = 45 exactly; mu = 3: cos psi = sqrt(2) / sqrt(10), psi = atan 2.
    # Along K: delta = 90, no sector.
    line = grasp([("1", "0", "1"), ("0", "0", "1"), ("-1", "-1", "0")], mu="3")
    for flags in ((), ("--fast",), ("--as-double",)):
        j = judge_one(line, *flags)
        s = j["sectors"]
        assert s[0]["delta_deg"] == 45.0 and s[1]["delta_deg"] == 90.0 and s[2]["delta_deg"] == 0.0
        assert faithful(s[0]["half_angle_deg"], degrees(mpmath.atan(2)))
        assert s[1]["half_angle_deg"] is None
        assert faithful(s[2]["half_angle_deg"], degrees(mpmath.atan(3)))
    # Positions scaled by 2^300 and 10^-200 change no angle.
    for f in (Fraction(2) ** 300, Fraction(1, 10 ** 200)):
        pos = [tuple(str(Fraction(x) * f) for x in p) for p in (("0", "0", "0"), ("4", "0", "0"), ("0", "3", "0"))]
        assert judge_one(grasp([("1", "0", "1"), ("0", "0", "1"), ("-1", "-1", "0")], mu="3", positions=pos))[
            "sectors"] == j["sectors"]


def test_angles_below_the_normal_range_print_their_decimal():
    # Normals 10^-320 and 10^-400 (relatively) out of the plane: delta about
    # 5.7e-319 (a subnormal) and 5.7e-399 (below every double), printed as
    # decimals; the sector's psi stays a number.
    line = grasp([("1", "0", "1e-320"), ("-1", "0", "1e-400"), ("0", "-1", "0")])
    for flags in ((), ("--fast",)):
        j = judge_one(line, *flags)
        rec = json.loads(line)
        for s, (delta, psi) in zip(j["sectors"][:2], exact_angles(rec)[:2]):
            assert isinstance(s["delta_deg"], str), s
            assert faithful(s["delta_deg"], delta), (s["delta_deg"], mpmath.nstr(delta, 20))
            assert faithful(s["half_angle_deg"], psi)
        assert j["sectors"][2]["delta_deg"] == 0.0
