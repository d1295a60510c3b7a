#!/usr/bin/env bash
# The report page's predictor in WebAssembly (src/wasm) against the native library, on a few
# particle tables (three photos measured, one of them with uneven weights, and 3000 drawn
# lognormal particles): every output of the WebAssembly build the same double as the same
# interface compiled natively, and the figures those of feedcov analyze --particles
# (summary.json) to 1e-15 and at the report's printed digits (tests/wasm/figures.mjs).
# Usage: wasm.sh FEEDCOV NATIVE_FIGURES PREDICTOR.wasm IMAGES_DIR WORK_DIR
#        (exit 77: no emscripten build or no node, skipped; under CI it fails)
set -u
FC=$1
NATIVE=$2
WASM=$3
IMG=$4
W=$5
HERE=$(dirname "$0")
source "$HERE/ci.sh"
[[ -s $WASM ]] || { fc_missing "the WebAssembly predictor (emcc, GSL source: tools/deps.sh --test)" && exit 77 || exit 1; }
command -v node >/dev/null || { fc_missing node && exit 77 || exit 1; }
rm -rf "$W" && mkdir -p "$W"
fail=0
"$FC" measure "$IMG/rice-count-50-640x480-IMG_7802.jpg" --scale 0.1 -o "$W/rice.csv" -q || fail=1
"$FC" measure "$IMG/coins.png" --scale 0.05 -o "$W/coins.csv" -q || fail=1
"$FC" measure "$IMG/gravel.png" --scale 0.2 -o "$W/gravel.csv" -q || fail=1
# rice with uneven weights; 3000 lognormal particles (fixed seed)
awk -F, 'BEGIN{OFS=","} /^#/{next} !h{print "area,hull_perimeter,weight"; h=1; next}
         {print $9, $10, 0.25 + (NR % 7) / 2}' "$W/rice.csv" >"$W/weighted.csv"
awk 'BEGIN{srand(7); print "area,hull_perimeter"; pi=atan2(0,-1)
     for(i=0;i<3000;i++){u=rand();v=rand(); z=sqrt(-2*log(u))*cos(2*pi*v); a=exp(1+0.6*z)
       s=1+exp(-2.5+0.4*sqrt(-2*log(v))*sin(2*pi*u)); printf "%.17g,%.17g\n", a, s*sqrt(4*pi*a)}}' \
  >"$W/lognormal.csv"
for t in rice coins gravel weighted lognormal; do
  # omega, plane rate, sample mass, sorter capacity: as analyze's options below
  args=(0.5 2 0.05 0.45)
  "$FC" analyze --particles "$W/$t.csv" --no-plots --bootstrap 20 -o "$W/$t" --belt-width 1 \
    --belt-speed 2 --sample-mass 0.05 --sorter-capacity 0.45 -q ||
    { echo "FAIL: analyze $t"; fail=1; continue; }
  "$NATIVE" "$W/$t.csv" "${args[@]}" >"$W/$t.native" || { echo "FAIL: native $t"; fail=1; continue; }
  node "$HERE/../wasm/figures.mjs" "$WASM" "$W/$t.csv" "$W/$t/summary.json" "${args[@]}" \
    "$W/$t.native" >"$W/$t.log" 2>&1 || { cat "$W/$t.log"; fail=1; }
  tail -2 "$W/$t.log"
done
[[ $fail -eq 0 ]] && echo "cli_wasm: passed" || echo "cli_wasm: FAILED"
[[ $fail -eq 0 ]]
