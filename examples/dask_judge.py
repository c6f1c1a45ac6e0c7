#!/usr/bin/env python3
"""Judge a JSON Lines corpus in partitions on dask.distributed.

    PYTHONPATH=build/python python3 examples/dask_judge.py grasps.jsonl --out-dir parts
    PYTHONPATH=build/python python3 examples/dask_judge.py grasps.jsonl -o out.jsonl --fast
    PYTHONPATH=build/python python3 examples/dask_judge.py grasps.jsonl -o out.jsonl --scheduler tcp://host:8786

The input is cut into byte ranges of --block-size bytes at line boundaries
(the driver reads only a few bytes around each cut).  Each task reads its
range, judges it and writes its output as OUT_DIR/part-NNNNN.jsonl in one
call into C++ (concur.judge_file_range: the GIL released, --fast
available); it returns only its line count, error count and the lines'
64-bit id hashes.  The driver then finds ids repeated anywhere in
the stream (equal hashes, confirmed on the ids' texts) and turns each repeat
into the error line `concur judge` writes, so the part files, read in order,
are byte for byte `concur judge`'s output (with --allow-duplicate-ids, the
repeats are left alone, as the CLI leaves them).  With -o they are
concatenated into one file (streamed: memory does not grow with the input)
and the part directory removed unless --out-dir was given.

Memory: a worker holds one block's input (--block-size) and the CLI's
bounded output buffers; the driver 8 bytes per line (the hashes).  Workers must see
the input file and the output directory at the same paths (one machine, or
a shared filesystem).  The exit status is 1 if any line could not be
judged, as for the CLI; docs/scale-out.md has the measurements.
"""

import argparse
import json
import os
import shutil
import sys
import tempfile
import time

import numpy as np


def cut_points(path, block_size):
    """Byte offsets where partitions start: every block_size bytes, moved on
    to just after the next newline."""
    size = os.path.getsize(path)
    points = [0]
    with open(path, "rb") as f:
        target = block_size
        while target < size:
            f.seek(target)
            while True:
                chunk = f.read(65536)
                if not chunk:
                    pos = size
                    break
                k = chunk.find(b"\n")
                if k >= 0:
                    pos = f.tell() - len(chunk) + k + 1
                    break
            if pos >= size:
                break
            if pos > points[-1]:
                points.append(pos)
            target = max(pos, target) + block_size
    points.append(size)
    return points


def judge_range(path, start, end, part_path, as_double, outward_normals, fast):
    """One task: judge bytes [start, end) of path into part_path (in C++,
    without the GIL); returns (lines, error lines, id hashes)."""
    import concur  # imported on the worker

    return concur.judge_file_range(path, start, end, part_path, as_double=as_double,
                                   outward_normals=outward_normals, fast=fast)


def output_id(line):
    """The id's JSON text at the start of an output line ({"id":<id>,...})."""
    end = json.JSONDecoder().raw_decode(line, 6)[1]
    return line[6:end]


def repeat_error(id_text, first_line):
    message = f"id: {id_text} repeats the id of line {first_line} (ids must be unique in a stream)"
    return '{"id":' + id_text + ',"error":' + json.dumps(message, ensure_ascii=False) + "}"


def fix_repeats(parts, counts, hashes):
    """Rewrites, in the part files, every line repeating an earlier line's id
    as concur judge's error line; returns how many lines became errors."""
    offsets = np.concatenate([[0], np.cumsum(counts)])
    allh = np.concatenate(hashes) if hashes else np.zeros(0, np.uint64)
    idx = np.nonzero(allh)[0]
    order = idx[np.argsort(allh[idx], kind="stable")]  # equal hashes together, in input order
    sorted_h = allh[order]
    same = np.nonzero(sorted_h[1:] == sorted_h[:-1])[0]
    if len(same) == 0:
        return 0
    # Candidate groups of equal hashes: every global line index involved.
    members = np.unique(np.concatenate([order[same], order[same + 1]]))
    wanted = {}  # part -> {local line: global line}
    for g in members.tolist():
        p = int(np.searchsorted(offsets, g, side="right") - 1)
        wanted.setdefault(p, {})[g - int(offsets[p])] = g
    texts = {}  # global line -> (id text, output line)
    for p, lines in wanted.items():
        with open(parts[p], encoding="utf-8") as f:
            for j, line in enumerate(f):
                if j in lines:
                    line = line.rstrip("\n")
                    texts[lines[j]] = (output_id(line), line)
    first_seen = {}  # id text -> first global line (1-based)
    changes = {}  # part -> {local line: new text}
    became_errors = 0
    for g in sorted(texts):
        id_text, line = texts[g]
        if id_text not in first_seen:
            first_seen[id_text] = g + 1
            continue
        p = int(np.searchsorted(offsets, g, side="right") - 1)
        changes.setdefault(p, {})[g - int(offsets[p])] = repeat_error(id_text, first_seen[id_text])
        became_errors += "error" not in json.loads(line)
    for p, lines in changes.items():
        tmp = parts[p] + ".tmp"
        with open(parts[p], encoding="utf-8") as src, open(tmp, "w", encoding="utf-8") as dst:
            for j, line in enumerate(src):
                dst.write(lines[j] + "\n" if j in lines else line)
        os.replace(tmp, parts[p])
    return became_errors


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("input", help="JSON Lines file of grasps")
    ap.add_argument("-o", "--output", help="one output file (the parts concatenated in order)")
    ap.add_argument("--out-dir", help="directory for the part files (kept); default: a temporary one with -o")
    ap.add_argument("--scheduler", help="address of a running dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--block-size", type=int, default=4 << 20, help="input bytes per partition (default 4 MiB)")
    ap.add_argument("--fast", action="store_true", help="as concur judge --fast (no CGAL Boolean polygon)")
    ap.add_argument("--as-double", action="store_true", help="as concur judge --as-double")
    ap.add_argument("--outward-normals", action="store_true", help="as concur judge --outward-normals")
    ap.add_argument("--allow-duplicate-ids", action="store_true", help="as concur judge --allow-duplicate-ids")
    ap.add_argument("--timing", action="store_true", help="print the cluster start-up and judging times on stderr")
    args = ap.parse_args(argv)
    if not args.output and not args.out_dir:
        ap.error("give -o FILE, --out-dir DIR, or both")

    from dask.distributed import Client, LocalCluster, as_completed

    path = os.path.abspath(args.input)
    out_dir = os.path.abspath(args.out_dir) if args.out_dir else tempfile.mkdtemp(prefix="concur-parts-")
    os.makedirs(out_dir, exist_ok=True)
    t0 = time.perf_counter()
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, host="127.0.0.1")
        client = Client(cluster)
    t1 = time.perf_counter()
    try:
        points = cut_points(path, args.block_size)
        parts = [os.path.join(out_dir, f"part-{k:05d}.jsonl") for k in range(len(points) - 1)]
        futures = [client.submit(judge_range, path, points[k], points[k + 1], parts[k], args.as_double,
                                 args.outward_normals, args.fast, pure=False, key=f"concur-part-{k}-{t1}")
                   for k in range(len(parts))]
        index = {f.key: k for k, f in enumerate(futures)}
        counts = [0] * len(parts)
        hashes = [None] * len(parts)
        failed = 0
        for future in as_completed(futures):  # results are small; each released as it arrives
            k = index[future.key]
            counts[k], f_k, hashes[k] = future.result()
            failed += f_k
            future.release()
        del futures
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    if not args.allow_duplicate_ids:
        failed += fix_repeats(parts, counts, [h for h in hashes if h is not None])
    t2 = time.perf_counter()
    if args.output:
        with open(args.output, "wb") as out:
            for p in parts:
                with open(p, "rb") as f:
                    shutil.copyfileobj(f, out, 1 << 20)
        if not args.out_dir:
            shutil.rmtree(out_dir)
    t3 = time.perf_counter()
    if args.timing:
        print(f"cluster start-up {t1 - t0:.2f} s, judging {t2 - t1:.2f} s, concatenation {t3 - t2:.2f} s, "
              f"{sum(counts)} lines in {len(parts)} partitions", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
