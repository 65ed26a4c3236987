"""Input checks at the Python edge: a series is a finite 1-D float64 array, named in the message."""

from typing import Any

import numpy as np

from .errors import SeriesError, SettingsError

__all__ = ["as_series", "count"]


def as_series(data: Any, name: str = "data") -> np.ndarray:
    """``data`` as a C-contiguous 1-D float64 array (no copy when it already is one)."""
    if isinstance(data, (str, bytes)):
        raise TypeError(f"{name}: expected a 1-D array of numbers, got {type(data).__name__}")
    if isinstance(data, np.ma.MaskedArray):
        if np.ma.count_masked(data):
            raise SeriesError(
                f"{name}: {np.ma.count_masked(data)} masked sample(s): a series must be evenly sampled, so "
                "masked samples can be neither used nor dropped here (fill them, or cut the series)"
            )
        data = np.ma.getdata(data)
    try:
        a = np.asarray(data)
    except Exception as e:  # ragged lists and the like
        raise TypeError(f"{name}: cannot be read as an array of numbers ({e})") from None
    if a.dtype.kind not in "biuf":
        raise TypeError(
            f"{name}: expected real numbers, got an array of dtype {a.dtype}"
            + (" (complex values: pass the real part or the modulus)" if a.dtype.kind == "c" else "")
        )
    if a.ndim != 1:
        raise SeriesError(
            f"{name}: expected a 1-D series, got an array of shape {a.shape}"
            + (" (pass one column, e.g. data[:, 0], or data.ravel())" if a.ndim == 2 else "")
        )
    if a.size == 0:
        raise SeriesError(f"{name}: the series is empty")
    return np.ascontiguousarray(a, dtype=np.float64)


def count(name: str, value: Any, minimum: int, optional: bool = False) -> Any:
    """A whole-number setting (samples, a dimension) of at least ``minimum``, named in the
    message otherwise; ``None`` passes when ``optional``."""
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise SettingsError(f"{name} = {value!r}: expected a whole number ≥ {minimum}")
    if value < minimum:
        raise SettingsError(f"{name} = {value}: expected a whole number ≥ {minimum}")
    return int(value)
