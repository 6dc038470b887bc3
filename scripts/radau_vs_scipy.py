#!/usr/bin/env python3
"""scipy's Radau on the stiff problems of tests/ode/radau5.rs: work counters and end states.

The independent reference for the counts of `ode::Radau5` (docs/validation.md, "Radau5 against
scipy"). Same problems, same rtol/atol, same analytic Jacobians (the `jeval` of the IVP Test Set
files vdpol.f, rober.f, hires.f), scipy's own initial step. scipy's `nfev` does not count the
evaluations of a finite-difference Jacobian (none here: the Jacobians are analytic) and its `nlu`
counts the real and the complex factorization separately (two per Radau5 LU).

    python3 -m venv target/scipy-venv && target/scipy-venv/bin/pip install scipy
    target/scipy-venv/bin/python scripts/radau_vs_scipy.py
"""
import numpy as np
import scipy
from scipy.integrate import solve_ivp

EPS_VDP = 1e-6


def vdpol(t, y):
    return [y[1], ((1 - y[0] ** 2) * y[1] - y[0]) / EPS_VDP]


def vdpol_jac(t, y):
    return [[0.0, 1.0], [(-2 * y[0] * y[1] - 1) / EPS_VDP, (1 - y[0] ** 2) / EPS_VDP]]


def rober(t, y):
    f1 = -0.04 * y[0] + 1e4 * y[1] * y[2]
    f3 = 3e7 * y[1] ** 2
    return [f1, -f1 - f3, f3]


def rober_jac(t, y):
    return [[-0.04, 1e4 * y[2], 1e4 * y[1]],
            [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
            [0.0, 6e7 * y[1], 0.0]]


def hires(t, y):
    f7 = 280.0 * y[5] * y[7] - 1.81 * y[6]
    return [-1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007,
            1.71 * y[0] - 8.75 * y[1],
            -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4],
            8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3],
            -1.745 * y[4] + 0.43 * (y[5] + y[6]),
            -280.0 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6],
            f7, -f7]


def hires_jac(t, y):
    J = np.zeros((8, 8))
    entries = {(1, 1): -1.71, (1, 2): 0.43, (1, 3): 8.32, (2, 1): 1.71, (2, 2): -8.75,
               (3, 3): -10.03, (3, 4): 0.43, (3, 5): 0.035, (4, 2): 8.32, (4, 3): 1.71,
               (4, 4): -1.12, (5, 5): -1.745, (5, 6): 0.43, (5, 7): 0.43, (6, 4): 0.69,
               (6, 5): 1.71, (6, 6): -280 * y[7] - 0.43, (6, 7): 0.69, (6, 8): -280 * y[5],
               (7, 6): 280 * y[7], (7, 7): -1.81, (7, 8): 280 * y[5], (8, 6): -280 * y[7],
               (8, 7): 1.81, (8, 8): -280 * y[5]}
    for (i, j), v in entries.items():
        J[i - 1, j - 1] = v
    return J


# name, f, jac, y0, t_end, reference (IVP Test Set solut), atol as a multiple of rtol
PROBLEMS = [
    ("vdpol", vdpol, vdpol_jac, [2.0, 0.0], 2.0,
     [0.1706167732170483e1, -0.8928097010247975], 1.0),
    ("rober", rober, rober_jac, [1.0, 0.0, 0.0], 1e11,
     [0.2083340149701255e-7, 0.8333360770334713e-13, 0.9999999791665050], 1e-6),
    ("hires", hires, hires_jac, [1.0, 0, 0, 0, 0, 0, 0, 0.0057], 321.8122,
     [0.7371312573325668e-3, 0.1442485726316185e-3, 0.5888729740967575e-4,
      0.1175651343283149e-2, 0.2386356198831331e-2, 0.6238968252742796e-2,
      0.2849998395185769e-2, 0.2850001604814231e-2], 1e-2),
]


def main():
    print(f"scipy {scipy.__version__}, numpy {np.__version__}")
    print("problem rtol atol accepted nfev njev nlu(pairs) max_rel_err end_state")
    for name, f, jac, y0, t_end, ref, atol_factor in PROBLEMS:
        for rtol in (1e-4, 1e-6, 1e-8):
            atol = rtol * atol_factor
            sol = solve_ivp(f, (0.0, t_end), y0, method="Radau", rtol=rtol, atol=atol, jac=jac)
            assert sol.success, sol.message
            y = sol.y[:, -1]
            err = np.max(np.abs(y - ref) / np.abs(ref))
            print(f"{name} {rtol:.0e} {atol:.0e} {len(sol.t) - 1} {sol.nfev} {sol.njev} "
                  f"{sol.nlu // 2} {err:.2e} {' '.join(f'{v:.16e}' for v in y)}")


if __name__ == "__main__":
    main()
