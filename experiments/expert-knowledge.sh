#!/usr/bin/env bash
# The studies of docs/results.md, "Expert knowledge on Mountain car": Table 1 over 30 seeds
# from correct bases made and judged by the oracle (`hfriq experts check`), with the reach of
# injected rules and the terminal value changed one at a time.
# Usage: experiments/expert-knowledge.sh [OUT] (default runs/expert-knowledge); prints one
# Markdown row per study: mean / median / rules of each case II.a ... III.d.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/expert-knowledge}
hfriq=${HFRIQ:-target/release/hfriq}
mkdir -p "$out/bases"
shipped=experts/mountain_car/correct.rules
verdicts="$out/bases/verdicts.txt"
"$hfriq" experts check "$shipped" > "$verdicts" 2> /dev/null || true
# sign: the shipped states, each pushing the way the car moves.
grep '^if' "$shipped" | awk '{a = ($8 > 0) ? 1 : -1; print "if position is "$4" and velocity is "$8" then force is "a}' > "$out/bases/sign.rules"
# kept16: the shipped rules the oracle judges correct.
awk '$NF == "correct" {print "if position is "$2" and velocity is "$3" then force is "$4}' "$verdicts" > "$out/bases/kept16.rules"
# fixed21: the wrong ones given the best action.
rm -f "$out/bases/fixed21.rules"
"$hfriq" experts check "$shipped" --fix "$out/bases/fixed21.rules" > /dev/null
# best21: every state its best action; decisive: only the states where the actions differ by
# more than the tolerance (2 steps).
python3 - "$verdicts" "$out/bases" <<'PY'
import re, sys
best, decisive = [], []
for line in open(sys.argv[1]):
    m = re.match(r"\s*\d+\s+(\S+)\s+(\S+)\s+\S+\s+(\d+) / (\d+) / (\d+)", line)
    if m:
        steps = [int(m.group(k)) for k in (3, 4, 5)]
        rule = f"if position is {m.group(1)} and velocity is {m.group(2)} then force is {(-1, 0, 1)[steps.index(min(steps))]}"
        best.append(rule)
        if max(steps) - min(steps) > 2:
            decisive.append(rule)
open(f"{sys.argv[2]}/best21.rules", "w").write("\n".join(best) + "\n")
open(f"{sys.argv[2]}/decisive.rules", "w").write("\n".join(decisive) + "\n")
PY
run() { # NAME BASE ARGS...
  local name=$1 base=$2; shift 2
  "$hfriq" experiment table1 --seeds 30 --correct "$base" --out "$out/$name" --force "$@" > /dev/null
  python3 experiments/summarise.py --median "$out/$name"
}
for base in shipped sign kept16 fixed21 best21 decisive; do
  file="$out/bases/$base.rules"; [ "$base" = shipped ] && file=$shipped
  run "$base" "$file"
done
run kept16-cell "$out/bases/kept16.rules" --set 'injection.reach="cell"'
run sign-cell "$out/bases/sign.rules" --set 'injection.reach="cell"'
run best21-zero-terminal "$out/bases/best21.rules" --set update.zero_terminal_value=true
run decisive-zero-terminal "$out/bases/decisive.rules" --set update.zero_terminal_value=true
run sign-zero-terminal "$out/bases/sign.rules" --set update.zero_terminal_value=true
run sign-success-floor "$out/bases/sign.rules" --set convergence.min_reward=-9999
run shipped-max-target "$shipped" --set update.max_target=1000
run sign-max-target "$out/bases/sign.rules" --set update.max_target=1000
run decisive-max-target "$out/bases/decisive.rules" --set update.max_target=1000
# The preset hfriq and the checked base (docs/results.md, "A vague environment in which
# velocity counts"); the neutral control under it: experiments/neutral-rule.sh 30 hfriq.
checked=experts/mountain_car/correct-checked.rules
run checked-hfriq "$checked" --preset hfriq
run checked-hfriq-other-draws "$checked" --preset hfriq --base-seed 1
run energy-pumping-21-hfriq experts/mountain_car/energy-pumping-21.rules --preset hfriq
run checked-friq-reference "$checked"
run shipped-hfriq "$shipped" --preset hfriq
# What slows III.d under hfriq: each optimisation part off, then the path tolerance at 1 over
# three sets of draws.
for part in tuning merging pruning; do
  run "checked-hfriq-no-$part" "$checked" --preset hfriq --set-optimised "$part=null"
done
for seed in 0 1 2; do
  run "checked-hfriq-path-1-draws-$seed" "$checked" --preset hfriq --base-seed "$seed" --set-optimised pruning.path_tolerance=1
done
"$hfriq" experiment table1 --seeds 90 --preset hfriq --correct "$checked" --set-optimised pruning.path_tolerance=1 \
  --out "$out/checked-hfriq-path-1-90-seeds" --force > /dev/null
python3 experiments/summarise.py --median "$out/checked-hfriq-path-1-90-seeds"
