"""Stepping: the same run as `formation.run`, Python commands through the same plant, observations."""

import numpy as np
import pytest

import formation


def test_stepping_reproduces_run(p0_short, p0_run):
    sim = formation.Simulation(p0_short)
    assert sim.agent_count == 10
    np.testing.assert_array_equal(sim.positions(), p0_run.positions[0])
    sim.step()
    np.testing.assert_array_equal(sim.commands(), p0_run.commands[0])
    np.testing.assert_array_equal(sim.positions(), p0_run.positions[1])
    sim.step(9)
    assert sim.steps_done == 10
    assert sim.time == pytest.approx(0.1)
    np.testing.assert_array_equal(sim.positions(), p0_run.positions[10])
    np.testing.assert_array_equal(sim.velocities(), p0_run.velocities[10])
    np.testing.assert_array_equal(sim.disturbance_estimates(), p0_run.disturbance_estimates[9])
    assert sim.state().shape == (60,)
    np.testing.assert_array_equal(sim.state().reshape(10, 6)[:, :3], sim.positions())


def test_python_commands_drive_the_same_plant(p0_short, p0_run):
    """Replaying the Rust controllers' commands from Python gives the Rust trajectory exactly."""
    sim = formation.Simulation(p0_short)
    for k in range(50):
        sim.step(commands=p0_run.commands[k])
        np.testing.assert_array_equal(sim.positions(), p0_run.positions[k + 1])
    sim.step(commands=p0_run.commands[50].tolist())
    np.testing.assert_array_equal(sim.positions(), p0_run.positions[51])


def test_other_commands_change_the_trajectory(p0_short, p0_run):
    sim = formation.Simulation(p0_short)
    thrust = p0_run.commands[0].copy()
    thrust[:, 0] += 500.0
    for _ in range(20):
        sim.step(commands=thrust)
    ahead = np.linalg.norm(sim.velocities(), axis=1) - np.linalg.norm(p0_run.velocities[20], axis=1)
    assert (ahead > 0).all()


@pytest.mark.parametrize(
    "commands",
    [np.zeros((9, 3)), np.zeros((10, 2)), np.zeros(30), [[1, 2, 3]], "fast", np.full((10, 3), np.nan), np.full((10, 3), np.inf)],
)
def test_bad_commands_raise_and_leave_the_simulation_usable(p0_short, commands):
    sim = formation.Simulation(p0_short)
    with pytest.raises(formation.CommandError):
        sim.step(commands=commands)
    assert sim.steps_done == 0
    sim.step()
    assert sim.steps_done == 1


def test_observation_is_local_and_delayed(p0_short):
    sim = formation.Simulation(p0_short)
    sim.step(50)
    obs = sim.observation(5)
    assert obs["time"] == pytest.approx(0.5)
    np.testing.assert_array_equal(obs["position"], sim.positions()[5])
    senders = sorted(m["sender"] for m in obs["received"])
    assert senders == [0, 4]  # the P0 topology: 4 -> 5 and 0 -> 5 (2 s delay)
    late = next(m for m in obs["received"] if m["sender"] == 0)
    assert late["weight"] == 5.0
    assert late["stamp"] <= obs["time"] - 2.0  # the 2 s link: nothing sent since t = 0 has arrived
    near = next(m for m in obs["received"] if m["sender"] == 4)
    assert obs["time"] - 1.0 < near["stamp"] <= obs["time"]  # the decaying 0.2 e^{-0.4 t} s delay
    for s in obs["sensed"]:
        j = s["id"]
        np.testing.assert_allclose(s["relative_position"], sim.positions()[5] - sim.positions()[j])
    before = sim.positions()
    sim.step()
    assert not np.array_equal(before, sim.positions())
    with pytest.raises(IndexError):
        sim.observation(10)


def test_summary_ends_the_simulation(p0_short):
    sim = formation.Simulation(p0_short, duration=0.5)
    assert sim.steps_total == 50
    sim.step(50)
    assert sim.finished
    summary = sim.summary()
    assert summary["simulated_time"] == pytest.approx(0.5)
    assert summary["status"]["state"] == "completed"
    with pytest.raises(RuntimeError):
        sim.step()


def test_a_summary_before_the_end_is_interrupted_and_passes_no_claim(p0_short):
    sim = formation.Simulation(p0_short, duration=0.5)
    sim.step(10)
    summary = sim.summary()
    assert summary["status"]["state"] == "interrupted"
    assert summary["status"]["time"] == pytest.approx(0.1)
    assert summary["claims_passed"] == 0
    assert all(c["verdict"] == "not_evaluated" and not c["pass"] for c in summary["claims"])


def test_quadrotor_commands_are_thrust_and_three_torques():
    """P4's quadrotor takes (N, 4) rows; replaying the Rust commands gives the Rust trajectory."""
    scenario = formation.Scenario.shipped("p4_table4_uncompensated").replace(duration=0.2)
    native = formation.Simulation(scenario)
    driven = formation.Simulation(scenario)
    for _ in range(20):
        native.step()
        commands = native.commands()
        assert commands.shape == (3, 4)
        driven.step(commands=commands)
        np.testing.assert_array_equal(driven.positions(), native.positions())
    with pytest.raises(formation.CommandError, match=r"\(3, 4\)"):
        driven.step(commands=np.zeros((3, 3)))


def test_quadrotor_thrust_beyond_the_rotors_is_clamped_by_the_plant():
    scenario = formation.Scenario.shipped("p4_table4_uncompensated").replace(duration=0.2)
    sim = formation.Simulation(scenario)
    commands = np.zeros((3, 4))
    commands[:, 0] = 1e6
    sim.step(10, commands=None)
    before = sim.velocities()[:, 2].copy()
    sim.step(commands=commands)
    # max thrust is thrust_to_weight (2) times the weight: at most 1 g up beyond hover per period
    dv = sim.velocities()[:, 2] - before
    assert (dv <= 9.81 * 0.002 * 1.01).all(), dv


def test_stepping_stops_at_the_end_and_then_raises():
    """`step(n)` past the end does the periods left, not more; a finished run refuses a step."""
    sim = formation.Simulation(formation.Scenario.shipped("p0_collision_free_formation"), duration=1.0)
    assert sim.steps_total == 100
    assert sim.step(2000) == pytest.approx(1.0)
    assert sim.steps_done == 100 and sim.time == pytest.approx(1.0) and sim.finished
    with pytest.raises(formation.SimulationError, match="the run is over: 100 of 100"):
        sim.step()
    with pytest.raises(formation.SimulationError, match="the run is over"):
        sim.step(commands=np.zeros((10, 3)))
    assert sim.step(0) == pytest.approx(1.0)
    assert sim.steps_done == 100
    assert sim.summary()["simulated_time"] == pytest.approx(1.0)


def test_stepping_to_the_end_in_pieces_matches_a_run(p0_short, p0_run):
    sim = formation.Simulation(p0_short)
    while not sim.finished:
        sim.step(7)
    assert sim.steps_done == sim.steps_total == len(p0_run.times)
    np.testing.assert_array_equal(sim.commands(), p0_run.commands[-1])
    assert sim.summary() == p0_run.summary
