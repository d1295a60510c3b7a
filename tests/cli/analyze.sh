#!/usr/bin/env bash
# feedcov analyze: the report folder, whole or not at all; shards give the same report;
# bad input; every real image of data/images. Usage: analyze.sh FEEDCOV IMAGES_DIR WORK_DIR [ALL_IMAGES_DIR]
set -u
FC=$1
IMG=$2
W=$3
SHARED=${4:-}
rm -rf "$W" && mkdir -p "$W"
source "$(dirname "$0")/ci.sh"
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
A="$IMG/rice-count-50-640x480-IMG_7802.jpg"
B="$IMG/red-beans-count-31_640x480-IMG_7804.jpg"
FEEDER=(--belt-width 1.2 --belt-speed 2.5 --sample-mass 0.02 --omega 0.5 --sorter-capacity 0.45)

# One run on two images.
"$FC" analyze "$A" "$B" --scale 0.1 -o "$W/r1" "${FEEDER[@]}" --bootstrap 50 -q 2>"$W/err"
rc=$?
[[ $rc -eq 0 ]] && ok || { bad "analyze exit $rc"; cat "$W/err"; }
for f in particles.csv summary.json report.html plots/coverage.png plots/area.png overlays/001-rice-count-50-640x480-IMG_7802.jpg.png; do
  [[ -s "$W/r1/$f" ]] && ok || bad "missing $f"
done
for k in n_particles omega_opt omega_opt_ci rho_free_max rho_free_max_ci rho_stick_max rho_stick_max_ci capacity at_opt free_kg_per_h stick_particles_per_s recirculated_share free_share_of_sorter_capacity; do
  grep -q "\"$k\"" "$W/r1/summary.json" && ok || bad "summary.json lacks $k"
done
grep -q '"ring_px":' "$W/r1/summary.json" && grep -q '"blur_sigma_median":' "$W/r1/summary.json" && ok || bad "summary.json lacks the ring"
grep -Eq 'ring [0-9] px \(automatic; blur sigma [0-9.]+ px median\)' "$W/r1/report.html" && ok || bad "report lacks the ring"
grep -q "<title>feedcov feeder-capacity report</title>" "$W/r1/report.html" && ok || bad "report title"
n_img=$(grep -o '<img alt=' "$W/r1/report.html" | wc -l)
n_data=$(grep -o 'src="data:image/png;base64,' "$W/r1/report.html" | wc -l)
[[ $n_img -eq 5 && $n_data -eq 5 ]] && ok || bad "report embeds $n_data of $n_img images (expected 5)"
grep -q 'src="[^d]' "$W/r1/report.html" && bad "report links an external file" || ok
ls "$W" | grep -q tmp && bad "temporary folder left behind" || ok

# Shards measured separately and pooled give the same figures.
"$FC" measure "$A" --scale 0.1 -o "$W/a.csv" -q 2>/dev/null
"$FC" measure "$B" --scale 0.1 -o "$W/b.csv" -q 2>/dev/null
"$FC" analyze --particles "$W/a.csv" "$W/b.csv" -o "$W/r2" "${FEEDER[@]}" --bootstrap 50 -q 2>"$W/err"
rc=$?
[[ $rc -eq 0 ]] && ok || { bad "analyze --particles exit $rc"; cat "$W/err"; }
for k in n_particles omega_opt omega_opt_ci rho_free_max rho_free_max_ci rho_stick_max mean_area_mm2; do
  x=$(grep -A2 "\"$k\":" "$W/r1/summary.json" | head -3 | tr -d ' \t\n')
  y=$(grep -A2 "\"$k\":" "$W/r2/summary.json" | head -3 | tr -d ' \t\n')
  [[ -n "$x" && "$x" == "$y" ]] && ok || bad "shards differ on $k: $x vs $y"
done

# One bad image among good ones: reported, the rest analysed, its exit code.
head -c 200 "$IMG/coins.png" >"$W/broken.png" # a truncated PNG
"$FC" analyze "$A" "$W/broken.png" --scale 0.1 -o "$W/r3" --no-plots -q 2>"$W/err"
rc=$?
[[ $rc -eq 5 && -s "$W/r3/report.html" ]] && ok || bad "bad image: exit $rc (expected 5) or no report"
grep -q "failed" "$W/r3/report.html" && grep -q "broken.png" "$W/r3/summary.json" && ok || bad "bad image not listed"

# The report folder: not overwritten without --force; replaced with it.
"$FC" analyze "$A" --scale 0.1 -o "$W/r1" -q 2>"$W/err"
rc=$?
[[ $rc -eq 6 ]] && grep -q "already exists" "$W/err" && ok || bad "existing OUTDIR: exit $rc"
"$FC" analyze "$A" --scale 0.1 -o "$W/r1" --force --no-plots --bootstrap 20 -q 2>"$W/err"
rc=$?
[[ $rc -eq 0 && ! -e "$W/r1/plots" ]] && ok || bad "--force: exit $rc or old content kept"
ls "$W" | grep -q 'old\|tmp' && bad "leftover folder after --force" || ok

# Bad input: usage 2, invalid 3, unwritable 6, nothing left behind.
expect() {
  local code=$1 msg=$2
  shift 3
  "$@" >"$W/out" 2>"$W/err"
  local rc=$?
  if [[ $rc -eq $code ]] && grep -qF -- "$msg" "$W/err" && [[ $(wc -l <"$W/err") -eq 1 ]]; then ok; else bad "exit $rc (want $code), message: $(cat "$W/err")"; fi
}
expect 2 "no images given" -- "$FC" analyze --scale 0.1 -o "$W/x"
expect 2 "images need a scale" -- "$FC" analyze "$A" -o "$W/x"
expect 2 "no report folder" -- "$FC" analyze "$A" --scale 0.1
expect 2 "--belt-width and --belt-speed go together" -- "$FC" analyze "$A" --scale 0.1 -o "$W/x" --belt-width 1
expect 3 "--sorter-capacity: 2 is a coverage fraction" -- "$FC" analyze "$A" --scale 0.1 -o "$W/x" --sorter-capacity 2
expect 3 "--scale: -1 is not positive" -- "$FC" analyze "$A" --scale -1 -o "$W/x"
expect 6 "cannot create the report folder" -- "$FC" analyze "$A" --scale 0.1 -o "$W/no/such/dir/x" -q
[[ ! -e "$W/x" ]] && ok || bad "a failed run left $W/x"

# feedcov compare: two report folders side by side.
"$FC" compare "$W/r2" "$W/r3" -o "$W/cmp" --bootstrap 50 --permutations 99 -q 2>"$W/err"
rc=$?
[[ $rc -eq 0 ]] && ok || { bad "compare exit $rc"; cat "$W/err"; }
for k in batches difference_from_first rho_free_max_ci verdict area_ks_p_vs_first k_sample_anderson_darling capacity free_kg_per_h_ci; do
  grep -q "\"$k\"" "$W/cmp/compare.json" && ok || bad "compare.json lacks $k"
done
grep -q "<title>feedcov batch comparison</title>" "$W/cmp/compare.html" && ok || bad "compare.html"
expect 2 "give at least two report folders" -- "$FC" compare "$W/r2" -o "$W/y"
expect 4 "cannot read summary.json" -- "$FC" compare "$W/r2" "$W/nothing" -o "$W/y"
[[ ! -e "$W/y" ]] && ok || bad "a failed compare left $W/y"

# A sample too small for its bootstrap intervals (fewer than 10 distinct particles): a
# warning on stderr, in summary.json and on the page; 10 distinct particles: none.
printf 'area,hull_perimeter\n100,40\n120,45\n' >"$W/two.csv"
"$FC" analyze --particles "$W/two.csv" -o "$W/small" --no-plots --bootstrap 20 2>"$W/err"
rc=$?
warn="2 distinct particles: at most 3 distinct resamples; the 95 % intervals are not meaningful below 10 distinct particles"
[[ $rc -eq 0 ]] && grep -qxF "feedcov analyze: warning: $warn" "$W/err" && ok || { bad "2 particles: no warning on stderr (exit $rc)"; cat "$W/err"; }
grep -qF "$warn" "$W/small/summary.json" && ok || bad "2 particles: no interval_warning in summary.json"
grep -qF "Bootstrap intervals: $warn." "$W/small/report.html" && ok || bad "2 particles: no warning on the page"
{ echo area,hull_perimeter; for i in $(seq 9); do echo "$((100 + 10 * i)),$((40 + i))"; echo "$((100 + 10 * i)),$((40 + i))"; done; } >"$W/nine.csv"
"$FC" analyze --particles "$W/nine.csv" -o "$W/nine" --no-plots --bootstrap 20 --gof-resamples 19 2>"$W/err"
grep -qF "warning: 9 distinct particles: at most 1562275 distinct resamples;" "$W/err" && ok || { bad "9 distinct of 18 rows: no warning"; cat "$W/err"; }
{ echo area,hull_perimeter; for i in $(seq 10); do echo "$((100 + 10 * i)),$((50 + i))"; done; } >"$W/ten.csv"
"$FC" analyze --particles "$W/ten.csv" -o "$W/ten" --no-plots --bootstrap 20 --gof-resamples 19 2>"$W/err"
rc=$?
[[ $rc -eq 0 ]] && ! grep -q "warning" "$W/err" && ! grep -q interval_warning "$W/ten/summary.json" && ok || { bad "10 distinct particles: exit $rc or a warning"; cat "$W/err"; }

# compare: the same warning for a batch that small, on stderr and in compare.json
"$FC" compare "$W/small" "$W/ten" -o "$W/cmp-small" --no-plots --bootstrap 20 --permutations 19 2>"$W/err"
rc=$?
[[ $rc -eq 0 ]] && grep -qxF "feedcov compare: warning: $W/small: $warn" "$W/err" && grep -qF "$warn" "$W/cmp-small/compare.json" && ok || { bad "compare of a small batch: exit $rc or no warning"; cat "$W/err"; }

# analyze --particles writes its particles.csv exactly: the report's own table is read back
# by compare and by analyze (it was rounded to 9 digits: a near-circle's shape factor fell
# below 1 and compare refused the report)
"$FC" measure "$IMG/Cell_Colony.jpg" --scale 0.1 -o "$W/cells.csv" -q 2>/dev/null
"$FC" analyze --particles "$W/cells.csv" -o "$W/rc1" --no-plots --bootstrap 20 --gof-resamples 19 -q 2>"$W/err" &&
  "$FC" analyze --particles "$W/rc1/particles.csv" -o "$W/rc2" --no-plots --bootstrap 20 --gof-resamples 19 -q 2>>"$W/err" &&
  "$FC" compare "$W/rc1" "$W/rc2" -o "$W/cmp-rc" --no-plots --bootstrap 20 --permutations 19 -q 2>>"$W/err"
rc=$?
[[ $rc -eq 0 ]] && ok || { bad "analyze --particles table read back: exit $rc"; cat "$W/err"; }
x=$(grep -A2 '"omega_opt":' "$W/rc1/summary.json" | tr -d ' \t\n')
y=$(grep -A2 '"omega_opt":' "$W/rc2/summary.json" | tr -d ' \t\n')
[[ -n "$x" && "$x" == "$y" ]] && ok || bad "the table read back gives another omega_opt: $x vs $y"

# End to end on every real image in data/images: one report,
# the images the front end cannot take (GIF) listed as failed, the others analysed.
if [[ -n "$SHARED" && -d "$SHARED" ]]; then
  mapfile -t imgs < <(find "$SHARED" -type f \( -name '*.jpg' -o -name '*.png' -o -name '*.tif' -o -name '*.gif' \) ! -name '*mask*' ! -name '*labels*' | sort)
  "$FC" analyze "${imgs[@]}" --scale 0.1 -o "$W/shared" --no-plots --bootstrap 30 --gof-resamples 99 -q 2>"$W/err"
  rc=$?
  nimg=$(grep -c '"status":' "$W/shared/summary.json" 2>/dev/null || echo 0)
  if [[ -s "$W/shared/report.html" && $nimg -eq ${#imgs[@]} && ( $rc -eq 0 || $rc -eq 9 || $rc -eq 10 || $rc -eq 11 ) ]]; then
    ok
  else
    bad "shared data: exit $rc, $nimg of ${#imgs[@]} images in the summary"
    head -5 "$W/err"
  fi
else
  fc_missing "the images folder (${SHARED:-not given})" || fail=$((fail + 1))
fi

echo "cli_analyze: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
