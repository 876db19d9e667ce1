"""What a run costs from Python against the same run from `tsph`, and what
`fields()` costs on a large bar (docs/performance.md, "From Python").

    python bench/python/run_vs_tsph.py [--rounds 7] [--particles 100001]
        [--end 1e-5] [--plane NX NY] [--fields-particles 1000001]
        [--fields-calls 31]

The run: the section 4.3 bar (scenarios/damage_bar.toml) with `--particles`
real particles to `--end` seconds (1e-5 s is 1938 steps at 1e5 particles);
with `--plane NX NY`, the plane P wave (scenarios/plane_p_wave.toml) of NX
by NY real particles to `--end` instead (2e-3 s is 465 steps at 1001 by 101).
Each round runs it once with `tsph run` (the solver's time, the
`wall_seconds` of its summary.json) and once through `Simulation.run()`
(timed around the call: the thread, the signal checks and the records
included), alternating which goes first; the medians and their ratio are
printed. Then `fields()` of a built bar of `--fields-particles` particles,
called `--fields-calls` times, alternating with NumPy copying the same
columns (`ndarray.copy()`), which is what a copy of the state costs here;
then each of the two `--fields-calls` times in a loop whose every result
replaces the one before, as a notebook's loop over steps has it.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

import taylor_sph as ts

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "damage_bar.toml"
PLANE = ROOT / "scenarios" / "plane_p_wave.toml"


def values(particles: object, end: float) -> dict[str, object]:
    key = "bar.particles" if isinstance(particles, int) else "body.particles"
    return {key: particles, "time.end": end, "output.snapshots": [end]}


def tsph_seconds(tsph: Path, scenario: Path, particles: object, end: float, out: Path) -> float:
    sets = [f"--set={k}={json.dumps(v)}" for k, v in values(particles, end).items()]
    subprocess.run(
        [str(tsph), "run", str(scenario), "--quiet", "--force", "--out", str(out), *sets],
        check=True,
    )
    return json.loads((out / "summary.json").read_text())["wall_seconds"]


def python_seconds(scenario: Path, particles: object, end: float) -> float:
    sim = ts.Simulation(ts.Scenario.from_toml(scenario).with_values(values(particles, end)))
    start = time.perf_counter()
    sim.run()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--particles", type=int, default=100_001)
    parser.add_argument("--end", type=float, default=1e-5)
    parser.add_argument("--plane", type=int, nargs=2, metavar=("NX", "NY"))
    parser.add_argument("--fields-particles", type=int, default=1_000_001)
    parser.add_argument("--fields-calls", type=int, default=31)
    parser.add_argument(
        "--tsph", type=Path, default=Path(os.environ.get("TSPH", ROOT / "target/release/tsph"))
    )
    args = parser.parse_args()
    scenario, particles = (PLANE, list(args.plane)) if args.plane else (SCENARIO, args.particles)
    runs: dict[str, list[float]] = {"tsph": [], "python": []}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        for k in range(args.rounds):
            order = ["tsph", "python"] if k % 2 == 0 else ["python", "tsph"]
            for who in order:
                if who == "tsph":
                    runs[who].append(tsph_seconds(args.tsph, scenario, particles, args.end, out))
                else:
                    runs[who].append(python_seconds(scenario, particles, args.end))
    cli, py = (statistics.median(runs[w]) for w in ("tsph", "python"))
    print(f"run of {scenario.name}, {particles} particles to {args.end:g} s, medians of {args.rounds}:")
    for who in ("tsph", "python"):
        print(f"  {who:7} {statistics.median(runs[who]):.4f} s  (all: "
              + ", ".join(f"{s:.4f}" for s in runs[who]) + ")")
    print(f"  python / tsph = {py / cli:.4f}")
    sim = ts.Simulation(
        ts.Scenario.from_toml(SCENARIO).with_values(values(args.fields_particles, 1e-6))
    )
    # The reference: NumPy copying as many arrays of as many values.
    sources = [column.copy() for column in sim.fields().values()]
    calls = {
        "fields()": sim.fields,
        "numpy copies": lambda: [c.copy() for c in sources],
    }
    # Alternating, each result freed before the other side's call.
    times: dict[str, list[float]] = {who: [] for who in calls}
    for _ in range(args.fields_calls):
        for who, call in calls.items():
            fields, spent = timed(call)
            times[who].append(spent)
            del fields
    print(f"{len(sources)} columns of {sim.particles} values, {args.fields_calls} calls alternating:")
    report(times)
    # As a loop in a notebook has it: each result replaces the one before.
    times = {who: [] for who in calls}
    for who, call in calls.items():
        fields = None
        for _ in range(args.fields_calls):
            fields, spent = timed(call)
            times[who].append(spent)
        del fields
    print(f"the same, {args.fields_calls} calls of each in a loop, each replacing the one before:")
    report(times)


def timed(call: Callable[[], object]) -> tuple[object, float]:
    """What `call` returns, and the seconds it took."""
    start = time.perf_counter()
    result = call()
    return result, time.perf_counter() - start


def report(times: dict[str, list[float]]) -> None:
    for who, spent in times.items():
        print(
            f"  {who:13} median {statistics.median(spent) * 1e3:.2f} ms, "
            f"min {min(spent) * 1e3:.2f} ms, max {max(spent) * 1e3:.2f} ms"
        )


if __name__ == "__main__":
    sys.exit(main())
