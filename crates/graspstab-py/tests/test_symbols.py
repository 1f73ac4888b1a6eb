"""The extension module keeps its BLAS/LAPACK routines private and links only the C
runtime (issue "Builds and runs on a bare machine").

The force optimiser's routines (`dgemm_`, `dsyevr_`, ...) are compiled into the module
(crates/graspstab-lapack). numpy loads its own BLAS into the same process: exported, ours
could interpose on it, or its on ours. The build hides them (`--exclude-libs`, build.rs);
here the module's dynamic symbol table (`nm -D --defined-only`) must not hold them, and
`ldd` must list no system BLAS, LAPACK or Fortran runtime. Skipped where the tool is
absent (or not on Linux)."""

from __future__ import annotations

import shutil
import subprocess
import sys

import numpy as np
import pytest

import graspstab as gs
from graspstab import _graspstab

from conftest import REPO

ROUTINES = [
    "dgemm_",
    "dsyrk_",
    "dsyr2k_",
    "dgemv_",
    "dsymv_",
    "dpotrf_",
    "dpotrs_",
    "dgesv_",
    "dsyevr_",
    "dgesdd_",
    "dgesvd_",
]

linux = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ELF only")


def _tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        pytest.skip(f"{name} is not available")
    return path


@linux
def test_the_module_exports_no_blas_or_lapack_symbol() -> None:
    out = subprocess.run(
        [_tool("nm"), "-D", "--defined-only", _graspstab.__file__],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    exported = {line.split()[-1] for line in out.splitlines() if line.strip()}
    assert "PyInit__graspstab" in exported, "nm output without the module's init"
    leaked = sorted(exported.intersection(ROUTINES))
    assert not leaked, f"the extension exports {leaked}: they would clash with numpy's BLAS"


@linux
def test_the_module_links_only_the_c_runtime() -> None:
    out = subprocess.run(
        [_tool("ldd"), _graspstab.__file__], check=True, capture_output=True, text=True
    ).stdout
    names = [line.split()[0].rsplit("/", 1)[-1] for line in out.splitlines() if line.strip()]
    runtime = ("linux-vdso", "ld-linux", "libc.so", "libm.so", "libgcc_s.so", "libpthread.so", "libdl.so", "librt.so")
    other = [n for n in names if not n.startswith(runtime)]
    assert not other, f"the extension links {other} besides the C runtime"


def test_the_optimiser_runs_beside_numpys_blas() -> None:
    # numpy's own BLAS/LAPACK is loaded and used in the same process, before and after the
    # optimiser's calls into ours (a PSD cone above 3x3: dsyevr, dpotrf, dgesdd).
    a = np.random.default_rng(3).standard_normal((40, 40))
    before = np.linalg.eigvalsh(a + a.T)
    g = gs.load(str(REPO / "examples" / "three-finger-prismatic.toml"))
    best = g.optimize()
    assert best.solver["status"] == "solved"
    assert abs(best.margin - 851.6417) < 1e-3
    np.testing.assert_array_equal(np.linalg.eigvalsh(a + a.T), before)
    u, s, vt = np.linalg.svd(a)
    np.testing.assert_allclose((u * s) @ vt, a, atol=1e-12)
