#!/usr/bin/env bash
# Golden outputs of the main commands: what feedcov prints and writes for small fixed
# inputs is compared byte for byte with the files in tests/cli/golden/, so that a change
# of layout or code that should change nothing is shown to change nothing.
#
# The cases (one golden file each, named by the file in tests/cli/golden/):
#   predict_feed.txt         predict --feed (the table)
#   predict_lognormal.json   predict --lognormal --omega --curve --json
#   predict_mixture.json     predict --mixture --per-type --omega --json
#   predict_particles.json   predict --particles --curve --json
#   predict_finite.json      predict --shape-factor --plane-area --count --json
#   fit.txt, fit.json        fit of particles.csv (seeded bootstrap, few resamples)
#   simulate.txt, simulate.json   simulate of a rectangle and disc mixture (seeded)
#   simulate_outlines.json   simulate --particles with the outlines measure wrote
#   measure_coins.csv        measure of data/images/coins.png (PNG, px units)
#   measure_rice.csv         measure of the rice photo (JPEG, --scale)
#   measure_rice.outlines    measure --outlines of the rice photo
#   analyze_summary.json, analyze_particles.csv, analyze_report.html
#                            analyze of the rice photo with a feeder
#   compare.json, compare.html   compare of that report and one of gravel.png
#
# What is masked, and nothing else: timings (fit's "seconds" -> 0 and its "cpu s" column
# -> "-"; analyze summary.json's "seconds" object, its stages' times, -> 0; simulate's run
# time and rate on its first line -> "-"; measure's "decode X s, measure Y s (background
# ..)" -> "decode - s, measure - s (-)"), and the embedded PNG and
# SVG pictures of the HTML pages (data: URIs -> "data:-"), which depend on the versions of
# PLplot, cairo and libpng rather than on feedcov. Paths need no masking: the inputs are
# linked into the work folder and named relative to it.
#
# particles.csv (in tests/cli/golden/inputs/) was drawn once from lognormals (fixed-seed
# awk) and is checked in, so that no awk's random numbers enter the test.
#
# Regenerating: when a change is meant to change an output, regenerate only the files it
# changes and say in the commit message why they changed (which output, what differs and
# why that is right); a regeneration without a reason is not accepted. From the top of
# the tree, after building:
#   tests/cli/golden.sh build/feedcov data /tmp/golden 1 --update fit.json fit.txt
# (--update with no names regenerates every file; then check `git diff tests/cli/golden`).
#
# Without PLplot or libpng (PLOTS=0) the pages have no pictures and the two HTML files are
# left out (under CI that fails, see ci.sh).
#
# Usage: golden.sh FEEDCOV DATA_DIR WORK_DIR PLOTS [--update [NAME...]]
set -u
FC=$(realpath "$1")
D=$(realpath "$2")
W=$3
PLOTS=$4
shift 4
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/ci.sh"
G=$HERE/golden
update=0
names=()
if [[ ${1:-} == --update ]]; then
  update=1
  shift
  names=("$@")
fi
rm -rf "$W" && mkdir -p "$W/out" && cd "$W" || exit 1
fail=0
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }

ln -s "$D/hdpe_paper.json" hdpe.json
ln -s "$D/paper_mixture.csv" mixture.csv
ln -s "$D/images/coins.png" coins.png
ln -s "$D/images/rice-count-50-640x480-IMG_7802.jpg" rice.jpg
ln -s "$D/images/gravel.png" gravel.png
cp "$G/inputs/particles.csv" particles.csv

# run NAME command...: stdout into out/NAME; the command must succeed and print something
run() {
  local name=$1
  shift
  if ! "$@" >"out/$name" 2>"out/$name.err"; then
    bad "$name: exit $? from: $*"
    head -3 "out/$name.err"
  elif [[ ! -s "out/$name" ]]; then
    bad "$name: no output from: $*"
  fi
}
# keep NAME FILE: a file a command wrote becomes out/NAME
keep() {
  if [[ -s "$2" ]]; then cp "$2" "out/$1"; else bad "$1: $2 missing or empty"; fi
}
mask_fit_json() { sed -E 's/("seconds":[[:space:]]*)[-+0-9.eE]+/\10/'; }
mask_summary() { sed -E '/"seconds":[[:space:]]*\{/,/\}/ s/(":[[:space:]]*)[-+0-9.eE]+/\10/'; }
mask_fit_txt() { sed -E 's/^( +[0-9]+ +)[0-9.]+( +\[)/\1-\2/'; }
mask_sim_txt() { sed -E '1s/\([0-9.]+ s, [-+0-9.e]+ drops\/s\)/(- s, - drops\/s)/'; }
mask_csv() {
  sed -E -e 's/decode [0-9.]+ s, measure [0-9.]+ s/decode - s, measure - s/' \
    -e 's/\(background [0-9.]+, mask [0-9.]+, blobs [0-9.]+, particles [0-9.]+\)/(-)/'
}
# (report.html's review, issue 22, between its markers: the predictor, script and data,
# which tests/cli/wasm.sh and review_browser.sh test, and which a build without
# emscripten has not)
mask_html() {
  sed -E 's#data:image/(png|svg\+xml);base64,[A-Za-z0-9+/=]*#data:-#g' |
    sed '/^<!-- review -->$/,/^<!-- \/review -->$/{/^<!-- review -->$/b;/^<!-- \/review -->$/b;d}'
}
# masked NAME FILTER: out/NAME through FILTER, in place
masked() {
  [[ -f "out/$1" ]] || return
  "$2" <"out/$1" >"out/$1.m" && mv "out/$1.m" "out/$1"
}

# ---- predict ----
run predict_feed.txt "$FC" predict --feed hdpe.json --omega 0.5
run predict_lognormal.json "$FC" predict --lognormal 3.9,0.6,-2.1,0.62 --omega 0.5 --curve 20 --json
run predict_mixture.json "$FC" predict --mixture mixture.csv --per-type --omega 0.3 --json
run predict_particles.json "$FC" predict --particles particles.csv --curve 10 --json
run predict_finite.json "$FC" predict --shape-factor 1 --plane-area 1e4 --count 500 --json

# ---- fit ----
fitargs=(particles.csv --bootstrap 40 --gof-resamples 99 --seed 3)
run fit.txt "$FC" fit "${fitargs[@]}"
masked fit.txt mask_fit_txt
run fit.json "$FC" fit "${fitargs[@]}" --json
masked fit.json mask_fit_json

# ---- simulate ----
simargs=(--rect 1x2:0.7 --disc 1.5:0.3 --drops 3000 --replicas 3 --points 3 --seed 42)
run simulate.txt "$FC" simulate "${simargs[@]}"
masked simulate.txt mask_sim_txt
run simulate.json "$FC" simulate "${simargs[@]}" --json

# ---- measure (and the outlines it writes, simulated) ----
run measure_coins.csv "$FC" measure coins.png --threads 1
masked measure_coins.csv mask_csv
run measure_rice.csv "$FC" measure rice.jpg --scale 0.1 --threads 1 --outlines rice.outlines
masked measure_rice.csv mask_csv
keep measure_rice.outlines rice.outlines
run simulate_outlines.json "$FC" simulate --particles rice.outlines --drops 2000 --replicas 2 \
  --points 3 --seed 5 --json

# ---- analyze and compare ----
if "$FC" analyze rice.jpg --scale 0.1 -o ra --bootstrap 40 --gof-resamples 99 --belt-width 1.2 \
  --belt-speed 2.5 --sample-mass 0.35 --omega 0.4 --sorter-capacity 0.45 -q 2>out/ra.err; then
  keep analyze_summary.json ra/summary.json
  masked analyze_summary.json mask_summary
  keep analyze_particles.csv ra/particles.csv
  masked analyze_particles.csv mask_csv
  keep analyze_report.html ra/report.html
  masked analyze_report.html mask_html
else
  bad "analyze: exit $?: $(head -1 out/ra.err)"
fi
if "$FC" analyze gravel.png --scale 0.1 -o rb --bootstrap 40 --gof-resamples 99 -q 2>out/rb.err &&
  "$FC" compare ra rb -o rc --bootstrap 40 --permutations 99 -q 2>out/rc.err; then
  keep compare.json rc/compare.json
  keep compare.html rc/compare.html
  masked compare.html mask_html
else
  bad "analyze gravel.png or compare: exit $?: $(cat out/rb.err out/rc.err 2>/dev/null | head -1)"
fi

# ---- compare with the golden files, or regenerate them ----
# names NAMES_VAR DIR: the plain files of DIR (the commands' .err files left out)
names_in() {
  local -n into=$1
  local f
  into=()
  for f in "$2"/*; do
    [[ -f $f && $f != *.err ]] && into+=("${f##*/}")
  done
}
names_in all "$G"
names_in made out
if [[ $update -eq 1 ]]; then
  [[ ${#names[@]} -gt 0 ]] || names=("${made[@]}")
  for n in "${names[@]}"; do
    if [[ -f "out/$n" ]]; then cp "out/$n" "$G/$n" && echo "updated $G/$n"; else bad "no case $n"; fi
  done
  exit $((fail > 0))
fi
[[ ${#all[@]} -gt 0 ]] || bad "no golden files in $G"
if [[ $PLOTS != 1 ]]; then
  fc_missing "PLplot or libpng (the plots of the HTML pages)" || fail=$((fail + 1))
  mapfile -t all < <(printf '%s\n' "${all[@]}" | grep -v '\.html$')
  rm -f out/*.html
fi
for n in "${all[@]}"; do
  if [[ ! -f "out/$n" ]]; then
    bad "$n: not produced"
  elif ! cmp -s "$G/$n" "out/$n"; then
    bad "$n differs from the golden file (diff $G/$n $W/out/$n):"
    diff "$G/$n" "out/$n" | head -8
  fi
done
names_in made out
for n in "${made[@]}"; do
  [[ -f "$G/$n" ]] || bad "$n: no golden file (run with --update $n)"
done
echo "$([[ $fail -eq 0 ]] && echo PASS || echo FAIL): ${#all[@]} golden files, $fail failure(s)"
exit $((fail > 0))
