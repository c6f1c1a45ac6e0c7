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
