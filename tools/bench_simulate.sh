#!/usr/bin/env bash
# Builds (Release) and runs the simulator benchmark; prints Markdown tables (README, "Simulation").
# Usage: tools/bench_simulate.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build-bench -j"$(nproc)" --target bench_simulate >/dev/null
./build-bench/bench_simulate "$@"
