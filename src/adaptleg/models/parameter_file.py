"""Load and validate a leg parameter file (TOML) into ``LegDescription`` (SI units).

Every check names the file, the field and what is allowed, in one ``ParameterFileError``:
a missing or unknown field, a value that is not a finite number, a value out of its range
(mass ≤ 0, inertia ≤ 0, length ≤ 0, an angle outside ±180°, an empty joint range), a joint range
in which an actuator's moment arm (3.8) reaches zero, or an ``assumed`` entry naming no field.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from adaptleg.errors import ParameterFileError
from adaptleg.models.actuator_geometry import (
    actuator_length,
    moment_arm_zeros,
    range_contains_singularity,
)
from adaptleg.models.parameter_schema import (
    ANGLE,
    DEG,
    GRAVITY_M_PER_S2,
    LATERAL_MM,
    LINK_INERTIA_KG_M2,
    LINK_LENGTH_M,
    LINK_MASS_KG,
    MM,
    OFFSET_M,
    PIVOT_MM,
    Field,
    number,
    read_toml_document,
    reject_unknown,
    section,
)
from adaptleg.models.parameters import (
    ActuatorGeometry,
    AnkleLateralOffsets,
    JointRange,
    KneeModelParameters,
    LegDescription,
    LinkParameters,
    SagittalParameters,
)

BUILTIN_THOR = "thor_leg.toml"

_LINK = (
    Field("length_m", 1.0, LINK_LENGTH_M, "m"),
    Field("com_x_m", 1.0, OFFSET_M, "m"),
    Field("com_y_m", 1.0, OFFSET_M, "m"),
    Field("mass_kg", 1.0, LINK_MASS_KG, "kg"),
    Field("inertia_kg_m2", 1.0, LINK_INERTIA_KG_M2, "kg·m²"),
)
_ACTUATOR = tuple(Field(k, MM, PIVOT_MM, "mm") for k in ("x1_mm", "y1_mm", "x2_mm", "y2_mm"))

# section name -> (typed object, its fields in the object's order)
_SECTIONS: dict[str, tuple[type, tuple[Field, ...]]] = {
    "shin": (LinkParameters, _LINK),
    "thigh": (LinkParameters, _LINK),
    "knee_actuator": (ActuatorGeometry, _ACTUATOR),
    "ankle_actuator": (ActuatorGeometry, _ACTUATOR),
    "ankle_lateral": (
        AnkleLateralOffsets,
        (
            Field("shin_offset_mm", MM, LATERAL_MM, "mm"),
            Field("foot_offset_mm", MM, LATERAL_MM, "mm"),
        ),
    ),
    "joint_range": (
        JointRange,
        tuple(
            Field(k, DEG, ANGLE, "deg")
            for k in ("ankle_min_deg", "ankle_max_deg", "knee_min_deg", "knee_max_deg")
        ),
    ),
    "knee_model": (
        KneeModelParameters,
        (
            Field("inertia_kg_m2", 1.0, LINK_INERTIA_KG_M2, "kg·m²"),
            Field("com_x_m", 1.0, OFFSET_M, "m"),
            Field("com_y_m", 1.0, OFFSET_M, "m"),
            Field("mass_kg", 1.0, LINK_MASS_KG, "kg"),
        ),
    ),
}
_TOP_LEVEL = ("name", "gravity_m_per_s2", "assumed")


def load_leg_description(path: str | Path | None = None) -> LegDescription:
    """Load a leg parameter file; ``None`` loads the built-in THOR leg.

    Raises:
        ParameterFileError: The file is unreadable, not TOML, or any field is wrong.
    """
    document, source = read_toml_document(path, BUILTIN_THOR)
    return parse_leg_description(document, source)


def parse_leg_description(document: dict[str, Any], source: str) -> LegDescription:
    """Validate a parsed TOML document and build the ``LegDescription`` (SI)."""
    expected = set(_TOP_LEVEL) | set(_SECTIONS)
    reject_unknown(document, expected, source, prefix="")
    for key in (*_TOP_LEVEL, *_SECTIONS):
        if key not in document:
            raise ParameterFileError(source, key, "missing", top_level_allowed(key))
    name = document["name"]
    if not isinstance(name, str) or not name.strip():
        raise ParameterFileError(source, "name", f"got {name!r}", "a non-empty string")
    gravity = number(document["gravity_m_per_s2"], source, "gravity_m_per_s2", GRAVITY_M_PER_S2)
    groups = {
        name: section(document[name], source, name, cls, fields)
        for name, (cls, fields) in _SECTIONS.items()
    }
    assumed = _assumed(document["assumed"], source)
    sagittal = SagittalParameters(
        shin=groups["shin"],
        thigh=groups["thigh"],
        ankle_actuator=groups["ankle_actuator"],
        knee_actuator=groups["knee_actuator"],
        gravity_m_per_s2=gravity,
    )
    joint_range = groups["joint_range"]
    _check_joint_range(joint_range, sagittal, source)
    return LegDescription(
        name=name.strip(),
        source=source,
        sagittal=sagittal,
        joint_range=joint_range,
        knee_model=groups["knee_model"],
        ankle_lateral=groups["ankle_lateral"],
        assumed=assumed,
    )


def top_level_allowed(key: str) -> str:
    """What a top-level key of a leg file may be (a section: the table of its keys)."""
    if key == "name":
        return "a non-empty string"
    if key == "gravity_m_per_s2":
        return GRAVITY_M_PER_S2.allowed
    if key == "assumed":
        return "a list of dotted field names, possibly empty"
    return "a table with " + ", ".join(f.key for f in _SECTIONS[key][1])


def _assumed(value: Any, source: str) -> tuple[str, ...]:
    known = {f"{s}.{f.key}" for s, (_, fields) in _SECTIONS.items() for f in fields}
    known |= {"gravity_m_per_s2"}
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise ParameterFileError(source, "assumed", f"got {value!r}", top_level_allowed("assumed"))
    for entry in value:
        if entry not in known:
            raise ParameterFileError(
                source, "assumed", f"{entry!r} names no field", "dotted names such as shin.mass_kg"
            )
    return tuple(value)


def _check_joint_range(joint_range: JointRange, sagittal: SagittalParameters, source: str) -> None:
    joints = (
        ("ankle", joint_range.ankle_min_rad, joint_range.ankle_max_rad, sagittal.ankle_actuator),
        ("knee", joint_range.knee_min_rad, joint_range.knee_max_rad, sagittal.knee_actuator),
    )
    for joint, q_min, q_max, geometry in joints:
        field = f"joint_range.{joint}_min_deg, joint_range.{joint}_max_deg"
        shown = f"[{math.degrees(q_min):g}, {math.degrees(q_max):g}] deg"
        if not q_min < q_max:
            raise ParameterFileError(source, field, f"empty range {shown}", "min < max")
        zeros = ", ".join(f"{math.degrees(z):.1f}" for z in moment_arm_zeros(geometry))
        if range_contains_singularity(q_min, q_max, geometry):
            raise ParameterFileError(
                source,
                field,
                f"the {joint} moment arm f_m (3.8) reaches 0 inside {shown}",
                f"a range that excludes the singular angles {zeros} deg",
            )
        grid = np.linspace(q_min, q_max, 2001)
        if float(np.min(actuator_length(grid, geometry))) <= 1e-6:
            raise ParameterFileError(
                source,
                f"{joint}_actuator",
                f"the actuator length reaches 0 inside {shown}",
                "attachment points that never coincide",
            )


def leg_file_sections() -> dict[str, tuple[Field, ...]]:
    """Each section of a leg file and its keys' fields (unit, range), in the file's order."""
    return {name: fields for name, (_, fields) in _SECTIONS.items()}


TOP_LEVEL_KEYS = _TOP_LEVEL


def section_keys(section: str) -> tuple[str, ...]:
    """The file keys of a section, in the order of its typed object's fields."""
    return tuple(f.key for f in _SECTIONS[section][1])
