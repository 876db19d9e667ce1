#!/usr/bin/env bash
# Dyka's bar with tsph and PySPH side by side (docs/performance.md, "A peer").
#
# Makes a virtual environment with PySPH from PyPI (nothing of PySPH is kept in
# this repository), builds tsph, and runs bench/peers/pysph/compare.py, which
# prints a Markdown table and writes peer.json into the output directory.
#
#   bench/peers/pysph/run.sh [OUT_DIR] [compare.py options, e.g. --particles 41 161]
#
# The environment goes to $PYSPH_VENV (default ~/.cache/taylor-sph/pysph-venv)
# and is reused. PySPH 1.0b2 builds from source against Cython < 3.1 (it fails
# with newer); its first run compiles its kernels (under ~/.pysph), the timed
# runs reuse them. Needs python3 with venv, a C compiler and network access to
# PyPI.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
out="${1:-$root/results/peer-pysph}"
shift || true
venv="${PYSPH_VENV:-$HOME/.cache/taylor-sph/pysph-venv}"

if ! "$venv/bin/python" -c "import pysph" 2>/dev/null; then
    echo "making $venv with PySPH ..." >&2
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --upgrade pip wheel setuptools
    "$venv/bin/pip" install --quiet "cython<3.1" numpy mako cyarray compyle pytools beaker
    "$venv/bin/pip" install --quiet --no-build-isolation pysph
fi
"$venv/bin/python" -c "import pysph, cython, numpy; print('PySPH', pysph.__version__, 'Cython', cython.__version__, 'NumPy', numpy.__version__)" >&2

cargo build --release --quiet -p tsph --manifest-path "$root/Cargo.toml"
mkdir -p "$out"
# One PySPH run first, to compile its kernels outside the timed runs.
"$venv/bin/python" "$here/dyka_bar.py" --particles 41 >/dev/null
"$venv/bin/python" "$here/compare.py" --tsph "$root/target/release/tsph" --out "$out/peer.json" "$@" | tee "$out/peer.md"
