"""Regenerate tests/fixtures/gym/*.json: Gymnasium 1.4.0 trajectories for hfriq's fixture tests.

Run `scripts/gym_fixtures.sh`, which makes a virtual environment with gymnasium==1.4.0 and
calls this script. Each fixture is a sequence of episodes on one environment instance: an
episode starts with `reset(seed=...)` (or `reset()` to continue the stream when the seed is
null) and plays its actions until Gymnasium reports terminated or truncated. Floats are written
with Python's repr, which round-trips; float32 observations are widened exactly.
"""

import json
import math
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

OUT = Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "gym"


def floats(values):
    return [float(v) for v in np.asarray(values).ravel()]


def episode(env, seed, policy, action_of):
    obs, _ = env.reset(seed=seed) if seed is not None else env.reset()
    record = {"seed": seed, "reset_observation": floats(obs), "actions": [], "steps": []}
    t = 0
    while True:
        action = policy(obs, t)
        record["actions"].append(action)
        obs, reward, terminated, truncated, _ = env.step(action_of(action))
        record["steps"].append(
            {
                "observation": floats(obs),
                "reward": float(reward),
                "terminated": bool(terminated),
                "truncated": bool(truncated),
            }
        )
        t += 1
        if terminated or truncated:
            return record


def random_discrete(n, seed):
    rng = np.random.default_rng(seed)
    return lambda obs, t: int(rng.integers(n))


def fixture(name, env_id, plans, action_of=int):
    env = gym.make(env_id)
    episodes = [episode(env, seed, policy, action_of) for seed, policy in plans]
    OUT.mkdir(parents=True, exist_ok=True)
    data = {"environment": name, "gymnasium": gym.__version__, "numpy": np.__version__, "episodes": episodes}
    (OUT / f"{name}.json").write_text(json.dumps(data, separators=(",", ":")) + "\n")
    steps = sum(len(e["steps"]) for e in episodes)
    print(f"{name}: {len(episodes)} episodes, {steps} steps", file=sys.stderr)


def main():
    # Mountain car: random pushes (truncated at 200), and pushing along the velocity (reaches the goal).
    along_velocity = lambda obs, t: 2 if obs[1] >= 0 else 0
    fixture(
        "gym-mountain-car",
        "MountainCar-v0",
        [(0, random_discrete(3, 10)), (42, along_velocity), (None, along_velocity), (2**40 + 7, random_discrete(3, 11)),
         (7, along_velocity)],
    )
    # Cart-pole: random pushes (falls soon), and a PD rule that balances to the 500-step limit.
    balance = lambda obs, t: 1 if obs[2] + 0.5 * obs[3] + 0.01 * obs[0] + 0.1 * obs[1] > 0 else 0
    fixture(
        "gym-cart-pole",
        "CartPole-v1",
        [(0, random_discrete(2, 20)), (1, balance), (None, random_discrete(2, 21)), (123456789, balance),
         (5, random_discrete(2, 22))],
    )
    # Acrobot: random torques (500 steps), and pumping energy (torque along the second joint's velocity), which swings up.
    pump = lambda obs, t: 2 if obs[5] > 0 else 0
    fixture(
        "gym-acrobot",
        "Acrobot-v1",
        [(0, pump), (3, random_discrete(3, 30)), (None, pump), (99, pump)],
    )
    # Pendulum: uniform torques in [-2.5, 2.5] (clipped by Gymnasium) and bang-bang along the velocity.
    def random_torque(seed):
        rng = np.random.default_rng(seed)
        return lambda obs, t: float(np.float32(rng.uniform(-2.5, 2.5)))
    bang = lambda obs, t: 2.0 if obs[2] >= 0 else -2.0
    fixture(
        "gym-pendulum",
        "Pendulum-v1",
        [(0, random_torque(40)), (1, bang), (None, random_torque(41)), (2024, bang)],
        action_of=lambda u: np.array([u], dtype=np.float32),
    )


if __name__ == "__main__":
    main()
