"""The sagittal leg as a MuJoCo model (MJCF), for a second, independent physics and for pictures.

Built with ``mujoco.MjSpec`` from the same ``SagittalParameters`` the compiled kernels use, but
computed by MuJoCo's own algorithms: its mass matrix, bias forces and integrator know nothing
of (3.9)–(3.28). Each ball-screw actuator is a spatial tendon between its two pivots, sites on
the links of Fig. 3.2 (r_A on the link that turns with the joint, r_B on the one that holds it,
both about the joint), with a force actuator on the tendon: MuJoCo computes the moment arm
itself, as the derivative of the tendon's length, and a test compares it with (3.8). The pushes
of (3.81) are two more actuators, forces at the hip along the world's axes.

Frames: adaptleg's sagittal plane is x (forward) and y (up), its joint angles turn x toward y.
MuJoCo's viewers have z up, so the model puts adaptleg's y on MuJoCo's z: a point (x, y) is
(x, 0, y), and every hinge turns about −y (which turns x toward z). Gravity is −z. The foot is
fixed to the world at the ankle, as on the thesis's stand. A link's inertia about the hinge is
its J; MuJoCo needs a 3-D inertia, and the other two axes (which no hinge turns about) take J
too. The payload is in the thigh's inertial parameters (``payload``), and drawn at the hip by a
geometry without mass.

Needs the ``mujoco`` extra (``pip install adaptleg[mujoco]``); bounded to 4.0.1 and later
below 5: 4.0.0's sparse Cholesky factorization was unsound, and the actuator-moment layout read
here (sparse since MuJoCo 3) is 4.x's.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from adaptleg.errors import AdaptLegError
from adaptleg.models.parameter_schema import regular_file_problem
from adaptleg.models.parameters import (
    ActuatorGeometry,
    AnkleLateralOffsets,
    KneeModelParameters,
    LinkParameters,
    SagittalParameters,
)
from adaptleg.partial_output import new_file

STEP_S = 1e-4  # the plant's step of adaptleg's own simulations (10 kHz)
JOINTS = ("ankle_pitch", "knee_pitch")
STRUTS = ("ankle_strut", "knee_strut")  # the ankle's two actuators seen as one in the plane
# Forces on the hip along the world's x and adaptleg's y (the pushes of (3.81)): site actuators
# at the hip in the frame of a site at the world's origin, so MuJoCo maps them through its own
# hip Jacobian. Controls 2 and 3, after the struts'.
PUSHES = ("hip_push_x", "hip_push_y")
# The hybrid leg's (``hybrid_spec``): the roll hinge, about Appendix B's y (the model's −x), and
# the three actuators' nuts, each on a slide joint in a row beside the leg (out of the pictures)
# at its distance below a stop (NUT_STOP_M: far beyond a nut's travel of millimetres).
ROLL_JOINT = "ankle_roll"
ROLL_AXIS = (-1.0, 0.0, 0.0)
NUTS = ("knee_nut", "ankle_1_nut", "ankle_2_nut")
NUT_ROW_Y_M = 10.0
NUT_STOP_M = 1.0
HINGE_AXIS = (0.0, -1.0, 0.0)
FOOT_JOINT = "foot"  # a standing foot's free joint (qpos 0..6, qvel 0..5: before the leg's)
LINK_RADIUS_M = 0.02  # how thick the links are drawn (no contact: drawing only)
PAYLOAD_RADIUS_M = 0.05


def import_mujoco() -> Any:
    """The ``mujoco`` module, or a one-line error that names the install. Without a display
    its renderer is to use OSMesa (``MUJOCO_GL``, read once, when MuJoCo is first imported)."""
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("MUJOCO_GL", "osmesa")
    try:
        import mujoco
    except ImportError as error:
        raise AdaptLegError("MuJoCo is not installed: pip install 'adaptleg[mujoco]' "
                            f"({error})") from None  # fmt: skip
    return mujoco


def point(x_m: float, y_m: float) -> list[float]:
    """adaptleg's sagittal point (x, y) in the model's frame (y up becomes z up)."""
    return [x_m, 0.0, y_m]


def _inertial(body, link: LinkParameters) -> None:
    body.explicitinertial = True
    body.mass = link.mass_kg
    body.ipos = point(link.com_x_m, link.com_y_m)
    body.inertia = [link.inertia_kg_m2] * 3


def _drawn_link(body, length_m: float, rgba: list[float]) -> None:
    """A capsule along the link (+y of its frame): drawn, without mass or contact."""
    mujoco = import_mujoco()
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[*point(0, 0), *point(0, length_m)],
                  size=[LINK_RADIUS_M, 0, 0], contype=0, conaffinity=0, rgba=rgba,
                  mass=0.0)  # fmt: skip


def _strut(spec, name: str, turning, holding, geometry: ActuatorGeometry,
           joint_at: tuple[float, float]) -> None:
    """The actuator ``name``: its pivots' sites (``_pivot_sites``), a tendon between them, a
    force actuator on it (its control the actuator's force [N], positive extending, as
    adaptleg's f_A)."""
    _pivot_sites(name, turning, holding, geometry, joint_at)
    _tendon_actuator(spec, name)


def _pivot_sites(name: str, turning, holding, geometry: ActuatorGeometry,
                 joint_at: tuple[float, float]) -> None:  # fmt: skip
    """Sites ``name_a`` at r_A on ``turning`` (at the joint, its frame's origin) and ``name_b``
    at r_B on ``holding`` (``joint_at`` [m] in its frame): Fig. 3.2's pivots."""
    turning.add_site(name=f"{name}_a", pos=point(geometry.x1_m, geometry.y1_m))
    holding.add_site(name=f"{name}_b", pos=point(joint_at[0] + geometry.x2_m,
                                                 joint_at[1] + geometry.y2_m))  # fmt: skip


def _tendon_actuator(spec, name: str) -> None:
    """A tendon from site ``name_a`` to ``name_b`` and a force actuator on it [N]: MuJoCo's
    moment arm of it is its own ∂(length)/∂q, the strut's f_m of (3.8)."""
    mujoco = import_mujoco()
    tendon = spec.add_tendon(name=name, width=0.005, rgba=[0.9, 0.5, 0.1, 1.0])
    tendon.wrap_site(f"{name}_a")
    tendon.wrap_site(f"{name}_b")
    spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_TENDON,
                      gainprm=[1.0] + [0.0] * 9, ctrllimited=False)  # fmt: skip


def _physics_options(spec) -> None:
    """RK4 at adaptleg's 0.1 ms step; no contact, joint limit or equality, so MuJoCo's
    constraint stages, which would have nothing to do, are skipped (an eighth of its step)."""
    mujoco = import_mujoco()
    spec.option.timestep = STEP_S
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    spec.option.disableflags = int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
                                   | mujoco.mjtDisableBit.mjDSBL_CONTACT)  # fmt: skip


def _new_spec(name: str, gravity_m_per_s2: float):
    """An empty model: RK4 at adaptleg's 0.1 ms step, gravity along −z, a light, a floor to draw
    and the side camera."""
    mujoco = import_mujoco()
    spec = mujoco.MjSpec()
    spec.modelname = name
    _physics_options(spec)
    spec.option.gravity = [0.0, 0.0, -gravity_m_per_s2]
    world = spec.worldbody
    world.add_light(pos=[0.0, -2.0, 2.0], dir=[0.0, 1.0, -1.0])
    world.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[1.0, 1.0, 0.1], contype=0,
                   conaffinity=0, rgba=[0.85, 0.85, 0.85, 1.0])  # fmt: skip
    world.add_camera(name="side", pos=[0.05, -1.6, 0.45], xyaxes=[1, 0, 0, 0, 0, 1])
    return spec


def sagittal_spec(parameters: SagittalParameters, name: str = "adaptleg sagittal leg",
                  payload_kg: float = 0.0, pushes: bool = True):
    """The leg as an ``mujoco.MjSpec``: shin on the ankle's hinge, thigh on the knee's, both
    struts, gravity, and the pushes' actuators (unless ``pushes`` is False: a run without
    pushes steps a tenth faster without their site transmissions)."""
    spec = _new_spec(name, parameters.gravity_m_per_s2)
    shin, thigh = _leg_bodies(spec, parameters, payload_kg, roll_damping_n_m_s=None)
    _strut(spec, STRUTS[0], shin, spec.worldbody, parameters.ankle_actuator, (0.0, 0.0))
    _strut(spec, STRUTS[1], thigh, shin, parameters.knee_actuator,
           (0.0, parameters.shin.length_m))  # fmt: skip
    if pushes:
        _pushes(spec, thigh, parameters)
    return spec


def _leg_bodies(spec, parameters: SagittalParameters, payload_kg: float,
                roll_damping_n_m_s: float | None, base=None):  # fmt: skip
    """The shin on the ankle's hinge on ``base`` (default: the world), and with a roll damping
    on the roll hinge after it; the thigh on the knee's, the payload drawn at the hip:
    (shin, thigh)."""
    mujoco = import_mujoco()
    shin_length = parameters.shin.length_m
    shin = (spec.worldbody if base is None else base).add_body(name="shin", pos=point(0.0, 0.0))
    _inertial(shin, parameters.shin)
    shin.add_joint(name=JOINTS[0], type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(HINGE_AXIS))
    if roll_damping_n_m_s is not None:  # (B.1): OB = R_x(−q_AP)·R_y(q_AR)·OB₀, pitch first
        shin.add_joint(name=ROLL_JOINT, type=mujoco.mjtJoint.mjJNT_HINGE,
                       axis=list(ROLL_AXIS), damping=[roll_damping_n_m_s, 0.0, 0.0])  # fmt: skip
    _drawn_link(shin, shin_length, [0.3, 0.5, 0.8, 1.0])
    thigh = shin.add_body(name="thigh", pos=point(0.0, shin_length))
    _inertial(thigh, parameters.thigh)
    thigh.add_joint(name=JOINTS[1], type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(HINGE_AXIS))
    _drawn_link(thigh, parameters.thigh.length_m, [0.3, 0.7, 0.5, 1.0])
    if payload_kg > 0.0:  # drawn at the hip; its mass is in the thigh's parameters
        radius = PAYLOAD_RADIUS_M * max(0.5, min(2.0, (payload_kg / 20.0) ** (1.0 / 3.0)))
        thigh.add_geom(name="payload", type=mujoco.mjtGeom.mjGEOM_SPHERE,
                       pos=point(0.0, parameters.thigh.length_m), size=[radius, 0, 0],
                       contype=0, conaffinity=0, rgba=[0.5, 0.5, 0.5, 1.0],
                       mass=0.0)  # fmt: skip
    return shin, thigh


def _pushes(spec, thigh, parameters: SagittalParameters) -> None:
    """The pushes of (3.81): two force actuators at the hip along the world's x and z."""
    mujoco = import_mujoco()
    thigh.add_site(name="hip", pos=point(0.0, parameters.thigh.length_m))
    spec.worldbody.add_site(name="origin", pos=point(0.0, 0.0))
    for name, gear in zip(PUSHES, ([1.0, 0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0, 0]), strict=True):
        spec.add_actuator(name=name, target="hip", refsite="origin", gear=gear,
                          trntype=mujoco.mjtTrn.mjTRN_SITE, gainprm=[1.0] + [0.0] * 9,
                          ctrllimited=False)  # fmt: skip


def _standing_foot(spec, foot: Foot):
    """The foot's body (its origin at the ankle, the world's origin) standing on the ground."""
    body = spec.worldbody.add_body(name="foot", pos=[0.0, 0.0, 0.0])
    _stand_on_ground(spec, body, foot)
    return body


def _stand_on_ground(spec, body, foot: Foot) -> None:
    """``body`` (a child of the world; its origin the ankle) on a free joint, with ``foot``'s
    sole: a box, level with the world whatever the body's frame, under the ankle and in
    contact with a ground plane at the sole's height; contact and constraints on."""
    mujoco = import_mujoco()
    at, turned = np.asarray(body.pos, float), np.zeros(9)
    mujoco.mju_quat2Mat(turned, np.asarray(body.quat, float))
    ground_z = at[2] - foot.sole_below_ankle_m
    spec.worldbody.add_geom(name="ground", type=mujoco.mjtGeom.mjGEOM_PLANE,
                            pos=[at[0], at[1], ground_z], size=[2.0, 2.0, 0.1],
                            friction=[foot.friction, 0.005, 0.0001],
                            rgba=[0.8, 0.8, 0.8, 1.0])  # fmt: skip
    body.add_freejoint(name=FOOT_JOINT)
    half = [0.5 * foot.length_m, 0.5 * foot.width_m, 0.5 * foot.thickness_m]
    centre = [0.5 * foot.length_m - foot.heel_m, 0.0, half[2] - foot.sole_below_ankle_m]
    level = np.zeros(4)
    mujoco.mju_negQuat(level, np.asarray(body.quat, float))
    body.add_geom(name="sole", type=mujoco.mjtGeom.mjGEOM_BOX,
                  pos=[float(v) for v in turned.reshape(3, 3).T @ centre],
                  quat=[float(v) for v in level], size=half, mass=foot.mass_kg,
                  friction=[foot.friction, 0.005, 0.0001],
                  rgba=[0.4, 0.4, 0.4, 1.0])  # fmt: skip
    spec.option.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
                                     | mujoco.mjtDisableBit.mjDSBL_CONTACT)  # fmt: skip


class NutOnSpring(NamedTuple):
    """A ball-screw actuator as the hybrid leg's (``simulation.linear_actuator``): a nut of
    reflected mass on the screw, its viscous friction, and the series compliance between it and
    the rod, whose length is the pivots' distance minus ``rest_length_m`` at zero force."""

    rest_length_m: float
    stiffness_n_per_m: float
    damping_n_s_per_m: float
    nut_mass_kg: float
    nut_viscous_n_s_per_m: float


class Foot(NamedTuple):
    """A foot standing on the ground (beyond the thesis, whose foot is bolted to a plate): a box
    sole under the ankle, on a free joint, in contact with a ground plane."""

    length_m: float
    width_m: float
    heel_m: float  # the ankle's distance ahead of the heel
    sole_below_ankle_m: float
    thickness_m: float
    mass_kg: float
    friction: float  # sliding friction coefficient, sole on ground


def hybrid_spec(parameters: SagittalParameters, offsets: AnkleLateralOffsets, payload_kg: float,
                roll_damping_n_m_s: float, struts: tuple[NutOnSpring, NutOnSpring, NutOnSpring],
                foot: Foot | None = None):
    """The leg of the hardware experiments (Fig. 5.9) as an ``mujoco.MjSpec``: the sagittal leg
    with the ankle's roll hinge after its pitch (Appendix B's order), the knee's strut and the
    ankle's two at ±offset ((B.1)–(B.4)), each a nut on a spring (``NUTS``, then ``PUSHES``:
    the controls are the pushes' forces, then the screws' forces on the nuts [N]).

    A nut is a body on a slide joint of its own, far from the leg, and its spring a tendon of
    two branches joined by a pulley: the pivots' distance L(q), then the distance D − s from a
    fixed site to the nut at s, so the tendon's length is L(q) + D − s and its spring, at rest
    at L₀ + D, pulls with k·(s − (L − L₀)) + c·(ṡ − L̇): the compliance force, pushing the
    joint by MuJoCo's own ∂L/∂q and the nut back. The roll is the leg's own 3-D roll (where
    adaptleg's hybrid plant has a decoupled pendulum: docs/design.md, D21). Without a ``foot``
    the ankle's pivots on the foot are fixed to the world, as on the thesis's stand; with one,
    they are on the foot, which stands on the ground (contact on: MuJoCo's constraint stage)."""
    mujoco = import_mujoco()
    spec = _new_spec("adaptleg hybrid leg", parameters.gravity_m_per_s2)
    world = spec.worldbody
    base = world if foot is None else _standing_foot(spec, foot)
    shin, thigh = _leg_bodies(spec, parameters, payload_kg, roll_damping_n_m_s, base)
    _pushes(spec, thigh, parameters)
    ankle = parameters.ankle_actuator
    _pivot_sites(NUTS[0], thigh, shin, parameters.knee_actuator, (0.0, parameters.shin.length_m))
    for name, side in zip(NUTS[1:], (1.0, -1.0), strict=True):  # Appendix B's ±x: the model's ±y
        shin.add_site(name=f"{name}_a", pos=[ankle.x1_m, side * offsets.shin_m, ankle.y1_m])
        base.add_site(name=f"{name}_b", pos=[ankle.x2_m, side * offsets.foot_m, ankle.y2_m])
    for i, (name, strut) in enumerate(zip(NUTS, struts, strict=True)):
        at = [0.0, NUT_ROW_Y_M + i, 0.0]
        world.add_site(name=f"{name}_stop", pos=[NUT_STOP_M, at[1], 0.0])
        nut = world.add_body(name=name, pos=at, mass=strut.nut_mass_kg,
                             inertia=[1e-6, 1e-6, 1e-6])  # fmt: skip
        nut.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1.0, 0.0, 0.0],
                      damping=[strut.nut_viscous_n_s_per_m, 0.0, 0.0])  # fmt: skip
        nut.add_site(name=f"{name}_nut", pos=[0.0, 0.0, 0.0])
        tendon = spec.add_tendon(name=name, width=0.005, rgba=[0.9, 0.5, 0.1, 1.0],
                                 stiffness=[strut.stiffness_n_per_m, 0.0, 0.0],
                                 damping=[strut.damping_n_s_per_m, 0.0, 0.0])  # fmt: skip
        rest = strut.rest_length_m + NUT_STOP_M
        tendon.springlength = [rest, rest]
        tendon.wrap_site(f"{name}_a")
        tendon.wrap_site(f"{name}_b")
        tendon.wrap_pulley(1.0)
        tendon.wrap_site(f"{name}_stop")
        tendon.wrap_site(f"{name}_nut")
    for name in NUTS:
        spec.add_actuator(name=f"{name}_screw", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          gainprm=[1.0] + [0.0] * 9, ctrllimited=False)  # fmt: skip
    return spec


def fixed_shin_knee_spec(model: KneeModelParameters, geometry: ActuatorGeometry,
                         gravity_m_per_s2: float, shin_length_m: float):
    """5.3's knee as an ``mujoco.MjSpec``: the shin fixed upright, the thigh (the knee model: J
    about the knee axis, its mass and centre of mass) on the knee's hinge, the knee strut."""
    mujoco = import_mujoco()
    spec = _new_spec("adaptleg fixed-shin knee", gravity_m_per_s2)
    shin = spec.worldbody.add_body(name="shin", pos=point(0.0, 0.0))
    _drawn_link(shin, shin_length_m, [0.3, 0.5, 0.8, 1.0])
    thigh = shin.add_body(name="thigh", pos=point(0.0, shin_length_m))
    centroidal = model.inertia_kg_m2 - model.mass_kg * (model.com_x_m**2 + model.com_y_m**2)
    if centroidal <= 0.0:
        raise AdaptLegError(f"the knee model's J = {model.inertia_kg_m2:g} kg·m² is below its "
                            "mass's own about the knee: no rigid body has it")  # fmt: skip
    _inertial(thigh, LinkParameters(0.0, model.com_x_m, model.com_y_m, model.mass_kg,
                                    centroidal))  # fmt: skip
    thigh.add_joint(name=JOINTS[1], type=mujoco.mjtJoint.mjJNT_HINGE, axis=list(HINGE_AXIS))
    _drawn_link(thigh, 2.0 * model.com_y_m, [0.3, 0.7, 0.5, 1.0])
    _strut(spec, STRUTS[1], thigh, shin, geometry, (0.0, shin_length_m))
    return spec


def urdf_spec(urdf: str | Path, struts=(), joints: list[str] | None = None,
              foot: Foot | None = None):  # fmt: skip
    """A URDF leg as an ``mujoco.MjSpec`` (MuJoCo's own URDF reader: its links, joints and
    inertias, without their visual and collision shapes, whose meshes it would need), its root
    fixed to the world (or, with a ``foot``, standing on the ground: ``_stand_on_ground``), RK4
    at adaptleg's step, the joints' limits off (as in adaptleg's model of it); only ``joints``
    free (default: all), the others welded at zero, as ``UrdfLeg`` locks them; each strut of its
    sidecar (``strut_actuators.Strut``) a tendon between its pivots with a force actuator, as
    the sagittal leg's."""
    mujoco = import_mujoco()
    problem = regular_file_problem(urdf)  # a FIFO would block, a device never end
    if problem:
        raise AdaptLegError(f"{urdf}: {problem}")
    try:
        text = Path(urdf).read_text(encoding="utf-8")
        text = re.sub(r"<(visual|collision)\b.*?</\1>", "", text, flags=re.S)
        spec = mujoco.MjSpec.from_string(text)
    except Exception as error:  # MuJoCo's reader raises its own error types
        raise AdaptLegError(f"{urdf}: MuJoCo cannot read it ({error})") from None
    if joints is not None:
        names = [joint.name for joint in spec.joints]
        unknown = [j for j in joints if j not in names]
        if unknown:
            raise AdaptLegError(f"{urdf}: no joint {', '.join(map(repr, unknown))}")
        for joint in [j for j in spec.joints if j.name not in joints]:
            spec.delete(joint)
    _physics_options(spec)
    if foot is not None:
        # the URDF's root link (fixed to the world: thor_6dof.urdf's foot) on the ground
        _stand_on_ground(spec, spec.worldbody.first_body(), foot)
    bodies = {body.name: body for body in spec.bodies}
    for strut in struts:
        for end, link, at in (("a", strut.link_a, strut.point_a_m),
                              ("b", strut.link_b, strut.point_b_m)):  # fmt: skip
            if link not in bodies:
                raise AdaptLegError(f"actuator {strut.name}: no link {link!r} in {urdf}")
            bodies[link].add_site(name=f"{strut.name}_{end}", pos=[float(v) for v in at])
        _tendon_actuator(spec, strut.name)
    return spec


def urdf_picture_spec(urdf: str | Path, struts=(), joints: list[str] | None = None,
                      payload: tuple[str, Any, float] | None = None):  # fmt: skip
    """A URDF leg as ``urdf_spec`` to draw (its meshes are not read): each link a capsule from
    its origin to each child's joint (an end link: through its centre of mass to twice as far,
    about its length for a uniform link), the struts' tendons, ``payload`` (link, point [m] in
    its frame, mass [kg]) a sphere, a floor under the leg's lowest point at q = 0, a light and
    the ``side`` camera (along the world's y, as the sagittal leg's) framing it."""
    mujoco = import_mujoco()
    spec = urdf_spec(urdf, struts, joints)
    spec.compiler.discardvisual = False  # (the URDF reader's default drops what only draws)
    for body in spec.bodies[1:]:
        ends = [np.asarray(child.pos, float) for child in body.bodies] or \
            [2.0 * np.asarray(body.ipos, float)]
        for end in [e for e in ends if np.linalg.norm(e) > 1e-9]:
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, *end],
                          size=[LINK_RADIUS_M, 0, 0], contype=0, conaffinity=0,
                          rgba=[0.3, 0.6, 0.7, 1.0], mass=0.0)  # fmt: skip
    if payload is not None and payload[2] > 0.0:
        link, at_m, mass_kg = payload
        radius = PAYLOAD_RADIUS_M * max(0.5, min(2.0, (mass_kg / 20.0) ** (1.0 / 3.0)))
        spec.body(link).add_geom(name="payload", type=mujoco.mjtGeom.mjGEOM_SPHERE,
                                 pos=[float(v) for v in at_m], size=[radius, 0, 0],
                                 contype=0, conaffinity=0, rgba=[0.5, 0.5, 0.5, 1.0],
                                 mass=0.0)  # fmt: skip
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    axes = data.geom_xmat.reshape(-1, 3, 3)[:, :, 2]  # a capsule's ends: centre ± half-length
    ends = np.vstack([data.geom_xpos + sign * model.geom_size[:, 1:2] * axes for sign in (1, -1)])
    low, high = ends.min(axis=0), ends.max(axis=0)
    centre, extent = 0.5 * (low + high), float(np.max(high - low))
    world = spec.worldbody
    world.add_light(pos=[centre[0], centre[1] - 2.0, high[2] + 1.0], dir=[0.0, 1.0, -1.0])
    world.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, pos=[centre[0], centre[1], low[2] - 0.02],
                   size=[1.0, 1.0, 0.1], contype=0, conaffinity=0,
                   rgba=[0.85, 0.85, 0.85, 1.0])  # fmt: skip
    world.add_camera(name="side", pos=[centre[0], centre[1] - 1.8 * max(extent, 0.5), centre[2]],
                     xyaxes=[1, 0, 0, 0, 0, 1])  # fmt: skip
    return spec


def with_true_leg(spec, joint_names, rotary_joints, inertial, armature_kg_m2, damping_n_m_s):
    """``spec`` (a ``urdf_spec``) as a plant: the bodies' inertia from π (10 per joint, in joint
    order, Pinocchio's: m, m·c, the inertia about the joint frame's origin: that body's frame),
    each joint's rotor inertia as its armature and its viscous friction as its damping, and a
    torque motor on each rotary joint (controls after the struts', in ``rotary_joints``' order)."""
    mujoco = import_mujoco()
    body_of = {joint.name: body for body in spec.bodies for joint in body.joints}
    by_name = {joint.name: joint for joint in spec.joints}
    for k, name in enumerate(joint_names):
        mass, first, inertia = inertial[10 * k], inertial[10 * k + 1: 10 * k + 4], \
            inertial[10 * k + 4: 10 * k + 10]
        com = first / mass
        ixx, ixy, iyy, ixz, iyz, izz = inertia
        about_com = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]) \
            - mass * (com @ com * np.eye(3) - np.outer(com, com))  # parallel axes
        body = body_of[name]
        body.explicitinertial = True
        body.mass, body.ipos = float(mass), [float(v) for v in com]
        body.fullinertia = [float(v) for v in (about_com[0, 0], about_com[1, 1], about_com[2, 2],
                                               about_com[0, 1], about_com[0, 2], about_com[1, 2])]
        by_name[name].armature = float(armature_kg_m2[k])
        by_name[name].damping = [float(damping_n_m_s[k]), 0.0, 0.0]  # (linear, polynomial terms)
    for name in rotary_joints:
        spec.add_actuator(name=f"{name}_motor", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          gainprm=[1.0] + [0.0] * 9, ctrllimited=False)  # fmt: skip
    return spec


def for_stepping(spec):
    """``spec`` as a plant steps it: without what only drawing needs (its geometries without
    contact, which have no mass here either, its cameras and lights), and without MuJoCo's
    spring and damper stages when it has neither (the sagittal leg, the fixed-shin knee): the
    same dynamics, about an eighth less work a step."""
    mujoco = import_mujoco()
    drawn = [g for g in spec.geoms if g.contype == 0 and g.conaffinity == 0]
    for element in [*drawn, *spec.cameras, *spec.lights]:
        spec.delete(element)
    passive = [*(j.stiffness for j in spec.joints), *(j.damping for j in spec.joints),
               *(t.stiffness for t in spec.tendons), *(t.damping for t in spec.tendons)]
    if not any(np.any(np.asarray(values) != 0.0) for values in passive):
        spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_SPRING
                                        | mujoco.mjtDisableBit.mjDSBL_DAMPER)  # fmt: skip
    return spec


def sagittal_model(parameters: SagittalParameters, payload_kg: float = 0.0):
    """The compiled ``mujoco.MjModel`` of ``sagittal_spec``."""
    return sagittal_spec(parameters, payload_kg=payload_kg).compile()


def actuator_moments(model, data) -> Any:
    """The actuators' moment arms (n_actuators × n_joints) [m] at ``data``'s configuration,
    from MuJoCo's sparse ``actuator_moment`` (run ``mj_forward`` first)."""
    mujoco = import_mujoco()
    dense = np.zeros((model.nu, model.nv))
    mujoco.mju_sparse2dense(dense, data.actuator_moment, data.moment_rownnz, data.moment_rowadr,
                            data.moment_colind)  # fmt: skip
    return dense


def write_mjcf(spec, path: Path) -> Path:
    """``spec``'s MJCF at ``path`` (a new file, whole or not at all; it opens in MuJoCo's
    viewer: ``python -m mujoco.viewer --mjcf PATH``)."""
    with new_file(path, "--mjcf") as partial:
        partial.write_text(spec.to_xml(), encoding="utf-8")
    return path
