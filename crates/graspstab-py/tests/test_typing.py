"""The stubs: mypy --strict accepts a typed use of the API, and that use runs."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import graspstab as gs
import typed_usage

HERE = Path(__file__).parent


def test_typed_usage_runs() -> None:
    r = typed_usage.run()
    assert r["batch"] == 5 and r["study"] == 5 and r["key"] == 1.0 and r["same"] == 1.0 and r["n"] == 6
    assert r["planned"] == 1 + 4 + 4 + 4 + 4  # a stable best; 4 candidates (rejected + accepted)


def test_mypy_strict_accepts_the_typed_usage() -> None:
    pytest.importorskip("mypy")
    out = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(HERE / "typed_usage.py")],
        capture_output=True,
        text=True,
        cwd=HERE,
    )
    assert out.returncode == 0, out.stdout + out.stderr


def test_stubs_match_the_runtime_module() -> None:
    # Every name, signature and class property of the stubs against the installed module
    # (the compiled part included): a stub that drifts from the runtime fails here.
    pytest.importorskip("mypy")
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "mypy.stubtest",
            "graspstab",
            "--allowlist",
            str(HERE / "stubtest-allowlist.txt"),
        ],
        capture_output=True,
        text=True,
        cwd=HERE.parent.parent,  # not the package source: stubtest must see the installed one
    )
    assert out.returncode == 0, out.stdout + out.stderr


def test_mypy_rejects_misuse(tmp_path: Path) -> None:
    pytest.importorskip("mypy")
    bad = tmp_path / "bad.py"
    bad.write_text("import graspstab as gs\ng = gs.loads('')\nx: str = g.evaluate().stable\ng.evaluate(terms='half')\n")
    out = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(bad)], capture_output=True, text=True)
    assert out.returncode == 1
    assert "Incompatible types in assignment" in out.stdout
    assert '"evaluate" of "Grasp" has incompatible type' in out.stdout


def test_stubs_and_marker_are_installed() -> None:
    pkg = Path(gs.__file__).parent
    assert (pkg / "py.typed").exists()
    assert (pkg / "__init__.pyi").exists()


# Names for annotations (type aliases): defined, not documented objects.
TYPE_ALIASES = {"ArrayLike", "BoolArray", "FloatArray", "OnError", "Terms"}


def test_stubs_name_every_public_object() -> None:
    stub = (Path(gs.__file__).parent / "__init__.pyi").read_text()
    for name in gs.__all__:
        if name in TYPE_ALIASES:
            assert f"\n{name} = " in stub, name
            continue
        assert f"class {name}" in stub or f"def {name}" in stub or f"{name}:" in stub, name
    for cls in (gs.Grasp, gs.Analysis, gs.FingerResult, gs.BatchResult, gs.ConstantForceAnalysis):
        for attr in dir(cls):
            if not attr.startswith("_"):
                assert f"def {attr}(" in stub, f"{cls.__name__}.{attr} missing from the stubs"


def test_everything_public_has_a_docstring() -> None:
    for name in sorted(set(gs.__all__) - TYPE_ALIASES):
        obj = getattr(gs, name)
        if callable(obj):
            assert obj.__doc__, name
    for cls in (gs.Grasp, gs.Analysis, gs.FingerResult, gs.BatchResult, gs.ConstantForceAnalysis):
        for attr in dir(cls):
            if not attr.startswith("_"):
                assert getattr(cls, attr).__doc__, f"{cls.__name__}.{attr}"
