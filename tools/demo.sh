#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run the main job on the
# embedded sample.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
# The main job: two sample photos to a feeder-capacity report. The photos carry no scale:
# 0.17 mm/px is estimated from the rice grains: about 7 mm long, 40.7 px (mean largest
# Feret diameter, feedcov measure).
mkdir -p out
./build/feedcov analyze data/images/rice-count-50-640x480-IMG_7802.jpg \
  data/images/red-beans-count-31_640x480-IMG_7804.jpg --scale 0.17 -o out/demo-report --force \
  --belt-width 0.6 --belt-speed 2.0 --areal-density 2.5 --omega 0.5 --sorter-capacity 0.45
echo "feedcov demo: open out/demo-report/report.html (summary.json beside it)"
# The paper's HDPE sample (section 2.4) through the predictor alone:
./build/feedcov predict --feed data/hdpe_paper.json --omega 0.5
