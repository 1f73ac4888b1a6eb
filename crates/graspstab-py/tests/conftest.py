"""Shared fixtures: the reference vectors and a balance-mode grasp built from objects."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import List, Optional

import pytest

import graspstab as gs

REPO = Path(__file__).resolve().parents[3]


def _vectors_root() -> Path:
    """The folder holding `yamada/`, `yamada-sliding/` and `svinin/`: $GRASPSTAB_VECTORS
    (as for the Rust tests), else the copy vendored in tests/vectors of the repository."""
    if os.environ.get("GRASPSTAB_VECTORS"):
        return Path(os.environ["GRASPSTAB_VECTORS"])
    return REPO / "tests" / "vectors"


VECTORS_ROOT = _vectors_root()
VECTORS = VECTORS_ROOT / "yamada"
SLIDING_VECTORS = VECTORS_ROOT / "yamada-sliding"


def cli_binary() -> Optional[Path]:
    """The `graspstab` command line to compare with: $GRASPSTAB_CLI (scripts/test-all.sh
    sets it to the binary its `cargo test` just built; a missing file there is an error,
    not a skip), else the most recently built of target/{debug,release}/graspstab, so an
    old release build never stands in for a fresh debug one."""
    if os.environ.get("GRASPSTAB_CLI"):
        exe = Path(os.environ["GRASPSTAB_CLI"])
        if not (exe.is_file() and os.access(exe, os.X_OK)):
            pytest.fail(f"GRASPSTAB_CLI={exe} is not an executable file")
        return exe
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    built = [target / p / "graspstab" for p in ("debug", "release")]
    built = [exe for exe in built if exe.is_file() and os.access(exe, os.X_OK)]
    return max(built, key=lambda exe: exe.stat().st_mtime, default=None)


def vector_cases() -> List[Path]:
    """Every TOML of the Yamada reference vectors, `yamada/` then `yamada-sliding/` (none
    when the folders are absent; `test_the_vectors_are_there` then fails)."""
    return [p for d in (VECTORS, SLIDING_VECTORS) if d.is_dir() for p in sorted(d.glob("*.toml"))]


def yamada_finger(side: float, name: str) -> gs.Finger:
    """A finger of the paper's Example 1 (Table 2): three revolute joints at 45°."""
    q = math.pi / 4 if side > 0 else 3 * math.pi / 4
    joints = [
        gs.Joint("revolute", q, stiffness=1.0, mass=0.04, com=[0.015, 0.0]),
        gs.Joint("revolute", math.pi / 4 if side > 0 else -math.pi / 4, offset=(0.03, 0.0), stiffness=1.0, mass=0.04, com=[0.015, 0.0]),
        gs.Joint("revolute", math.pi / 4 if side > 0 else -math.pi / 4, offset=(0.03, 0.0), stiffness=1.0, mass=0.04, com=[0.015, 0.0]),
    ]
    tip = gs.Tip(offset=(0.03, 0.0), contact_angle=math.pi / 4 if side > 0 else -math.pi / 4, radius=0.005)
    return gs.Finger(joints, tip, gs.Contact("rolling", 100.0), base=(side * 0.025, 0.0), name=name)


@pytest.fixture
def example1_file() -> Path:
    path = VECTORS / "yamada_ex1_mo0.50.toml"
    if not path.exists():
        pytest.skip(f"reference vectors not found at {VECTORS}")
    return path


@pytest.fixture
def balanced() -> gs.Grasp:
    """Example-1-like grasp in balance mode, built from Python objects."""
    return gs.Grasp(
        [yamada_finger(1.0, "right"), yamada_finger(-1.0, "left")],
        gravity=(0.0, -9.8),
        object=gs.Object(0.5),
        grip=10.0,
        name="built",
    )
