"""Write a sweep to a directory, atomically (``run_directory.atomic_directory``).

A sweep directory holds ``samples.parquet`` (one row per sample: its drawn values, its scalar
metrics and ``passed``; the same columnar format as a run's signals), ``summary.json``
(``sweep.sweep_summary``), ``sweep.toml`` (the scenario, samples, seed, distributions and fixed
overrides: enough to draw the same samples again) and the distribution figures.
"""

from __future__ import annotations

import json
from pathlib import Path

import pyarrow.parquet as pq
import tomli_w

from adaptleg.simulation.run_directory import atomic_directory
from adaptleg.studies.distributions import describe
from adaptleg.studies.sweep import Sweep, sweep_summary, sweep_table


def sweep_toml(sweep: Sweep) -> str:
    """What reproduces the draws: ``adaptleg sweep SCENARIO --samples N --seed S --vary ...``."""
    document = {
        "scenario": sweep.scenario,
        "samples": sweep.samples,
        "seed": sweep.seed,
        "vary": {key: describe(d) for key, d in sweep.distributions.items()},
        "set": sweep.fixed,
    }
    return tomli_w.dumps(document)


def write_sweep_directory(sweep: Sweep, directory: str | Path, plots: bool = True) -> Path:
    """Write ``sweep`` into ``directory`` (which must not exist yet); returns its path.

    Raises:
        ConfigurationError: ``directory`` exists already (nothing is written).
    """
    with atomic_directory(directory) as partial:
        pq.write_table(sweep_table(sweep), partial / "samples.parquet")
        summary = sweep_summary(sweep)
        (partial / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        (partial / "sweep.toml").write_text(sweep_toml(sweep))
        if plots:
            from adaptleg.studies.sweep_figures import write_sweep_figures

            write_sweep_figures(sweep, partial)
    return Path(directory)
