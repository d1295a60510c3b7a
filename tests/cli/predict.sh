#!/usr/bin/env bash
# feedcov predict: command-line behaviour, exit codes and messages (golden checks).
# Usage: predict.sh FEEDCOV DATA_DIR WORK_DIR
set -u
FC=$1
DATA=$2
W=$3
rm -rf "$W" && mkdir -p "$W"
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

# expect_out SUBSTRING -- command...: success and stdout containing the substring.
expect_out() {
  local msg=$1
  shift 2
  if "$@" >"$W/out" 2>"$W/err" && grep -qE -- "$msg" "$W/out"; then
    pass=$((pass + 1))
  else
    echo "FAIL: output lacks /$msg/: $*"; head -5 "$W/out" "$W/err"; fail=$((fail + 1))
  fi
}

printf 'k,area,perimeter\n0.5,1,4\n0.4,2,6\n' >"$W/ksum.csv"
printf '' >"$W/empty.csv"
printf 'k,area,perimeter\n' >"$W/header.csv"
printf 'k,area\n1,2\n' >"$W/nocol.csv"
printf 'k,area,perimeter\n1,abc,4\n' >"$W/text.csv"
printf 'k,area,perimeter\n1,nan,4\n' >"$W/nan.csv"
printf 'k,area,perimeter\n1,1,3.5\n' >"$W/circle.csv"
printf 'k,area,perimeter\n1,1,4,5\n' >"$W/fields.csv"
printf 'id,area,hull_perimeter\n1,-2,9\n' >"$W/negarea.csv"
printf 'area,hull_perimeter,area\n1,4,1\n' >"$W/dup.csv"
printf '\xef\xbb\xbf"image",area,hull_perimeter,weight\r\n"a, b.png",3200,240,1\r\n"c.png",7200,360,0.5\r\n' >"$W/bomcrlf.csv"
printf '{"kind": "lognormal", "area": {"mu": 3.9}' >"$W/bad.json"
printf '{"hello": 1}' >"$W/other.json"
printf '{"kind": "mixture", "types": [{"k": 1, "area": 2}]}' >"$W/mixkey.json"

# usage errors: 2
expect 2 "no feed given" -- "$FC" predict
expect 2 "unknown option '--bogus'" -- "$FC" predict --shape-factor 1 --bogus
expect 2 "needs a value" -- "$FC" predict --shape-factor
expect 2 "give exactly one feed" -- "$FC" predict --shape-factor 1 --lognormal 1,1,1,1
expect 2 "'nan' is not a finite number" -- "$FC" predict --shape-factor 1 --omega nan
expect 2 "--plane-area and --count go together" -- "$FC" predict --shape-factor 1 --count 5
expect 2 "unexpected argument 'extra'" -- "$FC" predict --shape-factor 1 extra
expect 2 "unknown command 'predcit'" -- "$FC" predcit
# invalid values: 3
expect 3 "shape factor 0.9 is invalid" -- "$FC" predict --shape-factor 0.9
expect 3 "'abc' is not a finite number" -- "$FC" predict --shape-factor abc
expect 3 "sigma_A = -0.6 is invalid" -- "$FC" predict --lognormal 3.9,-0.6,-2.1,0.62
expect 3 "'3.9,0.6,-2.1,nan' is not four comma-separated finite numbers" -- "$FC" predict --lognormal 3.9,0.6,-2.1,nan
expect 3 "sigma_s = 9 is invalid: it must be in [0, 8]" -- "$FC" predict --lognormal 3.9,0.6,-2.1,9
expect 3 "four comma-separated" -- "$FC" predict --lognormal 3.9,0.6,-2.1
expect 3 "sum to 0.9" -- "$FC" predict --mixture "$W/ksum.csv"
expect 3 "below that of a circle" -- "$FC" predict --mixture "$W/circle.csv"
expect 3 "column 'area': -2 must be > 0" -- "$FC" predict --particles "$W/negarea.csv"
expect 3 "--omega: -1 is negative" -- "$FC" predict --shape-factor 1 --omega -1
expect 3 "particle count 0.5 is invalid" -- "$FC" predict --shape-factor 1 --plane-area 10 --count 0.5
expect 3 "plane area -10 is invalid" -- "$FC" predict --shape-factor 1 --plane-area -10 --count 5
expect 3 "--per-type needs" -- "$FC" predict --lognormal 3.9,0.6,-2.1,0.62 --per-type
# unreadable input: 4
expect 4 "cannot open" -- "$FC" predict --mixture "$W/does-not-exist.csv"
expect 4 "cannot open" -- "$FC" predict --feed "$W/does-not-exist.json"
# malformed input: 5
expect 5 "empty file" -- "$FC" predict --mixture "$W/empty.csv"
expect 5 "no data rows" -- "$FC" predict --mixture "$W/header.csv"
expect 5 "required column 'perimeter' is missing" -- "$FC" predict --mixture "$W/nocol.csv"
expect 5 ":2: column 'area': 'abc' is not a number" -- "$FC" predict --mixture "$W/text.csv"
expect 5 "'nan' is not a finite number" -- "$FC" predict --mixture "$W/nan.csv"
expect 5 "4 fields, but the header has 3" -- "$FC" predict --mixture "$W/fields.csv"
expect 5 "column 'area' appears twice" -- "$FC" predict --particles "$W/dup.csv"
expect 5 "not valid JSON" -- "$FC" predict --feed "$W/bad.json"
expect 5 "not a feedcov feed" -- "$FC" predict --feed "$W/other.json"
expect 5 "types[0]: key \"perimeter\" is missing" -- "$FC" predict --feed "$W/mixkey.json"
# output errors: 6, and nothing left behind
expect 6 "cannot write" -- "$FC" predict --shape-factor 1 -o "$W/no/such/dir/out.txt"
expect 6 "write failed" -- "$FC" predict --shape-factor 1 -o /dev/full
if [[ -e /dev/full ]]; then
  "$FC" predict --shape-factor 1 >/dev/full 2>"$W/err"
  rc=$?
  if [[ $rc -eq 6 ]] && grep -q "write failed" "$W/err"; then pass=$((pass + 1)); else echo "FAIL: stdout to /dev/full gave $rc"; fail=$((fail + 1)); fi
fi
"$FC" predict --shape-factor 0.5 -o "$W/never.txt" 2>/dev/null
if [[ ! -e "$W/never.txt" ]] && [[ -z $(ls "$W" | grep never) ]]; then pass=$((pass + 1)); else echo "FAIL: a failed run left an output file"; fail=$((fail + 1)); fi

# successes
expect 0 "" -- "$FC" predict --help
expect_out "--lognormal MU_A,SIGMA_A,MU_S,SIGMA_S" -- "$FC" predict --help
expect_out "^feedcov [0-9]+\.[0-9]+\.[0-9]+$" -- "$FC" --version
expect_out '"omega_opt":[[:space:]]+0\.2055641918097437' -- "$FC" predict --shape-factor 1.1968 --json
expect_out '"rho_stick_at_opt"' -- "$FC" predict --shape-factor 1 --json
expect_out '"rho_free":[[:space:]]+0\.0183156388887341' -- "$FC" predict --shape-factor 1 --omega 1 --json
expect_out "rho_free_max +9\.1970 %" -- "$FC" predict --shape-factor 1
expect_out "omega_opt +20\.3528 %" -- "$FC" predict --mixture "$DATA/paper_mixture.csv"
expect_out "omega_opt +20\.9804 %" -- "$FC" predict --feed "$DATA/hdpe_paper.json"
expect_out "2 measured particles" -- "$FC" predict --particles "$W/bomcrlf.csv"
expect_out '"finite_plane"' -- "$FC" predict --shape-factor 1 --plane-area 100 --count 20 --json
expect_out '"curve"' -- "$FC" predict --shape-factor 1 --curve 5 --json
expect_out "per type at omega_opt" -- "$FC" predict --mixture "$DATA/paper_mixture.csv" --per-type
expect_out "omega_opt +20\.9804 %" -- bash -c "cat '$DATA/hdpe_paper.json' | '$FC' predict --feed -"
# omega near DBL_MAX (issue 7): the lognormal walk at 1e25 did not return, at 1e20 gave
# null (NaN); a curve to 1.7e308 overflowed its own grid ("omega[2] = inf is invalid")
expect_out '"n_free":[[:space:]]+0,' -- "$FC" predict --lognormal 3.9,0.6,-2.1,0.62 --omega 1e20 --json
expect_out '"n_stick":[[:space:]]+2\.47106057255898[0-9]*e-41' -- "$FC" predict --lognormal 3.9,0.6,-2.1,0.62 --omega 1e40 --json
expect_out '"omega":[[:space:]]+1\.7e\+308' -- "$FC" predict --lognormal 3.9,0.6,-2.1,0.62 --curve 3 --omega-max 1.7e308 --json
"$FC" predict --shape-factor 1 --json -o "$W/ok.json" && grep -q '"rho_free_max"' "$W/ok.json" &&
  [[ -z $(ls "$W" | grep 'ok.json.tmp') ]] && pass=$((pass + 1)) || { echo "FAIL: -o file"; fail=$((fail + 1)); }

echo "cli_predict: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
