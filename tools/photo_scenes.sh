#!/usr/bin/env bash
# feedcov: renders the photo-like test scenes of feedcov_photo with their exact truth.
# Usage: tools/photo_scenes.sh [--big] BUILD_DIR OUT_DIR SEEDS...
# For every seed and kind (dense flakes pale lowcontrast darkdark sparse) writes
# OUT_DIR/KIND-SEED.jpg, KIND-SEED.truth.csv and KIND-SEED.labels.png, and a grey
# variant of the dense kind, dense-grey-SEED.jpg (.truth.csv, .labels.png); with --big
# also one 6000 x 4000 dense scene per seed, dense-big-SEED.jpg (...).
# Seeds 1-20 are for development; 101-110 are kept for the final figures.
# GPL-3.0-or-later.
set -euo pipefail
BIG=0
if [ "${1:-}" = "--big" ]; then
  BIG=1
  shift
fi
if [ $# -lt 3 ]; then
  echo "usage: $0 [--big] BUILD_DIR OUT_DIR SEEDS..." >&2
  exit 2
fi
B=$1
OUT=$2
shift 2
PHOTO=$B/src/image/feedcov_photo
[ -x "$PHOTO" ] || PHOTO=$B/feedcov_photo
if [ ! -x "$PHOTO" ]; then
  echo "$0: no feedcov_photo in $B (cmake --build $B --target feedcov_photo)" >&2
  exit 2
fi
mkdir -p "$OUT"
render() { # name seed options...
  local name=$1 seed=$2
  shift 2
  "$PHOTO" -o "$OUT/$name.jpg" -t "$OUT/$name.truth.csv" -l "$OUT/$name.labels.png" \
    --seed "$seed" -q "$@"
  echo "$OUT/$name.jpg"
}
for s in "$@"; do
  for k in dense flakes pale lowcontrast darkdark sparse; do
    render "$k-$s" "$s" --kind "$k"
  done
  render "dense-grey-$s" "$s" --kind dense --grey
  if [ $BIG = 1 ]; then
    render "dense-big-$s" "$s" --kind dense --width 6000 --height 4000
  fi
done
