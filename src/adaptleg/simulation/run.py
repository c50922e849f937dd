"""``Run``: the result of a simulation — time, named signals with units, metrics, configuration."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from adaptleg.errors import ConfigurationError


class Metric(NamedTuple):
    """One figure of a run, with its unit and the thesis's reported figure (or ``None``)."""

    value: Any
    unit: str
    thesis: str | None = None


@dataclass
class Run:
    """A finished simulation.

    Attributes:
        scenario: Name of the scenario that produced it.
        time_s: Sample times [s], shape (n,).
        signals: Signal name → values, shape (n,); names carry their unit (``q_knee_rad``).
        units: Signal name → unit.
        config: The resolved configuration (what ``adaptleg show`` prints).
        metrics: Metric key → ``Metric``.
        figure_layout: Which signals the figures plot (set by the loop that made the run).
        kernel_s: Wall time of the compiled simulation loop alone [s] (what ``adaptleg bench``
            reports: no set-up, metrics, I/O or plotting).
    """

    scenario: str
    time_s: np.ndarray
    signals: dict[str, np.ndarray]
    units: dict[str, str]
    config: dict[str, Any]
    metrics: dict[str, Metric] = field(default_factory=dict)
    figure_layout: dict[str, Any] = field(default_factory=dict)
    kernel_s: float = float("nan")

    def signal(self, name: str) -> np.ndarray:
        """One signal by name, or a one-line error listing the names."""
        try:
            return self.signals[name]
        except KeyError:
            raise ConfigurationError(
                f"unknown signal {name!r} (available: {', '.join(self.signals)})"
            ) from None

    def metrics_document(self) -> dict:
        """The ``metrics.json`` document: {scenario, metrics: {key: {value, unit, thesis}}}."""
        return {
            "scenario": self.scenario,
            "metrics": {
                key: {"value": _plain(m.value), "unit": m.unit, "thesis": m.thesis}
                for key, m in self.metrics.items()
            },
        }


def _plain(value):
    """numpy scalars and arrays as JSON-ready Python values; a non-finite float becomes None
    (JSON has no infinity: a push never recovered from reads ``null``)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, list):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _physical_memory_bytes() -> float:
    """This machine's memory, or infinity where the OS does not say (no POSIX sysconf)."""
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return math.inf


def empty_log(samples: int, columns: int) -> np.ndarray:
    """An uninitialised log of float64 rows, or one line saying why a run this long cannot be.

    Refused when it would need more than this machine's memory (it would fail or swap later,
    far from the setting that caused it).

    Raises:
        ConfigurationError: The log does not fit in memory.
    """
    needed = 8.0 * samples * columns
    available = _physical_memory_bytes()
    message = (
        f"a log of {samples} samples × {columns} columns needs {needed / 2**30:.3g} GiB, "
        f"more than this machine's memory (allowed: a shorter duration_s or a lower "
        f"log or controller rate)"
    )
    if needed > available:
        raise ConfigurationError(message)
    try:
        return np.empty((samples, columns))
    except MemoryError:
        raise ConfigurationError(message) from None


def run_from_log(
    scenario: str, config: dict, log: np.ndarray, columns, kernel_s: float, layout: dict
) -> Run:
    """A ``Run`` from a loop's log: column 0 is time, then one column per (name, unit)."""
    return Run(
        scenario=scenario,
        time_s=log[:, 0].copy(),
        signals={name: log[:, 1 + i].copy() for i, (name, _) in enumerate(columns)},
        units=dict(columns),
        config=config,
        kernel_s=kernel_s,
        figure_layout=layout,
    )
