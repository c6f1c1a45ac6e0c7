"""concur.critical_mu, profile, critical_mu_batch and
probability_force_closure (issue: the certified critical friction
coefficient, items 3 and 4)."""

import json
import math
import os
import subprocess
from fractions import Fraction

import numpy as np
import pytest

import concur


def tilted(t1, t2, t3, mu=1):
    """Normals towards the origin, inside the triangle (5,0), (-3,4), (-3,-4),
    tilted out of the plane by tan t_i: mu* = max t_i (docs/critical-friction.md)."""
    return {"id": "tilted", "mu": mu, "contacts": [
        {"position": [5, 0, 0], "normal": [-5, 0, 5 * t1]},
        {"position": [-3, 4, 0], "normal": [3, -4, 5 * t2]},
        {"position": [-3, -4, 0], "normal": [3, 4, 5 * t3]}]}


def test_critical_mu_closed_form():
    c = concur.critical_mu(tilted(Fraction(1, 3), Fraction(1, 2), Fraction(1, 4)))
    fc = c["force_closure"]
    assert fc["mu"] == "1/2" and fc["u"] == "1/4" and fc["approx"] == 0.5
    assert fc["events"] == [{"event": "sector_appears", "contacts": [2]}]
    assert c["margin"] == 2.0 and c["parameter"] == "mu"
    # The same object as the command line's.
    g = tilted(Fraction(1, 3), Fraction(1, 2), Fraction(1, 4))
    for contact in g["contacts"]:
        contact["normal"] = [str(x) for x in contact["normal"]]
    line = json.dumps(g)
    out = subprocess.run([os.environ["CONCUR_CLI"], "judge", "--critical-mu"], input=line + "\n",
                         capture_output=True, text=True).stdout
    assert json.loads(out)["critical_mu"] == c
    with pytest.raises(TypeError):
        concur.critical_mu([1, 2, 3])
    with pytest.raises(ValueError):
        concur.critical_mu(tilted(0.1, 0.2, 0.3), digits=0)


def test_batch_matches_single_calls_and_per_contact():
    rng = np.random.default_rng(5)
    t = rng.integers(1, 16, size=(6, 3)) / 16.0
    pos = np.array([[[5, 0, 0], [-3, 4, 0], [-3, -4, 0]]] * 6, float)
    nor = np.array([[[-5, 0, 5 * a], [3, -4, 5 * b], [3, 4, 5 * c]] for a, b, c in t], float)
    r = concur.critical_mu_batch(pos, nor, 1.0)
    assert r["ok"].all() and r["rational"].all()
    np.testing.assert_array_equal(r["force_closure"], t.max(axis=1))
    for k in range(6):
        single = concur.critical_mu(tilted(*t[k]))
        assert single["force_closure"]["approx"] == r["force_closure"][k]
        assert single["polygon"]["approx"] == r["polygon"][k]
    np.testing.assert_array_equal(r["margin"], 1.0 / t.max(axis=1))
    # Per-contact mu (N, 3): the common scale lambda* = max t_i / m_i.
    m = np.array([[2.0, 1.0, 4.0]] * 6)
    s = concur.critical_mu_batch(pos, nor, m)
    np.testing.assert_array_equal(s["force_closure"], (t / m).max(axis=1))
    # A bad row does not stop the others.
    bad = pos.copy()
    bad[2] = 0.0
    b = concur.critical_mu_batch(bad, nor, 1.0)
    assert not b["ok"][2] and b["ok"].sum() == 5 and "row 2" in b["error"][2] and math.isnan(b["force_closure"][2])


def test_probabilities():
    pos = np.array([[[5, 0, 0], [-3, 4, 0], [-3, -4, 0]]] * 2, float)
    nor = np.array([[[-5, 0, 2.5], [3, -4, 1.25], [3, 4, 1.25]],   # mu* = 1/2
                    [[0, 0, 1], [3, -4, 1.25], [3, 4, 1.25]]], float)  # normal along K: never
    samples = [0.1, 0.5, 0.5000000000000001, 3.0]
    r = concur.critical_mu_batch(pos, nor, 1.0, samples=samples)
    assert r["force_closure"][0] == 0.5 and math.isinf(r["force_closure"][1])
    np.testing.assert_array_equal(r["p_samples"], [0.5, 0.0])  # 0.5 itself is not above mu* (strict)
    p = concur.probability_force_closure(r["force_closure"], "normal", 0.6, 0.1)
    assert p[0] == pytest.approx(0.5 * math.erfc((0.5 - 0.6) / (0.1 * math.sqrt(2))), rel=1e-15) and p[1] == 0
    u = concur.probability_force_closure(r["force_closure"], "uniform", 0.0, 2.0)
    np.testing.assert_array_equal(u, [0.75, 0.0])
    with pytest.raises(ValueError):
        concur.probability_force_closure(r["force_closure"], "cauchy", 0, 1)


def test_profile_flip_on_the_paper():
    here = os.path.dirname(__file__)
    with open(os.path.join(here, "..", "..", "examples", "data", "paper_ellipsoid.jsonl")) as f:
        a = json.loads(f.readline())
    p = concur.profile(a, digits=6)
    crit = [x["verdicts"]["criterion"] for x in p["pieces"]]
    assert True in crit and crit.index(True) < len(crit) - 1 and not all(crit[crit.index(True):])


def test_batches_take_one_grasp_per_contact_mu_and_ctrl_c():
    P = np.array([[0, 0, 0], [4, 0, 0], [2, 4, 0]], float)
    N = np.array([[1, 1, 0], [-1, 1, 0], [0, -1, 0]], float)
    # One (3, 3) grasp is a batch of one; (N, 3) mu gives each contact its own.
    assert concur.judge_batch(P, N, 1.0)["force_closure"].tolist() == [True]
    assert concur.judge_batch(P, N, [1.0, 0.0, 1.0])["force_closure"].tolist() == [False]  # contact 2: no friction
    both = concur.judge_batch(np.stack([P, P]), np.stack([N, N]), [[1.0, 1.0, 1.0], [1.0, 0.0, 1.0]])
    assert both["force_closure"].tolist() == [True, False]
    assert concur.critical_mu_batch(P, N, 1.0)["force_closure"].tolist() == [0.0]  # normals concurrent inside
    # Ctrl-C during a long batch arrives between rows, as KeyboardInterrupt.
    code = (
        "import os, signal, threading, numpy as np, concur\n"
        "P = np.tile([[0,0,0],[4,0,0],[2,4,0]], (200000,1,1)).astype(float)\n"
        "N = np.tile([[1,1,0],[-1,1,0],[0,-1,0]], (200000,1,1)).astype(float)\n"
        "threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "try:\n"
        "    concur.judge_batch(P, N, 1.0, threads=2)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n")
    import sys
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert r.stdout.strip() == "interrupted", (r.stdout, r.stderr)


def test_type_stubs_name_every_public_function():
    import ast, pathlib
    stub = pathlib.Path(concur.__file__).with_suffix(".pyi")
    names = {n.name for n in ast.parse(stub.read_text()).body if isinstance(n, ast.FunctionDef)}
    assert set(concur.__all__) - {"KIND_NAMES", "TIE_NAMES", "__version__"} <= names
    assert (stub.parent / "py.typed").exists()


def test_batches_fast_and_threads_give_the_same_arrays():
    rng = np.random.default_rng(9)
    n = 300
    ang = np.sort(rng.uniform(0, 2 * np.pi, size=(n, 3)), axis=1)
    P = np.stack([3 * np.cos(ang), 4 * np.sin(ang), rng.uniform(-0.5, 0.5, size=(n, 3))], axis=2)
    N = -P / np.array([9.0, 16.0, 9.0])
    P[7] = 0.0  # a bad row: coincident contacts
    mu = rng.uniform(0.1, 1.0, size=n)
    base = concur.judge_batch(P, N, mu)
    for kw in ({"fast": True}, {"threads": 3}, {"fast": True, "threads": 4}):
        other = concur.judge_batch(P, N, mu, **kw)
        for key in ("ok", "sector_exists", "sector_tangent", "criterion", "failed_step", "exists", "polygon_kind",
                    "polygon_bounded", "equilibrium_kind", "force_closure"):
            np.testing.assert_array_equal(base[key], other[key], err_msg=f"{key} {kw}")
        assert other["error"] == base["error"] and other["error"][7].startswith("row 7: ")
    c1 = concur.critical_mu_batch(P[:60], N[:60], mu[:60])
    c3 = concur.critical_mu_batch(P[:60], N[:60], mu[:60], threads=3)
    for key in ("ok", "force_closure", "polygon", "margin", "rational"):
        np.testing.assert_array_equal(c1[key], c3[key], err_msg=key)
    with pytest.raises(ValueError, match="threads"):
        concur.judge_batch(P, N, mu, threads=0)


def test_wrong_interpreter_says_so(tmp_path):
    import shutil, sys, pathlib
    pkg = pathlib.Path(concur.__file__).parent
    copy = tmp_path / "concur"
    shutil.copytree(pkg, copy)
    for so in copy.glob("_concur*.so"):
        so.rename(copy / "_concur.cpython-399-x86_64-linux-gnu.so")
    r = subprocess.run([sys.executable, "-c", "import concur"], capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(tmp_path)})
    assert r.returncode != 0
    assert "built for another Python" in r.stderr and "cpython-399" in r.stderr and sys.executable in r.stderr
