#!/usr/bin/env bash
# Determinism (issue 7): the same inputs and seed give byte-identical outputs across runs
# and thread counts: predict --json, fit --json (seeded bootstrap), simulate --json
# (seeded, --threads 1, 2, 3), measure's CSV and analyze's report folder (--threads 1, 2,
# 0 = all cores, and OpenCV's default pool limited by OPENCV_FOR_THREADS_NUM=1), compare's
# JSON on reports made with different thread counts; with feedcov_synth, also a 1600 x
# 1200 JPEG with a restart marker every MCU row, which is decoded in bands on all cores.
#
# What legitimately differs from run to run, and is normalised before comparing:
#   - feedcov fit --json: "seconds" of each bootstrap step (bootstrap.steps[].seconds,
#     CPU time) -> 0;
#   - feedcov measure CSV and analyze particles.csv: the per-image comment line's
#     "decode X s, measure Y s (background A, mask B, blobs C, particles D)" ->
#     "decode - s, measure - s (-)";
#   - analyze summary.json: the stages' wall-clock times (its "seconds" object) -> 0.
# Nothing else is normalised. (Not compared at all: the text tables of fit, whose "cpu s"
# column is the same timing, and of simulate, whose first line gives the run time and
# drops per second; analyze's report.html, plots and overlays carry no timings and are
# compared as they are.)
# Usage: determinism.sh FEEDCOV DATA_DIR WORK_DIR [FEEDCOV_SYNTH]
set -u
FC=$1
D=$2
W=$3
SYNTH=${4:-}
rm -rf "$W" && mkdir -p "$W"
source "$(dirname "$0")/ci.sh"
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }

# same WHAT A B: files A and B are byte-identical and not empty
same() {
  if [[ ! -s "$2" || ! -s "$3" ]]; then
    bad "$1: missing or empty output ($2, $3)"
  elif cmp -s "$2" "$3"; then
    ok
  else
    bad "$1: $2 and $3 differ"; diff "$2" "$3" | head -6
  fi
}
# differ WHAT A B: A and B differ (the seed must matter, or the comparison proves nothing)
differ() {
  if cmp -s "$2" "$3"; then bad "$1: $2 and $3 are identical"; else ok; fi
}
# run OUT command...: stdout to OUT; the command must succeed
run() {
  local out=$1
  shift
  if ! "$@" >"$out" 2>"$W/err"; then
    bad "exit $? from: $*"; head -3 "$W/err"
  fi
}
norm_fit() { sed -E 's/("seconds":[[:space:]]*)[-+0-9.eE]+/\10/' "$1" >"$1.norm"; }
norm_summary() {
  sed -E '/"seconds":[[:space:]]*\{/,/\}/ s/(":[[:space:]]*)[-+0-9.eE]+/\10/' "$1" >"$1.norm"
}
norm_csv() {
  sed -E -e 's/decode [0-9.]+ s, measure [0-9.]+ s/decode - s, measure - s/' \
    -e 's/\(background [0-9.]+, mask [0-9.]+, blobs [0-9.]+, particles [0-9.]+\)/(-)/' "$1" >"$1.norm"
}

# ---- a particle table (fixed-seed awk) for predict, fit and simulate --sample ----
awk 'BEGIN { srand(11); pi = atan2(0, -1); print "area,hull_perimeter,weight";
  for (i = 1; i <= 400; i++) {
    z1 = sqrt(-2 * log(1 - rand())) * cos(2 * pi * rand());
    z2 = sqrt(-2 * log(1 - rand())) * cos(2 * pi * rand());
    a = exp(3.9 + 0.6 * z1); s = 1 + exp(-2.1 + 0.62 * z2);
    printf "%.9g,%.9g,%.3f\n", a, s * sqrt(4 * pi * a), 0.5 + rand() } }' >"$W/p.csv"

# ---- predict --json, twice each ----
for k in 1 2; do
  run "$W/pl$k.json" "$FC" predict --lognormal 3.9,0.6,-2.1,0.62 --omega 0.5 --curve 20 --json
  run "$W/pf$k.json" "$FC" predict --feed "$D/hdpe_paper.json" --plane-area 1e5 --count 800 --json
  run "$W/pm$k.json" "$FC" predict --mixture "$D/paper_mixture.csv" --per-type --omega 0.3 --json
  run "$W/pp$k.json" "$FC" predict --particles "$W/p.csv" --per-type --curve 10 --json
done
same "predict --lognormal --json" "$W/pl1.json" "$W/pl2.json"
same "predict --feed --plane-area --json" "$W/pf1.json" "$W/pf2.json"
same "predict --mixture --per-type --json" "$W/pm1.json" "$W/pm2.json"
same "predict --particles --json" "$W/pp1.json" "$W/pp2.json"

# ---- fit --json with a seeded bootstrap, twice; another seed differs ----
for k in 1 2; do
  run "$W/f$k.json" "$FC" fit "$W/p.csv" --json --seed 5 --bootstrap 60 --gof-resamples 49
  norm_fit "$W/f$k.json"
done
run "$W/f3.json" "$FC" fit "$W/p.csv" --json --seed 6 --bootstrap 60 --gof-resamples 49
norm_fit "$W/f3.json"
same "fit --json --seed 5 (timings normalised)" "$W/f1.json.norm" "$W/f2.json.norm"
# the same on 1, 2 and 3 threads (a weighted table; --gof-stop 5 stops some p-values early)
for t in 1 2 3; do
  run "$W/ft$t.json" "$FC" fit "$W/p.csv" --json --seed 5 --bootstrap 60 --gof-resamples 199 \
    --gof-stop 5 --threads $t
  norm_fit "$W/ft$t.json"
done
same "fit --threads 1 vs 2 (timings normalised)" "$W/ft1.json.norm" "$W/ft2.json.norm"
same "fit --threads 1 vs 3 (timings normalised)" "$W/ft1.json.norm" "$W/ft3.json.norm"
differ "fit --json --seed 5 vs --seed 6" "$W/f1.json.norm" "$W/f3.json.norm"
# the normalisation touched only the timing lines
if [[ $(diff "$W/f1.json" "$W/f1.json.norm" | grep -c '^[<>]' || true) -eq \
      $(( 2 * $(grep -c '"seconds"' "$W/f1.json") )) && $(grep -c '"seconds"' "$W/f1.json") -ge 1 ]]; then
  ok
else
  bad "fit: the normalisation changed more than the \"seconds\" lines"
fi

# ---- simulate --json --seed, threads 1, 2, 3 (over 4 replicas), run twice with 2 ----
sim() { run "$1" "$FC" simulate "${@:2}" --drops 3000 --replicas 4 --points 5 --seed 9 --json; }
sim "$W/s1.json" --rect 1x2 --disc 1.5 --threads 1
sim "$W/s2.json" --rect 1x2 --disc 1.5 --threads 2
sim "$W/s2b.json" --rect 1x2 --disc 1.5 --threads 2
sim "$W/s3.json" --rect 1x2 --disc 1.5 --threads 3
same "simulate --threads 1 vs 2" "$W/s1.json" "$W/s2.json"
same "simulate --threads 2, twice" "$W/s2.json" "$W/s2b.json"
same "simulate --threads 1 vs 3" "$W/s1.json" "$W/s3.json"
sim "$W/sl1.json" --lognormal 3.9,0.6,-2.1,0.62 --lognormal-types 40 --ellipse-vertices 32 --threads 1
sim "$W/sl2.json" --lognormal 3.9,0.6,-2.1,0.62 --lognormal-types 40 --ellipse-vertices 32 --threads 2
same "simulate --lognormal --threads 1 vs 2" "$W/sl1.json" "$W/sl2.json"
sim "$W/ss1.json" --sample "$W/p.csv" --ellipse-vertices 16 --threads 1
sim "$W/ss2.json" --sample "$W/p.csv" --ellipse-vertices 16 --threads 2
same "simulate --sample --threads 1 vs 2" "$W/ss1.json" "$W/ss2.json"
run "$W/s4.json" "$FC" simulate --rect 1x2 --disc 1.5 --drops 3000 --replicas 4 --points 5 --seed 10 --json
differ "simulate --seed 9 vs 10" "$W/s1.json" "$W/s4.json"

# ---- measure and analyze (builds with the image front end) ----
if "$FC" measure --help >/dev/null 2>&1; then
  I=$D/images
  rice=$I/rice-count-50-640x480-IMG_7802.jpg
  beans=$I/red-beans-count-31_640x480-IMG_7804.jpg
  for t in 1 2 0; do
    run "$W/m$t.log" "$FC" measure "$rice" "$beans" --scale 0.17 --threads "$t" -o "$W/m$t.csv" -q
    norm_csv "$W/m$t.csv"
  done
  run "$W/md.log" env OPENCV_FOR_THREADS_NUM=1 "$FC" measure "$rice" "$beans" --scale 0.17 \
    -o "$W/md.csv" -q
  norm_csv "$W/md.csv"
  same "measure --threads 1 vs 2 (timings normalised)" "$W/m1.csv.norm" "$W/m2.csv.norm"
  same "measure --threads 1 vs 0" "$W/m1.csv.norm" "$W/m0.csv.norm"
  same "measure --threads 1 vs OPENCV_FOR_THREADS_NUM=1" "$W/m1.csv.norm" "$W/md.csv.norm"
  if [[ $(grep -vc '^#' "$W/m1.csv") -ge 70 ]]; then ok; else bad "measure: too few rows in $W/m1.csv"; fi

  # a JPEG with restart markers, over a megapixel: the banded parallel decoding
  if [[ -n "$SYNTH" && -x "$SYNTH" ]]; then
    if "$SYNTH" -o "$W/rst.jpg" -t "$W/rst_truth.csv" --width 1600 --height 1200 --count 150 \
      --seed 5 --colour --restart-rows 1 >/dev/null 2>&1; then
      for t in 1 2 0; do
        run "$W/j$t.log" "$FC" measure "$W/rst.jpg" --threads "$t" -o "$W/j$t.csv" -q
        norm_csv "$W/j$t.csv"
      done
      same "measure, banded JPEG, --threads 1 vs 2" "$W/j1.csv.norm" "$W/j2.csv.norm"
      same "measure, banded JPEG, --threads 1 vs 0" "$W/j1.csv.norm" "$W/j0.csv.norm"
      if [[ $(grep -vc '^#' "$W/j1.csv") -ge 141 ]]; then ok; else bad "banded JPEG: too few rows"; fi
    else
      bad "feedcov_synth failed"
    fi
  fi

  # the report folders: run k in $W/rk/ (relative paths, so that names agree)
  for t in 1 2 3 0; do
    mkdir -p "$W/r$t"
    (cd "$W/r$t" && "$FC" analyze "$rice" "$beans" --scale 0.17 --bootstrap 40 --seed 4 \
      --threads "$t" -o a >/dev/null 2>&1 &&
      "$FC" analyze "$beans" --scale 0.17 --bootstrap 40 --seed 4 --threads "$t" -o b \
        >/dev/null 2>&1 &&
      "$FC" compare a b --bootstrap 40 --permutations 99 --seed 4 -o c >/dev/null 2>&1) ||
      bad "analyze/compare --threads $t failed"
    norm_csv "$W/r$t/a/particles.csv"
    norm_summary "$W/r$t/a/summary.json"
  done
  for t in 2 3 0; do
    same "analyze summary.json, --threads 1 vs $t (timings normalised)" \
      "$W/r1/a/summary.json.norm" "$W/r$t/a/summary.json.norm"
    same "analyze particles.csv, --threads 1 vs $t (timings normalised)" \
      "$W/r1/a/particles.csv.norm" "$W/r$t/a/particles.csv.norm"
    same "analyze report.html, --threads 1 vs $t" "$W/r1/a/report.html" "$W/r$t/a/report.html"
    same "compare compare.json, --threads 1 vs $t" "$W/r1/c/compare.json" "$W/r$t/c/compare.json"
    same "compare compare.html, --threads 1 vs $t" "$W/r1/c/compare.html" "$W/r$t/c/compare.html"
    # every other file of the report folders (plots, overlays) as it is
    while IFS= read -r f; do
      same "analyze $f, --threads 1 vs $t" "$W/r1/a/$f" "$W/r$t/a/$f"
    done < <(cd "$W/r1/a" && find . -type f ! -name 'particles.csv*' ! -name 'summary.json*' \
      ! -name report.html | sort)
  done
  differ "analyze: the two reports of a run differ" "$W/r1/a/summary.json" "$W/r1/b/summary.json"
else
  fc_missing "feedcov measure (OpenCV: not in this build); measure, analyze, compare" || fail=$((fail + 1))
fi

echo "determinism: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
