"""3-D kinematics of the two-actuator ankle, Appendix B, (B.1)–(B.8).

Frame of Appendix B, origin at the ankle joint: x along the pitch axis (lateral), y along the roll
axis, z up. It is the sagittal frame of chapter 3 with x_sagittal = −y and y_sagittal = z, which
makes OB = R_x(−q_AP)·OB₀ turn the shin forward by q_AP exactly as R(q1) does in (3.2); hence
q_AP = q1. Actuator i runs from A_i on the foot (fixed) to B_i on the shin (rotating):

    OB_i = R_x(−q_AP)·R_y(q_AR)·OB_i,0     (B.1)–(B.2)
    A_iB_i = OB_i − OA_i                   (B.3)–(B.4)
    F_Ai = f_i·A_iB_i/‖A_iB_i‖              (B.5)–(B.6)

The sagittal coordinates of A_i and B_i,0 are the ankle column of Table 3.1; actuator 1 sits at
+offset on the x axis, actuator 2 at −offset (``AnkleLateralOffsets``, assumed). With equal
shin and foot offsets the actuators lie in parallel sagittal planes at zero roll, so each one's
pitch moment arm is f_m,a(q1) of (3.8).
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.compiled import kernel


@kernel
def _rotation_x(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


@kernel
def _rotation_y(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@kernel
def _rotation_x_derivative(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[0.0, 0.0, 0.0], [0.0, -s, -c], [0.0, c, -s]])


@kernel
def _rotation_y_derivative(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[-s, 0.0, c], [0.0, 0.0, 0.0], [-c, 0.0, -s]])


@kernel
def ankle_attachment_points(geometry, offsets):
    """OB_i,0 (shin, at q = 0) and OA_i (foot), each shape (2, 3) [m]; row i is actuator i+1."""
    shin = np.empty((2, 3))
    foot = np.empty((2, 3))
    for i, side in enumerate((1.0, -1.0)):
        shin[i, 0] = side * offsets.shin_m
        shin[i, 1] = -geometry.x1_m
        shin[i, 2] = geometry.y1_m
        foot[i, 0] = side * offsets.foot_m
        foot[i, 1] = -geometry.x2_m
        foot[i, 2] = geometry.y2_m
    return shin, foot


@kernel
def ankle_actuator_vectors(q_pitch, q_roll, geometry, offsets):
    """OB_i (B.1)–(B.2) and A_iB_i (B.3)–(B.4), each shape (2, 3) [m]."""
    shin0, foot = ankle_attachment_points(geometry, offsets)
    rotation = _rotation_x(-q_pitch) @ _rotation_y(q_roll)
    ob = np.empty((2, 3))
    for i in range(2):
        ob[i] = rotation @ shin0[i]
    return ob, ob - foot


@kernel
def ankle_actuator_lengths(q_pitch, q_roll, geometry, offsets):
    """‖A_iB_i‖ of the two actuators [m], shape (2,)."""
    _, ab = ankle_actuator_vectors(q_pitch, q_roll, geometry, offsets)
    return np.sqrt(np.sum(ab * ab, axis=1))


@kernel
def ankle_joint_axes(q_pitch):
    """Unit axes of q_AP and q_AR [-], shape (2, 3): −x, and the pitched roll axis R_x(−q_AP)·y."""
    axes = np.zeros((2, 3))
    axes[0, 0] = -1.0
    axes[1] = _rotation_x(-q_pitch) @ np.array([0.0, 1.0, 0.0])
    return axes


@kernel
def ankle_torques_cross_product(q_pitch, q_roll, forces, geometry, offsets):
    """[pitch, roll] torque of each actuator by τ_i = OB_i × F_Ai (B.7), projected on the axes.

    Args:
        q_pitch, q_roll: q_AP, q_AR [rad].
        forces: f_1, f_2 [N], shape (2,), positive pushing (extending).

    Returns:
        Shape (2, 2) [N·m]: row i = actuator i+1, columns (pitch, roll).
    """
    ob, ab = ankle_actuator_vectors(q_pitch, q_roll, geometry, offsets)
    axes = ankle_joint_axes(q_pitch)
    out = np.empty((2, 2))
    for i in range(2):
        force = forces[i] * ab[i] / math.sqrt(np.sum(ab[i] * ab[i]))
        torque = np.cross(ob[i], force)
        out[i, 0] = np.dot(torque, axes[0])
        out[i, 1] = np.dot(torque, axes[1])
    return out


@kernel
def ankle_actuator_jacobians(q_pitch, q_roll, geometry, offsets):
    """J_i(q) = ∂A_iB_i/∂[q_AP, q_AR] (B.8), shape (2, 3, 2) [m/rad]."""
    shin0, _ = ankle_attachment_points(geometry, offsets)
    d_pitch = -_rotation_x_derivative(-q_pitch) @ _rotation_y(q_roll)
    d_roll = _rotation_x(-q_pitch) @ _rotation_y_derivative(q_roll)
    out = np.empty((2, 3, 2))
    for i in range(2):
        out[i, :, 0] = d_pitch @ shin0[i]
        out[i, :, 1] = d_roll @ shin0[i]
    return out


@kernel
def ankle_torques_jacobian(q_pitch, q_roll, forces, geometry, offsets):
    """[pitch, roll] torque of each actuator by τ_Ai = J_iᵀ·F_Ai (B.8), shape (2, 2) [N·m]."""
    _, ab = ankle_actuator_vectors(q_pitch, q_roll, geometry, offsets)
    jac = ankle_actuator_jacobians(q_pitch, q_roll, geometry, offsets)
    out = np.empty((2, 2))
    for i in range(2):
        force = forces[i] * ab[i] / math.sqrt(np.sum(ab[i] * ab[i]))
        out[i] = jac[i].T @ force
    return out


@kernel
def ankle_actuator_terms(i, q_pitch, q_roll, geometry, offsets):
    """(‖A_iB_i‖, ∂‖A_iB_i‖/∂q_AP, ∂‖A_iB_i‖/∂q_AR) of actuator i (0 or 1), on scalars.

    The partial derivatives are J_iᵀ·(A_iB_i/‖A_iB_i‖) of (B.8): the pitch and roll torques per
    newton of actuator i, and with q̇ the actuator's extension rate. The same (B.1)–(B.4) as
    the array kernels above, without allocation, for the simulator's hot loop.
    """
    side = 1.0 if i == 0 else -1.0
    bx, by, bz = side * offsets.shin_m, -geometry.x1_m, geometry.y1_m  # OB_i,0
    ax, ay, az = side * offsets.foot_m, -geometry.x2_m, geometry.y2_m  # OA_i
    cr, sr = math.cos(q_roll), math.sin(q_roll)
    cp, sp = math.cos(-q_pitch), math.sin(-q_pitch)
    # w = R_y(q_AR)·OB_i,0 and its q_AR-derivative
    wx, wy, wz = cr * bx + sr * bz, by, -sr * bx + cr * bz
    dwx, dwz = -sr * bx + cr * bz, -cr * bx - sr * bz
    # OB_i = R_x(−q_AP)·w; ∂/∂q_AP = −R_x'(−q_AP)·w; ∂/∂q_AR = R_x(−q_AP)·∂w/∂q_AR
    ox, oy, oz = wx, cp * wy - sp * wz, sp * wy + cp * wz
    px, py, pz = 0.0, sp * wy + cp * wz, -(cp * wy - sp * wz)
    rx, ry, rz = dwx, -sp * dwz, cp * dwz
    lx, ly, lz = ox - ax, oy - ay, oz - az
    length = math.sqrt(lx * lx + ly * ly + lz * lz)
    pitch = (lx * px + ly * py + lz * pz) / length
    roll = (lx * rx + ly * ry + lz * rz) / length
    return length, pitch, roll


@kernel
def ankle_force_to_torque_matrix(q_pitch, q_roll, geometry, offsets):
    """M(q) with [τ_pitch, τ_roll] = M·[f_1, f_2], in m: column i: actuator i at unit force."""
    unit = ankle_torques_jacobian(q_pitch, q_roll, np.ones(2), geometry, offsets)
    return unit.T.copy()
