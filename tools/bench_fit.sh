#!/usr/bin/env bash
# feedcov: `feedcov fit` against the same work in vectorised numpy/scipy
# (tools/bench/fit_numpy.py), in one run, on the two cases of issue 20: 50,001 particles
# with the defaults (999 resamples for the KS and AD p-values, 200 bootstrap resamples) and
# 3,000 particles with --bootstrap 1000; samples ln A ~ N(3.9, 0.6^2), ln(s - 1) ~
# N(-2.1, 0.62^2). Each case runs feedcov as it is (all cores, sequential p-values), on one
# thread, without sequential stopping (--gof-stop 0, the fixed 999 resamples numpy does),
# and numpy, alternating RUNS times; prints the median wall times and the ratios to numpy.
# Then (unless --quick) the Monte Carlo error of the p-values against run time: the spread
# of KS and AD p-values over SEEDS seeds of the 3,000-particle sample for several
# --gof-stop and --gof-resamples settings, with the resamples taken and the CPU time.
# With BEFORE=DIR (a build folder of an earlier feedcov), that feedcov's fit runs too.
# Usage: [BEFORE=DIR] tools/bench_fit.sh [--quick] [RUNS (default 3)] [SEEDS (default 20)]
# Needs /usr/bin/python3 with numpy and scipy (tools/deps.sh --tools). Not a test.
# GPL-3.0-or-later.
set -euo pipefail
cd "$(dirname "$0")/.."
QUICK=0
[[ ${1:-} == --quick ]] && { QUICK=1; shift; }
RUNS=${1:-3} SEEDS=${2:-20}
PY=/usr/bin/python3
NP=tools/bench/fit_numpy.py
if ! $PY -c 'import numpy, scipy' 2>/dev/null; then
  echo "bench_fit: $PY lacks numpy or scipy (tools/deps.sh --tools installs them)" >&2
  exit 1
fi
cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build-bench -j2 --target feedcov_cli >/dev/null
FC=build-bench/feedcov
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
$PY $NP generate 50001 1 "$W/p50001.csv"
$PY $NP generate 3000 2 "$W/p3000.csv"

# wall TAG CMD...: appends the run's wall time (s) to $W/TAG
wall() {
  local tag=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$W/t" "$@" >"$W/out.$tag" 2>/dev/null
  echo "$(cat "$W/t")" >>"$W/$tag"
}
median() { sort -n -k1,1 "$1" | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
cpu() { sort -n -k1,1 "$1" | awk '{ v[NR] = $2 + $3 } END { print v[int((NR + 1) / 2)] }'; }

echo "feedcov fit against numpy/scipy ($(nproc) cores, median of $RUNS alternating runs; wall s, CPU s)"
echo
BEFORE=${BEFORE:-}
if [[ -n $BEFORE && ! -x $BEFORE/feedcov ]]; then
  echo "bench_fit: BEFORE=$BEFORE has no feedcov" >&2
  exit 2
fi
echo "| case | feedcov | feedcov 1 thread | feedcov --gof-stop 0 | numpy/scipy | numpy / feedcov | numpy / (--gof-stop 0) |${BEFORE:+ before | numpy / before |}"
echo "|---|---|---|---|---|---|---|${BEFORE:+---|---|}"
for c in "50001:" "3000:--bootstrap 1000"; do
  n=${c%%:*} extra=${c#*:}
  in="$W/p$n.csv"
  rm -f "$W"/fc.* "$W"/np.* "$W"/fc1.* "$W"/fc0.* "$W"/old.*
  for ((i = 0; i < RUNS; i++)); do
    # shellcheck disable=SC2086
    wall fc.$n $FC fit "$in" --json $extra
    # shellcheck disable=SC2086
    wall fc1.$n $FC fit "$in" --json --threads 1 $extra
    # shellcheck disable=SC2086
    wall fc0.$n $FC fit "$in" --json --gof-stop 0 $extra
    # shellcheck disable=SC2086
    wall np.$n $PY $NP fit "$in" $extra
    # shellcheck disable=SC2086
    [[ -z $BEFORE ]] || wall old.$n "$BEFORE/feedcov" fit "$in" --json $extra
  done
  f=$(median "$W/fc.$n") f1=$(median "$W/fc1.$n") f0=$(median "$W/fc0.$n") p=$(median "$W/np.$n")
  printf '| %s particles%s | %s (%s) | %s (%s) | %s (%s) | %s (%s) | %.1f | %.1f |' "$n" \
    "${extra:+, $extra}" "$f" "$(cpu "$W/fc.$n")" "$f1" "$(cpu "$W/fc1.$n")" "$f0" \
    "$(cpu "$W/fc0.$n")" "$p" "$(cpu "$W/np.$n")" "$(echo "$p / $f" | bc -l)" \
    "$(echo "$p / $f0" | bc -l)"
  if [[ -n $BEFORE ]]; then
    o=$(median "$W/old.$n")
    printf ' %s (%s) | %.1f |' "$o" "$(cpu "$W/old.$n")" "$(echo "$p / $o" | bc -l)"
  fi
  echo
done
((QUICK)) && exit 0

echo
echo "Monte Carlo error of the p-values against run time: 3000 particles, $SEEDS seeds,"
echo "--bootstrap 20 (the least), one thread; sd over the seeds of the p-values of the four"
echo "statistics (A KS, A AD, s-1 KS, s-1 AD), mean resamples taken, mean CPU s per run"
echo
echo "| --gof-resamples | --gof-stop | p-values (mean over seeds) | sd of p over seeds | resamples taken | CPU s |"
echo "|---|---|---|---|---|---|"
for s in "999 0" "999 50" "999 20" "999 10" "199 0" "199 20" "9999 20"; do
  m=${s% *} h=${s#* }
  rm -f "$W/pv" "$W/cpu"
  for ((k = 1; k <= SEEDS; k++)); do
    /usr/bin/time -f "%U %S" -o "$W/t" $FC fit "$W/p3000.csv" --json --threads 1 --bootstrap 20 \
      --gof-resamples "$m" --gof-stop "$h" --seed "$k" >"$W/j"
    awk '{ print $1 + $2 }' "$W/t" >>"$W/cpu"
    $PY -c 'import json, sys
j = json.load(open(sys.argv[1]))
print(" ".join("%r %d" % (j[f][s + "_p"], j[f][s + "_resamples"]) for f in ("area", "shape") for s in ("ks", "ad")))' "$W/j" >>"$W/pv"
  done
  $PY - "$W/pv" "$W/cpu" "$m" "$h" <<'EOF'
import sys
import numpy as np
v = np.loadtxt(sys.argv[1]).reshape(-1, 4, 2)
cpu = np.loadtxt(sys.argv[2])
p, used = v[:, :, 0], v[:, :, 1]
print("| %s | %s | %s | %s | %.0f | %.3f |" % (sys.argv[3], sys.argv[4],
      ", ".join("%.3f" % x for x in p.mean(axis=0)), ", ".join("%.3f" % x for x in p.std(axis=0, ddof=1)),
      used.mean(), cpu.mean()))
EOF
done
