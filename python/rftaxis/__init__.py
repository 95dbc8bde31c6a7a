"""rftaxis: gradient-based RSSI taxis for network robotics (Blum & Hafner), from Python.

A thin layer over the C++ library (docs/python.md). Same seed, same numbers as the ``rftaxis``
command line, bit for bit::

    import rftaxis
    s = rftaxis.Scenario.load("examples/office.yaml").with_overrides({"taxis.algorithm": "continuous"})
    sim = rftaxis.simulate(s, runs=20, seed=1, threads=2)
    sim.summary["success_rate"]          # the keys of `rftaxis simulate --json`
    sim.episodes["final_error_m"]        # per episode (a DataFrame when pandas is importable)
    field = s.field(episode=0)
    field.received_dbm(points)           # (N, 2|3) float64 -> (N, nodes) dBm

Errors: rftaxis.ConfigError (str: ``FILE:LINE: KEY: REASON``, as the CLI prints it), a subclass of
rftaxis.Error; rftaxis.CaptureError for unreadable captures; ValueError for bad arrays/arguments.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, NamedTuple, Optional, Sequence, Union

import numpy as np

from ._rftaxis import CaptureError, ConfigError, Error, Field, Scenario
from . import _rftaxis

__all__ = [
    "Scenario",
    "Field",
    "Error",
    "ConfigError",
    "CaptureError",
    "Simulation",
    "Episode",
    "Calibration",
    "Location",
    "simulate",
    "episode",
    "read_rssi",
    "calibrate",
    "locate",
]

PathLike = Union[str, "os.PathLike[str]"]


def _table(columns: Dict[str, np.ndarray], frame: Optional[bool]) -> Any:
    """Columns as a pandas DataFrame (frame=True, or None and pandas importable) or the dict itself."""
    if frame is False:
        return columns
    try:
        import pandas as pd  # optional: not a dependency of rftaxis
    except ImportError:
        if frame:
            raise ImportError("frame=True needs pandas (Debian: python3-pandas)") from None
        return columns
    return pd.DataFrame(columns)


def _structured(columns: Dict[str, np.ndarray]) -> np.ndarray:
    """One numpy structured array from equal-length columns (field order kept)."""
    names = list(columns)
    n = len(columns[names[0]]) if names else 0
    out = np.empty(n, dtype=[(k, columns[k].dtype) for k in names])
    for k in names:
        out[k] = columns[k]
    return out


class Simulation(NamedTuple):
    """What simulate() returns."""

    summary: Dict[str, Any]
    """The object ``rftaxis simulate --json`` prints: same keys, same numbers (None for inf)."""
    episodes: Any
    """One row per episode (the columns of ``simulate --episodes``): a pandas DataFrame, or a dict
    of numpy arrays when pandas is not importable or frame=False."""


def simulate(
    scenario: Scenario,
    runs: int = 100,
    seed: Optional[int] = None,
    threads: int = 1,
    frame: Optional[bool] = None,
) -> Simulation:
    """Monte Carlo episodes of a scenario, as ``rftaxis simulate --runs RUNS --seed SEED --threads T``.

    seed: the master seed (default: the scenario's). Results are bit-identical for any thread count
    and equal to the CLI's. The GIL is released while the episodes run.
    frame: True -> DataFrame (needs pandas), False -> dict of numpy arrays, None -> DataFrame when
    pandas is importable.
    """
    summary, columns = _rftaxis._simulate(scenario, runs, seed, threads)
    return Simulation(summary, _table(columns, frame))


class Episode(NamedTuple):
    """One traced episode (episode()): numpy structured arrays, the columns of ``simulate --trajectory``."""

    moves: np.ndarray
    """time_s, true_x_m, true_y_m[, true_z_m], odom_x_m, odom_y_m[, odom_z_m]: after every move."""
    iterates: np.ndarray
    """k, true_*, odom_*: the optimiser's iterates (believed) and where the robot really was."""
    samples: np.ndarray
    """time_s, node, rssi_dbm, true_*, odom_*: every packet the robot heard."""
    contacts: np.ndarray
    """true_*: where a move was stopped by an obstacle."""
    optimum: np.ndarray
    """The optimum of the objective [m] (x, y[, z])."""
    estimate: np.ndarray
    """The robot's reported estimate, mapped to the world frame [m]."""
    result: Dict[str, Any]
    """The episode's metrics: the columns of ``simulate --episodes`` for this episode."""


def episode(scenario: Scenario, k: int = 0, seed: Optional[int] = None) -> Episode:
    """Episode k of the scenario under master seed `seed` (default: the scenario's), traced: what
    ``rftaxis simulate --seed SEED --trajectory CSV --episode K`` writes. GIL released while it runs."""
    d = _rftaxis._episode(scenario, k, seed)
    return Episode(
        moves=_structured(d["moves"]),
        iterates=_structured(d["iterates"]),
        samples=_structured(d["samples"]),
        contacts=_structured(d["contacts"]),
        optimum=d["optimum"],
        estimate=d["estimate"],
        result=d["result"],
    )


def read_rssi(
    pcap: PathLike,
    ta: Optional[str] = None,
    keep_bad_fcs: bool = False,
    all: bool = False,
    frame: Optional[bool] = None,
) -> Any:
    """RSSI per 802.11 frame of a radiotap pcap/pcapng file, as ``rftaxis rssi --pcap FILE [--ta MAC] --csv``.

    Columns: frame, time_s, ta, sa, signal_dbm, noise_dbm, antenna_signals_dbm (per chain:
    list of (antenna or None, dBm)), frequency_mhz, rate_mbps, bad_fcs; NaN / '' where a frame lacks
    the field. ta: keep only this transmitter; keep_bad_fcs: keep frames failing their FCS;
    all: also frames without a dBm signal. Raises CaptureError (with byte_offset) for a bad file,
    ConfigError for a bad MAC. A DataFrame when pandas is importable (see simulate's frame).
    """
    return _table(_rftaxis._read_rssi(os.fspath(pcap), ta, keep_bad_fcs, all), frame)


class Calibration(NamedTuple):
    """What calibrate() returns."""

    report: Dict[str, Any]
    """calibration.json: the object ``rftaxis calibrate --json`` prints."""
    radio_yaml: str
    """radio.yaml: a radio: block and nodes: list a scenario accepts (add a world: section)."""


def calibrate(
    survey: PathLike,
    nodes: Optional[Mapping[str, Sequence[float]]] = None,
    nodes_file: Optional[PathLike] = None,
    scenario: Optional[Scenario] = None,
    test: Optional[PathLike] = None,
    **options: Any,
) -> Calibration:
    """Fits the radio model to a measured survey, as ``rftaxis calibrate SURVEY`` (docs/calibrate.md).

    survey: tidy CSV x_m,y_m[,z_m],node,rssi_dbm[,time_s]. Node positions: `nodes`
    ({name: (x, y[, z])}, first), then `nodes_file` (node,x_m,y_m[,z_m]), then the scenario's nodes.
    test: a held-out survey to predict. options (the CLI's flags): reference_distance_m,
    min_distance_m, bin_width_m, max_lag_m, confidence, bootstrap, block_m, min_readings, neighbours,
    global_kriging, maximum, seed, threads; defaults as the CLI's. Bit-identical to the CLI for the
    same options, for any thread count.
    """
    fspath = lambda p: None if p is None else os.fspath(p)  # noqa: E731
    nodes_arg = None if nodes is None else {str(k): [float(x) for x in v] for k, v in nodes.items()}
    report, radio_yaml = _rftaxis._calibrate(
        os.fspath(survey), nodes_arg, fspath(nodes_file), scenario, fspath(test), **options
    )
    return Calibration(report, radio_yaml)


class Location(NamedTuple):
    """What locate() returns."""

    report: Dict[str, Any]
    """locate.json: the object ``rftaxis locate --json`` prints."""
    posteriors: Dict[str, Dict[str, Any]]
    """Per node: ``probability`` (ny, nx) p(cell) with row 0 the bottom row (y up), ``probability_by_height``
    (heights, ny, nx), the cell centres ``x_m`` (nx) and ``y_m`` (ny), ``heights_m`` and
    ``height_probability``, and ``reference_z_m`` (the receiver antenna the heights are above)."""


def locate(
    survey: PathLike,
    scenario: Optional[Scenario] = None,
    bounds: Optional[Sequence[float]] = None,
    nodes: Optional[Sequence[str]] = None,
    truth: Optional[PathLike] = None,
    **options: Any,
) -> Location:
    """Where is the node? ``rftaxis locate SURVEY`` as a call (docs/locate.md).

    survey: a recorded drive, tidy CSV x_m,y_m[,z_m],node,rssi_dbm[,time_s]. scenario: the floor plan
    (world.bounds, walls, map; never its nodes). bounds: (x0, y0, x1, y1) [m]. nodes: which to locate
    (default all). truth: node positions CSV, for scoring only. options (the CLI's flags): margin_m,
    grid_m, heights_m (a list), bin_m, correlation_m, weight, radius_m, curve_step_m; defaults as the CLI's. The
    report's numbers equal the CLI's to the last bit.
    """
    fspath = lambda p: None if p is None else os.fspath(p)  # noqa: E731
    b = None if bounds is None else [float(v) for v in bounds]
    report, posteriors = _rftaxis._locate(
        os.fspath(survey), scenario, b, nodes=list(nodes or []), truth=fspath(truth), **options
    )
    return Location(report, posteriors)
