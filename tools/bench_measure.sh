#!/usr/bin/env bash
# feedcov: speed and memory of feedcov measure on a 24-megapixel photo with about 5000
# particles, against OpenCV's own imread of the same file and ImageJ, in the same run.
# Usage: tools/bench_measure.sh [BUILD_DIR] [WORK_DIR] [RUNS]   (not a test; needs
# tools/deps.sh --tools). Prints best-of-RUNS wall time, CPU time and peak memory (ImageJ:
# best of min(RUNS, 3)).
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
best() { # label command... : best wall of RUNS, with its CPU time and peak RSS
  local label=$1 bw=999999 line=""
  shift
  for ((i = 0; i < RUNS; i++)); do
    /usr/bin/time -f "%e %U %S %M" -o "$W/time" "$@" >/dev/null 2>&1
    read -r wall user sys rss <"$W/time"
    if (($(echo "$wall < $bw" | bc))); then
      bw=$wall
      line=$(printf '%-34s wall %6.2f s  cpu %6.2f s  peak %5d MB' "$label" "$wall" \
        "$(echo "$user + $sys" | bc)" $((rss / 1024)))
    fi
  done
  echo "$line"
  echo "$bw" >"$W/last"
}
javac -cp /usr/share/java/ij.jar -d "$W" "$HERE/imagej/MeasureHull.java" 2>/dev/null || true
echo "6000 x 4000 colour, $(($(grep -vc '^#' "$W/big.csv") - 1)) particles; decoded 72 MB; 2 cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
for name in big-rst.jpg big.jpg big.png; do
  f=$W/$name
  ext=$name
  best "OpenCV imread ($ext)" "$B/src/image/feedcov_bench_imread" "$f" 1
  ir=$(cat "$W/last")
  best "feedcov measure ($ext)" "$B/feedcov" measure "$f" -o "$W/m.csv" -q
  fm=$(cat "$W/last")
  printf '  feedcov / imread = %.2f; %s\n' "$(echo "$fm / $ir" | bc -l)" \
    "$(python3 "$HERE/score.py" "$W/big.csv" "$W/m.csv" | sed -n 1p)"
  if [[ $ext == *.jpg && -x /usr/bin/xvfb-run ]]; then
    RUNS_SAVE=$RUNS
    RUNS=$((RUNS < 3 ? RUNS : 3)) # best of 3 at most: 3 s each
    best "ImageJ Analyze Particles ($ext)" xvfb-run -a java -Xmx8g -cp "/usr/share/java/ij.jar:$W" \
      MeasureHull "$f" Default "$W/ij.csv"
    RUNS=$RUNS_SAVE
    printf '  ImageJ / feedcov = %.2f; within ImageJ: %s\n' "$(echo "$(cat "$W/last") / $fm" | bc -l)" \
      "$(xvfb-run -a java -Xmx8g -cp "/usr/share/java/ij.jar:$W" MeasureHull "$f" Default "$W/ij.csv" 2>/dev/null |
        sed -n 's/.* particles \([0-9]*\) open \(.*\) s analyze \(.*\) s/reading the file \2 s, the analysis \3 s (\1 blobs)/p')"
  fi
done
