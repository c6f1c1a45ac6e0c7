#!/usr/bin/env bash
# Builds concur with its tests and runs them all (the README's test command).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh
# The test suite under ASan + UBSan and a fuzz smoke run (docs/reliability.md),
# then the Release build and its suite, whose ctest summary closes the output.
./scripts/sanitize.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2
