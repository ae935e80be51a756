#!/usr/bin/env python3
"""Write an Acrobot-v1 controller as expert rules, at a lattice of states rather than at the
hanging state alone (docs/results.md, "An Acrobot controller as advice").

Two control laws:
  velocity2: torque along the second joint's velocity;
  mixed: torque along velocity2 - 0.5 velocity1.
Lattices:
  fine (the default, 192 rules, velocity2): the first link every 90 degrees, the second every
      90, velocity1 -3, 0 and 3, velocity2 -4, -1, 1 and 4;
  coarse (128 rules, velocity2): the first link every 45 degrees, the second every 90,
      velocity1 0, velocity2 -4, -1, 1 and 4;
  second (256 rules, mixed): both links every 90 degrees, velocity1 -3, -1, 1 and 3,
      velocity2 -4, -1, 1 and 4.
--reversed: every torque the other way.

--experts DIR writes the bases hfriq ships: DIR/acrobot.rules (fine), DIR/second/acrobot.rules
(second) and DIR/reversed/acrobot.rules (fine, reversed).

Usage: experiments/acrobot-controller.py OUT.rules [fine|coarse|second] [--reversed]
       experiments/acrobot-controller.py --experts DIR
"""
import math
import os
import sys

from rules_file import write_atomically

LAWS = {
    "velocity2": ("torque along velocity2", lambda v1, v2: v2 > 0),
    "mixed": ("torque along velocity2 - 0.5 velocity1", lambda v1, v2: v2 - 0.5 * v1 > 0),
}
LATTICES = {
    "fine": ("velocity2", (180, 90, -90, 0), (0, 90, -90, 180), (-3, 0, 3), (-4, -1, 1, 4)),
    "coarse": ("velocity2", (180, 135, -135, 90, -90, 45, -45, 0), (0, 90, -90, 180), (0,), (-4, -1, 1, 4)),
    "second": ("mixed", (180, 90, -90, 0), (0, 90, -90, 180), (-3, -1, 1, 3), (-4, -1, 1, 4)),
}


def rules(lattice, reversed_):
    law, first, second, velocities1, velocities2 = LATTICES[lattice]
    about, along = LAWS[law]
    lines = [
        f"# Acrobot-v1 (gym-acrobot): {about}{', reversed' if reversed_ else ''}.",
        f"# Written by experiments/acrobot-controller.py ({lattice} lattice): each link at the cos and sin"
        " of its angle from hanging, velocities in rad/s.",
    ]
    for a in first:
        for b in second:
            for v1 in velocities1:
                for v2 in velocities2:
                    right = along(v1, v2) != reversed_
                    ra, rb = math.radians(a), math.radians(b)
                    lines.append(
                        f"if cos_theta1 is {math.cos(ra) + 0.0:.3f} and sin_theta1 is {math.sin(ra) + 0.0:.3f} "
                        f"and cos_theta2 is {math.cos(rb) + 0.0:.3f} and sin_theta2 is {math.sin(rb) + 0.0:.3f} "
                        f"and velocity1 is {v1:g} and velocity2 is {v2:g} then torque is {'RIGHT' if right else 'LEFT'}"
                    )
    return "\n".join(lines) + "\n"


def main():
    args = [a for a in sys.argv[1:] if a != "--reversed"]
    experts = bool(args) and args[0] == "--experts"
    if not args or experts and len(args) != 2 or not experts and (len(args) > 2 or args[1:] and args[1] not in LATTICES):
        sys.exit(__doc__)
    if experts:
        out = args[1]
        write_atomically(os.path.join(out, "acrobot.rules"), rules("fine", False))
        write_atomically(os.path.join(out, "second", "acrobot.rules"), rules("second", False))
        write_atomically(os.path.join(out, "reversed", "acrobot.rules"), rules("fine", True))
        return
    write_atomically(args[0], rules(args[1] if len(args) > 1 else "fine", "--reversed" in sys.argv))


if __name__ == "__main__":
    main()
