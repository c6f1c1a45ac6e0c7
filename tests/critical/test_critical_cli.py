"""`concur judge --critical-mu`, `concur profile` and `generate --kind fc-tie`
(issue: the certified critical friction coefficient).  Run by ctest with
CONCUR_CLI set to the program."""

import json
import os
import subprocess
from fractions import Fraction
from pathlib import Path

CLI = os.environ["CONCUR_CLI"]
EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "data" / "paper_ellipsoid.jsonl"


def run(args, stdin=""):
    return subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True, timeout=600)


def lines(text):
    return [json.loads(l) for l in text.splitlines()]


def generated(kind, count, seed=3):
    r = run(["generate", "--kind", kind, "--count", str(count), "--seed", str(seed)])
    assert r.returncode == 0, r.stderr
    return r.stdout


def strip_certified(text):
    out = []
    for l in lines(text):
        l.pop("certified")
        out.append(json.dumps(l))
    return "\n".join(out) + "\n"


PROBES = iter(range(10**9))


def with_mu(record, mu):
    """The record with another mu (and a fresh id: ids are unique in a stream)."""
    r = dict(record)
    r["mu"] = f"{mu.numerator}/{mu.denominator}"
    r["id"] = f"{record['id']}~{next(PROBES)}"
    return json.dumps(r)


def sign_at(poly, x):
    return (sum(Fraction(int(c)) * x**k for k, c in enumerate(poly)) > 0) - (
        sum(Fraction(int(c)) * x**k for k, c in enumerate(poly)) < 0)


def compare_u(x, value):
    """sign(x - u*) for a rational x and a critical value's exact description."""
    lo, hi = (Fraction(t) for t in value["u_interval"])
    if x < lo:
        return -1
    if x > hi:
        return 1
    if lo == hi:
        return (x > lo) - (x < lo)
    s = sign_at(value["polynomial"], x)
    if s == 0:
        return 0
    # The one root lies in [lo, x) iff p changes sign there.
    return 1 if sign_at(value["polynomial"], lo) != s else -1


def test_critical_mu_is_additive():
    # Every byte of the plain judgment is kept; the object comes last.
    text = "".join(strip_certified(generated(k, 15)) for k in ("random", "degenerate", "near", "tangent"))
    plain = run(["judge"], text)
    extra = run(["judge", "--critical-mu"], text)
    assert plain.returncode == 0 and extra.returncode == 0, extra.stderr
    for a, b in zip(plain.stdout.splitlines(), extra.stdout.splitlines(), strict=True):
        assert b.startswith(a[:-1] + ',"critical_mu":{'), (a, b)
        c = json.loads(b)["critical_mu"]
        assert c["parameter"] in ("mu", "scale")
        for key in ("force_closure", "polygon"):
            v = c[key]
            assert set(v) == {"infinite", "mu", "approx", "decimal", "u", "polynomial", "u_interval", "events"}
            if not v["infinite"]:
                lo, hi = (Fraction(x) for x in v["u_interval"])
                assert 0 <= lo <= hi
                if v["u"] is not None:
                    assert Fraction(v["u"]) == lo == hi
                if v["mu"] is not None:
                    assert Fraction(v["mu"]) ** 2 == Fraction(v["u"])
                # The double is the nearest to sqrt(u*): within half an ulp of
                # the interval's ends' roots (checked loosely here, exactly in
                # test_critical.cpp).
                assert abs(v["approx"] ** 2 - float(lo)) <= 1e-12 * max(1.0, float(lo)) or hi != lo
                assert v["events"], "a finite critical value has an event"


def test_judge_agrees_at_and_around_mu_star():
    # The strict convention, from the command line: at rational mu* the grasp
    # is not force-closure; 1e-12 above it is, 1e-12 below it is not.
    recs = [json.loads(l) for l in strip_certified(generated("random", 30)).splitlines()]
    recs += [json.loads(l) for l in EXAMPLES.read_text().splitlines()]
    crit = lines(run(["judge", "--critical-mu", "--fast"], "\n".join(map(json.dumps, recs)) + "\n").stdout)
    probes, expect = [], []
    for rec, c in zip(recs, crit, strict=True):
        v = c["critical_mu"]["force_closure"]
        assert c["critical_mu"]["parameter"] == "mu"
        if v["infinite"]:
            probes.append(with_mu(rec, Fraction(10**6)))
            expect.append(False)
            continue
        # approx is the nearest double to mu*: 1e-9 relative away is on
        # either side of it, as the exact description confirms.
        below = Fraction(v["approx"]) * (1 - Fraction(1, 10**9))
        above = Fraction(v["approx"]) * (1 + Fraction(1, 10**9))
        assert compare_u(below**2, v) < 0 < compare_u(above**2, v)
        probes += [with_mu(rec, below), with_mu(rec, above)]
        expect += [False, True]
        if v["mu"] is not None:
            probes.append(with_mu(rec, Fraction(v["mu"])))
            expect.append(False)
    got = [l["force_closure"] for l in lines(run(["judge", "--fast"], "\n".join(probes) + "\n").stdout)]
    assert got == expect


def test_errors_keep_n_lines_and_usage():
    text = strip_certified(generated("random", 2)) + "{bad\n" + '{"id":9,"mu":1,"contacts":[]}\n'
    for args in (["judge", "--critical-mu"], ["profile"]):
        r = run(args, text)
        out = lines(r.stdout)
        assert len(out) == 4 and r.returncode == 1
        assert "error" in out[2] and out[3]["id"] == 9 and "contacts" in out[3]["error"]
    r = run(["judge", "--critical-mu", "--engine", "float"], text)
    assert r.returncode == 2 and "exact engine" in r.stderr
    assert run(["judge", "--critical-mu", "--digits", "0"], text).returncode == 2


def test_digits():
    r = run(["judge", "--critical-mu", "--digits", "40"], EXAMPLES.read_text())
    v = lines(r.stdout)[1]["critical_mu"]["force_closure"]  # (b): sqrt of a rational
    mantissa = v["decimal"].split("e")[0].replace(".", "").lstrip("-")
    assert len(mantissa) == 40
    d = Fraction(v["decimal"])
    u = Fraction(v["u"])
    # |d - sqrt(u)| <= half a unit in the 40th digit: d^2 close to u.
    unit = Fraction(10) ** (int(v["decimal"].split("e")[1]) - 39)
    assert (d - unit) ** 2 < u < (d + unit) ** 2


def test_profile_of_paper_a_shows_the_criterion_flip():
    r = run(["profile", "--digits", "8"], EXAMPLES.read_text())
    assert r.returncode == 0, r.stderr
    p = lines(r.stdout)[0]
    assert p["id"] == "a" and p["parameter"] == "mu"
    pieces, points = p["pieces"], p["breakpoints"]
    assert len(pieces) == len(points) and points[0]["decimal"] == "0"
    crit = [x["verdicts"]["criterion"] for x in pieces]
    fc = [x["verdicts"]["force_closure"] for x in pieces]
    # Erratum 5: TRUE -> FALSE while force closure stays TRUE.
    assert any(a and not b and f and g for a, b, f, g in zip(crit, crit[1:], fc, fc[1:]))
    # Force closure: once false -> true, at the judged mu*.
    assert fc == sorted(fc) and fc[-1]
    first = fc.index(True)
    mu_star = lines(run(["judge", "--critical-mu", "--digits", "8"], EXAMPLES.read_text()).stdout)[0]
    assert points[first]["decimal"] == mu_star["critical_mu"]["force_closure"]["decimal"]
    # Each piece's sample lies between its breakpoints and its verdicts are
    # the judge's at that sample.
    recs = []
    for k, piece in enumerate(pieces):
        s = Fraction(piece["sample"])
        assert compare_u(s * s, points[k]) > 0
        if piece["to"] is not None:
            assert compare_u(s * s, points[piece["to"]]) < 0
        rec = json.loads(EXAMPLES.read_text().splitlines()[0])
        recs.append(with_mu(rec, s))
    judged = lines(run(["judge", "--fast"], "\n".join(recs) + "\n").stdout)
    for piece, j in zip(pieces, judged, strict=True):
        assert j["criterion"]["verdict"] == piece["verdicts"]["criterion"]
        assert j["polygon"]["kind"] == piece["verdicts"]["polygon_kind"]
        assert j["force_closure"] == piece["verdicts"]["force_closure"]


def test_fc_tie_corpus_is_certified_ties(tmp_path):
    text = generated("fc-tie", 60, seed=5)
    recs = lines(text)
    assert all(not r["certified"]["force_closure"] for r in recs)
    probes = []
    for r in recs:
        r = dict(r)
        r.pop("certified")
        mu = Fraction(r["mu"])
        probes += [with_mu(r, mu * (1 - Fraction(1, 10**12))), with_mu(r, mu), with_mu(r, mu * (1 + Fraction(1, 10**12)))]
    got = [l["force_closure"] for l in lines(run(["judge", "--fast"], "\n".join(probes) + "\n").stdout)]
    assert got == [False, False, True] * len(recs)
    # mu is the critical value itself, exactly.
    crit = lines(run(["judge", "--critical-mu"], strip_certified(text)).stdout)
    assert all(c["critical_mu"]["force_closure"]["mu"] == r["mu"] for c, r in zip(crit, recs))
    # validate classes a float test's "true" at mu* (closed cones) as an exact tie.
    g = tmp_path / "g.jsonl"
    g.write_text(text)
    v = tmp_path / "v.jsonl"
    v.write_text("".join(json.dumps({"id": r["id"], "force_closure": True}) + "\n" for r in recs))
    rep = json.loads(run(["validate", str(g), str(v), "--json"]).stdout)
    assert rep["verdicts"]["force_closure"]["mismatches"] == {"exact_tie": 60, "near_tie": 0, "gross": 0, "fragile": 0}


def test_docs_profile_figure_is_current():
    root = Path(__file__).resolve().parents[2]
    prof = run(["profile", "--digits", "8"], EXAMPLES.read_text().splitlines()[0] + "\n")
    drawn = subprocess.run(["python3", str(root / "scripts" / "profile_figure.py")], input=prof.stdout,
                           capture_output=True, text=True, check=True).stdout
    assert drawn == (root / "docs" / "img" / "profile-a.svg").read_text(), \
        "docs/img/profile-a.svg is stale: redraw it (scripts/profile_figure.py)"


def test_widely_mixed_magnitudes_are_a_clear_bounded_error():
    # 1e-400 beside 1e400: the concurrency polynomial would need ~100,000-bit
    # coefficients (seconds and hundreds of MB a line); critical_mu stops with
    # a message naming the limit, the judgment's fields stand, N lines out.
    root = Path(__file__).resolve().parents[2]
    hostile = (root / "tests" / "data" / "critical_hostile.jsonl").read_text()
    good = strip_certified(generated("random", 1))
    r = run(["judge", "--critical-mu"], hostile + good)
    out = lines(r.stdout)
    assert r.returncode == 1 and len(out) == 2  # a line not fully computed: exit status 1
    assert "error" not in out[0] and "force_closure" in out[0]
    err = out[0]["critical_mu"]["error"]
    assert err.startswith("critical_mu: the concurrency polynomial has coefficients of ") and "limit of 16384" in err
    assert out[1]["critical_mu"]["force_closure"]["events"]
    plain = lines(run(["judge"], hostile).stdout)[0]
    assert {k: v for k, v in out[0].items() if k != "critical_mu"} == plain
    p = run(["profile"], hostile + good)
    pl = lines(p.stdout)
    assert p.returncode == 1 and "limit of 16384" in pl[0]["error"] and "breakpoints" in pl[1]
