#!/usr/bin/env bash
# The whole GoogleTest suite under ASan + UBSan (build-asan), then a short
# libFuzzer smoke run of both harnesses (build-fuzz, clang).  Called by
# scripts/test.sh; FUZZ_SECONDS sets the smoke run's length per harness.
set -euo pipefail
cd "$(dirname "$0")/.."
common=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONCUR_SANITIZE=address,undefined -DCONCUR_BUILD_PYTHON=OFF
        -DCONCUR_BUILD_BENCHMARKS=OFF -DCONCUR_USE_TCMALLOC=OFF -DCONCUR_PACKAGE_TEST=OFF)
cmake -S . -B build-asan "${common[@]}"
cmake --build build-asan -j2
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build-asan --output-on-failure -j2

CXX=clang++ cmake -S . -B build-fuzz "${common[@]}" -DCONCUR_BUILD_FUZZERS=ON -DCONCUR_BUILD_TESTS=OFF \
  -DCONCUR_BUILD_EXAMPLES=OFF -DCONCUR_BUILD_TOOLS=OFF
cmake --build build-fuzz -j2
seconds=${FUZZ_SECONDS:-45}
work=$(mktemp -d)
for f in judge_line:json:4096 api_doubles:doubles:152; do
  IFS=: read -r name corpus len <<<"$f"
  mkdir -p "$work/$name"
  ./build-fuzz/tests/fuzz/fuzz_$name -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 -max_len="$len" \
    -artifact_prefix="$work/" "$work/$name" "tests/fuzz/corpus_$corpus" 2>&1 | tail -n 3
done
rm -rf "$work"
echo "sanitizers and fuzz smoke: 0 failed"
