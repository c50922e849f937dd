"""Typed fields of a TOML parameter file: units in the key, converted once, checked on load.

Shared by the leg file (``parameter_file``) and the actuator file: a section is a table whose
keys map, in order, onto the fields of a NamedTuple; each value must be a finite number passing
its check; missing and unknown keys are errors naming the file and the field.
"""

from __future__ import annotations

import math
import stat
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any, NamedTuple

from adaptleg.config import parse_toml, tomllib
from adaptleg.errors import ParameterFileError

MM = 1e-3
DEG = math.pi / 180.0


class Check(NamedTuple):
    """A predicate on a value and the words for what it allows."""

    test: Callable[[float], bool]
    allowed: str


ANY = Check(lambda v: True, "any finite number")
POSITIVE = Check(lambda v: v > 0.0, "a finite number > 0")
NON_NEGATIVE = Check(lambda v: v >= 0.0, "a finite number >= 0")
ANGLE = Check(lambda v: -180.0 <= v <= 180.0, "a finite number in [-180, 180]")


def between(low: float, high: float, zero: bool = False) -> Check:
    """A number in [low, high] (or, with ``zero``, exactly 0: "none", as a drive's bandwidth)."""
    allowed = f"a number in [{low:g}, {high:g}]" + (" or 0" if zero else "")
    return Check(lambda v: low <= v <= high or (zero and v == 0.0), allowed)


# What a robot leg's parameters can be, in the units of the files' keys: written once, used by
# the leg file, the actuator file and the URDF legs' strut sidecar. Each range is wider than any
# leg or actuator built by an order of magnitude or more each way (a link of a millimetre to ten
# metres, a screw lead of a tenth of a millimetre to 10 cm): what they refuse is a typo's 1e-300
# or 1e300, which would pass "> 0" and then overflow, divide by nothing or diverge far from the
# line that holds it.
LINK_LENGTH_M = between(1e-3, 10.0)
OFFSET_M = between(-10.0, 10.0)  # a centre of mass from its joint
LINK_MASS_KG = between(1e-3, 1e4)
LINK_INERTIA_KG_M2 = between(1e-9, 1e4)
PIVOT_MM = between(-1e4, 1e4)  # an actuator's pivot from its joint
LATERAL_MM = between(1e-3, 1e3)
GRAVITY_M_PER_S2 = between(1e-3, 100.0)
TORQUE_CONSTANT_MNM_PER_A = between(0.1, 1e5)
ROTOR_INERTIA_G_CM2 = between(1e-3, 1e7)
CURRENT_A = between(1e-3, 1e3)
PEAK_TIME_S = between(1e-3, 1e4)  # how long a drive carries its peak current
BANDWIDTH_HZ = between(1.0, 1e6, zero=True)  # 0: the current follows its command at once
LEAD_MM = between(0.1, 100.0)
STROKE_MM = between(0.0, 1e4)
FORCE_N = between(0.0, 1e6)  # a friction force (0: none)
CALIBRATION_FORCE_N = between(1e-3, 1e6)
VISCOUS_N_S_PER_M = between(0.0, 1e7)
SMOOTHING_MM_PER_S = between(1e-3, 1e4)
STIFFNESS_N_PER_MM = between(1e-3, 1e7)
LOAD_CELL_CAPACITY_LB = between(1e-3, 1e6)
COUNTS = between(1.0, 2.0**32)
VOLTS = between(1e-3, 1e3)
MILLIVOLTS = between(0.0, 1e4)
FREQUENCY_HZ = between(1e-3, 1e6)


class Field(NamedTuple):
    """One key of a section and how to read it."""

    key: str  # TOML key, unit in the name
    scale: float  # multiplies the file value to give SI
    check: Check
    unit: str


def reject_unknown(table: dict, expected: set[str], source: str, prefix: str) -> None:
    """An error naming the first key of ``table`` that is not ``expected``."""
    for key in table:
        if key not in expected:
            raise ParameterFileError(
                source, prefix + key, "unknown field", ", ".join(sorted(expected))
            )


def number(value: Any, source: str, name: str, check: Check) -> float:
    """``value`` as a float that passes ``check``, or an error naming the field."""
    # bool is an int in Python; a 'true' where a number belongs is a mistake worth naming.
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterFileError(source, name, f"got {value!r}, not a number", check.allowed)
    converted = float(value)
    if not math.isfinite(converted):
        raise ParameterFileError(source, name, f"got {converted}, not finite", check.allowed)
    if not check.test(converted):
        raise ParameterFileError(source, name, f"got {converted}", check.allowed)
    return converted


def section(
    table: Any, source: str, name: str, cls: Callable[..., Any], fields: tuple[Field, ...]
):
    """The typed object ``cls`` of one table, every field checked and converted to SI."""
    if not isinstance(table, dict):
        allowed = "a table with " + ", ".join(f.key for f in fields)
        raise ParameterFileError(source, name, "must be a table", allowed)
    reject_unknown(table, {f.key for f in fields}, source, prefix=name + ".")
    values = []
    for f in fields:
        key = f"{name}.{f.key}"
        if f.key not in table:
            raise ParameterFileError(source, key, "missing", f"{f.check.allowed} [{f.unit}]")
        values.append(number(table[f.key], source, key, f.check) * f.scale)
    return cls(*values)


MAX_FILE_BYTES = 1_000_000  # a parameter file is a few kB; more is not one


def regular_file_problem(path: str | Path) -> str | None:
    """Why ``path`` cannot be read as a small text file (a device, a FIFO, a directory — which
    would block or never end — or a huge file), or None when it can."""
    try:
        info = Path(path).stat()
    except OSError as exc:
        return f"cannot read file ({exc.strerror})"
    if stat.S_ISDIR(info.st_mode):
        return "cannot read file (a directory)"
    if not stat.S_ISREG(info.st_mode):
        return "cannot read file (not a regular file: a device, a pipe or a socket)"
    if info.st_size > MAX_FILE_BYTES:
        return f"cannot read file ({info.st_size:,} bytes; allowed up to {MAX_FILE_BYTES:,})"
    return None


def read_toml_document(path: str | Path | None, builtin: str) -> tuple[dict, str]:
    """(parsed document, source name) of ``path``, or of the built-in file ``builtin`` if None.

    Raises:
        ParameterFileError: The file cannot be read, is not UTF-8, or is not valid TOML.
    """
    if path is None:
        source = f"<builtin {builtin}>"
        text = resources.files("adaptleg.data").joinpath(builtin).read_text("utf-8")
    else:
        source = str(path)
        problem = regular_file_problem(path)
        if problem:
            raise ParameterFileError(source, None, problem)
        try:
            text = Path(path).read_text("utf-8")
        except OSError as exc:
            raise ParameterFileError(source, None, f"cannot read file ({exc.strerror})") from None
        except UnicodeDecodeError:
            raise ParameterFileError(source, None, "not a UTF-8 text file") from None
    try:
        return parse_toml(text), source
    except tomllib.TOMLDecodeError as exc:
        raise ParameterFileError(source, None, f"not valid TOML: {exc}") from None
