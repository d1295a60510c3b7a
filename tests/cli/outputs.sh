#!/usr/bin/env bash
# Outputs that would overwrite each other or an input: refused before any work, with exit 2
# and one line naming both paths, and nothing in the work folder touched (every file's
# name and checksum compared before and after). Then a few legal runs that look alike.
# Usage: outputs.sh FEEDCOV IMAGES_DIR WORK_DIR
set -u
FC=$1
IMG=$2
W=$3
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 1
cases=0
fail=0
bad() {
  echo "FAIL: $*"
  fail=$((fail + 1))
}

# Every path under the work folder with its type, size and checksum (stdout.txt and
# stderr.txt, this script's own, left out).
snapshot() {
  find . -path ./stdout.txt -prune -o -path ./stderr.txt -prune -o -print0 | sort -z |
    while IFS= read -r -d '' p; do
      if [[ -L $p ]]; then
        echo "L $p -> $(readlink "$p")"
      elif [[ -f $p ]]; then
        echo "F $p $(sha256sum <"$p" | cut -c1-64)"
      else
        echo "D $p"
      fi
    done
}

# refused MESSAGE -- COMMAND...: exit 2, exactly MESSAGE on stderr, nothing on stdout, the
# work folder as it was.
refused() {
  local msg=$1
  shift 2
  cases=$((cases + 1))
  local before after rc why=""
  before=$(snapshot)
  "$@" >stdout.txt 2>stderr.txt
  rc=$?
  after=$(snapshot)
  if [[ $rc -ne 2 ]]; then
    why="exit $rc, expected 2"
  elif [[ $(wc -l <stderr.txt) -ne 1 || "$(cat stderr.txt)" != "$msg" ]]; then
    why="message differs: expected '$msg'"
  elif [[ -s stdout.txt ]]; then
    why="output on stdout"
  elif [[ "$before" != "$after" ]]; then
    why="the work folder changed: $(diff <(echo "$before") <(echo "$after") | grep '^[<>]' | head -3 | tr '\n' ' ')"
  fi
  if [[ -n $why ]]; then
    bad "case $cases: $why: ${*:2}"
    head -n 3 stderr.txt
  fi
}

# works COMMAND...: exit 0 (a legal run that looks like a refused one)
works() {
  cases=$((cases + 1))
  "$@" >stdout.txt 2>stderr.txt || bad "case $cases: exit $?: ${*:2}: $(head -n 2 stderr.txt)"
}

# ---- fixtures ----
RICE=$IMG/rice-count-50-640x480-IMG_7802.jpg
mkdir -p a b imgs
cp "$RICE" img.jpg
cp "$RICE" a/x.jpg
cp "$RICE" b/x.jpg
cp "$RICE" imgs/y.jpg
ln -s img.jpg link.jpg
ln img.jpg hard.jpg
ln -s nothere.csv dangling
"$FC" measure img.jpg --scale 0.1 -q -o p.csv || bad "fixture table"
printf 'k,area,perimeter\n1,10,12\n' >m.csv
echo "old" >same.out
echo "old" >s.out
"$FC" analyze --particles p.csv -o ra -q --no-plots --bootstrap 20 --gof-resamples 19 || bad "fixture ra"
"$FC" analyze --particles p.csv -o rb -q --no-plots --bootstrap 20 --gof-resamples 19 || bad "fixture rb"
mkdir -p both
cp -r ra rb both/
ln -s ra rlink
[[ $fail -eq 0 ]] || exit 1

# ---- two outputs, one file ----
M="feedcov measure"
refused "$M: --overlay same.out: the same file as the output -o same.out" -- \
  "$FC" measure img.jpg -o same.out --overlay same.out
refused "$M: --overlay new.out: the same file as the output -o new.out" -- \
  "$FC" measure img.jpg -o new.out --overlay new.out
refused "$M: --outlines ./same.out: the same file as the output -o same.out" -- \
  "$FC" measure img.jpg -o same.out --outlines ./same.out
refused "$M: --overlay a/../same.out: the same file as the output -o same.out" -- \
  "$FC" measure img.jpg -o same.out --overlay a/../same.out
refused "$M: --outlines nothere.csv: the same file as the output -o dangling" -- \
  "$FC" measure img.jpg -o dangling --outlines nothere.csv
refused "$M: --overlay -: standard output already carries the CSV" -- \
  "$FC" measure img.jpg --overlay - -q
refused "$M: --overlay imgs/x.jpg.overlay.png: the same file as the output --overlay imgs/x.jpg.overlay.png" -- \
  "$FC" measure a/x.jpg b/x.jpg --overlay imgs -o t.csv -q
S="feedcov simulate"
refused "$S: --png s.out: the same file as the output -o s.out" -- \
  "$FC" simulate --rect 1x2 --drops 100 --json -o s.out --png s.out
refused "$S: --png -: standard output already carries the results" -- \
  "$FC" simulate --rect 1x2 --drops 100 --json --png -
refused "$S: --png -: standard output already carries -o's output" -- \
  "$FC" simulate --rect 1x2 --drops 100 --json -o - --png -
refused "feedcov fit: --plots d/area.png: the same file as the output -o d/area.png" -- \
  "$FC" fit p.csv -o d/area.png --plots d

# ---- an output onto an input ----
refused "$M: -o img.jpg: the same file as the input img.jpg" -- "$FC" measure img.jpg -o img.jpg
refused "$M: -o img.jpg: the same file as the input link.jpg" -- "$FC" measure link.jpg -o img.jpg
refused "$M: -o hard.jpg: the same file as the input img.jpg" -- "$FC" measure img.jpg -o hard.jpg
refused "$M: --outlines img.jpg: the same file as the input img.jpg" -- \
  "$FC" measure img.jpg -o t.csv --outlines img.jpg
refused "$M: --overlay imgs/y.jpg: the same file as the input imgs/y.jpg" -- \
  "$FC" measure imgs/y.jpg --overlay imgs/y.jpg -o t.csv
refused "feedcov fit: -o p.csv: the same file as the input p.csv" -- "$FC" fit p.csv -o p.csv
refused "feedcov predict: -o ./m.csv: the same file as the input --mixture m.csv" -- \
  "$FC" predict --mixture m.csv -o ./m.csv
refused "feedcov predict: -o p.csv: the same file as the input --particles p.csv" -- \
  "$FC" predict --particles p.csv -o p.csv
refused "$S: -o m.csv: the same file as the input --mixture m.csv" -- \
  "$FC" simulate --mixture m.csv --drops 100 -o m.csv
refused "$S: --png p.csv: the same file as the input --sample p.csv" -- \
  "$FC" simulate --sample p.csv --drops 100 --png p.csv
A="feedcov analyze"
refused "$A: -o .: the folder holds the input p.csv" -- "$FC" analyze --particles p.csv -o . --force
refused "$A: -o ra: the folder holds the input ra/particles.csv" -- \
  "$FC" analyze --particles ra/particles.csv -o ra --force
refused "$A: -o imgs: the folder holds the input imgs/y.jpg" -- \
  "$FC" analyze imgs/y.jpg --scale 0.1 -o imgs --force
C="feedcov compare"
refused "$C: -o ra: the same folder as the input ra" -- "$FC" compare ra rb -o ra --force
refused "$C: -o rb/: the same folder as the input rb" -- "$FC" compare ra rb -o rb/ --force
refused "$C: -o ra: the same folder as the input rlink" -- "$FC" compare rlink rb -o ra --force
refused "$C: -o ra/plots: inside the input folder ra" -- "$FC" compare ra rb -o ra/plots --force
refused "$C: -o both: the folder holds the input both/ra" -- \
  "$FC" compare both/ra both/rb -o both --force
refused "$C: -o ..: the folder holds the input ra" -- "$FC" compare ra rb -o .. --force

# ---- legal runs that look alike ----
works "$FC" simulate --rect 1x2 --drops 100 --json -o /dev/null --png /dev/null
works "$FC" measure img.jpg -o img.csv --overlay img.png --outlines img.txt -q
works "$FC" measure a/x.jpg imgs/y.jpg --overlay imgs -o t.csv -q
works "$FC" compare ra rb -o cmp --no-plots -q --bootstrap 20 --permutations 19

echo "cli_outputs: $cases cases, $fail failed"
[[ $fail -eq 0 ]]
