"""What an export reads: a run directory's signals, units, metrics and configuration, or a sweep
or comparison directory's sample table."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, NamedTuple

from adaptleg.config import parse_toml
from adaptleg.errors import AdaptLegError


class RunFiles(NamedTuple):
    """A run directory read back (``Run.save`` wrote it), or a sweep's samples (``samples``)."""

    kind: str  # "run" (signals over time) or "samples" (a sweep's or a comparison's rows)
    table: Any  # pyarrow.Table: time_s and the signals, or one row per sample
    units: dict[str, str]
    metrics: dict[str, dict]  # key -> {"value", "unit", "thesis"}; empty for samples
    config: dict  # nested, as config.toml has it; empty for samples
    scenario: str


def read_run_files(directory: str | Path) -> RunFiles:
    """The run directory's files, or the sweep directory's samples, or a one-line error."""
    import pyarrow.parquet as pq

    directory = Path(directory)
    try:
        if (directory / "signals.parquet").is_file():
            table = pq.read_table(directory / "signals.parquet")
            meta = table.schema.metadata or {}
            document = json.loads((directory / "metrics.json").read_text("utf-8"))
            config = parse_toml((directory / "config.toml").read_text("utf-8"))
            return RunFiles("run", table, json.loads(meta.get(b"units", b"{}")),
                            document.get("metrics", {}), config,
                            meta.get(b"scenario", b"").decode("utf-8", "replace"))  # fmt: skip
        if (directory / "samples.parquet").is_file():
            table = pq.read_table(directory / "samples.parquet")
            scenario = (table.schema.metadata or {}).get(b"scenario", b"").decode("utf-8")
            return RunFiles("samples", table, {}, {}, {}, scenario)
    except (OSError, ValueError) as error:
        raise AdaptLegError(f"{directory}: cannot be read ({error})") from None
    raise AdaptLegError(f"{directory}: not a run directory (no signals.parquet) nor a sweep's "
                        "(no samples.parquet)")  # fmt: skip
