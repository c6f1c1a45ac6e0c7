"""The reliability issue's probes (docs/reliability.md, "Hostile input"):
each a reproduction that failed before its fix.  Run by ctest with
CONCUR_CLI (the program) and PYTHONPATH (the module)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

CLI = os.environ["CONCUR_CLI"]
ROOT = Path(__file__).resolve().parents[2]
GOOD = (ROOT / "examples/data/paper_ellipsoid.jsonl").read_text().splitlines()[0]
# Magnitudes 1e100..1e303 in one grasp: CGAL CORE's double filter meets a
# divisor that is 0.0 in doubles (docs/reliability.md, "CGAL CORE").
CORE_WARNING = ('{"id":"cw","mu":1,"contacts":[{"position":[0,0,0],"normal":[0,1,1e303]},'
                '{"position":[0,0,1e300],"normal":[0,1,0]},{"position":[0,-1,0],"normal":[1,1,1e100]}]}')
# A working directory where nothing can be created, not even by root.
UNWRITABLE = "/proc"


def run(args, stdin="", cwd=None, **kw):
    return subprocess.run([CLI, *args], input=stdin, cwd=cwd, capture_output=True, text=True, timeout=600, **kw)


def lines(out):
    return [json.loads(l) for l in out.splitlines()]


# --- item 1: CGAL CORE writes ./Core_Diagnostics and exits when it cannot ---

def test_core_warning_writes_nothing_where_judge_runs(tmp_path):
    r = run(["judge", "-"], GOOD + "\n" + CORE_WARNING + "\n", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert [l["id"] for l in lines(r.stdout)] == ["a", "cw"]
    assert lines(r.stdout)[1]["polygon"]["kind"] == "polygon"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("threads", ["1", "2"])
def test_core_warning_in_an_unwritable_directory_loses_no_line(threads, tmp_path):
    stream = GOOD + "\n" + CORE_WARNING + "\n" + GOOD.replace('"a"', '"a2"') + "\n"
    r = run(["judge", "--threads", threads, "-"], stream, cwd=UNWRITABLE)
    assert r.returncode == 0, r.stderr
    assert "CORE" not in r.stderr
    assert [l["id"] for l in lines(r.stdout)] == ["a", "cw", "a2"]
    # The same judgment as where CORE could have written its file.
    assert r.stdout == run(["judge", "--threads", threads, "-"], stream, cwd=tmp_path).stdout


def test_core_warning_in_draw_and_validate(tmp_path):
    src = tmp_path / "in.jsonl"
    src.write_text(CORE_WARNING + "\n")
    out = tmp_path / "svg"
    r = run(["draw", str(src), "--out", str(out)], cwd=UNWRITABLE)
    assert r.returncode == 0, r.stderr
    assert [p.name for p in out.iterdir()] == ["cw.svg"]
    verdicts = tmp_path / "v.jsonl"
    verdicts.write_text(run(["judge", str(src)]).stdout)
    r = run(["validate", str(src), str(verdicts)], cwd=UNWRITABLE)
    assert r.returncode == 0, r.stderr


def test_core_warning_in_a_python_host_keeps_the_process():
    code = ("import numpy as np, concur\n"
            "p = np.array([[[0,0,0],[0,0,1e300],[0,-1,0]]], dtype=float)\n"
            "n = np.array([[[0,1,1e303],[0,1,0],[1,1,1e100]]], dtype=float)\n"
            "try:\n    r = concur.judge_batch(p, n, 1.0)\n    print('exists', bool(r['exists'][0]))\n"
            "finally:\n    print('finally ran')\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=UNWRITABLE, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split("\n")[:2] == ["exists True", "finally ran"]


def good_with(id_text):
    """GOOD with its id replaced by the JSON text `id_text`."""
    assert GOOD.count('"id": "a"') == 1
    return GOOD.replace('"id": "a"', '"id": ' + id_text)


# --- item 2: deep nesting overflowed the stack (id echo, error messages) ---

DEEP = 17000


@pytest.mark.parametrize("where", ["id", "ignored", "position"])
def test_deep_nesting_is_an_error_line_naming_the_limit(where):
    deep = "[" * DEEP + "]" * DEEP
    line = {"id": good_with(deep), "ignored": GOOD.replace('"mu"', '"x": ' + deep + ', "mu"'),
            "position": GOOD.replace('"position": [', '"position": [' + deep + ',', 1)}[where]
    for threads in ("1", "2"):
        r = run(["judge", "--threads", threads, "-"], GOOD + "\n" + line + "\n" + GOOD.replace('"a"', '"b"') + "\n")
        assert r.returncode == 1, r.stderr
        out = lines(r.stdout)
        assert [o["id"] for o in out] == ["a", None, "b"]
        assert "nested deeper than 64 levels" in out[1]["error"]


def test_the_nesting_limit_is_exactly_64():
    ok = "[" * 63 + "]" * 63  # the id at depth 2..64 inside the root object
    too_deep = "[" * 64 + "]" * 64
    out = lines(run(["judge", "-"], good_with(ok) + "\n" + good_with(too_deep).replace('"a"', '"b"') + "\n").stdout)
    assert out[0]["id"] == json.loads(ok) and "error" not in out[0]
    assert "nested deeper than 64" in out[1]["error"]


def test_deep_nesting_in_draw_validate_and_python(tmp_path):
    line = good_with("[" * DEEP + "]" * DEEP)
    src = tmp_path / "g.jsonl"
    src.write_text(line + "\n")
    r = run(["draw", str(src), "--out", str(tmp_path / "svg")])
    assert r.returncode == 1 and "nested deeper" in lines(r.stdout)[0]["error"]
    verdicts = tmp_path / "v.jsonl"
    verdicts.write_text('{"id":' + "[" * DEEP + "]" * DEEP + ',"criterion":true}\n')
    r = run(["validate", str(src), str(verdicts)])
    assert r.returncode == 1
    assert "nested deeper" in r.stdout
    code = "import sys, concur; print(concur.judge_line(sys.stdin.read()))"
    r = subprocess.run([sys.executable, "-c", code], input=line, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "nested deeper" in json.loads(r.stdout)["error"]


# --- item 4: many keys (duplicate-key check and id rebuild were quadratic) ---

def test_many_keys_in_an_ignored_field_and_in_an_id():
    many = "{" + ",".join(f'"k{i}":{i}' for i in range(300000)) + "}"
    dup = "{" + ",".join(f'"k{i}":{i}' for i in range(300000)) + ',"k7":0}'
    stream = GOOD.replace('"mu"', '"junk": ' + many + ', "mu"') + "\n" + good_with(many).replace('"k0"', '"j0"') + "\n" + \
        GOOD.replace('"mu"', '"junk": ' + dup + ', "mu"') + "\n"
    out = lines(run(["judge", "--fast", "-"], stream).stdout)
    assert out[0]["id"] == "a" and out[0]["exists"] is True
    assert len(out[1]["id"]) == 300000 and list(out[1]["id"])[:2] == ["j0", "k1"]  # key order kept
    assert out[2]["error"] == 'invalid JSON: duplicate key "k7"'


# --- item 7: ids keep their identity ---

def test_ids_are_echoed_as_written_and_never_merged():
    ids = ["1e400", "1e401", "1" + "0" * 399, "100000000000000000000001", "100000000000000000000002", "-0", "0",
           '{"b":1,"a":2}', "1.50", "1.5", '[1, 2.0,  {"x" : "y"}]', '"\\u00e9"']
    r = run(["judge", "--fast", "-"], "\n".join(good_with(i) for i in ids) + "\n")
    assert r.returncode == 0, r.stdout
    echoed = [l.split(',"exists"')[0][len('{"id":'):] for l in r.stdout.splitlines()]
    assert echoed == [i.replace(" ", "") if not i.startswith('"') else '"é"' for i in ids]


def test_a_repeat_is_still_found_whatever_the_spacing():
    r = run(["judge", "--fast", "-"], good_with("[1,2]") + "\n" + good_with("[ 1 , 2 ]") + "\n")
    assert r.returncode == 1
    assert "repeats the id of line 1" in lines(r.stdout)[1]["error"]


# --- item 10 and 11: validate with no verdicts, duplicate keys, library prefixes ---

def test_validate_with_no_verdict_at_all_is_not_clean(tmp_path):
    src = tmp_path / "g.jsonl"
    src.write_text(GOOD + "\n")
    for bad in ['{"id":"a","critrion":true}', '{"id":"a","criterion":null,"exists":null}', GOOD]:
        v = tmp_path / "v.jsonl"
        v.write_text(bad + "\n")
        r = run(["validate", str(src), str(v)])
        assert r.returncode == 1, bad
        assert "no mismatches" not in r.stdout
        assert "no verdict" in r.stdout


def test_validate_refuses_duplicate_keys_without_the_library_prefix(tmp_path):
    src = tmp_path / "g.jsonl"
    src.write_text(GOOD + "\n")
    v = tmp_path / "v.jsonl"
    v.write_text('{"id":"a","criterion":true,"criterion":false}\n{"id":"b",\n')
    r = run(["validate", str(src), str(v)])
    assert r.returncode == 1
    assert 'duplicate key "criterion"' in r.stdout
    assert "json.exception" not in r.stdout


@pytest.mark.parametrize("eps", ["nan", "NaN", "inf", "-1"])
def test_epsilon_must_be_a_finite_non_negative_number(eps):
    r = run(["judge", "--engine", "float", "--epsilon", eps, "-"], GOOD + "\n")
    assert r.returncode == 2
    assert "--epsilon" in r.stderr


# --- item 14: a NUL byte ended parsing ---

def test_a_nul_byte_is_an_error_wherever_it_is():
    for line in [GOOD + "\0GARBAGE", GOOD + "\0", GOOD[:-1] + "\0}"]:
        r = subprocess.run([CLI, "judge", "-"], input=(line + "\n").encode(), capture_output=True, timeout=600)
        out = json.loads(r.stdout)
        assert r.returncode == 1 and "NUL byte" in out["error"], out
