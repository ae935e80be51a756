"""What hfriq adds when Python drives the environment, and `hfriq.train` against the CLI.

    python python/benchmarks/overhead.py [--cli target/release/hfriq]

1. Gymnasium's CartPole-v1 stepped alone (alternating actions, resets at episode ends) against the
   same number of steps of `Agent.fit` on it (seed 1: 347 episodes, 50 335 steps), in one run,
   alternated three times; prints the time per step of each and hfriq's share.
2. `hfriq.train("gym-acrobot")` (1 000 episodes in Rust) against `hfriq train --env
   gym-acrobot -q` as a process, alternated three times; prints the medians.
"""

import argparse
import statistics
import subprocess
import time

import gymnasium

import hfriq


def env_alone(steps: int) -> float:
    env = gymnasium.make("CartPole-v1")
    env.reset(seed=1)
    started = time.perf_counter()
    for i in range(steps):
        # Actions alternate: the environment's own cost, without drawing them.
        _, _, terminated, truncated, _ = env.step(i & 1)
        if terminated or truncated:
            env.reset()
    return time.perf_counter() - started


def fit() -> "tuple[float, int]":
    env = gymnasium.make("CartPole-v1")
    agent = hfriq.Agent.for_env(env, seed=1)
    started = time.perf_counter()
    records = agent.fit(env, progress=False)
    return time.perf_counter() - started, sum(r["steps"] for r in records)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", default="target/release/hfriq")
    args = parser.parse_args()
    alone, fitted = [], []
    for _ in range(3):
        seconds, steps = fit()
        fitted.append(seconds / steps)
        alone.append(env_alone(steps) / steps)
    a, f = statistics.median(alone), statistics.median(fitted)
    print(f"CartPole-v1, {steps} steps: environment alone {a * 1e6:.2f} µs a step; Agent.fit {f * 1e6:.2f} µs a step;")
    print(f"  hfriq adds {(f - a) * 1e6:.2f} µs a step, {(f - a) / a:.2f}× the environment's own cost")
    python, cli = [], []
    for _ in range(3):
        started = time.perf_counter()
        run = hfriq.train("gym-acrobot", progress=False)
        python.append(time.perf_counter() - started)
        started = time.perf_counter()
        subprocess.run([args.cli, "train", "--env", "gym-acrobot", "-q"], check=True, capture_output=True)
        cli.append(time.perf_counter() - started)
    p, c = statistics.median(python), statistics.median(cli)
    print(f"gym-acrobot, {run['summary']['episodes']} episodes, {run['summary']['rules']} rules:")
    print(f"  hfriq.train {p:.3f} s, the CLI {c:.3f} s (median of 3): {p / c:.3f}×")


if __name__ == "__main__":
    main()
