"""CSV with a units row: the names, their units, then one row per sample, every float written
with 17 significant digits (it reads back to the bit)."""

from __future__ import annotations

import csv
from pathlib import Path

from adaptleg.export.run_files import RunFiles


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return format(value, ".17g")
    return str(value)


def write_csv(files: RunFiles, path: Path) -> None:
    names = files.table.column_names
    columns = [files.table.column(n).to_pylist() for n in names]
    with open(path, "w", newline="", encoding="utf-8") as out:
        writer = csv.writer(out)
        writer.writerow(names)
        writer.writerow([files.units.get(n, "") for n in names])
        writer.writerows(zip(*([_cell(v) for v in column] for column in columns)))
