#!/usr/bin/env python3
"""Writes the Pinocchio model of a URDF (fixed base, gravity (0, 0, -9.80665)) as a Pinocchio
text archive, for scripts/pinocchio_bench.cpp.

Usage: pinocchio_model.py ROBOT.urdf OUT.txt
"""

import sys

import numpy as np
import pinocchio as pin


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    model = pin.buildModelFromUrdf(sys.argv[1])
    model.gravity.linear = np.array([0.0, 0.0, -9.80665])
    model.saveToText(sys.argv[2])
    print(f"{sys.argv[1]}: nq {model.nq}, nv {model.nv} -> {sys.argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
