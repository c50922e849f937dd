"""How the pages print a figure: a value to its stable digits, rows as a Markdown table."""

from __future__ import annotations

import math
import re

from adaptleg.errors import InvalidInputError


def printed(value, how: str = ".3g") -> str:
    """``value`` as a page prints it: ``how`` is a format spec, after ``max:``, ``min:`` or
    ``range:`` for a list, or ``[i]:`` for its i-th element; booleans are yes / no, a minus sign
    is U+2212."""
    reduction, _, spec = how.rpartition(":")
    if isinstance(value, bool):
        return "yes" if value else "no"
    index = re.fullmatch(r"\[(\d+)\]", reduction)
    if index:
        return printed(value[int(index.group(1))], spec)
    if reduction == "range":
        return f"{printed(min(value), spec)}–{printed(max(value), spec)}"
    if reduction in ("max", "min"):
        value = max(value) if reduction == "max" else min(value)
    elif reduction:
        raise InvalidInputError(f"{how!r}: a reduction is max:, min:, range: or [i]:")
    if isinstance(value, (list, tuple)):
        return ", ".join(printed(v, spec) for v in value)
    if isinstance(value, float) and math.isnan(value):
        return "—"
    return format(value, spec).replace("-", "−")


def to_markdown(header: list[str], rows: list[list[str]]) -> str:
    """``rows`` under ``header`` as a Markdown table (no trailing newline)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in rows])
