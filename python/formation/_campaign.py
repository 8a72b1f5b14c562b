"""``formation.campaign``: a grid of key-path values x seeds, run here or as Ray tasks, as a
pandas DataFrame with the rows of ``formation campaign``'s ``campaign.csv``.

The grid, the seeds and the rows are the Rust campaign's (``formation_sim::campaign``): this
module only splits the grid indices into chunks, hands each chunk to the wheel (GIL released)
here or in a Ray task, and puts the CSV lines that come back in grid order. A run's seed and
values follow from its grid index alone, so the chunks cannot change a row.
"""

from __future__ import annotations

import io
import math
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _formation
from ._formation import FormationError, Scenario

#: the backends of :func:`campaign`
BACKENDS = ("local", "ray")

#: chunks per CPU of a Ray cluster (enough to even out runs of unequal length)
CHUNKS_PER_CPU = 4


class MissingDependencyError(FormationError, ImportError):
    """An optional dependency of the call is not installed; the message says how to add it."""


def _pandas():
    try:
        import pandas
    except ImportError as e:
        raise MissingDependencyError(
            "formation.campaign returns a pandas DataFrame, but pandas is not installed: "
            "pip install 'formation[campaign]' (or pip install pandas)"
        ) from e
    return pandas


def _ray():
    try:
        import ray
    except ImportError as e:
        raise MissingDependencyError(
            "backend='ray' needs ray, which is not installed: pip install 'formation[ray]' (or pip install ray)"
        ) from e
    return ray


Values = Union[str, Sequence[Any]]


def _axes(vary: Optional[Mapping[str, Values]]) -> List[Tuple[str, Any]]:
    """``vary`` as the (key, values) pairs the wheel takes, in the dict's order."""
    if vary is None:
        return []
    if not isinstance(vary, Mapping):
        raise _formation.ArgumentError("`vary` must be a dict {key path: values}")
    return [(k, _values(v)) for k, v in vary.items()]


def _values(v: Values) -> Any:
    """One key's values: the CLI's text as it is, a numpy array or any sequence as a list."""
    if isinstance(v, (str, bool, int, float)):
        return v if isinstance(v, str) else [v]
    return v.tolist() if hasattr(v, "tolist") else list(v)


def _perturb(perturb: Union[None, str, Mapping[str, float]]) -> Optional[str]:
    """``perturb`` as the CLI's ``position=20,heading_deg=10`` text."""
    if perturb is None or isinstance(perturb, str):
        return perturb
    return ",".join(f"{k}={float(v)!r}" for k, v in perturb.items())


def _run_chunk(task: Dict[str, Any], start: int, stop: int, jobs: int) -> List[str]:
    """The CSV lines of runs ``[start, stop)`` (what one Ray task does)."""
    return _formation.campaign_rows(
        task["scenario"],
        task["vary"],
        seeds=task["seeds"],
        duration=task["duration"],
        perturb=task["perturb"],
        start=start,
        stop=stop,
        jobs=jobs,
    )


def _chunks(runs: int, size: int) -> List[Tuple[int, int]]:
    return [(a, min(a + size, runs)) for a in range(0, runs, size)]


def _ray_lines(task: Dict[str, Any], runs: int, chunk_size: Optional[int]) -> List[str]:
    """Every run's line, the chunks sent as Ray tasks to the cluster ``ray.init()`` joined
    (a local one with defaults when none is), gathered in grid order."""
    ray = _ray()
    if not ray.is_initialized():
        ray.init()
    if chunk_size is None:
        cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
        chunk_size = max(1, math.ceil(runs / (CHUNKS_PER_CPU * cpus)))
    remote = ray.remote(num_cpus=1)(_run_chunk)
    shared = ray.put(task)
    refs = [remote.remote(shared, a, b, 1) for a, b in _chunks(runs, chunk_size)]
    try:
        parts = ray.get(refs)
    except KeyboardInterrupt:
        for r in refs:
            ray.cancel(r, force=True)
        raise
    return [line for part in parts for line in part]


def campaign(
    scenario: Scenario,
    vary: Optional[Mapping[str, Values]] = None,
    *,
    seeds: int = 1,
    jobs: int = 0,
    backend: str = "local",
    duration: Optional[float] = None,
    perturb: Union[None, str, Mapping[str, float]] = None,
    chunk_size: Optional[int] = None,
):
    """Runs ``scenario`` over the grid of ``vary`` times ``seeds`` seeds and returns a pandas
    DataFrame with the rows of ``formation campaign``'s ``campaign.csv`` (same columns, same
    values except ``wall_time_s``), in grid order: the first key varying slowest, the seed
    fastest.

    ``vary`` maps key paths (``network.loss_probability``, ``agents[*].mass``) to a list of
    values or to ``"START:STOP:COUNT"`` / ``"a,b,c"`` as on the command line. The seeds are
    the scenario's seed and the next ``seeds - 1``. ``duration`` overrides the runs' duration;
    ``perturb`` (``{"position": 20, "heading_deg": 10}`` or ``"position=20,heading_deg=10"``)
    moves each run's starts by draws from its seed. Every run is validated before the first
    starts: a refused key or value raises :class:`ScenarioError` naming the key.

    ``backend="local"`` runs on ``jobs`` threads of this process (0: every core) with the
    GIL released; Ctrl-C raises ``KeyboardInterrupt``. ``backend="ray"`` sends chunks of
    ``chunk_size`` runs (default: about four chunks per CPU of the cluster) as Ray tasks to
    the cluster that ``ray.init()`` connected to (a local one when none is). Needs pandas
    (``pip install 'formation[campaign]'``), and ray for the Ray backend; a missing one
    raises :class:`MissingDependencyError`.
    """
    pandas = _pandas()
    if backend not in BACKENDS:
        raise _formation.ArgumentError(f"backend must be one of {', '.join(BACKENDS)}, not {backend!r}")
    if chunk_size is not None and chunk_size < 1:
        raise _formation.ArgumentError(f"chunk_size must be at least 1, not {chunk_size}")
    task = {"scenario": scenario, "vary": _axes(vary), "seeds": seeds, "duration": duration, "perturb": _perturb(perturb)}
    runs, header = _formation.campaign_plan(
        scenario, task["vary"], seeds=seeds, duration=duration, perturb=task["perturb"]
    )
    if backend == "ray":
        lines = _ray_lines(task, runs, chunk_size)
    else:
        lines = _run_chunk(task, 0, runs, jobs)
    return read_campaign_csv("\n".join([header, *lines]) + "\n", pandas)


def read_campaign_csv(source: Union[str, os.PathLike, io.TextIOBase], pandas=None):
    """A ``campaign.csv`` (its text, or a path) as the DataFrame :func:`campaign` returns, in
    grid order (the command line appends rows as runs finish), so the command line's file and
    the Python call compare row for row."""
    pandas = pandas or _pandas()
    if isinstance(source, str) and "\n" in source:
        source = io.StringIO(source)
    # `reason` and the varied values stay text where the file has text; empty cells are NaN
    frame = pandas.read_csv(source, keep_default_na=False, na_values=[""])
    return frame.sort_values("run", kind="stable").reset_index(drop=True)
