#!/usr/bin/env python3
"""A float force-closure test as grasp researchers write it, validated
against concur end to end (docs/validation.md, "Tutorial").

The test: each friction cone linearised as an 8-edge pyramid inscribed in
it, the 24 primitive wrenches (force, torque about the origin) in a 6 x 24
matrix W, and force closure as "W positively spans R^6": rank 6 and a
strictly positive combination of the columns summing to zero, found by a
linear program (scipy's HiGHS) with a tolerance.

    python3 examples/float_fc_tutorial.py [--cli build/concur] [--count 300] [--markdown]

It writes `generate --as-double` corpora (the binary64 grasps float code
reads), judges them with this test, runs `concur validate --json` on the
verdicts and prints the tables of docs/validation.md (`--markdown`: exactly
the block the docs hold; tests/validation regenerates it and compares).
"""

import argparse
import json
import os
import subprocess
import tempfile

import numpy as np
from scipy.optimize import linprog


def pyramid_wrenches(position, normal, mu, edges=8, given=None):
    """The primitive wrenches of one contact: unit inward normal n, two unit
    tangents, edge forces n + mu (cos a t1 + sin a t2) (on the cone's
    surface: the pyramid is inscribed in the cone), or the `given` edge
    forces (a corpus of `generate --pyramid`)."""
    if given is not None:
        return [np.concatenate([f, np.cross(position, f)]) for f in np.asarray(given, float)]
    n = normal / np.linalg.norm(normal)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(n, helper)
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    out = []
    for k in range(edges):
        a = 2 * np.pi * k / edges
        f = n + mu * (np.cos(a) * t1 + np.sin(a) * t2)
        out.append(np.concatenate([f, np.cross(position, f)]))
    return out


def force_closure(positions, normals, mus, edges=8, tol=1e-9, given=(None, None, None)):
    """Float force closure: W (6 x 3*edges) has rank 6 and W lambda = 0 for
    some lambda > tol with sum(lambda) = 1 (maximise the smallest lambda)."""
    columns = []
    for p, n, mu, e in zip(positions, normals, mus, given):
        columns += pyramid_wrenches(np.asarray(p, float), np.asarray(n, float), float(mu), edges, e)
    W = np.array(columns).T
    if np.linalg.matrix_rank(W, tol=1e-9) < 6:
        return False
    m = W.shape[1]
    # Variables (lambda_1..lambda_m, s): maximise s subject to W lambda = 0,
    # sum lambda = 1, lambda_j - s >= 0.
    c = np.zeros(m + 1)
    c[-1] = -1.0
    A_eq = np.zeros((7, m + 1))
    A_eq[:6, :m] = W
    A_eq[6, :m] = 1.0
    b_eq = np.zeros(7)
    b_eq[6] = 1.0
    A_ub = np.hstack([-np.eye(m), np.ones((m, 1))])
    b_ub = np.zeros(m)
    res = linprog(c, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=[(0, None)] * m + [(None, None)],
                  method="highs")
    return bool(res.status == 0 and -res.fun > tol)


def run(cli, *args, stdin=None):
    r = subprocess.run([cli, *args], input=stdin, capture_output=True, text=True)
    return r


def validate_corpus(cli, kind, count, seed, fragile_margin, pyramid=False):
    """With `pyramid`, the corpus carries the 8-edge pyramids themselves
    (generate --pyramid 8): the test uses those edges, and concur judges the
    same pyramids exactly (the test under its own model)."""
    extra = ["--pyramid", "8"] if pyramid else []
    corpus = run(cli, "generate", "--kind", kind, "--count", str(count), "--seed", str(seed), "--as-double",
                 *extra).stdout
    verdicts = []
    for line in corpus.splitlines():
        g = json.loads(line)
        positions = [c["position"] for c in g["contacts"]]
        normals = [c["normal"] for c in g["contacts"]]
        mus = [c.get("mu", g["mu"]) for c in g["contacts"]]
        given = [c.get("edges") for c in g["contacts"]]
        verdicts.append(json.dumps({"id": g["id"], "force_closure": force_closure(positions, normals, mus,
                                                                                   given=given)}))
    with tempfile.TemporaryDirectory() as d:
        gpath, vpath = os.path.join(d, "g.jsonl"), os.path.join(d, "v.jsonl")
        with open(gpath, "w") as f:
            f.write(corpus)
        with open(vpath, "w") as f:
            f.write("\n".join(verdicts) + "\n")
        rep = run(cli, "validate", gpath, vpath, "--as-double", "--json", "--fragile-margin", str(fragile_margin))
    return json.loads(rep.stdout)


def table(rows):
    out = ["| corpus | fragile margin | compared | exact true, test false | exact false, test true "
           "| exact tie | near tie | fragile | gross |",
           "|---|---|---|---|---|---|---|---|---|"]
    for name, margin, rep in rows:
        fc = rep["verdicts"]["force_closure"]
        c, m = fc["confusion"], fc["mismatches"]
        out.append(f"| {name} | {margin:g} | {fc['compared']} | {c['exact_true_claimed_false']} "
                   f"| {c['exact_false_claimed_true']} | {m['exact_tie']} | {m['near_tie']} | {m['fragile']} "
                   f"| {m['gross']} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=os.environ.get("CONCUR_CLI", "build/concur"))
    ap.add_argument("--count", type=int, default=300)
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    rows = []
    for kind, seed in (("random", 1), ("near", 1)):
        for margin in (1e-6, 0.1):
            rows.append((f"`{kind}` (seed {seed}, {args.count}, `--as-double`)", margin,
                         validate_corpus(args.cli, kind, args.count, seed, margin)))
    for kind, seed in (("random", 1), ("near", 1)):  # the same test under its own model
        rows.append((f"`{kind}` (seed {seed}, {args.count}, `--as-double --pyramid 8`)", 1e-6,
                     validate_corpus(args.cli, kind, args.count, seed, 1e-6, pyramid=True)))
    text = table(rows)
    if args.markdown:
        print("<!-- tutorial table: python3 examples/float_fc_tutorial.py --markdown -->")
        print(text)
        print("<!-- end of tutorial table -->")
    else:
        print(text)


if __name__ == "__main__":
    main()
