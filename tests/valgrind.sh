#!/usr/bin/env bash
# The main commands under valgrind's memcheck (issue 7): no invalid access, no use of
# uninitialised values, no definite or indirect leak. Third-party blocks that live to
# the end of the process (fontconfig's caches, PLplot's driver handles, the thread-local
# storage of TBB's and glib's worker threads) are suppressed by tests/valgrind.supp,
# whose every entry matches third-party frames only (checked below).
# Usage: tests/valgrind.sh [BUILD_DIR [WORK_DIR]]   (default build-check, a temporary dir)
# Run from anywhere; tools/check.sh runs it on its Release build.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build-check}" && pwd)
FC=$build/feedcov
work=${2:-}
if [[ -z "$work" ]]; then
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
else
  rm -rf "$work" && mkdir -p "$work"
fi
supp=$root/tests/valgrind.supp
D=$root/data
I=$D/images

command -v valgrind >/dev/null || { echo "valgrind.sh: valgrind is not installed" >&2; exit 1; }
[[ -x "$FC" ]] || { echo "valgrind.sh: no $FC (build first)" >&2; exit 1; }
# the suppressions name no feedcov code: no fc_ function, no feedcov object
if grep -Ev '^[[:space:]]*#' "$supp" | grep -Eq 'fc_|feedcov|fun:main$'; then
  echo "valgrind.sh: $supp must match third-party frames only" >&2
  exit 1
fi

n=0
failed=0
jobs=$(nproc 2>/dev/null || echo 1)
# vg NAME command...: the command under memcheck, in $work, in the background (at most
# $jobs at a time); exit 0 and an empty valgrind log expected. report collects them.
vg() {
  local name=$1
  shift
  n=$((n + 1))
  while (($(jobs -rp | wc -l) >= jobs)); do wait -n || true; done
  (
    t0=$SECONDS rc=0
    cd "$work" && valgrind -q --error-exitcode=99 --leak-check=full \
      --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect,possible \
      --num-callers=40 --suppressions="$supp" --log-file="$work/$name.vg" "$@" \
      >"$work/$name.out" 2>"$work/$name.err" || rc=$?
    echo "$rc $((SECONDS - t0)) $*" >"$work/$name.status"
  ) &
  names+=("$name")
}
names=()
report() {
  wait
  local name rc secs cmd
  for name in "${names[@]}"; do
    read -r rc secs cmd <"$work/$name.status"
    if [[ $rc -ne 0 || -s "$work/$name.vg" ]]; then
      echo "valgrind.sh: FAIL $name (exit $rc): $cmd"
      head -60 "$work/$name.vg"
      head -5 "$work/$name.err"
      failed=$((failed + 1))
    else
      echo "valgrind.sh: ok   $name ($secs s)"
    fi
  done
  names=()
}

t_start=$SECONDS
vg predict_lognormal "$FC" predict --lognormal 3.9,0.6,-2.1,0.62 --omega 0.5 --curve 20 --json
vg predict_feed "$FC" predict --feed "$D/hdpe_paper.json" --plane-area 1e4 --count 100
vg predict_mixture "$FC" predict --mixture "$D/paper_mixture.csv" --per-type --json -o mix.json
vg measure_small "$FC" measure "$I/mini_blobs.tif" -o blobs.csv --overlay blobs.png
vg measure_rice "$FC" measure "$I/rice-count-50-640x480-IMG_7802.jpg" --scale 0.17 \
  -o rice.csv --overlay rice.png -q
vg simulate "$FC" simulate --rect 1x2 --disc 1 --drops 2000 --replicas 2 --threads 2 --json \
  --png sim.png --png-particles 200 --png-size 120
vg analyze_small "$FC" analyze "$I/mini_blobs.tif" --scale 0.1 --bootstrap 20 -o small
vg analyze_rice "$FC" analyze "$I/rice-count-50-640x480-IMG_7802.jpg" --scale 0.17 \
  --bootstrap 20 -o rice
report
# on the outputs of the first round
vg predict_particles "$FC" predict --particles rice.csv --per-type --omega 0.3
vg fit "$FC" fit rice.csv --bootstrap 20 --gof-resamples 19 --json --plots fitplots
vg compare "$FC" compare rice small --bootstrap 20 --permutations 99 -o cmp
report

# the outputs are there (a command that did nothing would pass memcheck)
for f in mix.json blobs.csv blobs.png rice.csv rice.png fitplots/coverage.png sim.png \
  small/summary.json rice/report.html cmp/compare.json; do
  [[ -s "$work/$f" ]] || { echo "valgrind.sh: FAIL: no output $f"; failed=$((failed + 1)); }
done
echo "valgrind.sh: $n commands, $failed failed ($((SECONDS - t_start)) s)"
[[ $failed -eq 0 ]]
