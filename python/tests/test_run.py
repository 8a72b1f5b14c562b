"""Whole runs: arrays, metrics and claims, determinism, and runs on several threads."""

import threading

import numpy as np
import pytest

import formation


def test_arrays_have_the_documented_shapes(p0_run, p0_short):
    r = p0_run
    steps = round(p0_short.duration / p0_short.control_period)
    assert r.times.shape == (steps,)
    for a in (r.positions, r.velocities, r.commands, r.disturbance_estimates):
        assert a.shape == (steps, 10, 3)
        assert a.dtype == np.float64
        assert np.isfinite(a).all()
    np.testing.assert_allclose(r.times, np.arange(steps) * p0_short.control_period, atol=1e-12)
    assert r.series["min_distance"].shape == (steps,)


def test_trajectories_start_at_the_scenario_and_move(p0_run, p0_short):
    start = np.array([a["position"] for a in p0_short.to_dict()["agents"]])
    np.testing.assert_array_equal(p0_run.positions[0], start)
    speeds = np.linalg.norm(p0_run.velocities, axis=2)
    assert (speeds > 20).all()
    travelled = p0_run.positions[-1] - p0_run.positions[0]
    assert (np.linalg.norm(travelled, axis=1) > 100).all()


def test_metrics_and_claims_are_measured(p0_run):
    r = p0_run
    assert r.metrics["min_pairwise_distance"]["distance"] == pytest.approx(r.series["min_distance"].min())
    ids = [c["id"] for c in r.claims]
    assert ids == ["P0-C1", "P0-C2", "P0-C3", "P0-C4"]
    c1 = r.claims[0]
    assert c1["measured"] == pytest.approx(r.series["min_distance"].min())
    assert c1["pass"] == (c1["measured"] > 10.0)
    assert c1["verdict"] == ("holds" if c1["pass"] else "fails")
    # P0-C4's window starts at 100 s: a 3 s run cannot evaluate it
    c4 = r.claims[3]
    assert (c4["verdict"], c4["reason"]) == ("not_evaluated", "window after t = 100 s is empty")
    s = r.summary
    assert s["claims_passed"] + s["claims_failed"] + s["claims_not_evaluated"] == 4
    assert s["status"] == {"state": "completed", "time": pytest.approx(3.0), "reason": None}
    assert r.all_claims_hold == (not any(c["regression"] for c in r.claims))


def test_a_seed_gives_the_same_run(p0_short):
    a = formation.run(p0_short, seed=3)
    b = formation.run(p0_short, seed=3)
    np.testing.assert_array_equal(a.positions, b.positions)
    assert a.summary == b.summary
    assert a.summary["seed"] == 3


def test_record_every_decimates(p0_short, p0_run):
    r = formation.run(p0_short, record_every=10)
    np.testing.assert_array_equal(r.positions, p0_run.positions[::10])
    with pytest.raises(ValueError):
        formation.run(p0_short, record_every=0)


def test_runs_on_several_threads_complete_and_match_serial(p0):
    scenario = p0.replace(duration=4.0)
    serial = [formation.run(scenario, seed=s) for s in (1, 2)]
    results = {}

    def work(seed):
        results[seed] = formation.run(scenario, seed=seed)

    threads = [threading.Thread(target=work, args=(s,)) for s in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for seed, expected in zip((1, 2), serial):
        np.testing.assert_array_equal(results[seed].positions, expected.positions)
        assert results[seed].summary == expected.summary


def test_full_thrust_from_python_is_cut_to_f_max_like_the_controllers_own(p0_short, p0_run):
    """P0's F_max bounds Python's commands as it bounds the controller's: around the same trim.

    From the same first state, the controller's command and Python's 1e6 N are both within F_max
    of the trim, so they are within 2 F_max of each other; and the drones do not diverge.
    """
    f_max = p0_short.to_dict()["controller"]["collision_free_formation"]["max_force"]
    sim = formation.Simulation(p0_short)
    thrust = np.zeros((10, 3))
    thrust[:, 0] = 1e6
    sim.step(commands=thrust)
    gap = np.linalg.norm(sim.commands() - p0_run.commands[0], axis=1)
    assert (gap <= 2 * f_max + 1e-6).all(), gap
    for _ in range(99):
        sim.step(commands=thrust)
    assert np.isfinite(sim.positions()).all()


def test_the_gil_is_released_while_rust_runs(p0):
    """A long run on a thread lets the main thread keep running Python meanwhile."""
    scenario = p0.replace(duration=60.0)
    done = threading.Event()
    outcome = []

    def work():
        outcome.append(formation.run(scenario, record_every=100))
        done.set()

    thread = threading.Thread(target=work)
    thread.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        done.wait(0.001)
    thread.join()
    assert outcome[0].times.shape == (60,)
    assert ticks > 20, f"the main thread ran only {ticks} times during the run"
