"""A run's metrics as a text table (what ``adaptleg run`` and ``adaptleg hardware run`` print)."""

from __future__ import annotations

import math


def _format_value(value) -> str:
    if isinstance(value, float):
        return "inf" if math.isinf(value) else f"{value:.4g}"
    if isinstance(value, list):  # (θ's numbers, or a hardware run's fault lines)
        return "[" + ", ".join(_format_value(v) for v in value) + "]"
    return str(value)


def metrics_table(run) -> str:
    """The run's metrics as a text table: metric | value | unit | thesis."""
    rows = [("metric", "value", "unit", "thesis")]
    rows += [(k, _format_value(m.value), m.unit, m.thesis or "") for k, m in run.metrics.items()]
    widths = [max(len(r[i]) for r in rows) for i in range(3)]
    return "\n".join(
        f"{r[0]:<{widths[0]}} | {r[1]:>{widths[1]}} | {r[2]:<{widths[2]}} | {r[3]}".rstrip()
        for r in rows
    )
