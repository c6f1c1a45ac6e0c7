"""certificate= in concur.judge and concur.judge_batch, checked by the
independent verifier (examples/verify_certificate.py, fractions only)."""

import ast
import importlib.util
import inspect
import json
import pathlib
from fractions import Fraction

import numpy as np

import concur

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("verify_certificate", ROOT / "examples" / "verify_certificate.py")
verify = importlib.util.module_from_spec(spec)
spec.loader.exec_module(verify)


def bending(mu):
    return {"id": "bending", "mu": mu, "contacts": [{"position": [0, -1, 0], "normal": [0, 1, 0]},
                                                  {"position": [2, 1, 0], "normal": [0, -1, 0]},
                                                  {"position": [-2, 1, 0], "normal": [0, -1, 0]}]}


def test_judge_certificate_round_trip():
    # Three-point bending (docs/forces.md) is force closure for any mu > 0:
    # vertical forces (0, 2), (0, -1), (0, -1) balance and lie on the axes.
    # With mu = 0 every cone is its normal ray, with no interior: not.
    for mu, closure in (("1/2", True), ("1/1000", True), (0, False)):
        g = bending(mu)
        j = concur.judge(g, certificate=True)
        assert j["force_closure"] is closure
        assert j["certificate"]["kind"] == ("internal_forces" if closure else "rigid_motion")
        assert verify.verify_lines([json.dumps(g)], [json.dumps(j)]) == ["ok"]
    assert "certificate" not in concur.judge(bending("1/2"))


def test_judge_batch_certificates_check_against_the_arrays():
    rng = np.random.default_rng(4)
    n = 120
    ang = np.sort(rng.uniform(0, 2 * np.pi, size=(n, 3)), axis=1)
    P = np.stack([3 * np.cos(ang), 4 * np.sin(ang), rng.uniform(-0.5, 0.5, size=(n, 3))], axis=2)
    N = -P / np.array([9.0, 16.0, 9.0])
    P[5] = 0.0  # a bad row: coincident contacts
    mu = rng.uniform(0.05, 1.0, size=(n, 3))
    for fast in (False, True):
        out = concur.judge_batch(P, N, mu, fast=fast, threads=2, certificate=True)
        certs = out["certificate"]
        assert len(certs) == n and certs[5] is None and not out["ok"][5]
        kinds = set()
        for r in range(n):
            if r == 5:
                continue
            # The grasp exactly as the arrays hold it (float64 values are exact rationals).
            contacts = [(tuple(Fraction(float(x)) for x in P[r, i]), tuple(Fraction(float(x)) for x in N[r, i]),
                         Fraction(float(mu[r, i])), None) for i in range(3)]
            judged = {"force_closure": bool(out["force_closure"][r]), "certificate": certs[r]}
            assert verify.check(contacts, judged) is None, (r, certs[r])
            kinds.add(certs[r]["kind"])
        assert kinds == {"internal_forces", "rigid_motion"}


def test_stub_signatures_match():
    stub = pathlib.Path(concur.__file__).with_suffix(".pyi")
    tree = {n.name: n for n in ast.parse(stub.read_text()).body if isinstance(n, ast.FunctionDef)}
    for name in ("judge", "judge_batch"):
        stub_args = [a.arg for a in tree[name].args.args]
        assert stub_args == list(inspect.signature(getattr(concur, name)).parameters), name
