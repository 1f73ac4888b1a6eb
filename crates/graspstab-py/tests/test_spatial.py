"""Spatial (format 2) grasps: `load`/`loads` give a `SpatialGrasp`, whose `evaluate()`
has the values of the CLI's JSON (`graspstab eval`) as NumPy arrays."""

from __future__ import annotations

import json
import pickle
import subprocess
from pathlib import Path

import numpy as np
import pytest

import graspstab as gs
from conftest import REPO, cli_binary

SPATIAL = sorted((REPO / "examples" / "spatial").glob("*.toml"))


def spatial(name: str) -> gs.SpatialGrasp:
    g = gs.load(REPO / "examples" / "spatial" / name)
    assert isinstance(g, gs.SpatialGrasp)
    return g


def cli_json(*args: str) -> dict:
    exe = cli_binary()
    if exe is None:
        pytest.skip("the graspstab CLI is not built (set GRASPSTAB_CLI or cargo build -p graspstab-cli)")
    out = subprocess.run([str(exe), "eval", *args], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def test_there_are_five_spatial_examples() -> None:
    assert [p.name for p in SPATIAL] == [
        "cylinder-sliding.toml",
        "ellipsoid-three-finger.toml",
        "sphere-pinch-vertical.toml",
        "sphere-pinch.toml",
        "yamada-example-1.toml",
    ]


@pytest.mark.parametrize("path", SPATIAL, ids=lambda p: p.stem)
def test_to_dict_equals_the_cli_json(path: Path) -> None:
    cli = cli_json(str(path))
    g = gs.load(path)
    assert isinstance(g, gs.SpatialGrasp)
    assert g.evaluate().to_dict() == cli
    assert json.loads(g.evaluate().to_json()) == cli


@pytest.mark.parametrize("path", SPATIAL, ids=lambda p: p.stem)
def test_the_arrays_are_the_cli_values(path: Path) -> None:
    cli = cli_json(str(path))
    a = spatial(path.name).evaluate()
    m = cli["free_dimension"]
    assert a.free_dimension == m
    assert a.wrench.shape == (6,) and np.array_equal(a.wrench, cli["wrench"])
    assert a.stiffness.shape == (6, 6) and np.array_equal(a.stiffness, cli["stiffness"])
    assert a.eigenvalues.shape == (m,) and np.array_equal(a.eigenvalues, cli["eigenvalues"])
    assert np.array_equal(a.scaled_eigenvalues, cli["scaled_eigenvalues"])
    # Sets of 6-vectors are columns here, rows in the JSON.
    assert a.eigenvectors.shape == (6, m) and np.array_equal(a.eigenvectors.T, cli["eigenvectors"])
    assert a.feasible_basis.shape == (6, m)
    assert np.array_equal(a.feasible_basis.T.reshape(m, 6), np.array(cli["feasible_basis"]).reshape(m, 6))
    assert a.blocked_directions.shape == (6, 6 - m)
    assert np.array_equal(
        a.blocked_directions.T.reshape(6 - m, 6), np.array(cli["blocked_directions"]).reshape(6 - m, 6)
    )
    assert a.length == cli["length"] and a.stable == cli["stable"] and a.equilibrium == cli["equilibrium"]
    assert a.margin == cli["scaled_eigenvalues"][0]
    assert a.reasons == cli["reasons"] and a.warnings == cli["warnings"]
    assert a.why == cli["why"]
    assert [n["name"] for n in a.neutral_directions] == [n["name"] for n in cli["neutral_directions"]]
    for ours, theirs in zip(a.neutral_directions, cli["neutral_directions"]):
        assert np.array_equal(ours["direction"], theirs["direction"])
        assert ours["scaled_eigenvalue"] == theirs["scaled_eigenvalue"]
    assert a.forces.shape == (len(cli["fingers"]), 3)
    for k, (f, c) in enumerate(zip(a.fingers, cli["fingers"])):
        assert f["name"] == c["name"] and f["contact"] == c["contact"]
        assert np.array_equal(f["force"], c["force"]) and np.array_equal(a.forces[k], c["force"])
        assert np.array_equal(f["joint_torques"], c["joint_torques"])
        assert np.array_equal(a.joint_torques[k], c["joint_torques"])
        assert f["wrench"].shape == (6,) and np.array_equal(f["wrench"], c["wrench"])
        assert f["stiffness"].shape == (6, 6) and np.array_equal(f["stiffness"], c["stiffness"])
        n = len(c["stability_condition_eigenvalues"])
        assert f["stability_condition"].shape == (n, n)
        assert np.array_equal(f["stability_condition"].reshape(-1), np.array(c["stability_condition"]).reshape(-1))
        assert f["stable"] == c["stable"] and f["friction"] == c.get("friction")
        assert f["friction_ratio"] == c.get("friction_ratio")


def test_length_and_terms_are_the_cli_options() -> None:
    path = str(REPO / "examples" / "spatial" / "ellipsoid-three-finger.toml")
    g = spatial("ellipsoid-three-finger.toml")
    assert g.evaluate(length=0.05).to_dict() == cli_json(path, "--length", "0.05")
    assert g.evaluate(terms="structural").to_dict() == cli_json(path, "--terms", "structural")
    with pytest.raises(ValueError, match="length must be a finite number > 0"):
        g.evaluate(length=-1.0)
    with pytest.raises(ValueError, match="terms must be one of"):
        g.evaluate(terms="half")  # type: ignore[arg-type]


def test_the_embedded_example_1_names_its_neutral_spin_and_blocks_two_directions() -> None:
    a = spatial("yamada-example-1.toml").evaluate()
    assert a.free_dimension == 4 and not a.stable
    assert [n["name"] for n in a.neutral_directions] == [
        "rotation about the line through the contacts of finger-1 and finger-2"
    ]
    assert [r["code"] for r in a.reasons] == ["non_positive_eigenvalue", "neutral_direction"]
    # Example 1's planar margin, and its forces with a zero z component.
    assert a.margin == pytest.approx(-67.5816, abs=1e-4)
    assert np.allclose(a.forces, [[-10.0, 2.45, 0.0], [-10.0, -2.45, 0.0]], atol=1e-12)
    # The blocked directions (z and the tilt about y) are orthogonal to the feasible ones.
    assert np.allclose(a.feasible_basis.T @ a.blocked_directions, 0.0, atol=1e-12)


def test_the_planar_block_of_the_embedding_is_the_planar_analysis() -> None:
    planar = gs.load(REPO / "examples" / "yamada-example-1.toml")
    assert isinstance(planar, gs.Grasp)
    h2 = planar.evaluate().stiffness
    h3 = spatial("yamada-example-1.toml").evaluate().stiffness
    block = h3[np.ix_([0, 1, 5], [0, 1, 5])]
    assert np.max(np.abs(block - h2)) <= 1e-12 * np.max(np.abs(h2))


def test_loads_and_to_toml_round_trip_and_pickle() -> None:
    g = spatial("sphere-pinch.toml")
    again = gs.loads(g.to_toml(), "again.toml")
    assert isinstance(again, gs.SpatialGrasp)
    assert again.to_toml() == g.to_toml()
    assert again.evaluate().to_dict() == g.evaluate().to_dict()
    copy = pickle.loads(pickle.dumps(g))
    assert isinstance(copy, gs.SpatialGrasp) and copy.to_toml() == g.to_toml()
    assert g.name == "sphere-pinch" and g.finger_names == ["right", "left"] and g.file_warnings == []
    assert "SpatialGrasp" in repr(g) and "margin=" in repr(g.evaluate())


def test_a_bad_format_2_file_raises_grasp_error_with_its_position() -> None:
    text = (REPO / "examples" / "spatial" / "sphere-pinch.toml").read_text()
    bad = text.replace("contact_direction", "contact_directon", 1)
    with pytest.raises(gs.GraspError) as e:
        gs.loads(bad, "bad.toml")
    assert e.value.key == "finger[1].tip.contact_directon"
    assert e.value.file == "bad.toml" and e.value.line == bad[: bad.index("contact_directon")].count("\n") + 1
    assert "did you mean `contact_direction`?" in e.value.reason


def test_a_light_squeeze_without_friction_warns_about_the_friction_it_needs() -> None:
    text = (REPO / "examples" / "spatial" / "sphere-pinch.toml").read_text()
    light = text.replace("friction = 0.8\n", "").replace("grip = 5.0", "grip = 0.1")
    g = gs.loads(light)
    assert isinstance(g, gs.SpatialGrasp)
    a = g.evaluate()
    assert [w["code"] for w in a.warnings] == ["required_friction", "required_friction"]
    assert a.fingers[0]["friction_ratio"] == pytest.approx(2.45, rel=1e-12)
    assert a.fingers[0]["friction"] is None
