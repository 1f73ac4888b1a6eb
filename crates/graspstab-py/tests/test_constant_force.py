"""graspstab.constant_force against the Svinin reference vectors; files; errors."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, List

import numpy as np
import pytest

import graspstab as gs
from conftest import REPO, VECTORS

SVININ = VECTORS.parent / "svinin"
REL = 1e-9


def cases() -> List[Path]:
    return sorted(SVININ.glob("*.json")) if SVININ.is_dir() else []


def close(got: Any, want: Any, what: str) -> None:
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    assert got.shape == want.shape, f"{what}: {got.shape} != {want.shape}"
    scale = max(float(np.max(np.abs(want))), 1e-300)
    assert float(np.max(np.abs(got - want))) <= REL * scale, what


@pytest.mark.parametrize("path", cases(), ids=lambda p: p.stem)
def test_matches_reference(path: Path) -> None:
    d = json.loads(path.read_text())
    i, o = d["input"], d["output"]
    a = gs.constant_force(i["rho"], i["forces"], mass=i["mass"], gravity=i["gravity"])
    assert a.dim == i["dim"]
    close(a.stiffness, o["K"], "K")
    close(a.eigenvalues, o["K_eigenvalues"], "eigenvalues")
    close(a.f_gravity, o["f_G"], "f_G")
    close(a.f_internal, o["f_I"], "f_I")
    close(a.k_gravity, o["K_G"], "K_G")
    close(a.k_internal, o["K_I"], "K_I")
    close(a.alpha, o["alpha"], "alpha")
    assert [list(p) for p in a.pairs] == o["pairs"]
    d2 = a.to_dict()
    assert d2["K"] == a.stiffness.tolist() and d2["verdict"]["stable"] == a.stable


def test_alpha_input_reproduces_forces() -> None:
    # Two contacts 4 cm apart squeezed by 10 N: α_12 = -0.8 N·m (compression), unstable.
    a = gs.constant_force([[0.02, 0.0], [-0.02, 0.0]], alpha=[-0.8], mass=0.1, gravity=[0.0, -9.8])
    np.testing.assert_allclose(a.forces, [[-10.0, 0.49], [10.0, 0.49]], atol=1e-12)
    assert not a.stable and a.equilibrium
    b = gs.constant_force([[0.02, 0.0], [-0.02, 0.0]], [[-10.0, 0.49], [10.0, 0.49]], mass=0.1, gravity=[0.0, -9.8])
    np.testing.assert_allclose(b.alpha, a.alpha, atol=1e-12)
    assert "stable=False" in repr(b)


def test_files_and_errors() -> None:
    example = REPO / "examples" / "constant-force-planar-squeeze.toml"
    if example.exists():
        a = gs.constant_force_load(example)
        assert a.to_dict() == gs.constant_force_loads(example.read_text(), str(example)).to_dict()
    with pytest.raises(gs.GraspError) as e:
        gs.constant_force([[0.02, 0.0], [0.02, 0.0]], [[-1.0, 0.0], [1.0, 0.0]])
    assert e.value.key == "contact[2].point" and "coincides" in e.value.reason
    with pytest.raises(gs.GraspError) as e2:
        gs.constant_force_loads("format = 1\nmas = 1.0\n[[contact]]\npoint = [0.0, 0.0]\n", "x.toml")
    assert e2.value.key == "mas" and e2.value.line == 2 and "did you mean `mass`?" in e2.value.reason
    with pytest.raises(ValueError, match=r"points: expected shape \(n, 2\) or \(n, 3\)"):
        gs.constant_force([0.0, 1.0], [1.0, 0.0])
    with pytest.raises(ValueError, match=r"forces: expected shape \(2, 2\)"):
        gs.constant_force([[0.02, 0.0], [-0.02, 0.0]], [[1.0, 0.0, 0.0]])


def test_grasp_report_has_the_constant_force_summary(balanced: gs.Grasp) -> None:
    a = balanced.evaluate()
    cf = a.constant_force
    assert cf is not None
    assert cf == a.to_dict()["constant_force"]
    assert cf["spring_model_stiffness"] == a.stiffness[2, 2]
