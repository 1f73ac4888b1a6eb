"""The unit-free margin, the why-breakdown and the new reasons (issue 14, items 1-4)."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest

import graspstab as gs
from conftest import REPO

EXAMPLES = REPO / "examples"


def test_reasons_list_the_new_codes_in_bit_order() -> None:
    assert gs.REASONS[4:] == (
        "eigenvalue_below_tolerance",
        "no_normal_force",
        "outside_friction_cone",
    )


def test_scaled_eigenvalues_are_those_of_dhd(example1_file: Path) -> None:
    a = gs.load(example1_file).evaluate()
    length = a.length
    assert length == pytest.approx(0.02, rel=1e-9)
    d = np.diag([1.0, 1.0, 1.0 / length])
    reference = np.linalg.eigvalsh(d @ a.stiffness @ d)
    np.testing.assert_allclose(a.scaled_eigenvalues, reference, rtol=0, atol=1e-12 * abs(reference).max())
    assert a.margin == a.scaled_eigenvalues[0]
    b = gs.load(example1_file).evaluate(length=1.0)
    assert b.length == 1.0
    np.testing.assert_allclose(b.scaled_eigenvalues, a.eigenvalues, atol=1e-12 * 3000)
    # The length travels with a pickled analysis.
    assert pickle.loads(pickle.dumps(b)).length == 1.0
    with pytest.raises(ValueError):
        gs.load(example1_file).evaluate(length=0.0)


def test_why_adds_up_to_the_margin(example1_file: Path) -> None:
    a = gs.load(example1_file).evaluate()
    w = a.why
    assert w == a.to_dict()["why"]
    parts = w["object_gravity"] + sum(
        f["joint_springs"] + f["link_gravity"] + f["contact_force"] + f["contact_curvature"]
        for f in w["fingers"]
    )
    assert parts == pytest.approx(a.margin, abs=1e-9 * abs(a.scaled_eigenvalues).max())
    assert [f["name"] for f in w["fingers"]] == ["finger-1", "finger-2"]


def test_grip_zero_has_no_normal_force() -> None:
    g = gs.load(EXAMPLES / "yamada-example-2.toml")
    g.set("forces.grip", 0.0)
    a = g.evaluate()
    assert not a.stable
    assert [r["code"] for r in a.reasons] == ["no_normal_force", "no_normal_force"]
