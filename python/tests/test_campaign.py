"""formation.campaign: the rows of `formation campaign`, here or as Ray tasks."""

import os
import subprocess
import sys

import pytest

import formation
from formation import _formation

from conftest import P0, REPO

pandas = pytest.importorskip("pandas")

#: a small grid: 2 loss values x 2 seeds of 2 s
VARY = {"network.loss_probability": [0, 0.3]}
SEEDS = 2
DURATION = 2.0


def _without_wall_time(frame):
    return frame.drop(columns=["wall_time_s"])


@pytest.fixture(scope="module")
def local(p0):
    return formation.campaign(p0, VARY, seeds=SEEDS, duration=DURATION, jobs=2)


def test_local_rows_are_the_command_lines(tmp_path, local):
    assert os.environ.get("FORMATION_CLI"), "set FORMATION_CLI to the formation binary (scripts/test does)"
    out = tmp_path / "cli"
    cli = subprocess.run(
        [
            os.environ["FORMATION_CLI"],
            "campaign",
            str(REPO / "scenarios" / f"{P0}.toml"),
            "--vary",
            "network.loss_probability=0,0.3",
            "--seeds",
            str(SEEDS),
            "--duration",
            str(DURATION),
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
    )
    assert cli.returncode == 0, cli.stderr
    from_cli = formation.read_campaign_csv(out / "campaign.csv")
    assert list(local.columns) == list(from_cli.columns)
    pandas.testing.assert_frame_equal(_without_wall_time(local), _without_wall_time(from_cli))


def test_rows_are_in_grid_order_seed_fastest(p0, local):
    assert list(local["run"]) == list(range(4))
    assert list(local["point"]) == [0, 0, 1, 1]
    assert list(local["seed"]) == [p0.seed, p0.seed + 1] * 2
    assert list(local["network.loss_probability"]) == [0, 0, 0.3, 0.3]
    assert set(local["status"]) == {"completed"}


def _timeless(lines):
    """CSV lines without their last cell, the wall time."""
    return [line.rsplit(",", 1)[0] for line in lines]


def test_any_split_of_the_grid_gives_the_same_lines(p0):
    vary = list(VARY.items())
    runs, _ = _formation.campaign_plan(p0, vary, seeds=SEEDS, duration=DURATION)
    args = dict(seeds=SEEDS, duration=DURATION, jobs=1)
    whole = _formation.campaign_rows(p0, vary, start=0, stop=runs, **args)
    parts = [_formation.campaign_rows(p0, vary, start=a, stop=min(a + 3, runs), **args) for a in range(0, runs, 3)]
    assert _timeless([line for part in parts for line in part]) == _timeless(whole)


def test_ranges_as_on_the_command_line(p0):
    frame = formation.campaign(p0, {"network.loss_probability": "0:0.2:3"}, duration=0.5)
    assert list(frame["network.loss_probability"]) == [0, 0.1, 0.2]
    one = formation.campaign(p0, {"network.loss_probability": 0.1}, duration=0.5)
    assert list(one["network.loss_probability"]) == [0.1]


def test_a_real_local_ray_gives_the_local_rows(p0, local):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        chunked = formation.campaign(p0, VARY, seeds=SEEDS, duration=DURATION, backend="ray", chunk_size=1)
        default = formation.campaign(p0, VARY, seeds=SEEDS, duration=DURATION, backend="ray")
    finally:
        ray.shutdown()
    pandas.testing.assert_frame_equal(_without_wall_time(chunked), _without_wall_time(local))
    pandas.testing.assert_frame_equal(_without_wall_time(default), _without_wall_time(local))


def test_missing_pandas_is_named(monkeypatch, p0):
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(formation.MissingDependencyError) as e:
        formation.campaign(p0, VARY, duration=DURATION)
    assert isinstance(e.value, formation.FormationError) and isinstance(e.value, ImportError)
    assert "pandas" in str(e.value) and "formation[campaign]" in str(e.value)


def test_a_bad_key_is_refused_naming_it(p0):
    with pytest.raises(formation.ScenarioError) as e:
        formation.campaign(p0, {"network.no_such_key": [1, 2]}, duration=DURATION)
    assert e.value.key == "network.no_such_key"
    assert "network.no_such_key" in str(e.value)
    with pytest.raises(formation.ScenarioError) as e:
        formation.campaign(p0, {"network.loss_probability": [0.1, 1.5]}, duration=DURATION)
    assert e.value.key == "network.loss_probability"


def test_bad_arguments_are_refused(p0):
    with pytest.raises(formation.ArgumentError):
        formation.campaign(p0, VARY, backend="dask")
    with pytest.raises(formation.ScenarioError):
        formation.campaign(p0, {"network.loss_probability": []})



def test_ctrl_c_stops_a_local_campaign():
    from test_threads_and_interrupts import ENDLESS, INTERRUPT_WITHIN, interrupt

    out, took = interrupt(
        f"""
        print("ready", flush=True)
        try:
            formation.campaign(P0, {{"network.loss_probability": [0, 0.1]}}, seeds=2, jobs=2, duration={ENDLESS})
            print("returned")
        except KeyboardInterrupt:
            print("interrupted")
        """,
        ready="ready",
    )
    assert out.split() == ["interrupted"]
    assert took < INTERRUPT_WITHIN
