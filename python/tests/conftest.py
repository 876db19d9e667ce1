"""Shared fixtures: the repository's scenarios and the `tsph` binary that the
Rust tests built, to compare the package with the command line."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


def tsph_binary() -> Path:
    """`$TSPH`, else the release build of the workspace."""
    path = Path(os.environ.get("TSPH", ROOT / "target" / "release" / "tsph"))
    if not path.is_file():
        raise RuntimeError(f"{path}: no tsph binary; build it with `cargo build --release -p tsph`")
    return path


@pytest.fixture
def tsph():
    """Runs `tsph` with the given arguments; returns the completed process."""

    def run(*args: object, check: bool = True) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [str(tsph_binary()), *map(str, args)],
            capture_output=True,
            text=True,
            check=check,
        )

    return run


@pytest.fixture
def scenario_path():
    """The path of a scenario of the repository, by file name."""
    return lambda name: SCENARIOS / name
