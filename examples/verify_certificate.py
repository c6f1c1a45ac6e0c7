#!/usr/bin/env python3
"""Check concur's force-closure certificates with rational arithmetic alone.

    concur judge --certificate < grasps.jsonl > judged.jsonl
    python3 verify_certificate.py grasps.jsonl judged.jsonl

This file does not import concur and uses nothing but the standard library
(fractions): it reads each grasp as the JSON contract spells it and checks
the certificate on the matching output line against the definition of force
closure, "three balanced contact forces, each strictly inside its friction
cone" (docs/certificates.md):

* internal_forces (force closure): sum f_i = 0, sum r_i x f_i = 0, and each
  f_i strictly inside its cone: f.n > 0 and |f|^2 |n|^2 < (1 + mu^2) (f.n)^2
  for a circular cone; f = sum_j w_j e_j with every w_j > 0 for a pyramid
  whose edges span space.
* rigid_motion (not force closure): u_i = v + omega x r_i lies in the dual of
  cone i (circular: u.n >= 0 and (1 + mu^2) (u.n)^2 >= mu^2 |u|^2 |n|^2;
  pyramid: u.e_j >= 0 for every edge), and some u_i is not 0.  Forces strictly
  inside the cones would then have sum u_i.f_i > 0, which balanced forces
  cannot: v.(sum f_i) + omega.(sum r_i x f_i) = 0.
* missing_sector i (with rigid_motion): the rotation fixes the other two
  contacts, u_j = u_k = 0; the check above is all it needs.

Each output line gets one report line: "ok", "none: REASON" (concur gave no
certificate), "error" (concur could not judge the line) or "FAIL: REASON".
Exit status: 0 when nothing failed, 1 otherwise (also for a line-count
mismatch).  --outward-normals and --as-double read the grasps as concur's
flags of the same names do.
"""

import argparse
import json
import sys
from fractions import Fraction


def number(x, as_double):
    """A contract number (JSON number, or a string: integer, decimal, p/q) exactly."""
    if isinstance(x, bool) or not isinstance(x, (str, Fraction, int)):
        raise ValueError("not a number: %r" % (x,))
    q = Fraction(x.strip()) if isinstance(x, str) else Fraction(x)
    return Fraction(float(q)) if as_double else q


def vector(xs, as_double):
    if not isinstance(xs, list) or len(xs) != 3:
        raise ValueError("not a 3-vector: %r" % (xs,))
    return tuple(number(x, as_double) for x in xs)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def scale(s, a):
    return (s * a[0], s * a[1], s * a[2])


ZERO = (Fraction(0), Fraction(0), Fraction(0))


def read_grasp(line, outward=False, as_double=False):
    """[(position, inward normal, mu, edges or None)] x 3 from a contract line."""
    g = json.loads(line, parse_float=Fraction, parse_int=Fraction)
    mu = number(g["mu"], as_double)
    contacts = []
    for c in g["contacts"]:
        r = vector(c["position"], as_double)
        n = vector(c["normal"], as_double)
        m = number(c["mu"], as_double) if c.get("mu") is not None else mu
        edges = [vector(e, as_double) for e in c["edges"]] if c.get("edges") is not None else None
        if outward:
            n = scale(-1, n)
            edges = [scale(-1, e) for e in edges] if edges is not None else None
        contacts.append((r, n, m, edges))
    if len(contacts) != 3:
        raise ValueError("a grasp has three contacts")
    return contacts


def spans_space(edges):
    for a in range(len(edges)):
        for b in range(a + 1, len(edges)):
            ab = cross(edges[a], edges[b])
            if any(dot(ab, e) != 0 for e in edges):
                return True
    return False


def rationals(xs):
    return [Fraction(x) for x in xs]


def check(contacts, judged):
    """None when the certificate on the judged line proves its verdict, else why not."""
    cert = judged["certificate"]
    kind = cert["kind"]
    if kind == "internal_forces":
        if judged["force_closure"] is not True:
            return "internal forces offered for a grasp judged not force-closure"
        forces = [tuple(rationals(f)) for f in cert["forces"]]
        if len(forces) != 3 or any(len(f) != 3 for f in forces):
            return "three 3-vectors of forces expected"
        total, moment = ZERO, ZERO
        for (r, _, _, _), f in zip(contacts, forces):
            total = add(total, f)
            moment = add(moment, cross(r, f))
        if total != ZERO:
            return "the forces do not sum to zero"
        if moment != ZERO:
            return "the moments do not sum to zero"
        weights = cert.get("edge_weights") or [None, None, None]
        for i, ((r, n, mu, edges), f) in enumerate(zip(contacts, forces)):
            if edges is None:
                fn = dot(f, n)
                if not (fn > 0 and dot(f, f) * dot(n, n) < (1 + mu * mu) * fn * fn):
                    return "contact %d: the force is not strictly inside the cone" % i
                continue
            w = weights[i]
            if w is None or len(w) != len(edges):
                return "contact %d: one weight per pyramid edge expected" % i
            w = rationals(w)
            if any(x <= 0 for x in w):
                return "contact %d: a weight is not positive" % i
            total = ZERO
            for x, e in zip(w, edges):
                total = add(total, scale(x, e))
            if total != f:
                return "contact %d: the weights do not give the force" % i
            if not spans_space(edges):
                return "contact %d: the edges do not span space (the cone has no interior)" % i
        return None
    if kind == "rigid_motion":
        if judged["force_closure"] is not False:
            return "a rigid motion offered for a grasp judged force-closure"
        v = tuple(rationals(cert["velocity"]))
        omega = tuple(rationals(cert["angular_velocity"]))
        u = [add(v, cross(omega, r)) for (r, _, _, _) in contacts]
        if all(x == ZERO for x in u):
            return "the rigid motion is zero at every contact"
        for i, ((r, n, mu, edges), ui) in enumerate(zip(contacts, u)):
            if edges is not None:
                if any(dot(ui, e) < 0 for e in edges):
                    return "contact %d: the velocity is not in the pyramid's dual" % i
                continue
            un = dot(ui, n)
            if not (un >= 0 and (1 + mu * mu) * un * un >= mu * mu * dot(ui, ui) * dot(n, n)):
                return "contact %d: the velocity is not in the cone's dual" % i
        missing = cert.get("missing_sector")
        if missing is not None:
            others = [j for j in range(3) if j != missing]
            if any(u[j] != ZERO for j in others):
                return "missing_sector %d: the rotation moves another contact" % missing
        return None
    return "unknown certificate kind %r" % (kind,)


def verify_lines(grasp_lines, judged_lines, outward=False, as_double=False):
    """One report per line (see the module text)."""
    reports = []
    for line, out in zip(grasp_lines, judged_lines):
        judged = json.loads(out)
        if "error" in judged and "force_closure" not in judged:
            reports.append("error")
            continue
        cert = judged.get("certificate")
        if cert is None:
            reports.append("FAIL: no certificate on the line")
            continue
        if "error" in cert:
            reports.append("FAIL: certificate error: " + str(cert["error"]))
            continue
        if cert.get("kind") == "none":
            reports.append("none: " + str(cert.get("reason")))
            continue
        try:
            why = check(read_grasp(line, outward, as_double), judged)
        except (KeyError, TypeError, ValueError, ZeroDivisionError) as e:
            why = "unreadable: %s" % (e,)
        reports.append("ok" if why is None else "FAIL: " + why)
    if len(grasp_lines) != len(judged_lines):
        reports.append("FAIL: %d grasp lines, %d judged lines" % (len(grasp_lines), len(judged_lines)))
    return reports


def main(argv=None):
    p = argparse.ArgumentParser(description="Check concur's force-closure certificates (fractions only).")
    p.add_argument("grasps", help="the JSON Lines grasps concur judged")
    p.add_argument("judged", help="concur judge --certificate's output for them")
    p.add_argument("--outward-normals", action="store_true", help="as concur's flag: normals point out")
    p.add_argument("--as-double", action="store_true", help="as concur's flag: numbers rounded to binary64")
    a = p.parse_args(argv)
    with open(a.grasps) as f:
        grasps = f.read().splitlines()
    with open(a.judged) as f:
        judged = f.read().splitlines()
    reports = verify_lines(grasps, judged, a.outward_normals, a.as_double)
    for r in reports:
        print(r)
    failed = sum(r.startswith("FAIL") for r in reports)
    print("%d ok, %d none, %d error, %d failed" % (sum(r == "ok" for r in reports),
                                                    sum(r.startswith("none") for r in reports),
                                                    sum(r == "error" for r in reports), failed), file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
