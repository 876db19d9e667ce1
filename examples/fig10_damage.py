"""The paper's Fig. 10: damage at the fixed end x = L of the section 4.3 bar
against time, with the parameters the paper states and with the fluidity that
brings the damage at 1.5 ms to the paper's plateau, D = 0.94.

    python examples/fig10_damage.py [--out DIR]

writes DIR/fig10_damage.png (default DIR: results/examples) and prints the
damage at 1.016 ms and 1.5 ms of each curve.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: a file, no window
import matplotlib.pyplot as plt
import numpy as np

import taylor_sph as ts

ROOT = Path(__file__).resolve().parents[1]
# The fluidity that `tsph fit` (and examples/fit_fluidity.py) finds for
# D(L, 1.5 ms) = 0.94; docs/paper-reproduction.md.
FITTED_FLUIDITY = 0.6671
PAPER_PLATEAU = 0.94


def damage_at_the_end(scenario: ts.Scenario) -> tuple[np.ndarray, np.ndarray]:
    """The time (s) and the damage of the probe at x = L = 2 m."""
    sim = ts.Simulation(scenario)
    sim.run()
    probes = sim.probes()
    at_end = probes["x"] == 2.0
    return probes["t"][at_end], probes["damage"][at_end]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "examples")
    args = parser.parse_args()
    stated = ts.Scenario.from_toml(ROOT / "scenarios" / "damage_bar.toml")
    curves = {
        f"stated, γ = {stated.to_dict()['material']['fluidity']:g} 1/s": stated,
        f"fitted, γ = {FITTED_FLUIDITY} 1/s": stated.with_values(
            {"material.fluidity": FITTED_FLUIDITY}
        ),
    }
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for label, scenario in curves.items():
        t, damage = damage_at_the_end(scenario)
        ax.plot(t * 1e3, damage, label=label)
        at = {ms: np.interp(ms * 1e-3, t, damage) for ms in (1.016, 1.5)}
        print(f"{label}: D(L) = {at[1.016]:.4f} at 1.016 ms, {at[1.5]:.4f} at 1.5 ms")
    ax.axhline(PAPER_PLATEAU, color="grey", linestyle=":", label="the paper's D = 0.94")
    ax.set_xlabel("t (ms)")
    ax.set_ylabel("damage D at x = L")
    ax.set_title("Section 4.3: damage at the fixed end (Fig. 10)")
    ax.legend()
    ax.grid(alpha=0.3)
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "fig10_damage.png"
    fig.savefig(path, dpi=120, bbox_inches="tight")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
