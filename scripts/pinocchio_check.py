#!/usr/bin/env python3
"""Cross-check of the crate's tree dynamics against Pinocchio on public robot models.

For each robot of the PyPI package `example-robot-data`, runs the example `urdf_dynamics`
(which loads the URDF with `excavator_dynamics::urdf::from_file` and prints A(q), c + g and q̈ at
seeded random states as JSON) and compares with Pinocchio on the same URDF at the same states:

* A(q)      against `pin.crba` (upper triangle, symmetrized),
* c + g     against `pin.nonLinearEffects`,
* q̈         against `pin.aba`,

as the relative error ‖Δ‖∞ / ‖ref‖∞ (max over the entries of each state, then over the states).
Both sides: fixed base (the root link fixed to the world; `buildModelFromUrdf(path)` without a
root joint), gravity (0, 0, -9.80665), `<mimic>` joints independent (Pinocchio's default
`mimic=False`). The coordinate order of the crate is depth first in document order; Pinocchio's
(`model.names[1:]`) is depth first with the children of each link taken in the order of their
joint names. The script reports for each robot whether the two are equal and compares the
quantities coordinate by coordinate through the joint names (the two sides must have the same
set of coordinates).

Usage: pinocchio_check.py [--exe PATH] [--samples N] [--seed S] [--robots a,b,...]

Exits 1 if any robot fails (a tolerance exceeded, other coordinates than Pinocchio's, the
example failing), 0 otherwise. docs/validation.md records the check; .ci/pinocchio.sh runs it.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

# name -> URDF path inside example-robot-data's `robots/` folder.
ROBOTS = {
    "ur5": "ur_description/urdf/ur5_robot.urdf",
    "panda": "panda_description/urdf/panda.urdf",
    "kinova": "kinova_description/robots/kinova.urdf",
    "solo12": "solo_description/robots/solo12.urdf",
    "double_pendulum_continuous": "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
    "talos_left_arm": "talos_data/robots/talos_left_arm.urdf",
    "baxter": "baxter_description/urdf/baxter.urdf",
    "icub_reduced": "icub_description/robots/icub_reduced.urdf",
    "talos_reduced": "talos_data/robots/talos_reduced.urdf",
    "centauro": "centauro_description/urdf/centauro.urdf",
}

TOL_A = 1e-10
TOL_NLE = 1e-10
TOL_QDD = 1e-8
GRAVITY = np.array([0.0, 0.0, -9.80665])
REPO = Path(__file__).resolve().parent.parent


def robots_dir() -> Path:
    dist = importlib.metadata.distribution("example-robot-data")
    d = Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))
    if not d.is_dir():
        raise SystemExit(f"example-robot-data {dist.version}: no robots folder at {d}")
    return d


def rel_err(ours: np.ndarray, ref: np.ndarray) -> float:
    scale = np.max(np.abs(ref))
    diff = np.max(np.abs(ours - ref))
    return float(diff / scale) if scale > 0 else float(diff)


def pinocchio_q(model: pin.Model, v_index: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Our q (one angle or length per coordinate, in our order) as Pinocchio's configuration
    (a continuous joint is the pair cos, sin); `v_index[k]` is coordinate k's Pinocchio index."""
    qv = np.zeros(model.nv)
    qv[v_index] = q
    qp = np.zeros(model.nq)
    for j in model.joints[1:]:
        iq, iv = j.idx_q, j.idx_v
        if j.nq == 1 and j.nv == 1:
            qp[iq] = qv[iv]
        elif j.nq == 2 and j.nv == 1:
            qp[iq], qp[iq + 1] = np.cos(qv[iv]), np.sin(qv[iv])
        else:
            raise ValueError(f"joint {j.shortname()} (nq {j.nq}, nv {j.nv}) not comparable")
    return qp


def check_robot(name: str, urdf: Path, exe: Path, samples: int, seed: int) -> dict:
    row = {"robot": name, "dof": "-", "order": "-", "A": float("nan"), "nle": float("nan"),
           "qdd": float("nan"), "cond": float("nan"), "mimic": 0, "ok": False, "note": ""}
    run = subprocess.run([str(exe), str(urdf), "--samples", str(samples), "--seed", str(seed)],
                         capture_output=True, text=True)
    if run.returncode != 0:
        row["note"] = f"example failed ({run.returncode}): {run.stderr.strip()[:200]}"
        return row
    try:
        ours = json.loads(run.stdout)
    except json.JSONDecodeError as e:
        row["note"] = f"the example printed no valid JSON: {e}"
        return row
    model = pin.buildModelFromUrdf(str(urdf))
    model.gravity.linear = GRAVITY
    data = model.createData()
    row["dof"] = ours["dof"]
    row["mimic"] = len(ours["mimics"])
    names = list(model.names[1:])
    if ours["dof"] != model.nv:
        row["note"] = f"dof {ours['dof']} but Pinocchio nv {model.nv}"
        return row
    if not np.allclose(ours["gravity"], GRAVITY, rtol=0, atol=0):
        row["note"] = f"gravity {ours['gravity']} is not {GRAVITY.tolist()}"
        return row
    if sorted(ours["names"]) != sorted(names):
        row["order"] = "DIFFERS"
        extra = sorted(set(ours["names"]) ^ set(names))
        row["note"] = f"different coordinates: {extra[:4]}"
        return row
    # Pinocchio numbers depth first too, but takes the children of a link in the order of their
    # joint names (urdfdom keeps the joints in a std::map), ours in document order: where the two
    # differ, compare coordinate by coordinate through the names.
    row["order"] = "same" if ours["names"] == names else "by name"
    v_index = np.array([model.joints[model.getJointId(n)].idx_v for n in ours["names"]])
    ea = en = eq = cond = 0.0
    for s in ours["samples"]:
        q, qd, tau = (np.array(s[k]) for k in ("q", "qd", "tau"))
        qp = pinocchio_q(model, v_index, q)
        vp, tp = np.zeros(model.nv), np.zeros(model.nv)
        vp[v_index], tp[v_index] = qd, tau
        a_ref = pin.crba(model, data, qp)
        a_ref = (np.triu(a_ref) + np.triu(a_ref, 1).T)[np.ix_(v_index, v_index)]
        nle_ref = pin.nonLinearEffects(model, data, qp, vp)[v_index]
        qdd_ref = pin.aba(model, data, qp, vp, tp)[v_index]
        cond = max(cond, float(np.linalg.cond(a_ref)))
        ea = max(ea, rel_err(np.array(s["A"]), a_ref))
        en = max(en, rel_err(np.array(s["nle"]), nle_ref))
        eq = max(eq, rel_err(np.array(s["qdd"]), qdd_ref))
    row.update(A=ea, nle=en, qdd=eq, cond=cond)
    row["ok"] = ea <= TOL_A and en <= TOL_NLE and eq <= TOL_QDD
    if not row["ok"]:
        row["note"] = "tolerance exceeded"
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", type=Path, default=REPO / "target/release/examples/urdf_dynamics")
    ap.add_argument("--samples", type=int, default=10)
    ap.add_argument("--seed", type=int, default=16)
    ap.add_argument("--robots", default=",".join(ROBOTS))
    args = ap.parse_args()
    if not args.exe.is_file():
        print(f"no example binary at {args.exe}: cargo build --release --example urdf_dynamics",
              file=sys.stderr)
        return 1
    base = robots_dir()
    chosen = [r for r in args.robots.split(",") if r]
    unknown = [r for r in chosen if r not in ROBOTS]
    if unknown:
        print(f"unknown robots {unknown}; known: {list(ROBOTS)}", file=sys.stderr)
        return 1
    erd = importlib.metadata.version("example-robot-data")
    print(f"Pinocchio {pin.__version__}, example-robot-data {erd}; {args.samples} states per "
          f"robot (seed {args.seed}); fixed base, gravity {GRAVITY.tolist()}")
    print(f"tolerances (max relative, ‖Δ‖∞/‖ref‖∞): A {TOL_A:g}, nle {TOL_NLE:g}, qdd {TOL_QDD:g}")
    rows = [check_robot(r, base / ROBOTS[r], args.exe, args.samples, args.seed) for r in chosen]
    head = f"{'robot':28s} {'dof':>4s} {'order':>7s} {'mimic':>5s} {'A':>9s} {'nle':>9s} {'qdd':>9s} {'cond(A)':>8s}  result"
    print(head)
    print("-" * len(head))
    for r in rows:
        print(f"{r['robot']:28s} {r['dof']:>4} {r['order']:>7s} {r['mimic']:>5d} {r['A']:9.2e} "
              f"{r['nle']:9.2e} {r['qdd']:9.2e} {r['cond']:8.1e}  {'ok' if r['ok'] else 'FAIL ' + r['note']}")
    same = [r["robot"] for r in rows if r["order"] == "same"]
    by_name = [r["robot"] for r in rows if r["order"] == "by name"]
    print(f"coordinate order (ours: depth first in document order): equal to Pinocchio's "
          f"model.names[1:] for {', '.join(same) or 'none'}")
    if by_name:
        print(f"  different for {', '.join(by_name)}: Pinocchio takes a link's children in the order"
              f" of their joint names (urdfdom's std::map); compared through the names")
    print("mimic joints: independent coordinates on both sides (Pinocchio mimic=False)")
    failed = [r["robot"] for r in rows if not r["ok"]]
    print(f"{len(rows) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
