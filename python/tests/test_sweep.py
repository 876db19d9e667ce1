"""Sweeps from Python: on local threads and on a Dask cluster, the table of
`tsph sweep`."""

from __future__ import annotations

import csv
import math

import pytest

import taylor_sph as ts

VARY = {"kernel.h_over_dx": [0.6, 0.8], "time.courant": [0.5, 1.0, 1.2]}


def tsph_table(tmp_path, tsph, scenario):
    out = tmp_path / "sweep"
    tsph(
        "sweep", scenario, "--quiet", "--out", out,
        "--vary", "kernel.h_over_dx=0.6,0.8", "--vary", "time.courant=0.5,1.0,1.2",
    )
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return {name: [row[name] for row in rows] for name in rows[0]}


def assert_same_table(mine, theirs):
    assert list(mine) == list(theirs)
    for name, cells in theirs.items():
        assert len(mine[name]) == len(cells), name
        if name == "wall_seconds":
            continue
        for value, cell in zip(mine[name], cells):
            if name == "status":
                assert value == cell
            elif cell == "":
                assert value is None, name
            else:
                # Every digit is in the file: equal to the bit.
                assert float(value) == float(cell), (name, value, cell)


def test_a_sweep_on_threads_is_the_table_of_tsph_sweep(tmp_path, tsph, scenario_path):
    scenario = scenario_path("dyka_bar.toml")
    table = ts.sweep(ts.Scenario.from_toml(scenario), VARY, threads=2)
    assert table["status"].count("completed") == 4
    assert all(s.startswith("refused: ") for s in table["status"][2::3])
    assert isinstance(table["steps"][0], int)
    assert_same_table(table, tsph_table(tmp_path, tsph, scenario))


def test_a_sweep_on_a_dask_cluster_is_the_same_table(tmp_path, tsph, scenario_path):
    import dask.distributed as distributed
    scenario = scenario_path("dyka_bar.toml")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        table = ts.sweep(ts.Scenario.from_toml(scenario), VARY, client=client)
    assert_same_table(table, tsph_table(tmp_path, tsph, scenario))


def test_every_combination_is_checked_before_any_run(scenario_path):
    s = ts.Scenario.from_toml(scenario_path("dyka_bar.toml"))
    with pytest.raises(ts.ScenarioError) as e:
        ts.sweep(s, {"kernel.h_over_dx": [0.6, "wide"]})
    assert e.value.key == "kernel.h_over_dx"


def test_a_sweep_of_a_body_has_its_columns(scenario_path):
    s = ts.Scenario.from_toml(scenario_path("plane_p_wave.toml"))
    table = ts.sweep(s, {"kernel.h_over_dx": [0.6]})
    assert "first_failure_y" in table
    assert table["status"] == ["completed"]
    assert not math.isnan(table["dt"][0])
