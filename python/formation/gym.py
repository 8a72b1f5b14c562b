"""Gymnasium environments over the simulator (``pip install formation[gym]``).

``FormationEnv(scenario)`` is one centralised agent commanding every drone::

    import gymnasium as gym
    import formation.gym  # registers the ids below
    env = gym.make("formation/Formation-v0", scenario="p0_collision_free_formation", duration=5.0)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Registered ids: ``formation/Formation-v0`` (give ``scenario=``), and one per shipped
scenario, e.g. ``formation/P0CollisionFreeFormation-v0``. See python/README.md for the
spaces, the reward and the termination.
"""

from __future__ import annotations

from typing import Any, Callable, Dict, Mapping, Optional, Tuple, Union

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - exercised only without the extra
    raise ImportError("formation.gym needs Gymnasium: pip install formation[gym]") from e

from ._env import DIVERGENCE_REWARD, Episode, weigh
from ._formation import Scenario, scenarios

__all__ = ["FormationEnv", "ENV_ID", "shipped_env_id"]

#: the id of the environment that takes any ``scenario=``
ENV_ID = "formation/Formation-v0"

#: numbers drawn for a scenario seed when ``reset`` is given none
SEED_SPACE = 2**31


class FormationEnv(gymnasium.Env):
    """Every drone of ``scenario`` commanded at once, each control period.

    ``scenario``: a :class:`formation.Scenario`, a shipped name or a TOML path;
    ``duration`` [s] overrides the scenario's (an episode is truncated there).

    Action: ``Box(low, high)`` of shape (N, 3), or (N, 4) on the quadrotor, in the plant's
    own input variables (``Simulation.step(commands=)``), with the bounds of
    ``Simulation.command_bounds()``; actions are clipped to it, then pass the controller's and
    the plant's own limits, as an on-board controller's commands do.

    ``residual=True``: the scenario's own controllers tick as in a native run and the action
    is added to their commands (``Simulation.step(residuals=)``), the sums through the same
    limits; the action box is then centred on zero (``formation._env.Episode``), so a zero
    action is the scenario's own run.

    Observation: ``Box`` of shape (N, D), row ``i`` drone ``i``'s own vector
    (``formation._env.observation_vector``): own state, the ``neighbours`` nearest received
    neighbours with a mask, the target and the ``obstacles`` nearest sensed obstacles where
    the scenario has them.

    Reward: ``sum_i -(w_f e_f,i + w_s e_s,i + w_e e_e,i)`` over the drones with the weights
    ``reward_weights`` (keys ``formation``, ``separation``, ``effort``, defaults
    ``formation._env.DEFAULT_REWARD_WEIGHTS``), or ``reward(env, terms)`` when a callable is
    given (``terms``: the per-drone arrays); ``DIVERGENCE_REWARD`` on a diverged step.

    Termination: two drones closer than ``collision_distance`` (default from the controller,
    see ``formation._env.Episode``) or the run diverged (``info["diverged"]`` has the
    message); truncation at the scenario's duration.

    ``reset(seed=, options={"perturb": sigma})``: a fresh run of the scenario with that seed
    (drawn from the environment's generator when None), each start position moved by a
    normal draw of ``sigma`` [m] per axis (``perturb`` of the constructor by default).
    """

    metadata: Dict[str, Any] = {"render_modes": []}

    def __init__(
        self,
        scenario: Union[Scenario, str],
        *,
        duration: Optional[float] = None,
        reward_weights: Optional[Mapping[str, float]] = None,
        reward: Optional[Callable[["FormationEnv", Dict[str, np.ndarray]], float]] = None,
        neighbours: int = 4,
        obstacles: int = 2,
        perturb: float = 0.0,
        collision_distance: Optional[float] = None,
        residual: bool = False,
    ) -> None:
        self.episode = Episode(scenario, duration=duration, neighbours=neighbours, obstacles=obstacles,
                               perturb=perturb, collision_distance=collision_distance,
                               reward_weights=reward_weights, residual=residual)
        self.reward_fn = reward
        e = self.episode
        self.action_space = spaces.Box(low=e.low, high=e.high, dtype=np.float64)
        self.observation_space = spaces.Box(low=-np.inf, high=np.inf, shape=(e.agents, e.layout.size),
                                            dtype=np.float64)
        self._last_obs = np.zeros(self.observation_space.shape)

    @property
    def simulation(self):
        """The :class:`formation.Simulation` of the current episode."""
        return self.episode.sim

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
              ) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        run_seed = seed if seed is not None else int(self.np_random.integers(SEED_SPACE))
        perturb = (options or {}).get("perturb")
        self.episode.restart(run_seed, self.np_random, perturb)
        self._last_obs = self.episode.observations()
        return self._last_obs, {"time": self.episode.sim.time, "seed": run_seed}

    def step(self, action: np.ndarray) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        out = self.episode.advance(action)
        terms = out["terms"]
        if terms is None:
            reward = DIVERGENCE_REWARD
        elif self.reward_fn is not None:
            reward = float(self.reward_fn(self, terms))
        else:
            reward = float(weigh(terms, self.episode.weights).sum())
        # the last observation stays when the run diverged: its state means nothing
        if terms is not None:
            self._last_obs = self.episode.observations()
        return self._last_obs, reward, out["terminated"], out["truncated"], out["info"]


def shipped_env_id(name: str) -> str:
    """The registered id of a shipped scenario: ``p0_head_on`` -> ``formation/P0HeadOn-v0``."""
    return "formation/" + "".join(part[:1].upper() + part[1:] for part in name.split("_")) + "-v0"


def _register() -> None:
    registry = gymnasium.envs.registration.registry
    if ENV_ID not in registry:
        gymnasium.register(id=ENV_ID, entry_point="formation.gym:FormationEnv")
    for name in scenarios():
        env_id = shipped_env_id(name)
        if env_id not in registry:
            gymnasium.register(id=env_id, entry_point="formation.gym:FormationEnv", kwargs={"scenario": name})


_register()
