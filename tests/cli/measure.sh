#!/usr/bin/env bash
# feedcov measure: exit codes, messages, whole-or-nothing output, and predict reading
# its CSV. Usage: measure.sh FEEDCOV SYNTH DATA_DIR WORK_DIR. GPL-3.0-or-later.
set -u
FC=$1
SYNTH=$2
DATA=$3
W=$4
rm -rf "$W"
mkdir -p "$W"
source "$(dirname "$0")/ci.sh"
fails=0
pass=0

# expect CODE PATTERN -- command...: runs it, checks the exit code and that stderr
# matches PATTERN (extended regex) on one line
expect() {
  local code=$1 pat=$2
  shift 3
  "$@" >"$W/out" 2>"$W/err"
  local rc=$?
  if [[ $rc -ne $code ]] || { [[ -n $pat ]] && ! grep -Eq -- "$pat" "$W/err"; }; then
    echo "FAIL: $* -> exit $rc (want $code), stderr: $(head -c 300 "$W/err") (want /$pat/)"
    fails=$((fails + 1))
  else
    pass=$((pass + 1))
  fi
}
check() {
  if eval "$2"; then pass=$((pass + 1)); else echo "FAIL: $1"; fails=$((fails + 1)); fi
}

RICE=$DATA/rice-count-50-640x480-IMG_7802.jpg
BEANS=$DATA/red-beans-count-31_640x480-IMG_7804.jpg

# a synthetic scene with truth, and a uniform (all-background) one
"$SYNTH" -o "$W/scene.png" -t "$W/truth.csv" --width 600 --height 400 --count 40 --seed 7 2>/dev/null
"$SYNTH" -o "$W/blank.png" -t "$W/blank.csv" --width 300 --height 200 --count 0 --seed 7 2>/dev/null
head -c 0 /dev/null >"$W/empty.jpg"
head -c 20000 "$RICE" >"$W/cut.jpg"
echo "not an image" >"$W/text.png"

# usage and values
expect 2 "no image given" -- "$FC" measure -o "$W/x.csv"
expect 2 "unknown option '--frobnicate'" -- "$FC" measure --frobnicate "$RICE"
expect 2 "--scale and --dpi" -- "$FC" measure --scale 0.1 --dpi 300 "$RICE"
expect 3 "--scale: -1 is not positive" -- "$FC" measure --scale -1 "$RICE"
expect 3 "--scale: 0 is not positive" -- "$FC" measure --scale 0 "$RICE"
expect 3 "--dpi: -300 is not positive" -- "$FC" measure --dpi -300 "$RICE"
expect 2 "--split: 'maybe'" -- "$FC" measure --split maybe "$RICE"
expect 2 "--edge-select: 'sometimes' is not one of auto, on, off" -- "$FC" measure --edge-select sometimes "$RICE" -o "$W/es.csv"
check "no output after a bad --edge-select" "[[ ! -e $W/es.csv ]]"
expect 2 "--luma-edges: 'yes' is not one of auto, on, off" -- "$FC" measure --luma-edges yes "$RICE" -o "$W/le.csv"
check "no output after a bad --luma-edges" "[[ ! -e $W/le.csv ]]"
expect 3 "--ring: 9" -- "$FC" measure --ring 9 "$RICE"
expect 3 "--ring: 0 is outside 1..8" -- "$FC" measure --ring 0 "$RICE"
expect 2 "--ring: 'wide' is not auto or a whole number of px \\(1..8\\)" -- "$FC" measure --ring wide "$RICE" -o "$W/rw.csv"
check "no output after a bad --ring" "[[ ! -e $W/rw.csv ]]"
expect 0 "" -- "$FC" measure --ring 5 "$RICE" -o "$W/ring5.csv" -q
check "--ring 5: given, in the report" "grep -q '; ring 5 px (given; blur sigma' $W/ring5.csv"
expect 2 "--overlay .*directory" -- "$FC" measure "$RICE" "$BEANS" --overlay "$W/nodir.png"
# bad files, each with its own code and one line naming the file
# (expect1: expect, then exactly one line on stderr)
expect1() {
  expect "$@"
  check "one line on stderr: ${*:4}" "[[ \$(wc -l <$W/err) -eq 1 ]]"
}
expect1 4 "no-such.png: cannot open" -- "$FC" measure "$W/no-such.png" -o "$W/x.csv"
expect1 5 "empty.jpg: empty file" -- "$FC" measure "$W/empty.jpg" -o "$W/x.csv"
expect1 5 "cut.jpg: truncated JPEG" -- "$FC" measure "$W/cut.jpg" -o "$W/x.csv"
expect1 9 "text.png: unsupported image format" -- "$FC" measure "$W/text.png" -o "$W/x.csv"
expect1 9 "blobs.gif: unsupported image format \(GIF\)" -- "$FC" measure "$DATA/blobs.gif" -o "$W/x.csv"
expect1 8 "exceeds the limit of 100000 pixels" -- "$FC" measure "$RICE" --max-pixels 100000 -o "$W/x.csv"
expect1 10 "blank.png: no particles found" -- "$FC" measure "$W/blank.png" -o "$W/x.csv"
check "no output file after failures" "[[ ! -e $W/x.csv ]]"

# an existing output is left alone when the run fails
echo "old content" >"$W/keep.csv"
expect 5 "truncated" -- "$FC" measure "$W/cut.jpg" -o "$W/keep.csv"
check "failed run leaves the old file" "[[ \$(cat $W/keep.csv) == 'old content' ]]"
check "no temporary files left" "[[ \$(ls $W | grep -c '^keep.csv.') -eq 0 ]]"

# a good run: rows, columns, calibrated units, predict reads it
expect 0 "rice.*50 particles" -- "$FC" measure "$RICE" --scale 0.1 -o "$W/rice.csv" --overlay "$W/rice.png"
check "header has the required columns" \
  "grep -q '^image,id,cx_px,cy_px,area_px,hull_perimeter_px,area_mm2,hull_perimeter_mm,area,hull_perimeter,shape_factor,hull_area,solidity,feret_max,feret_min,eq_diameter,aspect_ratio,border,weight,cx_mm,cy_mm$' $W/rice.csv"
check "50 rows" "[[ \$(grep -c '^$RICE,' $W/rice.csv) -eq 50 ]]"
check "area = area_px * 0.01 (mm^2)" \
  "awk -F, '/^[^#i]/ { if (\$9 < 0.0099*\$5 || \$9 > 0.0101*\$5 || \$7 != \$9) bad=1 } END { exit bad }' $W/rice.csv"
check "report comment names the stages" "grep -q '^# .*background .*lighting: .*threshold .*split' $W/rice.csv"
check "report comment gives the automatic ring and the blur" \
  "grep -Eq '^# .*; ring 3 px \\(automatic; blur sigma 0\\.[0-9]+ px median\\);' $W/rice.csv"
check "report comment gives the noise and the noisy outlines" "grep -Eq '^# .*; noise [0-9.]+; .* [0-9]+ noisy outlines' $W/rice.csv"
check "overlay is a PNG" "head -c 4 $W/rice.png | grep -q PNG"
# the photo is a 4:2:0 JPEG: its edges are located in the luma; the areas do not depend on it
check "report comment gives the chroma and the luma's edges" \
  "grep -q '^# .*; chroma subsampled 2x2 (JPEG); 50 edges located in the luma;' $W/rice.csv"
expect 0 "" -- "$FC" measure "$RICE" --scale 0.1 -o "$W/rice-off.csv" --luma-edges off -q
check "--luma-edges off: none in the luma" "grep -q '; 0 edges located in the luma;' $W/rice-off.csv"
# the areas come from the colour coverage either way; only the blurred outlines' interior
# correction sees the edges (measured: at most 0.003 % apart)
check "--luma-edges off: the same particles" "cmp -s <(grep -v '^#' $W/rice.csv | cut -d, -f1-2) <(grep -v '^#' $W/rice-off.csv | cut -d, -f1-2)"
check "--luma-edges off: areas within 0.01 %" \
  "paste -d, <(grep -v '^#' $W/rice.csv | cut -d, -f5 | tail -n +2) <(grep -v '^#' $W/rice-off.csv | cut -d, -f5 | tail -n +2) | awk -F, '{ d = \$1 / \$2 - 1; if (d > 1e-4 || d < -1e-4) bad = 1 } END { exit bad || NR != 50 }'"
check "--luma-edges off: other perimeters" "! cmp -s <(grep -v '^#' $W/rice.csv | cut -d, -f6) <(grep -v '^#' $W/rice-off.csv | cut -d, -f6)"
expect 0 "" -- "$FC" predict --particles "$W/rice.csv"
check "predict printed omega_opt" "grep -q omega_opt $W/out"

# several images, one bad: reported, skipped, the rest written; exit code of the failure
expect 5 "cut.jpg: truncated" -- "$FC" measure "$RICE" "$W/cut.jpg" "$BEANS" -o "$W/many.csv" -q
check "good images written" "[[ \$(grep -c '^$RICE,' $W/many.csv) -eq 50 && \$(grep -c '^$BEANS,' $W/many.csv) -ge 29 ]]"
mkdir -p "$W/ov"
expect 0 "" -- "$FC" measure "$RICE" "$BEANS" -o "$W/two.csv" --overlay "$W/ov" -q
check "one overlay per image" "[[ -s $W/ov/rice-count-50-640x480-IMG_7802.jpg.overlay.png && -s $W/ov/red-beans-count-31_640x480-IMG_7804.jpg.overlay.png ]]"

# accuracy end to end through the CSV, against the generator's truth (needs python3)
expect 0 "scene.png: [0-9]+ particles" -- "$FC" measure "$W/scene.png" -o "$W/scene.csv"
# a sharp scene: its curved outlines are corrected, none with --no-curvature
check "report comment counts the hulls corrected for curvature" "grep -Eq '^# .*; [1-9][0-9]* hulls corrected for curvature;' $W/scene.csv"
expect 0 "" -- "$FC" measure "$W/scene.png" -o "$W/scene-nc.csv" -q --no-curvature
check "--no-curvature: no hull corrected, perimeters not longer" \
  "grep -Eq '^# .*; 0 hulls corrected for curvature;' $W/scene-nc.csv && paste -d, <(grep -v '^#' $W/scene.csv) <(grep -v '^#' $W/scene-nc.csv) | awk -F, 'NR > 1 { if (\$27 > \$6 + 1e-9) bad = 1; if (\$27 < \$6 - 1e-9) shorter++ } END { exit bad || shorter < 10 }'"
if command -v python3 >/dev/null; then
  python3 "$(dirname "$0")/../../tools/score.py" "$W/truth.csv" "$W/scene.csv" --json >"$W/score.json"
  check "scorer: recall and precision 100%, median area error < 0.2%" \
    "python3 -c \"import json,sys; r=json.load(open('$W/score.json')); sys.exit(not (r['recall_pct']==100 and r['precision_pct']==100 and r['all']['area']['median_abs_pct']<0.2 and r['all']['hull_perimeter']['median_abs_pct']<0.4))\""
else
  fc_missing "python3 (the scorer)" || fails=$((fails + 1))
fi

# outlines: one line per kept particle, in the CSV's order and unit, that the simulator reads
expect 0 "" -- "$FC" measure "$BEANS" --scale 0.17 -o "$W/ol.csv" --outlines "$W/ol.txt" -q
check "one outline per CSV row" "[[ \$(grep -vc '^#' $W/ol.txt) -eq \$(grep -vc '^#\\|^image,' $W/ol.csv) ]]"
check "outlines end in ':W # IMAGE ID'" "[[ \$(grep -c ' :[0-9.e+-]* # $BEANS [0-9]*\$' $W/ol.txt) -eq \$(grep -vc '^#' $W/ol.txt) ]]"
if command -v python3 >/dev/null; then
  check "outline areas within 5% of the CSV's area (mm^2), weights the CSV's" "python3 - $W/ol.txt $W/ol.csv <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith('#'))]
ols = [l.split('#')[0].split() for l in open(sys.argv[1]) if not l.startswith('#')]
wts = [float(o.pop()[1:]) for o in ols]  # the trailing :W
def area(v):
    p = list(zip(map(float, v[0::2]), map(float, v[1::2])))
    return 0.5 * abs(sum(p[i][0] * p[i - 1][1] - p[i - 1][0] * p[i][1] for i in range(len(p))))
sys.exit(not (len(rows) == len(ols) > 20 and all(abs(area(o) / float(r['area']) - 1) < 0.05 for r, o in zip(rows, ols))
              and all(abs(w / float(r['weight']) - 1) < 1e-6 and w > 1 for r, w in zip(rows, wts))))
PY"
else
  fc_missing "python3 (the outline check)" || fails=$((fails + 1))
fi
expect 0 "" -- "$FC" simulate --particles "$W/ol.txt" --drops 2000 --replicas 2 --points 2
expect 2 "--outlines $W/ol.csv: the same file as the output -o $W/ol.csv" -- "$FC" measure "$BEANS" -o "$W/ol.csv" --outlines "$W/ol.csv"
expect 2 "--outlines -: standard output already carries the CSV" -- "$FC" measure "$BEANS" --outlines -
rm -f "$W/ol2.txt"
expect 10 "no particles found" -- "$FC" measure "$W/blank.png" -o "$W/ol2.csv" --outlines "$W/ol2.txt"
check "no outline file after a failed run" "[[ ! -e $W/ol2.txt && ! -e $W/ol2.csv ]] && ! ls $W | grep -q tmp"
expect 6 "cannot write" -- "$FC" measure "$BEANS" -o "$W/ol3.csv" --outlines "$W/nodir/ol.txt"
check "no CSV when the outlines cannot be written" "[[ ! -e $W/ol3.csv ]]"

echo "cli_measure: $pass passed, $fails failed"
exit $((fails != 0))
