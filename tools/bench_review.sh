#!/usr/bin/env bash
# Benchmark of report.html's review (issue 22): a report of 20 photos and about 10,000
# particles (20 copies of data/images/barton_creek_image.jpg, 534 particles each), its size
# with and without the review (the part between the review's markers), and the time of an
# edit in headless chromium (tools/bench_review.mjs), RUNS times. Not a test.
# Usage: tools/bench_review.sh [BUILD_DIR] [RUNS]   (needs tools/deps.sh --test)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
RUNS=${2:-3}
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
for i in $(seq -w 1 20); do cp data/images/barton_creek_image.jpg "$W/photo$i.jpg"; done
"$B/feedcov" analyze "$W"/photo*.jpg --scale 0.1 --belt-width 1 --belt-speed 2 \
  --sample-mass 1 --bootstrap 20 --gof-resamples 19 -q -o "$W/r"
total=$(stat -c %s "$W/r/report.html")
review=$(sed -n '/^<!-- review -->$/,/^<!-- \/review -->$/p' "$W/r/report.html" | wc -c)
wasm=$(grep -o 'id=fc-review-wasm>[^<]*' "$W/r/report.html" | wc -c)
data=$(grep -o 'id=fc-review-data>[^<]*' "$W/r/report.html" | wc -c)
echo "report.html: $total bytes; the review $review bytes (predictor $wasm, particle data $data):" \
  "$(awk -v r="$review" -v t="$total" 'BEGIN{printf "%.1f", 100 * r / (t - r)}') % over the page without it"
for _ in $(seq "$RUNS"); do node tools/bench_review.mjs "$W/r/report.html" 40; done
