#!/usr/bin/env bash
# report.html's review in a real browser (issue 22): puppeteer-core (tests/browser, installed
# by tools/deps.sh --test) drives Debian's chromium headless over the report of two photos
# (rice, coins): hover, reject on both, restore, the panel's figures, Export edits.json
# (tests/browser/review.mjs).
# Then analyze --edits with that file must give the figures the page showed, to the printed
# digit; its particles.csv must lack the rejected particles and say so; its own page must
# start with the edits and compute its own figures. A screenshot is left in WORK/review.png.
# With NATIVE_FIGURES (tests/wasm/native_figures) the page's predictor outputs must also be,
# bit for bit, those of the same interface compiled natively over analyze --edits's table.
# Usage: review_browser.sh FEEDCOV IMAGES_DIR WORK_DIR [NATIVE_FIGURES]   (exit 77: no node,
# chromium or puppeteer-core, skipped; under CI it fails)
set -u
FC=$1
IMG=$2
W=$3
NATIVE=${4:-}
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/ci.sh"
command -v node >/dev/null || { fc_missing node && exit 77 || exit 1; }
command -v chromium >/dev/null || { fc_missing chromium && exit 77 || exit 1; }
[[ -d "$HERE/../browser/node_modules/puppeteer-core" ]] ||
  { fc_missing "puppeteer-core (tools/deps.sh --test: npm ci in tests/browser)" && exit 77 || exit 1; }
rm -rf "$W" && mkdir -p "$W"
fail=0
bad() { echo "FAIL: $*"; fail=1; }
PHOTO="$IMG/rice-count-50-640x480-IMG_7802.jpg"
OPTS=(--scale 0.1 --belt-width 1 --belt-speed 2 --sample-mass 0.05 --sorter-capacity 0.45
  --bootstrap 30 -q)
COINS="$IMG/coins.png"
"$FC" analyze "$PHOTO" "$COINS" "${OPTS[@]}" -o "$W/r" || { echo "FAIL: analyze"; exit 1; }
grep -q 'id=fc-review-wasm' "$W/r/report.html" ||
  { fc_missing "the WebAssembly predictor in report.html (emcc: tools/deps.sh --test)" && exit 77 || exit 1; }
mkdir -p "$W/page"
(cd "$HERE/../browser" && timeout 180 node review.mjs edit "$W/r/report.html" "$W/page") || bad "the page"
[[ -s "$W/page/edits.json" ]] || { echo "FAIL: no edits.json"; exit 1; }
"$FC" analyze "$PHOTO" "$COINS" "${OPTS[@]}" --edits "$W/page/edits.json" -o "$W/e" ||
  { echo "FAIL: analyze --edits"; exit 1; }
nat=()
if [[ -n $NATIVE ]]; then
  # omega, plane rate, sample mass, sorter capacity: as OPTS
  "$NATIVE" "$W/e/particles.csv" 0.5 2 0.05 0.45 >"$W/e/native.txt" || bad "native_figures"
  nat=("$W/e/native.txt")
fi
(cd "$HERE/../browser" && node review.mjs check "$W/page/page.json" "$W/e/summary.json" "${nat[@]}") ||
  bad "the page's figures are not those of analyze --edits"
# the table: the rejected ids gone from their photo's rows, the others kept, the edits said
ids=$(node -e 'console.log(require(process.argv[1]).rejected.join(" "))' "$W/page/page.json")
last=$(node -e 'console.log(require(process.argv[1]).last.join(" "))' "$W/page/page.json")
n1=$(grep -vc '^#' "$W/r/particles.csv")
for id in $ids; do
  awk -F, -v img="$PHOTO" -v id="$id" '$1 == img && $2 == id {f=1} END {exit !f}' "$W/e/particles.csv" &&
    bad "rice particle $id still in particles.csv"
done
for id in $last; do
  awk -F, -v img="$COINS" -v id="$id" '$1 == img && $2 == id {f=1} END {exit !f}' "$W/e/particles.csv" &&
    bad "coins particle $id still in particles.csv"
done
rows=$(grep -vc '^#' "$W/e/particles.csv")
k=$(($(wc -w <<<"$ids") + $(wc -w <<<"$last")))
[[ $k -ge 4 && $rows -eq $((n1 - k)) ]] || bad "particles.csv has $rows lines, expected $((n1 - k)) ($k rejected)"
grep -q "^# .*rice-count-50-640x480-IMG_7802.jpg: edits: $(wc -w <<<"$ids") of 50 particles rejected (ids $ids) by " \
  "$W/e/particles.csv" || bad "no edits comment for the rice photo in particles.csv"
grep -q "^# .*coins.png: edits: 1 of [0-9]* particles rejected (ids $last) by " "$W/e/particles.csv" ||
  bad "no edits comment for the coins in particles.csv"
mkdir -p "$W/again" && cp "$W/page/page.json" "$W/again/"
(cd "$HERE/../browser" && timeout 180 node review.mjs reload "$W/e/report.html" "$W/again") || bad "the edited report's page"
cp "$W/page/review.png" "$W/review.png" 2>/dev/null
[[ $fail -eq 0 ]] && echo "cli_review_browser: passed (screenshot: $W/review.png)" || echo "cli_review_browser: FAILED"
[[ $fail -eq 0 ]]
