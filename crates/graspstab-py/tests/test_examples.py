"""The scripts of examples/python. The Dask design grid and the Dask plan run on a small
LocalCluster of worker processes: the grasp (the planner) pickles to the workers and the
partitioned result equals one local batch (plan). The throughput script runs at a small
size."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

import graspstab as gs

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "python" / "dask_design_grid.py"


PLAN_EXAMPLE = EXAMPLE.parent / "dask_plan.py"


def load_example(path: Path = EXAMPLE) -> ModuleType:
    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[path.stem] = module
    spec.loader.exec_module(module)
    return module


def test_design_grid_on_a_local_cluster() -> None:
    distributed = pytest.importorskip("dask.distributed")
    example = load_example()
    grasp = example.paper_example_1()
    shape = (5, 4, 3)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            client.upload_file(str(EXAMPLE))  # the workers do not have the examples folder
            result = example.run(client, grasp, *shape, partition_rows=7)
    assert result["partitions"] == 9  # 60 rows in partitions of 7
    total = int(np.prod(shape))
    local = gs.evaluate_batch(grasp, **example.partition_inputs(grasp, result["axes"], 0, total))
    np.testing.assert_array_equal(result["min_eigenvalue"].ravel(), local.eigenvalues[:, 0])
    np.testing.assert_array_equal(result["stable"].ravel(), local.stable)
    assert result["ok"].all()
    # One design checked by hand: dq = axes[0][1], grip = axes[1][2], mass = axes[2][0].
    dq, grips, masses = result["axes"]
    g = grasp.copy()
    g.joint_positions = grasp.joint_positions + dq[1] * np.array([[1.0], [-1.0]])
    g.grip = float(grips[2])
    g.object_mass = float(masses[0])
    # The batch's SIMD lanes agree with a single evaluation within round-off: 1e-13 of the
    # largest eigenvalue (the contract of the batch; verdicts are the scalar path's).
    single = g.evaluate().eigenvalues
    assert abs(result["min_eigenvalue"][1, 2, 0] - single[0]) <= 1e-13 * np.max(np.abs(single))
    # Heavier objects are held less stiffly in rotation (Fig. 3 of the paper).
    assert np.all(np.diff(result["min_eigenvalue"], axis=2) < 0)


def test_batch_throughput_script_runs() -> None:
    spec = importlib.util.spec_from_file_location("batch_throughput", EXAMPLE.parent / "batch_throughput.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    for reuse in (False, True):
        times = module.measure(1000, 2, reuse=reuse)
        assert len(times) == 2 and all(wall > 0 and cpu >= 0 for wall, cpu in times)


def test_plan_on_a_local_cluster_equals_one_plan() -> None:
    distributed = pytest.importorskip("dask.distributed")
    example = load_example(PLAN_EXAMPLE)
    # Three ranges (the tip angles and the grip): the Kronecker sequence, 45 candidates.
    planner = example.make_planner(example.PLAN_FILE, 45, 2, 10, 5, (5.0, 15.0))
    assert planner.candidates == 45 and len(planner.keys) == 3
    assert example.chunks(45, 10) == [(0, 10), (10, 20), (20, 30), (30, 40), (40, 45)]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            result, n_chunks = example.run(client, planner, 10)
    assert n_chunks == 5
    local = gs.plan(example.PLAN_FILE, {"forces.grip": (5.0, 15.0)}, samples=45, top=2, refine=10, seed=5)
    assert result.to_json() == local.to_json()
    np.testing.assert_array_equal(result.margin, local.margin)
    np.testing.assert_array_equal(result.rejection, local.rejection)
    assert result.top[0].grasp.evaluate().margin == pytest.approx(result.top[0].metrics["margin"], rel=1e-12)


def test_dask_plan_script_prints_the_plan(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("dask.distributed")
    example = load_example(PLAN_EXAMPLE)
    example.main(["--samples", "25", "--chunk", "9", "--top", "1", "--refine", "5", "--check"])
    out = capsys.readouterr().out
    assert "25 candidates (grid) in 3 chunks" in out
    assert "#1: margin" in out and "equal to the single-process plan: True" in out
