#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run the main job on the
# embedded sample.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
./build/feedcov predict --feed data/hdpe_paper.json --omega 0.5
