"""MATLAB's .mat (v5, ``scipy.io.savemat``): one struct ``run`` holding the time vector, every
signal as a column vector, their units, the metrics (value and unit each) and the configuration,
nested as its dotted keys are (``run.config.gains.kp``); a sweep's samples as columns the same
way. v5 holds up to 2 GiB per variable: a larger run is refused in one line (v7.3 would need
HDF5, which adaptleg does not depend on)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from adaptleg.errors import AdaptLegError
from adaptleg.export.run_files import RunFiles

V5_LIMIT_BYTES = 2**31 - 1


def _matlab_value(value):
    """None as NaN, a list as an array, a nested table as a struct."""
    if value is None:
        return math.nan
    if isinstance(value, dict):
        return {key: _matlab_value(v) for key, v in value.items()}
    if isinstance(value, list):
        return np.array([_matlab_value(v) for v in value]) if value else np.zeros((0, 1))
    return value


def _nested(flat: dict[str, object]) -> dict:
    """``{"knee.max_abs_position_error": v}`` as ``{"knee": {"max_abs_position_error": v}}``."""
    out: dict = {}
    for key, value in flat.items():
        node = out
        *parents, leaf = key.split(".")
        for parent in parents:
            node = node.setdefault(parent, {})
        node[leaf] = value
    return out


def mat_struct(files: RunFiles) -> dict:
    """The ``run`` struct of the file."""
    columns = {name: files.table.column(name).to_numpy(zero_copy_only=False).reshape(-1, 1)
               for name in files.table.column_names}  # fmt: skip
    size = sum(c.nbytes for c in columns.values())
    if size > V5_LIMIT_BYTES:
        raise AdaptLegError(f"the run's signals take {size / 2**30:.1f} GiB: MATLAB v5 holds up "
                            "to 2 GiB; export --format csv or mcap instead")  # fmt: skip
    struct: dict = {"scenario": files.scenario, "kind": files.kind}
    if files.kind == "run":
        struct["time_s"] = columns.pop("time_s")
        struct["signals"] = columns
        struct["units"] = {name: files.units.get(name, "") for name in columns}
        metrics = {key: {"value": _matlab_value(m["value"]), "unit": m["unit"]}
                   for key, m in files.metrics.items()}  # fmt: skip
        struct["metrics"] = _nested(metrics)
        struct["config"] = _matlab_value(files.config)
    else:
        struct["samples"] = columns
    return struct


def write_mat(files: RunFiles, path: Path) -> None:
    from scipy.io import savemat

    savemat(path, {"run": mat_struct(files)}, format="5", long_field_names=True,
            do_compression=True, oned_as="column")  # fmt: skip
