#!/usr/bin/env bash
# feedcov: speed and memory of feedcov measure on a 24-megapixel photo with about 5000
# particles, against OpenCV's own imread of the same file and ImageJ, in the same run; and
# on the same kind of scene blurred by 1 px (feedcov and imread only).
# Usage: tools/bench_measure.sh [BUILD_DIR] [WORK_DIR] [RUNS]   (not a test; needs
# tools/deps.sh --tools). Prints best-of-RUNS wall time, CPU time and peak memory of each
# program (ImageJ: of min(RUNS, 3)), and the ratios as medians over pairs of runs.
# GPL-3.0-or-later.
set -euo pipefail
B=${1:-build}
W=${2:-/tmp/feedcov-bench}
RUNS=${3:-3}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$W"
# the same scene as PNG, as JPEG without restart markers, and as JPEG with a restart marker
# every MCU row (as camera and phone encoders write them; decoded in bands on all cores)
for f in png:big.png jpg:big.jpg rst:big-rst.jpg; do
  name=${f#*:}
  extra=()
  [[ ${f%%:*} == rst ]] && extra=(--restart-rows 1)
  [[ -s $W/$name ]] || "$B/src/image/feedcov_synth" -o "$W/$name" -t "$W/big.csv" \
    --width 6000 --height 4000 --count 5000 --seed 24 --area-median 700 --area-sigma 0.6 \
    --min-area 150 --colour --gap 6 "${extra[@]}" 2>/dev/null
done
# and a blurred one (1 px), where the automatic ring is chosen on a sample and widened
[[ -s $W/bigblur.jpg ]] || "$B/src/image/feedcov_synth" -o "$W/bigblur.jpg" -t "$W/bigblur.csv" \
  --width 6000 --height 4000 --count 5000 --seed 25 --area-median 700 --area-sigma 0.6 \
  --min-area 150 --colour --gap 8 --blur 1 --restart-rows 1 2>/dev/null
timed() { # command...: prints "wall cpu peak_MB" of one run
  /usr/bin/time -f "%e %U %S %M" -o "$W/time" "$@" >/dev/null 2>&1
  read -r wall user sys rss <"$W/time"
  echo "$wall $(echo "$user + $sys" | bc) $((rss / 1024))"
}
# the machine's speed drifts within seconds, so each comparison is made in pairs of runs one
# right after the other, and the ratio given is the median of the pairs' ratios (with the
# best run of each program beside it)
line() { # label "wall cpu mb" lines on stdin: the best wall's line
  sort -n | head -1 | { read -r w c m; printf '%-34s wall %6.2f s  cpu %6.2f s  peak %5d MB\n' "$1" "$w" "$c" "$m"; }
}
median_ratio() { # file-of-A-lines file-of-B-lines: median of B wall / A wall, pair by pair
  paste -d' ' "$1" "$2" | awk '{ print $4 / $1 }' | sort -g |
    awk '{ v[NR] = $1 } END { printf "%.2f (pairs %.2f-%.2f)", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2, v[1], v[NR] }'
}
javac -cp /usr/share/java/ij.jar -d "$W" "$HERE/imagej/MeasureHull.java" 2>/dev/null || true
echo "6000 x 4000 colour, $(($(grep -vc '^#' "$W/big.csv") - 1)) particles; decoded 72 MB; 2 cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
for name in big-rst.jpg big.jpg big.png bigblur.jpg; do
  f=$W/$name
  truth=$W/big.csv
  [[ $name == bigblur.jpg ]] && truth=$W/bigblur.csv
  : >"$W/a" && : >"$W/b"
  for ((i = 0; i < RUNS; i++)); do
    timed "$B/src/image/feedcov_bench_imread" "$f" 1 >>"$W/a"
    timed "$B/feedcov" measure "$f" -o "$W/m.csv" -q >>"$W/b"
  done
  line "OpenCV imread ($name)" <"$W/a"
  line "feedcov measure ($name)" <"$W/b"
  printf '  feedcov / imread = %s; %s; %s\n' "$(median_ratio "$W/a" "$W/b")" \
    "$(python3 "$HERE/score.py" "$truth" "$W/m.csv" | sed -n 1p)" \
    "$(grep -o 'ring [0-9] px ([a-z]*' "$W/m.csv" | sed 's/ (/, /')"
  if [[ $name == big*.jpg && $name != bigblur.jpg && -x /usr/bin/xvfb-run ]]; then
    : >"$W/c" && : >"$W/d"
    for ((i = 0; i < (RUNS < 3 ? RUNS : 3); i++)); do # 3 pairs at most: 3 s each
      timed "$B/feedcov" measure "$f" -o "$W/m.csv" -q >>"$W/c"
      timed xvfb-run -a java -Xmx8g -cp "/usr/share/java/ij.jar:$W" MeasureHull "$f" Default "$W/ij.csv" >>"$W/d"
    done
    line "ImageJ Analyze Particles ($name)" <"$W/d"
    printf '  ImageJ / feedcov = %s; within ImageJ: %s\n' "$(median_ratio "$W/c" "$W/d")" \
      "$(xvfb-run -a java -Xmx8g -cp "/usr/share/java/ij.jar:$W" MeasureHull "$f" Default "$W/ij.csv" 2>/dev/null |
        sed -n 's/.* particles \([0-9]*\) open \(.*\) s analyze \(.*\) s/reading the file \2 s, the analysis \3 s (\1 blobs)/p')"
  fi
done
