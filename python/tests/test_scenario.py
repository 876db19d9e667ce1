"""Scenarios from files, strings and dicts, with the checks and messages of tsph."""

from __future__ import annotations

import pickle

import pytest

import taylor_sph as ts


def test_a_file_a_string_and_a_dict_give_the_same_scenario(scenario_path):
    s = ts.Scenario.from_toml(scenario_path("dyka_bar.toml"))
    assert (s.dimension, s.name) == (1, "dyka-bar")
    assert s.snapshots == [1.0e-5, 3.0e-5, 6.0e-5, 1.0e-4]
    from_text = ts.Scenario.from_toml_str(s.to_toml())
    from_dict = ts.Scenario.from_dict(s.to_dict())
    assert from_text.to_dict() == from_dict.to_dict() == s.to_dict()
    assert s.to_dict()["bar"] == {"length": 0.1333, "particles": 41}
    body = ts.Scenario.from_toml(scenario_path("plane_p_wave.toml"))
    assert body.dimension == 2
    assert ts.Scenario.from_dict(body.to_dict()).dimension == 2


def test_with_values_sets_dotted_keys_as_set_does(scenario_path):
    s = ts.Scenario.from_toml(scenario_path("dyka_bar.toml"))
    t = s.with_values({"kernel.h_over_dx": 0.8, "right.type": "free", "bar.particles": 81})
    d = t.to_dict()
    assert d["kernel"]["h_over_dx"] == 0.8
    assert d["right"]["type"] == "free"
    assert d["bar"]["particles"] == 81
    assert s.to_dict()["kernel"]["h_over_dx"] == 0.6, "the original is unchanged"


def test_a_scenario_pickles_as_its_text(scenario_path):
    s = ts.Scenario.from_toml(scenario_path("damage_bar.toml"))
    back = pickle.loads(pickle.dumps(s))
    assert back.to_toml() == s.to_toml()
    assert back.path == s.path


@pytest.mark.parametrize(
    ("values", "key", "words"),
    [
        ({"kernel.h_over_dx": "wide"}, "kernel.h_over_dx", "invalid type"),
        ({"kernel.h_over_dxx": 0.8}, "kernel.h_over_dxx", "unknown field"),
        ({"material.densty": 1.0}, "material.densty", "unknown field"),
        ({"bar.particles": 2.5}, "bar.particles", "invalid type"),
    ],
)
def test_a_key_of_the_wrong_type_or_unknown_is_named(scenario_path, values, key, words):
    s = ts.Scenario.from_toml(scenario_path("dyka_bar.toml"))
    with pytest.raises(ts.ScenarioError) as e:
        s.with_values(values)
    assert e.value.key == key
    assert words in str(e.value)
    assert isinstance(e.value, ValueError)


def test_a_value_out_of_range_is_named_when_the_simulation_is_built(scenario_path):
    s = ts.Scenario.from_toml(scenario_path("dyka_bar.toml"))
    with pytest.raises(ts.ScenarioError) as e:
        ts.Simulation(s.with_values({"kernel.h_over_dx": -1.0}))
    assert e.value.key == "kernel.h_over_dx"
    assert "must be in (0.25, 10]" in str(e.value)
    with pytest.raises(ts.ScenarioError) as e:
        ts.Simulation(s.with_values({"time.courant": 1.2}))
    assert e.value.key == "time.courant"
    # The same run is allowed when asked for.
    ts.Simulation(s.with_values({"time.courant": 1.2}), allow_unstable=True)


def test_the_messages_are_those_of_the_command_line(tmp_path, tsph, scenario_path):
    text = scenario_path("dyka_bar.toml").read_text()
    for old, new, key in [
        ("h_over_dx = 0.6", "h_over_dx = -1.0", "kernel.h_over_dx"),
        ("particles = 41", 'particles = "many"', "bar.particles"),
        ("[left]", "[left]\nsliding = true", "left"),
    ]:
        path = tmp_path / "bad.toml"
        path.write_text(text.replace(old, new))
        cli = tsph("check", path, check=False)
        assert cli.returncode == 2
        with pytest.raises(ts.ScenarioError) as e:
            ts.Simulation(ts.Scenario.from_toml(path))
        assert cli.stderr.strip() == f"error: {e.value}"
        assert e.value.key is not None and e.value.key.startswith(key)


def test_a_missing_file_and_a_bad_dict_are_scenario_errors(tmp_path):
    with pytest.raises(ts.ScenarioError, match="cannot read the scenario file"):
        ts.Scenario.from_toml(tmp_path / "none.toml")
    with pytest.raises(ts.ScenarioError) as e:
        ts.Scenario.from_dict({"bar": {"length": 1.0}})
    assert "missing field" in str(e.value)
    with pytest.raises(ts.ScenarioError, match="not a scenario"):
        ts.Scenario.from_dict({"bar": {"length": None}})
