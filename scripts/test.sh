#!/usr/bin/env bash
# Every test of the project, from a fresh clone: Rust formatting, lints and tests, then the
# Python package built and installed into a fresh virtual environment and tested with pytest.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (all targets, -D warnings)"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "cargo doc (rustdoc warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked --quiet

step "cargo test --workspace"
cargo test --workspace --locked

step "Python: fresh venv, pip install .[test], ruff, pytest"
venv="${AUV_TEST_VENV:-target/test-venv}"
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet ".[test]" ruff
"$venv/bin/ruff" check python tests scripts examples/python bench
"$venv/bin/ruff" format --check python tests scripts examples/python bench
# The installed package is what is tested: the source tree keeps it under python/, which is
# not on sys.path.
"$venv/bin/python" -m pytest -q tests

step "benchmark, quick mode: auv.simulate and the scipy loop take the same steps (no timings)"
"$venv/bin/python" bench/headline.py --quick
