#!/usr/bin/env bash
# feedcov: how analyze's time splits between measuring and statistics (issue 20's target:
# on 100 photos of 500 particles, less time on statistics than on measuring).
# Renders PHOTOS scenes of 500 particles (feedcov_synth, 2600 x 1950 grey PNGs of polygons,
# seeds 1..PHOTOS; kept in WORK_DIR and reused; polygons only, since the synthetic discs
# measure with shape factor exactly 1, for which the lognormal fit of s - 1 is refused and
# analyze leaves the fit out), runs `feedcov analyze` on all of them
# RUNS times (defaults: all cores, 200 bootstrap resamples, 999 goodness-of-fit
# resamples), and prints the stage times of summary.json's "seconds" object (wall clock):
# measure (decoding and measuring every photo, writing and reading back the table), fit
# (fc_fit_sample: fits, p-values, the prediction's bootstrap), bootstrap (every figure's
# intervals), plots (the plots with the curves' bootstrap band) and report (report.html,
# which embeds every overlay), and statistics (fit + bootstrap + plots) / measure.
# With THREADS=1 in the environment, also one run on one thread.
# Usage: tools/bench_analyze.sh [BUILD_DIR] [WORK_DIR] [RUNS] [PHOTOS]. GPL-3.0-or-later.
set -euo pipefail
B=${1:-build}
W=${2:-/tmp/feedcov-bench-analyze}
RUNS=${3:-3}
PHOTOS=${4:-100}
FC=$B/feedcov
SYNTH=$B/src/image/feedcov_synth
[[ -x $FC && -x $SYNTH ]] || { echo "bench_analyze: build $FC and $SYNTH first" >&2; exit 2; }
mkdir -p "$W/photos"
for i in $(seq 1 "$PHOTOS"); do
  f=$(printf '%s/photos/p%03d.png' "$W" "$i")
  [[ -s $f ]] || "$SYNTH" -o "$f" -t "$f.truth.csv" --count 500 --seed "$i" --width 2600 --height 1950 \
    --ellipses 0 2>/dev/null
done
mapfile -t imgs < <(ls "$W"/photos/p*.png | head -n "$PHOTOS")
truth=$(cat "$W"/photos/p*.png.truth.csv | grep -c '^[0-9]' || true)
echo "$PHOTOS photos, $truth particles drawn; $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
stats() { # summary.json -> a line of the stage times
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); t = s['seconds']
st = t['fit'] + t['bootstrap'] + t['plots']
print('%-10s %6d %8.2f %7.2f %9.2f %6.2f %7.2f %11.2f %7.3f' % (
    sys.argv[2], s['n_particles'], t['measure'], t['fit'], t['bootstrap'], t['plots'],
    t['report'], st, st / t['measure']))
if 'fit' not in s:
    print('bench_analyze: no fit (%s)' % s['left_out'][0], file=sys.stderr)
    sys.exit(1)
PY
}
echo "run        particles measure    fit bootstrap  plots  report  statistics  stat/measure"
one() { # label options...
  local label=$1
  shift
  rm -rf "$W/out"
  /usr/bin/time -f "%e s wall, %U s user, %S s system" -o "$W/time" \
    "$FC" analyze "${imgs[@]}" --scale 0.1 -o "$W/out" -q "$@"
  stats "$W/out/summary.json" "$label"
  echo "           ($(cat "$W/time"))"
}
for r in $(seq 1 "$RUNS"); do
  one "run $r"
done
if [[ ${THREADS:-} == 1 ]]; then
  one "1 thread" --threads 1
fi
