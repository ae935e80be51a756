#!/usr/bin/env bash
# Expert rules on the Gymnasium tasks with the defaults: for each task, the learner alone and
# with the shipped, the second and the reversed base (experts/gym/), seeds 31-40. Prints, per
# run, converged of 10 and the median environment steps to the stop test of the converged runs.
# Usage: experiments/gym-experts.sh [HFRIQ]   (default: target/release/hfriq)
set -euo pipefail
cd "$(dirname "$0")/.."
hfriq=${1:-target/release/hfriq}
for task in mountain-car cart-pole acrobot pendulum; do
  for base in none "experts/gym/$task.rules" "experts/gym/second/$task.rules" "experts/gym/reversed/$task.rules"; do
    flags=()
    [ "$base" != none ] && flags=(--expert "$base")
    printf 'gym-%s %s: ' "$task" "$base"
    for seed in $(seq 31 40); do
      "$hfriq" train --env "gym-$task" --seed "$seed" "${flags[@]}" -q --jsonl - 2>/dev/null | tail -n 1
    done | python3 experiments/summarise-steps.py
  done
done
