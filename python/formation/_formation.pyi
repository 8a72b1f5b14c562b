"""Type stubs of the native module ``formation._formation`` (re-exported by ``formation``)."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Vec3 = Union[Sequence[float], npt.NDArray[np.float64]]
_Path = Union[str, os.PathLike]

class FormationError(Exception):
    """Base class of every error of ``formation``."""

class ScenarioError(FormationError, ValueError):
    """A scenario that cannot be used; the message is the CLI's (``file:line:column: `key`: why``),
    or ``source: `key`: why`` (``line`` None) for a dict or an override, which no file locates."""

    file: Optional[str]
    key: Optional[str]
    line: Optional[int]
    column: Optional[int]
    #: the argument that set ``key`` for a refused override (``"duration"``, ``"seed"``),
    #: ``"name"`` for an unknown shipped name, else None
    argument: Optional[str]

class UnknownScenarioError(ScenarioError, KeyError):
    """No shipped scenario of that name; the message lists the shipped names."""

class SimulationError(FormationError, RuntimeError):
    """A run that cannot be built, went wrong (diverged, integration failed, log not written)
    or is over (stepped past its end, or used after ``summary()``)."""

class CommandError(FormationError, ValueError):
    """Commands given to ``Simulation.step`` that cannot be applied."""

class ParameterError(FormationError, ValueError):
    """Parameters refused by a controller block's constructor."""

class ArgumentError(FormationError, ValueError):
    """An argument of a ``formation`` call that cannot be used; the message names it."""

    #: the argument's name
    argument: str

class ArgumentIndexError(ArgumentError, IndexError):
    """An index argument out of range (``Simulation.observation(i)``)."""

class LogError(FormationError):
    """An MCAP log that cannot be read."""

class Scenario:
    """A validated scenario: what to simulate, with what, and which claims to check."""

    def __init__(self, d: Dict[str, Any]) -> None: ...
    @staticmethod
    def from_file(path: _Path) -> Scenario:
        """Reads and validates the scenario file at ``path``."""
    @staticmethod
    def from_toml(text: str, *, name: str = "<string>") -> Scenario:
        """Parses and validates scenario ``text``; ``name`` stands for the file in errors."""
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> Scenario:
        """Builds and validates a scenario from a dict shaped like the TOML file."""
    @staticmethod
    def shipped(name: str) -> Scenario:
        """Loads a shipped scenario by name; see ``scenarios()``."""
    def to_dict(self) -> Dict[str, Any]:
        """The scenario as a dict of plain values (round-trips through ``from_dict``)."""
    def to_toml(self) -> str:
        """The scenario as TOML text (round-trips through ``from_toml``)."""
    def replace(
        self,
        changes: Optional[Dict[str, Any]] = None,
        *,
        seed: Optional[int] = None,
        duration: Optional[float] = None,
    ) -> Scenario:
        """The same scenario with ``changes`` set at their key paths (``"network.loss_probability"``,
        ``"agents[*].mass"``) and another seed and/or duration, validated."""
    def __reduce__(self) -> Any:
        """Pickles through the TOML text."""
    @property
    def name(self) -> str:
        """Short name, used for output folders."""
    @property
    def description(self) -> str:
        """One-line description."""
    @property
    def paper(self) -> Optional[str]:
        """The paper reproduced, if any."""
    @property
    def source(self) -> str:
        """A file path, ``"<string>"`` or ``"<dict>"``."""
    @property
    def agent_count(self) -> int:
        """Number of drones."""
    @property
    def duration(self) -> float:
        """Simulated time [s]."""
    @property
    def control_period(self) -> float:
        """Control period [s]."""
    @property
    def seed(self) -> int:
        """Seed of every random stream."""
    def __eq__(self, other: object) -> bool: ...

def scenarios() -> List[str]:
    """The names of the shipped scenarios."""

def shipped_scenario_text(name: str) -> str:
    """The TOML text of a shipped scenario, comments included."""

def run(
    scenario: Scenario,
    *,
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    record_every: int = 1,
    log: Optional[_Path] = None,
) -> Dict[str, Any]:
    """Runs ``scenario`` to its end; the raw dict that ``formation.run`` wraps."""

def campaign_plan(
    scenario: Scenario,
    vary: List[Tuple[str, Any]],
    *,
    seeds: int,
    duration: Optional[float] = None,
    perturb: Optional[str] = None,
) -> Tuple[int, str]: ...
def campaign_rows(
    scenario: Scenario,
    vary: List[Tuple[str, Any]],
    *,
    seeds: int,
    start: int,
    stop: int,
    jobs: int = 0,
    duration: Optional[float] = None,
    perturb: Optional[str] = None,
) -> List[str]: ...

class Simulation:
    """A simulation stepped from Python, gym-like.

    ``step(n)`` stops at the scenario's end; stepping once ``finished`` raises
    ``SimulationError``. One ``Simulation`` used from several threads serialises their calls
    (each runs with the GIL released). Ctrl-C raises ``KeyboardInterrupt`` within 50 ms of
    native work, between two periods, the simulation intact. The ``log=`` file is complete
    once ``summary()`` is called or the ``Simulation`` is deleted."""

    def __init__(
        self,
        scenario: Scenario,
        *,
        seed: Optional[int] = None,
        duration: Optional[float] = None,
        log: Optional[_Path] = None,
    ) -> None: ...
    def step(self, n: int = 1, *, commands: Optional[npt.ArrayLike] = None,
             residuals: Optional[npt.ArrayLike] = None) -> float:
        """Advances ``n`` periods with the on-board controllers, or one period with the (N, 3)
        ``commands`` in their place, or one period with ``residuals`` added to the controllers'
        commands (a zero residual is the native step), stopping at the scenario's end (so possibly fewer than
        ``n``; ``steps_done`` counts them); returns the simulated time [s]. Raises
        ``SimulationError`` when the run is already finished."""
    def observation(self, i: int) -> Dict[str, Any]:
        """What drone ``i`` observes now: own state, received messages, sensed neighbours,
        and P3's readings (``target`` or None, ``obstacles``)."""
    def command_bounds(self) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """``(low, high)`` of the commands ``step(commands=)`` takes, each (N, 3) or (N, 4)."""
    def limits(self) -> Dict[str, Any]:
        """The controller's separation figures, formation offsets and the scenario's timing."""
    def state(self) -> npt.NDArray[np.float64]:
        """The plant's whole state vector."""
    def positions(self) -> npt.NDArray[np.float64]:
        """Positions [m], shape (N, 3)."""
    def velocities(self) -> npt.NDArray[np.float64]:
        """Velocities [m/s], shape (N, 3)."""
    def commands(self) -> npt.NDArray[np.float64]:
        """The commands applied over the last period, shape (N, 3)."""
    def disturbance_estimates(self) -> npt.NDArray[np.float64]:
        """The observers' disturbance estimates [N], shape (N, 3)."""
    def summary(self) -> Dict[str, Any]:
        """Closes the log and returns the summary so far; the simulation ends."""
    @property
    def time(self) -> float:
        """Simulated time [s]."""
    @property
    def agent_count(self) -> int:
        """Number of drones."""
    @property
    def steps_done(self) -> int:
        """Control periods done."""
    @property
    def steps_total(self) -> int:
        """Control periods of the whole scenario."""
    @property
    def finished(self) -> bool:
        """True once the scenario's duration is reached (a further ``step`` raises)."""

class Eso:
    """P0's extended state observer of position, velocity and force disturbance."""

    def __init__(
        self,
        mass: float,
        *,
        delta: float = 0.2,
        l: _Vec3 = (2.0, 0.1, 0.1),
        gain_form: str = "high_gain",
    ) -> None: ...
    def update(self, position: _Vec3, acceleration: _Vec3, dt: float) -> bool:
        """Advances the estimates by ``dt``; False (estimates kept) on a non-finite input."""
    def reset(self, position: _Vec3, velocity: _Vec3, disturbance: Optional[_Vec3] = None) -> None:
        """Sets the estimates."""
    @property
    def position(self) -> npt.NDArray[np.float64]:
        """Position estimate [m]."""
    @property
    def velocity(self) -> npt.NDArray[np.float64]:
        """Velocity estimate [m/s]."""
    @property
    def disturbance(self) -> npt.NDArray[np.float64]:
        """Disturbance estimate [N]."""
    @property
    def gains(self) -> Tuple[float, float, float]:
        """The effective per-axis gains (k1, k2, k3)."""

class BarrierPotential:
    """P0's barrier potential ``Ka / (|p_ij|^2 - d^2)^2``."""

    def __init__(self, *, gain: float = 1.0, safety_distance: float = 10.0) -> None: ...
    def value(self, p_ij: _Vec3) -> float:
        """The potential; the largest float at and beyond the barrier."""
    def gradient(self, p_ij: _Vec3) -> Tuple[npt.NDArray[np.float64], bool]:
        """``(gradient, breached)``, finite everywhere."""
    def cutoff_distance(self, tolerance: float) -> float:
        """The distance beyond which the gradient's norm is below ``tolerance`` [m]."""

class AntiWindup:
    """P0's anti-windup compensator."""

    def __init__(
        self, *, gain: float = 0.5, initial: _Vec3 = (1.0, 1.0, 1.0), floor: float = 1e-3
    ) -> None: ...
    def update(self, velocity: _Vec3, deficiency: _Vec3, dt: float) -> bool:
        """Advances the state by ``dt``; False (state kept) on a non-finite input."""
    @property
    def state(self) -> npt.NDArray[np.float64]:
        """The state xi [N]."""
    @property
    def compensation(self) -> npt.NDArray[np.float64]:
        """The compensation k1 xi [N]."""

def saturate_norm(u: _Vec3, max_norm: float) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], bool]:
    """``(output, deficiency, saturated)`` of the norm saturation of ``u`` at ``max_norm``."""

def velocity_consensus(
    own_velocity: _Vec3, velocities: Sequence[_Vec3], weights: Sequence[float]
) -> Tuple[npt.NDArray[np.float64], int]:
    """``(force, skipped)`` of P0's delayed velocity consensus."""

def read_log(path: _Path) -> Dict[str, Any]:
    """A recording's arrays; the raw dict that ``formation.read_log`` wraps."""

class FixedTimeDifferentiator:
    """P3 eq. (8): fixed-time differentiator of a target's position (velocity and acceleration)."""

    def __init__(
        self,
        *,
        alpha: float = 0.9,
        beta: float = 1.1,
        kappa: _Vec3 = (15.0, 75.0, 125.0),
        kappa_bar: _Vec3 = (15.0, 75.0, 125.0),
        substeps: int = 10,
    ) -> None: ...
    def update(self, measured: _Vec3, dt: float) -> bool:
        """One control period; False (estimates kept) on a non-finite input or ``dt <= 0``."""
    def reset(self, position: _Vec3, velocity: Optional[_Vec3] = None, acceleration: Optional[_Vec3] = None) -> None:
        """Sets the estimates."""
    @property
    def position(self) -> npt.NDArray[np.float64]:
        """Position estimate z1 [m]."""
    @property
    def velocity(self) -> npt.NDArray[np.float64]:
        """Velocity estimate z2 [m/s]."""
    @property
    def acceleration(self) -> npt.NDArray[np.float64]:
        """Acceleration estimate z3 [m/s^2]."""
    @property
    def exponents(self) -> Tuple[Tuple[float, float, float], Tuple[float, float, float]]:
        """The exponents ((a1, a2, a3), (b1, b2, b3))."""

class CollisionConnectivity:
    """P3 eqs. (16)-(17): collision-avoidance and connectivity potential of a pair."""

    def __init__(
        self, *, body_radius: float, avoidance_radius: float, sensing_range: float, attraction: bool = True
    ) -> None: ...
    @property
    def rest_distance(self) -> float:
        """r_in + D_s, where phi_c = 0 [m]."""
    def phi(self, d: float) -> float:
        """phi_c(d) of eq. (17)."""
    def value(self, d: float) -> float:
        """Psi_c(d) of eq. (16)."""
    def gradient(self, p_ij: _Vec3) -> Tuple[npt.NDArray[np.float64], bool]:
        """``(gradient, breached)``; zero beyond the sensing range."""

class ObstaclePotential:
    """P3 eqs. (19)-(21): obstacle potential and its acceleration term."""

    def __init__(self, *, body_radius: float, margin: float, sensing_range: float, gain: float, varpi: float) -> None: ...
    @property
    def barrier(self) -> float:
        """The barrier clearance margin * body_radius [m]."""
    def phi(self, s: float) -> float:
        """phi_co(s) of eq. (20)."""
    def value(self, s: float) -> float:
        """Psi_co(s) of eq. (19)."""
    def term(
        self, distances: Sequence[float], normals: Sequence[_Vec3]
    ) -> Tuple[npt.NDArray[np.float64], bool, bool]:
        """``(u_co, breached, non_finite)`` of eq. (21)."""

class RangeWeight:
    """P3 eq. (7): range-dependent link weight."""

    def __init__(self, *, sensing_range: float, decay_rate: float) -> None: ...
    @property
    def range(self) -> float:
        """The sensing range [m]."""
    def weight(self, distance: float) -> float:
        """a_ij at ``distance``; 0 for a non-finite or negative distance."""

class DisturbanceObserver:
    """P2's extended disturbance observer (EDO) of three second-order channels."""

    def __init__(self, l: _Vec3, *, phi_gain: float = 0.0) -> None: ...
    def warm_start(self, rate: _Vec3) -> None:
        """Starts the rate estimate at the measured rate."""
    def update(
        self, rate: _Vec3, model: _Vec3, dt: float
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], bool]:
        """``(disturbance, rate, non_finite_input)`` after one step of ``dt``."""
    @property
    def disturbance(self) -> npt.NDArray[np.float64]:
        """Disturbance estimate d_hat."""
    @property
    def rate(self) -> npt.NDArray[np.float64]:
        """Disturbance-rate estimate d_dot_hat."""

class PerformanceEnvelope:
    """P2's prescribed performance function (``kind`` "adaptive" or "fixed")."""

    def __init__(
        self,
        *,
        rho_0: float = 0.5,
        rho_inf: float = 0.3,
        alpha: float = 0.5,
        gamma_1: float = 5.0,
        gamma_2: float = 2.0,
        gamma_3: float = 2.0,
        delta: float = 0.8,
        kind: str = "adaptive",
    ) -> None: ...
    def at(self, t: float, e: float, e_dot: float) -> Tuple[float, float]:
        """``(rho, rho_dot)`` at time ``t`` for the error ``e`` moving at ``e_dot``."""
    def widest(self, t: float) -> float:
        """The widest the envelope can be at ``t``."""
    def contains(self, t: float, e: float, positive_side: bool) -> bool:
        """True when ``e`` lies strictly inside the envelope."""
    @property
    def delta(self) -> float:
        """The asymmetry delta."""

def transform_error(
    e: float, e_dot: float, rho: float, rho_dot: float, delta: float, side: str = "positive"
) -> Tuple[float, float, float, bool]:
    """``(xi, e_term, xi_dot, breached)`` of P2's error transformation."""

class AuxiliarySystem:
    """P2's auxiliary system h' = -K_h h - g dU of three channels."""

    def __init__(self, k_h: float) -> None: ...
    def update(self, g: _Vec3, delta_u: _Vec3, dt: float) -> npt.NDArray[np.float64]:
        """Advances h by ``dt``; returns h (unchanged on a non-finite input)."""
    @property
    def state(self) -> npt.NDArray[np.float64]:
        """The state h."""
