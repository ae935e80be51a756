#!/usr/bin/env bash
# Cart-pole's expert rules as advice (docs/design.md §5.8, docs/results.md "Expert rules as
# advice"): for the seed sets 0, 31, 100 and 200 (10 seeds each), the learner alone and with
# the shipped, second and reversed bases, the base `hfriq distill` makes of seed 21's run, and
# a two-rule base ("push toward the pole's lean"). Prints converged of 10 and the median
# environment steps to the stop test for each.
# Usage: experiments/gym-advice.sh [BONUS DECAY [HFRIQ]]   (default: the preset's 50 0.9, target/release/hfriq)
set -euo pipefail
cd "$(dirname "$0")/.."
bonus=${1:-50}
decay=${2:-0.9}
hfriq=${3:-target/release/hfriq}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$hfriq" train --env gym-cart-pole --seed 21 -q --save "$tmp/seed21.json" > /dev/null
"$hfriq" distill "$tmp/seed21.json" --out "$tmp/distilled.rules" > /dev/null
cat > "$tmp/angle-only.rules" <<'RULES'
if cart_position is CENTRE and cart_velocity is STILL and pole_angle is RIGHT and pole_velocity is STILL then push is RIGHT
if cart_position is CENTRE and cart_velocity is STILL and pole_angle is LEFT and pole_velocity is STILL then push is LEFT
RULES
advice="injection.advice={\"bonus\":$bonus,\"decay\":$decay}"
for first in 0 31 100 200; do
  for base in none experts/gym/cart-pole.rules experts/gym/second/cart-pole.rules \
    experts/gym/reversed/cart-pole.rules "$tmp/distilled.rules" "$tmp/angle-only.rules"; do
    flags=()
    [ "$base" != none ] && flags=(--expert "$base" --set "$advice")
    printf 'seeds %s-%s %s: ' "$first" "$((first + 9))" "${base#"$tmp/"}"
    for seed in $(seq "$first" "$((first + 9))"); do
      "$hfriq" train --env gym-cart-pole --seed "$seed" "${flags[@]}" -q --jsonl - 2>/dev/null | tail -n 1
    done | python3 experiments/summarise-steps.py
  done
done
