"""Dynamics of the sagittal 2-DOF leg, (3.9)–(3.28) and (3.81), as compiled kernels.

q = [q1, q2]: q1 ankle pitch (shin angle from the world y-axis, counter-clockwise), q2 knee pitch
(thigh angle from the shin axis). World origin at the ankle, y up. The equation of motion is

    D(q)·q̈ + C(q, q̇)·q̇ + G(q) = B(q)·u + J_Hᵀ(q)·F_d        (3.9), (3.81)

with u = [f1, f2] the actuator forces [N] (f1 the sum of the two ankle actuators, f2 the knee)
and F_d a force [N] on the hip (point H) in world coordinates. Every kernel takes a
``SagittalParameters`` and works on shape-(2,) float arrays, without Python objects, so the
simulator and the controllers call the very same code compiled. Each equation is written once,
as a kernel on scalars returning a tuple (``*_entries``, ``forward_dynamics_scalars``): the hot
loops call those and allocate nothing; the array-returning kernels are built on them.
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.models.actuator_geometry import moment_arm, moment_arm_of


@kernel
def joint_trig(q1, q2):
    """(sin q1, cos q1, sin q2, cos q2, sin φ, cos φ), φ = q1 + q2: every sine and cosine the
    dynamics take, computed once per evaluation and passed to the ``*_of`` kernels below.

    sin φ and cos φ come from the angle-sum identities rather than from a third sine-cosine
    pair: the pairs are the dearest part of an evaluation (the plant evaluates four a step), and
    the identities agree with sin(q1 + q2), cos(q1 + q2) to a few ulp (tested)."""
    s1, c1, s2, c2 = math.sin(q1), math.cos(q1), math.sin(q2), math.cos(q2)
    return s1, c1, s2, c2, s1 * c2 + c1 * s2, c1 * c2 - s1 * s2


@kernel
def _thigh_coupling(s2, c2, p):
    """L1·m2·(l_cm2x·sin q2 + l_cm2y·cos q2) and its q2-derivative h (appear in (3.18)–(3.24))."""
    t = p.thigh
    k = p.shin.length_m * t.mass_kg
    return k * (t.com_x_m * s2 + t.com_y_m * c2), k * (t.com_x_m * c2 - t.com_y_m * s2)


@kernel
def mass_matrix_entries(q2, p):
    """(D11, D12 = D21, D22) of (3.18)–(3.20) [kg·m²]."""
    return mass_matrix_of(math.sin(q2), math.cos(q2), p)


@kernel
def mass_matrix_of(s2, c2, p):
    """``mass_matrix_entries`` from sin q2 and cos q2."""
    shin, thigh = p.shin, p.thigh
    coupling, _ = _thigh_coupling(s2, c2, p)
    d22 = thigh.inertia_kg_m2 + thigh.mass_kg * (thigh.com_x_m**2 + thigh.com_y_m**2)
    d11 = (
        shin.inertia_kg_m2
        + shin.mass_kg * (shin.com_x_m**2 + shin.com_y_m**2)
        + thigh.mass_kg * shin.length_m**2
        + d22
        + 2.0 * coupling
    )
    return d11, d22 + coupling, d22


@kernel
def coriolis_entries(q2, dq1, dq2, p):
    """(C11, C12, C21, C22) by the Christoffel form (3.11), written out as (3.22)–(3.25)."""
    return coriolis_of(math.sin(q2), math.cos(q2), dq1, dq2, p)


@kernel
def coriolis_of(s2, c2, dq1, dq2, p):
    """``coriolis_entries`` from sin q2 and cos q2."""
    _, h = _thigh_coupling(s2, c2, p)
    return h * dq2, h * (dq1 + dq2), -h * dq1, 0.0


@kernel
def gravity_entries(q1, q2, p):
    """(G1, G2) = ∂V/∂q, (3.27)–(3.28) [N·m]."""
    s1, c1, _, _, s12, c12 = joint_trig(q1, q2)
    return gravity_of(s1, c1, s12, c12, p)


@kernel
def gravity_of(s1, c1, s12, c12, p):
    """``gravity_entries`` from the sines and cosines of q1 and φ = q1 + q2."""
    shin, thigh, g = p.shin, p.thigh, p.gravity_m_per_s2
    g2 = thigh.mass_kg * g * (thigh.com_x_m * c12 - thigh.com_y_m * s12)
    g1 = (
        shin.mass_kg * g * shin.com_x_m * c1
        - (thigh.mass_kg * g * shin.length_m + shin.mass_kg * g * shin.com_y_m) * s1
        + g2
    )
    return g1, g2


@kernel
def hip_jacobian_entries(q1, q2, p):
    """(J11, J12, J21, J22) of J_H(q) = ∂(hip position)/∂q, (3.81) [m/rad]."""
    s1, c1, _, _, s12, c12 = joint_trig(q1, q2)
    return hip_jacobian_of(s1, c1, s12, c12, p)


@kernel
def hip_jacobian_of(s1, c1, s12, c12, p):
    """``hip_jacobian_entries`` from the sines and cosines of q1 and φ = q1 + q2."""
    l1, l2 = p.shin.length_m, p.thigh.length_m
    j12 = -l2 * c12
    j22 = -l2 * s12
    return -l1 * c1 + j12, j12, -l1 * s1 + j22, j22


@kernel(inline="always")
def forward_dynamics_from_torques(q1, q2, dq1, dq2, tau1, tau2, fx, fy, p):
    """(q̈1, q̈2) = D⁻¹(τ + J_Hᵀ·F_d − C·q̇ − G), (3.14)–(3.16), (3.81), for joint torques τ [N·m]."""
    return forward_dynamics_of(joint_trig(q1, q2), dq1, dq2, tau1, tau2, fx, fy, p)


@kernel(inline="always")
def forward_dynamics_of(trig, dq1, dq2, tau1, tau2, fx, fy, p):
    """``forward_dynamics_from_torques`` from ``joint_trig``'s sines and cosines."""
    s1, c1, s2, c2, s12, c12 = trig
    c11, c12_, c21, c22 = coriolis_of(s2, c2, dq1, dq2, p)
    g1, g2 = gravity_of(s1, c1, s12, c12, p)
    j11, j12, j21, j22 = hip_jacobian_of(s1, c1, s12, c12, p)
    r1 = tau1 + j11 * fx + j21 * fy - (c11 * dq1 + c12_ * dq2 + g1)
    r2 = tau2 + j12 * fx + j22 * fy - (c21 * dq1 + c22 * dq2 + g2)
    d11, d12, d22 = mass_matrix_of(s2, c2, p)
    det = d11 * d22 - d12 * d12  # Cramer's rule on the symmetric 2×2 D
    return (d22 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det


@kernel(inline="always")
def forward_dynamics_scalars(q1, q2, dq1, dq2, u1, u2, fx, fy, p):
    """(q̈1, q̈2) for actuator forces u [N]: τ = B·u = (f_m,a(q1)·u1, f_m,k(q2)·u2) (3.13)."""
    trig = joint_trig(q1, q2)
    tau1 = moment_arm_of(trig[1], trig[0], p.ankle_actuator) * u1
    tau2 = moment_arm_of(trig[3], trig[2], p.knee_actuator) * u2
    return forward_dynamics_of(trig, dq1, dq2, tau1, tau2, fx, fy, p)


@kernel
def mass_matrix(q, p):
    """D(q), (3.17)–(3.20) [kg·m²], symmetric positive definite."""
    d11, d12, d22 = mass_matrix_entries(q[1], p)
    out = np.empty((2, 2))
    out[0, 0], out[0, 1], out[1, 0], out[1, 1] = d11, d12, d12, d22
    return out


@kernel
def coriolis_matrix(q, dq, p):
    """C(q, q̇) by the Christoffel form (3.11), (3.21)–(3.25) [kg·m²/s]."""
    out = np.empty((2, 2))
    out[0, 0], out[0, 1], out[1, 0], out[1, 1] = coriolis_entries(q[1], dq[0], dq[1], p)
    return out


@kernel
def gravity_vector(q, p):
    """G(q) = ∂V/∂q, (3.26)–(3.28) [N·m]."""
    out = np.empty(2)
    out[0], out[1] = gravity_entries(q[0], q[1], p)
    return out


@kernel
def input_matrix(q, p):
    """B(q) = diag(f_m,a(q1), f_m,k(q2)), (3.13) [m]: joint torques per actuator force."""
    out = np.zeros((2, 2))
    out[0, 0] = moment_arm(q[0], p.ankle_actuator)
    out[1, 1] = moment_arm(q[1], p.knee_actuator)
    return out


@kernel
def hip_position(q, p):
    """Position of the hip H in the world frame [m] (Appendix A, p2)."""
    out = np.empty(2)
    out[0], out[1] = hip_position_entries(q[0], q[1], p)
    return out


@kernel
def hip_position_entries(q1, q2, p):
    """(x, y) of the hip H in the world frame [m] (Appendix A, p2), on scalars."""
    l1, l2 = p.shin.length_m, p.thigh.length_m
    return -l1 * math.sin(q1) - l2 * math.sin(q1 + q2), l1 * math.cos(q1) + l2 * math.cos(q1 + q2)


@kernel
def hip_jacobian(q, p):
    """J_H(q) = ∂(hip position)/∂q, (3.81) [m/rad], shape (2, 2)."""
    out = np.empty((2, 2))
    out[0, 0], out[0, 1], out[1, 0], out[1, 1] = hip_jacobian_entries(q[0], q[1], p)
    return out


@kernel
def kinetic_energy(q, dq, p):
    """K = ½·q̇ᵀ·D(q)·q̇, (3.10) [J]."""
    d11, d12, d22 = mass_matrix_entries(q[1], p)
    return 0.5 * (d11 * dq[0] ** 2 + 2.0 * d12 * dq[0] * dq[1] + d22 * dq[1] ** 2)


@kernel
def potential_energy(q, p):
    """V = g·(m1·y_cm1 + m2·y_cm2) [J], zero at the ankle height (Appendix A)."""
    shin, thigh = p.shin, p.thigh
    phi = q[0] + q[1]
    y1 = shin.com_x_m * math.sin(q[0]) + shin.com_y_m * math.cos(q[0])
    y2 = (
        shin.length_m * math.cos(q[0])
        + thigh.com_x_m * math.sin(phi)
        + thigh.com_y_m * math.cos(phi)
    )
    return p.gravity_m_per_s2 * (shin.mass_kg * y1 + thigh.mass_kg * y2)


@kernel
def joint_torques_from_hip_force(q, hip_force, p):
    """J_Hᵀ(q)·F_d, (3.81) [N·m]: the joint torques of a force on the hip [N, world frame]."""
    j11, j12, j21, j22 = hip_jacobian_entries(q[0], q[1], p)
    out = np.empty(2)
    out[0] = j11 * hip_force[0] + j21 * hip_force[1]
    out[1] = j12 * hip_force[0] + j22 * hip_force[1]
    return out


@kernel
def forward_dynamics(q, dq, u, hip_force, p):
    """q̈ = D⁻¹(B·u + J_Hᵀ·F_d − C·q̇ − G), (3.14)–(3.16) with (3.81) [rad/s²].

    Args:
        q, dq: Joint angles [rad] and velocities [rad/s], shape (2,).
        u: Actuator forces [N]: f1 ankle (sum of both), f2 knee; shape (2,).
        hip_force: Force on the hip in world coordinates [N], shape (2,) (zeros for none).
        p: ``SagittalParameters``.
    """
    out = np.empty(2)
    out[0], out[1] = forward_dynamics_scalars(
        q[0], q[1], dq[0], dq[1], u[0], u[1], hip_force[0], hip_force[1], p
    )
    return out
