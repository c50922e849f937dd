"""The force-control setups of 4.4 as plants: the test stand and the inverted leg.

* Test stand (4.4.1): the actuator's rod end is fixed to a stiff mount; the load-cell force is the
  compliance's k·s + c·ṡ (a preload is an initial nut offset).
* Inverted leg (4.4.2): shin clamped, the leg upside down, the knee actuator driving the hanging
  thigh, an open-loop stable pendulum: J·q̈ = f_m(q)·F + (gravity torque with g reversed) − d·q̇,
  the compliance stretched by the nut's travel less the actuator's length change since q0.

Lab effects (``scenarios.lab_realism``; off by default): play (backlash) in the knee's load
path, and the clamp: the shin, clamped to a gantry, turns by φ about the knee axis against the
clamp's stiffness k_c and damping c_c, J_c·φ̈ = −(τ − d·q̇) − k_c·φ − c_c·φ̇, while the thigh's
absolute angle is φ + q, J·(q̈ + φ̈) = τ + (gravity torque at φ + q) − d·q̇ (the reaction is a
torque between shin and thigh; the clamp's translation is not modelled).

State x = [s, ṡ, q, q̇, i, φ, φ̇] (nut position, its rate, knee angle, rate, drive current, the
clamp's rotation, its rate); actuation u = [the current command, signed and limited], in A.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.models.actuator_geometry import actuator_length, moment_arm
from adaptleg.models.knee_model import knee_gravity_torque
from adaptleg.models.parameters import ActuatorGeometry, KneeModelParameters
from adaptleg.simulation.actuator_parameters import MotorDrive, Transmission
from adaptleg.simulation.linear_actuator import (
    compliance_force,
    compliance_force_with_play,
    joint_friction_torque,
    nut_acceleration,
)
from adaptleg.simulation.rk4 import register_plant


class ForceRig(NamedTuple):
    """A setup: the actuator, and what its rod end is attached to.

    Attributes:
        fixed_output: True for the test stand, False for the inverted leg.
        motor, transmission: Actuator parameters; force_per_amp [N/A], mass_kg: reflected m_r.
        thigh: ``KneeModelParameters`` of the hanging thigh (payload included).
        gravity_m_per_s2: Gravity in the leg's frame (negative: the leg is upside down).
        geometry: Knee ``ActuatorGeometry``; joint_damping_n_m_s: viscous knee damping.
        rod_length_0_m: ‖l_A(q0)‖, the length at which the compliance is relaxed.
        knee_play_m: Backlash in the knee's load path, along the actuator [m] (0: none).
        clamp_stiffness_n_m_per_rad: k_c of the shin's clamp (0: rigid, φ stays 0).
        clamp_damping_n_m_s_per_rad, clamp_inertia_kg_m2: c_c and J_c (shin, clamp, gantry).
        knee_friction_n_m, knee_friction_velocity_rad_per_s: The knee joint's Coulomb friction
            and its smoothing velocity (``linear_actuator.joint_friction_torque``; 0: none).
    """

    fixed_output: bool
    motor: MotorDrive
    transmission: Transmission
    force_per_amp: float
    mass_kg: float
    thigh: KneeModelParameters
    gravity_m_per_s2: float
    geometry: ActuatorGeometry
    joint_damping_n_m_s: float
    rod_length_0_m: float
    knee_play_m: float = 0.0
    clamp_stiffness_n_m_per_rad: float = 0.0
    clamp_damping_n_m_s_per_rad: float = 0.0
    clamp_inertia_kg_m2: float = 1.0
    knee_friction_n_m: float = 0.0
    knee_friction_velocity_rad_per_s: float = 1e-3

    STATE_SIZE = 7


@kernel
def load_force(x, rig):
    """The load-cell force F [N] of plant state x."""
    if rig.fixed_output:
        return compliance_force(x[0], x[1], rig.transmission)
    stretch = x[0] - (actuator_length(x[2], rig.geometry) - rig.rod_length_0_m)
    rate = x[1] - moment_arm(x[2], rig.geometry) * x[3]
    return compliance_force_with_play(stretch, rate, rig.transmission, rig.knee_play_m)


@kernel(inline="always")
def rig_derivative(rig, x, u, t):
    """ẋ of the setup for a held current command u[0], in A (already signed and limited)."""
    current_command = u[0]
    bandwidth = rig.motor.current_bandwidth_hz
    current = x[4] if bandwidth > 0.0 else current_command
    force = load_force(x, rig)
    nut = nut_acceleration(current, x[1], force, rig.force_per_amp, rig.mass_kg, rig.transmission)
    dq, ddq, di, ddphi = 0.0, 0.0, 0.0, 0.0
    if not rig.fixed_output:
        actuator = moment_arm(x[2], rig.geometry) * force
        if rig.knee_friction_n_m > 0.0:  # between shin and thigh, as the actuator
            actuator -= joint_friction_torque(x[3], rig.knee_friction_n_m,
                                              rig.knee_friction_velocity_rad_per_s)  # fmt: skip
        torque = actuator + knee_gravity_torque(x[2] + x[5], rig.thigh, rig.gravity_m_per_s2)
        dq = x[3]
        # the thigh's absolute acceleration (the knee's when the clamp is rigid)
        ddq = (torque - rig.joint_damping_n_m_s * x[3]) / rig.thigh.inertia_kg_m2
        if rig.clamp_stiffness_n_m_per_rad > 0.0:
            reaction = -(actuator - rig.joint_damping_n_m_s * x[3])  # on the shin
            clamp = rig.clamp_stiffness_n_m_per_rad * x[5] + rig.clamp_damping_n_m_s_per_rad * x[6]
            ddphi = (reaction - clamp) / rig.clamp_inertia_kg_m2
            ddq -= ddphi  # the knee angle is the thigh's angle less the shin's
    if bandwidth > 0.0:
        di = (current_command - x[4]) * 2.0 * np.pi * bandwidth
    return (x[1], nut, dq, ddq, di, x[6], ddphi)


# One RK4 step of this plant, for the loops that integrate it alone (``rk4.register_plant``).
rig_step = register_plant(ForceRig, rig_derivative)
