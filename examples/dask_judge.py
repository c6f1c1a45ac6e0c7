#!/usr/bin/env python3
"""Judge a JSON Lines corpus in partitions on dask.distributed.

    PYTHONPATH=build/python python3 examples/dask_judge.py grasps.jsonl -o out.jsonl
    PYTHONPATH=build/python python3 examples/dask_judge.py grasps.jsonl --scheduler tcp://host:8786

By default a LocalCluster with --workers worker processes (on this machine;
the workers import concur from the same PYTHONPATH).  Each partition is a
list of lines judged with concur.judge_line, i.e. exactly what `concur judge`
prints; partitions are gathered in order, so N lines in give N lines out, in
order.  As the CLI, a line repeating an earlier line's id becomes an error
line (unless --allow-duplicate-ids).  The exit status is 1 if any line could
not be judged, as for the CLI.
"""

import argparse
import json
import sys


def judge_partition(lines, as_double):
    import concur  # imported on the worker

    return [concur.judge_line(line, as_double) for line in lines]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("input", help="JSON Lines file of grasps")
    ap.add_argument("-o", "--output", help="output file (default: standard output)")
    ap.add_argument("--scheduler", help="address of a running dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--partition", type=int, default=1000, help="lines per partition (default 1000)")
    ap.add_argument("--as-double", action="store_true", help="as concur judge --as-double")
    ap.add_argument("--allow-duplicate-ids", action="store_true", help="as concur judge --allow-duplicate-ids")
    args = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    with open(args.input, encoding="utf-8") as f:
        lines = [l.rstrip("\r\n") for l in f]
    parts = [lines[i:i + args.partition] for i in range(0, len(lines), args.partition)]

    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, host="127.0.0.1")
        client = Client(cluster)
    try:
        futures = client.map(judge_partition, parts, as_double=args.as_double, pure=False)
        results = client.gather(futures)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    out = open(args.output, "w", encoding="utf-8") if args.output else sys.stdout
    failed = 0
    seen = {}  # id text -> first line number, as concur judge checks it
    decoder = json.JSONDecoder()
    number = 0
    for part in results:
        for line in part:
            number += 1
            if not args.allow_duplicate_ids and line.startswith('{"id":'):
                end = decoder.raw_decode(line, 6)[1]
                id_text = line[6:end]
                if id_text != "null":
                    if id_text in seen:
                        message = (f"id: {id_text} repeats the id of line {seen[id_text]}"
                                   " (ids must be unique in a stream)")
                        line = '{"id":' + id_text + ',"error":' + json.dumps(message, ensure_ascii=False) + "}"
                    else:
                        seen[id_text] = number
            failed += "error" in json.loads(line)
            out.write(line + "\n")
    if out is not sys.stdout:
        out.close()
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
