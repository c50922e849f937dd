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
    """Rows of declared columns every ``period_s``; column 0 is the time [s].

    Each ``Column`` says how to read its value; ``Logger.of_rows`` takes the names and units and
    one function that returns a whole row in their order (what a loop that already holds its
    values in order writes, as the fused loops write their log).
    """

    def __init__(self, columns: Sequence[Column], period_s: float) -> None:
        readers = tuple(column.read for column in columns)
        self._init(tuple((c.name, c.unit) for c in columns), period_s,
                   lambda: [read() for read in readers])  # fmt: skip

    @classmethod
    def of_rows(cls, units: Sequence[tuple[str, str]], period_s: float,
                row: Callable[[], Sequence[float] | np.ndarray]) -> Logger:  # fmt: skip
        """A log of the columns ``units`` ((name, unit) pairs) whose row ``row()`` returns."""
        logger = cls.__new__(cls)
        logger._init(tuple(units), period_s, row)
        return logger

    def _init(self, units, period_s: float, row) -> None:
        names = [name for name, _ in units]
        if len(set(names)) != len(names) or "time_s" in names:
            raise ConfigurationError(f"log columns must be unique and not time_s: {names}")
        self._units = units
        self.period_s = period_s
        self._row = row
        self._rows: list[list[float]] = []

    def take(self, t: float) -> None:
        """Append the row at time t."""
        values = self._row()
        if len(values) != len(self._units):
            raise ConfigurationError(
                f"a log row has {len(values)} values for {len(self._units)} columns")
        self._rows.append([t, *values])

    def table(self) -> np.ndarray:
        """The rows so far, shape (rows, 1 + columns)."""
        return np.array(self._rows, dtype=float).reshape(-1, 1 + len(self._units))

    @property
    def units(self) -> tuple[tuple[str, str], ...]:
        """(name, unit) of every column after the time."""
        return self._units
