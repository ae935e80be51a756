"""Reads `hfriq train --jsonl -` summary lines on standard input and prints how many runs
converged and the median environment steps to the stop test of those that did.
Usage: for seed in ...; do hfriq train ... -q --jsonl - | tail -n 1; done | python3 experiments/summarise-steps.py"""
import json
import statistics
import sys

runs = [json.loads(line)["summary"] for line in sys.stdin if line.startswith('{"summary"')]
done = [r["total_steps"] for r in runs if r["converged"]]
median = statistics.median(done) if done else float("nan")
print(f"{len(done)} of {len(runs)} converged, median steps {median:.0f}")
