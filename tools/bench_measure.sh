#!/usr/bin/env bash
# feedcov: speed and memory of feedcov measure on 24-megapixel photos with 5000 particles
# against OpenCV's own imread of the same file, in the same run: the four cases of issue 20,
# a grey and a colour scene, each as a JPEG (q95, a restart marker every MCU row, as camera
# and phone encoders write them) and as a PNG. With FULL=1 also the colour JPEG without
# restart markers, the colour scene blurred by 1 px, and ImageJ on the colour JPEGs.
# Usage: tools/bench_measure.sh [BUILD_DIR] [WORK_DIR] [RUNS]   (not a test; FULL=1 needs
# tools/deps.sh --tools). Prints, per file, best-of-RUNS wall time, CPU time and peak memory
# of each program, the ratio feedcov / imread as the median over pairs of runs made one right
# after the other (with the range of the pairs), and feedcov's peak memory over the decoded
# 8-bit image. The scenes are made once and kept in WORK_DIR.
# GPL-3.0-or-later.
set -euo pipefail
B=${1:-build}
W=${2:-/tmp/feedcov-bench}
RUNS=${3:-3}
FULL=${FULL:-0}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$W"
synth() { # name truth-file seed extra-options...
  local name=$1 truth=$2 seed=$3
  shift 3
  [[ -s $W/$name ]] || "$B/src/image/feedcov_synth" -o "$W/$name" -t "$W/$truth" \
    --width 6000 --height 4000 --count 5000 --seed "$seed" --area-median 700 --area-sigma 0.6 \
    --min-area 150 --gap 6 "$@" 2>/dev/null
}
# one scene per colour kind, written as PNG and as JPEG (the same particles: the same seed)
synth grey-rst.jpg grey.csv 24 --restart-rows 1
synth grey.png grey.csv 24
synth big-rst.jpg big.csv 24 --colour --restart-rows 1
synth big.png big.csv 24 --colour
files="grey-rst.jpg grey.png big-rst.jpg big.png"
if [[ $FULL == 1 ]]; then
  synth big.jpg big.csv 24 --colour
  # blurred by 1 px, where the automatic ring is chosen on a sample and widened
  synth bigblur.jpg bigblur.csv 25 --colour --gap 8 --blur 1 --restart-rows 1
  files="$files big.jpg bigblur.jpg"
fi
timed() { # command...: prints "wall cpu peak_MB" of one run
  /usr/bin/time -f "%e %U %S %M" -o "$W/time" "$@" >/dev/null 2>&1
  read -r wall user sys rss <"$W/time"
  echo "$wall $(echo "$user + $sys" | bc) $((rss / 1024))"
}
# the machine's speed drifts within seconds, so each comparison is made in pairs of runs one
# right after the other, and the ratio given is the median of the pairs' ratios (with the
# best run of each program beside it)
line() { # label "wall cpu mb" lines on stdin: the best wall's line, and the walls' range
  sort -n | awk -v l="$1" '{ w[NR] = $1; c[NR] = $2; m[NR] = $3 }
    END { printf "%-34s wall %6.2f s (%.2f-%.2f)  cpu %6.2f s  peak %5d MB\n", l, w[1], w[1], w[NR], c[1], m[1] }'
}
median_ratio() { # file-of-A-lines file-of-B-lines: median of B wall / A wall, pair by pair
  paste -d' ' "$1" "$2" | awk '{ print $4 / $1 }' | sort -g |
    awk '{ v[NR] = $1 } END { printf "%.2f (pairs %.2f-%.2f)", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2, v[1], v[NR] }'
}
[[ $FULL == 1 ]] && { javac -cp /usr/share/java/ij.jar -d "$W" "$HERE/imagej/MeasureHull.java" 2>/dev/null || true; }
echo "6000 x 4000, $(($(grep -vc '^#' "$W/big.csv") - 1)) particles; $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
for name in $files; do
  f=$W/$name
  truth=$W/big.csv ch=3
  [[ $name == grey* ]] && truth=$W/grey.csv ch=1
  [[ $name == bigblur.jpg ]] && truth=$W/bigblur.csv
  decoded_mb=$(echo "6000 * 4000 * $ch / 1048576" | bc -l)
  : >"$W/a" && : >"$W/b"
  for ((i = 0; i < RUNS; i++)); do
    timed "$B/src/image/feedcov_bench_imread" "$f" 1 >>"$W/a"
    timed "$B/feedcov" measure "$f" -o "$W/m.csv" -q >>"$W/b"
  done
  line "OpenCV imread ($name)" <"$W/a"
  line "feedcov measure ($name)" <"$W/b"
  peak=$(sort -n "$W/b" | head -1 | cut -d' ' -f3)
  printf '  feedcov / imread = %s; peak / decoded %.0f MB = %.2f; %s; %s\n' "$(median_ratio "$W/a" "$W/b")" \
    "$decoded_mb" "$(echo "$peak / $decoded_mb" | bc -l)" \
    "$(python3 "$HERE/score.py" "$truth" "$W/m.csv" | sed -n 1p)" \
    "$(grep -o 'ring [0-9] px ([a-z]*' "$W/m.csv" | sed 's/ (/, /')"
  printf '  stages: %s\n' "$(grep -o 'decode [0-9.]* s, measure .*' "$W/m.csv")"
  if [[ $FULL == 1 && $name == big*.jpg && $name != bigblur.jpg && -x /usr/bin/xvfb-run ]]; then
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
