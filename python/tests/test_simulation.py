"""Runs through the package: exact to round-off where theory says so, the
same records as `tsph run`, the GIL released, Ctrl-C at a whole step."""

from __future__ import annotations

import _thread
import faulthandler
import json
import signal
import threading

import numpy as np
import pytest

import taylor_sph as ts

# Round-off: each step rounds O(1e-16) relatively; 152 steps and four
# reflections stay far below this bound (as the Rust exactness tests).
ROUND_OFF = 1e-10

BAR_COLUMNS = ["t", "x", "sigma", "v", "eps", "kappa", "damage"]
BODY_COLUMNS = [
    "t", "x", "y", "vx", "vy", "sxx", "syy", "sxy", "szz", "exx", "eyy", "exy", "kappa", "damage",
]


def dyka(scenario_path, **values):
    s = ts.Scenario.from_toml(scenario_path("dyka_bar.toml"))
    return s.with_values(values) if values else s


def test_dykas_bar_at_courant_one_is_exact_to_round_off(scenario_path):
    sim = ts.Simulation(dyka(scenario_path))
    sim.run()
    assert sim.done and sim.steps == sim.total_steps == 152
    f, e = sim.fields(), sim.exact_fields()
    assert list(e) == ["t", "x", "sigma", "v"]
    np.testing.assert_array_equal(f["x"], e["x"])
    for name in ("v", "sigma"):
        scale = np.max(np.abs(e[name]))
        assert scale > 0
        assert np.max(np.abs(f[name] - e[name])) <= ROUND_OFF * scale, name
    for snap in sim.summary()["snapshots"]:
        assert snap["l2_velocity_error"] <= ROUND_OFF
        assert snap["energy_error"] <= ROUND_OFF


def test_fields_are_float64_arrays_of_the_real_particles(scenario_path):
    sim = ts.Simulation(dyka(scenario_path))
    f = sim.fields()
    assert list(f) == BAR_COLUMNS
    for column in f.values():
        assert column.dtype == np.float64 and column.shape == (41,)
    np.testing.assert_allclose(f["x"], np.linspace(0.0, 0.1333, 41), rtol=0, atol=1e-15)
    assert np.all(f["t"] == 0.0)
    body = ts.Simulation(ts.Scenario.from_toml(scenario_path("plane_p_wave.toml")))
    g = body.fields()
    assert list(g) == BODY_COLUMNS
    assert {c.shape for c in g.values()} == {(body.particles,)}
    assert all(c.dtype == np.float64 for c in g.values())


def test_fields_reuse_only_memory_that_nothing_holds(scenario_path):
    """The arrays of `fields()` reuse the memory of freed ones (which the
    speed of `bench/python/run_vs_tsph.py` shows, not this test): an array
    kept, or a view of one whose dict is gone, keeps its values through later
    calls and steps, and a later call holds the new values."""
    sim = ts.Simulation(dyka(scenario_path))
    sim.advance(5)
    kept = sim.fields()
    before = {name: column.copy() for name, column in kept.items()}
    viewed = sim.fields()
    view = viewed["sigma"][3:9]
    view_before = view.copy()
    del viewed
    sim.fields()  # freed at once
    sim.advance(5)
    now = sim.fields()
    for name, column in kept.items():
        np.testing.assert_array_equal(column, before[name])
    np.testing.assert_array_equal(view, view_before)
    fresh = ts.Simulation(dyka(scenario_path))
    fresh.advance(10)
    for name, column in fresh.fields().items():
        np.testing.assert_array_equal(now[name], column)
    assert not np.array_equal(now["v"], kept["v"])
    now["sigma"][:] = 1.0  # the caller's memory until freed, not the state
    np.testing.assert_array_equal(sim.fields()["sigma"], fresh.fields()["sigma"])


def read_csv(path):
    names = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, j] for j, name in enumerate(names)}


@pytest.mark.parametrize("name", ["damage_bar.toml", "plane_p_wave.toml", "solid_p_wave.toml"])
def test_probes_snapshots_and_summary_are_those_tsph_run_writes(tmp_path, tsph, scenario_path, name):
    out = tmp_path / "out"
    tsph("run", scenario_path(name), "--quiet", "--out", out)
    sim = ts.Simulation(ts.Scenario.from_toml(scenario_path(name)))
    sim.run()
    for table, records in [("probes.csv", sim.probes()), ("snapshots.csv", sim.snapshots())]:
        written = read_csv(out / table)
        assert list(written) == list(records), table
        for column in written:
            # The files hold every digit: the same numbers, to the bit.
            np.testing.assert_array_equal(written[column], records[column], err_msg=table)
    expected = json.loads((out / "summary.json").read_text())
    summary = sim.summary()
    for s in expected["snapshots"]:
        s.pop("file", None)
    for d in (expected, summary):
        d.pop("wall_seconds")
    assert summary == expected


def test_a_solid_gives_the_z_columns_and_its_p_wave_is_the_planes(scenario_path):
    """A body of 3 dimensions: `fields()` has z, vz, szz, sxz, syz and the
    strains; its P wave along x is the plane P wave's, line by line, to
    round-off (both are the bar of the P-wave modulus)."""
    scenario = ts.Scenario.from_toml(scenario_path("solid_p_wave.toml"))
    assert scenario.dimension == 3
    solid = ts.Simulation(scenario)
    plane = ts.Simulation(ts.Scenario.from_toml(scenario_path("plane_p_wave.toml")))
    solid.advance(60)
    plane.advance(60)
    s, p = solid.fields(), plane.fields()
    assert list(s)[:13] == "t x y z vx vy vz sxx syy szz sxy sxz syz".split()
    assert len(s["z"]) == 101 * 11 * 11
    line = (s["y"] == 0.05) & (s["z"] == 0.05)
    row = p["y"] == 0.05
    np.testing.assert_array_equal(s["x"][line], p["x"][row])
    scale = np.abs(p["sxx"]).max()
    assert scale > 1e4
    np.testing.assert_allclose(s["sxx"][line], p["sxx"][row], rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(s["vx"][line], p["vx"][row], rtol=0, atol=1e-12)
    for across in ["vy", "vz", "sxy", "sxz", "syz"]:
        assert np.abs(s[across]).max() <= 1e-12 * max(scale, 1.0), across


def test_advance_takes_steps_and_stops_at_the_end(scenario_path):
    sim = ts.Simulation(dyka(scenario_path))
    sim.advance(10)
    assert (sim.steps, sim.done) == (10, False)
    assert sim.summary()["status"] == "in progress"
    assert sim.t == pytest.approx(10 * sim.dt, rel=1e-12)
    sim.advance(0)
    assert sim.steps == 10
    sim.advance(10_000)
    assert (sim.steps, sim.done) == (152, True)
    whole = ts.Simulation(dyka(scenario_path))
    whole.run()
    for name, column in whole.fields().items():
        np.testing.assert_array_equal(sim.fields()[name], column, err_msg=name)
    for name, column in whole.probes().items():
        np.testing.assert_array_equal(sim.probes()[name], column, err_msg=name)


def test_a_diverged_run_raises_with_its_last_good_state(scenario_path):
    s = ts.Scenario.from_toml(scenario_path("stability_bar.toml"))
    s = s.with_values({"time.courant": 1.5, "kernel.h_over_dx": 0.6})
    sim = ts.Simulation(s, allow_unstable=True)
    with pytest.raises(ts.RunError) as e:
        sim.run()
    assert "diverged at step" in str(e.value)
    assert 0 < e.value.step < sim.total_steps
    assert e.value.step == sim.steps
    assert all(np.all(np.isfinite(c)) for c in e.value.state.values())
    for name, column in sim.fields().items():
        np.testing.assert_array_equal(e.value.state[name], column, err_msg=name)
    assert sim.summary()["status"] == "failed"
    sim.run()  # nothing left to run: the failed state stays
    assert sim.steps == e.value.step


def test_a_saved_run_loads_and_goes_on_to_the_same_bits(tmp_path, scenario_path):
    s = ts.Scenario.from_toml(scenario_path("damage_bar.toml"))
    whole = ts.Simulation(s)
    whole.run()
    part = ts.Simulation(s)
    part.advance(300)
    path = tmp_path / "run.tsph"
    part.save(path)
    loaded = ts.Simulation.load(path)
    assert loaded.steps == 300
    loaded.run()
    for mine, theirs in [(loaded.fields(), whole.fields()), (loaded.probes(), whole.probes())]:
        for name in theirs:
            np.testing.assert_array_equal(mine[name], theirs[name], err_msg=name)
    path.write_bytes(path.read_bytes()[:100])
    with pytest.raises(ts.CheckpointError, match="truncated"):
        ts.Simulation.load(path)
    with pytest.raises(ValueError, match="complete"):
        whole.save(tmp_path / "done.tsph")


def test_a_save_replaces_a_checkpoint_whole_and_leaves_no_other_file(tmp_path, monkeypatch, scenario_path):
    sim = ts.Simulation(ts.Scenario.from_toml(scenario_path("damage_bar.toml")))
    monkeypatch.chdir(tmp_path)
    sim.advance(10)
    sim.save("run.tsph")  # a bare file name: the current directory
    sim.advance(10)
    sim.save("run.tsph")
    assert [p.name for p in tmp_path.iterdir()] == ["run.tsph"]
    assert ts.Simulation.load("run.tsph").steps == 20
    with pytest.raises(OSError, match="cannot write the checkpoint of step 20"):
        sim.save(tmp_path / "no such directory" / "run.tsph")


def stepped_run(scenario_path):
    """A bar of 401 particles and its run of 400 steps or more."""
    sim = ts.Simulation(dyka(scenario_path, **{"bar.particles": 401}))
    assert sim.total_steps >= 400
    return sim


@pytest.fixture
def sigint_seen():
    """An event set by SIGINT's handler in the calling thread, which then
    raises KeyboardInterrupt as Python's own handler does."""
    seen = threading.Event()

    def handler(signum, frame):
        seen.set()
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, handler)
    yield seen
    signal.signal(signal.SIGINT, previous)


@pytest.fixture
def no_hang():
    """A test that hangs fails after five minutes, with the threads' stacks."""
    faulthandler.dump_traceback_later(300, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


def test_a_progress_callable_sees_every_step_and_its_exception_stops_the_run(scenario_path):
    sim = stepped_run(scenario_path)
    seen = []

    def stop_at_50(step, total):
        seen.append((step, total))
        if step == 50:
            raise ValueError("enough")

    with pytest.raises(ValueError, match="enough"):
        sim.run(progress=stop_at_50)
    assert seen == [(k, sim.total_steps) for k in range(1, 51)]
    assert sim.steps == 50 and not sim.done
    sim.advance(10, progress=lambda step, total: seen.append((step, total)))
    assert seen[50:] == [(k, sim.total_steps) for k in range(51, 61)]
    with pytest.raises(TypeError, match="progress: expected True, False or a callable"):
        sim.run(progress="yes")


def test_the_gil_is_released_while_a_run_steps(scenario_path, no_hang):
    # The stepping thread takes the GIL for the callable at every step, which
    # it could not while the calling thread held it; at step 10 the callable
    # waits for another thread, which runs meanwhile.
    sim = stepped_run(scenario_path)
    go, ran = threading.Event(), threading.Event()
    waited = []

    def other():
        go.wait()
        ran.set()

    def at_step_10(step, total):
        if step == 10:
            go.set()
            waited.append(ran.wait(timeout=60))

    thread = threading.Thread(target=other)
    thread.start()
    sim.run(progress=at_step_10)
    thread.join()
    assert waited == [True]
    assert sim.done


def test_ctrl_c_stops_a_run_at_a_whole_step_and_run_goes_on(scenario_path, sigint_seen, no_hang):
    sim = stepped_run(scenario_path)
    at = sim.total_steps // 3

    def ctrl_c_at(step, total):
        # Ctrl-C at a known step, held until the calling thread has seen it.
        if step == at:
            _thread.interrupt_main()
            assert sigint_seen.wait(timeout=60), "the calling thread never looked"

    with pytest.raises(KeyboardInterrupt):
        sim.run(progress=ctrl_c_at)
    assert sim.steps == at and not sim.done
    assert sim.t == pytest.approx(at * sim.dt, rel=1e-9)
    sim.run()
    assert sim.done
    whole = stepped_run(scenario_path)
    whole.run()
    for name, column in whole.fields().items():
        np.testing.assert_array_equal(sim.fields()[name], column, err_msg=name)
