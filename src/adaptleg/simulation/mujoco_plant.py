"""The sagittal leg on MuJoCo's physics: a plant for the same compiled loops, the same laws.

``mujoco_leg_step`` takes the place of the RK4 step of ``sagittal_plant`` in the sagittal loop:
it writes the actuator forces and the pushes' hip force into the model's controls and calls
MuJoCo's ``mj_step`` (its RK4 at the model's 0.1 ms, ``models.mjcf_leg``) through its C library,
inside the compiled loop: no Python between steps. The state x = [q1, q2, q̇1, q̇2] is read back
from MuJoCo's own after each step, so the controller sees MuJoCo's leg, not adaptleg's equations.

MuJoCo's data lives in memory its Python objects own: ``MujocoLegPlant`` carries their addresses
and views of the arrays the loop touches, and ``mujoco_leg_plant`` keeps the objects alive with
it (``MujocoLeg``). Importing this module loads MuJoCo's library (the ``mujoco`` extra).

The hybrid leg of Fig. 5.9 (``mujoco_hybrid_step``, the hybrid loop's plant) is MuJoCo's
``hybrid_spec``: its nuts and springs are MuJoCo's bodies and tendons, the screws' forces its
controls. MuJoCo has no smooth Coulomb friction, so the nut's F_c·v/√(v² + v_s²) is linearized
at its velocity at the start of each step: the slope added to the nut joint's damping, which
MuJoCo's RK4 evaluates at every stage, the rest a force held through the step (adaptleg's RK4
evaluates the curve itself at every stage): the one modelling difference between the two squats
but the roll's (D21).
"""

from __future__ import annotations

import glob
import os
from typing import Any, NamedTuple

import numpy as np

from adaptleg.compiled import kernel, library_function
from adaptleg.errors import ConfigurationError
from adaptleg.models.mjcf_leg import (
    JOINTS,
    NUTS,
    ROLL_JOINT,
    Foot,
    NutOnSpring,
    fixed_shin_knee_spec,
    for_stepping,
    hybrid_spec,
    import_mujoco,
    sagittal_spec,
    urdf_spec,
    with_true_leg,
)
from adaptleg.models.parameters import SagittalParameters
from adaptleg.simulation.linear_actuator import coulomb_friction_force, coulomb_friction_slope
from adaptleg.simulation.pushes import hip_force_at


def _mj_step_function():
    """MuJoCo's ``mj_step(const mjModel*, mjData*)`` as a function the compiled loop calls by
    its symbol (its library loaded into the process once: the loop's cache stays valid)."""
    mujoco = import_mujoco()
    libraries = glob.glob(os.path.join(os.path.dirname(mujoco.__file__), "libmujoco.so*"))
    if not libraries:
        raise ConfigurationError("physics = mujoco: the mujoco package has no libmujoco.so")
    return library_function(libraries[0], "mj_step", 2)


class MujocoLegPlant(NamedTuple):
    """What the compiled step reads: MuJoCo's model and data (addresses), views of the data's
    qpos, qvel and ctrl, and the pushes (rows of start, duration, F_x, F_y)."""

    model: int
    data: int
    qpos: np.ndarray
    qvel: np.ndarray
    ctrl: np.ndarray
    pushes: np.ndarray


class MujocoLeg:
    """A MuJoCo model and its data from q(0) at rest, alive as long as this object; ``plant``
    for the loop (``pushes``: the hip's, for the sagittal leg's push actuators)."""

    def __init__(self, model, q0_rad, dt_s: float, pushes: np.ndarray | None = None) -> None:
        mujoco = import_mujoco()
        if abs(model.opt.timestep - dt_s) > 1e-15:
            raise ConfigurationError(f"physics = mujoco: its step is {model.opt.timestep:g} s, "
                                     f"the run's plant step {dt_s:g} s (plant_rate_hz = 10000)")
        self.model, self.data = model, mujoco.MjData(model)
        self.data.qpos[:] = np.atleast_1d(np.asarray(q0_rad, float))
        mujoco.mj_forward(self.model, self.data)
        pushes = np.zeros((0, 4)) if pushes is None else np.asarray(pushes, float)
        self.plant = MujocoLegPlant(self.model._address, self.data._address, self.data.qpos,
                                    self.data.qvel, self.data.ctrl, pushes)  # fmt: skip


def sagittal_mujoco_leg(leg: SagittalParameters, pushes: np.ndarray, q0_rad, payload_kg: float,
                        dt_s: float) -> MujocoLeg:
    """The sagittal leg (``models.mjcf_leg.sagittal_spec``, built for stepping) with its pushes,
    from q(0)."""
    spec = sagittal_spec(leg, payload_kg=payload_kg, pushes=len(pushes) > 0)
    return MujocoLeg(for_stepping(spec).compile(), q0_rad, dt_s, pushes)


def fixed_shin_knee_mujoco(plant, shin_length_m: float, q0_rad: float, dt_s: float) -> MujocoLeg:
    """5.3's fixed-shin knee (``knee_plant.FixedShinKnee``'s parameters) on MuJoCo, from φ(0)."""
    spec = fixed_shin_knee_spec(plant.model, plant.geometry, plant.gravity_m_per_s2,
                                shin_length_m)  # fmt: skip
    return MujocoLeg(for_stepping(spec).compile(), q0_rad, dt_s)


# Bound when this module is imported, which a run does only on physics = mujoco (an extra).
mj_step = _mj_step_function()


class MujocoUrdfPlant(NamedTuple):
    """What ``mujoco_urdf_step`` reads: the leg's MuJoCo objects (``MujocoLegPlant``, its qpos
    and qvel the joints' part, after a standing foot's free joint), a view of the joints' part
    of MuJoCo's applied generalized forces, and each joint's Coulomb friction τ_c [N·m]."""

    leg: MujocoLegPlant
    applied: np.ndarray
    coulomb_n_m: np.ndarray


def urdf_mujoco_leg(urdf, struts, joint_names, rotary_joints, inertial, friction, q0_rad,
                    dt_s: float, foot: Foot | None = None) -> MujocoLeg:  # fmt: skip
    """A URDF leg on MuJoCo as ``urdf_leg_plant.UrdfLegPlant`` models it: the true π, and
    ``friction`` = (rotor inertias, viscous, Coulomb) per joint; the struts' forces then the
    rotary joints' torques as its controls (``strut_allocation``'s actuation vector). Its root
    fixed to the world, or with ``foot`` standing on the ground (``mjcf_leg.Foot``)."""
    rotor, viscous, coulomb = friction
    spec = with_true_leg(urdf_spec(urdf, struts, list(joint_names), foot), joint_names,
                         rotary_joints, inertial, rotor, viscous)  # fmt: skip
    model = for_stepping(spec).compile()
    n = len(joint_names)
    q0 = model.qpos0.copy()  # a standing foot's free joint where the URDF puts its root
    q0[model.nq - n:] = q0_rad
    leg = MujocoLeg(model, q0, dt_s)
    data = leg.data
    joints = leg.plant._replace(qpos=data.qpos[model.nq - n:], qvel=data.qvel[model.nv - n:])
    leg.plant = MujocoUrdfPlant(joints, data.qfrc_applied[model.nv - n:],  # type: ignore
                                np.array(coulomb, dtype=float).reshape(n))  # fmt: skip
    return leg


@kernel(inline="always")
def mujoco_urdf_step(plant, x, u, dt):
    """One step of MuJoCo's URDF leg with the actuation u (struts' forces [N], then the rotary
    joints' torques [N·m]) held, and each joint's Coulomb friction −τ_c·sign q̇ at the step's
    start held through it (adaptleg's plant evaluates it at every RK4 stage: the one difference
    of the two: docs/design.md, D21): x = [q, q̇] of its n joints."""
    leg = plant.leg
    for i in range(u.size):
        leg.ctrl[i] = u[i]
    n = leg.qpos.size
    for i in range(n):
        v = leg.qvel[i]
        plant.applied[i] = 0.0 if v == 0.0 else (
            -plant.coulomb_n_m[i] if v > 0.0 else plant.coulomb_n_m[i])
    mj_step(leg.model, leg.data)
    for i in range(n):
        x[i], x[n + i] = leg.qpos[i], leg.qvel[i]


@kernel(inline="always")
def mujoco_knee_step(plant, x, u, t, dt):
    """One step of MuJoCo's fixed-shin knee with the strut's force u[0], in N: x = [φ, φ̇]."""
    plant.ctrl[0] = u[0]
    mj_step(plant.model, plant.data)
    x[0], x[1] = plant.qpos[0], plant.qvel[0]


@kernel(inline="always")
def mujoco_leg_step(plant, x, u, t, dt):
    """One step of MuJoCo's leg with actuator forces u [N] and the pushes' hip force at t: the
    new state into x. (dt is the model's own step, checked when the plant was made.)"""
    plant.ctrl[0], plant.ctrl[1] = u[0], u[1]
    if plant.ctrl.size > 2:  # the pushes' actuators (a model without pushes has none)
        plant.ctrl[2], plant.ctrl[3] = hip_force_at(plant.pushes, t)
    mj_step(plant.model, plant.data)
    x[0], x[1], x[2], x[3] = plant.qpos[0], plant.qpos[1], plant.qvel[0], plant.qvel[1]


class MujocoHybridPlant(NamedTuple):
    """What ``mujoco_hybrid_step`` reads: the leg's MuJoCo objects (``MujocoLegPlant``), the
    screw's force per ampere [N/A], the transmission (its friction) and a view of the model's
    joint dampings (the nuts' carry the slope of their Coulomb friction)."""

    leg: MujocoLegPlant
    force_per_amp: float
    transmission: Any
    damping: np.ndarray
    qpos_at: np.ndarray  # where ankle pitch, roll, knee and the three nuts are in qpos
    dof_at: np.ndarray  # and in qvel (after a standing foot's free joint, if it has one)


# The hybrid plant's lab effects that MuJoCo's hybrid leg has no model of, by the field that
# holds each (the others, sensor noise, pickup, PWM steps, mount damping, it runs).
_NO_MUJOCO_MODEL = (("knee_backlash", "knee_play_m"), ("knee_friction", "knee_friction_n_m"))


def hybrid_mujoco_leg(plant, x0: np.ndarray, dt_s: float, payload_kg: float = 0.0,
                      foot: Foot | None = None) -> MujocoLeg:  # fmt: skip
    """The hybrid leg (``hybrid_plant.HybridPlant``'s parameters) on MuJoCo, from its state
    x0 (15,): the angles, rates and nuts (the currents follow their commands at once); its foot
    fixed to the world, or ``foot`` standing on the ground (``mjcf_leg.Foot``).

    Raises:
        ConfigurationError: A lab effect it has no model of (knee backlash or friction, a drive's
            current-loop bandwidth).
    """
    for effect, field in _NO_MUJOCO_MODEL:
        if getattr(plant, field) > 0.0:
            raise ConfigurationError(f"physics = mujoco: the lab effect {effect} has no MuJoCo "
                                     "model here (allowed: the sensor, PWM and mount "
                                     "effects)")  # fmt: skip
    if max(plant.knee_motor.current_bandwidth_hz, plant.ankle_motor.current_bandwidth_hz) > 0.0:
        raise ConfigurationError("physics = mujoco: the lab effect drive_bandwidth has no MuJoCo "
                                 "model here (the currents follow their commands at once)")
    if plant.transmission.load_friction_fraction > 0.0:
        raise ConfigurationError("physics = mujoco: the lab effect screw_friction has no MuJoCo "
                                 "model here (its loss grows with the screw's load)")
    t = plant.transmission
    rests = (plant.knee_rod_length_0_m, *plant.ankle_rod_length_0_m)
    struts = tuple(NutOnSpring(float(rest), t.stiffness_n_per_m, t.damping_n_s_per_m,
                               plant.nut_mass_kg, t.viscous_n_s_per_m) for rest in rests)
    spec = hybrid_spec(plant.leg, plant.ankle_offsets, payload_kg, plant.roll_damping_n_m_s,
                       struts, foot)  # type: ignore[arg-type]  # fmt: skip
    model = for_stepping(spec).compile()
    joints = [model.joint(name) for name in (JOINTS[0], ROLL_JOINT, JOINTS[1], *NUTS)]
    qpos_at = np.array([int(j.qposadr[0]) for j in joints])
    dof_at = np.array([int(j.dofadr[0]) for j in joints])
    q0 = np.zeros(model.nq)
    if foot is not None:  # its free joint at the world's origin, upright (w, x, y, z = 1, 0, 0, 0)
        q0[:7] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    q0[qpos_at] = [x0[0], x0[4], x0[1], x0[6], x0[8], x0[10]]
    leg = MujocoLeg(model, q0, dt_s, plant.pushes)
    leg.data.qvel[dof_at] = [x0[2], x0[5], x0[3], x0[7], x0[9], x0[11]]  # (mj_step reads it)
    leg.plant = MujocoHybridPlant(leg.plant, plant.force_per_amp, t,  # type: ignore[assignment]
                                  leg.model.dof_damping, qpos_at, dof_at)  # fmt: skip
    return leg


@kernel(inline="always")
def mujoco_hybrid_step(plant, x, u, t, dt):
    """One step of MuJoCo's hybrid leg with the motor currents u [A] held and the pushes' hip
    force at t: the new state into x (its currents, which follow their commands, unchanged)."""
    mujoco = plant.leg
    mujoco.ctrl[0], mujoco.ctrl[1] = hip_force_at(mujoco.pushes, t)
    transmission, qat, vat = plant.transmission, plant.qpos_at, plant.dof_at
    for i in range(3):  # the Coulomb friction linearized at the step's start, v0
        v0 = mujoco.qvel[vat[3 + i]]
        slope = coulomb_friction_slope(v0, transmission)
        # slope·v at every stage
        plant.damping[vat[3 + i]] = transmission.viscous_n_s_per_m + slope
        held = coulomb_friction_force(v0, transmission) - slope * v0
        mujoco.ctrl[2 + i] = plant.force_per_amp * u[i] - held
    mj_step(mujoco.model, mujoco.data)
    q, v = mujoco.qpos, mujoco.qvel
    x[0], x[1], x[2], x[3] = q[qat[0]], q[qat[2]], v[vat[0]], v[vat[2]]
    x[4], x[5] = q[qat[1]], v[vat[1]]
    for i in range(3):
        x[6 + 2 * i], x[7 + 2 * i] = q[qat[3 + i]], v[vat[3 + i]]
