"""examples/dask_judge.py on a 2-worker dask LocalCluster: its output,
read in order, is byte for byte `concur judge`'s on the same input (ids
repeated across partitions, bad lines, CRLF, a last line without newline),
with --fast, --as-double and --allow-duplicate-ids, and against a
--scheduler address.  Run by ctest with CONCUR_CLI and PYTHONPATH set."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

CLI = os.environ["CONCUR_CLI"]
SCRIPT = Path(__file__).resolve().parents[2] / "examples" / "dask_judge.py"


def run(args, **kw):
    return subprocess.run(args, capture_output=True, timeout=600, **kw)


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    d = tmp_path_factory.mktemp("corpus")
    text = b""
    for kind, count in (("random", 1500), ("degenerate", 600), ("near", 300)):
        r = run([CLI, "generate", "--kind", kind, "--count", str(count), "--seed", "4"])
        assert r.returncode == 0
        text += r.stdout
    lines = text.splitlines(keepends=True)
    # Repeats far apart (other partitions), bad lines, CRLF, no final newline.
    text += b"".join(lines[:40]) + b"not json\n\n" + lines[2000].replace(b"\n", b"\r\n")
    text += b'{"id": "last", "mu": 1, "contacts": []}'
    path = d / "grasps.jsonl"
    path.write_bytes(text)
    return path


def both(corpus, tmp_path, flags, extra=()):
    cli = run([CLI, "judge", *flags, str(corpus)])
    out = tmp_path / "out.jsonl"
    dask = run([sys.executable, str(SCRIPT), str(corpus), "-o", str(out), "--block-size", "65536", *flags, *extra])
    assert dask.returncode == cli.returncode, dask.stderr.decode()
    return cli.stdout, out.read_bytes()


@pytest.mark.parametrize("flags", [["--fast"], [], ["--fast", "--as-double"], ["--fast", "--allow-duplicate-ids"]])
def test_dask_output_is_the_clis(corpus, tmp_path, flags):
    cli, dask = both(corpus, tmp_path, flags)
    assert cli.count(b"\n") == dask.count(b"\n") == corpus.read_bytes().count(b"\n") + 1
    assert dask == cli
    if "--allow-duplicate-ids" not in flags:
        assert b"repeats the id of line" in cli


def test_part_files_and_a_scheduler_address(corpus, tmp_path):
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      host="127.0.0.1") as cluster:
        parts = tmp_path / "parts"
        r = run([sys.executable, str(SCRIPT), str(corpus), "--out-dir", str(parts), "--fast", "--block-size", "100000",
                 "--scheduler", cluster.scheduler_address])
        assert r.returncode == 1, r.stderr.decode()  # the bad lines
    files = sorted(parts.glob("part-*.jsonl"))
    assert len(files) > 5
    joined = b"".join(f.read_bytes() for f in files)
    assert joined == run([CLI, "judge", "--fast", str(corpus)]).stdout
