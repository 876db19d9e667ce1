"""Dyka's bar with tsph and with PySPH at the same particle counts and time
steps, one thread each, measured in one run: time per real-particle step and the
relative L2 error of the velocity at t = 1e-4 s against the exact solution.

Run through run.sh, which makes the virtual environment. Prints a Markdown table
and writes the measurements as JSON to --out.
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(HERE))
from dyka_bar import T_END, relative_l2  # noqa: E402


def one_thread():
    env = dict(os.environ)
    env.update(RAYON_NUM_THREADS="1", OMP_NUM_THREADS="1")
    return env


def run_pysph(particles, courant, hdx, repeat):
    best = None
    for _ in range(repeat):
        out = subprocess.run(
            [sys.executable, str(HERE / "dyka_bar.py"), "--particles", str(particles),
             "--courant", str(courant), "--hdx", str(hdx)],
            check=True, capture_output=True, text=True, env=one_thread(),
        ).stdout
        r = json.loads(out.strip().splitlines()[-1])
        if best is None or r["solver_seconds"] < best["solver_seconds"]:
            best = r
    return best


def run_tsph(tsph, particles, courant, repeat):
    best = None
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as d:
            out = Path(d) / "run"
            subprocess.run(
                [tsph, "run", str(ROOT / "scenarios" / "dyka_bar.toml"),
                 "--set", f"bar.particles={particles}",
                 "--set", f"time.courant={courant}",
                 "--set", "output.probes=[]",
                 "--set", f"output.snapshots=[{T_END}]",
                 "--out", str(out), "--quiet"],
                check=True, capture_output=True, env=one_thread(),
            )
            summary = json.loads((out / "summary.json").read_text())
            with open(out / "snapshots.csv") as f:
                rows = list(csv.DictReader(f))
        x = np.array([float(r["x"]) for r in rows])
        v = np.array([float(r["v"]) for r in rows])
        t = float(rows[0]["t"])
        steps = summary["steps"]
        r = dict(
            code="tsph",
            particles=particles,
            courant=courant,
            h_over_dx=summary["h_over_dx"],
            steps=steps,
            t_end=t,
            solver_seconds=summary["wall_seconds"],
            seconds_per_particle_step=summary["wall_seconds"] / (steps * particles),
            # the same exact solution and norm as for PySPH ...
            l2_velocity_error=relative_l2(x, v, t),
            # ... and tsph's own, as a check of both
            l2_velocity_error_tsph=summary["snapshots"][-1]["l2_velocity_error"],
        )
        if best is None or r["solver_seconds"] < best["solver_seconds"]:
            best = r
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tsph", required=True, help="the tsph binary")
    parser.add_argument("--particles", type=int, nargs="+", default=[41, 161, 641, 2561])
    parser.add_argument("--courant", type=float, default=1.0)
    parser.add_argument(
        "--pysph-hdx", type=float, nargs="+", default=[1.3, 2.0],
        help="PySPH's h/dx: 1.3 is its usual; at 2.0 its kernel gradient is exact "
        "for linear fields on a uniform lattice, at 1.3 it is 2.2 %% too large",
    )
    parser.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    parser.add_argument("--out", type=Path, default=Path("peer.json"))
    args = parser.parse_args()
    rows = []
    for n in args.particles:
        runs = [run_tsph(args.tsph, n, args.courant, args.repeat)]
        runs += [run_pysph(n, args.courant, hdx, args.repeat) for hdx in args.pysph_hdx]
        for r in runs:
            rows.append(r)
            print(json.dumps(r), file=sys.stderr)
    args.out.write_text(json.dumps(rows, indent=2) + "\n")

    def pysph(n, hdx):
        return next(r for r in rows if r["code"] == "pysph" and r["particles"] == n
                    and r["h_over_dx"] == hdx)

    head = ["N", "steps", "tsph s / particle-step"]
    head += [f"PySPH h = {h} dx, s / particle-step (ratio)" for h in args.pysph_hdx]
    head += ["tsph L2 error (v)"] + [f"PySPH h = {h} dx, L2 error (v)" for h in args.pysph_hdx]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for n in args.particles:
        a = next(r for r in rows if r["code"] == "tsph" and r["particles"] == n)
        cells = [str(n), str(a["steps"]), f"{a['seconds_per_particle_step']:.2e}"]
        for h in args.pysph_hdx:
            b = pysph(n, h)
            ratio = b["seconds_per_particle_step"] / a["seconds_per_particle_step"]
            cells.append(f"{b['seconds_per_particle_step']:.2e} ({ratio:.0f})")
        cells.append(f"{a['l2_velocity_error']:.1e}")
        for h in args.pysph_hdx:
            e = pysph(n, h)["l2_velocity_error"]
            cells.append("diverged" if e is None else f"{e:.3f}")
        print("| " + " | ".join(cells) + " |")

if __name__ == "__main__":
    main()
