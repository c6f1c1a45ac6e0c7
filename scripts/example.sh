#!/usr/bin/env bash
# The main job: the paper's ellipsoid example judged by `concur judge`, as a table.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2 --target concur_cli paper_table >/dev/null
./build/concur judge examples/data/paper_ellipsoid.jsonl | ./build/examples/paper_table
