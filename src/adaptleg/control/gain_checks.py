"""Validation of controller gains at construction: one line naming the gain and what is allowed."""

from __future__ import annotations

import math

import numpy as np

from adaptleg.config import shown
from adaptleg.errors import InvalidInputError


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


def _checked(name: str, value, wanted: str, allowed) -> float:
    """``value`` as a float if it is a number that ``allowed`` accepts, else one line saying
    it must be ``wanted``."""
    x = number(name, value, wanted)
    if not allowed(x):
        raise InvalidInputError(f"{name} = {shown(value)}: must be {wanted}")
    return x


def positive(name: str, value) -> float:
    """``value`` as a float, or an error unless it is finite and > 0."""
    return _checked(name, value, "a finite number > 0", lambda x: math.isfinite(x) and x > 0.0)


def non_negative(name: str, value) -> float:
    """``value`` as a float, or an error unless it is finite and ≥ 0."""
    return _checked(name, value, "a finite number >= 0", lambda x: math.isfinite(x) and x >= 0.0)


def finite(name: str, value) -> float:
    """``value`` as a float, or an error unless it is finite."""
    return _checked(name, value, "a finite number", math.isfinite)


def bound(name: str, value) -> float:
    """A bound: > 0, possibly ``inf`` (no bound)."""
    return _checked(name, value, "> 0 (inf for no bound)", lambda x: x > 0.0)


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
