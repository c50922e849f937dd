"""A log with declared columns: (name, unit, how to read it), a row every period."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np

from adaptleg.errors import ConfigurationError


class Column(NamedTuple):
    """A logged signal: its name (with the unit in it, ``q_knee_rad``), unit, and how to read it."""

    name: str
    unit: str
    read: Callable[[], float]


class Logger:
    """Rows of declared columns every ``period_s``; column 0 is the time [s]."""

    def __init__(self, columns: Sequence[Column], period_s: float) -> None:
        names = [c.name for c in columns]
        if len(set(names)) != len(names) or "time_s" in names:
            raise ConfigurationError(f"log columns must be unique and not time_s: {names}")
        self.columns = tuple(columns)
        self.period_s = period_s
        self._rows: list[list[float]] = []

    def take(self, t: float) -> None:
        """Append the row at time t."""
        self._rows.append([t, *(column.read() for column in self.columns)])

    def table(self) -> np.ndarray:
        """The rows so far, shape (rows, 1 + columns)."""
        return np.array(self._rows, dtype=float).reshape(-1, 1 + len(self.columns))

    @property
    def units(self) -> tuple[tuple[str, str], ...]:
        """(name, unit) of every column after the time."""
        return tuple((c.name, c.unit) for c in self.columns)
