"""Type stubs of the compiled module rftaxis._rftaxis (python/src/*.cpp)."""

from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union
import os

import numpy as np
import numpy.typing as npt

_Overrides = Union[Mapping[str, Any], Sequence[str]]
_Points = npt.NDArray[np.float64]

class Error(RuntimeError):
    """Base of every error rftaxis raises."""

class ConfigError(Error):
    """str(): FILE:LINE: KEY: REASON, as the CLI prints it."""
    file: str
    line: int
    key: str
    reason: str

class CaptureError(Error):
    byte_offset: int

class Field:
    """The radio field of one episode's world."""
    def mean_dbm(self, points: _Points) -> npt.NDArray[np.float64]:
        """(N, 2|3) float64 points [m] -> (N, nodes) large-scale received power [dBm]."""
    def received_dbm(self, points: _Points) -> npt.NDArray[np.float64]:
        """(N, 2|3) float64 points [m] -> (N, nodes) received power with fading [dBm]."""
    @property
    def node_names(self) -> List[str]: ...
    @property
    def dimensions(self) -> int: ...
    @property
    def wavelength_m(self) -> float: ...
    @property
    def seed(self) -> int: ...
    @property
    def episode(self) -> int: ...

class Scenario:
    """A validated scenario, read as the CLI reads --scenario FILE --set key=value."""
    @staticmethod
    def load(path: Union[str, "os.PathLike[str]"]) -> Scenario: ...
    @staticmethod
    def from_yaml(text: str, source: str = "<python>") -> Scenario: ...
    @staticmethod
    def default() -> Scenario: ...
    def with_overrides(self, overrides: _Overrides) -> Scenario: ...
    def to_yaml(self) -> str: ...
    def field(self, episode: int = 0, seed: Optional[int] = None) -> Field: ...
    @property
    def source(self) -> str: ...
    @property
    def overrides(self) -> List[str]: ...
    @property
    def seed(self) -> int: ...
    @property
    def dimensions(self) -> int: ...
    @property
    def algorithm(self) -> str: ...
    @property
    def node_names(self) -> List[str]: ...
    @property
    def success_radius_m(self) -> float: ...
    @property
    def bounds(self) -> Tuple[Tuple[float, float, float], Tuple[float, float, float]]: ...

def _simulate(
    scenario: Scenario, runs: int, seed: Optional[int] = None, threads: int = 1
) -> Tuple[Dict[str, Any], Dict[str, np.ndarray]]: ...
def _episode(scenario: Scenario, k: int, seed: Optional[int] = None) -> Dict[str, Any]: ...
def _read_rssi(
    pcap: str, ta: Optional[str] = None, keep_bad_fcs: bool = False, all: bool = False
) -> Dict[str, np.ndarray]: ...
def _calibrate(
    survey: str,
    nodes: Optional[Dict[str, List[float]]] = None,
    nodes_file: Optional[str] = None,
    scenario: Optional[Scenario] = None,
    test: Optional[str] = None,
    reference_distance_m: float = ...,
    min_distance_m: float = ...,
    bin_width_m: float = ...,
    max_lag_m: float = ...,
    confidence: float = ...,
    bootstrap: int = ...,
    block_m: float = ...,
    min_readings: int = ...,
    neighbours: int = ...,
    global_kriging: bool = ...,
    maximum: bool = ...,
    seed: int = ...,
    threads: int = ...,
) -> Tuple[Dict[str, Any], str]: ...
def _locate(
    survey: str,
    scenario: Optional[Scenario] = None,
    bounds: Optional[List[float]] = None,
    margin_m: float = ...,
    nodes: List[str] = ...,
    truth: Optional[str] = None,
    grid_m: float = ...,
    heights_m: List[float] = ...,
    bin_m: float = ...,
    correlation_m: float = ...,
    weight: float = ...,
    radius_m: float = ...,
    curve_step_m: float = ...,
) -> Tuple[Dict[str, Any], Dict[str, Dict[str, Any]]]: ...
