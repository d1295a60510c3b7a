#!/usr/bin/env bash
# feedcov simulate on the command line: output shape, agreement, bad input and exit codes,
# no half-written output. Usage: simulate.sh FEEDCOV WORKDIR. GPL-3.0-or-later.
set -u
F=$1
W=$2
rm -rf "$W" && mkdir -p "$W" || exit 1
fails=0
pass() { echo "PASS $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }

# expect CODE NAME ARGS...: exit code and a one-line message naming the problem
expect() {
  local code=$1 name=$2
  shift 2
  "$F" simulate "$@" >"$W/out" 2>"$W/err"
  local got=$?
  local lines
  lines=$(wc -l <"$W/err")
  if [[ $got -eq $code && $lines -eq 1 ]]; then
    pass "$name: exit $got, message: $(cat "$W/err")"
  else
    fail "$name: exit $got (expected $code), $lines message lines: $(cat "$W/err")"
  fi
}

small=(--drops 3000 --replicas 4 --points 5)
expect 2 no_shapes_is_a_usage_error "${small[@]}"
expect 3 zero_width_rectangle_is_invalid --rect 0x2 "${small[@]}"
expect 3 negative_rectangle_is_invalid --rect -1x2 "${small[@]}"
expect 2 malformed_rectangle_is_a_usage_error --rect 1x "${small[@]}"
expect 3 flat_ellipse_is_invalid --ellipse 1x0 "${small[@]}"
expect 3 two_sided_polygon_is_invalid --polygon 2:1 "${small[@]}"
expect 3 zero_omega_max_is_invalid --rect 1x2 --omega-max 0 "${small[@]}"
expect 3 negative_omega_max_is_invalid --rect 1x2 --omega-max -0.5 "${small[@]}"
expect 3 empty_omega_grid_is_invalid --rect 1x2 --drops 3000 --points 0
expect 3 plane_too_small_is_invalid --rect 1x2 --drops 20 --points 2
expect 3 fractions_not_summing_to_one_are_invalid --rect 1x2:0.5 --rect 1x1:0.4 "${small[@]}"
expect 2 fractions_for_some_shapes_only_is_a_usage_error --rect 1x2:0.5 --rect 1x1 "${small[@]}"
expect 4 missing_outline_file_is_unreadable --particles "$W/none.txt" "${small[@]}"
printf '0 0 2 2 2 0 0 1\n' >"$W/bow.txt"
expect 3 self_intersecting_outline_is_invalid --particles "$W/bow.txt" "${small[@]}"
printf '0 0 1 0 1\n' >"$W/odd.txt"
expect 5 odd_number_count_is_malformed --particles "$W/odd.txt" "${small[@]}"
printf '0 0 1 0 abc 1\n' >"$W/nan.txt"
expect 5 non_number_is_malformed --particles "$W/nan.txt" "${small[@]}"
printf '0 0 2 0 2 1 0 1 :3\n0 0 1 0 1 1 0 1\n' >"$W/w_some.txt"
expect 5 weight_on_some_outlines_only_is_malformed --particles "$W/w_some.txt" "${small[@]}"
printf '0 0 2 0 2 1 0 1 :-1\n' >"$W/w_neg.txt"
expect 5 negative_weight_is_malformed --particles "$W/w_neg.txt" "${small[@]}"
printf '0 0 2 0 2 1 0 1 :1 5\n' >"$W/w_mid.txt"
expect 5 weight_before_a_vertex_is_malformed --particles "$W/w_mid.txt" "${small[@]}"
printf '0 0 2 0 2 1 0 1 :0\n0 0 1 0 1 1 0 1 :0\n' >"$W/w_zero.txt"
expect 3 weights_summing_to_zero_are_invalid --particles "$W/w_zero.txt" "${small[@]}"
expect 6 unwritable_output_is_a_write_error --rect 1x2 "${small[@]}" -o "$W/no/such/dir/out.json"
expect 6 unwritable_png_is_a_write_error --rect 1x2 "${small[@]}" --png "$W/no/such/dir/p.png"

# A failed run leaves no output file behind.
"$F" simulate --rect 1x2 --omega-max 0 -o "$W/keep.json" "${small[@]}" 2>/dev/null
if [[ ! -e "$W/keep.json" ]] && ! ls "$W"/keep.json.tmp.* >/dev/null 2>&1; then
  pass failed_run_writes_no_file
else
  fail failed_run_writes_no_file
fi

# JSON: the points list with the required keys, and agreement within 3 se.
if "$F" simulate --rect 40x80:0.8 --rect 60x120:0.2 --drops 20000 --replicas 16 --points 5 \
  --threads 2 --json -o "$W/mix.json" --png "$W/mix.png" 2>"$W/err"; then
  pass "paper_mixture_runs"
else
  fail "paper_mixture_runs: $(cat "$W/err")"
fi
for key in omega rho_free rho_free_se rho_stick rho_stick_se pred_rho_free pred_rho_stick \
  pred_finite_rho_free z_free; do
  n=$(grep -c "\"$key\":" "$W/mix.json")
  if [[ $n -ge 5 ]]; then pass "json_points_have_$key ($n)"; else fail "json_points_have_$key ($n)"; fi
done
z=$(sed -n 's/^[[:space:]]*"max_abs_z":[[:space:]]*\([0-9.e+-]*\).*/\1/p' "$W/mix.json")
if awk -v z="$z" 'BEGIN { exit !(z != "" && z < 3) }'; then
  pass "json_max_abs_z_below_3 ($z)"
else
  fail "json_max_abs_z_below_3 ($z)"
fi
if [[ "$(head -c 8 "$W/mix.png" | od -An -tx1 | tr -d ' \n')" == "89504e470d0a1a0a" ]]; then
  pass png_is_written
else
  fail png_is_written
fi

# Same seed, same output, whatever the thread count.
# (both runs must succeed and write a JSON object: two empty files would compare equal)
"$F" simulate --rect 1x2 --drops 5000 --replicas 4 --points 4 --seed 9 --threads 1 --json >"$W/t1.json"
rc1=$?
"$F" simulate --rect 1x2 --drops 5000 --replicas 4 --points 4 --seed 9 --threads 2 --json >"$W/t2.json"
rc2=$?
if [[ $rc1 -eq 0 && $rc2 -eq 0 ]] && grep -q '"omega"' "$W/t1.json" && cmp -s "$W/t1.json" "$W/t2.json"; then
  pass json_identical_for_1_and_2_threads
else
  fail "json_identical_for_1_and_2_threads (exit $rc1 and $rc2)"
fi

# Weighted outlines (:W, as feedcov measure --outlines writes edge-correction weights):
# number fractions W / sum W, a comment after the weight allowed.
printf '0 0 2 0 2 1 0 1 :3 # a\n0 0 1 0 1 1 0 1 :1\n' >"$W/w.txt"
"$F" simulate --particles "$W/w.txt" --drops 3000 --replicas 2 --points 2 --json >"$W/w.json" 2>"$W/err"
if grep -q '"k":[[:space:]]*0.75,' "$W/w.json" && grep -q '"k":[[:space:]]*0.25,' "$W/w.json"; then
  pass outline_weights_give_the_number_fractions
else fail "outline_weights_give_the_number_fractions: $(cat "$W/err")"; fi

# Non-convex outlines: reported as such, with the hull option convex.
printf '# an L and a star\n0 0 2 0 2 1 1 1 1 2 0 2\n1 0 0.3 0.22 0.31 0.95 -0.12 0.38 -0.81 0.59 -0.4 0 -0.81 -0.59 -0.12 -0.38 0.31 -0.95 0.3 -0.22\n' >"$W/outl.txt"
"$F" simulate --particles "$W/outl.txt" --drops 5000 --replicas 4 --points 4 --json >"$W/nc.json" 2>"$W/err"
if grep -q '"all_convex":[[:space:]]*false' "$W/nc.json"; then pass non_convex_outlines_are_reported; else fail "non_convex_outlines_are_reported: $(cat "$W/err")"; fi
"$F" simulate --particles "$W/outl.txt" --hull --drops 5000 --replicas 4 --points 4 --json >"$W/h.json" 2>"$W/err"
if grep -q '"all_convex":[[:space:]]*true' "$W/h.json"; then pass hull_outlines_are_convex; else fail "hull_outlines_are_convex: $(cat "$W/err")"; fi

# A lognormal feed: sampled particles, compared with the lognormal predictor too.
if "$F" simulate --lognormal 3.9,0.6,-2.1,0.62 --lognormal-types 200 --drops 5000 --replicas 4 \
  --points 4 --json >"$W/ln.json" 2>"$W/err" && grep -q '"pred_lognormal_rho_free"' "$W/ln.json"; then
  pass lognormal_feed_runs_and_reports_the_model
else
  fail "lognormal_feed_runs_and_reports_the_model: $(cat "$W/err")"
fi
expect 3 lognormal_negative_sigma_is_invalid --lognormal 3.9,-0.6,-2.1,0.62 "${small[@]}"
expect 2 lognormal_with_shapes_is_a_usage_error --lognormal 3.9,0.6,-2.1,0.62 --rect 1x2 "${small[@]}"

# Feeds named as feedcov predict names them.
if "$F" simulate --shape-factor 1.197 --drops 5000 --replicas 4 --points 4 --ellipse-vertices 32 \
  --json >"$W/sf.json" 2>"$W/err" && grep -q '"shape_factor":[[:space:]]*1.19' "$W/sf.json"; then
  pass shape_factor_feed_runs
else
  fail "shape_factor_feed_runs: $(cat "$W/err")"
fi
printf 'k,area,perimeter\n0.8,3200,240\n0.2,7200,360\n' >"$W/mix.csv"
if "$F" simulate --mixture "$W/mix.csv" --drops 5000 --replicas 4 --points 4 --ellipse-vertices 32 \
  >"$W/mix.txt" 2>"$W/err"; then
  pass mixture_csv_feed_runs
else
  fail "mixture_csv_feed_runs: $(cat "$W/err")"
fi
printf 'id,area,hull_perimeter,weight\n1,40,25,1\n2,55,28,2\n' >"$W/sample.csv"
if "$F" simulate --sample "$W/sample.csv" --drops 5000 --replicas 4 --points 4 --ellipse-vertices 32 \
  --json >"$W/sample.json" 2>"$W/err" && grep -q '"k":[[:space:]]*0.6666' "$W/sample.json"; then
  pass measured_sample_csv_feed_runs_with_weights
else
  fail "measured_sample_csv_feed_runs_with_weights: $(cat "$W/err")"
fi
printf 'area,hull_perimeter\n40,5\n' >"$W/bads.csv"
expect 3 sample_perimeter_below_circle_is_invalid --sample "$W/bads.csv" "${small[@]}"
expect 3 shape_factor_below_one_is_invalid --shape-factor 0.9 "${small[@]}"
printf 'k,area,perimeter\n0.8,3200,240\n0.3,7200,360\n' >"$W/bad.csv"
expect 3 mixture_fractions_not_summing_to_one_are_invalid --mixture "$W/bad.csv" "${small[@]}"
printf 'k,area,perimeter\n1,3200,100\n' >"$W/bad2.csv"
expect 3 mixture_perimeter_below_circle_is_invalid --mixture "$W/bad2.csv" "${small[@]}"

# Golden output: the same seed gives the same simulated numbers on any machine (the
# predictor's columns are left out, so that its own numerics may change).
golden="$(dirname "$0")/simulate_golden.txt"
"$F" simulate --rect 1x2:0.7 --disc 1.5:0.3 --drops 3000 --replicas 3 --points 3 --seed 42 --json |
  grep -E '"(count|rho_free|rho_free_se|rho_stick|rho_stick_se|pair_tests|plane_width)":' >"$W/golden.txt"
if cmp -s "$W/golden.txt" "$golden"; then
  pass simulated_numbers_match_golden_output
else
  fail "simulated_numbers_match_golden_output: $(diff "$golden" "$W/golden.txt" | head -4 | tr '\n' ' ')"
fi

echo "$([[ $fails -eq 0 ]] && echo PASS || echo FAIL): $fails failure(s)"
exit $((fails > 0))
