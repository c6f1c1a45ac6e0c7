#!/usr/bin/env python3
"""The numpy batch against the C++ library on the same grasps (issue:
research-code reach, item 4).  Not a test: run it on a quiet machine.

    PYTHONPATH=build/python python3 bench/bench_python.py [N] [--bench build/bench/bench_judge]

N (default 20000) ellipsoid grasps are made in numpy (the construction of
bench_judge's random set), written as raw float64 for bench_judge's
`arrays_fast` (make_grasp from the doubles + judge --fast, the mean per
grasp), then judged with concur.judge_batch(fast=True) on 1 and 2 threads
(best of 3 each).  Prints the per-grasp means and the ratios.
"""

import argparse
import json
import os
import subprocess
import tempfile
import time

import numpy as np

import concur


def ellipsoid(n, seed=1):
    rng = np.random.default_rng(seed)
    nrm = rng.normal(size=(n, 3))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    a = np.where(np.abs(nrm[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
    u = np.cross(nrm, a)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = np.cross(nrm, u)
    off = rng.random(n) - 0.5
    ang = np.sort(rng.random((n, 3)) * 2 * np.pi, axis=1)
    d = off[:, None, None] * nrm[:, None, :] + np.cos(ang)[:, :, None] * u[:, None, :] + np.sin(ang)[:, :, None] * v[:, None, :]
    s = 1 / np.sqrt(d[..., 0] ** 2 / 9 + d[..., 1] ** 2 / 16 + d[..., 2] ** 2 / 9)
    p = s[..., None] * d
    normals = -p / np.array([9.0, 16.0, 9.0])
    mu = 0.2 + 0.8 * rng.random(n)
    return np.ascontiguousarray(p), np.ascontiguousarray(normals), mu


def best(f, runs=3):
    out = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        out.append(time.perf_counter() - t)
    return min(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", nargs="?", type=int, default=20000)
    ap.add_argument("--bench", default="build/bench/bench_judge")
    args = ap.parse_args()
    p, nrm, mu = ellipsoid(args.n)
    with tempfile.TemporaryDirectory() as d:
        raw = os.path.join(d, "grasps.f64")
        np.concatenate([p.reshape(args.n, 9), nrm.reshape(args.n, 9), mu[:, None]], axis=1).tofile(raw)
        r = subprocess.run([args.bench, "--benchmark_filter=arrays_fast", "--benchmark_format=json",
                            "--benchmark_repetitions=3"], env=dict(os.environ, CONCUR_BENCH_ARRAYS=raw),
                           capture_output=True, text=True, check=True)
    runs = [b for b in json.loads(r.stdout)["benchmarks"] if b.get("run_type") == "iteration"]
    cpp = min(b["mean_us"] for b in runs)
    one = best(lambda: concur.judge_batch(p, nrm, mu, fast=True, threads=1)) / args.n * 1e6
    two = best(lambda: concur.judge_batch(p, nrm, mu, fast=True, threads=2)) / args.n * 1e6
    print(f"{args.n} ellipsoid grasps, fast path, mean per grasp (best of 3):")
    print(f"  C++ make_grasp + judge:        {cpp:8.2f} us")
    print(f"  judge_batch(fast=True)          {one:8.2f} us   ({one / cpp:.2f}x the C++ time)")
    print(f"  judge_batch(fast=True, threads=2) {two:6.2f} us   ({one / two:.2f}x one thread)")


if __name__ == "__main__":
    main()
