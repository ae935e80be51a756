#!/usr/bin/env python3
"""Write Pendulum-v1's expert bases (experts/gym/{,second/,reversed/}pendulum.rules).

Each base is a control law written out as rules at a set of states, as a user who knows the
pendulum would write it. Pendulum-v1 moves as theta'' = 15 sin(theta) + 3 u (theta = 0
upright, |u| <= 2), so its energy per unit is E = theta'^2 / 2 + 15 cos(theta), 15 at rest
upright. Both laws pump energy in below the top (push along the velocity; at rest, along the
way gravity will start it) and balance near the top; they differ in where they stop pumping,
how they balance, and at which states they are written:

- shipped: balance by -2 sign(theta + 0.3 theta') within cos(theta) > 0.8 and |theta'| <= 4
  (no torque where |theta + 0.3 theta'| <= 0.05), brake above E = 17; states every 45 degrees below the top at 7 velocities, and at 0, +-8,
  +-16 and +-25 degrees near the top at 5 velocities (84 rules);
- second: balance by -2 sign(2 theta + 0.5 theta') within cos(theta) > 0.85 and
  |theta'| <= 3 (+2 where the sum is 0), brake above E = 16.5; states every 36 degrees at 7 velocities, and every few
  degrees within 30 of the top at 5 velocities (112 rules);
- reversed: the shipped states with every push turned the other way.

Usage: experiments/pendulum-experts.py [OUT_DIR]   (default: experts/gym)
"""
import math
import os
import sys

from rules_file import write_base

NAMES = {-2: "LEFT", 0: "NONE", 2: "RIGHT"}


def swing(theta, velocity, energy_cap):
    """Pump along the velocity below the upright energy, brake above energy_cap, else coast."""
    energy = velocity * velocity / 2 + 15 * math.cos(theta)
    if energy < 15:
        if velocity != 0:
            return 2 if velocity > 0 else -2
        return 2 if math.sin(theta) > 0 else -2
    if energy > energy_cap:
        return -2 if velocity > 0 else 2
    return 0


def shipped_law(theta, velocity):
    if math.cos(theta) > 0.8 and abs(velocity) <= 4:
        s = theta + 0.3 * velocity
        return -2 if s > 0.05 else (2 if s < -0.05 else 0)
    return swing(theta, velocity, 17)


def second_law(theta, velocity):
    if math.cos(theta) > 0.85 and abs(velocity) <= 3:
        return -2 if 2 * theta + 0.5 * velocity > 0 else 2
    return swing(theta, velocity, 16.5)


def shipped_states():
    states = [(d, v) for d in (180, 135, -135, 90, -90, 45, -45) for v in (-7, -4, -1.5, 0, 1.5, 4, 7)]
    states += [(d, v) for d in (0, 8, -8, 16, -16, 25, -25) for v in (-3, -1, 0, 1, 3)]
    return states


def second_states():
    states = [(d, v) for d in range(-144, 181, 36) for v in (-7, -4, -1, 0, 1, 4, 7)]
    states += [(d, v) for d in (-30, -20, -12, -6, 0, 6, 12, 20, 30) for v in (-2.5, -1, 0, 1, 2.5)]
    unique = []
    for s in states:
        if s not in unique:
            unique.append(s)
    return unique


def rules(states, law, flip=False):
    lines = []
    for degrees, velocity in states:
        theta = math.radians(degrees)
        push = law(theta, velocity) * (-1 if flip else 1)
        lines.append(
            f"if cos_theta is {math.cos(theta) + 0.0:.3f} and sin_theta is {math.sin(theta) + 0.0:.3f} "
            f"and velocity is {velocity:g} then torque is {NAMES[push]}"
        )
    return lines


BASES = [
    (
        "pendulum.rules",
        "Pendulum-v1 (gym-pendulum): pump energy in along the velocity below the top, brake\n"
        "above E = 17, and near the top push against theta + 0.3 velocity.",
        shipped_states,
        shipped_law,
        False,
    ),
    (
        os.path.join("second", "pendulum.rules"),
        "Pendulum-v1 (gym-pendulum), a second base: pump along the velocity, brake above\n"
        "E = 16.5, and near the top push against 2 theta + 0.5 velocity.",
        second_states,
        second_law,
        False,
    ),
    (
        os.path.join("reversed", "pendulum.rules"),
        "Pendulum-v1 (gym-pendulum): the shipped base with every push reversed.",
        shipped_states,
        shipped_law,
        True,
    ),
]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "experts/gym"
    made = "Written by experiments/pendulum-experts.py; angles from upright, velocities in rad/s."
    for path, header, states, law, flip in BASES:
        write_base(os.path.join(out, path), header.split("\n") + [made], rules(states(), law, flip))


if __name__ == "__main__":
    main()
