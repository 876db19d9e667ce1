"""The scripts of examples/, run as a user runs them, each checked against
what `tsph` finds or what the paper reproduction states."""

from __future__ import annotations

import csv
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run_example(name: str, out: Path) -> str:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / name), "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_fig10_draws_the_damage_at_the_fixed_end(tmp_path):
    stdout = run_example("fig10_damage.py", tmp_path)
    png = (tmp_path / "fig10_damage.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 10_000
    found = re.findall(r"D\(L\) = ([0-9.]+) at 1\.016 ms, ([0-9.]+) at 1\.5 ms", stdout)
    assert len(found) == 2, stdout
    stated, fitted = ([float(d) for d in pair] for pair in found)
    # Stated parameters: x = L fails (D = 1) at 0.61 ms (docs/paper-reproduction.md).
    assert stated == [1.0, 1.0]
    # The fitted fluidity, rounded to 4 digits, is at the paper's plateau at
    # 1.5 ms, and below it at 1.016 ms (0.7832 in the reproduction).
    assert abs(fitted[1] - 0.94) < 1e-3
    assert 0.75 < fitted[0] < 0.82


def test_the_sweep_of_h_over_dx_is_the_table_of_tsph_sweep(tmp_path, tsph, scenario_path):
    run_example("sweep_h_over_dx.py", tmp_path / "py")
    out = tmp_path / "cli"
    tsph(
        "sweep", scenario_path("dyka_bar.toml"), "--quiet", "--out", out,
        "--vary", "kernel.h_over_dx=0.6,0.8,1.0,1.2,1.5,2.0",
    )
    def rows(path):
        with open(path, newline="") as f:
            return list(csv.DictReader(f))

    mine, theirs = rows(tmp_path / "py" / "sweep_h_over_dx.csv"), rows(out / "sweep.csv")
    assert len(mine) == len(theirs) == 6
    for a, b in zip(mine, theirs):
        assert list(a) == list(b)
        for name in b:
            if name in ("wall_seconds", "status") or b[name] == "":
                assert name == "wall_seconds" or a[name] == b[name], name
            else:
                # pandas writes floats with repr: every digit, the same number.
                assert float(a[name]) == float(b[name]), name
    assert {row["status"] for row in mine} == {"completed"}


def test_the_scipy_fit_finds_the_fluidity_of_tsph_fit(tmp_path, tsph, scenario_path):
    run_example("fit_fluidity.py", tmp_path / "py")
    mine = json.loads((tmp_path / "py" / "fit_fluidity.json").read_text())
    out = tmp_path / "cli"
    tsph(
        "fit", scenario_path("damage_bar.toml"), "--out", out,
        "--target", "damage@2.0:1.5e-3=0.94", "--free", "material.fluidity=0.3:1.5",
    )
    theirs = json.loads((out / "fit.json").read_text())
    assert mine["converged"]
    # brentq stops within 1e-9 of a root; the bisection of tsph fit within
    # 1e-6 of its bracket (1.2e-6 here): the two agree to their sum.
    assert mine["fluidity"] == pytest.approx(theirs["value"], abs=1.2e-6 + 1e-9)
    assert mine["damage"] == pytest.approx(0.94, abs=1e-6)
