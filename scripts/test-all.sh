#!/usr/bin/env bash
# The whole test suite: formatting, lints, Rust tests (unit, integration, doc), the
# Python wheel built with maturin into a fresh virtual environment and its pytest suite.
# Idempotent: installs what it needs (rustup components, Python packages) first.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== toolchain components"
rustup component add rustfmt clippy >/dev/null 2>&1 || true

# No system package is needed: the force optimiser's BLAS/LAPACK routines come from
# crates/graspstab-lapack (Rust). The opt-in system OpenBLAS is built last, below.

echo "== cargo fmt --check"
cargo fmt --all -- --check

echo "== cargo clippy"
cargo clippy --workspace --all-targets --all-features -- -D warnings
# --all-features turns on graspstab-lapack/system-blas, which leaves out its own routines:
# lint them too.
cargo clippy -p graspstab-lapack --all-targets -- -D warnings

echo "== cargo doc (rustdoc warnings are errors)"
# graspstab-py is left out: rustdoc 1.95 stops with an internal error on rust-numpy's
# intra-doc links; its API is documented by its Python docstrings and stubs.
RUSTDOCFLAGS="-D warnings" cargo doc --quiet --no-deps --all-features -p graspstab-core -p graspstab-cli
RUSTDOCFLAGS="-D warnings" cargo doc --quiet --no-deps -p graspstab-lapack

echo "== cargo test"
# Every feature of the core is on (the CLI and the Python crate enable them all) except
# graspstab-lapack/system-blas: --all-features would link the system's OpenBLAS.
cargo test --workspace

# The core alone with its default features (no file format, optimiser, drawing ...):
# the test targets that need a feature declare it (required-features) and are skipped.
echo "== cargo test -p graspstab-core (default features)"
cargo test -p graspstab-core

# A mid-size run of the seeded verifier campaigns (3x the default: 600 random grasps and
# 300 sliding-heavy ones; 69 s on 2 cores shared at load 19, well under that on CI's; the
# same flags as above, so nothing is rebuilt).
# The long campaigns are run by hand: docs/verification.md.
echo "== random-grasp campaign, 600 + 300 cases"
GRASPSTAB_RANDOM_CASES=600 cargo test --workspace --test random_grasps

if [ -f crates/graspstab-py/pyproject.toml ]; then
  echo "== python wheel + pytest"
  VENV="${GRASPSTAB_VENV:-target/venv-test}"
  python3 -m venv "$VENV"
  VENV="$(cd "$VENV" && pwd)"
  WHEELS="$(mktemp -d)"
  "$VENV/bin/python" -m pip install --quiet --upgrade pip
  "$VENV/bin/python" -m pip install --quiet -r crates/graspstab-py/requirements-test.txt
  "$VENV/bin/python" -m maturin build --release -m crates/graspstab-py/Cargo.toml -o "$WHEELS" --quiet
  # The wheel bundles no native library (no graspstab.libs/): the extension links only
  # the C runtime (tests/test_symbols.py checks its symbols and libraries).
  "$VENV/bin/python" - "$WHEELS"/graspstab-*.whl <<'PY'
import sys, zipfile
names = zipfile.ZipFile(sys.argv[1]).namelist()
native = [n for n in names if ".libs/" in n or (n.endswith(".so") and "_graspstab" not in n)]
assert not native, f"the wheel bundles native libraries: {native}"
PY
  "$VENV/bin/python" -m pip install --quiet --force-reinstall --no-deps "$WHEELS"/graspstab-*.whl
  # The suite reads the vectors in tests/vectors (or $GRASPSTAB_VECTORS) and compares
  # with the CLI that `cargo test` above just built (never an older release build).
  TARGET="${CARGO_TARGET_DIR:-target}"
  case "$TARGET" in /*) ;; *) TARGET="$(pwd)/$TARGET" ;; esac
  export GRASPSTAB_CLI="${GRASPSTAB_CLI:-$TARGET/debug/graspstab}"
  (cd crates/graspstab-py && "$VENV/bin/python" -m pytest -q tests)
  rm -rf "$WHEELS"
fi
# The opt-in system BLAS/LAPACK (graspstab-lapack/system-blas), after everything else so
# that no default build sees the system library: the CLI type-checks with it, and
# graspstab-lapack's tests check the system's OpenBLAS itself (they call the routines
# through the same Fortran declarations clarabel uses), which also proves it links.
echo "== system OpenBLAS (opt-in feature graspstab-lapack/system-blas)"
cargo check --quiet -p graspstab-cli --features graspstab-lapack/system-blas
have_openblas() { ldconfig -p 2>/dev/null | grep -q 'libopenblas\.so '; }
if ! have_openblas && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libopenblas-dev >/dev/null || true
fi
if have_openblas; then
  cargo test --quiet -p graspstab-lapack --features system-blas
else
  echo "skipped linking and testing the system OpenBLAS: libopenblas.so not found and not installable here (needs root and apt-get; Debian: libopenblas-dev)"
fi
echo "== all tests passed"
