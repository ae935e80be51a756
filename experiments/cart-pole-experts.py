#!/usr/bin/env python3
"""Write CartPole-v1's shipped expert base and its reversal (experts/gym/cart-pole.rules,
experts/gym/reversed/cart-pole.rules).

The base is a balancing law written out as rules at a lattice of states, as a user who knows
the cart-pole would write it: push toward where the pole is falling, with a little of the
cart's drift, by the sign of

    pole_angle + 0.5 pole_velocity + 0.05 cart_position + 0.1 cart_velocity

(as a law it balances for 500 steps from every CartPole-v1 start tried). The lattice has
cart_position -2.4, 0, 2.4 m; cart_velocity -2, 0, 2 m/s; pole_angle every 0.1 rad from -0.2
to 0.2; pole_velocity every rad/s from -2 to 2; states where the sum is 0 have no rule (222
rules). The reversed base is the same states with every push turned the other way.
experts/gym/second/cart-pole.rules is written by hand.

Usage: experiments/cart-pole-experts.py [OUT_DIR]   (default: experts/gym)
"""
import itertools
import os
import sys

from rules_file import write_base

POSITIONS = (-2.4, 0.0, 2.4)
VELOCITIES = (-2.0, 0.0, 2.0)
ANGLES = (-0.2, -0.1, 0.0, 0.1, 0.2)
POLE_VELOCITIES = (-2.0, -1.0, 0.0, 1.0, 2.0)


def law(x, x_dot, theta, theta_dot):
    """+1 to push right, -1 left, 0 where the law is indifferent."""
    s = theta + 0.5 * theta_dot + 0.05 * x + 0.1 * x_dot
    return 0 if abs(s) < 1e-9 else (1 if s > 0 else -1)


def rules(flip):
    lines = []
    for x, x_dot, theta, theta_dot in itertools.product(POSITIONS, VELOCITIES, ANGLES, POLE_VELOCITIES):
        push = law(x, x_dot, theta, theta_dot) * (-1 if flip else 1)
        if push == 0:
            continue
        lines.append(
            f"if cart_position is {x:g} and cart_velocity is {x_dot:g} and pole_angle is {theta:g} "
            f"and pole_velocity is {theta_dot:g} then push is {'RIGHT' if push > 0 else 'LEFT'}"
        )
    return lines


BASES = [
    (
        "cart-pole.rules",
        "CartPole-v1 (gym-cart-pole): push by the sign of pole_angle + 0.5 pole_velocity\n"
        "+ 0.05 cart_position + 0.1 cart_velocity, at 222 states.",
        False,
    ),
    (
        os.path.join("reversed", "cart-pole.rules"),
        "CartPole-v1 (gym-cart-pole): the shipped base with every push reversed.",
        True,
    ),
]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "experts/gym"
    made = "Written by experiments/cart-pole-experts.py; metres, m/s, radians and rad/s."
    for path, header, flip in BASES:
        write_base(os.path.join(out, path), header.split("\n") + [made], rules(flip))


if __name__ == "__main__":
    main()
