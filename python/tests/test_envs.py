"""The Gymnasium and PettingZoo environments: the APIs' own checkers, and what the spaces,
rewards and ends of an episode mean."""

import numpy as np
import pytest

# not skipped when missing: scripts/test installs both, and a broken install must fail here
import gymnasium  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402
from pettingzoo.test import parallel_api_test  # noqa: E402

import formation  # noqa: E402
from formation._env import OBSTACLE_WIDTH, OWN_WIDTH, TARGET_WIDTH, NEIGHBOUR_WIDTH  # noqa: E402
from formation.gym import ENV_ID, FormationEnv, shipped_env_id  # noqa: E402
from formation.pettingzoo import parallel_env  # noqa: E402

P0 = "p0_collision_free_formation"
P3 = "p3_fencing_manoeuvring_target_double_integrator"
P4 = "p4_delay_synchronization"
#: short episodes: 50 control periods on P0 and P3, 100 on P4
DURATIONS = {P0: 0.5, P3: 0.5, P4: 0.2}


@pytest.mark.parametrize("name", [P0, P3, P4])
def test_gymnasium_checker_passes(name):
    env = FormationEnv(name, duration=DURATIONS[name])
    check_env(env, skip_render_check=True)


@pytest.mark.parametrize("name", [P0, P3, P4])
def test_pettingzoo_parallel_api_test_passes(name):
    env = parallel_env(name, duration=DURATIONS[name])
    parallel_api_test(env, num_cycles=1000)


def test_registered_ids_make_the_environment():
    env = gymnasium.make(ENV_ID, scenario=P0, duration=0.2)
    obs, _ = env.reset(seed=3)
    assert obs.shape == (10, OWN_WIDTH + 4 * NEIGHBOUR_WIDTH)
    shipped = gymnasium.make(shipped_env_id(P4), duration=0.1)
    assert shipped.action_space.shape == (3, 4)
    assert shipped_env_id("p0_head_on") == "formation/P0HeadOn-v0"


def test_spaces_follow_the_plant_and_the_scenario():
    p0 = FormationEnv(P0, duration=0.2)
    assert p0.action_space.shape == (10, 3)
    p3 = FormationEnv(P3, duration=0.2, neighbours=2, obstacles=3)
    # the target and the obstacles appear only where the scenario has them
    assert p3.observation_space.shape == (4, OWN_WIDTH + 2 * NEIGHBOUR_WIDTH + TARGET_WIDTH + 3 * OBSTACLE_WIDTH)
    p4 = FormationEnv(P4, duration=0.2)
    low, high = p4.action_space.low, p4.action_space.high
    assert (low[:, 0] == 0).all() and (high[:, 0] > 0).all(), "thrust from zero to the rotors' maximum"
    np.testing.assert_array_equal(low[:, 1:], -high[:, 1:])


def test_an_episode_truncates_at_the_duration_and_replays_from_its_seed():
    env = FormationEnv(P0, duration=0.3)
    obs, _ = env.reset(seed=5)
    zero_like = (env.action_space.low + env.action_space.high) / 2
    steps, truncated, rewards = 0, False, []
    while not truncated:
        obs, r, terminated, truncated, info = env.step(zero_like)
        assert not terminated
        rewards.append(r)
        steps += 1
    assert steps == 30 and info["time"] == pytest.approx(0.3)
    again, _ = env.reset(seed=5)
    first, _ = FormationEnv(P0, duration=0.3).reset(seed=5)
    np.testing.assert_array_equal(again, first)
    assert all(r <= 0 for r in rewards)


def test_the_observation_is_what_the_drone_receives():
    """Neighbour slots hold the last received messages relative to the drone, not true states."""
    env = FormationEnv(P0, duration=1.0, neighbours=9)
    env.reset(seed=0)
    for _ in range(20):
        obs, *_ = env.step((env.action_space.low + env.action_space.high) / 2)
    sim = env.simulation
    seen = sim.observation(0)
    np.testing.assert_array_equal(obs[0, :3], seen["position"])
    slot = obs[0, OWN_WIDTH : OWN_WIDTH + NEIGHBOUR_WIDTH]
    assert slot[7] == 1.0 and slot[6] >= 0.0
    senders = {m["sender"] for m in seen["received"]}
    received = [m["position"] - seen["position"] for m in seen["received"] if m["sender"] != 0]
    assert any(np.allclose(slot[:3], r) for r in received)
    true_offsets = sim.positions()[1:] - sim.positions()[0]
    # P0's network delays messages: the received offset is not the true one
    assert not any(np.allclose(slot[:3], t) for t in true_offsets)
    masks = obs[0, OWN_WIDTH + 7 :: NEIGHBOUR_WIDTH][:9]
    assert masks.sum() == len(senders - {0})


def test_reward_weights_and_callable():
    def run(**kwargs):
        env = FormationEnv(P0, duration=0.1, **kwargs)
        env.reset(seed=1)
        return env.step(env.action_space.high)[1]

    base = run()
    assert base < 0
    assert run(reward_weights={"effort": 0.0, "formation": 0.0, "separation": 0.0}) == 0.0
    assert run(reward_weights={"effort": 1.0}) < base
    seen = {}

    def reward(env, terms):
        seen.update(terms)
        return 42.0

    assert run(reward=reward) == 42.0
    assert set(seen) == {"formation", "separation", "effort"} and seen["effort"].shape == (10,)
    with pytest.raises(ValueError):
        FormationEnv(P0, duration=0.1, reward_weights={"speed": 1.0})


def test_a_collision_terminates():
    env = FormationEnv(P0, duration=0.2, collision_distance=1e6)
    env.reset(seed=0)
    _, _, terminated, truncated, info = env.step(env.action_space.sample())
    assert terminated and info["collision"] and not truncated


def test_a_divergence_terminates_with_its_message():
    # full thrust and full torques tumble the quadrotors out of the plant's envelope
    env = FormationEnv(P4, duration=5.0)
    env.reset(seed=0)
    for _ in range(2500):
        _, reward, terminated, truncated, info = env.step(env.action_space.high)
        if terminated or truncated:
            break
    assert terminated and "diverged" in info and reward == formation._env.DIVERGENCE_REWARD


def test_reset_options_perturb_the_start():
    env = FormationEnv(P0, duration=0.2)
    plain, _ = env.reset(seed=2)
    moved, _ = env.reset(seed=2, options={"perturb": 5.0})
    shift = np.linalg.norm(moved[:, :3] - plain[:, :3], axis=1)
    assert (shift > 0).all() and shift.max() < 5.0 * 6
    again, _ = env.reset(seed=2, options={"perturb": 5.0})
    np.testing.assert_array_equal(again, moved)


def test_pettingzoo_agents_see_only_their_own_drone():
    env = parallel_env(P3, duration=0.3)
    observations, _ = env.reset(seed=4)
    sim = env.episode.sim
    for i, agent in enumerate(env.possible_agents):
        np.testing.assert_array_equal(observations[agent][:3], sim.observation(i)["position"])
        # the target reading comes from the drone's own sensing
        k = OWN_WIDTH + 4 * NEIGHBOUR_WIDTH
        np.testing.assert_allclose(observations[agent][k : k + 3], sim.observation(i)["target"] - sim.observation(i)["position"])
    steps = 0
    while env.agents:
        actions = {a: np.zeros(env.action_space(a).shape) for a in env.agents}
        _, rewards, terminations, truncations, _ = env.step(actions)
        steps += 1
    assert steps == 30 and all(truncations.values()) and not any(terminations.values())


@pytest.mark.parametrize("name", [P0, P3, P4])
def test_residual_mode_passes_the_checkers(name):
    check_env(FormationEnv(name, duration=DURATIONS[name], residual=True), skip_render_check=True)
    parallel_api_test(parallel_env(name, duration=DURATIONS[name], residual=True), num_cycles=1000)


def test_a_zero_residual_is_the_scenarios_own_run():
    scenario = formation.Scenario.shipped(P0).replace(seed=9, duration=0.3)
    native = formation.run(scenario)
    env = FormationEnv(scenario, residual=True)
    assert (env.action_space.high == 50.0).all(), "P0's residual box is +-F_max"
    env.reset(seed=9)
    # the run records the state at the start of each of its 30 periods
    for k in range(29):
        env.step(np.zeros(env.action_space.shape))
        np.testing.assert_array_equal(env.simulation.positions(), native.positions[k + 1])
    # a push adds to the controllers' thrust
    pushed = FormationEnv(scenario, residual=True)
    pushed.reset(seed=9)
    push = np.zeros(pushed.action_space.shape)
    push[:, 0] = 50.0
    for _ in range(29):
        pushed.step(push)
    ahead = np.linalg.norm(pushed.simulation.velocities(), axis=1) - np.linalg.norm(native.velocities[29], axis=1)
    assert ahead.mean() > 0, "the residual thrust adds to the controllers' (within F_max around trim)"


def test_residuals_and_commands_together_are_refused():
    sim = formation.Simulation(formation.Scenario.shipped(P0).replace(duration=0.1))
    with pytest.raises(formation.CommandError):
        sim.step(commands=np.zeros((10, 3)), residuals=np.zeros((10, 3)))
    with pytest.raises(formation.CommandError):
        sim.step(residuals=np.zeros((9, 3)))
    sim.step(residuals=np.zeros((10, 3)))
    assert sim.steps_done == 1
