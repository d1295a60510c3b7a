#!/usr/bin/env bash
# --edits (issue 22) without a browser: an edits.json written here from the table of an
# unedited measurement (the file's size and zlib CRC-32, the digest recomputed independently
# in node from the table's numbers) is applied by measure and analyze: the rejected rows are
# gone, said in a comment, in summary.json and in the report, and analyze --edits gives the
# figures of analyze --particles over the edited table. Edits of another segmentation, file
# or image are refused with exit 13 and one line, malformed ones with exit 5, and no output
# is left.
# Usage: edits.sh FEEDCOV IMAGES_DIR WORK_DIR   (exit 77: no node, skipped; under CI it fails)
set -u
FC=$1
IMG=$2
W=$3
source "$(dirname "$0")/ci.sh"
command -v node >/dev/null || { fc_missing node && exit 77 || exit 1; }
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 1
cp "$IMG/rice-count-50-640x480-IMG_7802.jpg" rice.jpg
fail=0
bad() { echo "FAIL: $*"; fail=1; }
"$FC" measure rice.jpg --scale 0.1 -q -o all.csv || { echo "FAIL: measure"; exit 1; }
# edits.json IDS...: the image's identity from the unedited table, rejecting IDS
edits() {
  node - all.csv rice.jpg "$@" <<'JS'
const fs = require('fs'), zlib = require('zlib');
const [table, image, ...ids] = process.argv.slice(2);
const lines = fs.readFileSync(table, 'utf8').split('\n').filter((l) => l && l[0] !== '#');
const h = lines[0].split(','), cols = ['cx_px', 'cy_px', 'area_px', 'hull_perimeter_px', 'area',
  'hull_perimeter', 'weight'].map((c) => h.indexOf(c));
const rows = lines.slice(1).map((l) => l.split(','));
const b = Buffer.alloc(8 * cols.length * rows.length);
let o = 0;
for (const r of rows) for (const c of cols) { b.writeDoubleLE(Number(r[c]), o); o += 8; }
const img = fs.readFileSync(image), hex = (v) => (v >>> 0).toString(16).padStart(8, '0');
console.log(JSON.stringify({ feedcov_edits: 1, images: [{ name: image, bytes: img.length,
  crc32: hex(zlib.crc32(img)), particles: rows.length, segmentation: hex(zlib.crc32(b)),
  edits: ids.map((id) => ({ action: 'reject', particle: Number(id) })) }] }));
JS
}
edits 7 3 7 >e.json || { echo "FAIL: node"; exit 1; }
# measure --edits: 48 rows, 3 and 7 gone, the comment
"$FC" measure rice.jpg --scale 0.1 -q --edits e.json -o m.csv || bad "measure --edits: exit $?"
[[ $(grep -vc '^#' m.csv) -eq 49 ]] || bad "measure --edits: $(grep -vc '^#' m.csv) lines, expected header + 48"
awk -F, '!/^#/ && ($2 == 3 || $2 == 7) {f=1} END {exit f}' m.csv || bad "particles 3 or 7 still in the table"
grep -q '^# rice.jpg: edits: 2 of 50 particles rejected (ids 3 7) by e.json$' m.csv || bad "no edits comment"
# the kept rows are those of the unedited table
diff <(grep -v '^#' all.csv | awk -F, '$2 != 3 && $2 != 7') <(grep -v '^#' m.csv) >/dev/null ||
  bad "the kept rows differ from the unedited table's"
# analyze --edits: the same particles, the figures of analyze --particles over them
OPTS=(--belt-width 1 --belt-speed 2 --sample-mass 0.05 --bootstrap 20 --no-plots -q)
"$FC" analyze rice.jpg --scale 0.1 --edits e.json "${OPTS[@]}" -o a || bad "analyze --edits: exit $?"
"$FC" analyze --particles m.csv "${OPTS[@]}" -o p || bad "analyze --particles: exit $?"
node -e '
const a = require(process.argv[1]), p = require(process.argv[2]);
const keys = ["n_particles", "omega_opt", "rho_free_max", "rho_stick_max", "mean_area_mm2"];
const cap = ["feed_kg_per_h", "free_particles_per_s", "free_kg_per_h"];
let bad = keys.filter((k) => a[k] !== p[k]).concat(cap.filter((k) => a.capacity.at_opt[k] !== p.capacity.at_opt[k]));
if (a.n_particles !== 48) bad.push("n_particles " + a.n_particles);
if (JSON.stringify(a.images[0].edits) !== JSON.stringify({ rejected: [3, 7] })) bad.push("images[0].edits");
if (a.edits !== "e.json") bad.push("edits");
if (bad.length) { console.log("FAIL: analyze --edits against --particles: " + bad); process.exit(1); }' \
  "$W/a/summary.json" "$W/p/summary.json" || fail=1
grep -q '<b>2 particles rejected</b> by the edits (ids 3 7)' a/report.html || bad "the report does not list the edits"
# refused: exit CODE, one line matching RE, no output
refused() {
  local code=$1 re=$2 out=$3
  shift 3
  "$@" 2>err.txt >/dev/null
  local rc=$?
  [[ $rc -eq $code ]] || bad "$*: exit $rc, expected $code ($(head -1 err.txt))"
  [[ $(wc -l <err.txt) -eq 1 ]] && grep -Eq "$re" err.txt || bad "$*: message '$(cat err.txt)', expected /$re/"
  [[ ! -e $out ]] || bad "$*: $out written"
  ls -a | grep -q 'tmp\.' && bad "$*: a temporary file left"
}
refused 13 'rice.jpg: edits for rice.jpg were made on another segmentation \(50 particles, digest [0-9a-f]{8}; now [0-9]+, [0-9a-f]{8}\): other measurement options\?$' x.csv \
  "$FC" measure rice.jpg --scale 0.2 -q --edits e.json -o x.csv
refused 13 'made on another segmentation' x \
  "$FC" analyze rice.jpg --scale 0.1 --threshold 0.3 --edits e.json "${OPTS[@]}" -o x
refused 13 '^feedcov analyze: edits for rice.jpg: no such image among the inputs \(190609 bytes, CRC-32 47fe5c33\)$' x \
  "$FC" analyze "$IMG/coins.png" --scale 0.1 --edits e.json "${OPTS[@]}" -o x
mkdir -p other && cp rice.jpg other/rice.jpg && printf 'x' >>other/rice.jpg
refused 13 '^feedcov measure: edits for rice.jpg were made on another file of that name \(190609 bytes, CRC-32 47fe5c33\)$' x.csv \
  "$FC" measure other/rice.jpg --scale 0.1 -q --edits e.json -o x.csv
edits 51 >e51.json
refused 13 'edits for rice.jpg reject particle 51 of 50$' x.csv "$FC" measure rice.jpg --scale 0.1 -q --edits e51.json -o x.csv
sed 's/"reject"/"merge"/' e.json >merge.json
refused 5 '^feedcov measure: merge.json: images\[0\].edits\[0\]: action "merge" is not one this version applies \(reject\)$' x.csv \
  "$FC" measure rice.jpg --scale 0.1 -q --edits merge.json -o x.csv
printf '{"feedcov_edits": 1, "images": [{"name": "rice.jpg"}]}' >short.json
refused 5 '^feedcov analyze: short.json: images\[0\].bytes: missing$' x \
  "$FC" analyze rice.jpg --scale 0.1 --edits short.json "${OPTS[@]}" -o x
refused 4 '^feedcov analyze: none.json: cannot open: No such file or directory$' x \
  "$FC" analyze rice.jpg --scale 0.1 --edits none.json "${OPTS[@]}" -o x
refused 2 '^feedcov analyze: --edits: the edits are of images, not of --particles tables$' x \
  "$FC" analyze --particles m.csv --edits e.json "${OPTS[@]}" -o x
[[ $fail -eq 0 ]] && echo "cli_edits: passed" || echo "cli_edits: FAILED"
[[ $fail -eq 0 ]]
