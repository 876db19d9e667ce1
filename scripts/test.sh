#!/usr/bin/env bash
# The README's test command: the Rust tests, then the Python package's tests
# and examples. Needs only the Rust toolchain and Python 3 (with venv); what
# the Python tests need comes from PyPI into a virtual environment under
# target/ (made once, reused after).
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace --release

venv=target/test-venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
python="$venv/bin/python"
"$python" -m pip install --quiet --disable-pip-version-check -r python/requirements-test.txt
# Build the package from this checkout (maturin, as `pip install .` does for a
# user) and put it in the environment in place of any earlier build.
"$python" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps .
"$python" -m pytest -q python/tests
