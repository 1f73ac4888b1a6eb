"""Grasp.optimize: the optimal forces, their margin by the analysis, the min-grip modes and
the errors naming the binding constraint."""

import numpy as np
import pytest

import graspstab as gs

from conftest import REPO


def example_path(name: str) -> str:
    return str(REPO / "examples" / name)


def test_example_1_is_most_stable_at_the_least_squeeze() -> None:
    g = gs.load(example_path("yamada-example-1.toml"))
    # mu = inf: the paper's rolling contacts without friction cones.
    best = g.optimize(mu=float("inf"))
    assert isinstance(best, gs.ForceOptimum)
    assert best.forces.shape == (2, 2)
    np.testing.assert_allclose(best.forces, [[-1.0, 2.45], [-1.0, -2.45]], atol=1e-9)
    assert best.solver["status"] == "solved"
    assert best.margin > 0 > best.file_margin
    assert [a["code"] for a in best.active] == ["min_force", "min_force"]
    # The returned grasp holds the optimal forces: its analysis gives the same margin.
    a = best.grasp.evaluate()
    assert a.equilibrium and a.stable
    assert best.grasp.forces_mode == "explicit"
    assert best.analysis.stable


def test_min_grip_and_bounds() -> None:
    g = gs.load(example_path("three-finger-prismatic.toml"))
    best = g.optimize(f_min=0.5, f_max=20.0)
    least = g.optimize(f_min=0.5, f_max=20.0, min_grip=-1e9)
    assert least.least_squeeze and least.solver_margin is None
    assert best.margin > least.margin
    want = 0.5 * (best.margin + least.margin)
    mid = g.optimize(f_min=0.5, f_max=20.0, min_grip=want)
    assert not mid.least_squeeze
    assert "margin" in [a["code"] for a in mid.active]
    # The margin binds: reached, and not exceeded by more than the min-grip solve's
    # accuracy on this grasp (1.5e-4 relative with these bounds).
    assert mid.margin >= want * (1 - 1e-6)
    assert mid.margin == pytest.approx(want, rel=1e-3)
    assert least.total_normal_force < mid.total_normal_force
    assert np.all(-best.forces[:, 0] >= 0.5 - 1e-9)


def test_errors() -> None:
    g = gs.load(example_path("yamada-example-1.toml"))
    with pytest.raises(ValueError, match="f_min"):
        g.optimize(f_min=0.0)
    text = open(example_path("yamada-example-1.toml")).read()
    text = text.replace("position_deg = 135.0", "position_deg = 135.0\n  torque_limit = 0.001", 1)
    limited = gs.loads(text)
    with pytest.raises(gs.GraspError, match="torque limit of finger-2 joint 1"):
        limited.optimize()


def test_the_default_mu_keeps_the_forces_in_the_cones_and_says_what_decides() -> None:
    g = gs.load(example_path("yamada-example-1.toml"))
    best = g.optimize()
    assert best.mu == gs.DEFAULT_FRICTION == 0.5
    fx, fy = best.forces[:, 0], best.forces[:, 1]
    assert np.all(np.abs(fy) <= best.mu * np.abs(fx) + 1e-9)
    np.testing.assert_allclose(best.forces, [[-4.9, 2.45], [-4.9, -2.45]], atol=1e-9)
    assert [b["bound"] for b in best.binding] == ["friction_cone", "friction_cone"]
    assert "friction cone" in best.bounds_decide
    free = g.optimize(mu=float("inf"))
    assert "your f_min decides" in free.bounds_decide
    assert free.binding[0] == {"finger": "finger-1", "bound": "min_force"}
    # The optimised file without cones needs mu = 2.45: its analysis warns, naming it.
    warnings = free.grasp.evaluate().warnings
    assert [w["code"] for w in warnings] == ["required_friction", "required_friction"]
    assert warnings[0]["key"] == "finger[1].contact.friction"
    assert "needs mu >= 2.4500" in warnings[0]["message"]
    assert best.grasp.evaluate().warnings == []
    with pytest.raises(ValueError, match="friction"):
        g.optimize(mu=-1.0)


def test_a_mass_in_grams_is_infeasible_in_the_cones_and_warned_about() -> None:
    g = gs.load(example_path("yamada-example-1.toml"))
    g.set("object.mass", 500.0)
    with pytest.raises(gs.GraspError, match="friction cones.*4.9000e3 N"):
        g.optimize()
    codes = {w["code"]: w["key"] for w in g.evaluate().warnings}
    assert codes["object_mass"] == "object.mass"
    assert codes["required_friction"] in ("finger[1].contact.friction", "finger[2].contact.friction")
