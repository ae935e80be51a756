#!/usr/bin/env python3
"""Write an Acrobot-v1 controller as expert rules: torque along the second joint's velocity
(the law of experts/gym/acrobot.rules), at a lattice of states rather than at the hanging
state alone (docs/results.md, "An Acrobot controller as advice").

  fine (the default, 192 rules): the first link every 90 degrees, the second every 90,
      velocity1 -3, 0 and 3, velocity2 -4, -1, 1 and 4;
  coarse (128 rules): the first link every 45 degrees, the second every 90, velocity1 0,
      velocity2 -4, -1, 1 and 4;
  --reversed: every torque the other way.

Usage: experiments/acrobot-controller.py OUT.rules [fine|coarse] [--reversed]
"""
import math
import os
import sys

LATTICES = {
    "fine": ((180, 90, -90, 0), (0, 90, -90, 180), (-3, 0, 3), (-4, -1, 1, 4)),
    "coarse": ((180, 135, -135, 90, -90, 45, -45, 0), (0, 90, -90, 180), (0,), (-4, -1, 1, 4)),
}


def main():
    args = [a for a in sys.argv[1:] if a != "--reversed"]
    if not args:
        sys.exit(__doc__)
    out, lattice = args[0], args[1] if len(args) > 1 else "fine"
    reversed_ = "--reversed" in sys.argv
    first, second, velocities1, velocities2 = LATTICES[lattice]
    lines = [f"# Acrobot-v1 (gym-acrobot): torque along velocity2{' reversed' if reversed_ else ''}, "
             f"the {lattice} lattice of experiments/acrobot-controller.py."]
    for a in first:
        for b in second:
            for v1 in velocities1:
                for v2 in velocities2:
                    along = (v2 > 0) != reversed_
                    ra, rb = math.radians(a), math.radians(b)
                    lines.append(
                        f"if cos_theta1 is {math.cos(ra) + 0.0:.3f} and sin_theta1 is {math.sin(ra) + 0.0:.3f} "
                        f"and cos_theta2 is {math.cos(rb) + 0.0:.3f} and sin_theta2 is {math.sin(rb) + 0.0:.3f} "
                        f"and velocity1 is {v1:g} and velocity2 is {v2:g} then torque is {'RIGHT' if along else 'LEFT'}"
                    )
    with open(out + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(out + ".tmp", out)


if __name__ == "__main__":
    main()
