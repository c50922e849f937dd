"""``Run``: the result of a simulation — time, named signals with units, metrics, configuration."""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from adaptleg.errors import ConfigurationError


@dataclass(frozen=True)
class RunLayout:
    """What a run's signals are, for its metrics and figures (set by the loop that made it).

    Attributes:
        family: ``"joints"`` (chapter 3 and 5.3: q, q_r, q_d, forces and θ per joint),
            ``"force"`` (chapter 4's force loops) or ``"hybrid"`` (5.4's loops of Fig. 5.9).
        joints: The joints with tracking signals (``q_<joint>_rad`` …), in order.
        theta: The signal names of the adaptive parameters θ.
        pushes: Rows (start [s], duration [s], F_x [N], F_y [N]) of the hip pushes, if any.
        force_controller: The force controller of a ``"force"`` run (its registry name).
        theta_true: The simulated leg's own θ*, where the law's θ estimates it (the figures
            draw it beside θ); empty where the run does not know it.
    """

    family: str = "joints"
    joints: tuple[str, ...] = ()
    theta: tuple[str, ...] = ()
    pushes: np.ndarray | None = None
    force_controller: str | None = None
    theta_true: tuple[float, ...] = ()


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
        layout: What the signals are (``RunLayout``): joints, θ names, pushes, controller.
        kernel_s: Wall time of the compiled simulation loop alone [s] (what ``adaptleg bench``
            reports: no set-up, metrics, I/O or plotting).
        draw_figures: ``draw_figures(run, directory)`` writes the run's PNG figures; set by the
            layer that knows them (the scenarios), so this layer never imports the figures.
        success: The thesis's criterion the scenario judges the run by, (metric, bound) pairs
            (its figures draw a bound as a band); set by the scenarios too.
    """

    scenario: str
    time_s: np.ndarray
    signals: dict[str, np.ndarray]
    units: dict[str, str]
    config: dict[str, Any]
    metrics: dict[str, Metric] = field(default_factory=dict)
    layout: RunLayout = field(default_factory=RunLayout)
    kernel_s: float = float("nan")
    draw_figures: Callable[[Run, Path], Any] | None = field(default=None, repr=False)
    success: tuple[tuple[str, float], ...] = ()

    def save(self, directory: str | Path, plots: bool = True) -> Path:
        """Write the run directory, atomically; ``directory`` must not exist yet.

        It holds ``metrics.json``, ``signals.parquet`` (Apache Parquet: ``pandas.read_parquet``
        and MATLAB's ``parquetread`` read it; column names carry their unit, the units are also
        in the file's metadata), ``config.toml`` (the resolved configuration: ``adaptleg run
        NAME --set`` accepts its keys) and, with ``plots``, the PNG figures.

        Raises:
            ConfigurationError: ``directory`` exists already (nothing is written).
        """
        import pyarrow.parquet as pq  # when saving, not for every run

        from adaptleg.config import config_toml
        from adaptleg.simulation.run_directory import atomic_directory

        with atomic_directory(directory) as partial:
            document = json.dumps(self.metrics_document(), indent=2) + "\n"
            (partial / "metrics.json").write_text(document)
            pq.write_table(self.signals_table(), partial / "signals.parquet")
            (partial / "config.toml").write_text(config_toml(self.config))
            if plots and self.draw_figures is not None:
                self.draw_figures(self, partial)
        return Path(directory)

    def signals_table(self):
        """The signals as an Arrow table: ``time_s`` then every signal, units in the metadata."""
        import pyarrow as pa

        units = {"time_s": "s", **self.units}
        return pa.table({"time_s": self.time_s, **self.signals}).replace_schema_metadata(
            {"units": json.dumps(units), "scenario": self.scenario}
        )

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


def fused_run(loop, arguments: Callable[[], tuple], columns, rows: int, layout: RunLayout) -> Run:
    """The ``Run`` of a fused loop, ``loop(*arguments(), log) -> rows written``, into a new log
    of at most ``rows`` rows of ``columns``, timed (``kernel_s``). The arguments are made once the
    log is allocated, so that a log too large for memory is refused before anything else is
    made. The run carries no scenario yet (``scenarios.engines`` labels it)."""
    log = empty_log(rows, 1 + len(columns))
    made = arguments()
    start = time.perf_counter()
    written = loop(*made, log)
    kernel_s = time.perf_counter() - start
    return run_from_log("", {}, log[:written], columns, kernel_s, layout)


def run_from_log(
    scenario: str, config: dict, log: np.ndarray, columns, kernel_s: float, layout: RunLayout
) -> Run:
    """A ``Run`` from a loop's log: column 0 is time, then one column per (name, unit)."""
    return Run(
        scenario=scenario,
        time_s=log[:, 0].copy(),
        signals={name: log[:, 1 + i].copy() for i, (name, _) in enumerate(columns)},
        units=dict(columns),
        config=config,
        kernel_s=kernel_s,
        layout=layout,
    )
