#!/usr/bin/env bash
# Expert rules as advice (docs/design.md §5.8, docs/results.md "Expert rules as advice"): for
# the seed sets 0, 31, 100 and 200 (10 seeds each), the learner alone and with the shipped,
# second and reversed bases, the base `hfriq distill` makes of seed 21's run, and a base a
# user might write in a minute. Prints converged of 10 and the median environment steps to
# the stop test for each.
#   TASK=cart-pole (the default): the distilled base at the rules' states, and a two-rule base
#     ("push toward the pole's lean"); the preset's bonus 50 and decay 0.5 (from the fifth episode).
#   TASK=pendulum: the distilled base on the lattice of `distill --refine 2`, and eight sparse
#     rules (docs/results.md); the preset's bonus 300, decay 0.5 and 0.98 after an episode
#     that ends balanced.
# Usage: [TASK=pendulum] experiments/gym-advice.sh [BONUS DECAY [AT_GOAL [HFRIQ]]]
#   (default: the preset's; AT_GOAL null for none; target/release/hfriq)
set -euo pipefail
cd "$(dirname "$0")/.."
task=${TASK:-cart-pole}
case "$task" in
  cart-pole) preset_advice=(50 0.5 null) refine=() ;;
  pendulum) preset_advice=(300 0.5 0.98) refine=(--refine 2) ;;
  *) echo "TASK must be cart-pole or pendulum" >&2; exit 2 ;;
esac
bonus=${1:-${preset_advice[0]}}
decay=${2:-${preset_advice[1]}}
at_goal=${3:-${preset_advice[2]}}
hfriq=${4:-target/release/hfriq}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$hfriq" train --env "gym-$task" --seed 21 -q --save "$tmp/seed21.json" > /dev/null
"$hfriq" distill "$tmp/seed21.json" "${refine[@]}" --out "$tmp/distilled.rules" > /dev/null
if [ "$task" = cart-pole ]; then
  cat > "$tmp/sparse.rules" <<'RULES'
if cart_position is CENTRE and cart_velocity is STILL and pole_angle is RIGHT and pole_velocity is STILL then push is RIGHT
if cart_position is CENTRE and cart_velocity is STILL and pole_angle is LEFT and pole_velocity is STILL then push is LEFT
RULES
else
  cat > "$tmp/sparse.rules" <<'RULES'
if cos_theta is -1 and sin_theta is 0 and velocity is 1 then torque is RIGHT
if cos_theta is -1 and sin_theta is 0 and velocity is -1 then torque is LEFT
if cos_theta is 0 and sin_theta is 1 and velocity is -3 then torque is LEFT
if cos_theta is 0 and sin_theta is -1 and velocity is 3 then torque is RIGHT
if cos_theta is 0.95 and sin_theta is 0.3 and velocity is 0 then torque is LEFT
if cos_theta is 0.95 and sin_theta is -0.3 and velocity is 0 then torque is RIGHT
if cos_theta is 1 and sin_theta is 0 and velocity is 1 then torque is LEFT
if cos_theta is 1 and sin_theta is 0 and velocity is -1 then torque is RIGHT
RULES
fi
# Field by field, so that the preset's other advice settings (grace_episodes) stay.
advice=(--set "injection.advice.bonus=$bonus" --set "injection.advice.decay=$decay" --set "injection.advice.decay_at_goal=$at_goal")
for first in 0 31 100 200; do
  for base in none "experts/gym/$task.rules" "experts/gym/second/$task.rules" \
    "experts/gym/reversed/$task.rules" "$tmp/distilled.rules" "$tmp/sparse.rules"; do
    flags=()
    [ "$base" != none ] && flags=(--expert "$base" "${advice[@]}")
    printf 'seeds %s-%s %s: ' "$first" "$((first + 9))" "${base#"$tmp/"}"
    for seed in $(seq "$first" "$((first + 9))"); do
      "$hfriq" train --env "gym-$task" --seed "$seed" "${flags[@]}" -q --jsonl - 2>/dev/null | tail -n 1
    done | python3 experiments/summarise-steps.py
  done
done
