"""Typed, immutable parameter objects of a leg, in SI units.

The numeric groups are ``NamedTuple``s so the same objects are passed straight into the compiled
(numba) model kernels; the file-level description is a frozen dataclass that also carries the name,
joint ranges and the list of assumed values. Values in the TOML file carry their unit in the key
(``x1_mm``, ``knee_min_deg``) and are converted once, on load, by ``parameter_file``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple


class LinkParameters(NamedTuple):
    """A rigid link of the sagittal chain (section 3.1, Fig. 3.1, values of 3.4).

    The link frame has its origin at the proximal joint, the link pointing along local +y.

    Attributes:
        length_m: Joint-to-joint length L [m] (L1 shin: ankle→knee; L2 thigh: knee→hip).
        com_x_m: Centre of mass l_cm,x in the link frame [m].
        com_y_m: Centre of mass l_cm,y in the link frame [m].
        mass_kg: Mass m [kg].
        inertia_kg_m2: Moment of inertia J about the centre of mass [kg·m²] (docs/design.md E2).
    """

    length_m: float
    com_x_m: float
    com_y_m: float
    mass_kg: float
    inertia_kg_m2: float


class ActuatorGeometry(NamedTuple):
    """Attachment points of a linear actuator, Table 3.1 and Fig. 3.2, in SI.

    Attributes:
        x1_m, y1_m: Attachment on the link that rotates with the joint angle (r_A before the
            rotation R(q) of (3.2)) [m].
        x2_m, y2_m: Attachment on the link that holds the joint frame (r_B of (3.3)) [m].
    """

    x1_m: float
    y1_m: float
    x2_m: float
    y2_m: float


class SagittalParameters(NamedTuple):
    """Everything the sagittal 2-DOF dynamics (3.9)–(3.28) needs, ready for compiled kernels.

    Attributes:
        shin: Link 1 (ankle pitch q1).
        thigh: Link 2 (knee pitch q2), including any payload at the hip.
        ankle_actuator: Geometry of f_m,a(q1) (both ankle actuators seen as one in the plane).
        knee_actuator: Geometry of f_m,k(q2).
        gravity_m_per_s2: g [m/s²].
    """

    shin: LinkParameters
    thigh: LinkParameters
    ankle_actuator: ActuatorGeometry
    knee_actuator: ActuatorGeometry
    gravity_m_per_s2: float


class KneeModelParameters(NamedTuple):
    """The thigh as one rigid body on the knee, section 5.1 and the values of 5.3.

    Attributes:
        inertia_kg_m2: J, moment of inertia about the knee axis [kg·m²] (5.7).
        com_x_m, com_y_m: l_cm2x, l_cm2y in the thigh frame [m] (5.5).
        mass_kg: m, with F_g = m·g [kg].
    """

    inertia_kg_m2: float
    com_x_m: float
    com_y_m: float
    mass_kg: float


class JointRange(NamedTuple):
    """Allowed joint angles [rad]; chosen so the moment arms stay well away from zero."""

    ankle_min_rad: float
    ankle_max_rad: float
    knee_min_rad: float
    knee_max_rad: float


class AnkleLateralOffsets(NamedTuple):
    """Lateral (out of the sagittal plane) offsets of the two ankle actuators, Appendix B.

    Not in the thesis: assumed symmetric (actuator 1 at +offset, actuator 2 at −offset).

    Attributes:
        shin_m: Offset of the attachments on the shin (the points B_i) [m].
        foot_m: Offset of the attachments on the foot (the points A_i) [m].
    """

    shin_m: float
    foot_m: float


@dataclass(frozen=True)
class LegDescription:
    """A whole leg parameter file, validated and converted to SI.

    Attributes:
        name: Human-readable name of the leg.
        source: Where it was loaded from (a path, or ``"<builtin thor_leg.toml>"``).
        sagittal: The sagittal-plane dynamics parameters (without payload).
        joint_range: Joint limits.
        knee_model: Parameters of the knee model of section 5.3.
        ankle_lateral: Lateral offsets of the two ankle actuators (Appendix B).
        assumed: Dotted names of the file's fields that are assumed rather than from the thesis.
    """

    name: str
    source: str
    sagittal: SagittalParameters
    joint_range: JointRange
    knee_model: KneeModelParameters
    ankle_lateral: AnkleLateralOffsets
    assumed: tuple[str, ...] = field(default=())
