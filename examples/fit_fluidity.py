"""A fit with scipy.optimize: the fluidity γ of the section 4.3 bar that
brings the damage at the fixed end, x = L, to the plateau of the paper's
Fig. 10, D = 0.94 at t = 1.5 ms (as `tsph fit scenarios/damage_bar.toml
--target damage@2.0:1.5e-3=0.94 --free material.fluidity=0.3:1.5`).

    python examples/fit_fluidity.py [--out DIR]

prints the fitted fluidity and writes it to DIR/fit_fluidity.json (default
DIR: results/examples).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

import taylor_sph as ts

ROOT = Path(__file__).resolve().parents[1]
TARGET_X, TARGET_T, TARGET_DAMAGE = 2.0, 1.5e-3, 0.94
BRACKET = (0.3, 1.5)  # 1/s


def damage_at_target(base: ts.Scenario, fluidity: float) -> float:
    """The damage of the probe at x = L at the first step at or after 1.5 ms."""
    sim = ts.Simulation(base.with_values({"material.fluidity": fluidity}))
    sim.run()
    probes = sim.probes()
    at_end = probes["x"] == TARGET_X
    t, damage = probes["t"][at_end], probes["damage"][at_end]
    # The relative margin keeps a step that lands on 1.5 ms up to round-off.
    return float(damage[np.searchsorted(t, TARGET_T * (1.0 - 1e-9))])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "examples")
    args = parser.parse_args()
    base = ts.Scenario.from_toml(ROOT / "scenarios" / "damage_bar.toml")
    fluidity, report = brentq(
        lambda g: damage_at_target(base, g) - TARGET_DAMAGE,
        *BRACKET,
        xtol=1e-9,
        full_output=True,
    )
    damage = damage_at_target(base, fluidity)
    print(
        f"material.fluidity = {fluidity:.7f} 1/s gives D = {damage:.7f} at x = {TARGET_X} m, "
        f"t = {TARGET_T} s (target {TARGET_DAMAGE}) after {report.function_calls} runs"
    )
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "fit_fluidity.json"
    result = {
        "fluidity": fluidity,
        "damage": damage,
        "target": TARGET_DAMAGE,
        "runs": report.function_calls,
        "converged": report.converged,
    }
    path.write_text(json.dumps(result, indent=2) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
