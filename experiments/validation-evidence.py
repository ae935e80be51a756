"""How far the validation report's fates can be trusted: random expert bases (case d, 17 rules,
`hfriq experts random`) learned with `--optimize --report`, each rule's fate set beside the
oracle's verdict (`hfriq experts check`: its action within 2 steps of the best from its cell).
Usage: python3 experiments/validation-evidence.py [RUNS] [PRESET] (default 30, hfriq); prints,
per fate, how many rules the oracle finds correct and wrong at states where the action matters
(more than 2 steps between the best and the worst action), and how many sit where it does not, for the report's own fates and
for "confirmed" read without the evidence test (the fates of hfriq 0.1's report)."""
import collections
import csv
import os
import re
import subprocess
import sys
import tempfile

runs = int(sys.argv[1]) if len(sys.argv) > 1 else 30
preset = sys.argv[2] if len(sys.argv) > 2 else "hfriq"
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
hfriq = os.environ.get("HFRIQ", os.path.join(root, "target/release/hfriq"))
table = collections.Counter()
without_evidence = collections.Counter()
with tempfile.TemporaryDirectory() as tmp:
    for seed in range(runs):
        base, report = f"{tmp}/r{seed}.rules", f"{tmp}/r{seed}.md"
        subprocess.run([hfriq, "experts", "random", "--from", f"{root}/experts/mountain_car/correct.rules",
                        "--count", "17", "--seed", str(seed), "--out", base], check=True, capture_output=True)
        subprocess.run([hfriq, "train", "-q", "--preset", preset, "--expert", base, "--optimize", "--report", report],
                       check=True, capture_output=True)
        check = subprocess.run([hfriq, "experts", "check", base], capture_output=True, text=True).stdout
        verdicts = []
        for line in check.splitlines():
            m = re.match(r"\s*\d+\s+\S+\s+\S+\s+\S+\s+(\w+) / (\w+) / (\w+)\s+(correct|wrong)", line)
            if m:
                steps = [10**9 if m.group(k) == "never" else int(m.group(k)) for k in (1, 2, 3)]
                # A state where every action is within the tolerance says nothing of a rule.
                verdicts.append("indifferent" if max(steps) - min(steps) <= 2 else m.group(4))
        rows = list(csv.DictReader(open(report[:-3] + ".csv")))
        assert len(rows) == len(verdicts), (seed, len(rows), len(verdicts))
        for row, verdict in zip(rows, verdicts):
            table[row["fate"], verdict] += 1
            plain = "confirmed" if row["fate"] == "unverified" else row["fate"]
            without_evidence[plain, verdict] += 1
print(f"{runs} random bases of 17 rules, preset {preset}, --optimize; rules by fate and oracle verdict")
print("| fate | oracle: correct | oracle: wrong | share correct | indifferent state |")
print("|---|---|---|---|---|")
for name, counts, fates in [("", table, ["confirmed", "unverified", "corrected", "merged"]),
                            ("confirmed without the evidence test", without_evidence, ["confirmed"])]:
    for fate in fates:
        right, wrong = counts[fate, "correct"], counts[fate, "wrong"]
        share = f"{right / (right + wrong):.0%}" if right + wrong else "-"
        print(f"| {name or fate} | {right} | {wrong} | {share} | {counts[fate, 'indifferent']} |")
