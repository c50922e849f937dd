"""The plant of the hardware experiments (Fig. 5.9): the leg, its ankle roll, three actuators.

The sagittal 2-DOF leg *with* its shin dynamics (3.9) and the payload at the hip, a decoupled
ankle-roll rotation (J_roll·q̈_r = τ_r + k_g·sin q_r − d·q̇_r, an inverted pendulum sideways), and
three actuators, each the ``linear_actuator`` model (nut, friction, series compliance): the
knee's, whose length follows q2 (3.4), and the two ankle actuators, whose lengths and torques
follow the 3-D ankle of Appendix B ((B.1)–(B.8): the sum of their forces drives pitch, the
difference roll). Hip pushes enter through J_Hᵀ·F_d (3.81).

State x = [q1, q2, q̇1, q̇2, roll, roll rate, then (nut position, rate) of the knee, ankle 1 and
ankle 2 actuators, then their three motor currents] (SI); actuation u = the three drives' current
commands [A] (signed and limited). The currents follow their commands at once (they stay at x(0))
unless a drive has a current-loop bandwidth (the lab's ``drive_bandwidth``): then each is the
first-order lag di/dt = (i_cmd − i)·2π·f_bw of ``linear_actuator``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.models.actuator_geometry import length_and_moment_arm
from adaptleg.models.ankle_3d import ankle_actuator_terms
from adaptleg.models.parameters import AnkleLateralOffsets, SagittalParameters
from adaptleg.models.sagittal_dynamics import forward_dynamics_from_torques
from adaptleg.simulation.actuator_parameters import MotorDrive, Transmission
from adaptleg.simulation.linear_actuator import (
    compliance_force,
    compliance_force_with_play,
    joint_friction_torque,
    nut_acceleration,
)
from adaptleg.simulation.pushes import hip_force_at
from adaptleg.simulation.rk4 import register_plant


class HybridPlant(NamedTuple):
    """Everything the hybrid plant needs (SI)."""

    leg: SagittalParameters  # payload included
    ankle_offsets: AnkleLateralOffsets
    knee_motor: MotorDrive
    ankle_motor: MotorDrive
    transmission: Transmission
    force_per_amp: float
    nut_mass_kg: float
    roll_inertia_kg_m2: float
    roll_gravity_n_m: float  # k_g of the roll pendulum
    roll_damping_n_m_s: float
    knee_rod_length_0_m: float
    ankle_rod_length_0_m: np.ndarray  # (2,)
    pushes: np.ndarray  # rows (start [s], duration [s], F_x, F_y [N]) of the hip pushes
    knee_play_m: float = 0.0  # backlash in the knee's load path along its actuator (a lab effect)
    knee_friction_n_m: float = 0.0  # the knee joint's Coulomb friction (a lab effect)
    knee_friction_velocity_rad_per_s: float = 1e-3  # its smoothing velocity

    STATE_SIZE = 15


@kernel(inline="always")
def actuator_forces_and_torques(x, plant):
    """Load-cell forces (knee, ankle 1, ankle 2) [N], and the ankle's (pitch, roll) and the knee's
    torques [N·m]."""
    length, arm = length_and_moment_arm(x[1], plant.leg.knee_actuator)
    stretch = x[6] - (length - plant.knee_rod_length_0_m)
    knee = compliance_force_with_play(stretch, x[7] - arm * x[3], plant.transmission,
                                      plant.knee_play_m)  # fmt: skip
    f1, pitch1, roll1 = _ankle_actuator(0, x, plant)
    f2, pitch2, roll2 = _ankle_actuator(1, x, plant)
    # (B.8): τ = J_iᵀ·F_i summed over both actuators; (3.8) at the knee.
    return knee, f1, f2, pitch1 * f1 + pitch2 * f2, roll1 * f1 + roll2 * f2, arm * knee


@kernel(inline="always")
def _ankle_actuator(i, x, plant):
    """(load-cell force [N], pitch and roll torque per newton [m]) of ankle actuator i."""
    length, arm_pitch, arm_roll = ankle_actuator_terms(
        i, x[0], x[4], plant.leg.ankle_actuator, plant.ankle_offsets
    )
    stretch = x[8 + 2 * i] - (length - plant.ankle_rod_length_0_m[i])
    rate = x[9 + 2 * i] - (arm_pitch * x[2] + arm_roll * x[5])  # the actuator's extension rate
    return compliance_force(stretch, rate, plant.transmission), arm_pitch, arm_roll


@kernel(inline="always")
def hybrid_derivative(plant, x, u, t):
    """ẋ for held motor currents u = (knee, ankle 1, ankle 2) [A], the pushes' hip force at t."""
    fx, fy = hip_force_at(plant.pushes, t)
    knee, ankle1, ankle2, pitch, roll, knee_torque = actuator_forces_and_torques(x, plant)
    if plant.knee_friction_n_m > 0.0:
        knee_torque -= joint_friction_torque(x[3], plant.knee_friction_n_m,
                                             plant.knee_friction_velocity_rad_per_s)  # fmt: skip
    ddq1, ddq2 = forward_dynamics_from_torques(
        x[0], x[1], x[2], x[3], pitch, knee_torque, fx, fy, plant.leg
    )
    ddroll = (roll + plant.roll_gravity_n_m * np.sin(x[4]) - plant.roll_damping_n_m_s * x[5]) / (
        plant.roll_inertia_kg_m2
    )
    a = plant.force_per_amp, plant.nut_mass_kg, plant.transmission
    i0, di0 = _drive(plant.knee_motor, u[0], x[12])
    i1, di1 = _drive(plant.ankle_motor, u[1], x[13])
    i2, di2 = _drive(plant.ankle_motor, u[2], x[14])
    return (
        x[2], x[3], ddq1, ddq2, x[5], ddroll,
        x[7], nut_acceleration(i0, x[7], knee, a[0], a[1], a[2]),
        x[9], nut_acceleration(i1, x[9], ankle1, a[0], a[1], a[2]),
        x[11], nut_acceleration(i2, x[11], ankle2, a[0], a[1], a[2]),
        di0, di1, di2,
    )  # fmt: skip


@kernel(inline="always")
def _drive(motor, command_a, current_a):
    """(the motor's current [A], its rate [A/s]): the command itself without a current-loop
    bandwidth, else the lagging state and its first-order rate."""
    bandwidth = motor.current_bandwidth_hz
    if bandwidth > 0.0:
        return current_a, (command_a - current_a) * 2.0 * np.pi * bandwidth
    return command_a, 0.0


# One RK4 step of this plant, for the loops that integrate it alone (``rk4.register_plant``).
hybrid_step = register_plant(HybridPlant, hybrid_derivative)
