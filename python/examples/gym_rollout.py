"""Rollouts of the Gymnasium and PettingZoo environments with policies that train nothing:
uniform random commands, the centre of the action box, and a zero residual on top of the
scenario's own controllers (its native run), on a short P0 episode.

    pip install formation[gym]
    python python/examples/gym_rollout.py [scenario] [duration]

Prints each policy's return (the sum of the rewards, see python/README.md) and how the
episode ended.
"""

import sys

import numpy as np

from formation.gym import FormationEnv
from formation.pettingzoo import parallel_env


def rollout(env, policy, seed):
    """Runs one episode of ``env`` with ``policy(obs)``; returns (return, steps, last info)."""
    obs, _ = env.reset(seed=seed)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        if terminated or truncated:
            return total, steps, info


def main():
    scenario = sys.argv[1] if len(sys.argv) > 1 else "p0_collision_free_formation"
    duration = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
    env = FormationEnv(scenario, duration=duration)
    env.action_space.seed(0)
    centre = (env.action_space.low + env.action_space.high) / 2
    for name, policy in [("random", lambda obs: env.action_space.sample()), ("box centre", lambda obs: centre)]:
        total, steps, info = rollout(env, policy, seed=0)
        end = "diverged" if "diverged" in info else "collision" if info.get("collision") else "duration"
        print(f"{name:>10}: return {total:12.2f} over {steps} steps (end: {end}, closest pair {info.get('min_distance', float('nan')):.1f} m)")

    residual = FormationEnv(scenario, duration=duration, residual=True)
    total, steps, info = rollout(residual, lambda obs: np.zeros(residual.action_space.shape), seed=0)
    print(f"{'zero residual':>10}: return {total:12.2f} over {steps} steps (the scenario's own controllers)")

    # the same scenario with one agent per drone, each seeing only its own messages
    agents = parallel_env(scenario, duration=duration)
    agents.reset(seed=0)
    returns = dict.fromkeys(agents.possible_agents, 0.0)
    while agents.agents:
        actions = {a: agents.action_space(a).sample() for a in agents.agents}
        _, rewards, _, _, _ = agents.step(actions)
        for a, r in rewards.items():
            returns[a] += r
    print("per-drone returns (random):", np.round(list(returns.values()), 2))


if __name__ == "__main__":
    main()
