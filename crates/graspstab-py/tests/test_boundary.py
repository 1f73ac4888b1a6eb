"""`graspstab.boundaries`: stability boundaries, the same as `graspstab boundary`."""

from __future__ import annotations

import json
import subprocess

import pytest

import graspstab as gs
from conftest import REPO, cli_binary

EXAMPLE_1 = REPO / "examples" / "yamada-example-1.toml"


def test_example_1_holds_objects_up_to_about_2_2_grams() -> None:
    b = gs.boundaries(gs.load(EXAMPLE_1), "object.mass", 0.0, 0.01)
    assert (b["at_lower"], b["at_upper"]) == ("stable", "unstable")
    [edge] = b["boundaries"]
    assert abs(edge["value"] - 0.00217) < 1e-5
    assert edge["below"]["state"] == "stable" and edge["below"]["reasons"] == []
    # Bisected to the threshold: the unstable side's margin is positive but below it, or <= 0.
    assert edge["above"]["reasons"][0]["code"] in ("non_positive_eigenvalue", "eigenvalue_below_tolerance")
    assert edge["below"]["scaled_eigenvalues"][0] > 0.0
    assert 0.0 < edge["above"]["value"] - edge["below"]["value"] <= 0.01 * 1.01e-12
    # Just below the boundary the grasp is stable, just above it is not.
    g = gs.load(EXAMPLE_1)
    g.object_mass = edge["below"]["value"]
    assert g.evaluate().stable
    g.object_mass = edge["above"]["value"]
    assert not g.evaluate().stable


def test_the_least_grip_and_an_invalid_range() -> None:
    g = gs.load(EXAMPLE_1)
    g.object_mass = 0.0
    # docs/theory.md: at m_o = 0 Example 1 is stable below a grip of about 10.01 N.
    [edge] = gs.boundaries(g, "forces.grip", 5.0, 15.0, samples=11)["boundaries"]
    assert abs(edge["value"] - 10.01) < 0.005
    b = gs.boundaries(gs.load(EXAMPLE_1), "object.mass", -0.001, 0.001, tolerance=1e-6)
    assert b["at_lower"] == "invalid"
    assert b["boundaries"][0]["below"]["eigenvalues"] is None
    assert "object mass must be >= 0" in b["boundaries"][0]["below"]["reasons"][0]["message"]


def test_bad_arguments_raise_grasp_errors_naming_the_key() -> None:
    g = gs.load(EXAMPLE_1)
    with pytest.raises(gs.GraspError) as e:
        gs.boundaries(g, "object.mas", 0.0, 1.0)
    assert e.value.key == "object.mas" and "did you mean `mass`" in e.value.reason
    for kwargs, reason in (
        ({"samples": 1}, "the samples must be from 2 to"),
        ({"tolerance": 0.0}, "the tolerance must be in (0, 1), got 0"),
    ):
        with pytest.raises(gs.GraspError) as e:
            gs.boundaries(g, "object.mass", 0.0, 1.0, **kwargs)  # type: ignore[arg-type]
        assert reason in str(e.value), e.value
    with pytest.raises(gs.GraspError, match="two different finite ends"):
        gs.boundaries(g, "object.mass", 1.0, 1.0)


def test_equals_the_cli_json() -> None:
    exe = cli_binary()
    if exe is None:
        pytest.skip("the graspstab CLI is not built (set GRASPSTAB_CLI or cargo build -p graspstab-cli)")
    path = REPO / "examples" / "yamada-example-3.toml"
    out = subprocess.run(
        [str(exe), "boundary", str(path), "--vary", "object.mass=0:2:33"], capture_output=True, text=True, check=True
    )
    cli = json.loads(out.stdout)
    assert cli.pop("file") == str(path)
    assert gs.boundaries(gs.load(path), "object.mass", 0.0, 2.0, samples=33) == cli
