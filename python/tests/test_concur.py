"""pytest suite of the Python module (run by ctest with PYTHONPATH=build/python)."""

import json
import os
import re
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import concur

ROOT = Path(__file__).resolve().parents[2]
PAPER = [json.loads(l) for l in (ROOT / "examples/data/paper_ellipsoid.jsonl").read_text().splitlines()]


def planar(x, y, nx, ny, mu=None):
    c = {"position": [x, y, 0], "normal": [nx, ny, 0]}
    if mu is not None:
        c["mu"] = mu
    return c


def test_paper_configurations_follow_the_errata():
    a, b, c = (concur.judge(g) for g in PAPER)
    # (a): every normal in the plane, psi = alpha = 20 deg; criterion FALSE at
    # Step 4, yet the polygon is a bounded quadrilateral (docs/design.md errata 2, 3).
    assert [s["exists"] for s in a["sectors"]] == [True] * 3
    assert all(abs(s["half_angle_deg"] - 20) < 1e-9 for s in a["sectors"])
    assert a["criterion"]["verdict"] is False and a["criterion"]["failed_step"] == 4
    assert a["polygon"]["kind"] == "polygon" and a["polygon"]["bounded"]
    assert len(a["polygon"]["vertices"]) == 4
    assert a["exists"] is True and a["cross_check"]["agree"] is False
    # (b): all three delta exceed 20 deg; (c): none exists either.
    for r in (b, c):
        assert all(not s["exists"] and s["delta_deg"] > 20 for s in r["sectors"])
        assert r["criterion"]["failed_step"] == 1 and r["polygon"]["kind"] == "empty"
    assert [r["id"] for r in (a, b, c)] == ["a", "b", "c"]


def test_exact_degenerate_case_with_fractions_and_strings():
    # mu = 1/2 at C1, C2, 3/4 at C3: every point of every P_ij lies exactly on
    # the boundary of S_k; the polygon is the contact triangle, area 12.
    g = {"id": 7, "mu": Fraction(1, 2),
         "contacts": [planar(0, 0, 2, 1), planar(6, 0, -2, 1), planar(3, 4, 0, -1, mu="3/4")]}
    r = concur.judge(g)
    assert [p["boundary"] for p in r["criterion"]["permutations"]] == [3, 3, 3]
    assert r["criterion"]["verdict"] is True
    assert abs(r["polygon"]["area"] - 12) < 1e-12
    # The tangent case: plane z = 0, normal (4, 0, 3), mu = 3/4.
    t = concur.judge({"id": 1, "mu": "3/4", "contacts": [
        {"position": [0, 0, 0], "normal": [4, 0, 3]}, planar(1, 0, -1, 0), planar(0, 1, 0, -1)]})
    assert t["sectors"][0]["tangent"] is True and t["force_closure"] is False


def test_floats_are_taken_as_their_exact_binary_values():
    # mu = 0.75 is exact in binary: tangent.  The float 0.1 is not 1/10, and
    # the string "0.1" is.
    base = [{"position": [0, 0, 0], "normal": [4, 0, 3]}, planar(1, 0, -1, 0), planar(0, 1, 0, -1)]
    assert concur.judge({"id": 0, "mu": 0.75, "contacts": base})["sectors"][0]["tangent"]
    # 0.3 as a float is slightly below 3/10; as a string it is exactly 3/10.
    base2 = [{"position": [0, 0, 0], "normal": [10, 0, 3]}, planar(1, 0, -1, 0), planar(0, 1, 0, -1)]
    assert concur.judge({"id": 0, "mu": "0.3", "contacts": base2})["sectors"][0]["tangent"]
    assert not concur.judge({"id": 0, "mu": 0.3, "contacts": base2})["sectors"][0]["tangent"]


def test_errors_raise_value_error_with_the_field():
    g = {"id": 1, "mu": 1, "contacts": [planar(0, 0, 1, 1), planar(4, 0, 0, 0), planar(2, 4, 0, -1)]}
    with pytest.raises(ValueError, match=r"contacts\[1\]\.normal: inward normal must be non-zero"):
        concur.judge(g)
    with pytest.raises(ValueError, match="mu: missing"):
        concur.judge({"contacts": []})
    with pytest.raises(ValueError, match="mu: not a number"):
        concur.judge({"id": 1, "mu": "x", "contacts": g["contacts"]})
    with pytest.raises(ValueError, match=r"contacts\[0\]\.position\[2\]: value must be finite"):
        concur.judge({"id": 1, "mu": 1, "contacts": [planar(0, 0, 1, 1) | {"position": [0, 0, float("nan")]},
                                                      planar(4, 0, -1, 1), planar(2, 4, 0, -1)]})


def random_arrays(seed, n):
    rng = np.random.default_rng(seed)
    pos = rng.integers(-4, 5, size=(n, 3, 3)).astype(np.float64) / 2
    pos[:, :, 2] = rng.integers(-1, 2, size=(n, 3)) / 4
    centroid = pos.mean(axis=1, keepdims=True)
    normals = centroid - pos + rng.integers(-2, 3, size=(n, 3, 3)) / 4
    mu = rng.integers(2, 12, size=n) / 8
    return pos, normals, mu


def test_batch_agrees_with_single_on_seeded_random_arrays():
    pos, normals, mu = random_arrays(2026, 300)
    b = concur.judge_batch(pos, normals, mu)
    judged = 0
    for r in range(len(mu)):
        g = {"id": r, "mu": float(mu[r]),
             "contacts": [{"position": list(map(float, pos[r, i])), "normal": list(map(float, normals[r, i]))}
                          for i in range(3)]}
        try:
            s = concur.judge(g)
        except ValueError as e:
            assert not b["ok"][r] and str(e) in b["error"][r]
            continue
        judged += 1
        assert b["ok"][r] and b["error"][r] is None
        assert list(b["sector_exists"][r]) == [x["exists"] for x in s["sectors"]]
        assert b["criterion"][r] == s["criterion"]["verdict"]
        assert b["exists"][r] == s["exists"]
        assert concur.KIND_NAMES[int(b["polygon_kind"][r])] == s["polygon"]["kind"]
        assert concur.KIND_NAMES[int(b["equilibrium_kind"][r])] == s["equilibrium_polygon"]["kind"]
        assert b["force_closure"][r] == s["force_closure"]
    assert judged > 250
    assert b["criterion"].any() and b["force_closure"].any() and not b["force_closure"].all()


def test_batch_reports_bad_rows_and_goes_on():
    pos, normals, mu = random_arrays(1, 4)
    normals[1] = 0  # zero normals
    pos[2, 1] = pos[2, 0]  # coincident contacts
    b = concur.judge_batch(pos, normals, 0.5)
    assert list(b["ok"]) == [True, False, False, True]
    assert "row 1: contacts[0].normal" in b["error"][1]
    assert "row 2: contacts: positions" in b["error"][2]
    with pytest.raises(ValueError, match="positions: expected shape"):
        concur.judge_batch(np.zeros((2, 3)), np.zeros((2, 3, 3)), 1.0)


def test_docstring_matches_the_cli_contract():
    # The output keys documented in docs/cli.md are the keys judge returns, and
    # the docstring names each of them.
    block = re.search(r"### Output\n\n```\n(.*?)```", (ROOT / "docs/cli.md").read_text(), re.S).group(1)
    documented, depth = [], 0
    for m in re.finditer(r'"(\w+)":|[\[{]|[\]}]', block):  # the keys at the top level
        tok = m.group(0)
        if tok in "[{":
            depth += 1
        elif tok in "]}":
            depth -= 1
        elif depth == 1:
            documented.append(m.group(1))
    r = concur.judge(PAPER[0])
    assert list(r.keys()) == documented
    for key in documented:
        assert f"``{key}``" in concur.judge.__doc__, key


def test_judge_line_is_the_cli():
    line = (ROOT / "tests/data/mixed.jsonl").read_text().splitlines()[0]
    out = json.loads(concur.judge_line(line))
    assert out["id"] == 1 and out["criterion"]["verdict"] is True
    assert "error" in json.loads(concur.judge_line("not json"))


def test_draw_is_the_cli_picture():
    # The same bytes as `concur draw` writes for configuration (a).
    committed = (ROOT / "docs/img/a.svg").read_text()
    assert concur.draw(PAPER[0]) == committed
    import xml.etree.ElementTree as ET

    root = ET.fromstring(concur.draw(PAPER[1], name="b & c"))
    title = "".join(next(e for e in root.iter() if e.get("class") == "title").itertext())
    assert title.startswith("b & c: the concurrent polygon does not exist")
    with pytest.raises(ValueError, match=r"contacts\[0\]\.normal"):
        concur.draw({"id": 1, "mu": 1, "contacts": [planar(0, 0, 0, 0), planar(1, 0, 0, 1), planar(0, 1, 1, 0)]})


def test_every_cli_flag_is_documented():
    import subprocess

    cli = os.environ["CONCUR_CLI"]
    doc = (ROOT / "docs/cli.md").read_text()
    for sub in ("judge", "profile", "draw", "generate", "validate"):
        helptext = subprocess.run([cli, sub, "--help"], capture_output=True, text=True, check=True).stdout
        flags = set(re.findall(r"--[a-z][a-z0-9-]*", helptext)) - {"--help"}
        assert flags, sub
        heading = next(l for l in doc.splitlines() if l.startswith(f"## `concur {sub}"))
        for flag in flags:
            assert flag in heading, (sub, flag)


def test_outward_normals_are_the_negated_inward_ones():
    inward = {"id": "t", "mu": 1, "contacts": [
        {"position": [0, 0, 0], "normal": [1, 1, 0]},
        {"position": [4, 0, 0], "normal": [-1, 1, 0]},
        {"position": [2, 4, 0], "normal": [0, -1, 0]}]}
    outward = json.loads(json.dumps(inward))
    for c in outward["contacts"]:
        c["normal"] = [-x for x in c["normal"]]
    assert concur.judge(outward, outward_normals=True) == concur.judge(inward)
    # The sectors turn around (T empty); force closure does not change.
    assert concur.judge(inward)["exists"] and not concur.judge(outward)["exists"]
    assert concur.draw(outward, outward_normals=True) == concur.draw(inward)
    line = json.dumps(outward)
    assert concur.judge_line(line, outward_normals=True) == concur.judge_line(json.dumps(inward))
    pos = np.array([[c["position"] for c in inward["contacts"]]], dtype=float)
    nor = np.array([[c["normal"] for c in inward["contacts"]]], dtype=float)
    a = concur.judge_batch(pos, nor, 1.0)
    b = concur.judge_batch(pos, -nor, 1.0, outward_normals=True)
    for key in ("exists", "criterion", "force_closure", "polygon_kind"):
        assert (a[key] == b[key]).all(), key
    assert a["exists"][0] and not concur.judge_batch(pos, -nor, 1.0)["exists"][0]


def test_one_version_everywhere():
    import subprocess

    cmake = (ROOT / "CMakeLists.txt").read_text()
    version = re.search(r"project\(concur VERSION ([0-9.]+)", cmake).group(1)
    assert concur.__version__ == version
    cli = subprocess.run([os.environ["CONCUR_CLI"], "--version"], capture_output=True, text=True, check=True)
    assert cli.stdout.strip() == "concur " + version


def test_pyramid_contacts_from_python():
    # The pyramid model through the dict: the wedge of hand-derived edges
    # (docs/pyramids.md), the same as the CLI's line, and errors naming the field.
    g = {"id": "pyr", "mu": "1/2", "contacts": [
        {"position": [0, 0, 0], "normal": [1, 1, 0], "edges": [[2, 2, 1], [2, 2, -1], [3, 1, 0], [1, 3, 0]]},
        {"position": [4, 0, 0], "normal": [-1, 1, 0]},
        {"position": [2, 3, 0], "normal": [0, -1, 0]}]}
    r = concur.judge(g)
    assert r["sectors"][0]["model"] == "pyramid"
    assert r["sectors"][0]["boundary"] == [["3", "1", "0"], ["1", "3", "0"]]
    assert json.loads(concur.judge_line(json.dumps(g))) == r
    flipped = json.loads(json.dumps(g))
    for c in flipped["contacts"]:
        c["normal"] = [-x for x in c["normal"]]
        if "edges" in c:
            c["edges"] = [[-x for x in e] for e in c["edges"]]
    assert concur.judge(flipped, outward_normals=True) == r
    g["contacts"][0]["edges"] = [[2, 2, 1], [2, 2, -1]]
    with pytest.raises(ValueError, match=r"contacts\[0\]\.edges: a pyramid needs 3 to 64 edges, got 2"):
        concur.judge(g)
    g["contacts"][0]["edges"] = "abc"
    with pytest.raises(ValueError, match=r"contacts\[0\]\.edges: expected a sequence"):
        concur.judge(g)


def test_judge_file_range_is_the_clis_stream_without_the_id_check(tmp_path):
    import subprocess
    lines = [json.dumps({"id": f"g{k % 3}", "mu": 0.5, "contacts": [
        {"position": [0, 0, 0], "normal": [1, 1, 0]}, {"position": [4, 0, 0], "normal": [-1, 1, 0]},
        {"position": [2, 3, k % 5 - 2], "normal": [0, -1, 0]}]}) for k in range(7)] + ["nope", '{"mu": 1}']
    src = tmp_path / "in.jsonl"
    src.write_text("\n".join(lines) + "\n")
    data = src.read_bytes()
    # A range starting at the third line, to the end.
    start = sum(len(l) + 1 for l in lines[:2])
    n, failed, hashes = concur.judge_file_range(src, start, len(data), tmp_path / "out.jsonl", fast=True)
    assert n == len(lines) - 2 and failed == 2
    cli = subprocess.run([os.environ["CONCUR_CLI"], "judge", "--fast", "--allow-duplicate-ids"],
                         input="\n".join(lines[2:]) + "\n", capture_output=True, text=True).stdout
    assert (tmp_path / "out.jsonl").read_text() == cli
    # Hashes: equal ids equal, a line without a readable id 0.
    assert hashes.dtype == np.uint64 and len(hashes) == n
    assert hashes[0] == hashes[3] and hashes[0] != hashes[1] and hashes[-1] == 0 and hashes[-2] == 0
    with pytest.raises(TypeError, match="start: expected an int"):
        concur.judge_file_range(src, 0.0, 10, tmp_path / "x")
    with pytest.raises(TypeError, match="input: expected a path"):
        concur.judge_file_range(3, 0, 10, tmp_path / "x")
    with pytest.raises(ValueError, match="input: cannot open"):
        concur.judge_file_range(tmp_path / "missing", 0, 10, tmp_path / "x")


def test_judge_batch_areas_forces_and_tie_levels_match_judge():
    # Row 0: the triangle with normals towards the inside (force-closure, a
    # polygon); row 1: contact 1's normal (4, 0, 3) against the plane z = 0
    # at mu = 3/4 (tan delta = 3/4): its sector is exactly tangent, an exact
    # tie for every verdict; row 2: a bad row.
    pos = np.array([[[0, 0, 0], [4, 0, 0], [2, 3, 0]]] * 3, float)
    nor = np.array([[[1, 1, 0], [-1, 1, 0], [0, -1, 0]], [[4, 0, 3], [-1, 1, 0], [0, -1, 0]],
                    [[0, 0, 0], [-1, 1, 0], [0, -1, 0]]], float)
    mu = np.array([0.5, 0.75, 0.5])
    b = concur.judge_batch(pos, nor, mu)
    assert list(b["ok"]) == [True, True, False]
    for r in range(2):
        g = {"id": r, "mu": mu[r], "contacts": [{"position": list(pos[r, i]), "normal": list(nor[r, i])} for i in range(3)]}
        j = concur.judge(g)
        if j["polygon"]["area"] is None:
            assert np.isnan(b["area"][r])
        else:
            assert b["area"][r] == j["polygon"]["area"]
        if j["internal_force"] is None:
            assert np.isnan(b["forces"][r]).all()
        else:
            assert b["forces"][r].tolist() == j["internal_force"]["forces"]
    assert b["forces"].shape == (3, 3, 3) and np.isnan(b["forces"][2]).all() and np.isnan(b["area"][2])
    assert b["force_closure"][0] and np.abs(b["forces"][0]).max() > 0
    assert [b["tie_criterion"][1], b["tie_polygon"][1], b["tie_force_closure"][1]] == [2, 2, 2]
    assert [b["tie_criterion"][0], b["tie_polygon"][0], b["tie_force_closure"][0]] == [0, 0, 0]
    assert b["tie_force_closure"][2] == -1 and concur.TIE_NAMES[2] == "exact"
    # The fast path gives the same arrays.
    f = concur.judge_batch(pos, nor, mu, fast=True)
    for k in ("tie_criterion", "tie_polygon", "tie_force_closure", "force_closure"):
        assert (f[k] == b[k]).all()
    assert np.allclose(f["area"][:2], b["area"][:2], equal_nan=True)


def test_judge_batch_critical_mu_is_critical_mu_batchs():
    rng = np.random.default_rng(5)
    n = 40
    pos = rng.integers(-4, 5, size=(n, 3, 3)).astype(float)
    nor = -pos + rng.integers(-1, 2, size=(n, 3, 3))
    mu = rng.integers(1, 8, size=n) / 4
    b = concur.judge_batch(pos, nor, mu, critical=True)
    c = concur.critical_mu_batch(pos, nor, mu)
    assert (b["ok"] == c["ok"]).all() and b["ok"].sum() > 20
    ok = b["ok"]
    assert (b["critical_mu"][ok] == c["force_closure"][ok]).all()
    assert np.isnan(b["critical_mu"][~ok]).all()
    # The verdict and mu* agree: force-closure exactly when mu > mu* (at mu* itself not).
    fin = ok & np.isfinite(b["critical_mu"])
    assert ((b["force_closure"][fin]) <= (mu[fin] >= b["critical_mu"][fin])).all()
    assert "critical_mu" not in concur.judge_batch(pos, nor, mu)
