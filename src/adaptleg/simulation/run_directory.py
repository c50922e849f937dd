"""Write a ``Run`` to a run directory, atomically.

A run directory holds ``metrics.json``, ``signals.parquet`` (Apache Parquet, the standard
columnar format: ``pandas.read_parquet`` and MATLAB's ``parquetread`` read it; column names carry
their unit, the units are also in the file's metadata), ``config.toml`` (the resolved
configuration: ``adaptleg run NAME --set`` accepts its keys) and the PNG figures. Everything is
written into a hidden temporary directory beside the target, which is renamed into place only when
complete; on any error it is removed, so a half-written run directory never exists.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

import pyarrow as pa
import pyarrow.parquet as pq

from adaptleg.config import config_toml
from adaptleg.errors import ConfigurationError

if TYPE_CHECKING:
    from adaptleg.simulation.run import Run

DEFAULT_ROOT = Path("runs")


def default_run_directory(scenario: str, root: Path = DEFAULT_ROOT) -> Path:
    """``runs/<scenario>-<YYYYmmdd-HHMMSS>``, with a suffix if that exists already."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    candidate = root / f"{scenario}-{stamp}"
    n = 1
    while candidate.exists():
        n += 1
        candidate = root / f"{scenario}-{stamp}-{n}"
    return candidate


def signals_table(run: Run) -> pa.Table:
    """The signals as an Arrow table: ``time_s`` then every signal, units in the metadata."""
    columns = {"time_s": run.time_s, **run.signals}
    units = {"time_s": "s", **run.units}
    return pa.table(columns).replace_schema_metadata(
        {"units": json.dumps(units), "scenario": run.scenario}
    )


@contextmanager
def atomic_directory(directory: str | Path):
    """Yield a hidden temporary directory beside ``directory``; rename it into place on success,
    remove it on any error, so ``directory`` is either complete or absent.

    Raises:
        ConfigurationError: ``directory`` exists already (nothing is written).
    """
    target = Path(directory)
    if target.exists():
        raise ConfigurationError(f"{target}: exists already (choose another --out)")
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = Path(tempfile.mkdtemp(prefix=f".{target.name}.partial-", dir=target.parent))
    try:
        yield partial
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(partial, 0o777 & ~mask)  # mkdtemp makes it private; a run directory is not
        os.rename(partial, target)
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise


def write_run_directory(run: Run, directory: str | Path, plots: bool = True) -> Path:
    """Write ``run`` into ``directory`` (which must not exist yet); returns its path.

    Raises:
        ConfigurationError: ``directory`` exists already (nothing is written).
    """
    with atomic_directory(directory) as partial:
        (partial / "metrics.json").write_text(json.dumps(run.metrics_document(), indent=2) + "\n")
        pq.write_table(signals_table(run), partial / "signals.parquet")
        (partial / "config.toml").write_text(config_toml(run.config))
        if plots and run.draw_figures is not None:
            run.draw_figures(run, partial)
    return Path(directory)
