"""Type stubs of the extension module ``tetherlyap._core`` (thin conversions over the Rust
crates; the documented API is the ``tetherlyap`` package around it). Series arguments are
C-contiguous 1-D float64 arrays; results are plain dicts, lists, floats and numpy arrays."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
PRESETS: List[str]
"""The built-in scenario presets' names."""
CHANNELS: List[str]
"""The six channels of a flight, in order: x, y, z, phi, theta, psi."""

Array = npt.NDArray[np.float64]

def nolds_lyap_r(
    data: Array,
    emb_dim: int,
    lag: Optional[int],
    min_tsep: Optional[int],
    min_neighbors: int,
    trajectory_len: int,
    fit_offset: int,
) -> Dict[str, Any]:
    """nolds's lyap_r before the fit mode and tau: {lag, min_tsep, divergence, warnings}."""

def kernel_seconds_lyap_r(
    data: Array, emb_dim: int, lag: Optional[int], min_tsep: Optional[int], trajectory_len: int, repeats: int
) -> float:
    """Seconds per call of the Rust kernel behind nolds_lyap_r, timed inside Rust."""

def nolds_lyap_e(
    data: Array, emb_dim: int, matrix_dim: int, min_nb: Optional[int], min_tsep: int
) -> Dict[str, Any]:
    """nolds's lyap_e: {per_sample, counts, n, mean_neighbours, settings}."""

def lyap_series(
    data: Array,
    dt: float,
    method: str,
    emb_dim: Optional[int],
    lag: Optional[int],
    theiler: Optional[int],
    trajectory_len: Optional[int],
    dim_method: str,
    lag_method: str,
    eps: Optional[float],
    fit_range: Optional[Tuple[int, int]],
    matrix_dim: Optional[int],
    min_nb: Optional[int],
    nolds: bool,
    diagnostics: bool,
) -> Dict[str, Any]:
    """The library's Estimate: {method, dt, samples, choice, divergence, eps, eckmann,
    exponents (1/s), lyapunov (1/s), periodicity}."""

def lyapunov_spectrum(
    system: str,
    params: Sequence[Tuple[str, float]],
    x0: Optional[Sequence[float]],
    time: Optional[float],
    transient: Optional[float],
    dt: Optional[float],
    tau: Optional[float],
    exponents: Optional[int],
    batches: int,
    integrator: str,
    rtol: float,
    atol: float,
    frame: str = "auto",
    frame_seed: int = 1,
) -> Dict[str, Any]:
    """The library's Spectrum with history, system, vars, x0, time, transient, tau."""

def clv(
    system: str,
    params: Sequence[Tuple[str, float]],
    x0: Optional[Sequence[float]],
    time: Optional[float],
    transient: Optional[float],
    dt: Optional[float],
    tau: Optional[float],
    exponents: Optional[int],
    integrator: str,
    rtol: float,
    atol: float,
    forward: Optional[float],
    backward: Optional[float],
    seed: int,
    frame: str = "auto",
    frame_seed: int = 1,
) -> Dict[str, Any]:
    """The library's Clv with t, states, vectors (rows × K × n), log_growth, system,
    vars, x0."""

def max_exponent(
    system: str,
    params: Sequence[Tuple[str, float]],
    x0: Optional[Sequence[float]],
    time: Optional[float],
    transient: Optional[float],
    dt: Optional[float],
    tau: Optional[float],
    batches: int,
    integrator: str,
    rtol: float,
    atol: float,
) -> Dict[str, Any]:
    """The two-trajectory maximal exponent: {system, value, stderr, time, steps, history, x0}."""

class Scenario:
    """A scenario (a value): a preset or TOML text, with overrides at dotted keys."""

    @staticmethod
    def paper() -> "Scenario": ...
    @staticmethod
    def preset(name: str) -> "Scenario": ...
    @staticmethod
    def from_toml_text(text: str, source: str = "<string>") -> "Scenario": ...
    def with_sets(self, sets: List[Tuple[str, Any]]) -> "Scenario": ...
    def to_toml(self) -> str: ...
    def state(self) -> Tuple[str, str, str, List[Tuple[str, Any]]]: ...
    @staticmethod
    def from_state(kind: str, data: str, source: str, overrides: List[Tuple[str, Any]]) -> "Scenario": ...
    @property
    def source(self) -> str: ...
    @property
    def overrides(self) -> List[Tuple[str, Any]]: ...
    @property
    def phases(self) -> List[Tuple[str, float, float]]: ...

def simulate(scenario: Scenario) -> Dict[str, Any]:
    """{columns: {name: array}, events, summary, source, notes}."""

def analyze(scenario: Scenario, tau: float = 0.1, exponents: Optional[int] = None, tangents: str = "auto", clv: bool = False, clv_span: float = 3.0) -> Dict[str, Any]:
    """The analysis record of ``tetherlyap analyze --json`` with histories and the trajectory."""

def trim(scenario: Scenario, altitude: Optional[float] = None, rpm: Optional[float] = None) -> Dict[str, Any]:
    """The trim point of ``tetherlyap trim --json``."""

def log_format(path: Union[str, PathLike[str]]) -> str:
    """``ulog``, ``dataflash``, ``tlog`` or ``csv``, from the file's first bytes."""

def read_ulog(
    path: Union[str, PathLike[str]],
    dt: Optional[float] = None,
    max_gap: Optional[float] = None,
    allow_truncated: bool = False,
    flight: Optional[int] = None,
) -> Dict[str, Any]:
    """A ULog, DataFlash or MAVLink telemetry log (by its content), one flight of it (the longest by default; ``flights`` lists them): {t, x, y, z, phi, theta, psi (arrays), dt, source, time_origin, damage, skipped, non_finite_dropped}."""

def read_csv_columns(
    path: Union[str, "PathLike[str]"], names: Sequence[str], drop_non_finite: bool = False
) -> Tuple[List[Array], List[int]]:
    """The named columns of a CSV file and the lines of the rows left out."""

def log_from_columns(
    t: Array, channels: Sequence[Array], dt: Optional[float] = None, max_gap: Optional[float] = None
) -> Dict[str, Any]:
    """{t, x, y, z, phi, theta, psi (arrays), dt}."""

def log_stability(
    t: Array, channels: Sequence[Array], phases: Sequence[Tuple[str, float, float]], detect: bool
) -> Dict[str, Any]:
    """{phases: [{name, start, end, channels: {x: {...}, …}}], dt, phase_detection_failed}."""

def run_envelope(
    envelope: str,
    directory: Union[str, PathLike[str]],
    threads: Optional[int] = None,
) -> Dict[str, Any]:
    """{axes, points, boundary, hash} and the library's summary: {quantity, level, evaluations, dense_points, ratio, rounds, points_per_round, classes, boundary_points, operator_table, …}."""

def run_sweep(
    sweep: str,
    directory: Union[str, PathLike[str]],
    threads: Optional[int] = None,
    out: Optional[Union[str, PathLike[str]]] = None,
    restart: bool = False,
) -> Dict[str, Any]:
    """{axes, columns, rows, source, hash, points, warnings}."""

def read_sweep_folder(dir: Union[str, PathLike[str]]) -> Dict[str, Any]:
    """{axes, columns, rows, source, hash, points, invalid_rows, warnings}."""

def panic_through_the_guard() -> None:
    """Panics inside the bindings' guard: raises ``tetherlyap.errors.InternalError``."""

def set_limits(max_steps: Optional[float] = None, max_bytes: Optional[float] = None) -> None:
    """Sets the process-wide limits on one run's steps and memory (bytes)."""

def limits() -> Tuple[float, float]:
    """(max_steps, max_bytes) in force."""
