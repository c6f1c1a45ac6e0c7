#!/usr/bin/env bash
# The whole GoogleTest suite under ASan + UBSan (build-asan), the threaded
# stream's tests under TSan (build-tsan), then a short libFuzzer smoke run of
# the three harnesses (build-fuzz, clang).  Called by scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
common=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCONCUR_SANITIZE=address,undefined -DCONCUR_BUILD_PYTHON=OFF
        -DCONCUR_BUILD_BENCHMARKS=OFF -DCONCUR_USE_TCMALLOC=OFF -DCONCUR_PACKAGE_TEST=OFF)
cmake -S . -B build-asan "${common[@]}"
cmake --build build-asan -j2
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build-asan --output-on-failure -j2

# judge_stream's threads (the input lock, the commit lock, the one writing
# thread) under ThreadSanitizer: the io tests, which run streams in 1, 2 and
# 3 threads, on both paths, including a failing read.  One suppression, a
# status flag inside CGAL CORE (tests/tsan.supp says why).
cmake -S . -B build-tsan "${common[@]/address,undefined/thread}" -DCONCUR_BUILD_EXAMPLES=OFF -DCONCUR_BUILD_TOOLS=OFF
cmake --build build-tsan -j2 --target test_io
TSAN_OPTIONS="halt_on_error=1 suppressions=$PWD/tests/tsan.supp" ./build-tsan/tests/test_io --gtest_brief=1

CXX=clang++ cmake -S . -B build-fuzz "${common[@]}" -DCONCUR_BUILD_FUZZERS=ON -DCONCUR_BUILD_TESTS=OFF \
  -DCONCUR_BUILD_EXAMPLES=OFF -DCONCUR_BUILD_TOOLS=OFF
cmake --build build-fuzz -j2
# A fixed seed and run count: the smoke run is reproducible (a crash found here
# is found again by the same command).
work=$(mktemp -d)
for f in judge_line:json:4096:20000 api_doubles:doubles:152:600 shapes:shapes:64:1500; do
  IFS=: read -r name corpus len runs <<<"$f"
  mkdir -p "$work/$name"
  ./build-fuzz/tests/fuzz/fuzz_$name -seed=1 -runs="$runs" -timeout=20 -rss_limit_mb=4096 -max_len="$len" \
    -artifact_prefix="$work/" "$work/$name" "tests/fuzz/corpus_$corpus" > "$work/$name.log" 2>&1 ||
    { tail -n 40 "$work/$name.log"; exit 1; }
  tail -n 1 "$work/$name.log"
done
rm -rf "$work"
