"""The VTK files of a body, read as ParaView's users read them: meshio opens
every `.vtu` that `snapshots.pvd` lists, and finds the lattice's points and
quadrilaterals and the fields of `snapshots.csv` at the same time, to the bit."""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree

import meshio
import numpy as np
import pandas as pd


def test_meshio_reads_every_snapshot_of_a_body_with_the_csv_fields(tsph, scenario_path, tmp_path):
    out = tmp_path / "run"
    tsph("run", scenario_path("plane_p_wave.toml"), "--out", out, "-q")
    nx, ny = 101, 11
    csv = pd.read_csv(out / "snapshots.csv")
    datasets = ElementTree.parse(out / "snapshots.pvd").getroot().iter("DataSet")
    times = []
    for dataset in datasets:
        t = float(dataset.get("timestep"))
        times.append(t)
        mesh = meshio.read(out / dataset.get("file"))
        rows = csv[csv["t"] == t]
        assert len(rows) == nx * ny
        assert mesh.points.shape == (nx * ny, 3)
        np.testing.assert_array_equal(mesh.points[:, 0], rows["x"].to_numpy())
        np.testing.assert_array_equal(mesh.points[:, 1], rows["y"].to_numpy())
        assert [block.type for block in mesh.cells] == ["quad"]
        assert mesh.cells[0].data.shape == ((nx - 1) * (ny - 1), 4)
        assert mesh.cells[0].data.max() == nx * ny - 1
        velocity = mesh.point_data["velocity"]
        np.testing.assert_array_equal(velocity[:, 0], rows["vx"].to_numpy())
        np.testing.assert_array_equal(velocity[:, 1], rows["vy"].to_numpy())
        for field in ["sxx", "syy", "sxy", "szz"]:
            # One component per point: meshio gives a column.
            values = mesh.point_data[field]
            assert values.shape == (nx * ny, 1)
            np.testing.assert_array_equal(values[:, 0], rows[field].to_numpy())
    # The scenario's two snapshots, in order, and nothing else in the CSV.
    assert len(times) == 2 and times == sorted(times)
    assert sorted(set(csv["t"])) == times
