#!/usr/bin/env python3
"""Byte-for-byte comparison of two concur binaries on every corpus the project has.

    python3 scripts/compare_outputs.py OLD_CONCUR NEW_CONCUR [--quick]

Runs both binaries on the same inputs, in every mode, and compares standard
output, standard error and exit status exactly (draw: every SVG file).  The
inputs: `generate` output of every kind (two seeds each), tests/data/*.jsonl,
docs/img/grasps.jsonl, the fuzz JSON corpus, and "mutated" lines (each valid
line broken in a dozen deterministic ways: fields dropped, numbers replaced
by bad or extreme ones, truncations), so that the error paths are compared
too.  Modes: default, --fast, --as-double, --engine float (and --paper-eq4),
threads 1, 2 and 3; validate (text and --json) against verdicts taken from
the float engine and flipped on every seventh line; draw (default and
--fast).  Exit status 0 when everything is identical, 1 otherwise (the first
differences are printed).  Used for refactorings that must change no output
byte (docs/architecture.md).

    python3 scripts/compare_outputs.py OLD_CONCUR NEW_CONCUR --approximations [--quick]

For changes that may move printed approximations within their stated
accuracy (docs/cli.md): judge lines are compared field by field, every exact
field (verdicts, kinds, counts, strings, nulls, exit status, standard error)
exactly, and each approximation within twice its documented bound of the
other binary's (so both may be within the bound of the exact value):
angles 2^-43 relatively, areas 2^-35, vertex and meeting-point coordinates
2^-35 max(|v|, |r_1|) (the bounds before 2026-12-23, so that older binaries
compare).  With --faithful as well (both binaries from 2026-12-23 on, when
areas and coordinates are faithfully rounded): areas and vertex coordinates
at most one double apart, exact zeros equal, decimal strings within 10^-15
relatively.  The witness (internal_force: forces, lines_meet,
point, point_in_triangle) is another valid witness when the approximations
move, so only whether there is one is compared; draw and validate outputs
(which print approximations and the tie classes that follow the double
stages) are counted, not failed.
"""
import json
import math
import os
from fractions import Fraction
import random
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(binary, args, stdin=None):
    p = subprocess.run([binary] + args, input=stdin, capture_output=True, timeout=1800)
    return p.returncode, p.stdout, p.stderr


def mutations(line):
    """Deterministic broken and extreme variants of one valid grasp line."""
    try:
        g = json.loads(line)
    except ValueError:
        return []
    out = []

    def add(obj):
        out.append(json.dumps(obj, separators=(",", ":")))

    def variant(edit):
        h = json.loads(line)
        try:
            edit(h)
        except (KeyError, IndexError, TypeError):
            return
        add(h)

    variant(lambda h: h.pop("mu"))
    variant(lambda h: h.pop("contacts"))
    variant(lambda h: h["contacts"].pop())
    variant(lambda h: h["contacts"][0].pop("normal"))
    variant(lambda h: h.__setitem__("mu", "-1/2"))
    variant(lambda h: h.__setitem__("mu", "0"))
    variant(lambda h: h.__setitem__("mu", "1e400"))
    variant(lambda h: h.__setitem__("mu", "1/0"))
    variant(lambda h: h["contacts"][1].__setitem__("normal", [0, 0, 0]))
    variant(lambda h: h["contacts"][2].__setitem__("position", h["contacts"][0]["position"]))
    variant(lambda h: h["contacts"][0]["position"].__setitem__(0, "abc"))
    variant(lambda h: h["contacts"][0]["normal"].__setitem__(1, "1e-300"))
    variant(lambda h: h["contacts"][1]["position"].__setitem__(2, "1e300"))
    variant(lambda h: h["contacts"][2].__setitem__("mu", "1/3"))
    variant(lambda h: h.__setitem__("extra", {"nested": [1, 2, {"x": None}]}))
    out.append(line[: len(line) // 2])
    out.append(line + " trailing")
    out.append("")
    return out


def corpora(old, workdir):
    """(name, bytes) of every input file."""
    files = []
    for kind in ("random", "degenerate", "near", "tangent"):
        for seed in (1, 7):
            code, data, err = run(old, ["generate", "--kind", kind, "--count", "150", "--seed", str(seed)])
            if code != 0:
                sys.exit("generate failed: " + err.decode(errors="replace"))
            files.append(("generate-%s-%d" % (kind, seed), data))
    for rel in sorted(os.listdir(os.path.join(ROOT, "tests", "data"))):
        if rel.endswith(".jsonl"):
            with open(os.path.join(ROOT, "tests", "data", rel), "rb") as f:
                files.append(("tests/data/" + rel, f.read()))
    with open(os.path.join(ROOT, "docs", "img", "grasps.jsonl"), "rb") as f:
        files.append(("docs/img/grasps.jsonl", f.read()))
    fuzz = os.path.join(ROOT, "tests", "fuzz", "corpus_json")
    for rel in sorted(os.listdir(fuzz)):
        with open(os.path.join(fuzz, rel), "rb") as f:
            files.append(("corpus_json/" + rel, f.read()))
    rng = random.Random(5)
    lines = []
    for name, data in files:
        for raw in data.decode("utf-8", errors="replace").splitlines():
            if raw.strip():
                lines.append(raw)
    sample = rng.sample(lines, min(120, len(lines)))
    mutated = []
    for raw in sample:
        mutated.extend(mutations(raw))
    files.append(("mutated", ("\n".join(mutated) + "\n").encode()))
    return files


def verdicts_for(old, data):
    """Verdict lines for validate: the float engine's, flipped on every seventh line."""
    code, out, _ = run(old, ["judge", "--engine", "float"], data)
    lines = []
    for n, raw in enumerate(out.decode().splitlines()):
        try:
            r = json.loads(raw)
        except ValueError:
            continue
        if "error" in r or "id" not in r:
            continue
        v = {"id": r["id"], "criterion": r["criterion"]["verdict"], "exists": r["exists"],
             "force_closure": r["force_closure"]}
        if n % 7 == 3:
            v = {k: (not x if isinstance(x, bool) else x) for k, x in v.items()}
        lines.append(json.dumps(v))
    return ("\n".join(lines) + "\n").encode()


def _num(x):
    """A printed approximation as a float (decimal strings beyond binary64 too)."""
    return float(x) if isinstance(x, str) else x


FAITHFUL = "--faithful" in sys.argv


def _one_double_apart(a, b):
    """Two faithful roundings of one real: equal or neighbours (decimal
    strings beyond binary64: within 10^-15 relatively)."""
    if isinstance(a, str) or isinstance(b, str):
        x, y = Fraction(str(a)), Fraction(str(b))
        return x == y or abs(x - y) <= abs(x) / 10 ** 15
    return a == b or (a != 0 and b != 0 and abs(a - b) <= math.ulp(max(abs(a), abs(b))))


def _close(a, b, tol):
    if isinstance(a, str) or isinstance(b, str):
        return a == b or abs(_num(a) - _num(b)) <= tol
    return abs(a - b) <= tol


def judge_lines_agree(old_out, new_out, inputs):
    """The first difference between two judge outputs beyond the stated
    accuracies (None when they agree), input lines giving r_1 per line."""
    olds, news = old_out.decode().splitlines(), new_out.decode().splitlines()
    if len(olds) != len(news):
        return "line counts %d and %d" % (len(olds), len(news))
    r1s = []
    for raw in inputs.decode("utf-8", errors="replace").splitlines():
        try:
            r1s.append(max(abs(float(Fraction(str(x)))) for x in json.loads(raw)["contacts"][0]["position"]))
        except Exception:
            r1s.append(0.0)
    for n, (p, q) in enumerate(zip(olds, news)):
        if p == q:
            continue
        try:
            a, b = json.loads(p), json.loads(q)
        except ValueError:
            return "line %d: not JSON" % (n + 1)
        r1 = r1s[n] if n < len(r1s) else 0.0

        bounded_of = {}

        def walk(x, y, path):
            if isinstance(x, dict) and isinstance(y, dict):
                if list(x) != list(y):
                    return path + ": keys"
                if x.get("kind") in ("polygon", "segment") and x.get("bounded") is True:
                    bounded_of[path + ".vertices"] = True
                for k in x:
                    if k == "internal_force":
                        if (x[k] is None) != (y[k] is None):
                            return path + ".internal_force: null in one"
                        continue
                    r = walk(x[k], y[k], path + "." + k)
                    if r:
                        return r
                return None
            if path.endswith(".vertices") and isinstance(x, list) and isinstance(y, list):
                if len(x) != len(y):
                    return path + ": vertex counts"

                def same(u, v):
                    if FAITHFUL:
                        return all((c is None) == (d is None) and (c is None or _one_double_apart(c, d))
                                   for c, d in zip(u, v))
                    return all((c is None) == (d is None) and
                               (c is None or _close(c, d, 2 ** -35 * max(abs(_num(c)), r1))) for c, d in zip(u, v))

                # A bounded polygon (or segment) starts at its lowest vertex in
                # the frame, found by approximations: on an exact tie in height
                # the start follows the rounding (any rotation of the cycle is
                # the same polygon).
                bounded = bounded_of.get(path, False)
                for shift in (range(len(y)) if bounded else (0,)):
                    if all(same(u, y[(k + shift) % len(y)]) for k, u in enumerate(x)):
                        return None
                return "%s: %r vs %r" % (path, x[:2], y[:2])
            if isinstance(x, list) and isinstance(y, list):
                if len(x) != len(y):
                    return path + ": lengths"
                for i, (u, v) in enumerate(zip(x, y)):
                    r = walk(u, v, "%s[%d]" % (path, i))
                    if r:
                        return r
                return None
            if x == y:
                return None
            key = path.rsplit(".", 1)[-1]
            if isinstance(x, (int, float, str)) and isinstance(y, (int, float, str)) and \
                    not isinstance(x, bool) and not isinstance(y, bool):
                if key in ("delta_deg", "half_angle_deg", "cone_half_angle_deg") and \
                        (_one_double_apart(x, y) if FAITHFUL else _close(x, y, 2 ** -43 * abs(_num(x)))):
                    return None
                if key == "area" and (_one_double_apart(x, y) if FAITHFUL else _close(x, y, 2 ** -35 * abs(_num(x)))):
                    return None
            return "%s: %r vs %r" % (path, x, y)

        r = walk(a, b, "")
        if r:
            return "line %d%s" % (n + 1, r)
    return None


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    quick = "--quick" in sys.argv
    approximations = "--approximations" in sys.argv
    counted = {}
    if len(args) != 2:
        sys.exit(__doc__)
    old, new = (os.path.abspath(a) for a in args)
    modes = [[], ["--fast"], ["--as-double"], ["--as-double", "--fast"], ["--engine", "float"],
             ["--engine", "float", "--paper-eq4"]]
    threads = ["1"] if quick else ["1", "2", "3"]
    failures = []
    compared = 0

    def check(label, a, b, inputs=None):
        nonlocal compared
        compared += 1
        if approximations and a != b and inputs is None:
            if label.split(": ")[-1].startswith(("validate", "draw")):
                counted[label] = True
                return
        if approximations and inputs is not None and a != b and a[0] == b[0] and a[2] == b[2]:
            why = judge_lines_agree(a[1], b[1], inputs)
            if why is None:
                counted.setdefault("judge lines with moved approximations", 0)
                counted["judge lines with moved approximations"] += sum(
                    p != q for p, q in zip(a[1].splitlines(), b[1].splitlines()))
                return
            print("BEYOND THE STATED ACCURACY:", label, why, file=sys.stderr)
        if a != b:
            failures.append(label)
            if len(failures) <= 5:
                print("DIFFERENT:", label, file=sys.stderr)
                for part, x, y in zip(("exit", "stdout", "stderr"), a, b):
                    if x != y:
                        xs = x.splitlines() if isinstance(x, bytes) else [x]
                        ys = y.splitlines() if isinstance(y, bytes) else [y]
                        for i, (p, q) in enumerate(zip(xs, ys)):
                            if p != q:
                                print("  %s line %d:\n    old %r\n    new %r" % (part, i + 1, p[:400], q[:400]),
                                      file=sys.stderr)
                                break
                        else:
                            print("  %s: %d vs %d lines" % (part, len(xs), len(ys)), file=sys.stderr)

    with tempfile.TemporaryDirectory() as work:
        files = corpora(old, work)
        for name, data in files:
            for mode in modes:
                for t in threads:
                    a = ["judge"] + mode + ["--threads", t]
                    check("%s: %s" % (name, " ".join(a)), run(old, a, data), run(new, a, data), data)
            path = os.path.join(work, "grasps.jsonl")
            with open(path, "wb") as f:
                f.write(data)
            vpath = os.path.join(work, "verdicts.jsonl")
            with open(vpath, "wb") as f:
                f.write(verdicts_for(old, data))
            for extra in ([], ["--json"], ["--as-double"]):
                a = ["validate"] + extra + [path, vpath]
                check("%s: %s" % (name, " ".join(a[:-2])), run(old, a), run(new, a))
            if name.startswith("generate") and not name.endswith("-7") or not name.startswith("generate"):
                for mode in ([], ["--fast"]):
                    outs = []
                    for binary in (old, new):
                        d = os.path.join(work, "draw")  # one path: the output lines name it
                        subprocess.run(["rm", "-rf", d])
                        r = run(binary, ["draw", "--out", d] + mode, data)
                        svgs = {}
                        if os.path.isdir(d):
                            for fn in sorted(os.listdir(d)):
                                with open(os.path.join(d, fn), "rb") as f:
                                    svgs[fn] = f.read()
                        outs.append((r, svgs))
                    check("%s: draw %s" % (name, " ".join(mode)), outs[0][0], outs[1][0])
                    compared += 1
                    if outs[0][1] != outs[1][1] and approximations:
                        counted["%s: draw %s (svg files)" % (name, " ".join(mode))] = True
                    elif outs[0][1] != outs[1][1]:
                        failures.append("%s: draw %s (svg files)" % (name, " ".join(mode)))
        for kind in ("random", "degenerate", "near", "tangent"):
            a = ["generate", "--kind", kind, "--count", "40", "--seed", "11"]
            x = run(old, a)
            check(" ".join(a), x, run(new, a), x[1])  # records: exact contacts, certified judgments
    print("%d comparisons over %d inputs: %s" % (compared, len(files),
                                                 "all identical" if not failures else "%d differ" % len(failures)))
    for f in failures[:40]:
        print("  differs:", f)
    for k, v in counted.items():
        print("  approximations moved:", k, "" if v is True else v)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
