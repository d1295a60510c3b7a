#!/usr/bin/env bash
# The belt monitor's accuracy: feedcov belt on frames rendered by feedcov_belt_synth
# (simulator deposits through a camera: blur, noise, JPEG, many colours on a dark belt)
# against their exact omega and rho_free. Prints one row per frame and a summary per omega:
# omega's relative error, whether its interval covers the truth, rho_free's relative error
# against the frame's exact value (every free particle's area over the frame area) and
# against what the frame shows of it (the free particles not cut by the frame, edge-weighted).
# A frame feedcov belt refuses (exit code and message) is listed as such and counted a miss.
# Usage: tools/belt_accuracy.sh BUILD_DIR WORK_DIR [SEEDS] [OMEGAS] [PARTICLES]
#   defaults: seeds "1 2 3", omegas "0.05 0.1 0.2 0.3 0.5 0.75 1", particles "300 1000 2000";
#   APPEND=1 adds to WORK_DIR/rows.tsv instead of starting it anew.
set -euo pipefail
build=${1:?usage: tools/belt_accuracy.sh BUILD_DIR WORK_DIR [SEEDS] [OMEGAS] [PARTICLES]}
work=${2:?usage: tools/belt_accuracy.sh BUILD_DIR WORK_DIR [SEEDS] [OMEGAS] [PARTICLES]}
seeds=${3:-1 2 3}
omegas=${4:-0.05 0.1 0.2 0.3 0.5 0.75 1}
counts=${5:-300 1000 2000}
synth=$build/src/image/feedcov_belt_synth
feedcov=$build/feedcov
mkdir -p "$work"
rows=$work/rows.tsv
[[ ${APPEND:-0} == 1 ]] || : > "$rows"
for w in $omegas; do
  for m in $counts; do
    for s in $seeds; do
      f=$work/belt_${w}_${m}_${s}.jpg
      truth=$("$synth" -o "$f" --omega "$w" --particles "$m" --seed "$s")
      if meas=$("$feedcov" belt -q --json "$f" 2>"$work/err.txt"); then
        printf '%s\t%s\t%s\t%s\t%s\n' "$w" "$m" "$s" "$truth" "$(echo "$meas" | tr -d '\n\t')" >> "$rows"
      else
        printf '%s\t%s\t%s\t%s\t{"error": "exit %s: %s"}\n' "$w" "$m" "$s" "$truth" "$?" "$(tr -d '"\n' <"$work/err.txt")" >> "$rows"
      fi
      rm -f "$f"
    done
  done
done
/usr/bin/python3 - "$rows" <<'PY'
import json, sys, math
rows = [l.rstrip('\n').split('\t') for l in open(sys.argv[1]) if l.strip()]
print("| omega | particles | seed | true omega | measured | rel. error | interval covers | true rho_free | measured | rel. error | vs visible | time (s) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
by = {}
for w, m, s, t, j in rows:
    t = json.loads(t); j = json.loads(j)
    if "error" in j:
        print(f"| {w} | {m} | {s} | {t['omega']:.4f} | refused | | no | {t['rho_free']:.4f} | | | | | ({j['error']}) |")
        by.setdefault(w, []).append((float("nan"), False, float("nan"), float("nan")))
        continue
    om = j["omega"]; lo, hi = j["omega_ci"]; hi = math.inf if hi is None else hi
    eo = om / t["omega"] - 1
    cov = lo <= t["omega"] <= hi
    er = j["rho_free"] / t["rho_free"] - 1 if t["rho_free"] > 0 else float("nan")
    ev = j["rho_free"] / t["rho_free_inner"] - 1 if t["rho_free_inner"] > 0 else float("nan")
    sec = j["images"][0]["seconds"]
    print(f"| {w} | {m} | {s} | {t['omega']:.4f} | {om:.4f} | {100*eo:+.1f} % | {'yes' if cov else 'no'} | {t['rho_free']:.4f} | {j['rho_free']:.4f} | {100*er:+.1f} % | {100*ev:+.1f} % | {sec:.2f} |")
    b = by.setdefault(w, []); b.append((eo, cov, er, ev))
print()
print("(mean and max over the frames measured; a refused frame counts as not covered)")
print()
print("| omega | frames | omega: mean rel. error | max abs | interval coverage | rho_free: mean rel. error | max abs | vs visible: mean | max abs |")
print("|---|---|---|---|---|---|---|---|---|")
for w, b in by.items():
    n = len(b); f = lambda k: [x[k] for x in b if not math.isnan(x[k])]
    eo, er, ev = f(0) or [float("nan")], f(2) or [float("nan")], f(3) or [float("nan")]
    print(f"| {w} | {n} | {100*sum(eo)/len(eo):+.2f} % | {100*max(map(abs,eo)):.2f} % | {sum(x[1] for x in b)}/{n} | {100*sum(er)/len(er):+.2f} % | {100*max(map(abs,er)):.2f} % | {100*sum(ev)/len(ev):+.2f} % | {100*max(map(abs,ev)):.2f} % |")
PY
