"""Checks of scalar inputs that raise errors naming the field, the value and what is allowed."""

from __future__ import annotations

import math
import numbers

import numpy as np


def number(owner: str, name: str, value, *, allow_inf: bool = False) -> float:
    """Return ``value`` as a float, or raise if it is not a real number (NaN never passes)."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise TypeError(f"{owner}.{name} must be a real number; got {value!r} ({type(value).__name__})")
    value = float(value)
    if math.isnan(value) or (math.isinf(value) and not allow_inf):
        allowed = "a finite number" if not allow_inf else "a number (infinity allowed), not NaN"
        raise ValueError(f"{owner}.{name} must be {allowed}; got {value!r}")
    return value


def positive(owner: str, name: str, value, *, allow_zero: bool = False, allow_inf: bool = False) -> float:
    """A number > 0 (or >= 0 with ``allow_zero``, for an element the model allows to be missing)."""
    value = number(owner, name, value, allow_inf=allow_inf)
    if value < 0 or (value == 0 and not allow_zero):
        what = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{owner}.{name} must be {what}; got {value!r}")
    return value


def in_interval(owner: str, name: str, value, low: float, high: float) -> float:
    """A number in the open interval (low, high)."""
    value = number(owner, name, value)
    if not low < value < high:
        raise ValueError(f"{owner}.{name} must lie in ({low:g}, {high:g}); got {value!r}")
    return value


def _numeric(name: str, values) -> np.ndarray:
    """``values`` as a float array; strings, booleans and objects are refused (``np.asarray("25", float)``
    would quietly read a string as a number)."""
    raw = np.asarray(values)
    if raw.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be numbers; got {values!r} ({raw.dtype.kind!r} data)")
    return raw.astype(float)


def array(name: str, values, *, allow_empty: bool = False, finite: bool = True) -> np.ndarray:
    """A scalar or 1-D sequence of real numbers as a 1-D float array (not empty, finite unless told)."""
    arr = np.atleast_1d(_numeric(name, values))
    if arr.ndim != 1:
        raise ValueError(f"{name} must be a scalar or a 1-D sequence; got shape {arr.shape}")
    if arr.size == 0 and not allow_empty:
        raise ValueError(f"{name} must not be empty")
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite; got {arr[~np.isfinite(arr)][:3].tolist()}")
    return arr


def single(owner: str, name: str, value) -> float:
    """One real number: a sequence of one is accepted, a longer one refused (not cut to its first value)."""
    arr = np.atleast_1d(_numeric(f"{owner}.{name}", value))
    if arr.size != 1:
        raise ValueError(
            f"{owner}.{name} takes one value; got {arr.size} ({arr.ravel()[:4].tolist()}): call once per value"
        )
    return number(owner, name, float(arr.ravel()[0]))


def count(owner: str, name: str, value, minimum: int = 1) -> int:
    """A whole number >= minimum (not a bool, not 2.5)."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, np.integer)):
        if not (isinstance(value, (float, np.floating)) and float(value).is_integer()):
            raise TypeError(f"{owner}.{name} must be a whole number; got {value!r}")
    value = int(value)
    if value < minimum:
        raise ValueError(f"{owner}.{name} must be >= {minimum}; got {value!r}")
    return value


def frequencies(name: str, values, *, allow_zero: bool = True) -> np.ndarray:
    """A 1-D array of finite frequencies [Hz] (``allow_zero=False`` rejects 0 Hz)."""
    arr = np.atleast_1d(_numeric(name, values))
    if arr.ndim != 1:
        raise ValueError(f"{name} must be a scalar or a 1-D sequence; got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite; got {arr[~np.isfinite(arr)][:3].tolist()}")
    if not allow_zero and np.any(arr == 0):
        raise ValueError(f"{name} must not contain 0 Hz here")
    return arr


#: the most memory [bytes] one array of a result may take before the request is refused
MEMORY_LIMIT = 4 * 2**30


def memory(owner: str, what: str, nbytes: float) -> None:
    """Refuse, before allocating, a request whose ``what`` would take more than :data:`MEMORY_LIMIT`."""
    if nbytes > MEMORY_LIMIT:
        raise ValueError(
            f"{owner}: {what} would take {nbytes / 2**30:.3g} GiB (limit {MEMORY_LIMIT / 2**30:g} GiB); "
            "ask for fewer points"
        )


def _short(value) -> str:
    """``repr(value)`` cut to a line (a bad value may be a long or deeply nested list)."""
    import reprlib

    short = reprlib.Repr()
    short.maxstring = short.maxother = 60
    short.maxlist = short.maxtuple = short.maxdict = 6
    short.maxlevel = 2
    return short.repr(value)


def _flat(values, depth: int = 0):
    """The leaves of nested lists and tuples (``values`` is known to make a regular array)."""
    for v in values:
        if isinstance(v, (list, tuple)) and depth < 32:
            yield from _flat(v, depth + 1)
        else:
            yield v


def numeric_array(name: str, values, *, unit: str = "") -> np.ndarray:
    """A number or a flat sequence of real numbers as a 1-D float array (maybe empty, maybe not finite: the caller
    checks those), for a value that may come from a user's YAML or JSON: booleans, strings (numeric ones too: no
    quiet ``float("25")``), mappings, complex numbers and nested or ragged lists are refused with a TypeError (a
    ValueError for a nested regular list) naming ``name``, the value, the rule and what to give instead."""
    form = f"a number or a list of numbers{f' [{unit}]' if unit else ''}, e.g. [25.0, 83.0]"
    if isinstance(values, (str, bytes)):
        raise TypeError(
            f"{name} must be {form}; got the text {_short(values)}: write the numbers themselves "
            "(unquoted in YAML), not text"
        )
    if isinstance(values, dict):
        raise TypeError(f"{name} must be {form}; got a mapping {_short(values)}: give the numbers as a list")
    if isinstance(values, (bool, np.bool_)):
        raise TypeError(f"{name} must be {form}; got {values!r}, a boolean: write a number")
    try:
        raw = np.asarray(values)
    except (TypeError, ValueError):  # NumPy's "inhomogeneous shape"
        raw = None
    if raw is None or raw.dtype == object and raw.ndim > 0 and any(isinstance(v, (list, tuple)) for v in raw.flat):
        raise TypeError(
            f"{name} must be {form}, one flat list; got {_short(values)}, a list of lists of "
            "different lengths (or of other things)"
        )
    if raw.ndim > 1:
        raise ValueError(
            f"{name} must be {form}, one flat list; got a nested list of shape {raw.shape}: {_short(values)}"
        )
    if raw.dtype.kind in "iuf" and not isinstance(values, (list, tuple)):
        return np.atleast_1d(raw.astype(float))  # a number or an array of numbers
    # a list may mix numbers with booleans or numeric text that NumPy would convert quietly
    for item in _flat(values) if isinstance(values, (list, tuple)) else raw.ravel():
        if isinstance(item, (bool, np.bool_)):
            raise TypeError(
                f"{name} must be {form}; got {_short(values)}, which holds the boolean {item!r}: "
                "write numbers (true/false are not numbers here)"
            )
        if isinstance(item, (str, bytes, np.str_)):
            raise TypeError(
                f"{name} must be {form}; got {_short(values)}, which holds the text {_short(item)}: "
                "write the numbers themselves (unquoted in YAML), not text"
            )
        if not isinstance(item, (numbers.Real, np.floating, np.integer)):
            raise TypeError(
                f"{name} must be {form}; got {_short(values)}, which holds {_short(item)} "
                f"({type(item).__name__}), not a real number"
            )
    return np.atleast_1d(raw.astype(float))
