"""A sweep of the smoothing length on Dyka's bar into a pandas table: how
the error against the exact solution grows as h/dx leaves the
nearest-neighbour stencils (h/dx = 0.6) at C = 1.

    python examples/sweep_h_over_dx.py [--out DIR] [--dask]

prints the table and writes it to DIR/sweep_h_over_dx.csv (default DIR:
results/examples); with --dask the runs go to a local Dask cluster of two
workers instead of local threads.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

import taylor_sph as ts

ROOT = Path(__file__).resolve().parents[1]
H_OVER_DX = [0.6, 0.8, 1.0, 1.2, 1.5, 2.0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "examples")
    parser.add_argument("--dask", action="store_true", help="run on a local Dask cluster")
    args = parser.parse_args()
    scenario = ts.Scenario.from_toml(ROOT / "scenarios" / "dyka_bar.toml")
    vary = {"kernel.h_over_dx": H_OVER_DX}
    if args.dask:
        from dask.distributed import Client, LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
            with Client(cluster) as client:
                table = ts.sweep(scenario, vary, client=client)
    else:
        table = ts.sweep(scenario, vary)
    frame = pd.DataFrame(table)
    # The error at the last snapshot time (the columns name it as tsph does).
    last_error = [c for c in frame.columns if c.startswith("l2_velocity_error@")][-1]
    columns = ["kernel.h_over_dx", "status", "steps", last_error]
    print(frame[columns].to_string(index=False, formatters={last_error: "{:.3e}".format}))
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "sweep_h_over_dx.csv"
    frame.to_csv(path, index=False)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
