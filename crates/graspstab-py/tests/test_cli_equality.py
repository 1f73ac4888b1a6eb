"""Analysis.to_dict() has the same content as `graspstab eval` (the CLI's JSON)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

import graspstab as gs
from conftest import REPO, cli_binary, vector_cases

CASES = [p for p in vector_cases() if p.stem in ("yamada_ex1_mo0.50", "yamada_ex2_mo0.25", "random_07_3f", "njoint_01_2-4", "yamada_ex3_sliding_nograv")]


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
@pytest.mark.parametrize("sensitivity", [False, True])
def test_to_dict_equals_cli_json(path: Path, sensitivity: bool) -> None:
    exe = cli_binary()
    if exe is None:
        pytest.skip("the graspstab CLI is not built (set GRASPSTAB_CLI or cargo build -p graspstab-cli)")
    args = [str(exe), "eval", str(path)] + (["--sensitivity"] if sensitivity else [])
    out = subprocess.run(args, capture_output=True, text=True, check=True)
    cli = json.loads(out.stdout)
    py = gs.load(path).evaluate(sensitivity=sensitivity).to_dict()
    assert py == cli


@pytest.mark.parametrize("terms", ["full", "structural"])
def test_structural_terms_equal_cli(terms: str) -> None:
    exe = cli_binary()
    if exe is None or not CASES:
        pytest.skip("the graspstab CLI is not built")
    path = CASES[0]
    out = subprocess.run([str(exe), "eval", str(path), "--terms", terms], capture_output=True, text=True, check=True)
    assert gs.load(path).evaluate(terms=terms).to_dict() == json.loads(out.stdout)  # type: ignore[arg-type]


@pytest.mark.parametrize("path", sorted((REPO / "examples").glob("constant-force-*.toml")), ids=lambda p: p.stem)
def test_constant_force_equals_cli_forces(path: Path) -> None:
    exe = cli_binary()
    if exe is None:
        pytest.skip("the graspstab CLI is not built")
    out = subprocess.run([str(exe), "forces", str(path)], capture_output=True, text=True, check=True)
    assert gs.constant_force_load(path).to_dict() == json.loads(out.stdout)


PLACED = ["yamada-example-1-stadium", "three-finger-ellipse", "shape-rounded-polygon", "shape-concave-spline"]


@pytest.mark.parametrize("name", PLACED)
def test_placed_fingers_analysis_equals_cli_json(name: str) -> None:
    """A file with `[finger.place]`: to_dict() (its per-finger `placement` included) and
    Analysis.placement equal what `graspstab eval` prints."""
    exe = cli_binary()
    if exe is None:
        pytest.skip("the graspstab CLI is not built")
    path = REPO / "examples" / f"{name}.toml"
    cli = json.loads(subprocess.run([str(exe), "eval", str(path)], capture_output=True, text=True, check=True).stdout)
    analysis = gs.load(path).evaluate()
    assert analysis.to_dict() == cli
    placed = [f.get("placement") for f in cli["fingers"]]
    assert any(p is not None for p in placed)
    for record, expected in zip(analysis.placement, placed):
        if expected is None:
            assert record is None
            continue
        assert record is not None
        assert list(record["joint_positions"]) == expected["joint_positions"]
        assert list(record["contact_point"]) == expected["contact_point"]
        for key in ("tip_angle", "s", "object_curvature", "residual"):
            assert record[key] == expected[key], key
    assert gs.load(REPO / "examples" / "yamada-example-1.toml").evaluate().placement == [None, None]
