#!/usr/bin/env python3
"""Random fragments of a Gymnasium task's shipped expert base against the learner alone.

For each task, draws three fragments of a quarter and three of a half of the rules of
experts/gym/<task>.rules (draw k of fraction f from Python's random.Random(1000 k + 100 f)),
writes them to OUT_DIR, and runs `hfriq train --env gym-<task> --seed S [--expert F]` on
seeds FIRST to FIRST + N - 1, alone, with the whole base and with each fragment. Prints,
per base, the converged runs and the median environment steps to the stop test (a run that
never converges counts as the largest), and the ratio to the learner alone.

Usage: experiments/gym-fragments.py [--first S] [--seeds N] [--out DIR] [--set KEY=JSON ...] [--q-init Q] TASK...
       (TASK: cart-pole, mountain-car, pendulum, acrobot; --set and --q-init go to the runs with experts)

The hfriq binary is target/release/hfriq, or $HFRIQ_BIN.
"""
import argparse
import json
import os
import random
import statistics
import subprocess
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HFRIQ = os.environ.get("HFRIQ_BIN", os.path.join(ROOT, "target", "release", "hfriq"))
FRACTIONS = (0.25, 0.5)
DRAWS = 3


def steps(task, seed, expert, settings):
    command = [HFRIQ, "train", "--env", f"gym-{task}", "--seed", str(seed), "-q", "--jsonl", "-"]
    if expert:
        command += ["--expert", expert] + settings
    out = subprocess.run(command, capture_output=True, text=True, check=True).stdout
    summary = json.loads(out.strip().splitlines()[-1])["summary"]
    return summary["total_steps"] if summary["converged"] else None


def measure(task, seeds, expert, settings):
    with ThreadPoolExecutor(os.cpu_count() or 1) as pool:
        runs = list(pool.map(lambda s: steps(task, s, expert, settings), seeds))
    converged = sum(r is not None for r in runs)
    return converged, statistics.median(r if r is not None else float("inf") for r in runs)


def rules_of(path):
    with open(path, encoding="utf-8") as f:
        return [line for line in f.read().splitlines() if line.strip() and not line.lstrip().startswith("#")]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--first", type=int, default=2000)
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--out", default="fragments")
    parser.add_argument("--set", action="append", default=[], dest="settings")
    parser.add_argument("--q-init", help="the expert rules' initial consequent (hfriq train --q-init)")
    parser.add_argument("tasks", nargs="+")
    args = parser.parse_args()
    seeds = range(args.first, args.first + args.seeds)
    settings = [x for s in args.settings for x in ("--set", s)] + (["--q-init", args.q_init] if args.q_init else [])
    os.makedirs(args.out, exist_ok=True)
    print("| task | base | rules | converged | median steps | ratio |")
    print("|---|---|---|---|---|---|")
    for task in args.tasks:
        shipped = os.path.join(ROOT, "experts", "gym", f"{task}.rules")
        rules = rules_of(shipped)
        alone_converged, alone = measure(task, seeds, None, [])
        print(f"| gym-{task} | alone | 0 | {alone_converged} | {alone:.0f} | 1 |", flush=True)
        bases = [("shipped", shipped, len(rules))]
        for fraction in FRACTIONS:
            for k in range(DRAWS):
                draw = random.Random(1000 * k + int(fraction * 100))
                part = draw.sample(rules, max(1, round(len(rules) * fraction)))
                path = os.path.join(args.out, f"gym-{task}-{fraction}-{k}.rules")
                with open(path, "w", encoding="utf-8") as f:
                    f.write("\n".join(part) + "\n")
                bases.append((f"{fraction:g}, draw {k}", path, len(part)))
        for name, path, count in bases:
            converged, median = measure(task, seeds, path, settings)
            print(f"| gym-{task} | {name} | {count} | {converged} | {median:.0f} | {median / alone:.2f} |", flush=True)


if __name__ == "__main__":
    main()
