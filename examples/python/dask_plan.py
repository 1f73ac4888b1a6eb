"""A grasp plan beyond one machine: the candidates of `graspstab plan` evaluated by Dask.

A plan's candidates (a grid or a seeded Kronecker sequence over the ranges of a plan
file) depend only on their index, so the index range 0..N can be cut into chunks that
run anywhere: each Dask task is ``Planner.sample(start, stop)`` (all cores of the
worker, no GIL held) and returns the chunk's landscape (a ``PlanSamples``: parameter
values, rejection codes, margins); the client's ``Planner.finish(parts)`` puts the
chunks together, ranks the stable candidates and refines the best. The result is the
same as ``graspstab.plan`` with the same arguments on one machine (and as the JSON of
``graspstab plan``), whatever the chunks.

The ``Planner`` travels to the workers by pickle (the plan file's text, the ranges and
the options; checked again on the worker), so the workers need only the same
``graspstab`` wheel, not the file.

Run locally (a LocalCluster with one worker process per core)::

    python examples/python/dask_plan.py --samples 20000 --chunk 2000

A bigger search, three ranges (the Kronecker sequence), on a real cluster (see
dask_design_grid.py for starting the scheduler and the workers)::

    python examples/python/dask_plan.py --scheduler tcp://SCHEDULER:8786 \\
        --samples 2000000 --chunk 20000 --grip 2 20

Choose ``--chunk`` so that a task runs for a second or more (a candidate takes tens of
microseconds); the client holds the whole landscape, about 50 bytes per candidate.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import graspstab as gs

PLAN_FILE = Path(__file__).resolve().parents[1] / "plan" / "yamada-example-1-plan.toml"


def chunks(candidates: int, size: int) -> List[Tuple[int, int]]:
    """The index ranges start..stop of `size` candidates (the last one shorter)."""
    if size < 1:
        raise ValueError(f"the chunk size must be >= 1, not {size}")
    return [(start, min(start + size, candidates)) for start in range(0, candidates, size)]


def run(client: Any, planner: gs.Planner, chunk: int) -> Tuple[gs.PlanResult, int]:
    """The plan of `planner` on the cluster of `client`, in chunks of `chunk` candidates:
    the finished result (equal to ``planner.run()``) and the number of chunks."""
    bounds = chunks(planner.candidates, chunk)
    planner_future = client.scatter(planner, broadcast=True)
    # Each task is Planner.sample(planner, start, stop), a method of the wheel: the
    # workers need no code of this file.
    futures = [client.submit(gs.Planner.sample, planner_future, a, b, pure=False) for a, b in bounds]
    parts: List[gs.PlanSamples] = client.gather(futures)
    return planner.finish(parts), len(bounds)


def make_planner(
    path: Path, samples: int, top: int, refine: int, seed: int, grip: Optional[Sequence[float]]
) -> gs.Planner:
    """The planner of a plan file, with an optional grip range (N) added to its ranges."""
    ranges: Dict[str, Any] = {"forces.grip": tuple(grip)} if grip else {}
    return gs.Planner(path, ranges, samples=samples, top=top, refine=refine, seed=seed)


def main(argv: Optional[List[str]] = None) -> None:
    from dask.distributed import Client, LocalCluster

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    p.add_argument("--file", type=Path, default=PLAN_FILE, help="a plan file (a grasp file with ranges)")
    p.add_argument("--samples", type=int, default=4096, help="the most candidates, as graspstab plan --samples")
    p.add_argument("--chunk", type=int, default=1024, help="candidates per Dask task")
    p.add_argument("--top", type=int, default=5)
    p.add_argument("--refine", type=int, default=1000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--grip", type=float, nargs=2, metavar=("LOW", "HIGH"), help="search the grip too (N)")
    p.add_argument("--check", action="store_true", help="also run the plan in this process and compare")
    args = p.parse_args(argv)
    planner = make_planner(args.file, args.samples, args.top, args.refine, args.seed, args.grip)
    cluster = None if args.scheduler else LocalCluster(threads_per_worker=1)
    with Client(args.scheduler or cluster) as client:
        t = time.perf_counter()
        result, n_chunks = run(client, planner, args.chunk)
        dt = time.perf_counter() - t
    if cluster is not None:
        cluster.close()
    n = result.candidates
    print(f"{n} candidates ({result.sampling['kind']}) in {n_chunks} chunks, {dt:.2f} s ({n / dt:,.0f} candidates/s incl. scheduling)")
    print(f"stable: {result.accepted}; rejected: " + ", ".join(f"{k} {v}" for k, v in result.counts.items() if v))
    for best in result.top:
        values = ", ".join(f"{k} = {v:.6g}" for k, v in best.values.items() if k in result.keys)
        m = best.metrics
        print(f"#{best.rank}: margin {m['margin']:.6g} N/m, epsilon {m['epsilon']:.6g} N at {values}")
    if args.check:
        same = planner.run().to_json() == result.to_json()
        print("equal to the single-process plan:", same)
        if not same:
            raise SystemExit(1)


if __name__ == "__main__":
    main()
