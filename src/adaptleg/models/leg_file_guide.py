"""What each key of a leg file means: the commented template and the keys' table of the docs.

``parameter_file`` says what a key must be (its unit and range); this module says what it is,
for a person writing the file of their own leg. ``leg_file_template()`` is a leg file with every
key, THOR's value, its meaning, unit and range (``adaptleg model --template``); it loads as
THOR's leg. ``leg_file_keys()`` is the same as rows, for the docs.
"""

from __future__ import annotations

from typing import NamedTuple

from adaptleg.config import parse_toml
from adaptleg.models.parameter_file import (
    BUILTIN_THOR,
    TOP_LEVEL_KEYS,
    leg_file_sections,
    top_level_allowed,
)
from adaptleg.models.parameter_schema import read_toml_document

TOP_LEVEL: dict[str, tuple[str, str]] = {  # key -> (unit, what it is)
    "name": ("", "the leg's name, printed with its reports"),
    "gravity_m_per_s2": ("m/s²", "the gravitational acceleration"),
    "assumed": ("", "the keys whose values were estimated rather than measured or taken from "
                    "CAD; reports mark them"),
}  # fmt: skip

# Each section: what it is, and each key's meaning. The strut pivots are (3.8)'s x1, y1 (on the
# link that rotates with the joint) and x2, y2 (on the other), in the lower link's frame with the
# joint at 0, as Table 3.1 prints them (Fig. 3.3, 3.4).
SECTIONS: dict[str, tuple[str, dict[str, str]]] = {
    "shin": ("link 1, from the ankle (q1) to the knee", {
        "length_m": "ankle axis to knee axis (L1)",
        "com_x_m": "centre of mass: x in the shin's frame from the ankle axis (l_cm1x)",
        "com_y_m": "centre of mass: y, along the shin from the ankle axis (l_cm1y)",
        "mass_kg": "the shin's mass (m1)",
        "inertia_kg_m2": "moment of inertia about its centre of mass, sagittal axis (J1)",
    }),
    "thigh": ("link 2, from the knee (q2) to the hip", {
        "length_m": "knee axis to hip axis (L2)",
        "com_x_m": "centre of mass: x in the thigh's frame from the knee axis (l_cm2x)",
        "com_y_m": "centre of mass: y, along the thigh from the knee axis (l_cm2y)",
        "mass_kg": "the thigh's mass without a payload (m2: a run adds its payload at the hip)",
        "inertia_kg_m2": "moment of inertia about its centre of mass, sagittal axis (J2)",
    }),
    "knee_actuator": ("the knee's ball-screw strut: its two pivots, (3.8) and Table 3.1", {
        "x1_mm": "x of the pivot on the thigh (rotates with q2), from the knee axis",
        "y1_mm": "y of the pivot on the thigh",
        "x2_mm": "x of the pivot on the shin, from the knee axis",
        "y2_mm": "y of the pivot on the shin",
    }),
    "ankle_actuator": ("the ankle's struts seen in the sagittal plane: their pivots, Table 3.1", {
        "x1_mm": "x of the pivots on the shin (rotate with q1), from the ankle axis",
        "y1_mm": "y of the pivots on the shin",
        "x2_mm": "x of the pivots on the foot, from the ankle axis",
        "y2_mm": "y of the pivots on the foot",
    }),
    "ankle_lateral": ("the two ankle struts' sideways offsets, ±offset (Appendix B)", {
        "shin_offset_mm": "each strut's pivot on the shin, from the sagittal plane",
        "foot_offset_mm": "each strut's pivot on the foot, from the sagittal plane",
    }),
    "joint_range": ("where each joint may move: clear of the angles at which a moment arm (3.8) "
                    "reaches 0 (`adaptleg model` prints them)", {
        "ankle_min_deg": "lowest ankle angle q1",
        "ankle_max_deg": "highest ankle angle q1",
        "knee_min_deg": "lowest knee angle q2 (negative: bent)",
        "knee_max_deg": "highest knee angle q2",
    }),
    "knee_model": ("the thigh with its payload seen from the knee: the 1-DOF knee simulation "
                   "of 5.3", {
        "inertia_kg_m2": "moment of inertia about the knee axis (J)",
        "com_x_m": "centre of mass: x from the knee axis",
        "com_y_m": "centre of mass: y from the knee axis",
        "mass_kg": "the mass the knee lifts (F_g = g·mass)",
    }),
}  # fmt: skip


class LegFileKey(NamedTuple):
    """One key of a leg file: its dotted name, unit, what it may be, what it is, THOR's value."""

    name: str
    unit: str
    allowed: str
    meaning: str
    thor_value: object


def _thor_document() -> dict:
    return read_toml_document(None, BUILTIN_THOR)[0]


def leg_file_keys() -> list[LegFileKey]:
    """Every key of a leg file, top-level keys first, in the file's order."""
    thor = _thor_document()
    keys = [LegFileKey(key, TOP_LEVEL[key][0], top_level_allowed(key), TOP_LEVEL[key][1],
                       thor[key]) for key in TOP_LEVEL_KEYS]  # fmt: skip
    for section, fields in leg_file_sections().items():
        meanings = SECTIONS[section][1]
        keys += [LegFileKey(f"{section}.{f.key}", f.unit, f.check.allowed, meanings[f.key],
                            thor[section][f.key]) for f in fields]  # fmt: skip
    return keys


def _toml_value(value: object) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[\n" + "".join(f"    {_toml_value(v)},\n" for v in value) + "]"
    return repr(value)


def leg_file_template() -> str:
    """A leg file with every key, THOR's values, and what each is: edit it into your leg's."""
    thor = _thor_document()
    lines = ["# A leg file for adaptleg (`adaptleg model --leg FILE` checks it). Every key is",
             "# required and no other is allowed; units are in the keys. The values are THOR's,",
             "# the thesis's leg: replace them with your leg's, and list in `assumed` the ones",
             "# you estimated rather than measured.", ""]  # fmt: skip
    for key in TOP_LEVEL_KEYS:
        unit, meaning = TOP_LEVEL[key]
        lines += [f"# {meaning}", f"# ({f'[{unit}] ' if unit else ''}{top_level_allowed(key)})"]
        lines.append(f"{key} = {_toml_value(thor[key])}")
    for section, fields in leg_file_sections().items():
        what, meanings = SECTIONS[section]
        lines += ["", f"# {what}", f"[{section}]"]
        for f in fields:
            lines.append(f"# {meanings[f.key]}")
            lines.append(f"{f.key} = {_toml_value(thor[section][f.key])}  # [{f.unit}] "
                         f"{f.check.allowed}")  # fmt: skip
    text = "\n".join(lines) + "\n"
    parse_toml(text)  # a template that is not TOML would be a bug here, not the user's
    return text
