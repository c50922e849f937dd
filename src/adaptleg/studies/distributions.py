"""Distributions a sweep draws scenario values from, and reproducible draws.

The forms ``adaptleg sweep --vary KEY=DIST`` accepts:

    uniform(a, b)      a ≤ x < b
    normal(m, s)       mean m, standard deviation s ≥ 0
    integers(a, b)     a ≤ n < b, whole numbers (seeds)
    [v1, v2, ...]      one of the listed values, equally likely (any TOML values)
    v                  always v (a TOML value)

Each key draws from its own random stream, seeded by the sweep's seed and the key's name, so the
draws of one key are the same whatever other keys a sweep varies, and a sweep is repeated
exactly by its seed.
"""

from __future__ import annotations

import math
import re
import zlib
from typing import Any, NamedTuple

import numpy as np

from adaptleg.config import parse_value
from adaptleg.errors import ConfigurationError

FORMS = "uniform(a, b), normal(m, s), integers(a, b), [v1, v2, ...] or a value"
_CALL = re.compile(r"^\s*(uniform|normal|integers)\s*\((.*)\)\s*$")


class Distribution(NamedTuple):
    """kind: "uniform", "normal", "integers", "choice" or "constant"; args: its parameters."""

    kind: str
    args: tuple


def parse_distribution(key: str, text: str) -> Distribution:
    """The distribution written as ``text`` for ``key`` (one of ``FORMS``).

    Raises:
        ConfigurationError: The text is none of the forms, or its parameters are not allowed.
    """
    match = _CALL.match(text)
    if match is None:
        value = parse_value(text.strip())
        if isinstance(value, list):
            if not value:
                raise ConfigurationError(f"--vary {key}: an empty list (allowed: {FORMS})")
            return Distribution("choice", tuple(value))
        return Distribution("constant", (value,))
    kind, inner = match.group(1), match.group(2)
    try:
        args = tuple(float(v) for v in inner.split(","))
    except ValueError:
        raise ConfigurationError(
            f"--vary {key}={text}: the parameters must be numbers (allowed: {FORMS})"
        ) from None
    if len(args) != 2 or not all(math.isfinite(a) for a in args):
        raise ConfigurationError(
            f"--vary {key}={text}: {kind} takes two finite numbers (allowed: {FORMS})"
        )
    a, b = args
    if kind in ("uniform", "integers") and not a < b:
        raise ConfigurationError(f"--vary {key}={text}: {kind}(a, b) needs a < b")
    if kind == "normal" and b < 0:
        raise ConfigurationError(f"--vary {key}={text}: normal(m, s) needs s ≥ 0")
    if kind == "integers":
        if a != int(a) or b != int(b):
            raise ConfigurationError(f"--vary {key}={text}: integers(a, b) takes whole numbers")
        args = (int(a), int(b))
    return Distribution(kind, args)


def key_stream(seed: int, key: str) -> np.random.Generator:
    """The random stream of ``key`` in a sweep seeded with ``seed`` (independent of other keys)."""
    stream = np.random.SeedSequence(seed, spawn_key=(zlib.crc32(key.encode()),))
    return np.random.default_rng(stream)


def draw(distribution: Distribution, rng: np.random.Generator, samples: int) -> list[Any]:
    """``samples`` values of ``distribution`` as plain Python values (floats, ints, as listed)."""
    kind, args = distribution
    if kind == "uniform":
        return [float(v) for v in rng.uniform(args[0], args[1], samples)]
    if kind == "normal":
        return [float(v) for v in rng.normal(args[0], args[1], samples)]
    if kind == "integers":
        return [int(v) for v in rng.integers(args[0], args[1], samples)]
    if kind == "choice":
        return [args[i] for i in rng.integers(0, len(args), samples)]
    return [args[0]] * samples


def describe(distribution: Distribution) -> str:
    """The distribution written back in the form ``parse_distribution`` reads."""
    kind, args = distribution
    if kind == "constant":
        return repr(args[0])
    if kind == "choice":
        return "[" + ", ".join(repr(a) for a in args) + "]"
    return f"{kind}({args[0]!r}, {args[1]!r})"  # repr: parses back to the same numbers
