#!/bin/sh
# Throughput and memory of `concur judge --fast` on ellipsoid grasps (the
# second table of docs/performance.md).  Run after ./scripts/test.sh (it uses
# ./build/concur); the inputs go to ${TMPDIR:-/tmp}.
#   ./scripts/throughput.sh          # 100,000 lines, 1 and 2 threads; 1,000,000 lines, 2 threads
set -eu
cd "$(dirname "$0")/.."
dir=${TMPDIR:-/tmp}
small=$dir/concur-ellipsoid-100k.jsonl
large=$dir/concur-ellipsoid-1m.jsonl
[ -s "$small" ] || python3 scripts/ellipsoid_lines.py 100000 1 > "$small"
[ -s "$large" ] || python3 scripts/ellipsoid_lines.py 1000000 2 > "$large"
run() {  # label, then the judge arguments
  label=$1
  shift
  /usr/bin/time -f "$label: %e s elapsed, %U s user, peak RSS %M KB" ./build/concur judge --fast "$@" > "$dir/concur-throughput.out"
}
# One thread and two, alternated three times: this machine's speed drifts
# between runs, so compare each pair, not the best of each.
for round in 1 2 3; do
  run "100,000 lines, --threads 1 (round $round)" --threads 1 "$small"
  cp "$dir/concur-throughput.out" "$dir/concur-throughput.1"
  run "100,000 lines, --threads 2 (round $round)" --threads 2 "$small"
  cmp -s "$dir/concur-throughput.1" "$dir/concur-throughput.out" && echo "same output, same order"
done
run "1,000,000 lines, --threads 2" --threads 2 "$large"
echo "$(wc -l < "$dir/concur-throughput.out") lines out"
run "1,000,000 lines, --threads 2 --allow-duplicate-ids" --threads 2 --allow-duplicate-ids "$large"
rm -f "$dir/concur-throughput.out" "$dir/concur-throughput.1"
