"""Validation of controller gains: one line naming the gain and what is allowed.

Each gains class has one rule table (``rules_for``), written beside the class: what each field
must be (``Rule``) and how the fields must agree (``relation``). ``checked`` applies it — the
``make_*_params`` functions to what they build, and the controller and estimator objects to the
gains they are given, so gains changed after they were made (``._replace``) meet the same rules.
A class with no table (a law of one's own) is held to finiteness: NaN is refused everywhere,
infinity except in a bound (a field whose name holds ``max`` or ``min``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple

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


def negative(name: str, value) -> float:
    """``value`` as a float, or an error unless it is finite and < 0."""
    return _checked(name, value, "a finite number < 0", lambda x: math.isfinite(x) and x < 0.0)


def sign(name: str, value) -> float:
    """A sign: 1 or -1."""
    return _checked(name, value, "1 or -1", lambda x: x in (1.0, -1.0))


def flag(name: str, value) -> bool:
    """A switch: True or False (not a number or a text that would be read as one)."""
    if not isinstance(value, (bool, np.bool_)):
        raise InvalidInputError(f"{name} = {shown(value)}: must be True or False")
    return bool(value)


def part(gains_class: type) -> Callable[[str, Any], Any]:
    """The check of a field holding gains of ``gains_class`` (a reference model, an actuator's
    geometry): that type, held to its own rule table (finiteness if it has none)."""

    def check(name: str, value):
        if type(value) is not gains_class:
            raise InvalidInputError(
                f"{name} = {shown(value)}: must be a {gains_class.__name__}"
            )
        return checked(value, f"{name}.")

    return check


def limit(name: str, value) -> float:
    """An output limit: a number, ``±inf`` for none, not NaN."""
    return _checked(name, value, "a number (±inf for no limit)", lambda x: not math.isnan(x))


def vector(name: str, value, size: int, check=positive) -> np.ndarray:
    """A float vector of ``size`` entries (a scalar is repeated), each passing ``check``."""
    return _ruled(name, value, Rule(check, size), None)


def output_limits(name: str, limits) -> tuple[float, float]:
    """(low, high) with low < high; ``None`` means unlimited (the thesis's form)."""
    if limits is None:
        return -math.inf, math.inf
    wanted = "(low, high) with low < high, or None for no limits"
    if isinstance(limits, (str, bytes)) or np.ndim(limits) != 1 or len(limits) != 2:
        raise InvalidInputError(f"{name} = {shown(limits)}: must be {wanted}")
    low, high = (number(name, v, wanted) for v in limits)
    if math.isnan(low) or math.isnan(high) or not low < high:
        raise InvalidInputError(f"{name} = {shown(limits)}: must be {wanted}")
    return low, high


class Rule(NamedTuple):
    """What one field of a gains class must be.

    Attributes:
        check: Each value's check (``positive``, ``non_negative``, ``finite``, ``bound``).
        size: None for a number; else a vector of this many values (an int, or a function of
            the gains: another field's size), a scalar being repeated; ``ANY_SIZE`` for a
            vector of any size (a scalar is one value), which the relation ties to others.
    """

    check: Callable[[str, Any], Any]
    size: int | Callable[[Any], int] | None = None


ANY_SIZE = -1

_RULES: dict[type, tuple[dict[str, Rule], Callable[[Any, str], None] | None]] = {}


def rules_for(gains_class: type, fields: dict[str, Rule],
              relation: Callable[[Any, str], None] | None = None) -> None:  # fmt: skip
    """Register the rule table of ``gains_class``: ``fields`` by name (a field of another
    gains class is listed with ``Rule(part(ThatClass))``), and
    ``relation(gains, where)``, which raises ``InvalidInputError`` when the fields disagree
    (``where`` prefixes the names it reports). The relation runs after every field but those whose
    size another field gives (``Rule(check, function)``), so it can make that size meaningful."""
    unknown = set(fields) - set(gains_class._fields)
    if unknown:
        raise ValueError(f"{gains_class.__name__} has no field {', '.join(sorted(unknown))}")
    _RULES[gains_class] = (fields, relation)


def checked(gains, where: str = ""):
    """``gains`` with every ruled field as its rule has it (floats, float vectors), or one line
    naming the first field that breaks its class's rule table (``where`` prefixes the name)."""
    table = _RULES.get(type(gains))
    if table is None:
        _check_finite(gains, where)
        return gains
    fields, relation = table
    values = {name: _ruled(f"{where}{name}", getattr(gains, name), rule, gains)
              for name, rule in fields.items() if not callable(rule.size)}  # fmt: skip
    gains = gains._replace(**values)
    if relation is not None:  # the fields agree, then the vectors whose size another field gives
        relation(gains, where)
    sized = {name: _ruled(f"{where}{name}", getattr(gains, name), rule, gains)
             for name, rule in fields.items() if callable(rule.size)}  # fmt: skip
    gains = gains._replace(**sized)
    _check_finite(gains, where)  # the fields no rule names (a geometry's numbers)
    return gains


def _ruled(name: str, value, rule: Rule, gains):
    if rule.size is None:
        return rule.check(name, value)
    size = rule.size(gains) if callable(rule.size) else rule.size
    raw = None if isinstance(value, (str, bytes)) else np.asarray(value)
    if raw is None or np.ma.isMaskedArray(value) or raw.dtype.kind not in "iuf":
        raise InvalidInputError(f"{name} = {shown(value)}: must be real numbers")
    array = raw.astype(float)
    if array.ndim == 0:
        array = array.reshape(1) if size == ANY_SIZE else np.full(size, float(array))
    if array.ndim != 1 or (size != ANY_SIZE and array.size != size):
        wanted = "a vector" if size == ANY_SIZE else f"{size} values"
        raise InvalidInputError(f"{name}: expected {wanted}, got shape {array.shape}")
    for i, v in enumerate(array):
        rule.check(f"{name}[{i}]", v)
    return array


def same_size(gains, where: str, names: tuple[str, ...]) -> None:
    """One line unless the vector fields ``names`` of ``gains`` have one size."""
    sizes = {name: np.size(getattr(gains, name)) for name in names}
    if len(set(sizes.values())) > 1:
        listed = ", ".join(f"{where}{name}: {size}" for name, size in sizes.items())
        raise InvalidInputError(f"sizes disagree ({listed}): each must have one per joint")


def ordered_limits(gains, where: str, low: str, high: str) -> None:
    """One line unless the field ``low`` < the field ``high``."""
    a, b = getattr(gains, low), getattr(gains, high)
    if math.isnan(a) or math.isnan(b) or not a < b:
        raise InvalidInputError(f"{where}{low} = {shown(a)}, {where}{high} = {shown(b)}: "
                                f"must be {low} < {high}")  # fmt: skip


def _check_finite(gains, where: str) -> None:
    """NaN anywhere, or infinity outside a bound (a field named ``*max*``/``*min*``), is refused."""
    for name, value in zip(type(gains)._fields, gains, strict=True):
        path = f"{where}{name}"
        if isinstance(value, tuple) and hasattr(type(value), "_fields"):
            _check_finite(value, f"{path}.")
            continue
        if isinstance(value, (bool, np.bool_)) or not isinstance(
            value, (float, int, np.ndarray, np.number)
        ):
            continue
        values = np.asarray(value, dtype=float)
        is_bound = "max" in name or "min" in name
        if np.any(np.isnan(values)) or (not is_bound and not np.all(np.isfinite(values))):
            allowed = "finite values or inf (no bound)" if is_bound else "finite values"
            raise InvalidInputError(f"{path} = {shown(value)}: not allowed "
                                    f"(allowed: {allowed})")  # fmt: skip
