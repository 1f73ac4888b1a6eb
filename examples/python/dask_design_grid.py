"""A design study beyond one machine: evaluate a large grid of grasp designs with Dask.

The grid is the product of a change of every joint position (rad), the grip (N) and the
object mass (kg) around the paper's Example 1 (Yamada et al. 2015, Table 2). It is cut
into partitions of rows; each Dask task calls ``graspstab.evaluate_batch`` on its
partition (all cores of the worker, no GIL held) and returns compact arrays, which the
client stacks: the smallest eigenvalue of H and the verdict of every design.

The ``Grasp`` travels to the workers by pickle (its grasp-file text), so the workers need
only the same ``graspstab`` wheel. Run as a script, this file's functions are pickled by
value; when you import it from your own code instead, ship it with
``client.upload_file("examples/python/dask_design_grid.py")``.

Run locally (a LocalCluster with one worker process per core)::

    python examples/python/dask_design_grid.py --positions 21 --grips 11 --masses 11

On a real cluster: install the wheel on every worker (``pip install graspstab-*.whl``
in the workers' image, or ``client.register_plugin(PipInstall(["graspstab"]))`` when
it is on an index), start ``dask scheduler`` and ``dask worker tcp://SCHEDULER:8786``
on the nodes, then::

    python examples/python/dask_design_grid.py --scheduler tcp://SCHEDULER:8786 \\
        --positions 101 --grips 51 --masses 51 --partition-rows 200000

Choose ``--partition-rows`` so that a task runs for a second or more (Rust evaluates
millions of grasps per second per node) and the result of one partition fits a worker's
memory comfortably (about 40 bytes per row are returned).
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any, Dict, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

import graspstab as gs

FloatArray = npt.NDArray[np.float64]


def paper_example_1(object_mass: float = 0.5, grip: float = 10.0) -> gs.Grasp:
    """Example 1 of Yamada 2015 (Table 2) in balance mode: two 3R fingers over the palm."""

    def finger(side: float) -> gs.Finger:
        s = 1.0 if side > 0 else -1.0
        first = math.pi / 4 if side > 0 else 3 * math.pi / 4
        link = dict(stiffness=1.0, mass=0.04, com=[0.015, 0.0])
        joints = [
            gs.Joint("revolute", first, **link),
            gs.Joint("revolute", s * math.pi / 4, offset=(0.03, 0.0), **link),
            gs.Joint("revolute", s * math.pi / 4, offset=(0.03, 0.0), **link),
        ]
        tip = gs.Tip(offset=(0.03, 0.0), contact_angle=s * math.pi / 4, radius=0.005)
        return gs.Finger(joints, tip, gs.Contact("rolling", 100.0), base=(side * 0.025, 0.0))

    return gs.Grasp([finger(1.0), finger(-1.0)], gravity=(0.0, -9.8), object=gs.Object(object_mass), grip=grip)


def design_grid(positions: int, grips: int, masses: int) -> Tuple[FloatArray, FloatArray, FloatArray]:
    """The axes of the grid: a joint-position change δq (rad, added to every joint of the
    right finger, the left one mirrored), grips (N) and object masses (kg)."""
    return (
        np.linspace(-0.1, 0.1, positions),
        np.linspace(2.0, 20.0, grips),
        np.linspace(0.0, 1.0, masses),
    )


def partition_inputs(
    grasp: gs.Grasp, axes: Tuple[FloatArray, FloatArray, FloatArray], start: int, stop: int
) -> Dict[str, FloatArray]:
    """The batch inputs of rows start..stop of the grid (row-major over dq, grip, mass)."""
    dq, grips, masses = axes
    rows = np.arange(start, stop)
    i, rest = np.divmod(rows, len(grips) * len(masses))
    j, k = np.divmod(rest, len(masses))
    base = grasp.joint_positions
    mirror = np.array([[1.0], [-1.0]])  # the left finger turns the other way
    q = base[None, :, :] + dq[i][:, None, None] * mirror[None, :, :]
    return {"joint_positions": q, "grip": grips[j], "object_mass": masses[k]}


def evaluate_partition(
    grasp: gs.Grasp, axes: Tuple[FloatArray, FloatArray, FloatArray], start: int, stop: int
) -> Dict[str, Any]:
    """One Dask task: evaluate rows start..stop and keep what the study needs."""
    r = gs.evaluate_batch(grasp, on_error="mask", **partition_inputs(grasp, axes, start, stop))
    return {
        "start": start,
        "min_eigenvalue": r.eigenvalues[:, 0].copy(),
        "stable": r.stable.copy(),
        "ok": r.ok.copy(),
    }


def run(
    client: Any, grasp: gs.Grasp, positions: int, grips: int, masses: int, partition_rows: int
) -> Dict[str, Any]:
    """Evaluates the whole grid on the cluster of `client`; arrays shaped like the grid."""
    axes = design_grid(positions, grips, masses)
    total = positions * grips * masses
    grasp_future = client.scatter(grasp, broadcast=True)
    axes_future = client.scatter(axes, broadcast=True)
    bounds = [(s, min(s + partition_rows, total)) for s in range(0, total, partition_rows)]
    futures = [client.submit(evaluate_partition, grasp_future, axes_future, a, b, pure=False) for a, b in bounds]
    parts: List[Dict[str, Any]] = sorted(client.gather(futures), key=lambda p: p["start"])
    shape = (positions, grips, masses)
    return {
        "axes": axes,
        "min_eigenvalue": np.concatenate([p["min_eigenvalue"] for p in parts]).reshape(shape),
        "stable": np.concatenate([p["stable"] for p in parts]).reshape(shape),
        "ok": np.concatenate([p["ok"] for p in parts]).reshape(shape),
        "partitions": len(bounds),
    }


def main(argv: Optional[List[str]] = None) -> None:
    from dask.distributed import Client, LocalCluster

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    p.add_argument("--grasp", help="a grasp file in balance mode (default: the paper's Example 1)")
    p.add_argument("--positions", type=int, default=21)
    p.add_argument("--grips", type=int, default=11)
    p.add_argument("--masses", type=int, default=11)
    p.add_argument("--partition-rows", type=int, default=50_000)
    args = p.parse_args(argv)
    grasp = gs.load(args.grasp) if args.grasp else paper_example_1()
    if grasp.forces_mode != "balance":
        raise SystemExit("the grid varies the grip: give a grasp file with forces.mode = \"balance\"")
    cluster = None if args.scheduler else LocalCluster(threads_per_worker=1)
    with Client(args.scheduler or cluster) as client:
        t = time.perf_counter()
        result = run(client, grasp, args.positions, args.grips, args.masses, args.partition_rows)
        dt = time.perf_counter() - t
    if cluster is not None:
        cluster.close()
    n = result["stable"].size
    print(f"{n} designs in {result['partitions']} partitions, {dt:.2f} s ({n / dt:,.0f} designs/s incl. scheduling)")
    print(f"stable: {int(result['stable'].sum())}, not evaluated: {int((~result['ok']).sum())}")
    dq, grips, masses = result["axes"]
    stable_mass = result["stable"].any(axis=(0, 1))
    heaviest = masses[stable_mass].max() if stable_mass.any() else float("nan")
    print(f"heaviest object held stably by some design: {heaviest:.3f} kg")


if __name__ == "__main__":
    main()
