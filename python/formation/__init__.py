"""formation: distributed drone-formation control, the Rust simulator and controller blocks from Python.

Load a scenario, run it or step it, get numpy arrays back::

    import formation
    scenario = formation.Scenario.shipped("p0_collision_free_formation")
    result = formation.run(scenario, seed=7, duration=20.0)
    result.positions.shape         # (T, N, 3)
    result.metrics["min_pairwise_distance"] # the run's metrics, as in summary.json

Everything runs in Rust (``formation._formation``); this module only re-exports it and
wraps the raw results in small classes. Errors are :class:`FormationError` subclasses
with the messages of the ``formation`` command line, each also the builtin exception that
fits (``ValueError``, ``IndexError``, ``KeyError``, ``RuntimeError``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _formation
from ._formation import (
    AntiWindup,
    ArgumentError,
    ArgumentIndexError,
    BarrierPotential,
    CommandError,
    Eso,
    FormationError,
    LogError,
    ParameterError,
    Scenario,
    ScenarioError,
    Simulation,
    SimulationError,
    UnknownScenarioError,
    saturate_norm,
    scenarios,
    shipped_scenario_text,
    velocity_consensus,
)
from ._formation import (
    FixedTimeDifferentiator,
    CollisionConnectivity,
    ObstaclePotential,
    RangeWeight,
    DisturbanceObserver,
    PerformanceEnvelope,
    transform_error,
    AuxiliarySystem,
)

from ._campaign import MissingDependencyError, campaign, read_campaign_csv

__version__: str = _formation.__version__


def _scenario_from_toml(text: str, source: str) -> Scenario:
    """Rebuilds a pickled :class:`Scenario` from its TOML text (``Scenario.__reduce__``)."""
    return Scenario.from_toml(text, name=source)

__all__ = [
    "AntiWindup",
    "ArgumentError",
    "ArgumentIndexError",
    "BarrierPotential",
    "CommandError",
    "Eso",
    "FormationError",
    "Log",
    "LogError",
    "MissingDependencyError",
    "ParameterError",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "SimulationError",
    "UnknownScenarioError",
    "campaign",
    "read_campaign_csv",
    "read_log",
    "run",
    "saturate_norm",
    "scenarios",
    "shipped_scenario_text",
    "velocity_consensus",
    "FixedTimeDifferentiator",
    "CollisionConnectivity",
    "ObstaclePotential",
    "RangeWeight",
    "DisturbanceObserver",
    "PerformanceEnvelope",
    "transform_error",
    "AuxiliarySystem",
]


@dataclass(frozen=True)
class RunResult:
    """The outcome of :func:`run`: sampled trajectories, the metric series, metrics and claims.

    Row ``k`` of the trajectories is the state at ``times[k]`` and the command applied
    over ``[times[k], times[k] + control_period)``.
    """

    #: sample times [s], shape (T,)
    times: np.ndarray
    #: positions [m], shape (T, N, 3)
    positions: np.ndarray
    #: velocities [m/s], shape (T, N, 3)
    velocities: np.ndarray
    #: applied commands in the plant's units, shape (T, N, 3)
    commands: np.ndarray
    #: observer disturbance estimates [N] (NaN without observer), shape (T, N, 3)
    disturbance_estimates: np.ndarray
    #: every control period: ``time``, ``min_distance``, ``sync_error``, ``disturbance_error``, each (S,)
    series: Dict[str, np.ndarray]
    #: the whole summary, as ``summary.json`` holds it
    summary: Dict[str, Any]
    #: the run's metrics (``summary["metrics"]``)
    metrics: Dict[str, Any] = field(init=False)
    #: the scenario's claims with ``measured``, ``bound``, ``comparison``, ``pass``, ``verdict``
    #: (``holds``, ``fails``, ``not_evaluated``), ``reason``, ``expected`` and ``regression``
    claims: List[Dict[str, Any]] = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "metrics", self.summary["metrics"])
        object.__setattr__(self, "claims", self.summary["claims"])

    @property
    def all_claims_hold(self) -> bool:
        """True when no claim regressed: every claim has the verdict its scenario expects
        (``expected``: holds by default; ``fails`` where the docs show it does not reproduce)."""
        return not any(c["regression"] for c in self.claims)

    def plot(self, *, title: Optional[str] = None, safety_distance: Optional[float] = None) -> Dict[str, Any]:
        """The report's figures with matplotlib (optional: ``pip install formation[plot]``).

        Returns ``{figure id: matplotlib Figure}``; raises ImportError with the install command
        when matplotlib is missing. See :func:`formation.plot.plot`.
        """
        from .plot import plot

        return plot(self, title=title, safety_distance=safety_distance)


def run(
    scenario: Scenario,
    *,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    record_every: int = 1,
    log: Union[str, os.PathLike, None] = None,
) -> RunResult:
    """Runs ``scenario`` to its end in Rust, with the GIL released.

    ``seed`` and ``duration`` override the scenario's; trajectories are sampled every
    ``record_every`` control periods; ``log`` writes the MCAP recording there, as
    ``formation run`` does. Raises :class:`ScenarioError` for refused overrides,
    :class:`ArgumentError` for a refused argument (a negative ``seed``, ``record_every < 1``,
    a ``log`` another run of this process is writing) and :class:`SimulationError` when the
    run diverges. Ctrl-C raises ``KeyboardInterrupt`` within a fraction of a second; the log
    is closed first and reads back up to where the run stopped.
    """
    raw = _formation.run(scenario, seed=seed, duration=duration, record_every=record_every, log=log)
    return RunResult(**raw)


@dataclass(frozen=True)
class Log:
    """A recording read back by :func:`read_log`: ``/swarm/state`` and ``/metrics`` as arrays."""

    #: frame times [s], shape (T,)
    times: np.ndarray
    #: shape (T, N, 3) each
    positions: np.ndarray
    velocities: np.ndarray
    attitudes: np.ndarray
    commands: np.ndarray
    disturbances: np.ndarray
    disturbance_estimates: np.ndarray
    #: shape (T, N) each
    saturated: np.ndarray
    non_finite_input: np.ndarray
    barrier_breached: np.ndarray
    #: the command breakdown, {term name: (T, N, 3)}
    terms: Dict[str, np.ndarray]
    #: ``time``, ``min_distance``, ``sync_error``, ``formation_error`` of ``/metrics``, each (M,)
    metrics: Dict[str, np.ndarray]
    #: the ``/meta`` message (scenario, seed, agents, controller, plant ...), if any
    meta: Optional[Dict[str, Any]]
    #: P2's ``/payload`` (runs carrying a slung load, else None): ``time`` (P,),
    #: ``load_position`` and ``load_reference`` (P, 3), ``tensions`` [N] and ``slack`` (P, cables)
    payload: Optional[Dict[str, np.ndarray]] = None


def read_log(path: Union[str, os.PathLike]) -> Log:
    """Reads an MCAP recording of ``formation run`` into numpy arrays (no Python dependency).

    Raises :class:`LogError` when the file is missing, not MCAP, or not a formation recording.
    """
    return Log(**_formation.read_log(os.fspath(path)))
