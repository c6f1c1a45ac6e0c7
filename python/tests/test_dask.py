"""The Dask example on 2 workers gives exactly the CLI's output, N lines in, N out."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_dask_matches_the_cli(tmp_path):
    cli = os.environ["CONCUR_CLI"]
    corpus = tmp_path / "corpus.jsonl"
    lines = (ROOT / "examples/data/paper_ellipsoid.jsonl").read_text().splitlines()
    lines += (ROOT / "tests/data/mixed.jsonl").read_text().splitlines()
    corpus.write_text("\n".join(lines * 3) + "\n")  # 21 lines, bad ones included
    expected = subprocess.run([cli, "judge", str(corpus)], capture_output=True, text=True)
    assert expected.returncode == 1  # the corpus has bad lines
    out = tmp_path / "out.jsonl"
    got = subprocess.run([sys.executable, str(ROOT / "examples/dask_judge.py"), str(corpus), "-o", str(out),
                          "--workers", "2", "--block-size", "2000"], capture_output=True, text=True, timeout=300)
    assert got.returncode == 1, got.stderr
    assert out.read_text().splitlines() == expected.stdout.splitlines()
    assert len(out.read_text().splitlines()) == len(lines) * 3
