"""A metric's key as a person reads it on an axis or in a table header, with its unit.

``knee.max_abs_position_error`` [deg] reads "knee: max |position error| [deg]": the part before
the first dot names what it is of, ``max_abs_X`` is max |X|, ``rms`` is RMS, and the unit is
in brackets.
"""

from __future__ import annotations

import re


def metric_label(key: str, unit: str = "") -> str:
    """``key`` in words, its unit in brackets (``[-]`` for a number without one)."""
    subject, _, what = key.rpartition(".")
    if what == "max_abs" and subject:  # current.max_abs: max |current|
        return f"max |{subject.replace('.', ' ')}| [{unit or '-'}]"
    words = what.replace("_", " ")
    words = re.sub(r"\bmax abs (.+)", r"max |\1|", words)
    words = re.sub(r"\brms\b", "RMS", words)
    text = f"{subject.replace('.', ' ')}: {words}" if subject else words
    return f"{text} [{unit or '-'}]"
