"""The knee model of section 5.1: the thigh as one rigid body on a moving knee, (5.1)–(5.7).

φ = q1 + q2 is the thigh's angle from the world y-axis, K the knee, r_com = R(φ)·[l_cm2x, l_cm2y]
the vector from the knee to the thigh's centre of mass, P = m·v its linear momentum. The equation
of motion (5.7) is

    J·α = f_m(q2)·F_A − F_g·l_cm2x·cos φ + F_g·l_cm2y·sin φ − (v_K × P)

with J the inertia about the knee. When the shin does not move (v_K = 0) it is the fixed-shin
model of 5.3, identical to the knee row of the sagittal model with q1 held.

Note: (5.7) takes L̇_K = J·α, which holds only for a knee at rest. For a moving knee the exact
balance about K is J·α = τ_K − m·(r_com × a_K), with a_K the knee's acceleration; it is given
here too (``knee_angular_acceleration_exact``) so the thesis's approximation can be measured.
"""

from __future__ import annotations

import math

from adaptleg.compiled import kernel
from adaptleg.models.actuator_geometry import moment_arm
from adaptleg.models.parameters import KneeModelParameters, LinkParameters


@kernel
def cross_2d(a0, a1, b0, b1):
    """z-component of the planar cross product a × b."""
    return a0 * b1 - a1 * b0


@kernel
def thigh_com_offset(phi, p):
    """r_com = R(φ)·[l_cm2x, l_cm2y], knee → thigh centre of mass in the world frame [m]."""
    c = math.cos(phi)
    s = math.sin(phi)
    return c * p.com_x_m - s * p.com_y_m, s * p.com_x_m + c * p.com_y_m


@kernel
def knee_gravity_torque(phi, p, gravity_m_per_s2):
    """Gravity's torque about the knee, −F_g·l_cm2x·cos φ + F_g·l_cm2y·sin φ of (5.5) [N·m]."""
    weight = p.mass_kg * gravity_m_per_s2
    return -weight * p.com_x_m * math.cos(phi) + weight * p.com_y_m * math.sin(phi)


@kernel
def knee_velocity_cross_momentum(phi, dphi, knee_velocity, p):
    """v_K × P of (5.6)–(5.7) [N·m], with P = m·(v_K + ω × r_com) (5.1), (5.3)."""
    rx, ry = thigh_com_offset(phi, p)
    vx = knee_velocity[0] - dphi * ry
    vy = knee_velocity[1] + dphi * rx
    return p.mass_kg * cross_2d(knee_velocity[0], knee_velocity[1], vx, vy)


@kernel
def knee_angular_acceleration(
    phi, dphi, q2, actuator_force, knee_velocity, p, geometry, gravity_m_per_s2
):
    """α of (5.7) [rad/s²]: the thigh's angular acceleration on a knee moving at v_K.

    Args:
        phi, dphi: Thigh angle φ = q1 + q2 [rad] and rate [rad/s].
        q2: Knee angle [rad], for the moment arm f_m(q2) (3.8).
        actuator_force: Knee actuator force F_A [N].
        knee_velocity: v_K in the world frame [m/s], shape (2,) (zeros: fixed shin, 5.3).
        p: ``KneeModelParameters``; geometry: the knee ``ActuatorGeometry``.
        gravity_m_per_s2: g.
    """
    alpha = fixed_knee_angular_acceleration(phi, q2, actuator_force, p, geometry, gravity_m_per_s2)
    return alpha - knee_velocity_cross_momentum(phi, dphi, knee_velocity, p) / p.inertia_kg_m2


@kernel
def fixed_knee_angular_acceleration(phi, q2, actuator_force, p, geometry, gravity_m_per_s2):
    """α of (5.7) with the knee at rest (v_K = 0, the simulation of 5.3) [rad/s²]:
    J·α = f_m(q2)·F_A − F_g·l_cm2x·cos φ + F_g·l_cm2y·sin φ."""
    torque = moment_arm(q2, geometry) * actuator_force + knee_gravity_torque(
        phi, p, gravity_m_per_s2
    )
    return torque / p.inertia_kg_m2


@kernel
def knee_angular_acceleration_exact(
    phi, q2, actuator_force, knee_acceleration, p, geometry, gravity_m_per_s2
):
    """α from the exact balance about a moving knee, J·α = τ_K − m·(r_com × a_K) [rad/s²].

    Not in the thesis: the reference against which the −(v_K × P) term of (5.7) is judged.
    """
    rx, ry = thigh_com_offset(phi, p)
    torque = moment_arm(q2, geometry) * actuator_force + knee_gravity_torque(
        phi, p, gravity_m_per_s2
    )
    torque -= p.mass_kg * cross_2d(rx, ry, knee_acceleration[0], knee_acceleration[1])
    return torque / p.inertia_kg_m2


def knee_model_of_thigh(thigh: LinkParameters) -> KneeModelParameters:
    """The knee model (5.7) of a thigh link (payload already folded in): J about the knee."""
    about_knee = thigh.inertia_kg_m2 + thigh.mass_kg * (thigh.com_x_m**2 + thigh.com_y_m**2)
    return KneeModelParameters(about_knee, thigh.com_x_m, thigh.com_y_m, thigh.mass_kg)
