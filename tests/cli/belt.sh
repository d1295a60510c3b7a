#!/usr/bin/env bash
# feedcov belt (issue 21) on belt frames rendered by feedcov_belt_synth (simulator deposits
# through a camera: blur 1 px, sensor noise, JPEG quality 90, particles of many colours,
# 30 % of them dark, on a dark belt) with exact truth: omega within 5 % of each frame's true
# omega (total particle area over frame area), rho_free within 10 % of its exact value
# (every free particle's area over the frame area) up to omega 0.5; the JSON's keys; the
# advice against a feed; frames read as a video (an image sequence) equal to the images.
# Usage: belt.sh FEEDCOV SYNTH WORK_DIR
set -u
FC=$1
SYNTH=$2
W=$3
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 1
fail=0
bad() {
  echo "FAIL: $*"
  fail=$((fail + 1))
}
# omega particles seed rho_free_checked
frames=("0.05 300 11 1" "0.2 1000 12 1" "0.5 1000 13 1" "1 2000 14 0")
i=0
for f in "${frames[@]}"; do
  read -r w m s chk <<<"$f"
  "$SYNTH" -o "f$i.jpg" --omega "$w" --particles "$m" --seed "$s" >"t$i.json" || bad "synth $f"
  echo "$chk" >"c$i.txt"
  i=$((i + 1))
done
"$FC" belt -q --json f0.jpg f1.jpg f2.jpg f3.jpg -o belt.json || bad "feedcov belt exit $?"
/usr/bin/python3 - <<'PY' || fail=$((fail + 1))
import json, math, sys
j = json.load(open("belt.json"))
bad = 0
def check(cond, msg):
    global bad
    print(("PASS " if cond else "FAIL ") + msg)
    bad += not cond
check(len(j["images"]) == 4 and j["frames"] == 4, "four frames")
for k in ("omega", "rho_free", "omega_ci", "covered", "n_free_per_area"):
    check(k in j, "pooled key " + k)
for i, im in enumerate(j["images"]):
    t = json.load(open(f"t{i}.json"))
    for k in ("image", "covered", "omega", "omega_ci", "rho_free", "n_free_per_area"):
        check(k in im, f"frame {i}: key {k}")
    e = im["omega"] / t["omega"] - 1
    check(abs(e) < 0.05, f"frame {i}: omega {im['omega']:.4f} against the truth {t['omega']:.4f} ({100*e:+.2f} %, target 5 %)")
    lo, hi = im["omega_ci"]
    check(lo < im["omega"] < hi, f"frame {i}: omega inside its interval [{lo:.4f}, {hi:.4f}]")
    if open(f"c{i}.txt").read().strip() == "1":
        e = im["rho_free"] / t["rho_free"] - 1
        check(abs(e) < 0.10, f"frame {i}: rho_free {im['rho_free']:.4f} against the exact {t['rho_free']:.4f} ({100*e:+.1f} %, target 10 %)")
# the pooled omega: from the pooled covered fraction
cov = sum(im["covered"] * 1600 * 1200 for im in j["images"]) / (4 * 1600 * 1200)
check(abs(j["omega"] + math.log(1 - cov)) < 1e-12, "pooled omega = -ln(1 - pooled covered)")
sys.exit(1 if bad else 0)
PY
# the advice against a two-type mixture feed (areas in mm^2), with the belt's rates
cat >feed.json <<'J'
{"kind": "mixture", "types": [{"k": 0.5, "area": 10, "perimeter": 12}, {"k": 0.5, "area": 40, "perimeter": 24}]}
J
"$FC" belt -q --json f2.jpg --feed feed.json --belt-width 1.2 --belt-speed 2 -o adv.json || bad "belt --feed exit $?"
/usr/bin/python3 - <<'PY' || fail=$((fail + 1))
import json, sys
j = json.load(open("adv.json"))
ok = all(k in j for k in ("rho_free_predicted", "omega_opt", "feed_change", "advice", "free_particles_per_s"))
ok = ok and abs(j["feed_change"] - (j["omega_opt"] / j["omega"] - 1)) < 1e-12
ok = ok and j["advice"].startswith(f"the belt carries omega = {j['omega']:.2f}, the optimum is {j['omega_opt']:.2f}: ")
ok = ok and ("reduce the feed rate by" in j["advice"]) == (j["feed_change"] < 0)
ok = ok and j["free_particles_per_s_at_opt"] > j["free_particles_per_s"]
print(("PASS" if ok else "FAIL") + " advice: " + j.get("advice", "none"))
sys.exit(0 if ok else 1)
PY
# the same frames as a video: an image sequence (from frame 0), every second frame
for k in 0 1 2 3; do
  "$SYNTH" -o "seq$k.png" --omega 0.3 --particles 500 --seed $((30 + k)) >/dev/null || bad "synth seq$k"
done
if "$FC" belt -q --json --video 'seq%d.png' --every 2 -o video.json 2>video.err; then
  "$FC" belt -q --json seq0.png seq2.png -o still.json || bad "belt on the stills"
  /usr/bin/python3 - <<'PY' || fail=$((fail + 1))
import json, sys
v = json.load(open("video.json"))["images"]; s = json.load(open("still.json"))["images"]
ok = len(v) == 2 and [x["index"] for x in v] == [0, 2] and all(abs(a["omega"] - b["omega"]) < 1e-12 for a, b in zip(v, s))
print(("PASS" if ok else "FAIL") + " video: frames %s, omegas %s against %s" % ([x["index"] for x in v], [x["omega"] for x in v], [x["omega"] for x in s]))
sys.exit(0 if ok else 1)
PY
else
  rc=$?
  if [[ $rc -eq 9 ]]; then
    . "$(dirname "$0")/ci.sh" 2>/dev/null || true
    if declare -f fc_missing >/dev/null; then fc_missing "OpenCV videoio" || fail=$((fail + 1)); fi
  else
    bad "belt --video: exit $rc: $(cat video.err)"
  fi
fi
echo "belt: $fail failed"
exit $((fail > 0))
