#!/bin/sh
# Throughput and memory of `concur judge --fast` on ellipsoid grasps (the
# second table of docs/performance.md).  Run after ./scripts/test.sh (it uses
# ./build/concur); the inputs go to ${TMPDIR:-/tmp}.
#   ./scripts/throughput.sh [ROUNDS]   # 100,000 lines, 1 and 2 threads alternated
#                                      # ROUNDS times (default 9); the machine's
#                                      # two-core capacity; then 1,000,000 lines
set -eu
cd "$(dirname "$0")/.."
rounds=${1:-9}
dir=${TMPDIR:-/tmp}
small=$dir/concur-ellipsoid-100k.jsonl
large=$dir/concur-ellipsoid-1m.jsonl
out=$dir/concur-throughput.out
[ -s "$small" ] || python3 scripts/ellipsoid_lines.py 100000 1 > "$small"
[ -s "$large" ] || python3 scripts/ellipsoid_lines.py 1000000 2 > "$large"
seconds() {  # elapsed seconds of one run; the judge arguments follow
  /usr/bin/time -f "%e" -o "$dir/concur-throughput.time" ./build/concur judge --fast "$@" > "$out"
  cat "$dir/concur-throughput.time"
}
# This machine's speed drifts between runs (by up to half): compare each
# one-thread run with the two-thread run right after it, not the best of each.
ratios=""
round=1
while [ "$round" -le "$rounds" ]; do
  one=$(seconds --threads 1 "$small")
  cp "$out" "$dir/concur-throughput.1"
  two=$(seconds --threads 2 "$small")
  cmp -s "$dir/concur-throughput.1" "$out" || { echo "round $round: outputs differ" >&2; exit 1; }
  ratio=$(awk -v a="$one" -v b="$two" 'BEGIN { printf "%.2f", a / b }')
  echo "100,000 lines, round $round: 1 thread $one s, 2 threads $two s: ${ratio}x (same output, same order)"
  ratios="$ratios $ratio"
  round=$((round + 1))
done
echo "$ratios" | tr ' ' '\n' | sed '/^$/d' | sort -n |
  awk '{ r[NR] = $1 } END { m = (NR % 2) ? r[(NR + 1) / 2] : (r[NR / 2] + r[NR / 2 + 1]) / 2;
                           printf "2 threads / 1 thread: median %.2fx, range %.2f-%.2fx over %d rounds\n", m, r[1], r[NR], NR }'
# The machine's own two-core capacity, for scale: two independent one-thread
# processes side by side against one alone, then --threads 2 against it.
for round in 1 2 3; do
  one=$(seconds --threads 1 "$small")
  /usr/bin/time -f "%e" -o "$dir/concur-throughput.a" ./build/concur judge --fast --threads 1 "$small" > "$dir/concur-throughput.oa" &
  /usr/bin/time -f "%e" -o "$dir/concur-throughput.b" ./build/concur judge --fast --threads 1 "$small" > "$dir/concur-throughput.ob"
  wait
  two=$(seconds --threads 2 "$small")
  awk -v t1="$one" -v a="$(cat "$dir/concur-throughput.a")" -v b="$(cat "$dir/concur-throughput.b")" -v t2="$two" 'BEGIN {
    cap = (1 / a + 1 / b) * t1
    printf "capacity round %d: one alone %.2f s, two side by side %.2f and %.2f s: %.2fx; --threads 2 %.2f s: %.2fx, %.0f%% of it\n",
           '"$round"', t1, a, b, cap, t2, t1 / t2, 100 * t1 / t2 / cap }'
done
rm -f "$dir/concur-throughput.a" "$dir/concur-throughput.b" "$dir/concur-throughput.oa" "$dir/concur-throughput.ob"
/usr/bin/time -f "1,000,000 lines, --threads 2: %e s elapsed, peak RSS %M KB" ./build/concur judge --fast --threads 2 "$large" > "$out"
echo "$(wc -l < "$out") lines out"
/usr/bin/time -f "1,000,000 lines, --threads 2 --allow-duplicate-ids: %e s elapsed, peak RSS %M KB" \
  ./build/concur judge --fast --threads 2 --allow-duplicate-ids "$large" > "$out"
rm -f "$out" "$dir/concur-throughput.1" "$dir/concur-throughput.time"
