"""One line per experiment folder: episodes (mean over converged runs, never-converged count)
and rules per Table 1 case. Usage: python3 experiments/summarise.py [--median] DIR...
(--median: the median episodes beside the mean, and the cases after I only)."""
import collections
import json
import statistics
import sys

CASES = ["I", "II.0", "II.a", "II.b", "II.c", "II.d", "III.a", "III.b", "III.c", "III.d"]
median = "--median" in sys.argv
for folder in [a for a in sys.argv[1:] if a != "--median"]:
    runs = collections.defaultdict(list)
    with open(f"{folder}/runs.jsonl") as lines:
        for line in lines:
            run = json.loads(line)
            runs[run["case"]].append(run)
    cells = []
    # II.0, the neutral control, where the folder has it.
    for case in [c for c in (CASES[1:] if median else CASES) if c != "II.0" or runs[c]]:
        done = [r for r in runs[case] if r["converged"]]
        never = len(runs[case]) - len(done)
        episodes = statistics.mean(r["episodes"] for r in done) if done else float("nan")
        rules = statistics.mean(r["rules"] for r in done) if done else float("nan")
        if median:
            middle = statistics.median(r["episodes"] for r in done) if done else float("nan")
            cells.append(f"{episodes:.1f} / {middle:g}{f' (nc {never})' if never else ''} / {rules:.0f}")
        else:
            cells.append(f"{case} {episodes:.1f}{f' (nc {never})' if never else ''} / {rules:.1f}")
    print(f"| {folder.rstrip('/').split('/')[-1]} | " + " | ".join(cells) + " |")
