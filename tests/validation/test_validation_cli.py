"""`concur validate` and `generate --as-double` as float code's authors use
them (issue: validating real float code, items 1 and 2).  Run by ctest with
CONCUR_CLI set to the program."""

import json
import os
import subprocess
from fractions import Fraction
from pathlib import Path

import pytest

CLI = os.environ["CONCUR_CLI"]


def run(args, stdin=""):
    return subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True, timeout=600)


def lines(text):
    return [json.loads(l) for l in text.splitlines()]


@pytest.fixture
def corpus(tmp_path):
    """Three exact random grasps and their files."""
    g = tmp_path / "g.jsonl"
    r = run(["generate", "--count", "3", "--seed", "4"])
    assert r.returncode == 0, r.stderr
    g.write_text(r.stdout)
    return g, [l["id"] for l in lines(r.stdout)], [l["certified"] for l in lines(r.stdout)]


def verdicts(tmp_path, rows, name="v.jsonl"):
    v = tmp_path / name
    v.write_text("".join(r + "\n" for r in rows))
    return v


# --- item 1: a misspelled verdict key must not pass silently ---

def test_a_misspelled_key_is_reported_with_its_line_and_fails(tmp_path, corpus):
    g, ids, cert = corpus
    v = verdicts(tmp_path, [json.dumps({"id": ids[0], "criterion": cert[0]["criterion"]["verdict"]}),
                            json.dumps({"id": ids[1], "forceClosure": cert[1]["force_closure"],
                                        "exists": cert[1]["exists"]}),
                            json.dumps({"id": ids[2], "exists": cert[2]["exists"]})])
    r = run(["validate", str(g), str(v)])
    assert r.returncode == 1  # the verdicts agree, but a key compared nothing
    assert 'verdicts line 2 (id "%s"): unknown key "forceClosure"' % ids[1] in r.stdout
    assert "no mismatches" not in r.stdout
    j = json.loads(run(["validate", "--json", str(g), str(v)]).stdout)
    assert len(j["unknown_keys"]) == 1 and "forceClosure" in j["unknown_keys"][0]


def test_a_file_with_no_recognised_verdict_is_a_usage_error(tmp_path, corpus):
    g, ids, _ = corpus
    v = verdicts(tmp_path, [json.dumps({"id": i, "forceClosure": True}) for i in ids])
    r = run(["validate", str(g), str(v)])
    assert r.returncode == 2
    assert "has no recognised verdict" in r.stderr and str(v) in r.stderr
    assert r.stdout.count('unknown key "forceClosure"') == 3


def test_null_verdicts_are_listed_and_not_compared(tmp_path, corpus):
    g, ids, cert = corpus
    v = verdicts(tmp_path, [json.dumps({"id": i, "exists": c["exists"], "force_closure": None})
                            for i, c in zip(ids, cert)])
    r = run(["validate", str(g), str(v)])
    assert r.returncode == 0, r.stdout  # every given verdict agrees; nulls are not errors
    assert "null verdicts, not compared (3):" in r.stdout
    assert 'verdicts line 1 (id "%s"): force_closure is null: not compared' % ids[0] in r.stdout
    assert "force_closure:" not in r.stdout  # nothing of it was compared


def test_judge_output_is_a_verdict_file_without_unknown_keys(tmp_path, corpus):
    g, _, _ = corpus
    v = tmp_path / "judged.jsonl"
    v.write_text(run(["judge", str(g)]).stdout)
    r = run(["validate", str(g), str(v)])
    assert r.returncode == 0, r.stdout
    assert "unknown key" not in r.stdout and "no mismatches" in r.stdout


# --- item 2: the corpus float code reads ---

def significant_digits(text):
    mantissa = text.lstrip("-").lower().split("e")[0].replace(".", "")
    return len(mantissa.strip("0")) or 1


@pytest.mark.parametrize("kind", ["random", "degenerate", "near", "tangent"])
def test_generate_as_double_writes_the_roundings_float_code_reads(kind):
    exact = lines(run(["generate", "--kind", kind, "--count", "40", "--seed", "3"]).stdout)
    r = run(["generate", "--kind", kind, "--count", "40", "--seed", "3", "--as-double"])
    assert r.returncode == 0, r.stderr
    raw = r.stdout.splitlines()
    rounded = lines(r.stdout)
    assert len(rounded) == 40
    same = 0
    for text in raw:
        # Every number a JSON number (never a string), with as few significant
        # digits as the shortest decimal of its double (Python's repr).
        tree = json.loads(text, parse_float=str, parse_int=str)
        nums = [tree["mu"]] + [x for c in tree["contacts"]
                               for x in c["position"] + c["normal"] + ([c["mu"]] if "mu" in c else [])]
        for tok in nums:
            assert isinstance(tok, str) and not text.count('"%s"' % tok), tok
            assert significant_digits(tok) == significant_digits(repr(float(tok))), tok
    # An independent rounding (Python's Fraction -> float, correctly rounded)
    # of the exact corpus gives the same numbers, line for line, as long as no
    # grasp was replaced (the ids then still match).
    for e, a in zip(exact, rounded):
        if e["id"] != a["id"]:
            break
        def fl(s):
            return float(Fraction(s))
        assert a["mu"] == fl(e["mu"])
        for ce, ca in zip(e["contacts"], a["contacts"]):
            assert ca["position"] == [fl(x) for x in ce["position"]]
            assert ca["normal"] == [fl(x) for x in ce["normal"]]
            assert ("mu" in ca) == ("mu" in ce) and (("mu" not in ce) or ca["mu"] == fl(ce["mu"]))
        same += 1
    assert same == 40
    # Certified for those binary64 values: judge --as-double agrees on every verdict.
    judged = lines(run(["judge", "--as-double", "-"], r.stdout).stdout)
    for a, j in zip(rounded, judged):
        c = a["certified"]
        assert (c["criterion"]["verdict"], c["exists"], c["force_closure"]) == \
            (j["criterion"]["verdict"], j["exists"], j["force_closure"])


def test_validate_states_its_reading_and_warns_on_values_float_code_never_saw(tmp_path, corpus):
    g, _, _ = corpus
    v = tmp_path / "judged.jsonl"
    v.write_text(run(["judge", str(g)]).stdout)
    r = run(["validate", str(g), str(v)])
    first = r.stdout.splitlines()
    assert first[0] == "grasps read exactly as written (without --as-double)"
    assert first[1].startswith("warning: 3 of 3 grasps hold numbers that are not binary64 values")
    r = run(["validate", "--as-double", str(g), str(v)])
    assert r.stdout.splitlines()[0].startswith("grasps read as the nearest binary64 values (--as-double)")
    assert "warning" not in r.stdout
    # A generate --as-double corpus holds shortest decimals: read exactly
    # they are not the binary64 values certified, and the warning says so;
    # read with --as-double they are.
    d = tmp_path / "d.jsonl"
    d.write_text(run(["generate", "--count", "3", "--seed", "4", "--as-double"]).stdout)
    vd = tmp_path / "vd.jsonl"
    vd.write_text(run(["judge", "--as-double", str(d)]).stdout)
    assert "warning: 3 of 3 grasps" in run(["validate", str(d), str(vd)]).stdout
    r = run(["validate", "--as-double", str(d), str(vd)])
    assert r.returncode == 0 and "warning" not in r.stdout and "no mismatches" in r.stdout
    # Integers and dyadic decimals are binary64 values read exactly: no warning.
    exact_doubles = tmp_path / "e.jsonl"
    exact_doubles.write_text('{"id":"p","mu":0.5,"contacts":[{"position":[0,0,0],"normal":[1,1,0]},'
                             '{"position":[4,0,0],"normal":[-1,1,0]},{"position":[2,4,0],"normal":[0,-1,0]}]}\n')
    ve = tmp_path / "ve.jsonl"
    ve.write_text(run(["judge", str(exact_doubles)]).stdout)
    assert "warning" not in run(["validate", str(exact_doubles), str(ve)]).stdout
    j = json.loads(run(["validate", "--json", str(g), str(v)]).stdout)
    assert j["reading"] == "exact" and j["not_double_grasps"] == 3


# --- item 4: outward normals ---

INWARD = ('{"id":"t","mu":1,"contacts":[{"position":[0,0,0],"normal":[1,1,0]},'
          '{"position":[4,0,0],"normal":[-1,1,0]},{"position":[2,4,0],"normal":[0,-1,0]}]}')
OUTWARD = INWARD.replace("[1,1,0]", "[-1,-1,0]").replace("[-1,1,0]", "[1,-1,0]").replace("[0,-1,0]", "[0,1,0]")


def test_outward_normals_are_judged_as_the_inward_grasp(tmp_path):
    inward = run(["judge", "-"], INWARD + "\n")
    outward = run(["judge", "--outward-normals", "-"], OUTWARD + "\n")
    assert inward.returncode == 0 and outward.returncode == 0
    assert outward.stdout == inward.stdout  # the same grasp, every byte
    # Hand-derived: with mu = 1 the sectors are right angles: at (0,0) the
    # first quadrant, at (4,0) {x <= 4, y >= 0}, at (2,4) {y <= 4 - |x - 2|};
    # they meet in the pentagon (0,0) (4,0) (4,2) (2,4) (0,2), of area
    # 4 * 4 - 2 * 2 = 12.  Read as
    # inward normals, the outward ones turn every sector around: the one at
    # (0,0) lies in y <= 0, the one at (2,4) in y >= 4, so T is empty.
    # Force closure, a statement about internal forces (a linear space),
    # is the same for both: -f lies in -C when f lies in C.
    a, b = lines(inward.stdout)[0], lines(run(["judge", "-"], OUTWARD + "\n").stdout)[0]
    assert a["exists"] is True and a["polygon"]["kind"] == "polygon" and a["polygon"]["area"] == 12.0
    assert b["exists"] is False and b["polygon"]["kind"] == "empty"
    assert a["force_closure"] is True and b["force_closure"] is True
    for fast in ([], ["--fast"]):
        a = run(["draw", "--out", str(tmp_path / "in"), "-"] + fast, INWARD + "\n")
        b = run(["draw", "--outward-normals", "--out", str(tmp_path / "out"), "-"] + fast, OUTWARD + "\n")
        assert a.returncode == 0 and b.returncode == 0
        assert (tmp_path / "in" / "t.svg").read_bytes() == (tmp_path / "out" / "t.svg").read_bytes()


def test_generate_and_validate_with_outward_normals(tmp_path):
    inward = lines(run(["generate", "--kind", "degenerate", "--count", "30", "--seed", "2"]).stdout)
    r = run(["generate", "--kind", "degenerate", "--count", "30", "--seed", "2", "--outward-normals"])
    outward = lines(r.stdout)
    for a, b in zip(inward, outward):
        assert a["certified"] == b["certified"]  # the same grasps, the same judgments
        for ca, cb in zip(a["contacts"], b["contacts"]):
            assert [Fraction(x) for x in cb["normal"]] == [-Fraction(x) for x in ca["normal"]]
    g = tmp_path / "g.jsonl"
    g.write_text(r.stdout)
    v = tmp_path / "v.jsonl"
    v.write_text("".join(json.dumps({"id": l["id"], "exists": l["certified"]["exists"],
                                     "force_closure": l["certified"]["force_closure"]}) + "\n" for l in outward))
    ok = run(["validate", "--outward-normals", str(g), str(v)])
    assert ok.returncode == 0 and "no mismatches" in ok.stdout
    # Read as inward normals, the same file is another grasp set: its
    # polygons differ (force closure does not: reversing every normal keeps it).
    wrong = run(["validate", "--json", str(g), str(v)])
    assert wrong.returncode == 1
    report = json.loads(wrong.stdout)
    assert any(m["verdict"] == "exists" for m in report["mismatches"])
    assert not any(m["verdict"] == "force_closure" for m in report["mismatches"])


# --- item 6: the report for CI ---

TRIANGLE = ('{"id":%s,"mu":1,"contacts":[{"position":[0,0,0],"normal":[1,1,0]},'
            '{"position":[4,0,0],"normal":[-1,1,0]},{"position":[2,4,0],"normal":[0,-1,0]}]}')


def test_fail_on_and_max_list(tmp_path, corpus):
    g, ids, cert = corpus
    # The triangle's apexes lie on other sectors' boundaries: its `exists` is
    # an exact tie.  Generic random grasps' verdicts are gross when wrong.
    g.write_text(g.read_text() + TRIANGLE % '"t"' + "\n")
    v = verdicts(tmp_path, [json.dumps({"id": "t", "exists": False})])
    base = json.loads(run(["validate", "--json", str(g), str(v)]).stdout)
    assert [m["class"] for m in base["mismatches"]] == ["exact_tie"]
    rows = lambda flip: [json.dumps({"id": "t", "exists": False})] + [
        json.dumps({"id": i, "exists": (not c["exists"]) if flip else c["exists"]}) for i, c in zip(ids, cert)]
    only_tie = verdicts(tmp_path, rows(False), "tie.jsonl")
    assert run(["validate", str(g), str(only_tie)]).returncode == 1  # --fail-on exact, the default
    assert run(["validate", "--fail-on", "near", str(g), str(only_tie)]).returncode == 0
    assert run(["validate", "--fail-on", "gross", str(g), str(only_tie)]).returncode == 0
    gross = verdicts(tmp_path, rows(True), "gross.jsonl")
    report = json.loads(run(["validate", "--json", str(g), str(gross)]).stdout)
    assert sorted(m["class"] for m in report["mismatches"]) == ["exact_tie", "gross", "gross", "gross"]
    assert run(["validate", "--fail-on", "gross", str(g), str(gross)]).returncode == 1
    # A missing verdict fails whatever the threshold.
    some = verdicts(tmp_path, rows(False)[:-1], "some.jsonl")
    assert run(["validate", "--fail-on", "gross", str(g), str(some)]).returncode == 1
    text = run(["validate", "--max-list", "1", str(g), str(gross)]).stdout
    assert text.count("  id ") == 1 and "  (+3 more)" in text
    assert "exists: 4 compared, 4 mismatches (exact tie 1, near tie 0, gross 3, fragile 0)" in text
    assert "    compared by class: exact tie 1, near tie 0, gross 3, fragile 0" in text
    # Random grasps' verdicts are far from any change in mu: gross stays gross.
    assert run(["validate", "--fail-on", "fragile", str(g), str(gross)]).returncode == 1
    assert run(["validate", "--fail-on", "tiny", str(g), str(gross)]).returncode == 2


def test_json_ids_are_the_values_as_written(tmp_path):
    g = tmp_path / "g.jsonl"
    g.write_text(TRIANGLE % "1e400" + "\n" + TRIANGLE % '[1, {"a": 2}]' + "\n")
    v = verdicts(tmp_path, ['{"id":1e400,"exists":false}', '{"id":"x","exists":true}'])
    out = run(["validate", "--json", str(g), str(v)]).stdout
    j = json.loads(out, parse_float=str)
    assert j["mismatches"][0]["id"] == "1e400"  # the number as written, not null nor inf
    assert j["missing_ids"] == [[1, {"a": 2}]]
    assert j["unknown_ids"] == ["x"]


def test_a_number_beyond_binary64_is_not_a_double_and_stops_nothing(tmp_path):
    # 1e400 is a valid exact input; it is no binary64 value (the warning
    # counts it), and validate goes on (it used to abort here).
    g = tmp_path / "g.jsonl"
    g.write_text('{"id":"h","mu":1,"contacts":[{"position":[0,0,0],"normal":[1,1,0]},'
                 '{"position":[4,0,0],"normal":[-1,1,1e400]},{"position":[2,4,0],"normal":[0,-1,0]}]}\n')
    v = tmp_path / "v.jsonl"
    v.write_text(run(["judge", str(g)]).stdout)
    r = run(["validate", str(g), str(v)])
    assert r.returncode == 0, r.stderr
    assert "warning: 1 of 1 grasps hold numbers that are not binary64 values" in r.stdout
    assert "no mismatches" in r.stdout


# --- item 3: fragile mismatches, by friction margin ---


def _records(kind, count, seed):
    r = run(["generate", "--kind", kind, "--count", str(count), "--seed", str(seed)])
    assert r.returncode == 0, r.stderr
    return lines(r.stdout), r.stdout


def test_a_friction_nudge_is_fragile_never_gross(tmp_path):
    # Claims are the exact verdicts at mu (1 + 1e-10): where they differ from
    # the verdicts at mu, a breakpoint lies within 1e-10 of mu, so the
    # mismatch is fragile (or a tie), and its margin at most 1e-10.
    recs, text = _records("near", 60, 11)
    nudged = []
    for r in recs:
        r = dict(r)
        r.pop("certified")
        per_contact = any("mu" in c for c in r["contacts"])
        f = Fraction(1) + Fraction(1, 10**10)
        r["mu"] = str(Fraction(r["mu"]) * f)
        if per_contact:
            r["contacts"] = [dict(c, mu=str(Fraction(c["mu"]) * f)) if "mu" in c else c for c in r["contacts"]]
            # contacts without their own mu take the (scaled) grasp mu
        nudged.append(json.dumps(r))
    judged = lines(run(["judge", "--fast"], "\n".join(nudged) + "\n").stdout)
    rows = [json.dumps({"id": j["id"], "exists": j["exists"], "force_closure": j["force_closure"]}) for j in judged]
    g = tmp_path / "g.jsonl"
    g.write_text(text)
    v = verdicts(tmp_path, rows)
    rep = json.loads(run(["validate", str(g), str(v), "--json"]).stdout)
    assert rep["mismatches"], "the nudge changes some verdicts of the near corpus"
    for m in rep["mismatches"]:
        assert m["class"] != "gross", m
        if m["class"] == "fragile":
            assert m["friction_margin"] <= 1.0000001e-10, m
    assert sum(x["mismatches"]["gross"] for x in rep["verdicts"].values()) == 0
    r_gross = run(["validate", str(g), str(v), "--fail-on", "gross"])
    assert r_gross.returncode == 0, r_gross.stdout
    assert run(["validate", str(g), str(v), "--fail-on", "fragile"]).returncode == (
        1 if any(m["class"] == "fragile" for m in rep["mismatches"]) else 0)


def test_friction_margin_is_the_distance_to_mu_star(tmp_path):
    recs, text = _records("random", 20, 12)
    g = tmp_path / "g.jsonl"
    g.write_text(text)
    v = verdicts(tmp_path, [json.dumps({"id": r["id"], "force_closure": not r["certified"]["force_closure"]})
                            for r in recs])
    rep = json.loads(run(["validate", str(g), str(v), "--json"]).stdout)
    stripped = []
    for r in recs:
        r = dict(r)
        r.pop("certified")
        stripped.append(json.dumps(r))
    crit = {c["id"]: c["critical_mu"] for c in lines(run(["judge", "--critical-mu"], "\n".join(stripped) + "\n").stdout)}
    mus = {r["id"]: Fraction(r["mu"]) for r in recs}
    assert len(rep["mismatches"]) == 20
    for m in rep["mismatches"]:
        c = crit[m["id"]]
        assert c["parameter"] == "mu"
        mu_star = c["force_closure"]["approx"]
        expected = abs(float(mus[m["id"]]) - mu_star) / float(mus[m["id"]])
        assert m["friction_margin"] == pytest.approx(expected, rel=1e-9, abs=1e-15), m
        assert m["class"] == ("fragile" if expected < 1e-6 else m["class"])
    # --fragile-margin 0: no margins, no fragile class.
    off = json.loads(run(["validate", str(g), str(v), "--json", "--fragile-margin", "0"]).stdout)
    assert all(m["friction_margin"] is None and m["class"] != "fragile" for m in off["mismatches"])
    text_report = run(["validate", str(g), str(v)]).stdout
    assert "friction margin" in text_report and "fragile" in text_report


# --- item 7: the numpy tutorial runs and its table is the one in the docs ---


def test_tutorial_table_is_current():
    root = Path(__file__).resolve().parents[2]
    import sys
    r = subprocess.run([sys.executable, str(root / "examples" / "float_fc_tutorial.py"), "--cli", CLI, "--markdown"],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    doc = (root / "docs" / "validation.md").read_text()
    assert r.stdout in doc, "docs/validation.md's tutorial table is stale: rerun examples/float_fc_tutorial.py --markdown"
    # The float test never claims force closure where the cone has none (an
    # inscribed pyramid is narrower), and it does miss some.
    rows = [l.split("|") for l in r.stdout.splitlines() if l.startswith("| `")]
    assert all(int(row[5]) == 0 for row in rows) and any(int(row[4]) > 0 for row in rows)


# --- item 6: sector existence and polygon kinds compared too ---


def test_sectors_and_polygon_kinds_are_compared(tmp_path):
    recs, text = _records("tangent", 30, 3)
    g = tmp_path / "g.jsonl"
    g.write_text(text)
    truth = [([s["exists"] for s in r["certified"]["sectors"]], r["certified"]["polygon"]["kind"]) for r in recs]
    same = verdicts(tmp_path, [json.dumps({"id": r["id"], "sectors": s, "polygon_kind": k})
                               for r, (s, k) in zip(recs, truth)], "same.jsonl")
    rep = json.loads(run(["validate", str(g), str(same), "--json"]).stdout)
    assert rep["verdicts"]["sectors"]["compared"] == 90 and rep["verdicts"]["polygon_kind"]["compared"] == 30
    assert rep["mismatches"] == []
    assert run(["validate", str(g), str(same)]).returncode == 0
    # Every first sector flipped; the kind claimed "polygon" everywhere.  The
    # tangent corpus' first contact has the exactly tangent sector: an exact tie.
    flipped = verdicts(tmp_path, [json.dumps({"id": r["id"], "sectors": [not s[0], s[1], s[2]], "polygon_kind": "polygon"})
                                  for r, (s, k) in zip(recs, truth)], "flipped.jsonl")
    rep = json.loads(run(["validate", str(g), str(flipped), "--json"]).stdout)
    sec = [m for m in rep["mismatches"] if m["verdict"] == "sectors[0]"]
    assert len(sec) == 30 and all(m["class"] == "exact_tie" and m["exact"] is False for m in sec)
    kinds = [m for m in rep["mismatches"] if m["verdict"] == "polygon_kind"]
    assert len(kinds) == sum(1 for _, k in truth if k != "polygon")
    assert all(m["claimed"] == "polygon" and m["exact"] != "polygon" for m in kinds)
    assert rep["verdicts"]["polygon_kind"]["confusion"]["exact_empty_claimed_polygon"] == sum(
        1 for _, k in truth if k == "empty")
    txt = run(["validate", str(g), str(flipped)])
    assert txt.returncode == 1 and "sectors: 90 compared (each sector), 30 mismatches" in txt.stdout
    assert "polygon_kind: 30 compared" in txt.stdout and "sectors[0] exact false, claimed true (exact tie)" in txt.stdout
    # Sector mismatches alone are exact ties: --fail-on near lets them pass.
    only_sectors = verdicts(tmp_path, [json.dumps({"id": r["id"], "sectors": [not s[0], s[1], s[2]]})
                                       for r, (s, k) in zip(recs, truth)], "only.jsonl")
    assert run(["validate", "--fail-on", "near", str(g), str(only_sectors)]).returncode == 0
    # Bad values name the key; `concur judge` output's sector objects are not compared.
    bad = verdicts(tmp_path, [json.dumps({"id": recs[0]["id"], "sectors": [True, 1, False]}),
                              json.dumps({"id": recs[1]["id"], "polygon_kind": "square"}),
                              json.dumps({"id": recs[2]["id"], "sectors": []}),
                              json.dumps({"id": recs[3]["id"], "sectors": True})], "bad.jsonl")
    rep = json.loads(run(["validate", str(g), str(bad), "--json"]).stdout)
    assert sum("sectors: expected" in x for x in rep["invalid"]) == 3
    assert any('polygon_kind: expected' in x and '"square"' in x for x in rep["invalid"])
    judged = tmp_path / "judged.jsonl"
    stripped = "".join(json.dumps({k: v for k, v in r.items() if k != "certified"}) + "\n" for r in recs)
    judged.write_text(run(["judge"], stripped).stdout)
    rep = json.loads(run(["validate", str(g), str(judged), "--json"]).stdout)
    assert rep["verdicts"]["sectors"]["compared"] == 0 and rep["verdicts"]["polygon_kind"]["compared"] == 0
