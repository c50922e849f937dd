"""Validation of controller gains at construction: one line naming the gain and what is allowed."""

from __future__ import annotations

import math

import numpy as np

from adaptleg.errors import InvalidInputError


def shown(value) -> str:
    """``value`` as a user typed it: a numpy scalar as its Python number (``-1.0``, not
    ``np.float64(-1.0)``), an array as a list."""
    if value is np.ma.masked:
        return "masked"
    if isinstance(value, (np.generic, np.ndarray)):
        value = value.tolist()
    return repr(value)


def number(name: str, value, wanted: str = "a number") -> float:
    """``value`` as a float: a real number (a Python or numpy int or float, or a 0-d array of
    one), else one line naming it. A string, None, a bool, a complex number or a masked value
    is refused, not converted (``float("1e3")`` would pass a typo in a config's quotes)."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and not np.ma.isMaskedArray(value):
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer,
                                                                     np.floating)):
        raise InvalidInputError(f"{name} = {shown(value)}: must be {wanted}")
    return float(value)


def positive(name: str, value) -> float:
    """``value`` as a float, or an error unless it is finite and > 0."""
    x = number(name, value, "a finite number > 0")
    if not math.isfinite(x) or x <= 0.0:
        raise InvalidInputError(f"{name} = {shown(value)}: must be a finite number > 0")
    return x


def non_negative(name: str, value) -> float:
    """``value`` as a float, or an error unless it is finite and ≥ 0."""
    x = number(name, value, "a finite number >= 0")
    if not math.isfinite(x) or x < 0.0:
        raise InvalidInputError(f"{name} = {shown(value)}: must be a finite number >= 0")
    return x


def finite(name: str, value) -> float:
    """``value`` as a float, or an error unless it is finite."""
    x = number(name, value, "a finite number")
    if not math.isfinite(x):
        raise InvalidInputError(f"{name} = {shown(value)}: must be a finite number")
    return x


def bound(name: str, value) -> float:
    """A bound: > 0, possibly ``inf`` (no bound)."""
    x = number(name, value, "> 0 (inf for no bound)")
    if math.isnan(x) or x <= 0.0:
        raise InvalidInputError(f"{name} = {shown(value)}: must be > 0 (inf for no bound)")
    return x


def vector(name: str, value, size: int, check=positive) -> np.ndarray:
    """A float vector of ``size`` entries (a scalar is repeated), each passing ``check``."""
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        array = np.full(size, float(array))
    if array.shape != (size,):
        raise InvalidInputError(f"{name}: expected {size} values, got shape {array.shape}")
    for i, v in enumerate(array):
        check(f"{name}[{i}]", v)
    return array


def output_limits(name: str, limits) -> tuple[float, float]:
    """(low, high) with low < high; ``None`` means unlimited (the thesis's form)."""
    if limits is None:
        return -math.inf, math.inf
    low, high = (float(v) for v in limits)
    if math.isnan(low) or math.isnan(high) or not low < high:
        raise InvalidInputError(f"{name} = {shown(limits)}: must be (low, high) with low < high")
    return low, high
