#!/usr/bin/env bash
# Bad input across every command (issue 7). Each case states its exact exit code and its
# exact one-line message (stderr), checks that nothing came out on stdout and that no output
# and no temporary file (*.tmp*, *.old.*, *.removing) was left behind. Then: a table of 10
# million rows read in bounded memory, images with absurd headers refused before anything is
# allocated (under ulimit -v), and SIGINT / SIGTERM in the middle of long runs.
# Usage: badinput.sh FEEDCOV DATA_DIR WORK_DIR [SANITIZED]
#   SANITIZED=1 (AddressSanitizer build): no ulimit -v (the sanitizer reserves terabytes of
#   address space), no memory bound, and 1 million rows instead of 10 million.
set -u
FC=$1
DATA=$2
W=$3
SAN=${4:-0}
IMG=$DATA/images
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 1
pass=0
fail=0
cases=0
bad() {
  echo "FAIL: $*"
  fail=$((fail + 1))
}

# Nothing temporary may be left anywhere in the work folder.
leftovers() {
  find . \( -name '*.tmp*' -o -name '*.old.*' -o -name '*.removing' \) -print | head -3
}

# check CODE MESSAGE [MUST_NOT_EXIST...] -- COMMAND...
# MESSAGE is the whole of stderr, one line ("" for none); "re:REGEX" matches the whole line.
# On failure stdout must be empty; the paths before -- must not exist afterwards.
check() {
  local code=$1 msg=$2
  shift 2
  local gone=()
  while [[ $1 != -- ]]; do
    gone+=("$1")
    shift
  done
  shift
  cases=$((cases + 1))
  "$@" >stdout.txt 2>stderr.txt
  local rc=$? why=""
  local nl line
  nl=$(wc -l <stderr.txt)
  line=$(head -n 1 stderr.txt)
  if [[ $rc -ne $code ]]; then
    why="exit $rc, expected $code"
  elif [[ -z "$msg" && -s stderr.txt ]]; then
    why="unexpected message"
  elif [[ -n "$msg" && $nl -ne 1 ]]; then
    why="$nl lines on stderr, expected 1"
  elif [[ "$msg" == re:* ]] && ! [[ "$line" =~ ^${msg#re:}$ ]]; then
    why="message does not match /${msg#re:}/"
  elif [[ -n "$msg" && "$msg" != re:* && "$line" != "$msg" ]]; then
    why="message differs: expected '$msg'"
  elif [[ $code -ne 0 && -s stdout.txt ]]; then
    why="output on stdout"
  fi
  local g
  for g in "${gone[@]}"; do
    [[ -e "$g" ]] && why="${why:+$why; }$g was left behind"
  done
  [[ -n $(leftovers) ]] && why="${why:+$why; }temporary files left: $(leftovers | tr '\n' ' ')"
  if [[ -n "$why" ]]; then
    bad "case $cases: $why: $*"
    head -n 3 stderr.txt
  else
    pass=$((pass + 1))
  fi
  rm -rf "${gone[@]}"
}

# ---- fixtures ----
mkdir -p img csv json
python3 - img "$IMG/rice-count-50-640x480-IMG_7802.jpg" <<'EOF' || bad "fixture images"
import os, struct, sys, zlib
out = sys.argv[1]
def save(name, data):
    with open(os.path.join(out, name), "wb") as fp:
        fp.write(data)
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
def png_header(w, h, depth=8, color=0):
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, color, 0, 0, 0))
def png(w, h, f):
    raw = b"".join(b"\0" + bytes(f(x, y) for x in range(w)) for y in range(h))
    return png_header(w, h) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
def tiff(w, h, data, comp=1, count=None):
    entries = [(256, 4, w), (257, 4, h), (258, 3, 8), (259, 3, comp), (262, 3, 1), (273, 4, 8),
               (277, 3, 1), (278, 4, h), (279, 4, len(data) if count is None else count)]
    ifd = struct.pack("<H", len(entries))
    for tag, typ, val in entries:
        ifd += struct.pack("<HHIHH", tag, typ, 1, val, 0) if typ == 3 else struct.pack("<HHII", tag, typ, 1, val)
    return b"II*\0" + struct.pack("<I", 8 + len(data)) + data + ifd + struct.pack("<I", 0)
disc = lambda x, y: 0 if (x - 50) ** 2 + (y - 40) ** 2 < 15 ** 2 else 255
good = png(100, 80, disc)
save("disc.png", good)                                   # one dark particle on white
save("disc.count", str(sum(disc(x, y) == 0 for y in range(80) for x in range(100))).encode())
save("zero.png", b"")
save("trunc.png", good[: len(good) // 2])                # no IEND
save("sig.png", good[:8])                                # the signature alone
save("huge.png", png_header(100000, 100000) + chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b""))
save("width0.png", png_header(0, 100) + chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b""))
b = bytearray(good); b[29] ^= 0xFF                       # IHDR CRC
save("crc.png", bytes(b))
save("white.png", png(64, 48, lambda x, y: 255))
save("black.png", png(64, 48, lambda x, y: 0))
save("pixel.png", png(1, 1, lambda x, y: 0))
save("row.png", png(200, 1, lambda x, y: 0 if 50 < x < 60 else 255))
save("column.png", png(1, 200, lambda x, y: 0 if 50 < y < 60 else 255))
# 81 discs of radius 10 on a pitch of 18 px: every one touches its neighbours
centres = [(70 + 18 * i, 70 + 18 * j) for i in range(9) for j in range(9)]
save("touching.png", png(300, 300, lambda x, y: 0 if any((x - cx) ** 2 + (y - cy) ** 2 <= 100 for cx, cy in centres) else 255))
pix = bytes(disc(x, y) for y in range(80) for x in range(100))
t = tiff(100, 80, pix)
save("disc.tif", t)
save("zero.tif", b"")
save("hdr.tif", t[:4])
save("trunc.tif", tiff(100, 80, pix[:4000], count=len(pix)))  # strips past the end
save("huge.tif", tiff(100000, 100000, bytes([0x81, 0xFF]) * 8, comp=32773))   # PackBits: 16 bytes
save("width0.tif", tiff(0, 80, pix))
j = open(sys.argv[2], "rb").read()
save("zero.jpg", b"")
save("soi.jpg", b"\xff\xd8")                           # the start-of-image marker alone
save("trunc.jpg", j[: len(j) // 2])
i = 2
while i < len(j):                                        # the frame header: 65535 x 65535
    m, n = j[i + 1], (j[i + 2] << 8) | j[i + 3]
    if m in (0xC0, 0xC1, 0xC2):
        h = bytearray(j); h[i + 5:i + 9] = b"\xff\xff\xff\xff"; save("huge.jpg", bytes(h)); break
    i += 2 + n
c = bytearray(j)
for k in range(2000, len(j) - 2000, 97):                 # damaged entropy-coded data
    c[k] ^= 0x55
save("corrupt.jpg", bytes(c))
EOF
[[ -s img/huge.jpg ]] || bad "fixture huge.jpg"
cp "$IMG/blobs.gif" img/blobs.gif

# Particle tables (area, hull_perimeter), a mixture, a 300-particle sample.
awk 'BEGIN { print "area,hull_perimeter"; for (i = 0; i < 300; i++) {
  a = exp(3 + 0.5 * ((i * 37) % 100) / 100);
  printf "%.6f,%.6f\n", a, sqrt(4 * 3.14159265358979 * a) * (1.05 + 0.3 * ((i * 61) % 97) / 97) } }' >csv/good.csv
awk 'BEGIN { print "area,hull_perimeter"; for (i = 0; i < 300; i++) {
  a = exp(3.2 + 0.5 * ((i * 41) % 100) / 100);
  printf "%.6f,%.6f\n", a, sqrt(4 * 3.14159265358979 * a) * (1.08 + 0.3 * ((i * 53) % 97) / 97) } }' >csv/good2.csv
printf 'area,hull_perimeter\n100,40\n200,60\n' >csv/plain.csv
printf '\xef\xbb\xbfarea,hull_perimeter\n100,40\n200,60\n' >csv/bom.csv
printf 'area,hull_perimeter\r\n100,40\r\n200,60\r\n' >csv/crlf.csv
printf 'area,hull_perimeter\n100,40\nnan,40\n' >csv/nan.csv
printf 'area,hull_perimeter,weight\n100,40,1e308\n200,60,1\n' >csv/hugeweight.csv
printf 'area,hull_perimeter\n100,40\ninf,40\n' >csv/inf.csv
printf 'area,hull_perimeter\n100,-inf\n' >csv/minf.csv
printf 'area,hull_perimeter\n100,40\n-100,40\n' >csv/neg.csv
printf 'area,hull_perimeter\n100,40\n0,40\n' >csv/zero.csv
printf 'area,hull_perimeter\n100,40\n100,abc\n' >csv/text.csv
printf 'area,hull_perimeter\n100,\n' >csv/blank.csv
printf 'area,hull_perimeter\n0x10,40\n' >csv/hex.csv
printf 'area,hull_perimeter\n1e400,40\n' >csv/overflow.csv
printf 'area\n100\n' >csv/missing.csv
printf 'area,hull_perimeter,hull_perimeter\n100,40,40\n' >csv/dup.csv
printf 'area;hull_perimeter\n100;40\n' >csv/semicolon.csv
printf 'area,hull_perimeter\n100,40\n100,40,5\n' >csv/ragged.csv
printf 'area,hull_perimeter\n"100,40\n' >csv/quote.csv
printf 'area,hull_perimeter\n100\00040\n' >csv/nul.csv
printf '' >csv/empty.csv
printf 'area,hull_perimeter\n' >csv/header.csv
printf 'area,hull_perimeter\n100,10\n' >csv/circle.csv
printf 'area,hull_perimeter\n1e-300,1e-149\n' >csv/tiny.csv
printf 'area,hull_perimeter,weight\n100,40,-1\n' >csv/negweight.csv
printf 'area,hull_perimeter,weight\n100,40,0\n200,60,0\n' >csv/zeroweight.csv
printf 'area,hull_perimeter\n100,40\n' >csv/one.csv
printf 'area,hull_perimeter\n100,40\n100,40\n100,40\n' >csv/same.csv
printf 'k,area,perimeter\n0.5,1,4\n0.4,2,6\n' >csv/ksum.csv
printf 'k,area,perimeter\n-1,1,4\n2,2,6\n' >csv/kneg.csv
# Feed descriptions that are not feedcov's.
echo '[1, 2, 3]' >json/array.json
echo '{"a": {"b": 1}}' >json/other.json
echo 'null' >json/null.json
printf '' >json/empty.json
echo '{"kind": "identical", "shape_factor": 1e400}' >json/hugenum.json
echo '{"kind": "identical", "shape_factor": 0.5}' >json/badsf.json
echo '{"kind": "identical", "shape_factor": 1.2, "kind": "mixture"}' >json/dupkey.json
echo '{"kind": 7}' >json/kindnum.json
echo '{"kind": "mixture", "types": []}' >json/nomix.json
echo '{"kind": "identical", "shape_factor": 1.2} and more' >json/trailing.json
python3 -c 'print("[" * 100000 + "]" * 100000)' >json/deep.json
# Report folders for compare, from the tables.
"$FC" analyze --particles csv/good.csv -o ra --bootstrap 20 --gof-resamples 19 --no-plots -q 2>stderr.txt &&
  "$FC" analyze --particles csv/good2.csv -o rb --bootstrap 20 --gof-resamples 19 --no-plots -q 2>>stderr.txt ||
  { bad "fixture report folders"; cat stderr.txt; }
mkdir -p notjson arrayjson nancsv
echo '{"omega_opt":' >notjson/summary.json
echo '[]' >arrayjson/summary.json
cp ra/summary.json nancsv/
cp csv/nan.csv nancsv/particles.csv
echo x >afile # a file where a folder is needed: unwritable even for root

# ---- every command: usage ----
check 2 "feedcov: unknown command 'predcit' (see feedcov --help)" -- "$FC" predcit
check 2 "feedcov predict: unknown option '--bogus' (see feedcov predict --help)" -- "$FC" predict --shape-factor 1 --bogus
check 2 "feedcov fit: option --bootstrap needs a value (see feedcov fit --help)" -- "$FC" fit csv/good.csv --bootstrap
check 2 "re:feedcov simulate: no particles given: use --rect.*" -- "$FC" simulate
check 2 "feedcov measure: no image given (see feedcov measure --help)" -- "$FC" measure
check 2 "feedcov measure: option '--no-curvature' takes no value, '--no-curvature=1' gives one (see feedcov measure --help)" m.csv -- "$FC" measure --no-curvature=1 img/disc.png -o m.csv
check 2 "feedcov measure: ambiguous option '--s': it abbreviates --scale, --split, --shadows (see feedcov measure --help)" m.csv -- "$FC" measure --s 1 img/disc.png -o m.csv
check 2 "feedcov measure: --texture: 'maybe' is not one of auto, on, off" m.csv -- "$FC" measure --texture maybe img/disc.png -o m.csv
check 2 "feedcov measure: --grow: 'maybe' is not one of auto, on, off" m.csv -- "$FC" measure --grow maybe img/disc.png -o m.csv
check 2 "feedcov measure: --faint: '1' is not one of auto, on, off" m.csv -- "$FC" measure --faint 1 img/disc.png -o m.csv
check 2 "feedcov simulate: unknown option '--bogus=3' (see feedcov simulate --help)" -- "$FC" simulate --rect 1,1 --bogus=3
check 2 "feedcov analyze: no report folder: give -o OUTDIR" -- "$FC" analyze img/disc.png --scale 0.1
check 2 "feedcov compare: give at least two report folders of feedcov analyze" -- "$FC" compare ra -o c

# ---- predict: particle tables ----
check 5 "feedcov predict: csv/nan.csv:3: column 'area': 'nan' is not a finite number" -- "$FC" predict --particles csv/nan.csv
check 3 "feedcov predict: csv/hugeweight.csv: particle 1: weight 1e+308 is invalid: it must be in [0, 1e300]" -- "$FC" predict --particles csv/hugeweight.csv
check 5 "feedcov predict: csv/inf.csv:3: column 'area': 'inf' is not a finite number" -- "$FC" predict --particles csv/inf.csv
check 5 "feedcov predict: csv/minf.csv:2: column 'hull_perimeter': '-inf' is not a finite number" -- "$FC" predict --particles csv/minf.csv
check 3 "feedcov predict: csv/neg.csv:3: column 'area': -100 must be > 0" -- "$FC" predict --particles csv/neg.csv
check 3 "feedcov predict: csv/zero.csv:3: column 'area': 0 must be > 0" -- "$FC" predict --particles csv/zero.csv
check 5 "feedcov predict: csv/text.csv:3: column 'hull_perimeter': 'abc' is not a number" -- "$FC" predict --particles csv/text.csv
check 5 "feedcov predict: csv/blank.csv:2: column 'hull_perimeter': '' is not a number" -- "$FC" predict --particles csv/blank.csv
check 5 "feedcov predict: csv/hex.csv:2: column 'area': '0x10' is not a number" -- "$FC" predict --particles csv/hex.csv
check 5 "feedcov predict: csv/overflow.csv:2: column 'area': '1e400' is not a finite number" -- "$FC" predict --particles csv/overflow.csv
check 5 "feedcov predict: csv/missing.csv:1: required column 'hull_perimeter' is missing" -- "$FC" predict --particles csv/missing.csv
check 5 "feedcov predict: csv/dup.csv:1: column 'hull_perimeter' appears twice (fields 2 and 3)" -- "$FC" predict --particles csv/dup.csv
check 5 "feedcov predict: csv/semicolon.csv:1: required column 'area' is missing" -- "$FC" predict --particles csv/semicolon.csv
check 5 "feedcov predict: csv/ragged.csv:3: 3 fields, but the header has 2" -- "$FC" predict --particles csv/ragged.csv
check 5 "feedcov predict: csv/quote.csv:2: unterminated quote" -- "$FC" predict --particles csv/quote.csv
check 5 "feedcov predict: csv/nul.csv:2: NUL byte in the line (not a text table?)" -- "$FC" predict --particles csv/nul.csv
check 5 "feedcov predict: csv/empty.csv: empty file: no header line" -- "$FC" predict --particles csv/empty.csv
check 5 "feedcov predict: csv/header.csv: no data rows after the header" -- "$FC" predict --particles csv/header.csv
check 3 "feedcov predict: csv/circle.csv: particle 1: perimeter 10 is below that of a circle of area 100 (35.449077018110323): shape factor 0.282094792 < 1" -- "$FC" predict --particles csv/circle.csv
check 3 "feedcov predict: csv/tiny.csv: particle 1: area 1e-300 is outside [1e-250, 1e250]" -- "$FC" predict --particles csv/tiny.csv
check 3 "feedcov predict: csv/negweight.csv:2: column 'weight': -1 must be >= 0" -- "$FC" predict --particles csv/negweight.csv
check 3 "feedcov predict: csv/zeroweight.csv: particle sample: the weights sum to 0" -- "$FC" predict --particles csv/zeroweight.csv
check 4 "feedcov predict: csv/none.csv: cannot open: No such file or directory" -- "$FC" predict --particles csv/none.csv
check 3 "feedcov predict: csv/ksum.csv: mixture: number fractions k sum to 0.90000000000000002, not 1 (tolerance 1e-06)" -- "$FC" predict --mixture csv/ksum.csv
check 3 "feedcov predict: csv/kneg.csv:2: column 'k': -1 must be >= 0" -- "$FC" predict --mixture csv/kneg.csv
# A byte-order mark and CRLF line ends are accepted and change nothing.
"$FC" predict --particles csv/plain.csv --json 2>/dev/null | grep -v '"description"' >plain.json
for f in bom crlf; do
  check 0 "" -- "$FC" predict --particles "csv/$f.csv" --json
  grep -v '"description"' stdout.txt | cmp -s - plain.json || bad "csv/$f.csv: output differs from csv/plain.csv"
done
# ---- predict: feed descriptions ----
check 5 "feedcov predict: json/array.json: the top level must be a JSON object" -- "$FC" predict --feed json/array.json
check 5 "feedcov predict: json/other.json: not a feedcov feed: no \"kind\" (identical, mixture, lognormal)" -- "$FC" predict --feed json/other.json
check 5 "feedcov predict: json/null.json: the top level must be a JSON object" -- "$FC" predict --feed json/null.json
check 5 "feedcov predict: json/empty.json: not valid JSON (near byte 0)" -- "$FC" predict --feed json/empty.json
check 5 "feedcov predict: json/hugenum.json: identical feed: \"shape_factor\" must be a finite number" -- "$FC" predict --feed json/hugenum.json
check 3 "feedcov predict: json/badsf.json: shape factor 0.5 is invalid: it must be a finite number >= 1 (1 is a circle)" -- "$FC" predict --feed json/badsf.json
check 5 "feedcov predict: json/dupkey.json: top level: key \"kind\" appears twice" -- "$FC" predict --feed json/dupkey.json
check 5 "feedcov predict: json/kindnum.json: \"kind\" must be a string" -- "$FC" predict --feed json/kindnum.json
check 5 "feedcov predict: json/nomix.json: a mixture needs a non-empty array \"types\"" -- "$FC" predict --feed json/nomix.json
check 5 "feedcov predict: json/trailing.json: not valid JSON (near byte 43)" -- "$FC" predict --feed json/trailing.json
check 5 "feedcov predict: json/deep.json: not valid JSON (near byte 1000)" -- "$FC" predict --feed json/deep.json
# ---- predict: option values ----
check 3 "feedcov predict: --omega: -1 is negative: the deposition ratio must be >= 0" -- "$FC" predict --shape-factor 1 --omega -1
check 2 "feedcov predict: --omega: 'nan' is not a finite number" -- "$FC" predict --shape-factor 1 --omega nan
check 2 "feedcov predict: --omega: 'inf' is not a finite number" -- "$FC" predict --shape-factor 1 --omega inf
check 2 "feedcov predict: --omega: '1e999' is not a finite number" -- "$FC" predict --shape-factor 1 --omega 1e999
check 2 "feedcov predict: --omega: '0x10' is not a finite number" -- "$FC" predict --shape-factor 1 --omega 0x10
check 0 "" -- "$FC" predict --shape-factor 1 --omega 1e-320 --json
grep -q '"omega":[[:space:]]*9.99988867182683e-321,' stdout.txt || bad "--omega 1e-320 was not read as the subnormal it is"
check 3 "feedcov predict: --shape-factor: shape factor 0.99999999 is invalid: it must be a finite number >= 1 (1 is a circle)" -- "$FC" predict --shape-factor 0.99999999
check 3 "feedcov predict: --shape-factor: shape factor 1e+300 is too large (at most 1e150)" -- "$FC" predict --shape-factor 1e300
check 3 "feedcov predict: --curve: 0 points: give at least 2" -- "$FC" predict --shape-factor 1 --curve 0
check 2 "feedcov predict: --curve: '99999999999' is not a whole number in [0, 1000000]" -- "$FC" predict --shape-factor 1 --curve 99999999999
check 3 "feedcov predict: --omega-max: 0 must be > 0" -- "$FC" predict --shape-factor 1 --curve 5 --omega-max 0
check 3 "feedcov predict: plane area 0 is invalid: it must be finite and > 0" -- "$FC" predict --shape-factor 1 --plane-area 0 --count 5
check 3 "feedcov predict: particle count 1e+300 is invalid: it must be a whole number in [1, 1e18]" -- "$FC" predict --shape-factor 1 --plane-area 10 --count 1e300
check 3 "feedcov predict: --lognormal: lognormal area: sigma_A = -0.6 is invalid: it must be in [0, 8]" -- "$FC" predict --lognormal 3.9,-0.6,-2.1,0.62
# ---- predict: outputs ----
check 6 "feedcov predict: nodir/out.txt: cannot write: No such file or directory" nodir -- "$FC" predict --shape-factor 1 -o nodir/out.txt
check 6 "feedcov predict: afile/out.txt: cannot write: Not a directory" -- "$FC" predict --shape-factor 1 -o afile/out.txt
check 6 "feedcov predict: /dev/full: write failed: No space left on device" -- "$FC" predict --shape-factor 1 -o /dev/full
check 6 "feedcov predict: standard output: write failed: No space left on device" -- sh -c '"$0" predict --shape-factor 1 >/dev/full' "$FC"
check 6 "re:feedcov predict: /proc/version: cannot write: .*" -- "$FC" predict --shape-factor 1 -o /proc/version
echo old >kept.txt
check 3 "feedcov predict: --shape-factor: shape factor 0.5 is invalid: it must be a finite number >= 1 (1 is a circle)" -- "$FC" predict --shape-factor 0.5 -o kept.txt
[[ $(cat kept.txt) == old ]] || bad "a failed predict -o replaced the existing file"

# ---- fit ----
check 3 "feedcov fit: csv/one.csv: 1 particle: fitting a distribution needs at least 3" -- "$FC" fit csv/one.csv
check 3 "feedcov fit: csv/same.csv: area: all 3 values are equal (100): a lognormal fit needs spread" -- "$FC" fit csv/same.csv
check 5 "feedcov fit: csv/text.csv:3: column 'hull_perimeter': 'abc' is not a number" -- "$FC" fit csv/text.csv
check 5 "feedcov fit: standard input:3: column 'area': 'nan' is not a finite number" -- sh -c '"$0" fit - <csv/nan.csv' "$FC"
check 3 "feedcov fit: --bootstrap: 0 resamples: give at least 20" -- "$FC" fit csv/good.csv --bootstrap 0
check 2 "feedcov fit: --bootstrap: '-1' is not a non-negative whole number" -- "$FC" fit csv/good.csv --bootstrap -1
check 2 "feedcov fit: --bootstrap: '1e12' is not a whole number in [0, 1000000]" -- "$FC" fit csv/good.csv --bootstrap 1e12
check 2 "feedcov fit: --gof-resamples: 'nan' is not a whole number in [0, 1000000]" -- "$FC" fit csv/good.csv --gof-resamples nan
check 3 "feedcov fit: --level: 1 is invalid: give a level in [0.5, 1)" -- "$FC" fit csv/good.csv --level 1
check 2 "feedcov fit: --precision: 'inf' is not a finite number" -- "$FC" fit csv/good.csv --precision inf
check 3 "feedcov fit: --precision: -1 is invalid: give a relative half-width in (0, 1)" -- "$FC" fit csv/good.csv --precision -1
check 6 "feedcov fit: --plots: cannot create directory afile/plots: Not a directory" -- "$FC" fit csv/good.csv --bootstrap 20 --gof-resamples 19 --plots afile/plots
check 6 "feedcov fit: /dev/full: write failed: No space left on device" -- "$FC" fit csv/good.csv --bootstrap 20 --gof-resamples 19 -o /dev/full

# ---- simulate ----
check 3 "feedcov simulate: drops = 0: at least one particle must be dropped" -- "$FC" simulate --rect 1x2 --drops 0
check 3 "feedcov simulate: replicas = 0 is invalid: give 1 to 1e7" -- "$FC" simulate --rect 1x2 --replicas 0
check 3 "feedcov simulate: threads = 0 is invalid: give 1 to 1024" -- "$FC" simulate --rect 1x2 --threads 0
check 2 "feedcov simulate: --threads: '5000' is not a whole number in [0, 1024]" -- "$FC" simulate --rect 1x2 --threads 5000
check 2 "feedcov simulate: --drops: '-5' is not a non-negative whole number" -- "$FC" simulate --rect 1x2 --drops -5
check 3 "feedcov simulate: --rect 0x2: rectangle 0x2 is invalid: width and height must be finite and > 0" -- "$FC" simulate --rect 0x2
check 2 "feedcov simulate: --rect: 'nanx2' is not of the form AxB[:k]" -- "$FC" simulate --rect nanx2
check 2 "feedcov simulate: --omega-max: 'inf' is not a finite number" -- "$FC" simulate --rect 1x2 --omega-max inf
check 3 "feedcov simulate: --points: 0 gives an empty omega grid; give at least 1" -- "$FC" simulate --rect 1x2 --points 0
check 3 "feedcov simulate: --ellipse 1x2: ellipse polygon of 2 vertices is invalid: give 8 to 100000" -- "$FC" simulate --ellipse 1x2 --ellipse-vertices 2
check 3 "feedcov simulate: --polygon 2:1: 2 sides: give a whole number from 3 to 100000" -- "$FC" simulate --polygon 2:1
check 3 "feedcov simulate: --shape-factor 1e+300: shape factor 1e+300 is invalid: it must be in [1, 1e4] (1 is a disc)" -- "$FC" simulate --shape-factor 1e300
check 5 "feedcov simulate: csv/nan.csv:3: column 'area': 'nan' is not a finite number" -- "$FC" simulate --sample csv/nan.csv
check 6 "feedcov simulate: /dev/full: write failed: No space left on device" -- "$FC" simulate --rect 1x2 --drops 200 --replicas 2 -o /dev/full
# more particles than the machine can hold: refused before allocating (exit 8, not 1)
check 8 "re:feedcov simulate: --drops 1000000000 with 64 thread\(s\) needs about 3200\.0 GB, more than this machine's [0-9.]+ GB of memory" -- "$FC" simulate --rect 1x2 --drops 1000000000 --threads 64 --replicas 64
# (these two were "mixture type 1: area inf" and "drops = 0" before 9aeeadb)
check 3 "feedcov simulate: --rect 1e300x1e300: rectangle 1e+300x1e+300 is invalid: width and height must be within [1e-100, 1e100]" -- "$FC" simulate --rect 1e300x1e300 --drops 100
check 3 "feedcov simulate: --png-particles: 0: give at least 1" out.png -- "$FC" simulate --rect 1x2 --drops 100 --png out.png --png-particles 0

# ---- measure: image files ----
# (every failing measure writes to -o out.csv, which must not appear)
m() { check "$1" "$2" out.csv -- "$FC" measure "${@:3}" -o out.csv -q; }
m 5 "feedcov measure: img/zero.png: empty file (0 bytes)" img/zero.png
m 5 "feedcov measure: img/trunc.png: truncated PNG (no IEND chunk at the end)" img/trunc.png
m 5 "feedcov measure: img/sig.png: malformed PNG: no IHDR header" img/sig.png
m 5 "feedcov measure: img/zero.jpg: empty file (0 bytes)" img/zero.jpg
m 5 "feedcov measure: img/trunc.jpg: truncated JPEG (no end-of-image marker)" img/trunc.jpg
m 5 "feedcov measure: img/soi.jpg: malformed or truncated JPEG: no frame header" img/soi.jpg
m 5 "feedcov measure: img/zero.tif: empty file (0 bytes)" img/zero.tif
m 5 "feedcov measure: img/hdr.tif: truncated TIFF header" img/hdr.tif
m 5 "feedcov measure: img/trunc.tif: truncated TIFF (image data beyond the end of the file)" img/trunc.tif
m 5 "feedcov measure: img/width0.tif: malformed TIFF: no image width or height" img/width0.tif
m 9 "feedcov measure: img/blobs.gif: unsupported image format (GIF): give a PNG, JPEG or TIFF file" img/blobs.gif
m 4 "feedcov measure: img/none.png: cannot open: No such file or directory" img/none.png
# (before 9aeeadb: libpng's and libjpeg's own lines came first and the damaged JPEG was
# measured; width 0 was "over the pixel limit" (8); a folder was "out of memory" (1))
m 5 "feedcov measure: img/crc.png: corrupt PNG: CRC error in chunk IHDR" img/crc.png
m 5 "feedcov measure: img/corrupt.jpg: corrupt JPEG: Unsupported marker type 0x13" img/corrupt.jpg
m 5 "feedcov measure: img/width0.png: malformed PNG: width or height 0" img/width0.png
m 4 "feedcov measure: img: cannot open: Is a directory" img
# --camera (issue 19): a missing file, bad JSON, not a camera file, another image size;
# calibrate without views enough
printf '{"format":"feedcov-camera","version":1,"width":10,"height":10,"camera_matrix":{"fx":900,"fy":900,"cx":5,"cy":5},"distortion":{"k1":0,"k2":0,"p1":0,"p2":0,"k3":0},"rms_px":0.1,"views":3}' >cam10.json
printf '{"format":"feedcov-camera",' >camtrunc.json
printf '{"format":"feedcov-camera","version":1}' >campart.json
m 4 "feedcov measure: nocam.json: cannot open: No such file or directory" img/disc.png --chessboard 6x4:4 --camera nocam.json
m 5 "feedcov measure: camtrunc.json: not valid JSON (near byte 26)" img/disc.png --chessboard 6x4:4 --camera camtrunc.json
m 5 "feedcov measure: campart.json: not a camera file: 'camera_matrix' or 'distortion' is missing or not an object" img/disc.png --chessboard 6x4:4 --camera campart.json
m 3 "feedcov measure: img/disc.png: the camera was calibrated on 10 x 10 photos, this one is 100 x 80 (a camera file fits one image size and orientation)" img/disc.png --chessboard 6x4:4 --camera cam10.json
m 2 "feedcov measure: --camera: give --chessboard or --aruco too (the lens is undone on the way to the tray plane)" img/disc.png --camera cam10.json
# (analyze -q: the image's own message is quiet, as for an unreadable image)
check 3 "feedcov analyze: no image gave particles: no report" camrep -- "$FC" analyze img/disc.png --chessboard 6x4:4 --camera cam10.json -q -o camrep
check 5 "feedcov analyze: camtrunc.json: not valid JSON (near byte 26)" camrep -- "$FC" analyze img/disc.png --chessboard 6x4:4 --camera camtrunc.json -q -o camrep
check 3 "feedcov calibrate: 0 boards found in 1 photo: a camera calibration needs at least 3 views (photos of the board at different angles and places)" cam.json -- "$FC" calibrate img/disc.png --chessboard 6x4:4 -q -o cam.json
check 2 "feedcov calibrate: give -o camera.json (the camera file to write)" -- "$FC" calibrate img/disc.png --chessboard 6x4:4
check 2 "feedcov calibrate: give --chessboard COLSxROWS:SQUARE_MM (the boards in the photos)" cam.json -- "$FC" calibrate img/disc.png -o cam.json
check 3 "feedcov measure: --boards: 9 is outside 1..8" m.csv -- "$FC" measure img/disc.png --chessboard 6x4:4 --boards 9 -o m.csv
check 2 "feedcov calibrate: --boards: 'z' is not a whole number in [0, 1000]" cam.json -- "$FC" calibrate img/disc.png --chessboard 6x4:4 --boards z -o cam.json
check 2 "feedcov calibrate: -o img/disc.png: the same file as the input img/disc.png" -- "$FC" calibrate img/disc.png --chessboard 6x4:4 -o img/disc.png
check 2 "feedcov measure: -o cam10.json: the same file as the input --camera cam10.json" -- "$FC" measure img/disc.png --chessboard 6x4:4 --camera cam10.json -o cam10.json
# Absurd declared sizes: refused from the header, before a pixel buffer is allocated (the
# 100000 x 100000 grey image would need 10 GB; here the address space is 500 MB).
limited() { if [[ $SAN == 1 ]]; then "$@"; else (ulimit -v 500000 && exec "$@"); fi; }
check 8 "feedcov measure: img/huge.png: image of 100000 x 100000 pixels exceeds the limit of 250000000 pixels" out.csv -- limited "$FC" measure img/huge.png -o out.csv -q
check 8 "feedcov measure: img/huge.jpg: image of 65535 x 65535 pixels exceeds the limit of 250000000 pixels" out.csv -- limited "$FC" measure img/huge.jpg -o out.csv -q
check 8 "feedcov measure: img/huge.tif: image of 100000 x 100000 pixels exceeds the limit of 250000000 pixels" out.csv -- limited "$FC" measure img/huge.tif -o out.csv -q
m 8 "feedcov measure: img/disc.tif: image of 100 x 80 pixels exceeds the limit of 7999 pixels" img/disc.tif --max-pixels 7999
# Images with nothing, or too little, to measure.
m 10 "feedcov measure: img/white.png: no particles found: nothing stands out from the background (largest colour distance 0.0001)" img/white.png
# without -o: standard output stays empty (the header is held until the table is whole)
check 10 "feedcov measure: img/white.png: no particles found: nothing stands out from the background (largest colour distance 0.0001)" -- "$FC" measure img/white.png -q
m 10 "feedcov measure: img/black.png: no particles found: nothing stands out from the background (largest colour distance 0.0001)" img/black.png
m 10 "feedcov measure: img/pixel.png: no particles found: nothing stands out from the background (largest colour distance 0.0001)" img/pixel.png
m 10 "feedcov measure: img/row.png: no particles found: all 1 blobs rejected: 1 smaller than 20 px, 0 cut by the border" img/row.png
m 10 "feedcov measure: img/column.png: no particles found: all 1 blobs rejected: 1 smaller than 20 px, 0 cut by the border" img/column.png
# ---- belt (issue 21): options, inputs, nothing written on failure ----
bl() { check "$1" "$2" out.json -- "$FC" belt "${@:3}" --json -o out.json -q; }
bl 2 "feedcov belt: no image or --video given (see feedcov belt --help)"
bl 2 "feedcov belt: --every applies to --video only" img/disc.png --every 2
bl 3 "feedcov belt: --every: 0: give 1 or more" --video v.avi --every 0
bl 2 "feedcov belt: --feed and --report: give at most one" img/disc.png --feed a.json --report d
bl 2 "feedcov belt: --belt-width and --belt-speed: give both or neither" img/disc.png --belt-width 1
bl 2 "feedcov belt: --belt-width and --belt-speed need the feed (--feed or --report)" img/disc.png --belt-width 1 --belt-speed 2
bl 3 "feedcov belt: --belt-speed: -2 is not positive" img/disc.png --belt-width 1 --belt-speed -2
bl 3 "feedcov belt: --solidity: 1.5 is outside (0, 1]" img/disc.png --solidity 1.5
bl 3 "feedcov belt: --level: 1 is outside (0, 1)" img/disc.png --level 1
bl 2 "feedcov belt: --lighting: 'x' is not one of auto, on, off" img/disc.png --lighting x
# an empty belt, and frames that cannot be read
bl 10 "feedcov belt: no particle in any of the 1 frames: the belt is empty, or the particles do not stand out from it (try --threshold)" img/white.png
bl 4 "feedcov belt: img/none.png: cannot open: No such file or directory" img/none.png
bl 5 "feedcov belt: img/trunc.png: truncated PNG (no IEND chunk at the end)" img/trunc.png
bl 4 "feedcov belt: img/none.avi: cannot open: No such file or directory" --video img/none.avi
printf 'not a video\n' >img/text.avi
bl 4 "feedcov belt: img/text.avi: cannot be opened as a video" --video img/text.avi
bl 4 "feedcov belt: --report img: cannot read summary.json (not a feedcov analyze report?)" img/disc.png --report img
bl 4 "feedcov belt: json/none.json: cannot open: No such file or directory" img/disc.png --feed json/none.json
# outputs that would overwrite an input or each other
check 2 "feedcov belt: -o img/disc.png: the same file as the input img/disc.png" -- "$FC" belt img/disc.png -o img/disc.png -q
check 2 "feedcov belt: --html out.json: the same file as the output -o out.json" out.json -- "$FC" belt img/disc.png -o out.json --html out.json -q
# a good frame and a bad one: the good one written, the exit code the bad one's
check 4 "feedcov belt: img/none.png: cannot open: No such file or directory" -- "$FC" belt img/disc.png img/none.png --json -o belt.json --html belt.html -q
if [[ ! -s belt.json || ! -s belt.html ]] || ! grep -q '"frames":[[:space:]]*1' belt.json; then
  bad "belt: the good frame's JSON and page were not written"
fi
rm -f belt.json belt.html

# One particle: one row, its area that of the disc's dark pixels (a hard-edged image).
check 0 "" -- "$FC" measure img/disc.png -o - -q
rows=$(grep -vc '^#\|^image,' stdout.txt)
area=$(awk -F, '!/^#|^image,/ { print $5 }' stdout.txt)
[[ $rows -eq 1 ]] && awk -v a="$area" -v n="$(cat img/disc.count)" 'BEGIN { exit !(a == n) }' ||
  bad "one particle: $rows rows, area $area, not $(cat img/disc.count)"
check 0 "" -- "$FC" measure img/disc.tif -o - -q
[[ $(awk -F, '!/^#|^image,/ { print $5 }' stdout.txt) == "$area" ]] || bad "the TIFF and PNG of one particle differ"
# Particles touching everywhere: 81 overlapping discs are one blob, kept whole (the README's
# known limit: a solid mass is not split), never a crash or a made-up count.
check 0 "" -- "$FC" measure img/touching.png -o - -q
[[ $(grep -vc '^#\|^image,' stdout.txt) -eq 1 ]] || bad "touching discs: expected one blob"
# Option values.
m 3 "feedcov measure: --scale: 0 is not positive" img/disc.png --scale 0
m 3 "feedcov measure: --scale: -1 is not positive" img/disc.png --scale -1
m 2 "feedcov measure: --scale: 'nan' is not a finite number" img/disc.png --scale nan
m 2 "feedcov measure: --dpi: 'inf' is not a finite number" img/disc.png --dpi inf
m 2 "feedcov measure: --threads: '100000' is not a whole number in [0, 1024]" img/disc.png --threads 100000
m 3 "feedcov measure: --max-pixels: must be at least 1" img/disc.png --max-pixels 0
m 3 "feedcov measure: --ring: 9 is outside 1..8" img/disc.png --ring 9
m 3 "feedcov measure: --threshold: 0 is outside (0, 1.8) (a fraction of full scale)" img/disc.png --threshold 0
m 3 "feedcov measure: --min-area: 0 must be >= 1 pixel" img/disc.png --min-area 0
m 10 "feedcov measure: img/disc.png: no particles found: all 1 blobs rejected: 1 smaller than 1e+300 px, 0 cut by the border" img/disc.png --min-area 1e300
m 3 "feedcov measure: --scale: 1e+300 mm per pixel is outside [1e-100, 1e100]" img/disc.png --scale 1e300
# Outputs.
check 6 "feedcov measure: afile/out.csv: cannot write: Not a directory" -- "$FC" measure img/disc.png -o afile/out.csv -q
check 6 "feedcov measure: /dev/full: write failed: No space left on device" -- "$FC" measure img/disc.png -o /dev/full -q

# ---- analyze ----
a() { check "$1" "$2" r -- "$FC" analyze "${@:3}" -o r --bootstrap 20 --gof-resamples 19 --no-plots -q; }
a 4 "feedcov analyze: no image gave particles: no report" img/none.png --scale 0.1
a 5 "feedcov analyze: no image gave particles: no report" img/trunc.jpg --scale 0.1
a 8 "feedcov analyze: no image gave particles: no report" img/huge.png --scale 0.1
a 10 "feedcov analyze: no image gave particles: no report" img/white.png --scale 0.1
a 5 "feedcov analyze: csv/nan.csv:3: column 'area': 'nan' is not a finite number" --particles csv/nan.csv
a 5 "feedcov analyze: csv/empty.csv: empty file: no header line" --particles csv/good.csv csv/empty.csv
a 3 "feedcov analyze: --scale: 0 is not positive" img/disc.png --scale 0
a 2 "feedcov analyze: --scale: 'inf' is not a finite number" img/disc.png --scale inf
a 3 "feedcov analyze: --scale: 1e+300 mm per pixel is outside [1e-100, 1e100]" img/disc.png --scale 1e300
a 3 "feedcov analyze: --dpi: 1e-300 gives 2.54e+301 mm per pixel, outside [1e-100, 1e100]" img/disc.png --dpi 1e-300
a 3 "feedcov analyze: --belt-width: 0 must be > 0" --particles csv/good.csv --belt-width 0 --belt-speed 1
a 3 "feedcov analyze: --belt-speed: -2 must be > 0" --particles csv/good.csv --belt-width 1 --belt-speed -2
a 2 "feedcov analyze: --plane-rate: 'nan' is not a finite number" --particles csv/good.csv --plane-rate nan
a 3 "feedcov analyze: --areal-density: 0 must be > 0" --particles csv/good.csv --plane-rate 1 --areal-density 0
a 3 "feedcov analyze: --omega: -1 is negative" --particles csv/good.csv --omega -1
a 3 "feedcov analyze: --sorter-capacity: 2 is a coverage fraction: at most 1" --particles csv/good.csv --sorter-capacity 2
a 3 "feedcov analyze: capacity.plane_rate_m2_per_s overflows: the feeder values (--belt-width, --belt-speed, --plane-rate, --areal-density, --sample-mass, --omega) are too large" --particles csv/good.csv --belt-width 1e300 --belt-speed 1e300
a 3 "feedcov analyze: capacity.at_omega.feed_area_m2_per_s overflows: the feeder values (--belt-width, --belt-speed, --plane-rate, --areal-density, --sample-mass, --omega) are too large" --particles csv/good.csv --plane-rate 1e100 --omega 1e300
a 2 "feedcov analyze: --threads: '1000' is not a whole number in [0, 256]" img/disc.png --scale 0.1 --threads 1000
a 2 "feedcov analyze: --bootstrap: '1000000' is not a whole number in [0, 100000]" --particles csv/good.csv --bootstrap 1000000
a 3 "feedcov analyze: --level: 1 is outside (0.5, 1)" --particles csv/good.csv --level 1
# The image options measure, analyze and belt share: one parser (src/cli/image_opts.c),
# one message for one bad value in every command.
for cmd in measure analyze belt; do
  case $cmd in
  measure) run1() { m "$@"; } ;;
  analyze) run1() { a "$@"; } ;;
  belt) run1() { bl "$@"; } ;;
  esac
  run1 3 "feedcov $cmd: --threshold: 1.8 is outside (0, 1.8) (a fraction of full scale)" img/disc.png --scale 0.1 --threshold 1.8
  run1 2 "feedcov $cmd: --threshold: 'x' is not a finite number" img/disc.png --scale 0.1 --threshold x
  run1 3 "feedcov $cmd: --min-area: 0.5 must be >= 1 pixel" img/disc.png --scale 0.1 --min-area 0.5
  run1 3 "feedcov $cmd: --scale: -2 is not positive" img/disc.png --scale -2
  run1 3 "feedcov $cmd: --scale: 1e+300 mm per pixel is outside [1e-100, 1e100]" img/disc.png --scale 1e300
done
for cmd in measure belt; do
  case $cmd in
  measure) run1() { m "$@"; } ;;
  belt) run1() { bl "$@"; } ;;
  esac
  run1 2 "feedcov $cmd: --faint: 'sometimes' is not one of auto, on, off" img/disc.png --faint sometimes
  run1 3 "feedcov $cmd: --max-pixels: must be at least 1" img/disc.png --max-pixels 0
done
check 6 "feedcov analyze: afile/r: cannot create the report folder: Not a directory" -- "$FC" analyze --particles csv/good.csv -o afile/r -q
check 6 "feedcov analyze: ra already exists: give another -o or --force to replace it" -- "$FC" analyze --particles csv/good.csv -o ra -q
check 6 "feedcov analyze: /dev/full already exists: give another -o or --force to replace it" -- "$FC" analyze --particles csv/good.csv -o /dev/full -q
# A BOM and CRLF table analyses like the plain one.
check 0 "" -- "$FC" analyze --particles csv/crlf.csv -o rc --bootstrap 20 --gof-resamples 19 --no-plots -q
grep -q '"n_particles":[[:space:]]*2,' rc/summary.json 2>/dev/null || bad "analyze of a CRLF table: no 2 particles"
rm -rf rc

# ---- compare ----
c() { check "$1" "$2" c -- "$FC" compare "${@:3}" -o c --bootstrap 20 --permutations 19 -q; }
c 4 "feedcov compare: nothing: cannot read summary.json: No such file or directory (is it a feedcov analyze folder?)" ra nothing
c 5 "feedcov compare: notjson/summary.json: not valid JSON (not a feedcov analyze summary)" ra notjson
c 5 "feedcov compare: arrayjson/summary.json: not a feedcov analyze summary (no omega_opt)" ra arrayjson
c 5 "feedcov compare: nancsv/particles.csv:3: column 'area': 'nan' is not a finite number" ra nancsv
c 3 "feedcov compare: --bootstrap: 0 resamples: give at least 20" ra rb --bootstrap 0
c 2 "feedcov compare: --permutations: '1e9' is not a whole number in [0, 1000000]" ra rb --permutations 1e9
c 3 "feedcov compare: --level: 2 is outside (0.5, 1)" ra rb --level 2
c 8 "feedcov compare: 17 batches: at most 16" ra rb ra rb ra rb ra rb ra rb ra rb ra rb ra rb ra
check 6 "feedcov compare: afile/c: cannot create the folder: Not a directory" -- "$FC" compare ra rb -o afile/c --bootstrap 20 --permutations 19 -q

# ---- 10 million rows (1 million under the sanitizers) ----
# predict keeps every particle (the outputs are sums over all of them, at omegas the
# optimiser picks, with c_i from the sample's means, so one pass cannot give them): the
# bound is memory per row, 64 bytes, above a 100 MB base. The rows repeat a period of 350
# (area 100 + i mod 50, perimeter 45 + i mod 7): the table must equal that of one period.
N=10000000
[[ $SAN == 1 ]] && N=1000000
gen() { awk -v n="$1" 'BEGIN { print "area,hull_perimeter"; for (i = 0; i < n; i++) printf "%d,%d\n", 100 + i % 50, 45 + i % 7 }'; }
gen 350 >csv/period.csv
"$FC" predict --particles csv/period.csv 2>&1 | tail -n +2 >period.txt
cases=$((cases + 1))
start=$SECONDS
if [[ -x /usr/bin/time ]]; then
  gen "$N" | /usr/bin/time -f %M -o mem.txt "$FC" predict --particles - >big.txt 2>big.err
else
  gen "$N" | limited "$FC" predict --particles - >big.txt 2>big.err
fi
rc=$?
secs=$((SECONDS - start))
kb=$(tail -n 1 mem.txt 2>/dev/null || echo 0)
if [[ $rc -ne 0 || -s big.err ]]; then
  bad "$N rows: exit $rc: $(head -n 2 big.err)"
elif [[ $(head -n 1 big.txt) != "feed: $N measured particles from standard input" ]]; then
  bad "$N rows: $(head -n 1 big.txt)"
elif ! tail -n +2 big.txt | cmp -s - period.txt; then
  bad "$N rows: the prediction differs from that of one period"
elif [[ $SAN != 1 && -x /usr/bin/time ]] && ((kb * 1024 > 100000000 + 64 * N)); then
  bad "$N rows: peak memory $kb kB, over 100 MB + 64 bytes per row"
else
  pass=$((pass + 1))
  echo "cli_badinput: $N rows in $secs s, peak memory ${kb} kB"
fi

# ---- SIGINT and SIGTERM in the middle of a run ----
# interrupt SIGNAL WAIT_FOR NAME -- COMMAND...: starts COMMAND (feedcov NAME) with the signal's default action (a
# script's background job would otherwise have SIGINT ignored, which feedcov respects),
# waits until a file matching WAIT_FOR exists (an output being written; "" to wait 1 s),
# sends the signal and expects exit 130, one line, and nothing of the outputs left behind.
interrupt() {
  local sig=$1 want=$2 name=$3
  shift 4
  cases=$((cases + 1))
  rm -f stdout.txt stderr.txt
  env --default-signal="$sig" "$@" >stdout.txt 2>stderr.txt &
  local pid=$! t=0 seen=0
  if [[ -z "$want" ]]; then
    sleep 1
    seen=1
  else
    while ((t < 600)) && kill -0 "$pid" 2>/dev/null; do
      if compgen -G "$want" >/dev/null; then
        seen=1
        break
      fi
      sleep 0.1
      t=$((t + 1))
    done
    sleep 0.3
  fi
  kill -s "$sig" "$pid" 2>/dev/null
  (sleep 60 && kill -s KILL "$pid") >/dev/null 2>&1 &
  local dog=$!
  wait "$pid"
  local rc=$?
  kill "$dog" 2>/dev/null
  local why=""
  [[ $seen -eq 1 ]] || why="$want never appeared"
  [[ $rc -eq 130 ]] || why="${why:+$why; }exit $rc, expected 130"
  [[ "$(cat stderr.txt)" == "feedcov $name: interrupted by SIG$sig; unfinished output removed" ]] ||
    why="${why:+$why; }message: $(head -n 2 stderr.txt | tr '\n' '|')"
  local o
  for o in sim.json out.csv rs rt; do
    [[ -e $o ]] && why="${why:+$why; }$o was left behind"
  done
  [[ -n $(leftovers) ]] && why="${why:+$why; }temporary files left: $(leftovers | tr '\n' ' ')"
  if [[ -n "$why" ]]; then bad "interrupt case $cases: $why: $*"; else pass=$((pass + 1)); fi
}
RICE="$IMG/rice-count-50-640x480-IMG_7802.jpg"
many=()
for i in $(seq 200); do many+=("$RICE"); done
interrupt INT "" simulate -- "$FC" simulate --rect 1x2 --drops 20000000 -o sim.json
interrupt INT "out.csv.tmp.*" measure -- "$FC" measure "${many[@]}" --scale 0.1 -o out.csv -q
interrupt INT "rs.tmp.*/overlays/002-*" analyze -- "$FC" analyze "${many[@]}" --scale 0.1 -o rs -q
interrupt TERM "rt.tmp.*" analyze -- "$FC" analyze --particles csv/good.csv -o rt --bootstrap 100000 -q
# SIGPIPE: standard error into a pipe whose reader has already gone (the sleep lets `true`
# exit first): the first summary line kills feedcov by SIGPIPE (exit 141), silently, and
# its temporary CSV is removed first.
cases=$((cases + 1))
rm -f out.csv
(sleep 0.3 && exec env --default-signal=PIPE "$FC" measure "${many[@]:0:5}" -o out.csv 2>&1 >/dev/null) | true
rc=${PIPESTATUS[0]}
if [[ $rc -eq 141 && ! -e out.csv && -z $(leftovers) ]]; then pass=$((pass + 1)); else
  bad "SIGPIPE on standard error: exit $rc (expected 141)$([[ -e out.csv ]] && echo ', out.csv written')$([[ -n $(leftovers) ]] && echo ', temporary files left')"
fi
# A background job started without job control has SIGINT ignored: it stays ignored.
cases=$((cases + 1))
"$FC" simulate --rect 1x2 --drops 100000 --replicas 4 -o sim.json 2>stderr.txt &
pid=$!
sleep 0.2
kill -s INT "$pid" 2>/dev/null
wait "$pid"
rc=$?
if [[ $rc -eq 0 && -s sim.json && ! -s stderr.txt ]]; then pass=$((pass + 1)); else bad "ignored SIGINT: exit $rc"; fi
rm -f sim.json

echo "cli_badinput: $cases cases, $pass passed, $fail failed"
[[ $fail -eq 0 ]]
