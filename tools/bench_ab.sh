#!/usr/bin/env bash
# feedcov: two builds of feedcov measure compared on one image in alternating runs (this
# machine's speed drifts within minutes, so runs one after the other are fairer than two
# series), with each run's wall time and the CSV's stage times, sorted by build. Also
# checks that both builds write the same table (comment lines aside).
# Usage: tools/bench_ab.sh BUILD_A BUILD_B IMAGE [RUNS] (default 5). Not a test.
# GPL-3.0-or-later.
set -euo pipefail
if [[ $# -lt 3 || ! -x ${1:-}/feedcov || ! -x ${2:-}/feedcov || ! -r ${3:-} ]]; then
  echo "usage: tools/bench_ab.sh BUILD_A BUILD_B IMAGE [RUNS] (each BUILD a build folder with feedcov)" >&2
  exit 2
fi
A=$1 B=$2 IMG=$3 RUNS=${4:-5}
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
for ((i = 0; i < RUNS; i++)); do
  for b in "$A" "$B"; do
    tag=$([[ $b == "$A" ]] && echo A || echo B)
    /usr/bin/time -f "%e" -o "$W/t" "$b/feedcov" measure "$IMG" -o "$W/$tag.csv" -q
    echo "$tag $(cat "$W/t") s  $(grep -o 'decode [0-9.]* s, measure [0-9.]* s.*)' "$W/$tag.csv")"
  done
done | sort -s -k1,1
if cmp -s <(grep -v '^#' "$W/A.csv") <(grep -v '^#' "$W/B.csv"); then
  echo "tables: identical"
else
  echo "tables: DIFFERENT"
fi
