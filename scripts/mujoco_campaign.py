#!/usr/bin/env python3
"""The longer MuJoCo campaign (docs/mujoco.md): for every example that can be exported,
the static stiffness measured in MuJoCo against H at several contact stiffnesses, and
the pushed-grasp verdict against the analysis's. Needs graspstab and mujoco installed.

    python scripts/mujoco_campaign.py [examples/*.toml] [--stiffness 1e7 2e7 4e7]
"""

from __future__ import annotations

import argparse
import glob
import time
from pathlib import Path

import numpy as np

import graspstab as gs
from graspstab._simulate import object_size

REPO = Path(__file__).resolve().parents[1]


def stabilisers(h: np.ndarray, length: float) -> list:
    """One spring per unstable scaled eigenvector w: 2|lambda| + 1e-3 lambda_max along w in
    (x, y, L zeta), written as (k, u) in (x, y, zeta) with u = diag(1, 1, L) w."""
    d = np.diag([1.0, 1.0, 1.0 / length])
    lam, vec = np.linalg.eigh(d @ h @ d)
    out = []
    for j in np.flatnonzero(lam <= 0.0):
        u = vec[:, j] * np.array([1.0, 1.0, length])
        out.append(((2.0 * abs(lam[j]) + 1e-3 * lam[-1]) * float(u @ u), u))
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("files", nargs="*")
    p.add_argument("--stiffness", nargs="+", type=float, default=[1e7, 2e7, 4e7])
    args = p.parse_args()
    files = args.files or sorted(glob.glob(str(REPO / "examples" / "*.toml")))
    for path in files:
        try:
            g = gs.load(path)
            g.to_mjcf()
        except gs.GraspError as e:
            print(f"{Path(path).name}: not exported: {e}")
            continue
        a = g.evaluate()
        h = np.asarray(a.stiffness)
        length = object_size(g)
        d = np.diag([1.0, 1.0, 1.0 / length])
        norm = np.abs(d @ h @ d).max()
        t = time.time()
        r = gs.measure_stiffness(g, contact_stiffness=args.stiffness,
                                 stabiliser=stabilisers(h, length) or None)
        per_k = [np.abs(d @ (x - h) @ d).max() / norm for x in r.by_contact_stiffness]
        rigid = np.abs(d @ (r.stiffness - h) @ d).max() / norm
        sim = gs.simulate(g, push=(1e-3 * norm * length, 0.0, 1e-3 * norm * length**2),
                          seconds=2.0)
        print(
            f"{Path(path).name}: stable {a.stable}, returned {sim.returned}; "
            + ", ".join(f"K={k:.0e}: {e:.1e}" for k, e in zip(args.stiffness, per_k))
            + f", rigid {rigid:.1e}; penetration {r.penetration:.1e} m; {time.time() - t:.0f} s",
            flush=True,
        )


if __name__ == "__main__":
    main()
