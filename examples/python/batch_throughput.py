"""Batch throughput from Python: graspstab.evaluate_batch of N Example-1 grasps with varied
joint positions, object masses and link masses (forces re-balanced per grasp).

    python examples/python/batch_throughput.py            # N = 10**6, best of 3
    python examples/python/batch_throughput.py --n 100000 --repeat 5
    python examples/python/batch_throughput.py --out      # each batch into the last one's arrays

Compare with the same batch in Rust (graspstab_core::batch::evaluate_batch, the batch
bench in benches/). Set RAYON_NUM_THREADS to fix the number of threads.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import List, Optional, Tuple

import numpy as np

import graspstab as gs

EXAMPLE = Path(__file__).resolve().parents[1] / "yamada-example-1.toml"


def measure(n: int, repeat: int, reuse: bool = False, seed: int = 1) -> List[Tuple[float, float]]:
    """(wall, process CPU) times (s) of `repeat` batches of `n` grasps; with `reuse`, each
    batch after the first writes into the arrays of the one before (`out=`)."""
    g = gs.load(EXAMPLE)
    rng = np.random.default_rng(seed)
    q = g.joint_positions + rng.uniform(-0.05, 0.05, size=(n, *g.joint_positions.shape))
    m = rng.uniform(0.0, 1.0, n)
    ml = rng.uniform(0.0, 0.08, size=(n, *g.joint_positions.shape))
    times = []
    last: Optional[gs.BatchResult] = None
    # With reuse, one batch first: the arrays it allocates are what the timed ones reuse.
    if reuse:
        last = gs.evaluate_batch(g, joint_positions=q, object_mass=m, link_masses=ml, on_error="mask")
    for _ in range(repeat):
        wall, cpu = time.perf_counter(), time.process_time()
        r = gs.evaluate_batch(g, joint_positions=q, object_mass=m, link_masses=ml, on_error="mask", out=last)
        times.append((time.perf_counter() - wall, time.process_time() - cpu))
        assert len(r) == n
        if reuse:
            last = r
        del r
    return times


def main(argv: Optional[List[str]] = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--n", type=int, default=1_000_000)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--out", action="store_true", help="write each batch into the arrays of the one before (out=)")
    args = p.parse_args(argv)
    times = measure(args.n, args.repeat, reuse=args.out)
    best = min(w for w, _ in times)
    cpu = sorted(c for _, c in times)[len(times) // 2]
    runs = ", ".join(f"{w:.3f}" for w, _ in times)
    print(f"evaluate_batch{' (out=)' if args.out else ''}, N = {args.n}: best {best:.3f} s wall = {args.n / best:,.0f} grasps/s, median {cpu:.3f} s CPU (runs: {runs})")


if __name__ == "__main__":
    main()
