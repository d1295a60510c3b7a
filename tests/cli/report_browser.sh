#!/usr/bin/env bash
# report.html in a real browser: headless Chromium loads it; the page has its title and
# every figure, each image is a decodable PNG embedded in the page; a screenshot is taken.
# Usage: report_browser.sh FEEDCOV IMAGES_DIR WORK_DIR   (exit 77: no Chromium, skipped)
set -u
FC=$1
IMG=$2
W=$3
source "$(dirname "$0")/ci.sh"
command -v chromium >/dev/null || { fc_missing chromium && exit 77 || exit 1; }
rm -rf "$W" && mkdir -p "$W"
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
"$FC" analyze "$IMG/rice-count-50-640x480-IMG_7802.jpg" --scale 0.1 -o "$W/r" --belt-width 1 \
  --belt-speed 2 --bootstrap 30 -q || { echo "FAIL: analyze"; exit 1; }
CHR=(chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run
  --disable-background-networking --disable-component-update --disable-sync
  --user-data-dir="$W/profile")
timeout 120 "${CHR[@]}" --dump-dom "file://$W/r/report.html" >"$W/dom.html" 2>"$W/chromium.log"
grep -q "<title>feedcov feeder-capacity report</title>" "$W/dom.html" && ok || bad "title not in the rendered page"
grep -q "<h2>Feeder capacity</h2>" "$W/dom.html" && ok || bad "capacity section missing"
n=$(grep -o '<img alt=' "$W/dom.html" | wc -l)
[[ $n -eq 4 ]] && ok || bad "$n figures in the page, expected 4 (3 plots, 1 overlay)"
# every image: a data: URI that decodes to a PNG
i=0
grep -o 'src="data:image/png;base64,[^"]*"' "$W/dom.html" | while read -r s; do
  i=$((i + 1))
  b=${s#src=\"data:image/png;base64,}
  printf '%s' "${b%\"}" | base64 -d >"$W/img$i.png" 2>/dev/null
  head -c 8 "$W/img$i.png" | od -An -tx1 | tr -d ' \n'
  echo
done >"$W/magic.txt"
good=$(grep -c '^89504e470d0a1a0a$' "$W/magic.txt")
[[ $good -eq 4 ]] && ok || bad "$good of 4 embedded images decode to PNG"
timeout 120 "${CHR[@]}" --window-size=1200,2400 --screenshot="$W/report.png" "file://$W/r/report.html" \
  >/dev/null 2>>"$W/chromium.log"
[[ $(stat -c %s "$W/report.png" 2>/dev/null || echo 0) -gt 50000 ]] && ok || bad "screenshot missing or blank"
echo "cli_report_browser: $pass passed, $fail failed (screenshot: $W/report.png)"
[[ $fail -eq 0 ]]
