#!/usr/bin/env bash
# How much a rule that carries no information moves case I: one learned rule at a random grid
# state and action with q = 0, the corner rules' value, and no alternatives. Case I is one
# deterministic run of a chaotic process, and 30 such neutral perturbations of it give the
# spread that the expert cases of Table 1 are measured against.
# Usage: experiments/neutral-rule.sh [RUNS] [PRESET] (default 30 runs, friq-reference); prints
# each run's episodes and rules and their mean and median.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-30}
preset=${2:-friq-reference}
hfriq=${HFRIQ:-target/release/hfriq}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$hfriq" params --preset "$preset" | sed 's/"alternatives_q": -500.0/"alternatives_q": null/' > "$tmp/neutral.json"
for seed in $(seq 0 $((runs - 1))); do
  "$hfriq" experts random --from experts/mountain_car/distilled.rules --count 1 --seed "$seed" --out "$tmp/one.rules" > /dev/null
  "$hfriq" train -q --params "$tmp/neutral.json" --expert "$tmp/one.rules" --q-init 0 --jsonl - | tail -1
done | python3 -c '
import json, statistics, sys
runs = [json.loads(line)["summary"] for line in sys.stdin]
episodes = [r["episodes"] for r in runs]
print("episodes:", " ".join(map(str, episodes)))
print("rules:   ", " ".join(str(r["rules"]) for r in runs))
converged = all(r["converged"] for r in runs)
below = sum(e < 29 for e in episodes)
print(f"mean {statistics.mean(episodes):.1f}, median {statistics.median(episodes)}, "
      f"below 29: {below} of {len(episodes)}, all converged: {converged}")
'
