"""Logs: a run's MCAP read back into the arrays the run returned."""

import os

import numpy as np
import pytest

import formation


def test_a_recorded_run_reads_back(tmp_path, p0_short, p0_run):
    path = tmp_path / "run.mcap"
    recorded = formation.run(p0_short, log=path)
    np.testing.assert_array_equal(recorded.positions, p0_run.positions)
    log = formation.read_log(path)
    every = round(0.1 / p0_short.control_period)  # record_period = 0.1 s
    np.testing.assert_allclose(log.times, p0_run.times[::every], atol=1e-9)
    assert log.positions.shape == (len(log.times), 10, 3)
    np.testing.assert_array_equal(log.positions, p0_run.positions[::every])
    np.testing.assert_array_equal(log.velocities, p0_run.velocities[::every])
    np.testing.assert_array_equal(log.commands, p0_run.commands[::every])
    np.testing.assert_array_equal(log.disturbance_estimates, p0_run.disturbance_estimates[::every])
    assert log.saturated.shape == (len(log.times), 10) and log.saturated.dtype == bool
    assert log.terms and all(v.shape == log.positions.shape for v in log.terms.values())
    np.testing.assert_allclose(log.metrics["min_distance"], p0_run.series["min_distance"][::every])
    assert log.meta["scenario"] == p0_short.name


def test_logs_written_by_the_cli_read_back():
    path = os.environ.get("FORMATION_TEST_LOG")
    assert path, "set FORMATION_TEST_LOG to a run.mcap written by `formation run` (scripts/test does)"
    log = formation.read_log(path)
    assert log.positions.shape[1:] == (10, 3)
    assert len(log.times) > 10 and np.all(np.diff(log.times) > 0)


def test_unreadable_logs_raise_log_errors(tmp_path):
    with pytest.raises(formation.LogError, match="cannot read"):
        formation.read_log(tmp_path / "missing.mcap")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"\x89MCAP0\r\n garbage")
    with pytest.raises(formation.LogError):
        formation.read_log(junk)


def test_a_p2_log_carries_the_load_and_its_cables(tmp_path):
    p2 = formation.Scenario.shipped("p2_slung_load_transport").replace(duration=12.0)
    path = tmp_path / "p2.mcap"
    formation.run(p2, log=path)
    log = formation.read_log(path)
    p = log.payload
    assert p is not None
    assert p["load_position"].shape == p["load_reference"].shape == (len(log.times), 3)
    assert p["tensions"].shape == p["slack"].shape == (len(log.times), 4) and p["slack"].dtype == bool
    np.testing.assert_allclose(p["time"], log.times)
    # taut cables around the 0.6 kg load, the load near its reference
    assert np.all(p["tensions"] > 0) and not p["slack"].any()
    assert np.linalg.norm(p["load_position"] - p["load_reference"], axis=1).max() < 0.5


def test_a_log_without_a_load_has_no_payload(tmp_path, p0_short):
    path = tmp_path / "p0.mcap"
    formation.run(p0_short, log=path)
    assert formation.read_log(path).payload is None


def test_the_log_of_a_running_simulation_says_when_it_is_readable(tmp_path, p0_short):
    path = tmp_path / "run.mcap"
    sim = formation.Simulation(p0_short, log=path)
    sim.step(50)
    with pytest.raises(formation.LogError, match=r"still running.*`summary\(\)`"):
        formation.read_log(path)
    sim.summary()
    assert len(formation.read_log(path).times) == 5  # 0.5 s at the 0.1 s record period


def test_a_simulation_deleted_unsummarised_closes_its_log(tmp_path, p0_short):
    path = tmp_path / "run.mcap"
    sim = formation.Simulation(p0_short, log=path)
    sim.step(30)
    del sim
    assert len(formation.read_log(path).times) == 3


def test_two_runs_of_one_process_cannot_write_one_log(tmp_path, p0_short):
    path = tmp_path / "run.mcap"
    sim = formation.Simulation(p0_short, log=path)
    sim.step()
    with pytest.raises(formation.ArgumentError, match="`log`.*another run") as e:
        formation.run(p0_short, log=tmp_path / "." / "run.mcap")
    assert e.value.argument == "log"
    sim.summary()
    formation.run(p0_short, log=path)  # free again once the first is closed
    assert len(formation.read_log(path).times) == 30
