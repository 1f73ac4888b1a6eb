"""Shared fixtures: the reference vectors and a balance-mode grasp built from objects."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import List, Optional

import pytest

import graspstab as gs

REPO = Path(__file__).resolve().parents[3]


def _vectors_dir() -> Path:
    """$GRASPSTAB_VECTORS, else the copy vendored in tests/vectors of the repository."""
    if "GRASPSTAB_VECTORS" in os.environ:
        return Path(os.environ["GRASPSTAB_VECTORS"])
    return REPO / "tests" / "vectors" / "yamada"


VECTORS = _vectors_dir()


def cli_binary() -> Optional[Path]:
    """The `graspstab` command line: $GRASPSTAB_CLI, else a cargo build of it."""
    if "GRASPSTAB_CLI" in os.environ:
        return Path(os.environ["GRASPSTAB_CLI"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    for profile in ("release", "debug"):
        exe = target / profile / "graspstab"
        if exe.is_file() and os.access(exe, os.X_OK):
            return exe
    return None


def vector_cases() -> List[Path]:
    """Every TOML of the reference vectors (skipped when the folder is absent)."""
    if not VECTORS.is_dir():
        return []
    return sorted(VECTORS.glob("*.toml"))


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
