"""evaluate_batch and sweep: equal to a Python loop over evaluate, shapes, errors, GIL."""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import List

import numpy as np
import pytest

import graspstab as gs
from conftest import REPO


def flags_of(a: gs.Analysis) -> int:
    """The `reason_flags` value of an analysis: bit i for each reason with code REASONS[i]."""
    return sum(1 << gs.REASONS.index(code) for code in {r["code"] for r in a.reasons})


def loop_reference(g: gs.Grasp, q: np.ndarray, m: np.ndarray, grip: np.ndarray, ml: np.ndarray) -> list:
    out = []
    for i in range(len(m)):
        h = g.copy()
        h.joint_positions = q[i]
        h.object_mass = float(m[i])
        h.grip = float(grip[i])
        h.link_masses = ml[i]
        out.append(h.evaluate())
    return out


def test_batch_equals_loop(balanced: gs.Grasp) -> None:
    rng = np.random.default_rng(7)
    n = 40
    q = balanced.joint_positions + rng.uniform(-0.05, 0.05, size=(n, 2, 3))
    m = rng.uniform(0.0, 1.0, size=n)
    grip = rng.uniform(5.0, 15.0, size=n)
    ml = rng.uniform(0.0, 0.08, size=(n, 2, 3))
    r = gs.evaluate_batch(balanced, joint_positions=q, object_mass=m, grip=grip, link_masses=ml)
    assert len(r) == n
    assert r.stiffness.shape == (n, 3, 3) and r.eigenvectors.shape == (n, 3, 3)
    assert r.wrench.shape == (n, 3) and r.eigenvalues.shape == (n, 3)
    assert r.joint_torques.shape == (n, 2, 3) and r.condition_min_eigenvalue.shape == (n, 2)
    assert r.forces.shape == (n, 2, 2)
    assert r.stable.dtype == np.bool_
    assert r.ok.all() and r.errors == []
    # The batch evaluates four grasps per SIMD instruction (another order of the same
    # operations, another sin/cos): equal within 1e-13 of the largest entry of each
    # quantity, G within round-off of the forces that cancel in it.
    def close(x, y, atol=None):
        y = np.asarray(y)
        np.testing.assert_allclose(x, y, rtol=0, atol=atol if atol is not None else 1e-13 * np.abs(y).max())

    for i, a in enumerate(loop_reference(balanced, q, m, grip, ml)):
        close(r.stiffness[i], a.stiffness)
        close(r.wrench[i], a.wrench, atol=1e-12)
        close(r.eigenvalues[i], a.eigenvalues)
        close(r.eigenvectors[i], a.eigenvectors, atol=1e-9)
        assert r.stable[i] == a.stable
        assert r.equilibrium[i] == a.equilibrium and r.reason_flags[i] == flags_of(a)
        for k, f in enumerate(a.fingers):
            close(r.joint_torques[i, k], f.joint_torques)
            assert r.condition_min_eigenvalue[i, k] == pytest.approx(f.stability_condition_eigenvalues.min(), rel=1e-11)
            close(r.forces[i, k], f.force)  # re-balanced per row


def test_batch_one_mass_for_all_links_and_explicit_forces(example1_file: Path) -> None:
    g = gs.load(example1_file)
    ml = np.array([0.0, 0.02, 0.08])
    forces = np.array([g.forces * s for s in (1.0, 1.1, 1.2)])
    r = gs.evaluate_batch(g, link_masses=ml, forces=forces)
    for i in range(3):
        h = g.copy()
        h.set("finger[*].joint[*].mass", float(ml[i]))
        h.forces = forces[i]
        a = h.evaluate()
        np.testing.assert_array_equal(r.stiffness[i], a.stiffness)
        np.testing.assert_array_equal(r.forces[i], forces[i])  # explicit forces as given
        assert r.equilibrium[i] == a.equilibrium and r.reason_flags[i] == flags_of(a)
    with pytest.raises(gs.GraspError) as e:
        gs.evaluate_batch(g, grip=[1.0, 2.0])
    assert e.value.key == "forces.grip"


def test_batch_in_structural_terms(balanced: gs.Grasp) -> None:
    r = gs.evaluate_batch(balanced, object_mass=[0.1, 0.2], terms="structural")
    h = balanced.copy()
    h.object_mass = 0.2
    want = h.evaluate(terms="structural").stiffness
    np.testing.assert_allclose(r.stiffness[1], want, rtol=0, atol=1e-13 * np.abs(want).max())


def test_batch_row_errors(balanced: gs.Grasp) -> None:
    m = np.array([0.5, -1.0, 0.2, np.nan])
    with pytest.raises(gs.GraspError) as e:
        gs.evaluate_batch(balanced, object_mass=m)
    assert e.value.key == "object.mass" and e.value.reason.startswith("row 1: ")
    r = gs.evaluate_batch(balanced, object_mass=m, on_error="mask")
    assert r.ok.tolist() == [True, False, True, False]
    assert [row for row, _, _ in r.errors] == [1, 3]
    assert all(key == "object.mass" for _, key, _ in r.errors)
    assert np.isnan(r.stiffness[1]).all() and not r.stable[1]
    assert not r.equilibrium[1] and r.reason_flags[1] == 0  # a failed row gives no reason
    assert np.isfinite(r.stiffness[[0, 2]]).all()


def test_batch_shape_and_dtype_errors(balanced: gs.Grasp) -> None:
    with pytest.raises(ValueError, match=r"joint_positions: expected shape \(5, 2, 3\) = \(N, fingers, joints\), got \[5, 3\]"):
        gs.evaluate_batch(balanced, joint_positions=np.zeros((5, 3)))
    with pytest.raises(ValueError, match=r"grip: expected shape \(5,\)"):
        gs.evaluate_batch(balanced, object_mass=np.ones(5), grip=np.ones(4))
    with pytest.raises(TypeError, match="dtype"):
        gs.evaluate_batch(balanced, object_mass=np.array(["a", "b"]))
    with pytest.raises(TypeError, match="expected a float64 array"):
        gs.evaluate_batch(balanced, object_mass="0.5")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="give at least one"):
        gs.evaluate_batch(balanced)
    with pytest.raises(ValueError, match="on_error must be one of"):
        gs.evaluate_batch(balanced, object_mass=[0.1], on_error="ignore")  # type: ignore[arg-type]
    # Integer and float32 arrays and lists are converted; non-contiguous views work.
    q = np.repeat(balanced.joint_positions[None], 4, axis=0)
    a = gs.evaluate_batch(balanced, object_mass=[0, 1, 0, 1], joint_positions=q[:, :, :])
    b = gs.evaluate_batch(balanced, object_mass=np.array([0, 1, 0, 1], dtype=np.int32), joint_positions=np.asfortranarray(q))
    np.testing.assert_array_equal(a.stiffness, b.stiffness)
    c = gs.evaluate_batch(balanced, object_mass=np.array([0.0, 9.0, 1.0, 9.0, 0.0, 9.0, 1.0, 9.0])[::2])
    np.testing.assert_array_equal(a.stiffness, c.stiffness)


def test_sweep_equals_set_and_evaluate(balanced: gs.Grasp) -> None:
    values = np.linspace(0.0, 1.0, 11)
    r = gs.sweep(balanced, "object.mass", values)
    assert r.key == "object.mass"
    np.testing.assert_array_equal(r.parameter, values)
    for i, v in enumerate(values):
        h = balanced.copy()
        h.set("object.mass", float(v))
        a = h.evaluate()
        np.testing.assert_array_equal(r.eigenvalues[i], a.eigenvalues)
        np.testing.assert_array_equal(r.joint_torques[i], np.array([f.joint_torques for f in a.fingers]))
        np.testing.assert_array_equal(r.forces[i], np.array([f.force for f in a.fingers]))
        assert r.equilibrium[i] == a.equilibrium and r.reason_flags[i] == flags_of(a)
    # The paper's Fig. 3 trend: the rotational eigenvalue falls with the object mass.
    assert np.all(np.diff(r.eigenvalues[:, 0]) < 0)
    d = r.to_dict()
    assert set(d) >= {"stiffness", "eigenvalues", "parameter"}
    assert "rows=11" in repr(r)


def test_sweep_wildcards_and_errors(balanced: gs.Grasp) -> None:
    r = gs.sweep(balanced, "finger[*].joint[*].mass", [0.0, 0.04])
    h = balanced.copy()
    h.link_masses = np.full((2, 3), 0.04)
    np.testing.assert_array_equal(r.stiffness[1], h.evaluate().stiffness)
    with pytest.raises(gs.GraspError, match="did you mean"):
        gs.sweep(balanced, "object.mas", [1.0])
    r = gs.sweep(balanced, "object.mass", [0.1, -0.1], on_error="mask")
    assert r.ok.tolist() == [True, False] and r.errors[0][1] == "object.mass"


def test_batch_releases_the_gil() -> None:
    """A Python thread makes progress in the middle of a batch that lasts at least 0.2 s.

    The batch is sized first (doubling until one run takes >= 0.25 s); while it runs, a
    thread records a timestamp every millisecond. Held, the GIL would stop that thread
    for the whole batch: no timestamp could fall in its middle fifth (>= 40 ms)."""
    g = gs.load(REPO / "examples" / "four-joint-redundant.toml")  # the n-joint path: slower rows
    n = 2000
    for _ in range(12):
        masses = np.linspace(0.0, 0.2, n)
        start = time.perf_counter()
        gs.evaluate_batch(g, object_mass=masses)
        if time.perf_counter() - start >= 0.25:
            break
        n *= 2
    ticks: List[float] = []
    done = threading.Event()

    def tick() -> None:
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    for attempt in range(3):
        ticks.clear()
        done.clear()
        t = threading.Thread(target=tick)
        t.start()
        time.sleep(0.01)  # the thread is running before the batch starts
        start = time.perf_counter()
        gs.evaluate_batch(g, object_mass=masses)
        end = time.perf_counter()
        done.set()
        t.join()
        if end - start >= 0.2:
            break
        masses = np.linspace(0.0, 0.2, 2 * len(masses))  # faster this time: longer batch
    took = end - start
    assert took >= 0.2, f"{len(masses)} rows took only {took:.3f} s"
    middle = [x for x in ticks if start + 0.4 * took < x < start + 0.6 * took]
    assert len(middle) >= 3, (len(masses), took, len(middle), len(ticks))


def test_batch_of_fingers_with_different_joint_counts() -> None:
    from conftest import VECTORS

    path = VECTORS / "njoint_01_2-4.toml"
    if not path.exists():
        pytest.skip("reference vectors not found")
    g = gs.load(path)
    assert sorted(g.n_joints) == [2, 4]
    r = gs.evaluate_batch(g, link_masses=[0.0, 0.01])
    assert r.joint_torques.shape == (2, 2, 4)
    for k, n in enumerate(g.n_joints):
        assert np.isnan(r.joint_torques[:, k, n:]).all()  # padding of the shorter finger
    h = g.copy()
    h.set("finger[*].joint[*].mass", 0.01)
    a = h.evaluate()
    np.testing.assert_array_equal(r.stiffness[1], a.stiffness)
    for k, f in enumerate(a.fingers):
        np.testing.assert_array_equal(r.joint_torques[1, k, : g.n_joints[k]], f.joint_torques)
    with pytest.raises(ValueError, match="different joint counts"):
        gs.evaluate_batch(g, joint_positions=np.zeros((2, 2, 4)))


def test_batch_results_pickle(balanced: gs.Grasp) -> None:
    import pickle

    swept = gs.sweep(balanced, "object.mass", np.array([0.0, 0.5, -1.0]), on_error="mask")
    q = balanced.joint_positions + np.linspace(-0.02, 0.02, 4)[:, None, None]
    batch = gs.evaluate_batch(balanced, joint_positions=q)
    for r in (swept, batch):
        again = pickle.loads(pickle.dumps(r))
        assert isinstance(again, gs.BatchResult)
        assert len(again) == len(r) and repr(again) == repr(r)
        assert again.key == r.key and again.errors == r.errors
        mine, theirs = again.to_dict(), r.to_dict()
        assert mine.keys() == theirs.keys()
        for name in mine:
            np.testing.assert_array_equal(mine[name], theirs[name])


def test_batch_says_why_each_row_is_unstable(balanced: gs.Grasp, example1_file: Path) -> None:
    # Rows: stable (no object weight); the fingers pulling (a negative grip); tipping over.
    r = gs.evaluate_batch(balanced, grip=[10.0, -10.0, 10.0], object_mass=[0.0, 0.0, 0.5])
    assert gs.REASONS == (
        "not_in_equilibrium",
        "non_positive_eigenvalue",
        "finger_condition_fails",
        "finger_pulls",
        "eigenvalue_below_tolerance",
        "no_normal_force",
        "outside_friction_cone",
    )
    assert r.reason_flags.dtype == np.uint8 and r.equilibrium.dtype == np.bool_
    assert r.stable.tolist() == [True, False, False] and r.equilibrium.all()
    assert r.reason_flags.tolist() == [0, 8, 2]
    assert r.reason("finger_pulls").tolist() == [False, True, False]
    assert r.reason("non_positive_eigenvalue").tolist() == [False, False, True]
    assert r.reason_counts() == {
        "not_in_equilibrium": 0,
        "non_positive_eigenvalue": 1,
        "finger_condition_fails": 0,
        "finger_pulls": 1,
        "eigenvalue_below_tolerance": 0,
        "no_normal_force": 0,
        "outside_friction_cone": 0,
    }
    with pytest.raises(ValueError, match="code must be one of"):
        r.reason("unstable")
    d = r.to_dict()
    np.testing.assert_array_equal(d["reason_flags"], r.reason_flags)
    np.testing.assert_array_equal(d["equilibrium"], r.equilibrium)
    # Explicit forces that hold 0.5 kg do not hold a lighter object.
    kept = gs.evaluate_batch(gs.load(example1_file), object_mass=[0.5, 0.0])
    assert kept.equilibrium.tolist() == [True, False]
    assert kept.reason("not_in_equilibrium").tolist() == [False, True]


def assert_results_equal(got: gs.BatchResult, want: gs.BatchResult) -> None:
    """Every array equal (NaN where NaN), and the same errors."""
    mine, theirs = got.to_dict(), want.to_dict()
    assert mine.keys() == theirs.keys()
    for name in mine:
        np.testing.assert_array_equal(mine[name], theirs[name], err_msg=name)
    assert got.errors == want.errors


def test_batch_into_out_reuses_the_arrays(balanced: gs.Grasp, example1_file: Path) -> None:
    rng = np.random.default_rng(3)
    n = 50

    def inputs(seed: int) -> dict:
        r = np.random.default_rng(seed)
        m = r.uniform(0.0, 1.0, size=n)
        m[[5, 17]] = [-1.0, np.nan]  # two rows that fail
        return dict(
            joint_positions=balanced.joint_positions + r.uniform(-0.05, 0.05, size=(n, 2, 3)),
            object_mass=m,
            link_masses=r.uniform(0.0, 0.08, size=(n, 2, 3)),
            grip=r.uniform(5.0, 15.0, size=n),
            on_error="mask",
        )

    first = gs.evaluate_batch(balanced, **inputs(1))
    stiffness = first.stiffness
    again = gs.evaluate_batch(balanced, **inputs(2), out=first)
    assert again is first and again.stiffness is stiffness  # the same arrays, rewritten
    assert_results_equal(again, gs.evaluate_batch(balanced, **inputs(2)))
    assert [row for row, _, _ in again.errors] == [5, 17]
    # No failing row now: the errors list is emptied, the rows' ok and numbers restored.
    clean = {**inputs(3), "object_mass": rng.uniform(0.0, 1.0, size=n)}
    gs.evaluate_batch(balanced, **clean, out=first)
    assert first.errors == [] and first.ok.all() and np.isfinite(first.stiffness).all()
    assert_results_equal(first, gs.evaluate_batch(balanced, **clean))
    # on_error="raise": the arrays and errors are this batch's, then the first is raised.
    with pytest.raises(gs.GraspError) as e:
        gs.evaluate_batch(balanced, object_mass=inputs(4)["object_mass"], out=first)
    assert e.value.reason.startswith("row 5: ")
    assert [row for row, _, _ in first.errors] == [5, 17] and not first.ok[5]
    # Explicit per-row forces (evaluated row by row, not by the core's batch).
    g = gs.load(example1_file)
    forces = np.array([g.forces * s for s in np.linspace(0.9, 1.2, n)])
    want = gs.evaluate_batch(g, forces=forces)
    out = gs.evaluate_batch(g, forces=forces * 0.5)
    assert_results_equal(gs.evaluate_batch(g, forces=forces, out=out), want)


def test_batch_into_out_checks_what_it_writes(balanced: gs.Grasp) -> None:
    m = np.linspace(0.0, 0.5, 8)
    out = gs.evaluate_batch(balanced, object_mass=m)
    with pytest.raises(ValueError, match=r"out.stiffness has shape \(8, 3, 3\); this batch needs \(9, 3, 3\)"):
        gs.evaluate_batch(balanced, object_mass=np.linspace(0.0, 0.5, 9), out=out)
    swept = gs.sweep(balanced, "object.mass", m)
    with pytest.raises(ValueError, match="sweep of \"object.mass\""):
        gs.evaluate_batch(balanced, object_mass=m, out=swept)
    # An input that is one of out's arrays cannot be written while it is read.
    shared = out.eigenvalues.reshape(-1)[:8]  # contiguous: read in place, not copied
    with pytest.raises(ValueError, match="out.eigenvalues cannot be written"):
        gs.evaluate_batch(balanced, object_mass=shared, out=out)
    with pytest.raises(TypeError):
        gs.evaluate_batch(balanced, object_mass=m, out="not a result")  # type: ignore[arg-type]
    # A read-only array (a user's, or after unpickling with flags changed) is refused.
    out.stable.flags.writeable = False
    with pytest.raises(ValueError, match="out.stable cannot be written"):
        gs.evaluate_batch(balanced, object_mass=m, out=out)
