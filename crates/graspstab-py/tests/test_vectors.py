"""The Python API against the independently computed reference vectors (README tolerances:
entries to 1e-9 · max|entry| of the same matrix or vector, eigenvalues to 1e-9 · max|λ|)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict

import numpy as np
import pytest

import graspstab as gs
from conftest import VECTORS, vector_cases

REL = 1e-9


def close(got: Any, want: Any, what: str, scale: float = 0.0) -> None:
    """Entries to 1e-9 · max|entry| of `want` (or of `scale`, when larger)."""
    got = np.asarray(got, dtype=float)
    want = np.asarray(want, dtype=float)
    assert got.shape == want.shape, f"{what}: shape {got.shape} != {want.shape}"
    scale = max(float(np.max(np.abs(want))) if want.size else 1.0, scale, 1e-300)
    err = float(np.max(np.abs(got - want))) if want.size else 0.0
    assert err <= REL * scale, f"{what}: max error {err:.3e} > {REL:.0e} * {scale:.3e}"


def reference(path: Path) -> Dict[str, Any]:
    with open(path.with_suffix(".json")) as f:
        data: Dict[str, Any] = json.load(f)
    return data


def evaluate_or_skip(path: Path, sensitivity: bool = False) -> gs.Analysis:
    g = gs.load(path)
    try:
        return g.evaluate(sensitivity=sensitivity)
    except gs.GraspError as e:
        if any(n != 3 for n in g.n_joints) and "joints" in e.reason:
            pytest.skip(f"the core's n-joint path is not available yet: {e}")
        raise


def test_the_vectors_are_there() -> None:
    assert len(vector_cases()) >= 50, f"reference vectors missing in {VECTORS}"
    assert len([p for p in vector_cases() if p.parent.name == "yamada-sliding"]) >= 8


@pytest.mark.parametrize("path", vector_cases(), ids=lambda p: p.stem)
def test_analysis_matches_reference(path: Path) -> None:
    want = reference(path)["output"]
    a = evaluate_or_skip(path)
    # G is zero at equilibrium: its scale is that of the finger wrenches it sums.
    g_scale = max(float(np.max(np.abs(f["wrench"]))) for f in want["fingers"])
    close(a.wrench, want["wrench"], "wrench", scale=g_scale)
    close(a.stiffness, want["stiffness"], "stiffness")
    close(a.eigenvalues, want["eigenvalues"], "eigenvalues")
    # Columns here, rows in the JSON; compare up to sign (README).
    for i, v in enumerate(np.asarray(want["eigenvectors"])):
        got = a.eigenvectors[:, i]
        sign = 1.0 if float(np.dot(got, v)) >= 0 else -1.0
        close(sign * got, v, f"eigenvector {i}")
    assert a.equilibrium == want["equilibrium"]
    assert a.stable == want["stable"]
    assert len(a.fingers) == len(want["fingers"])
    for k, (f, wf) in enumerate(zip(a.fingers, want["fingers"])):
        close(f.force, wf["force"], f"finger {k} force")
        close(f.joint_torques, wf["joint_torques"], f"finger {k} joint torques")
        close(f.wrench, wf["wrench"], f"finger {k} wrench")
        close(f.stiffness, wf["stiffness"], f"finger {k} stiffness")
        close(f.stability_condition_eigenvalues, wf["stability_condition_eigenvalues"], f"finger {k} condition")
        if f.joint_torques.shape == (3,):
            close(f.stability_condition, wf["stability_condition"], f"finger {k} condition")
            close(f.jacobian, wf["jacobian"], f"finger {k} jacobian")
        assert f.stable == wf["stable"]
        assert f.contact == wf["contact"]


@pytest.mark.parametrize("path", vector_cases(), ids=lambda p: p.stem)
def test_curvature_and_mass_derivatives(path: Path) -> None:
    ref = reference(path)["derivatives"]
    a = evaluate_or_skip(path, sensitivity=True)
    s = a.sensitivity
    assert s is not None
    n_joints = [len(f["joint_torques"]) for f in reference(path)["output"]["fingers"]]
    for k, (f, wf) in enumerate(zip(s["fingers"], ref["fingers"])):
        close(f["d_stiffness_d_kappa_o"], wf["d_stiffness_d_kappa_o"], f"finger {k} dH/dκ_o")
        close(f["d_stiffness_d_kappa_f"], wf["d_stiffness_d_kappa_f"], f"finger {k} dH/dκ_f")
        if n_joints[k] == 3:  # over the contact parameters; other counts: own eigenbasis
            for key in ("d_stability_condition_d_kappa_o", "d_stability_condition_d_kappa_f"):
                close(f[key], wf[key], f"finger {k} {key}")
    for key in ("d_joint_torques_d_object_mass", "d_stability_condition_d_object_mass", "d_joint_torques_d_link_mass", "d_stability_condition_d_link_mass"):
        for k, want in enumerate(ref.get(key) or []):
            close(s["fingers"][k][key], want, f"finger {k} {key}")
    if "d_stiffness_d_link_mass" in ref:
        close(s["d_stiffness_d_link_mass"], ref["d_stiffness_d_link_mass"], "dH/dm_links")
    if "d_stiffness_d_object_mass" in ref:
        assert s["d_stiffness_d_object_mass"] is not None, s.get("object_mass_unavailable")
        close(s["d_stiffness_d_object_mass"], ref["d_stiffness_d_object_mass"], "dH/dm_o")


@pytest.mark.parametrize("example", range(1, 6))
def test_contact_condition_difference_is_rolling_minus_sliding(example: int) -> None:
    rolling = VECTORS / f"yamada_ex{example}_rolling_nograv.toml"
    sliding = VECTORS / f"yamada_ex{example}_sliding_nograv.toml"
    if not rolling.exists():
        pytest.skip("reference vectors not found")
    a = gs.load(rolling).evaluate(sensitivity=True)
    b = gs.load(sliding).evaluate()
    assert a.sensitivity is not None
    for k, (fr, fs) in enumerate(zip(a.fingers, b.fingers)):
        diff = a.sensitivity["fingers"][k]["contact_condition_difference"]
        close(diff, fr.stiffness - fs.stiffness, f"finger {k} H_rolling - H_sliding")

