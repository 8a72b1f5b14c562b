"""The episode behind ``formation.gym`` and ``formation.pettingzoo``: a scenario restarted with
a seed and a perturbed start, each drone's fixed-size observation vector, the reward terms and
the termination. Plain numpy; neither Gymnasium nor PettingZoo is imported here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Dict, Mapping, Optional, Union

import numpy as np

from ._formation import Scenario, ScenarioError, Simulation, SimulationError

#: default weights of the reward terms (see :func:`reward_terms`)
DEFAULT_REWARD_WEIGHTS: Dict[str, float] = {"formation": 1.0, "separation": 10.0, "effort": 0.01}

#: the reward of the step on which the run diverged (the state is then no longer meaningful)
DIVERGENCE_REWARD = -100.0

#: numbers per received neighbour slot: relative position (3), relative velocity (3), age, mask
NEIGHBOUR_WIDTH = 8
#: numbers of the target slot: relative position (3), mask
TARGET_WIDTH = 4
#: numbers per obstacle slot: surface distance, unit normal (3), mask
OBSTACLE_WIDTH = 5
#: numbers of the drone's own state: position, velocity, attitude
OWN_WIDTH = 9

#: plants whose residual box is the controller's force bound ``+-F_max`` on every axis
RESIDUAL_FORCE_PLANTS = ("fixed_wing_point_mass", "double_integrator")

#: start draws tried before a perturbed start that the scenario's checks refuse is an error
PERTURB_ATTEMPTS = 20


def scenario_of(scenario: Union[Scenario, str]) -> Scenario:
    """A :class:`Scenario` given as one, as a shipped name, or as a path to a TOML file."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, str) and (scenario.endswith(".toml") or "/" in scenario):
        return Scenario.from_file(scenario)
    return Scenario.shipped(str(scenario))


def shortened(scenario: Scenario, duration: Optional[float]) -> Scenario:
    """``scenario`` cut to ``duration`` [s] (as it is when None), without its ``[compare]``
    section: an environment runs no comparison, and its times may lie beyond a short episode."""
    if duration is None:
        return scenario
    d = scenario.to_dict()
    d.pop("compare", None)
    d["simulation"]["duration"] = float(duration)
    return Scenario.from_dict(d)


@dataclass
class Layout:
    """Where each part of a drone's observation vector sits; ``size`` numbers in all."""

    neighbours: int
    target: bool
    obstacles: int

    @property
    def size(self) -> int:
        return (
            OWN_WIDTH
            + self.neighbours * NEIGHBOUR_WIDTH
            + (TARGET_WIDTH if self.target else 0)
            + self.obstacles * OBSTACLE_WIDTH
        )


def observation_vector(obs: Mapping[str, Any], me: int, layout: Layout) -> np.ndarray:
    """Drone ``me``'s observation (``Simulation.observation(me)``) as one fixed-size vector.

    Own position, velocity and attitude; then the ``layout.neighbours`` nearest *received*
    neighbours (their last message: position and velocity relative to the drone's own,
    the message's age ``time - stamp`` [s], and a mask of 1), nearest first, the free slots
    zero with a mask of 0; then, where the scenario has them, the target's position relative
    to the drone and a mask, and the ``layout.obstacles`` nearest sensed obstacles (surface
    distance, unit normal towards the drone, mask). Everything is what the drone's own
    controller is handed: delayed, lossy messages, never another drone's true state.
    """
    out = np.zeros(layout.size)
    p, v = np.asarray(obs["position"]), np.asarray(obs["velocity"])
    out[0:3], out[3:6], out[6:9] = p, v, obs["attitude"]
    k = OWN_WIDTH
    others = [m for m in obs["received"] if m["sender"] != me]
    others.sort(key=lambda m: float(np.linalg.norm(m["position"] - p)))
    for slot, m in enumerate(others[: layout.neighbours]):
        base = k + slot * NEIGHBOUR_WIDTH
        out[base : base + 3] = m["position"] - p
        out[base + 3 : base + 6] = m["velocity"] - v
        out[base + 6] = obs["time"] - m["stamp"]
        out[base + 7] = 1.0
    k += layout.neighbours * NEIGHBOUR_WIDTH
    if layout.target:
        if obs.get("target") is not None:
            out[k : k + 3] = obs["target"] - p
            out[k + 3] = 1.0
        k += TARGET_WIDTH
    obstacles = sorted(obs.get("obstacles", []), key=lambda o: o["distance"])
    for slot, o in enumerate(obstacles[: layout.obstacles]):
        base = k + slot * OBSTACLE_WIDTH
        out[base] = o["distance"]
        out[base + 1 : base + 4] = o["normal"]
        out[base + 4] = 1.0
    return out


def reward_terms(positions: np.ndarray, offsets: np.ndarray, commands: np.ndarray, centre: np.ndarray,
                 half: np.ndarray, separation: Optional[float]) -> Dict[str, np.ndarray]:
    """Per drone, the three penalties the reward weighs (each >= 0, shape (N,)).

    ``formation``: ``|(p_i - o_i) - mean_j (p_j - o_j)|`` [m], drone ``i``'s distance from
    its place in the formation around the swarm's centre (``o_i`` its formation offset, zero
    without one). ``separation``: ``sum_j max(0, 1 - |p_i - p_j| / d)^2`` over the other
    drones, ``d`` the controller's separation distance (zero when it has none).
    ``effort``: ``mean_k ((u_ik - c_ik) / h_ik)^2``, the command relative to the centre ``c``
    and half-width ``h`` of the action box.
    """
    placed = positions - offsets
    formation = np.linalg.norm(placed - placed.mean(axis=0), axis=1)
    if separation:
        d = np.linalg.norm(positions[:, None, :] - positions[None, :, :], axis=2)
        np.fill_diagonal(d, np.inf)
        sep = (np.maximum(0.0, 1.0 - d / separation) ** 2).sum(axis=1)
    else:
        sep = np.zeros(len(positions))
    effort = (((commands - centre) / half) ** 2).mean(axis=1)
    return {"formation": formation, "separation": sep, "effort": effort}


def weigh(terms: Mapping[str, np.ndarray], weights: Mapping[str, float]) -> np.ndarray:
    """``-(w_formation formation + w_separation separation + w_effort effort)``, per drone."""
    return -sum(weights.get(name, 0.0) * np.asarray(value) for name, value in terms.items())


def min_distance(positions: np.ndarray) -> float:
    """The distance of the closest two drones [m] (infinite for one drone)."""
    if len(positions) < 2:
        return float("inf")
    d = np.linalg.norm(positions[:, None, :] - positions[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    return float(d.min())


class Episode:
    """One scenario run again and again: ``restart`` builds a fresh :class:`Simulation`,
    ``advance`` steps it with commands and reports reward terms and the end.

    ``residual``: the scenario's own controllers tick and the action is added to their
    commands; the action box is then centred on zero, ``+-F_max`` on the fixed-wing and the
    double integrator where the controller has that bound, else the command box's half-width.

    ``collision_distance`` [m]: closer than this, two drones have collided and the episode
    terminates. ``None`` takes twice the controller's body radius where it has one (P3's
    ``2 r_in``), else its safety distance (P0's barrier ``d_ij``), else no collision check.
    """

    def __init__(self, scenario: Union[Scenario, str], *, duration: Optional[float], neighbours: int,
                 obstacles: int, perturb: float, collision_distance: Optional[float],
                 reward_weights: Optional[Mapping[str, float]], residual: bool = False) -> None:
        self.base = shortened(scenario_of(scenario), duration)
        if neighbours < 0 or obstacles < 0 or perturb < 0:
            raise ValueError("`neighbours`, `obstacles` and `perturb` must be >= 0")
        self.perturb = float(perturb)
        self.weights = dict(DEFAULT_REWARD_WEIGHTS)
        unknown = set(reward_weights or {}) - set(DEFAULT_REWARD_WEIGHTS)
        if unknown:
            raise ValueError(f"unknown reward weights {sorted(unknown)}; the terms are {sorted(DEFAULT_REWARD_WEIGHTS)}")
        self.weights.update(reward_weights or {})
        self.sim = Simulation(self.base)
        self.agents = self.sim.agent_count
        self.limits = self.sim.limits()
        low, high = self.sim.command_bounds()
        self.low, self.high = np.asarray(low), np.asarray(high)
        self.residual = bool(residual)
        if self.residual:
            half = (self.high - self.low) / 2
            limit = self.limits["command_limit"]
            if limit and self.limits["plant"] in RESIDUAL_FORCE_PLANTS:
                half = np.full_like(half, limit)
            self.low, self.high = -half, half
        self.centre, self.half = (self.low + self.high) / 2, np.maximum((self.high - self.low) / 2, 1e-12)
        has_obstacles = bool(self.base.to_dict().get("obstacles"))
        self.layout = Layout(neighbours=int(neighbours), target=bool(self.limits["has_target"]),
                             obstacles=int(obstacles) if has_obstacles else 0)
        if collision_distance is None:
            body = self.limits["body_radius"]
            collision_distance = 2 * body if body > 0 else self.limits["safety_distance"]
        self.collision_distance = collision_distance
        self.separation = self.limits["safety_distance"] or self.limits["start_separation"]
        self.diverged: Optional[str] = None

    def restart(self, seed: int, rng: np.random.Generator, perturb: Optional[float]) -> None:
        """A fresh run of the scenario with ``seed``, each start position moved by a normal
        draw of standard deviation ``perturb`` [m] per axis (the constructor's when None)."""
        sigma = self.perturb if perturb is None else float(perturb)
        scenario = self.base.replace(seed=seed)
        if sigma > 0:
            scenario = self._perturbed(scenario, sigma, rng)
        self.sim = Simulation(scenario)
        self.diverged = None

    @staticmethod
    def _perturbed(scenario: Scenario, sigma: float, rng: np.random.Generator) -> Scenario:
        d = scenario.to_dict()
        for _ in range(PERTURB_ATTEMPTS):
            for a in d["agents"]:
                a["position"] = (np.asarray(a["position"], dtype=float) + rng.normal(0.0, sigma, 3)).tolist()
            try:
                return Scenario.from_dict(d)
            except ScenarioError:
                d = scenario.to_dict()
        raise ScenarioError(f"no perturbed start of {PERTURB_ATTEMPTS} draws (sigma {sigma} m) passes the scenario's checks")

    def observations(self) -> np.ndarray:
        """Every drone's observation vector, shape (N, layout.size)."""
        return np.stack([observation_vector(self.sim.observation(i), i, self.layout) for i in range(self.agents)])

    def advance(self, action: np.ndarray) -> Dict[str, Any]:
        """One control period with ``action`` clipped to the action box: the commands, or in
        residual mode what is added to the on-board controllers' commands. Returns the reward
        terms per drone, whether the episode is terminated (collision, divergence) or
        truncated (the scenario's duration reached), and the info."""
        action = np.clip(np.asarray(action, dtype=float).reshape(self.low.shape), self.low, self.high)
        try:
            if self.residual:
                self.sim.step(residuals=action)
            else:
                self.sim.step(commands=action)
        except SimulationError as e:
            self.diverged = str(e)
        info: Dict[str, Any] = {"time": self.sim.time}
        if self.diverged is not None:
            info["diverged"] = self.diverged
            return {"terms": None, "terminated": True, "truncated": False, "info": info}
        positions = self.sim.positions()
        effort_of = action if self.residual else self.sim.commands()
        terms = reward_terms(positions, self.limits["offsets"], effort_of, self.centre, self.half, self.separation)
        closest = min_distance(positions)
        collided = bool(self.collision_distance) and closest < self.collision_distance
        info.update({"min_distance": closest, "collision": collided,
                     **{k: float(v.mean()) for k, v in terms.items()}})
        return {"terms": terms, "terminated": collided, "truncated": self.sim.finished, "info": info}


RewardFn = Callable[..., float]
