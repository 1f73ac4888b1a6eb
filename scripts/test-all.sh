#!/usr/bin/env bash
# The whole test suite: formatting, lints, Rust tests (unit, integration, doc), the
# Python wheel built with maturin into a fresh virtual environment and its pytest suite.
# Idempotent: installs what it needs (rustup components, Python packages) first.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== toolchain components"
rustup component add rustfmt clippy >/dev/null 2>&1 || true

echo "== system libraries"
# The force optimiser's conic solver (clarabel) needs LAPACK for its PSD cones: the
# system's OpenBLAS, which links libgfortran. Installed here when missing (CI runs as root
# on a fresh Debian machine).
need_blas() {
  ! ldconfig -p 2>/dev/null | grep -q 'libopenblas\.so ' ||
    [ "$(gcc -print-file-name=libgfortran.so)" = "libgfortran.so" ]
}
if need_blas; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libopenblas-dev gfortran >/dev/null
  else
    echo "OpenBLAS and libgfortran are required: sudo apt-get install libopenblas-dev gfortran" >&2
    exit 1
  fi
fi

echo "== cargo fmt --check"
cargo fmt --all -- --check

echo "== cargo clippy"
cargo clippy --workspace --all-targets --all-features -- -D warnings

echo "== cargo doc (rustdoc warnings are errors)"
# graspstab-py is left out: rustdoc 1.95 stops with an internal error on rust-numpy's
# intra-doc links; its API is documented by its Python docstrings and stubs.
RUSTDOCFLAGS="-D warnings" cargo doc --quiet --no-deps --all-features -p graspstab-core -p graspstab-cli

echo "== cargo test"
cargo test --workspace --all-features

# A mid-size run of the seeded verifier campaigns (3x the default: 600 random grasps and
# 300 sliding-heavy ones; 69 s on 2 cores shared at load 19, well under that on CI's; the
# same flags as above, so nothing is rebuilt).
# The long campaigns are run by hand: docs/verification.md.
echo "== random-grasp campaign, 600 + 300 cases"
GRASPSTAB_RANDOM_CASES=600 cargo test --workspace --all-features --test random_grasps

if [ -f crates/graspstab-py/pyproject.toml ]; then
  echo "== python wheel + pytest"
  VENV="${GRASPSTAB_VENV:-target/venv-test}"
  python3 -m venv "$VENV"
  VENV="$(cd "$VENV" && pwd)"
  WHEELS="$(mktemp -d)"
  "$VENV/bin/python" -m pip install --quiet --upgrade pip
  "$VENV/bin/python" -m pip install --quiet -r crates/graspstab-py/requirements-test.txt
  # The venv's bin on PATH: maturin runs its patchelf to bundle OpenBLAS into the wheel.
  # That repair rewrites the cached library in place (its OpenBLAS dependency renamed), so
  # a second build that does not relink cannot find it: remove it and let cargo relink.
  rm -f "${CARGO_TARGET_DIR:-target}"/{maturin,release,release/deps}/lib_graspstab*.so
  PATH="$VENV/bin:$PATH" "$VENV/bin/python" -m maturin build --release -m crates/graspstab-py/Cargo.toml -o "$WHEELS" --quiet
  "$VENV/bin/python" -m pip install --quiet --force-reinstall --no-deps "$WHEELS"/graspstab-*.whl
  # The suite reads the vectors in tests/vectors (or $GRASPSTAB_VECTORS) and compares
  # with the CLI that `cargo test` above just built (never an older release build).
  TARGET="${CARGO_TARGET_DIR:-target}"
  case "$TARGET" in /*) ;; *) TARGET="$(pwd)/$TARGET" ;; esac
  export GRASPSTAB_CLI="${GRASPSTAB_CLI:-$TARGET/debug/graspstab}"
  (cd crates/graspstab-py && "$VENV/bin/python" -m pytest -q tests)
  rm -rf "$WHEELS"
fi
echo "== all tests passed"
