#!/usr/bin/env bash
# The whole test suite: formatting, lints, Rust tests (unit, integration, doc), the
# Python wheel built with maturin into a fresh virtual environment and its pytest suite.
# Idempotent: installs what it needs (rustup components, Python packages) first.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== toolchain components"
rustup component add rustfmt clippy >/dev/null 2>&1 || true

echo "== cargo fmt --check"
cargo fmt --all -- --check

echo "== cargo clippy"
cargo clippy --workspace --all-targets --all-features -- -D warnings

echo "== cargo test"
cargo test --workspace --all-features

if [ -f crates/graspstab-py/pyproject.toml ]; then
  echo "== python wheel + pytest"
  VENV="${GRASPSTAB_VENV:-target/venv-test}"
  python3 -m venv "$VENV"
  "$VENV/bin/python" -m pip install --quiet --upgrade pip
  "$VENV/bin/python" -m pip install --quiet -r crates/graspstab-py/requirements-test.txt
  "$VENV/bin/python" -m maturin build --release -m crates/graspstab-py/Cargo.toml -o target/wheels --quiet
  "$VENV/bin/python" -m pip install --quiet --force-reinstall --no-deps target/wheels/graspstab-*.whl
  (cd crates/graspstab-py && "../../$VENV/bin/python" -m pytest -q tests)
fi
echo "== all tests passed"
