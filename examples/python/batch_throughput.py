"""Batch throughput from Python: graspstab.evaluate_batch of N Example-1 grasps with varied
joint positions, object masses and link masses (forces re-balanced per grasp).

    python examples/python/batch_throughput.py            # N = 10**6, best of 3
    python examples/python/batch_throughput.py --n 100000 --repeat 5

Compare with the same batch in Rust (graspstab_core::batch::evaluate_batch, the batch
bench in benches/). Set RAYON_NUM_THREADS to fix the number of threads.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import List, Optional

import numpy as np

import graspstab as gs

EXAMPLE = Path(__file__).resolve().parents[1] / "yamada-example-1.toml"


def measure(n: int, repeat: int, seed: int = 1) -> List[float]:
    """Wall times (s) of `repeat` batches of `n` grasps."""
    g = gs.load(EXAMPLE)
    rng = np.random.default_rng(seed)
    q = g.joint_positions + rng.uniform(-0.05, 0.05, size=(n, *g.joint_positions.shape))
    m = rng.uniform(0.0, 1.0, n)
    ml = rng.uniform(0.0, 0.08, size=(n, *g.joint_positions.shape))
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        r = gs.evaluate_batch(g, joint_positions=q, object_mass=m, link_masses=ml, on_error="mask")
        times.append(time.perf_counter() - t)
        assert len(r) == n
    return times


def main(argv: Optional[List[str]] = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--n", type=int, default=1_000_000)
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args(argv)
    times = measure(args.n, args.repeat)
    best = min(times)
    print(f"evaluate_batch, N = {args.n}: best {best:.3f} s = {args.n / best:,.0f} grasps/s (runs: {', '.join(f'{t:.3f}' for t in times)})")


if __name__ == "__main__":
    main()
