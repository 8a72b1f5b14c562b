"""A PettingZoo parallel environment over the simulator (``pip install formation[pettingzoo]``):
one agent per drone, each seeing only what that drone receives.

    from formation.pettingzoo import parallel_env
    env = parallel_env("p0_collision_free_formation", duration=5.0)
    observations, infos = env.reset(seed=1)
    actions = {a: env.action_space(a).sample() for a in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)

See python/README.md for the spaces, the rewards and the end of an episode.
"""

from __future__ import annotations

import functools
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

try:
    from gymnasium import spaces
    from pettingzoo import ParallelEnv
except ImportError as e:  # pragma: no cover - exercised only without the extra
    raise ImportError("formation.pettingzoo needs PettingZoo and Gymnasium: pip install formation[pettingzoo]") from e

from ._env import DIVERGENCE_REWARD, Episode, observation_vector, weigh
from ._formation import Scenario

__all__ = ["FormationParallelEnv", "parallel_env"]

#: numbers drawn for a scenario seed when ``reset`` is given none
SEED_SPACE = 2**31


def agent_name(i: int) -> str:
    """The agent name of drone ``i``."""
    return f"drone_{i}"


class FormationParallelEnv(ParallelEnv):
    """Every drone of ``scenario`` an agent (``drone_0`` .. ``drone_{N-1}``), all acting each
    control period.

    Each agent's observation is its own drone's vector (``formation._env.observation_vector``)
    built from ``Simulation.observation(i)`` alone: what that drone's controller is handed,
    its own state and the messages that reached it over the scenario's network (delayed,
    dropped, stale), never the true state of another drone. Its action is its own row of
    the commands, ``Box`` of shape (3,) or (4,) with that drone's bounds. Its reward is its
    own terms of the Gymnasium environment's reward (its formation error, its separation
    penalty against every other drone, its effort), with the same weights.

    Every agent is terminated together (a collision, a divergence) or truncated together
    (the scenario's duration); ``agents`` is then empty. An agent missing from ``actions``
    commands the centre of its box.
    """

    metadata: Dict[str, Any] = {"render_modes": [], "name": "formation_v0"}

    def __init__(
        self,
        scenario: Union[Scenario, str],
        *,
        duration: Optional[float] = None,
        reward_weights: Optional[Mapping[str, float]] = None,
        neighbours: int = 4,
        obstacles: int = 2,
        perturb: float = 0.0,
        collision_distance: Optional[float] = None,
        residual: bool = False,
        render_mode: Optional[str] = None,
    ) -> None:
        self.episode = Episode(scenario, duration=duration, neighbours=neighbours, obstacles=obstacles,
                               perturb=perturb, collision_distance=collision_distance,
                               reward_weights=reward_weights, residual=residual)
        self.possible_agents: List[str] = [agent_name(i) for i in range(self.episode.agents)]
        self.agents: List[str] = []
        self.render_mode = render_mode
        self._rng = np.random.default_rng()

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Box:
        return spaces.Box(low=-np.inf, high=np.inf, shape=(self.episode.layout.size,), dtype=np.float64)

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Box:
        i = self.possible_agents.index(agent)
        return spaces.Box(low=self.episode.low[i], high=self.episode.high[i], dtype=np.float64)

    def _observe(self) -> Dict[str, np.ndarray]:
        sim, layout = self.episode.sim, self.episode.layout
        return {a: observation_vector(sim.observation(i), i, layout) for i, a in enumerate(self.possible_agents)}

    def reset(self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
              ) -> Tuple[Dict[str, np.ndarray], Dict[str, Dict[str, Any]]]:
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        run_seed = seed if seed is not None else int(self._rng.integers(SEED_SPACE))
        self.episode.restart(run_seed, self._rng, (options or {}).get("perturb"))
        self.agents = list(self.possible_agents)
        self._last = self._observe()
        return dict(self._last), {a: {"seed": run_seed} for a in self.agents}

    def step(self, actions: Mapping[str, np.ndarray]):
        e = self.episode
        commands = e.centre.copy()
        for i, a in enumerate(self.possible_agents):
            if a in actions:
                commands[i] = np.asarray(actions[a], dtype=float)
        out = e.advance(commands)
        terms = out["terms"]
        if terms is None:
            rewards = np.full(e.agents, DIVERGENCE_REWARD)
        else:
            rewards = weigh(terms, e.weights)
            self._last = self._observe()
        live = list(self.agents)
        observations = {a: self._last[a] for a in live}
        index = {a: i for i, a in enumerate(self.possible_agents)}
        reward_of = {a: float(rewards[index[a]]) for a in live}
        terminations = {a: bool(out["terminated"]) for a in live}
        truncations = {a: bool(out["truncated"]) and not out["terminated"] for a in live}
        infos = {a: dict(out["info"]) for a in live}
        if out["terminated"] or out["truncated"]:
            self.agents = []
        return observations, reward_of, terminations, truncations, infos

    def state(self) -> np.ndarray:
        """The true state of the plant (``Simulation.state()``), for centralised critics."""
        return np.asarray(self.episode.sim.state())

    def render(self) -> None:
        return None

    def close(self) -> None:
        return None


def parallel_env(scenario: Union[Scenario, str], **kwargs: Any) -> FormationParallelEnv:
    """A :class:`FormationParallelEnv` of ``scenario`` (keyword arguments as its constructor's)."""
    return FormationParallelEnv(scenario, **kwargs)
