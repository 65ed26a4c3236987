"""The implementation behind the package :mod:`tetherlyap` (which re-exports its public names)."""


import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core, errors, nolds
from ._input import as_series, count
from ._records import Record, convert, record
from .nolds import lyap_e, lyap_r
from .errors import (
    AnalysisError,
    Error,
    InternalError,
    Interrupted,
    LogError,
    NumericalError,
    ScenarioError,
    SeriesError,
    SettingsError,
    SweepError,
    SystemFileError,
    TrimError,
)

__version__: str = _core.__version__

# The public names (the package re-exports exactly these).
__all__ = [
    "Record",
    "SeriesResult",
    "Spectrum",
    "MaxExponent",
    "Simulation",
    "Analysis",
    "TrimPoint",
    "FlightLog",
    "FlightStability",
    "SweepResult",
    "EnvelopeResult",
    "Scenario",
    "lyap_r",
    "lyap_e",
    "lyap_series",
    "lyapunov_spectrum",
    "clv",
    "Clv",
    "max_exponent",
    "simulate",
    "analyze",
    "trim",
    "read_flight_log",
    "flightlog",
    "sweep",
    "read_sweep_folder",
    "envelope",
    "errors",
    "nolds",
    "Error",
    "SeriesError",
    "SettingsError",
    "SystemFileError",
    "ScenarioError",
    "SweepError",
    "LogError",
    "TrimError",
    "AnalysisError",
    "NumericalError",
    "Interrupted",
    "InternalError",
    "set_limits",
    "limits",
    "__version__",
]

PathLike = Union[str, "os.PathLike[str]"]


class SeriesResult(Record):
    """Exponents of a time series (the fields of ``tetherlyap lyap-series --json``).

    ``lyapunov`` (1/s) is the largest exponent and ``exponents`` (1/s) all of them;
    ``emb_dim``, ``lag``, ``theiler``, ``trajectory_len`` are the settings run (samples);
    Rosenstein and Kantz add ``curve`` (⟨ln d⟩ per step), ``fit_range``, ``per_sample``,
    ``intercept``, ``r2``; Kantz ``eps``; Eckmann ``matrix_dim``, ``step``, ``min_nb``.
    ``periodic`` warns that the slope is a phase drift rather than chaos.
    """


class Spectrum(Record):
    """A Lyapunov spectrum: ``exponents`` (sorted, 1/time unit), ``stderr``, ``sum``,
    ``mean_trace`` (their sum must equal it), ``kaplan_yorke``, ``history.t`` and
    ``history.values`` (the running estimates), ``unsorted`` (Gram–Schmidt order)."""


class Clv(Record):
    """Covariant Lyapunov vectors along a window: ``t`` (N,), ``states`` (N, n),
    ``vectors`` (N, n, K: unit columns, sign arbitrary), ``log_growth`` (N, K: Σ ln |Φ v_i|
    from the window's start), ``exponents`` (finite-time covariant, 1/time unit),
    ``gram_schmidt``, ``angles`` (``split``, ``subspace``, ``smallest_pair``, ``pairs``,
    ``histogram``; radians), ``convergence`` (how far the vectors at the edges move when
    both spans are doubled), ``forward_span``, ``backward_span``, ``window``."""


class MaxExponent(Record):
    """The maximal exponent by two nearby trajectories: ``value``, ``stderr``, ``history``."""


class TrimPoint(Record):
    """A vertical equilibrium: ``altitude`` (m), ``rpm`` (each rotor), ``thrust`` (N),
    ``tether_pull`` (N), ``tension`` (N), ``cable_length`` (m)."""


class Analysis(Record):
    """A flight's stability (the fields of ``tetherlyap analyze --json``): the airborne
    flight's ``spectrum`` and ``stderr`` (1/s), ``channels`` (the paper's per-channel
    exponents by state name, 1/s), ``sum`` and ``mean_trace``, ``airborne`` (lift-off, end,
    why it ends); ``phases`` (each with the same fields); ``delta_gamma`` between phases;
    ``trajectory`` (a :class:`Simulation`)."""


class FlightLog(Record):
    """A logged flight on an even grid: ``t`` (s) and ``x``, ``y``, ``z`` (m), ``phi``,
    ``theta``, ``psi`` (rad) as arrays, ``dt`` (s), and what was damaged or dropped."""


class FlightStability(Record):
    """Per-phase, per-channel exponents of a log: ``phases[i].channels["z"].lyapunov``
    (1/s), ``.std``, ``.reliable``."""


class Simulation(Record):
    """A simulated flight: ``columns`` (``t`` and the CLI's trajectory.csv columns as
    arrays: x … r, rpm1 … rpm4, tension, tension_horizontal, cable_length, wind_x …
    wind_z, on_ground), ``events`` (lift-off, touchdown), ``summary``. ``sim["z"]`` is a
    column; :meth:`to_pandas` gives a DataFrame (needs pandas)."""

    def __getitem__(self, key: str) -> Any:
        if key in self._fields:
            return self._fields[key]
        return self._fields["columns"][key]

    def to_pandas(self) -> Any:
        """The columns as a ``pandas.DataFrame`` indexed by ``t``."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("Simulation.to_pandas needs pandas: pip install pandas") from None
        cols = self._fields["columns"]
        return pd.DataFrame({k: cols[k] for k in cols.keys()}).set_index("t")


class SweepResult(Record):
    """A stability map: ``axes`` (dotted keys), ``columns`` (quantities, each exponent
    followed by its ``_stderr``), ``rows`` (one per point: ``index``, ``values``,
    ``status``, ``error``, ``quantities``), ``quantities`` as a 2-D array (points ×
    columns, NaN where a point failed), and ``warnings`` (also issued as
    ``UserWarning``s: where a point's step is not the one asked for)."""

    def to_pandas(self) -> Any:
        """One row per point: the axes' values, status and quantities."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("SweepResult.to_pandas needs pandas: pip install pandas") from None
        data: Dict[str, Any] = {"index": [r.index for r in self.rows]}
        for k, axis in enumerate(self.axes):
            data[axis] = [r["values"][k] for r in self.rows]
        data["status"] = [r.status for r in self.rows]
        for k, c in enumerate(self.columns):
            data[c] = self.quantities[:, k] if len(self.rows) else []
        return pd.DataFrame(data)


class EnvelopeResult(Record):
    """A stability envelope: ``axes`` (dotted keys), ``quantity`` and ``level`` (the
    boundary is ``quantity = level``, below it the stable side), ``points`` (every
    evaluation: ``index``, ``values``, ``value``, ``stderr``, ``class`` — ``stable``,
    ``unstable``, ``inconclusive`` or ``failed`` — ``error``, ``round``, ``recheck``),
    ``boundary`` (one per boundary point: ``values``, ``axis``, ``cell``, ``kind`` —
    ``level``, ``inconclusive`` or ``failure`` — ``between``), ``boundary_points`` (the
    boundary's values as a 2-D array, points × axes, categorical values as NaN),
    ``operator_table`` (for each coarse value of the first axis, the stable ranges of the
    second), and the counts of ``tetherlyap envelope``'s ``results.json``:
    ``evaluations``, ``dense_points``, ``ratio``, ``rounds``, ``points_per_round``,
    ``classes``, ``boundary_points``, ``rechecked``."""


# ---- time series -------------------------------------------------------------------


def lyap_series(
    x: Any,
    dt: float = 1.0,
    method: str = "rosenstein",
    *,
    emb_dim: Optional[int] = None,
    lag: Optional[int] = None,
    theiler: Optional[int] = None,
    trajectory_len: Optional[int] = None,
    dim_method: str = "fnn",
    lag_method: str = "acf",
    eps: Optional[float] = None,
    fit_range: Optional[Tuple[int, int]] = None,
    matrix_dim: Optional[int] = None,
    min_nb: Optional[int] = None,
    nolds: bool = False,
    diagnostics: bool = False,
) -> SeriesResult:
    """Lyapunov exponents of a measured series, as ``tetherlyap lyap-series``.

    Args:
      x: the series (1-D, real, finite, not constant).
      dt: sampling interval (s); exponents are in 1/s.
      method: ``"rosenstein"`` (maximal exponent, nearest neighbours), ``"kantz"``
        (maximal exponent, ε-neighbourhoods) or ``"eckmann"`` (the spectrum from local
        linear maps).
      emb_dim: embedding dimension (default: from ``dim_method``).
      lag: delay in samples (default: from ``lag_method``).
      theiler: Theiler window in samples (default: the mean period of the power spectrum).
      trajectory_len: length of the divergence curve in samples (default
        ``max(20, 1.25 × mean period)``).
      dim_method: ``"fnn"`` (false nearest neighbours, one beyond the criterion) or
        ``"cao"`` (Cao 1997).
      lag_method: ``"acf"`` (autocorrelation below 1/e) or ``"ami"`` (first minimum of the
        average mutual information).
      eps: Kantz's neighbourhood radius (default: the median nearest-neighbour distance).
      fit_range: ``(a, b)``: fit steps ``a … b−1`` of the curve (default: automatic).
      matrix_dim: Eckmann: number of exponents (default: ``emb_dim``, else Cao's dimension).
      min_nb: Eckmann: least neighbours per fit (default ``min(2d, d + 4)``).
      nolds: Eckmann as nolds's ``lyap_e`` (needs ``emb_dim``).
      diagnostics: compute every embedding diagnostic, also those that choose nothing.

    Returns:
      A :class:`SeriesResult` with every chosen setting and the divergence curve.
    """
    a = as_series(x)
    if fit_range is not None:
        fit_range = (count("fit_range[0]", fit_range[0], 0), count("fit_range[1]", fit_range[1], 2))
    r = _core.lyap_series(
        a, float(dt), method, count("emb_dim", emb_dim, 1, True), count("lag", lag, 1, True),
        count("theiler", theiler, 0, True), count("trajectory_len", trajectory_len, 2, True),
        dim_method, lag_method, None if eps is None else float(eps), fit_range,
        count("matrix_dim", matrix_dim, 1, True), count("min_nb", min_nb, 1, True),
        bool(nolds), bool(diagnostics),
    )
    c = r["choice"]
    out: Dict[str, Any] = dict(c["settings"])
    out.update(
        method=r["method"], dt=r["dt"], samples=r["samples"], lyapunov=r["lyapunov"],
        exponents=r["exponents"], mean_period=c["mean_period"], fnn=c["fnn"], cao=c["cao"],
        lag_acf=c["lag_acf"], lag_ami=c["lag_ami"], periodic=r["periodicity"]["periodic"],
        line_share=r["periodicity"]["line_share"], eps=r["eps"],
    )
    if r["divergence"] is not None:
        out.update(r["divergence"])
    if r["eckmann"] is not None:
        s, e = r["eckmann"]["settings"], r["eckmann"]["result"]
        out.update(
            matrix_dim=s["matrix_dim"], step=s["step"], min_nb=s["min_nb"], theiler=s["theiler"],
            nolds=bool(nolds), per_sample=e["per_sample"], counts=e["counts"], n=e["n"],
            mean_neighbours=e["mean_neighbours"], fit_range=None, r2=None,
        )
    return record(SeriesResult, out)


# ---- systems -----------------------------------------------------------------------


def _path(p: Any, name: str) -> str:
    """A path argument as text: ``str``, ``bytes`` (decoded as the file system does) or any
    ``os.PathLike``; a clear ``TypeError`` naming the argument otherwise."""
    if isinstance(p, (str, bytes, os.PathLike)):
        return os.fsdecode(os.fspath(p))
    raise TypeError(f"{name}: expected a path (str, bytes or os.PathLike), got {type(p).__name__}")


def _number(name: str, v: Any) -> float:
    """A real number (``int``, ``float`` or a numpy scalar, not ``bool`` or text), named in
    the :class:`SettingsError` otherwise."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise SettingsError(f"{name} = {v!r}: expected a real number, got {type(v).__name__}")
    return float(v)


def _system_args(system: Any, params: Optional[Mapping[str, float]]) -> Tuple[str, List[Tuple[str, float]]]:
    if isinstance(system, (bytes, os.PathLike)):
        system = _path(system, "system")
    if not isinstance(system, str):
        raise TypeError(f"system: expected a built-in name, a path or TOML text, got {type(system).__name__}")
    if params is not None and not isinstance(params, Mapping):
        raise SettingsError(f"params: expected a mapping of names to numbers, got {type(params).__name__}")
    items = [(str(k), _number(f"params[{k!r}]", v)) for k, v in (params or {}).items()]
    return system, items


def _floats(v: Optional[Sequence[float]], name: str) -> Optional[List[float]]:
    if v is None:
        return None
    a = np.asarray(v, dtype=np.float64)
    if a.ndim != 1:
        raise SettingsError(f"{name}: expected a 1-D sequence of numbers, got shape {a.shape}")
    return [float(t) for t in a]


def lyapunov_spectrum(
    system: Union[str, "os.PathLike[str]"],
    params: Optional[Mapping[str, float]] = None,
    *,
    x0: Optional[Sequence[float]] = None,
    time: Optional[float] = None,
    transient: Optional[float] = None,
    dt: Optional[float] = None,
    tau: Optional[float] = None,
    exponents: Optional[int] = None,
    batches: int = 20,
    integrator: str = "rk4",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    frame: str = "auto",
    frame_seed: int = 1,
) -> Spectrum:
    """The Lyapunov spectrum by tangent-space integration with QR re-orthonormalisation,
    as ``tetherlyap lyap``.

    Args:
      system: ``"lorenz"``, ``"rossler"``, ``"henon"``, ``"logistic"``, a TOML system file's
        path, or its text (any string with a newline).
      params: parameter values by name (``{"rho": 28}``).
      x0: initial state (default: the system's).
      time: accumulation window (time units, or iterations for a map; default: the system's).
      transient: time before accumulation (default: the system's).
      dt: the fixed step of RK4 or SDIRK2 (default: the system's).
      tau: re-orthonormalisation interval (default: the system's).
      exponents: how many (default: all).
      batches: batches for the batch-means standard errors.
      integrator: ``"rk4"``, ``"sdirk2"`` (implicit, L-stable: stiff systems) or
        ``"dopri5"`` (adaptive; ``rtol``, ``atol``).
      frame: the initial tangent frame: ``"auto"`` (the identity for a full spectrum, a
        random orthonormal frame of seed ``frame_seed`` for fewer exponents, so that no
        invariant coordinate subspace hides the largest ones), ``"identity"`` or
        ``"random"``. The result's ``frame`` says which was used.

    Returns:
      A :class:`Spectrum`. A failure raises :class:`NumericalError` with ``.t``,
      ``.state`` and ``.partial`` (the intervals finished).
    """
    s, p = _system_args(system, params)
    r = _core.lyapunov_spectrum(
        s, p, _floats(x0, "x0"), time, transient, dt, tau, exponents, int(batches), integrator,
        float(rtol), float(atol), str(frame), count("frame_seed", frame_seed, 0),
    )
    return record(Spectrum, r)


def clv(
    system: Union[str, "os.PathLike[str]"],
    params: Optional[Mapping[str, float]] = None,
    *,
    x0: Optional[Sequence[float]] = None,
    time: Optional[float] = None,
    transient: Optional[float] = None,
    dt: Optional[float] = None,
    tau: Optional[float] = None,
    exponents: Optional[int] = None,
    integrator: str = "rk4",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    forward: Optional[float] = None,
    backward: Optional[float] = None,
    seed: int = 7,
    frame: str = "auto",
    frame_seed: int = 1,
) -> Clv:
    """Covariant Lyapunov vectors by Ginelli's method along the window of
    :func:`lyapunov_spectrum` (the same settings), as ``tetherlyap lyap --clv``.

    Args:
      forward: forward span, inside the transient: the frame starts this long before the
        window (default: half the transient).
      backward: backward span integrated after the window (default: the forward span).
      seed: seed of the backward pass's random upper-triangular start.

    Returns:
      A :class:`Clv` with one row per QR time of the window. A failure raises
      :class:`NumericalError` with ``.t``, ``.state`` and ``.partial`` (the vectors over
      what finished, as a dict).
    """
    s, p = _system_args(system, params)
    r = _core.clv(
        s, p, _floats(x0, "x0"), time, transient, dt, tau, exponents, integrator,
        float(rtol), float(atol), forward, backward, count("seed", seed, 0), str(frame),
        count("frame_seed", frame_seed, 0),
    )
    vectors = np.asarray(r.pop("vectors"), dtype=np.float64)
    n = len(r["vars"])
    k = int(r["k"])
    vectors = vectors.reshape(len(r["t"]), k, n).transpose(0, 2, 1)
    out = record(Clv, r)
    fields = dict(out._fields)
    fields["vectors"] = np.ascontiguousarray(vectors)
    fields["t"] = np.asarray(r["t"], dtype=np.float64)
    return Clv(fields)


def max_exponent(
    system: Union[str, "os.PathLike[str]"],
    params: Optional[Mapping[str, float]] = None,
    *,
    x0: Optional[Sequence[float]] = None,
    time: Optional[float] = None,
    transient: Optional[float] = None,
    dt: Optional[float] = None,
    tau: Optional[float] = None,
    batches: int = 20,
    integrator: str = "rk4",
    rtol: float = 1e-8,
    atol: float = 1e-10,
) -> MaxExponent:
    """The maximal exponent from two nearby trajectories (Benettin's renormalisation): the
    independent check of :func:`lyapunov_spectrum`'s first exponent (``lyap --check``).
    Arguments as :func:`lyapunov_spectrum`."""
    s, p = _system_args(system, params)
    r = _core.max_exponent(
        s, p, _floats(x0, "x0"), time, transient, dt, tau, int(batches), integrator,
        float(rtol), float(atol),
    )
    return record(MaxExponent, r)


# ---- the tethered model ------------------------------------------------------------


_UNSET: Any = object()


class Scenario:
    """A tethered-quadrotor scenario: a built-in preset or a TOML scenario file, with
    overrides at dotted keys, each checked as a scenario file's value would be.

    A value, like a number or a string: :meth:`set` returns a new scenario and leaves this
    one as it was, so one base can give several variants. Scenarios compare equal when
    they are the same scenario; they can be copied, deep-copied and pickled.

    >>> base = Scenario.paper()
    >>> calm = base.set("wind.steady", [0, 0, 0])
    >>> windy = base.set("wind.steady", [6, 6, 0])      # m/s, east, north, up
    >>> calm == windy
    False
    """

    __slots__ = ("_s",)

    def __init__(self, core: Any) -> None:
        if not isinstance(core, _core.Scenario):
            raise TypeError(
                "Scenario(...) is made by Scenario.paper(), Scenario.preset(name) or Scenario.from_toml(path_or_text)"
            )
        self._s = core

    @staticmethod
    def paper() -> "Scenario":
        """The paper's Case 1 (the ``paper`` preset)."""
        return Scenario(_core.Scenario.paper())

    @staticmethod
    def preset(name: str) -> "Scenario":
        """A built-in preset: ``"paper"`` or ``"paper-flight"``."""
        if not isinstance(name, str):
            raise TypeError(f"name: expected a preset name (str), got {type(name).__name__}")
        return Scenario(_core.Scenario.preset(name))

    @staticmethod
    def from_toml(path_or_text: Union[str, bytes, "os.PathLike[str]"]) -> "Scenario":
        """A scenario from a TOML file's path (``str``, ``bytes`` or ``os.PathLike``) or
        from TOML text. A string that names no file (and does not look like a path: no
        ``/``, no ``.toml`` ending) is read as TOML text; one that is neither is refused
        saying both."""
        if isinstance(path_or_text, (bytes, os.PathLike)):
            path = _path(path_or_text, "path_or_text")
            try:
                with open(path, encoding="utf-8") as f:
                    text = f.read()
            except OSError as e:
                raise ScenarioError(f"cannot read scenario {path}: {e.strerror}", key="file", source=path) from None
            return Scenario(_core.Scenario.from_toml_text(text, path))
        if not isinstance(path_or_text, str):
            raise TypeError(f"path_or_text: expected a path or TOML text, got {type(path_or_text).__name__}")
        looks_like_path = "\n" not in path_or_text and "=" not in path_or_text and (
            path_or_text.endswith(".toml") or "/" in path_or_text or os.sep in path_or_text
        )
        if "\n" not in path_or_text and (os.path.isfile(path_or_text) or looks_like_path):
            try:
                with open(path_or_text, encoding="utf-8") as f:
                    text = f.read()
            except OSError as e:
                raise ScenarioError(
                    f"cannot read scenario {path_or_text}: {e.strerror}", key="file", source=path_or_text
                ) from None
            return Scenario(_core.Scenario.from_toml_text(text, path_or_text))
        try:
            return Scenario(_core.Scenario.from_toml_text(path_or_text, "<string>"))
        except ScenarioError as e:
            if "\n" in path_or_text:
                raise
            shown = path_or_text if len(path_or_text) <= 60 else path_or_text[:57] + "..."
            lines = [ln.strip() for ln in str(e).splitlines() if ln.strip() and not ln.strip().startswith("|")]
            why = "; ".join(lines[:1] + lines[-1:]) if len(lines) > 1 else (lines[0] if lines else "")
            raise ScenarioError(
                f"{shown!r} is neither a scenario file (no such file) nor valid scenario TOML ({why})",
                key=getattr(e, "key", "toml"),
                source="<string>",
            ) from None

    def set(self, key: Union[str, Mapping[str, Any]], value: Any = _UNSET) -> "Scenario":
        """A new scenario: this one with ``value`` (number, bool, string, or a list or dict
        of them) at the dotted ``key``, e.g. ``"tether.tension"`` or ``"wind.steady[0]"``;
        this one is left as it was. ``set({key: value, ...})`` sets several together and
        checks them once (switching ``tether.model`` with the keys the new model needs).
        A bad key or value raises :class:`ScenarioError` naming it. A key set again
        replaces its earlier value (one entry per key in :attr:`overrides`), and a set
        costs the same however many came before."""
        if isinstance(key, Mapping):
            if value is not _UNSET:
                raise TypeError("set(mapping) takes no value: the mapping holds them")
            items = list(key.items())
        elif value is _UNSET:
            raise TypeError("set(key, value): the value is missing")
        else:
            items = [(key, value)]
        sets = []
        for k, v in items:
            if not isinstance(k, str):
                raise TypeError(f"key: expected a dotted key (str), got {type(k).__name__}")
            if isinstance(v, np.ndarray):
                v = v.tolist()
            elif isinstance(v, np.generic):
                v = v.item()
            sets.append((k, v))
        return Scenario(self._s.with_sets(sets))

    def copy(self) -> "Scenario":
        """The same scenario (a scenario never changes, so a copy is only ever a name)."""
        return Scenario(self._s)

    def __copy__(self) -> "Scenario":
        return self.copy()

    def __deepcopy__(self, memo: Dict[int, Any]) -> "Scenario":
        return self.copy()

    def __reduce__(self) -> Tuple[Any, Tuple[Any, ...]]:
        # Pickled as what makes it: the base and the overrides, applied again on loading.
        kind, data, source, overrides = self._s.state()
        return (_restore, (kind, data, source, [(k, v) for k, v in overrides]))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scenario):
            return NotImplemented
        return self.source == other.source and self.to_toml() == other.to_toml()

    def __hash__(self) -> int:
        return hash((self.source, self.to_toml()))

    def analyze(self, **settings: Any) -> "Analysis":
        """This scenario's :func:`analyze` (the same keywords, ``clv=True`` among them)."""
        return analyze(self, **settings)

    def to_toml(self) -> str:
        """The scenario with its overrides as TOML text (loadable by the CLI)."""
        return self._s.to_toml()

    @property
    def source(self) -> str:
        """Where it came from (``preset paper`` or the file)."""
        return self._s.source

    @property
    def overrides(self) -> List[Tuple[str, Any]]:
        """The overrides set, one per key, in the order each was last set."""
        return list(self._s.overrides)

    @property
    def phases(self) -> List[Tuple[str, float, float]]:
        """The scenario's named phases: ``(name, start, end)`` (s)."""
        return list(self._s.phases)

    def __repr__(self) -> str:
        return repr(self._s)


def _restore(kind: str, data: str, source: str, overrides: List[Tuple[str, Any]]) -> Scenario:
    """A pickled :class:`Scenario` back: its base with its overrides applied in order."""
    return Scenario(_core.Scenario.from_state(kind, data, source, overrides))


def _scenario(s: Any) -> Any:
    if isinstance(s, Scenario):
        return s._s
    if isinstance(s, (str, bytes, os.PathLike)):
        name = _path(s, "scenario")
        if name in _core.PRESETS:
            return Scenario.preset(name)._s
        return Scenario.from_toml(name)._s
    raise TypeError(f"scenario: expected a Scenario, a preset name or a path, got {type(s).__name__}")


def _simulation(d: Dict[str, Any]) -> Simulation:
    return record(Simulation, d)


def simulate(scenario: Union[Scenario, str] = "paper", *, as_frame: bool = False) -> Any:
    """Simulates a scenario, as ``tetherlyap simulate``.

    Returns:
      A :class:`Simulation` (``sim["z"]``, ``sim.events``, ``sim.summary``), or with
      ``as_frame=True`` a pandas DataFrame of the columns. A numerical failure raises
      :class:`NumericalError` with ``.t``, ``.state`` and ``.partial`` (the rows finished,
      a :class:`Simulation`).
    """
    try:
        sim = _simulation(_core.simulate(_scenario(scenario)))
    except NumericalError as e:
        if isinstance(getattr(e, "partial", None), dict):
            e.partial = _simulation(e.partial)
        raise
    return sim.to_pandas() if as_frame else sim


def _analysis(d: Dict[str, Any]) -> Analysis:
    traj = d.pop("trajectory", None)
    fields = {k: convert(v, k) for k, v in d.items()}
    if traj is not None:
        fields["trajectory"] = _simulation(traj)
    return Analysis(fields)


def analyze(
    scenario: Union[Scenario, str] = "paper",
    *,
    tau: float = 0.1,
    exponents: Optional[int] = None,
    tangents: str = "auto",
    clv: bool = False,
    clv_span: float = 3.0,
) -> Analysis:
    """Simulates a scenario and computes the Lyapunov spectrum of its airborne flight and
    of each phase, with the paper's per-channel exponents and Δγ, as ``tetherlyap analyze``.

    Args:
      scenario: a :class:`Scenario`, a preset name or a scenario file.
      tau: re-orthonormalisation interval (s).
      exponents: only the ``K`` largest exponents (default: all); the channel exponents
        are then the first ``K``, the same numbers the full analysis gives.
      tangents: ``"auto"`` (the Jacobian for the full spectrum, directional derivatives
        for fewer exponents), ``"jacobian"`` (tracks ``mean_trace``) or ``"directional"``
        (matrix-free; ``mean_trace`` is ``None``).
      clv: also the covariant Lyapunov vectors along the flight (``analyze --clv``): the
        result's ``clv`` has ``groups`` (the channels), ``flight`` and ``phases`` (each with
        ``exponents``, ``shares`` and ``scaled`` (vectors × groups), ``leading``,
        ``leading_channel``, ``leading_shares``), and ``clv`` (the run: angles,
        convergence, spans).
      clv_span: the forward span after lift-off and the backward span before the end (s).

    Returns:
      An :class:`Analysis`. A failure raises :class:`NumericalError` (or
      :class:`AnalysisError` when the vehicle never leaves the ground) with ``.partial``,
      the windows finished.
    """
    try:
        k = count("exponents", exponents, 1, True)
        return _analysis(
            _core.analyze(
                _scenario(scenario), float(tau), k, str(tangents), bool(clv), float(clv_span)
            )
        )
    except Error as e:
        partial = getattr(e, "partial", None)
        if isinstance(partial, dict):
            setattr(e, "partial", _analysis(partial))
        raise


def trim(
    scenario: Union[Scenario, str] = "paper",
    *,
    altitude: Optional[float] = None,
    rpm: Optional[float] = None,
) -> TrimPoint:
    """The vertical equilibrium above the winch, as ``tetherlyap trim``: the rotor speed
    that holds ``altitude`` (m), or the altitude where the rotors at ``rpm`` balance weight
    and tether pull. Give exactly one."""
    return record(TrimPoint, _core.trim(_scenario(scenario), altitude, rpm))


# ---- flight logs -------------------------------------------------------------------

_CHANNELS: Tuple[str, ...] = tuple(_core.CHANNELS)


def read_flight_log(
    path: Union[str, "os.PathLike[str]"],
    *,
    dt: Optional[float] = None,
    max_gap: Optional[float] = None,
    allow_truncated: bool = False,
    time_column: str = "t",
    columns: Sequence[str] = _CHANNELS,
    drop_non_finite: bool = False,
    flight: Optional[int] = None,
) -> FlightLog:
    """A flight log on an even grid: a PX4 ULog file or an ArduPilot DataFlash log (told by
    their content; position in east-north-up, attitude as Z-Y-X Euler angles) or a CSV file with a header (``time_column`` and the six
    ``columns``, in x, y, z, φ, θ, ψ order), read by the same reader as the CLI's.

    Args:
      dt: resample to this step (s) (default: the log's median step; a CSV must be even).
      max_gap: refuse gaps longer than this (s).
      allow_truncated: read on past damaged records (reported in ``.skipped`` and
        ``.damage``) instead of raising :class:`LogError` with the byte ``.offset``.
      drop_non_finite: leave out CSV rows with a NaN or infinite cell (their count is
        ``.non_finite_dropped``) instead of raising :class:`LogError` naming the line.
      flight: which flight of a binary log holding several (split where the autopilot
        restarted or a gap is longer than ``max_gap``), from 1 in time order; default the
        longest. ``.flights`` lists them (start, end, duration, samples), ``.flight`` is
        the one read.
    """
    p = _path(path, "path")
    if _core.log_format(p) != "csv":
        return record(FlightLog, _core.read_ulog(p, dt, max_gap, bool(allow_truncated), flight))
    if len(columns) != 6:
        raise SettingsError(f"columns: expected 6 names (x, y, z, phi, theta, psi), got {len(columns)}")
    cols, dropped = _core.read_csv_columns(p, [time_column, *columns], bool(drop_non_finite))
    t, chans = cols[0], list(cols[1:])
    d = _core.log_from_columns(t, chans, dt, max_gap)
    d.update(source=p, time_origin=0.0, damage=None, skipped=[], non_finite_dropped=len(dropped))
    return record(FlightLog, d)


def flightlog(
    log: Union[FlightLog, str, "os.PathLike[str]"],
    *,
    phases: Union[None, Mapping[str, Tuple[float, float]], Iterable[Tuple[str, float, float]]] = None,
    detect_phases: bool = False,
    **read_options: Any,
) -> FlightStability:
    """Stability of a logged flight per phase and channel, as ``tetherlyap flightlog``:
    Rosenstein's maximal exponent of each channel (automatic settings) and its standard
    deviation, with ``reliable`` false for a noise-like or periodic channel or a poor fit.

    Args:
      log: a :class:`FlightLog` or a path (read by :func:`read_flight_log` with
        ``read_options``).
      phases: ``{"hover": (30, 60)}`` or ``[("hover", 30, 60)]`` (s, in the log's time);
        default: the whole log.
      detect_phases: add the take-off, hover and landing found in the altitude.
    """
    if not isinstance(log, FlightLog):
        log = read_flight_log(log, **read_options)
    if phases is None:
        items: List[Tuple[str, float, float]] = []
    elif isinstance(phases, Mapping):
        items = [(str(k), float(v[0]), float(v[1])) for k, v in phases.items()]
    else:
        items = [(str(n), float(a), float(b)) for n, a, b in phases]
    chans = [np.ascontiguousarray(log[c], dtype=np.float64) for c in _CHANNELS]
    r = _core.log_stability(np.ascontiguousarray(log.t, dtype=np.float64), chans, items, bool(detect_phases))
    return record(FlightStability, r)


# ---- stability maps ----------------------------------------------------------------


def sweep(
    sweep_file: Union[str, "os.PathLike[str]"],
    *,
    threads: Optional[int] = None,
    directory: Union[None, str, "os.PathLike[str]"] = None,
    out: Union[None, str, "os.PathLike[str]"] = None,
    restart: bool = False,
) -> SweepResult:
    """Every point of a sweep file (its path, or its text), on ``threads`` threads (default:
    all cores), through the same function as ``tetherlyap sweep`` and its Slurm tasks: the
    same numbers whatever the thread count.

    Args:
      directory: where the relative paths of sweep *text* are taken from (default: the
        working directory); a file's own folder is used for a path.
      out: a sweep folder to write the rows into, exactly as ``tetherlyap sweep --out``
        writes it (``sweep.json``, ``rows.csv`` under its lock), and to resume from: the
        points already there are read, not computed again; at the end the folder is
        merged into ``results.csv`` and ``results.json`` as the CLI's local run merges
        it. ``tetherlyap sweep merge`` and :func:`read_sweep_folder` read it.
      restart: discard the folder's rows of another sweep instead of refusing.
    """
    s = _path(sweep_file, "sweep_file")
    where = _path(directory, "directory") if directory is not None else os.getcwd()
    folder = _path(out, "out") if out is not None else None
    d = _core.run_sweep(s, where, count("threads", threads, 1, True), folder, bool(restart))
    return _sweep_result(d)


def read_sweep_folder(folder: Union[str, "os.PathLike[str]"]) -> SweepResult:
    """The rows of a sweep folder written by ``tetherlyap sweep`` (local, sharded or on
    Slurm) or by :func:`sweep` with ``out``: every row file, each row checked against the
    folder's sweep (``invalid_rows`` lists those left out), in index order."""
    return _sweep_result(_core.read_sweep_folder(_path(folder, "folder")))


def envelope(
    envelope_file: Union[str, "os.PathLike[str]"],
    *,
    threads: Optional[int] = None,
    directory: Union[None, str, "os.PathLike[str]"] = None,
) -> EnvelopeResult:
    """The stability envelope of an envelope file (its path, or its text): the boundary
    where the quantity crosses the level, found by refining a coarse grid where the
    classes of its points differ (docs/cli/envelope.md), on ``threads`` threads (default:
    all cores). The points are ``tetherlyap envelope``'s, bit for bit, whatever the
    thread count.

    Args:
      directory: where the relative paths of envelope *text* are taken from (default: the
        working directory); a file's own folder is used for a path.
    """
    s = _path(envelope_file, "envelope_file")
    where = _path(directory, "directory") if directory is not None else os.getcwd()
    d = _core.run_envelope(s, where, count("threads", threads, 1, True))

    def number(v: Any) -> float:
        return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else np.nan

    fields = dict(d)
    fields["points"] = [Record({k: (np.nan if v is None and k in ("value", "stderr") else v) for k, v in p.items()}) for p in d["points"]]
    fields["boundary"] = [Record(b) for b in d["boundary"]]
    fields["operator_table"] = [Record(r) for r in d["operator_table"]]
    fields["boundary_points"] = np.array(
        [[number(v) for v in b["values"]] for b in d["boundary"]], dtype=np.float64
    ).reshape(len(d["boundary"]), len(d["axes"]))
    return EnvelopeResult(fields)


def _sweep_result(d: Dict[str, Any]) -> SweepResult:
    rows = d["rows"]
    q = np.array([r["quantities"] for r in rows], dtype=np.float64).reshape(len(rows), len(d["columns"]))
    result = record(SweepResult, {k: v for k, v in d.items() if k != "rows"})
    fields = result.to_dict()
    fields["rows"] = [Record({k: (np.nan if k == "quantities" and v is None else v) for k, v in r.items()}) for r in rows]
    fields["quantities"] = np.ascontiguousarray(q)
    return SweepResult(fields)


# ---- limits ------------------------------------------------------------------------


def set_limits(*, max_steps: Optional[float] = None, max_memory: Optional[float] = None) -> None:
    """Raises (or lowers) the limits every run is checked against before it starts, for
    the rest of the process (as the CLI's ``--max-steps`` and ``--max-memory``):
    ``max_steps`` integration steps or map iterations of one run (default 2e9) and
    ``max_memory`` gigabytes for the tables and grids one run allocates (default 4.3). A
    run that would pass them is refused at once with the number and the setting."""
    steps = None if max_steps is None else _number("max_steps", max_steps)
    gb = None if max_memory is None else _number("max_memory", max_memory)
    _core.set_limits(steps, None if gb is None else gb * 1e9)


def limits() -> Dict[str, float]:
    """The limits in force: ``max_steps`` and ``max_memory`` (GB)."""
    steps, bytes_ = _core.limits()
    return {"max_steps": steps, "max_memory": bytes_ / 1e9}
