"""The exceptions tetherlyap raises, with the library's messages and their fields.

Every exception is a :class:`Error`; those about bad input are also :class:`ValueError`
(so code written for nolds, which raises ``ValueError``, keeps working).
"""

from typing import Any, List, Optional

__all__ = [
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
]


class Error(Exception):
    """Base class of every tetherlyap error. ``str(e)`` is the CLI's message."""

    def __init__(self, message: str, **fields: Any) -> None:
        super().__init__(message)
        for k, v in fields.items():
            setattr(self, k, v)


class SeriesError(Error, ValueError):
    """A series no estimator can use (constant, NaN, too short) or settings that do not fit it."""


class SettingsError(Error, ValueError):
    """A setting outside its range (a method name, a step, a tolerance)."""


class SystemFileError(Error, ValueError):
    """A system that cannot be loaded: unknown name, unreadable or invalid file (``FILE:LINE:COL``)."""


class ScenarioError(Error, ValueError):
    """A bad scenario: ``.source`` (file or preset) and the dotted ``.key``."""

    key: str
    source: str


class SweepError(Error, ValueError):
    """A bad sweep file: ``.source`` and ``.key``."""

    key: str
    source: str


class LogError(Error, ValueError):
    """A flight log that cannot be read; ``.offset`` is the damaged record's byte offset (or None)."""

    offset: Optional[int]


class TrimError(Error, ValueError):
    """No vertical equilibrium exists for the request (rotor limits, tether solve)."""


class AnalysisError(Error):
    """An analysis with nothing to analyse (the vehicle never leaves the ground); ``.partial`` if any."""


class NumericalError(Error, ArithmeticError):
    """A numerical blow-up: NaN, escape, singular Euler angles, a tether solve that fails.

    ``.t`` is the time (s) and ``.state`` the last good state (a list), where known;
    ``.partial`` is what the run finished (rows of a simulation, the windows of an
    analysis, the intervals of a spectrum), or None.
    """

    t: Optional[float]
    state: Optional[List[float]]
    partial: Any


class Interrupted(Error):
    """A run stopped on request (raised only by callers' own observers)."""


class InternalError(Error):
    """A bug of tetherlyap: a Rust panic caught at the boundary (its message and place).

    Please report it. Unlike pyo3's ``PanicException`` (a ``BaseException``), it is caught
    by ``except Exception``.
    """
