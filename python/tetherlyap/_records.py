"""Results as plain Python objects: attribute access, ``to_dict()``, numbers as floats and
series as C-contiguous float64 numpy arrays."""

from typing import Any, Dict, Iterator

import numpy as np

# Fields that are index ranges, not series.
_TUPLES = {"fit_range", "requested", "airborne"}


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def convert(value: Any, key: str = "") -> Any:
    """Nested dicts become records; lists of numbers (or of equal-length number lists)
    become float64 arrays; index ranges become tuples."""
    if isinstance(value, dict):
        return Record({k: convert(v, k) for k, v in value.items()})
    if isinstance(value, (list, tuple)):
        if key in _TUPLES and all(_is_number(v) for v in value):
            return tuple(value)
        if value and all(_is_number(v) or v is None for v in value) and any(
            _is_number(v) for v in value
        ):
            return np.ascontiguousarray(
                [np.nan if v is None else v for v in value], dtype=np.float64
            )
        if (
            value
            and all(isinstance(v, list) and v and all(_is_number(x) for x in v) for v in value)
            and len({len(v) for v in value}) == 1
        ):
            return np.ascontiguousarray(value, dtype=np.float64)
        return [convert(v, key) for v in value]
    return value


class Record:
    """A result. Fields are attributes (``r.lyapunov``) and items (``r["lyapunov"]``);
    ``to_dict()`` gives plain dicts (arrays stay numpy arrays)."""

    __slots__ = ("_fields",)

    def __init__(self, fields: Dict[str, Any]) -> None:
        object.__setattr__(self, "_fields", dict(fields))

    def __getattr__(self, name: str) -> Any:
        try:
            return self._fields[name]
        except KeyError:
            raise AttributeError(
                f"{type(self).__name__} has no field {name!r} (fields: {', '.join(self._fields)})"
            ) from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __getitem__(self, key: str) -> Any:
        return self._fields[key]

    def __contains__(self, key: object) -> bool:
        return key in self._fields

    def __iter__(self) -> Iterator[str]:
        return iter(self._fields)

    def __len__(self) -> int:
        return len(self._fields)

    def __dir__(self) -> Any:
        return list(self._fields) + ["to_dict", "keys"]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Record):
            return NotImplemented
        a, b = self.to_dict(), other.to_dict()
        return _equal(a, b)

    def keys(self) -> Any:
        """The field names."""
        return self._fields.keys()

    def to_dict(self) -> Dict[str, Any]:
        """The fields as plain dicts and lists (numpy arrays kept)."""
        return {k: _plain(v) for k, v in self._fields.items()}

    def __repr__(self) -> str:
        parts = []
        for k, v in self._fields.items():
            if isinstance(v, np.ndarray):
                parts.append(f"{k}=array(shape={v.shape})")
            elif isinstance(v, (Record, list, dict)):
                parts.append(f"{k}=…")
            elif isinstance(v, float):
                parts.append(f"{k}={v:.6g}")
            else:
                parts.append(f"{k}={v!r}")
        return f"{type(self).__name__}({', '.join(parts)})"


def _plain(v: Any) -> Any:
    if isinstance(v, Record):
        return v.to_dict()
    if isinstance(v, list):
        return [_plain(x) for x in v]
    return v


def _equal(a: Any, b: Any) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_equal(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return bool(np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b))
    return bool(a == b) or (isinstance(a, float) and isinstance(b, float) and a != a and b != b)


def record(cls: type, fields: Dict[str, Any]) -> Any:
    """A record of class ``cls`` (a :class:`Record` subclass) from raw fields."""
    return cls({k: convert(v, k) for k, v in fields.items()})
