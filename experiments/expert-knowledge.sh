#!/usr/bin/env bash
# The studies of docs/results.md, "Expert knowledge on Mountain car": Table 1 over 30 seeds
# from correct bases made and judged by the oracle (`hfriq experts check`), with the reach of
# injected rules and the terminal value changed one at a time.
# Usage: experiments/expert-knowledge.sh [OUT] (default runs/expert-knowledge); prints one
# Markdown row per study: mean / median / rules of each case II.0 (the control) ... III.d.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/expert-knowledge}
hfriq=${HFRIQ:-target/release/hfriq}
mkdir -p "$out/bases"
shipped=experts/mountain_car/distilled.rules  # the base of earlier tables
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
run() { # NAME BASE [--preset P] ARGS...: every case with friq-reference unless P is given
  local name=$1 base=$2; shift 2
  local preset=(--preset friq-reference --reference-preset friq-reference)
  if [ "${1:-}" = --preset ]; then preset=(--preset "$2" --reference-preset "$2"); shift 2; fi
  "$hfriq" experiment table1 --seeds 30 --correct "$base" --out "$out/$name" --force "${preset[@]}" "$@" > /dev/null
  python3 experiments/summarise.py --median "$out/$name"
}
# The sections before "The defaults" were measured at 58d73ed, whose optimised hfriq pruned at
# path tolerance 10 with no pass at convergence.
old_pruning=(--set-optimised pruning.path_tolerance=10 --set-optimised pruning.converged_tolerance=null)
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
checked=experts/mountain_car/correct.rules
run checked-hfriq "$checked" --preset hfriq "${old_pruning[@]}"
run checked-hfriq-other-draws "$checked" --preset hfriq --base-seed 1 "${old_pruning[@]}"
run energy-pumping-21-hfriq experts/mountain_car/energy-pumping-21.rules --preset hfriq "${old_pruning[@]}"
run checked-friq-reference "$checked"
run shipped-hfriq "$shipped" --preset hfriq "${old_pruning[@]}"
# What slows III.d under hfriq: each optimisation part off, then the path tolerance at 1 over
# three sets of draws.
for part in tuning merging pruning; do
  run "checked-hfriq-no-$part" "$checked" --preset hfriq "${old_pruning[@]}" --set-optimised "$part=null"
done
for seed in 0 1 2; do
  run "checked-hfriq-path-1-draws-$seed" "$checked" --preset hfriq --base-seed "$seed" \
    --set-optimised pruning.path_tolerance=1 --set-optimised pruning.converged_tolerance=null
done
"$hfriq" experiment table1 --seeds 90 --preset hfriq --reference-preset hfriq --correct "$checked" \
  --set-optimised pruning.path_tolerance=1 --set-optimised pruning.converged_tolerance=null \
  --out "$out/checked-hfriq-path-1-90-seeds" --force > /dev/null
python3 experiments/summarise.py --median "$out/checked-hfriq-path-1-90-seeds"

# The defaults (docs/results.md, "The defaults"): Table 1 as it runs with no flags, over four
# sets of draws; the pass at convergence on and off; 17-rule bases; bases the tests do not pin.
table1() { # NAME ARGS...: Table 1 on its defaults
  local name=$1; shift
  "$hfriq" experiment table1 --seeds 30 --out "$out/$name" --force "$@" > /dev/null
  python3 experiments/summarise.py --median "$out/$name"
}
for seed in 0 1 2 3; do
  table1 "defaults-draws-$seed" --base-seed "$seed"
done
table1 defaults-no-converged-pass --set-optimised pruning.converged_tolerance=null
table1 defaults-converged-pass-10 --set-optimised pruning.converged_tolerance=10
grep -v '^#' "$checked" > "$out/bases/checked-16.rules"
"$hfriq" experts check experts/mountain_car/energy-pumping-21.rules --fix "$out/bases/fixed-21.rules" > /dev/null || true
(cat "$out/bases/checked-16.rules"; echo "if position is 0.14 and velocity is 0.014 then force is -1.0") > "$out/bases/plus-0.14.rules"
(cat "$out/bases/checked-16.rules"; echo "if position is -0.27 and velocity is 0.014 then force is -1.0") > "$out/bases/plus-minus-0.27.rules"
for base in plus-0.14 plus-minus-0.27 fixed-21; do
  table1 "defaults-$base" --correct "$out/bases/$base.rules"
done
reverse() { sed 's/force is -1.0/force is X/; s/force is 1.0/force is -1.0/; s/force is X/force is 1.0/; s/force is LEFT/force is X/; s/force is RIGHT/force is LEFT/; s/force is X/force is RIGHT/' "$1"; }
reverse "$checked" > "$out/bases/checked-reversed.rules"
reverse experts/mountain_car/energy-pumping-21.rules > "$out/bases/energy-pumping-21-reversed.rules"
for base in experts/mountain_car/energy-pumping-21.rules tests/fixtures/experts/energy-pumping.rules \
  experts/mountain_car/distilled.rules "$out/bases/checked-reversed.rules" \
  tests/fixtures/experts/energy-pumping-reversed.rules "$out/bases/energy-pumping-21-reversed.rules"; do
  table1 "defaults-$(basename "$base" .rules)" --correct "$base"
done
