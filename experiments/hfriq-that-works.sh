#!/usr/bin/env bash
# The sweeps behind docs/results.md's "Mechanisms tried" on Mountain car: Table 1 over 30 seeds with one
# setting changed at a time. Usage: experiments/hfriq-that-works.sh [OUT] (default runs/hfriq);
# prints one Markdown row per setting (experiments/summarise.py).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/hfriq}
hfriq=${HFRIQ:-target/release/hfriq}
run() { # NAME ARGS...
  local name=$1; shift
  "$hfriq" experiment table1 --seeds 30 --out "$out/$name" "$@" > /dev/null
  python3 experiments/summarise.py "$out/$name"
}
# Injection: the alternatives' consequent beside each expert rule (null: the expert rule alone).
run defaults
run alternatives-none --set injection.alternatives_q=null
run alternatives-0 --set injection.alternatives_q=0
run alternatives-1000 --set injection.alternatives_q=-1000
run alternatives-3000 --set injection.alternatives_q=-3000
run q-init-0-alternatives-1000 --q-init 0 --set injection.alternatives_q=-1000
# Pruning (III only): the tolerance at the grid states and at the states the episode visited.
run pruning-off --set-optimised pruning=null
run path-tolerance-1 --set-optimised pruning.path_tolerance=1
run path-tolerance-5 --set-optimised pruning.path_tolerance=5
run path-tolerance-20 --set-optimised pruning.path_tolerance=20
run path-tolerance-50 --set-optimised pruning.path_tolerance=50
run q-tolerance-100 --set-optimised pruning.q_tolerance=100
# Tuning's step bound (III only): on the grid it changes nothing.
run max-step-1-40 --set-optimised tuning.max_step=0.025
