#!/usr/bin/env bash
# feedcov: checks feedcov_photo and that feedcov_synth still writes what it wrote before
# the geometry moved into tools/synth/geometry.hpp.
# Usage: tools/synth/photo_check.sh [BUILD_DIR] [REF]   (REF: the git revision whose
# tools/synth/synth.cpp is the reference, default HEAD). GPL-3.0-or-later.
#  1. feedcov_photo --self-check on every kind, seeds 1-3, and on a few option sets: the
#     rendered coverage sums to each particle's area, no pixel is covered more than once,
#     label pixels are within a perimeter of the area, no two particles overlap (SAT),
#     every gap is a contact (< 0.02 px) or at least --min-gap, the coverage is reached;
#  2. byte-identical reruns, and the same bytes with 1 thread and with all;
#  3. feedcov_synth against REF's synth.cpp compiled here, on several option sets (few
#     particles where they touch: feedcov_synth's pair placement takes minutes for 300).
set -euo pipefail
B=${1:-build}
REF=${2:-HEAD}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
PHOTO=$B/src/image/feedcov_photo
SYNTH=$B/src/image/feedcov_synth
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fail=0
ok() { echo "ok   $*"; }
bad() {
  echo "FAIL $*"
  fail=1
}

for k in dense flakes pale lowcontrast darkdark sparse; do
  for s in 1 2 3; do
    if "$PHOTO" -o "$W/c.jpg" -t "$W/c.csv" -l "$W/c.png" --kind "$k" --seed "$s" -q \
      --self-check 2>"$W/log"; then
      ok "self-check $k seed $s"
    else
      bad "self-check $k seed $s: $(tail -1 "$W/log")"
    fi
  done
done
for opt in "--coverage 0.6" "--coverage 0.6 --touching 0" "--coverage 0.6 --touching 0.9" \
  "--kind sparse --touching 0.9" "--shapes ellipse=1 --coverage 0.55" \
  "--kind pale --grey --width 700 --height 500" \
  "--area-median 200 --min-area 20 --max-area 2000 --width 800 --height 600"; do
  # shellcheck disable=SC2086
  if "$PHOTO" -o "$W/c.png" -t "$W/c.csv" -l "$W/c.l.png" $opt -q --self-check 2>"$W/log"; then
    ok "self-check $opt"
  else
    bad "self-check $opt: $(tail -1 "$W/log")"
  fi
done

for k in dense flakes; do
  for ext in jpg png; do
    for t in 0 1 0; do
      "$PHOTO" -o "$W/r$t.$ext" -t "$W/r$t.csv" -l "$W/r$t.l.png" --kind $k --seed 7 \
        --threads $t -q
    done
    if cmp -s "$W/r0.$ext" "$W/r1.$ext" && cmp -s "$W/r0.csv" "$W/r1.csv" &&
      cmp -s "$W/r0.l.png" "$W/r1.l.png"; then
      ok "same bytes on reruns and with 1 thread: $k .$ext"
    else
      bad "different bytes on reruns or with 1 thread: $k .$ext"
    fi
  done
done

# feedcov_synth against the reference source
git -C "$SRC" show "$REF:tools/synth/synth.cpp" >"$W/synth_ref.cpp"
# shellcheck disable=SC2046
c++ -O2 -std=c++17 -I"$SRC/tools/synth" "$W/synth_ref.cpp" -o "$W/synth_ref" \
  $(pkg-config --cflags --libs opencv4)
n=0
while read -r ext opt; do
  n=$((n + 1))
  # shellcheck disable=SC2086
  "$SYNTH" -o "$W/a$n.$ext" -t "$W/a$n.csv" $opt 2>/dev/null
  # shellcheck disable=SC2086
  "$W/synth_ref" -o "$W/b$n.$ext" -t "$W/b$n.csv" $opt 2>/dev/null
  if cmp -s "$W/a$n.$ext" "$W/b$n.$ext" && cmp -s "$W/a$n.csv" "$W/b$n.csv"; then
    ok "feedcov_synth unchanged: $opt (.$ext)"
  else
    bad "feedcov_synth differs from $REF: $opt (.$ext)"
  fi
done <<'EOF'
png --count 300 --seed 1
jpg --colour --touching 0.2 --seed 2 --count 40
png --blur 1 --noise 0.03 --lighting 0.3
png --border-cut 20
png --dark --depth 16 --seed 5 --ellipses 0.2 --touching 0.5 --count 40
jpg --restart-rows 2 --seed 7 --colour --dark
png --colour --count 150 --area-median 800 --border-cut 10 --seed 9 --width 900 --height 700
EOF
exit $fail
