"""Scenarios: loading, dicts, round trips, the shipped list, and errors located as the CLI does."""

import copy
import math
import os
import subprocess

import pytest

import formation
from conftest import P0, REPO


def test_shipped_scenarios_are_listed_and_load():
    names = formation.scenarios()
    assert P0 in names
    for name in names:
        s = formation.Scenario.shipped(name)
        assert s.name and s.agent_count > 0
    with pytest.raises(KeyError):
        formation.Scenario.shipped("no_such_scenario")


@pytest.mark.skipif(not (REPO / "scenarios").is_dir(), reason="outside the repository")
def test_shipped_scenarios_are_the_repository_files():
    files = sorted(p.stem for p in (REPO / "scenarios").glob("*.toml"))
    assert formation.scenarios() == files
    for stem in files:
        text = (REPO / "scenarios" / f"{stem}.toml").read_text()
        assert formation.shipped_scenario_text(stem) == text
        assert formation.Scenario.from_file(REPO / "scenarios" / f"{stem}.toml") == formation.Scenario.shipped(stem)


def test_dict_and_toml_round_trip(p0):
    d = p0.to_dict()
    assert d["name"] == P0
    assert len(d["agents"]) == p0.agent_count == 10
    assert formation.Scenario.from_dict(d) == p0
    assert formation.Scenario(d) == p0
    assert formation.Scenario.from_toml(p0.to_toml()) == p0
    assert formation.Scenario.from_dict(formation.Scenario.from_dict(d).to_dict()).to_dict() == d


def test_a_dict_can_be_edited(p0):
    d = p0.to_dict()
    d["simulation"]["seed"] = 42
    d["agents"][0]["mass"] = 300.0
    s = formation.Scenario.from_dict(d)
    assert s.seed == 42
    assert s.to_dict()["agents"][0]["mass"] == 300.0
    assert s != p0
    assert p0.replace(seed=42, duration=1.0).seed == 42
    assert p0.replace(duration=1.0).duration == 1.0


def test_toml_errors_name_key_line_and_column(p0):
    text = p0.to_toml().replace("[simulation]\n", "[simulation]\nwarp_speed = 9\n", 1)
    with pytest.raises(formation.ScenarioError) as e:
        formation.Scenario.from_toml(text, name="mine.toml")
    line = text.splitlines().index("warp_speed = 9") + 1
    assert e.value.file == "mine.toml"
    assert e.value.line == line
    assert e.value.column == 1
    assert str(e.value).startswith(f"mine.toml:{line}:1: ")
    assert "warp_speed" in str(e.value)


@pytest.mark.parametrize(
    "edit, key",
    [
        (lambda d: d["agents"][2].__setitem__("mass", float("nan")), "agents[2].mass"),
        (lambda d: d["agents"][2].__setitem__("mass", -1.0), "agents[2].mass"),
        (lambda d: d["simulation"].__setitem__("control_period", float("inf")), "simulation.control_period"),
        (lambda d: d["simulation"].__setitem__("duration", "long"), "simulation.duration"),
        (lambda d: d.__setitem__("bogus", 1), "bogus"),
        (lambda d: d["agents"][0].__setitem__("position", [1.0, 2.0]), "agents[0].position"),
    ],
)
def test_malformed_dicts_raise_scenario_errors_with_the_key(p0, edit, key):
    d = copy.deepcopy(p0.to_dict())
    edit(d)
    with pytest.raises(formation.ScenarioError) as e:
        formation.Scenario.from_dict(d)
    assert e.value.key == key, str(e.value)
    assert isinstance(e.value, formation.FormationError)


@pytest.mark.parametrize(
    "bad",
    [{}, {"name": None}, {1: 2}, {"name": object()}, {"name": "x", "agents": [{"mass": 1j}]}, {"name": "x", "agents": 5}],
)
def test_garbage_dicts_raise_and_do_not_crash(bad):
    with pytest.raises((formation.ScenarioError, TypeError, ValueError)):
        formation.Scenario.from_dict(bad)


def test_a_self_referencing_dict_is_refused():
    d = {"name": "loop"}
    d["simulation"] = d
    with pytest.raises(ValueError):
        formation.Scenario.from_dict(d)


def test_missing_file_is_a_scenario_error(tmp_path):
    with pytest.raises(formation.ScenarioError) as e:
        formation.Scenario.from_file(tmp_path / "none.toml")
    assert "cannot read the scenario" in str(e.value)


def test_bad_overrides_are_refused(p0):
    for duration in (float("nan"), -1.0):
        with pytest.raises(formation.ScenarioError) as e:
            p0.replace(duration=duration)
        assert e.value.key == "simulation.duration"


def test_messages_are_the_command_lines(tmp_path, p0):
    assert os.environ.get("FORMATION_CLI"), "set FORMATION_CLI to the formation binary (scripts/test does)"
    path = tmp_path / "bad.toml"
    text = p0.to_toml().replace("mass = 205.0", "mass = -205.0", 1)
    assert text != p0.to_toml()
    path.write_text(text)
    cli = subprocess.run([os.environ["FORMATION_CLI"], "check", str(path)], capture_output=True, text=True)
    assert cli.returncode != 0
    with pytest.raises(formation.ScenarioError) as e:
        formation.Scenario.from_file(path)
    assert e.value.key == "agents[0].mass"
    assert cli.stderr.strip() == f"error: {e.value}"


def test_every_shipped_scenario_pickles_to_an_equal_scenario():
    import pickle

    for name in formation.scenarios():
        s = formation.Scenario.shipped(name)
        back = pickle.loads(pickle.dumps(s))
        assert back == s, name
        assert back.source == s.source


def _min_distance(scenario):
    return formation.run(scenario, duration=2.0).metrics["min_pairwise_distance"]


def test_a_pickled_scenario_runs_in_worker_processes_as_here(p0):
    from concurrent.futures import ProcessPoolExecutor
    import multiprocessing

    seeds = [p0.replace(seed=k) for k in range(3)]
    here = [_min_distance(s) for s in seeds]
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        there = list(pool.map(_min_distance, seeds))
    assert there == here


def test_replace_sets_key_paths(p0):
    s = p0.replace({"network.loss_probability": 0.25, "agents[*].mass": 15.0, "agents[2].mass": 14.0}, seed=9)
    d = s.to_dict()
    assert d["network"]["loss_probability"] == 0.25
    assert [a["mass"] for a in d["agents"]] == [15.0, 15.0, 14.0] + [15.0] * (p0.agent_count - 3)
    assert s.seed == 9 and s.source == p0.source
    assert p0.to_dict()["network"].get("loss_probability", 0.0) != 0.25, "the original is unchanged"
    assert p0.replace({}) == p0


def test_replace_refuses_a_bad_key_path_value_naming_it(p0):
    with pytest.raises(formation.ScenarioError) as e:
        p0.replace({"network.loss_probability": 1.5})
    assert e.value.key == "network.loss_probability" and e.value.argument == "changes"
    with pytest.raises(formation.ScenarioError) as e:
        p0.replace({"agents[99].mass": 1.0})
    assert "agents[99].mass" in str(e.value)
    with pytest.raises(formation.ArgumentError):
        p0.replace({3: 1.0})
