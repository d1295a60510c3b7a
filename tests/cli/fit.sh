#!/usr/bin/env bash
# feedcov fit: command-line behaviour, exit codes and messages, JSON keys, the JSON as a
# feed for feedcov predict, determinism, plots.
# Usage: fit.sh FEEDCOV WORK_DIR
set -u
FC=$1
W=$2
rm -rf "$W" && mkdir -p "$W"
source "$(dirname "$0")/ci.sh"
pass=0
fail=0

# expect CODE STDERR_SUBSTRING -- command...: exit code, a one-line message containing the
# substring, and nothing on stdout when the command fails.
expect() {
  local code=$1 msg=$2
  shift 3
  "$@" >"$W/out" 2>"$W/err"
  local rc=$?
  local lines
  lines=$(wc -l <"$W/err")
  if [[ $rc -ne $code ]]; then
    echo "FAIL: exit $rc, expected $code: $*"; cat "$W/err"; fail=$((fail + 1)); return
  fi
  if [[ -n "$msg" ]] && ! grep -qF -- "$msg" "$W/err"; then
    echo "FAIL: message lacks '$msg': $*"; cat "$W/err"; fail=$((fail + 1)); return
  fi
  if [[ $code -ne 0 && ( $lines -ne 1 || -s "$W/out" ) ]]; then
    echo "FAIL: expected one stderr line and no stdout: $*"; cat "$W/err"; fail=$((fail + 1)); return
  fi
  pass=$((pass + 1))
}

ok() { pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }

# A sample of 300 particles from ln A ~ N(3.9, 0.6^2), ln(s - 1) ~ N(-2.1, 0.62^2)
# (Box-Muller in awk with a fixed seed), with and without weights.
awk 'BEGIN { srand(7); pi = atan2(0, -1); print "id,area,hull_perimeter,weight";
  for (i = 1; i <= 300; i++) {
    z1 = sqrt(-2 * log(1 - rand())) * cos(2 * pi * rand());
    z2 = sqrt(-2 * log(1 - rand())) * cos(2 * pi * rand());
    a = exp(3.9 + 0.6 * z1); s = 1 + exp(-2.1 + 0.62 * z2);
    printf "%d,%.9g,%.9g,%.3f\n", i, a, s * sqrt(4 * pi * a), 0.5 + rand() } }' >"$W/w.csv"
cut -d, -f1-3 "$W/w.csv" >"$W/p.csv"
printf 'area,perimeter\n1,4\n2,6\n3,7\n' >"$W/nocol.csv"
printf 'area,hull_perimeter\n1,4\n2,nan\n3,7\n' >"$W/nan.csv"
printf 'area,hull_perimeter\n1,4\n0,6\n3,7\n' >"$W/zero.csv"
printf 'area,hull_perimeter\n1,4\n-2,6\n3,7\n' >"$W/neg.csv"
printf 'area,hull_perimeter\n2,6\n' >"$W/one.csv"
printf 'area,hull_perimeter\n2,6\n2,6\n2,6\n2,6\n' >"$W/same.csv"
# circles: P = sqrt(4 pi A) exactly as printed to 17 digits
awk 'BEGIN { pi = atan2(0, -1); print "area,hull_perimeter";
  for (i = 1; i <= 5; i++) printf "%d,%.17g\n", i, sqrt(4 * pi * i) }' >"$W/circles.csv"
printf 'area,hull_perimeter\n' >"$W/header.csv"

# usage: 2
expect 2 "no particle table given" -- "$FC" fit
expect 2 "unknown option '--bogus'" -- "$FC" fit "$W/p.csv" --bogus
expect 2 "unexpected argument 'extra'" -- "$FC" fit "$W/p.csv" extra
expect 2 "needs a value" -- "$FC" fit "$W/p.csv" --bootstrap
expect 2 "--level: 'x' is not a finite number" -- "$FC" fit "$W/p.csv" --level x
# invalid values: 3
expect 3 "--bootstrap: 5 resamples: give at least 20" -- "$FC" fit "$W/p.csv" --bootstrap 5
expect 3 "--level: 1.5 is invalid" -- "$FC" fit "$W/p.csv" --level 1.5
expect 3 "--threads: 0 threads: give 1 to 1024" -- "$FC" fit "$W/p.csv" --threads 0
expect 2 "--threads" -- "$FC" fit "$W/p.csv" --threads two
expect 2 "--gof-stop" -- "$FC" fit "$W/p.csv" --gof-stop -1
expect 3 "--precision: 0 is invalid" -- "$FC" fit "$W/p.csv" --precision 0
expect 3 "column 'area': 0 must be > 0" -- "$FC" fit "$W/zero.csv"
expect 3 "column 'area': -2 must be > 0" -- "$FC" fit "$W/neg.csv"
expect 3 "1 particle: fitting a distribution needs at least 3" -- "$FC" fit "$W/one.csv"
expect 3 "area: all 4 values are equal" -- "$FC" fit "$W/same.csv"
expect 3 "shape factor s = 1 (a circle): ln(s - 1) is undefined" -- "$FC" fit "$W/circles.csv"
expect 3 "standard input: 1 particle" -- sh -c "\"$FC\" fit - <\"$W/one.csv\""
# unreadable, malformed: 4, 5
expect 4 "cannot open" -- "$FC" fit "$W/missing.csv"
expect 5 "required column 'hull_perimeter' is missing" -- "$FC" fit "$W/nocol.csv"
expect 5 "'nan' is not a finite number" -- "$FC" fit "$W/nan.csv"
expect 5 "" -- "$FC" fit "$W/header.csv"
# nothing half-written: a failing run leaves no output file
expect 3 "all 4 values are equal" -- "$FC" fit "$W/same.csv" --json -o "$W/never.json"
[[ ! -e "$W/never.json" ]] && ok || bad "a failed run wrote $W/never.json"

# success: JSON with the stable keys, no NaN
opts=(--bootstrap 40 --gof-resamples 99)
if "$FC" fit "$W/p.csv" --json "${opts[@]}" -o "$W/fit.json" 2>"$W/err"; then ok; else bad "fit --json failed: $(cat "$W/err")"; fi
for key in '"n":' '"area":' '"shape":' '"mu":' '"sigma":' '"mu_ci":' '"sigma_ci":' '"ks_p":' \
  '"ad_p":' '"predictions":' '"empirical":' '"lognormal":' '"correlated_lognormal":' \
  '"omega_opt":' '"rho_free_max":' '"rho_stick_max":' '"omega_opt_ci":' '"rho_free_max_ci":' \
  '"rho_stick_max_ci":' '"pearson":' '"spearman":' '"steps":' '"n_needed":' \
  '"ks_resamples":' '"ad_resamples":' '"gof_stop":'; do
  grep -qF -- "$key" "$W/fit.json" && ok || bad "fit.json lacks $key"
done
grep -qiE 'nan|inf' "$W/fit.json" && bad "fit.json has a NaN or Inf" || ok
grep -qF '"n":	300' "$W/fit.json" && ok || bad "n is not 300"

# the JSON is a feed for feedcov predict: its prediction is fit's lognormal prediction
# (the "lognormal" object is the second one holding omega_opt)
fit_om=$(grep -F '"omega_opt":' "$W/fit.json" | sed -n 2p | tr -dc '0-9.e-')
if "$FC" predict --feed "$W/fit.json" --json >"$W/pred.json" 2>"$W/err"; then
  pred_om=$(grep -F '"omega_opt":' "$W/pred.json" | head -1 | tr -dc '0-9.e-')
  [[ -n "$fit_om" && "$fit_om" == "$pred_om" ]] && ok || bad "predict --feed omega_opt $pred_om != fit lognormal $fit_om"
else
  bad "predict --feed fit.json failed: $(cat "$W/err")"
fi

# deterministic: the same seed gives the same output but for the run times
"$FC" fit "$W/p.csv" --json "${opts[@]}" --seed 5 | grep -v '"seconds"' >"$W/s5a"
"$FC" fit "$W/p.csv" --json "${opts[@]}" --seed 5 | grep -v '"seconds"' >"$W/s5b"
"$FC" fit "$W/p.csv" --json "${opts[@]}" --seed 6 | grep -v '"seconds"' >"$W/s6"
cmp -s "$W/s5a" "$W/s5b" && ok || bad "same seed, different output"
cmp -s "$W/s5a" "$W/s6" && bad "another seed, same bootstrap" || ok

# weights: weighted, effective sample size below n
"$FC" fit "$W/w.csv" --json "${opts[@]}" >"$W/wfit.json" 2>"$W/err" && ok || bad "weighted fit failed: $(cat "$W/err")"
grep -qF '"weighted":	true' "$W/wfit.json" && ok || bad "weights not used"
neff=$(grep -F '"n_eff":' "$W/wfit.json" | tr -dc '0-9.')
awk -v x="$neff" 'BEGIN { exit !(x > 250 && x < 300) }' && ok || bad "n_eff $neff not in (250, 300)"

# the table, with a sample-size warning for 300 particles at 1 %
expect_table() {
  if "$FC" fit "$W/p.csv" "${opts[@]}" >"$W/table" 2>"$W/err" && grep -qE -- "$1" "$W/table"; then ok
  else bad "table lacks /$1/"; head -5 "$W/table" "$W/err"; fi
}
expect_table '^  A  +3\.[0-9]+ \['
expect_table '^  s - 1 +-2\.[0-9]+ \['
expect_table 'lognormal, correlated'
expect_table 'warning: 300 particles give the prediction to .* needs about [0-9]+ particles'

# plots (under LeakSanitizer, src/cli/plot_files.c suppresses PLplot's third-party leaks)
if "$FC" fit "$W/p.csv" "${opts[@]}" --plots "$W/plots" >/dev/null 2>"$W/err"; then
  [[ -s "$W/err" ]] && bad "plots wrote to stderr: $(head -3 "$W/err")" || ok
  for f in area shape coverage; do
    head -c 8 "$W/plots/$f.png" | od -An -c | grep -q 'P   N   G' && ok || bad "$f.png is not a PNG"
    grep -q '<svg' "$W/plots/$f.svg" && ok || bad "$f.svg is not an SVG"
  done
  ls "$W/plots" | grep -q tmp && bad "temporary plot files left" || ok
else
  rc=$?
  if [[ $rc -ne 9 ]]; then
    bad "--plots failed ($rc): $(cat "$W/err")"
  else
    fc_missing "PLplot (fit --plots: not in this build)" || fail=$((fail + 1))
  fi
fi
expect 6 "cannot create directory" -- "$FC" fit "$W/p.csv" "${opts[@]}" --plots "$W/p.csv/sub"

# Too few distinct particles for the bootstrap intervals: one line on stderr, and the same
# warning in the table and in the JSON's warnings.
printf 'area,hull_perimeter\n100,40\n120,45\n130,47\n140,52\n' >"$W/four.csv"
warn="4 distinct particles: at most 35 distinct resamples; the 95 % intervals are not meaningful below 10 distinct particles"
expect 0 "warning: $warn" -- "$FC" fit "$W/four.csv" --gof-resamples 19
[[ $(wc -l <"$W/err") -eq 1 ]] && grep -qxF "warning: $warn" "$W/out" && ok || bad "4 particles: warning not in the table"
"$FC" fit "$W/four.csv" --gof-resamples 19 --json 2>/dev/null | grep -qF "\"$warn\"" && ok || bad "4 particles: warning not in the JSON"

echo "cli fit: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
