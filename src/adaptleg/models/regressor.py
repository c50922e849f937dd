"""Reparameterization of the sagittal dynamics as W·θ*, (3.38)–(3.55).

    W(q, q̇, q_rv, q̇_rv)·θ* = D(q)·q̇_rv + C(q, q̇)·q_rv + G(q)       (3.38)

W = [W_Drv (3.43) | W_Crv (3.49) | W_G (3.52)] ∈ R^{2×10} holds known functions of the state and
θ* = [θ*_Drv (3.44); θ*_Crv (3.50); θ*_G (3.53)] ∈ R^10 the constant unknowns. The gravity block
follows docs/design.md E1 (Appendix A): column 2 of W_G is −sin q1 and
θ*_G,2 = m2·g·L1 + m1·g·l_cm1y, as (3.27) requires; (3.52)–(3.53) as printed have the sign wrong.

The 10 entries are linearly dependent (docs/design.md E3): θ_C = (θ_D,2, θ_D,3)/2,
θ_G,3 = (g/L1)·θ_C,2 and θ_G,4 = (g/L1)·θ_C,1, so only 6 base parameters are identifiable. The
thesis's 10-parameter form is kept here because the thesis's adaptive law (3.67) uses it.
"""

from __future__ import annotations

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.models.sagittal_dynamics import joint_trig

THETA_SIZE = 10

# (symbol, meaning, unit) of each entry of θ*, in the order of (3.55).
THETA_LABELS: tuple[tuple[str, str, str], ...] = (
    ("theta_D1", "J1 + J2 + m1·|l_cm1|² + m2·(L1² + |l_cm2|²)", "kg·m²"),
    ("theta_D2", "2·L1·l_cm2x·m2", "kg·m²"),
    ("theta_D3", "2·L1·l_cm2y·m2", "kg·m²"),
    ("theta_D4", "J2 + m2·|l_cm2|²", "kg·m²"),
    ("theta_C1", "L1·l_cm2x·m2", "kg·m²"),
    ("theta_C2", "L1·l_cm2y·m2", "kg·m²"),
    ("theta_G1", "m1·g·l_cm1x", "N·m"),
    ("theta_G2", "m2·g·L1 + m1·g·l_cm1y  (erratum 1)", "N·m"),
    ("theta_G3", "m2·g·l_cm2y", "N·m"),
    ("theta_G4", "m2·g·l_cm2x", "N·m"),
)


@kernel
def regressor_into(out, q, dq, qrv, dqrv):
    """Fill ``out`` (2×10) with W(q, q̇, q_rv, q̇_rv) of (3.54); no allocation, for hot loops.

    Args:
        out: Array of shape (2, 10), overwritten.
        q, dq: Joint angles [rad] and velocities [rad/s], shape (2,).
        qrv, dqrv: Velocity reference q_rv (3.36) [rad/s] and its derivative [rad/s²], shape (2,).
    """
    regressor_of_into(out, joint_trig(q[0], q[1]), dq, qrv, dqrv)


@kernel(inline="always")
def regressor_of_into(out, trig, dq, qrv, dqrv):
    """``regressor_into`` from ``sagittal_dynamics.joint_trig``'s sines and cosines of q: a
    controller that needs them for B(q) too computes them once."""
    s1, c1, s2, c2, s12, c12 = trig
    half = dqrv[0] + 0.5 * dqrv[1]
    # W_Drv, (3.43)
    out[0, 0] = dqrv[0]
    out[0, 1] = s2 * half
    out[0, 2] = c2 * half
    out[0, 3] = dqrv[1]
    out[1, 0] = 0.0
    out[1, 1] = 0.5 * dqrv[0] * s2
    out[1, 2] = 0.5 * dqrv[0] * c2
    out[1, 3] = dqrv[0] + dqrv[1]
    # W_Crv, (3.49)
    mix = qrv[0] * dq[1] + qrv[1] * (dq[0] + dq[1])
    out[0, 4] = c2 * mix
    out[0, 5] = -s2 * mix
    out[1, 4] = -dq[0] * qrv[0] * c2
    out[1, 5] = dq[0] * qrv[0] * s2
    # W_G, (3.52) with erratum 1 (column 2 is -sin q1)
    out[0, 6] = c1
    out[0, 7] = -s1
    out[0, 8] = -s12
    out[0, 9] = c12
    out[1, 6] = 0.0
    out[1, 7] = 0.0
    out[1, 8] = -s12
    out[1, 9] = c12


@kernel(inline="always")
def inertia_of_theta(s2, c2, theta_d1, theta_d2, theta_d3, theta_d4):
    """(D11, D12 = D21, D22) [kg·m²] that W_Drv (3.43) applies for θ's inertia entries (any θ,
    not only θ*): D11 = θ_D1 + θ_D2·sin q2 + θ_D3·cos q2, D12 = θ_D4 + (θ_D2·sin q2 +
    θ_D3·cos q2)/2, D22 = θ_D4, so that W_Drv·θ_D = D·q̇_rv. The mass matrix an estimate
    stands for (a law that divides by M̂)."""
    coupling = theta_d2 * s2 + theta_d3 * c2
    return theta_d1 + coupling, theta_d4 + 0.5 * coupling, theta_d4


@kernel
def diagonal_inertia_regressor_into(out, q, dq, qrv, dqrv):
    """W of (3.54) for a model whose mass matrix is diag(D11, D22) (chapter 6, after Horowitz
    and Tomizuka): the same θ, with the off-diagonal D12 = θ_D4 + (θ_D2·sin q2 + θ_D3·cos q2)/2
    dropped from W_Drv (3.43), so D11·q̇_rv1 = (θ_D1 + θ_D2·sin q2 + θ_D3·cos q2)·q̇_rv1 and
    D22·q̇_rv2 = θ_D4·q̇_rv2. A simplification, not an identity: W·θ* ≠ D·q̇_rv + C·q_rv + G.
    """
    diagonal_inertia_regressor_of_into(out, joint_trig(q[0], q[1]), dq, qrv, dqrv)


@kernel(inline="always")
def diagonal_inertia_regressor_of_into(out, trig, dq, qrv, dqrv):
    """``diagonal_inertia_regressor_into`` from ``joint_trig``'s sines and cosines of q."""
    regressor_of_into(out, trig, dq, qrv, dqrv)
    out[0, 1] = trig[2] * dqrv[0]
    out[0, 2] = trig[3] * dqrv[0]
    out[0, 3] = 0.0
    out[1, 1] = 0.0
    out[1, 2] = 0.0
    out[1, 3] = dqrv[1]


@kernel
def regressor(q, dq, qrv, dqrv):
    """W(q, q̇, q_rv, q̇_rv) ∈ R^{2×10} of (3.54) (allocating form of ``regressor_into``)."""
    out = np.empty((2, THETA_SIZE))
    regressor_into(out, q, dq, qrv, dqrv)
    return out


@kernel
def theta_star(p):
    """θ* ∈ R^10 of (3.55) from the true parameters (``SagittalParameters``), erratum 1 applied."""
    shin, thigh, g = p.shin, p.thigh, p.gravity_m_per_s2
    l1, m1, m2 = shin.length_m, shin.mass_kg, thigh.mass_kg
    thigh_about_knee = thigh.inertia_kg_m2 + m2 * (thigh.com_x_m**2 + thigh.com_y_m**2)
    out = np.empty(THETA_SIZE)
    out[0] = (
        shin.inertia_kg_m2
        + m1 * (shin.com_x_m**2 + shin.com_y_m**2)
        + m2 * l1**2
        + thigh_about_knee
    )
    out[1] = 2.0 * l1 * thigh.com_x_m * m2
    out[2] = 2.0 * l1 * thigh.com_y_m * m2
    out[3] = thigh_about_knee
    out[4] = l1 * thigh.com_x_m * m2
    out[5] = l1 * thigh.com_y_m * m2
    out[6] = m1 * g * shin.com_x_m
    out[7] = m2 * g * l1 + m1 * g * shin.com_y_m
    out[8] = m2 * g * thigh.com_y_m
    out[9] = m2 * g * thigh.com_x_m
    return out
