"""Data out: a run (or a sweep's samples) as MATLAB, MCAP for Foxglove, or CSV with units
(``adaptleg export``)."""

from __future__ import annotations

from pathlib import Path

from adaptleg.errors import AdaptLegError

FORMATS = ("mat", "mcap", "csv")


def export(directory: str | Path, fmt: str, out: str | Path | None = None) -> Path:
    """Write the run (or sweep) directory's data as ``fmt`` to ``out`` (default: beside its
    data, ``signals.<fmt>`` or ``samples.<fmt>``), whole or not at all; the path written."""
    from adaptleg.export.csv_file import write_csv
    from adaptleg.export.mat_file import write_mat
    from adaptleg.export.mcap_file import write_mcap
    from adaptleg.export.run_files import read_run_files
    from adaptleg.partial_output import new_file

    if fmt not in FORMATS:
        raise AdaptLegError(f"--format {fmt}: allowed {', '.join(FORMATS)}")
    files = read_run_files(directory)
    name = "signals" if files.kind == "run" else "samples"
    target = Path(out) if out is not None else Path(directory) / f"{name}.{fmt}"
    if fmt == "mcap" and files.kind != "run":
        raise AdaptLegError("--format mcap: a sweep's samples are no time series (export them "
                            "as csv or mat)")  # fmt: skip
    writer = {"mat": write_mat, "mcap": write_mcap, "csv": write_csv}[fmt]
    with new_file(target, "--out") as partial:
        writer(files, partial)
    return target
