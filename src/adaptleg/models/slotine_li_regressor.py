"""The Slotine–Li regressor of any tree, from Pinocchio's joint-torque regressor R(q, v, a):

    Y(q, q̇, q̇_r, q̈_r)·π = M(q)·q̈_r + C(q, q̇)·q̇_r + g(q)          (3.38), generalized

with C the Christoffel-consistent Coriolis matrix (Ṁ − 2C skew), the form the adaptive law
(3.65) needs. R(q, v, 0)·π = C(q, v)·v + g(q) is quadratic in v, so with B the symmetric bilinear
form of the Christoffel symbols, R(q, q̇ + q̇_r, 0) − R(q, q̇ − q̇_r, 0) = 4·B(q̇, q̇_r)·π =
4·C(q, q̇)·q̇_r·π, and R(q, 0, q̈_r) = M(q)·q̈_r + g(q):

    Y = R(q, 0, q̈_r) + [R(q, q̇ + q̇_r, 0) − R(q, q̇ − q̇_r, 0)] / 4.

Pinocchio's regressor has no rotor inertia and no friction: ``extended_regressor`` appends per
joint a reflected rotor inertia column (q̈_r,i), a viscous column (q̇_r,i) and a Coulomb column
(sign q̇_r,i). Friction on the reference velocity, as Slotine and Li compensate it: the plant's
b·q̇ + τ_c·sign q̇ differs from it by b·e_v + τ_c·(sign q̇ − sign q̇_r), which has the sign of
e_v, so it only adds damping to the Lyapunov argument of (3.67). On q̇ itself the columns made
the law unstable: at a joint at rest, sign q̇ chatters and its θ drifts to negative friction
(the 6-joint squat diverged at 1 kHz; docs/design.md D19).
"""

from __future__ import annotations

import numpy as np


def slotine_li_regressor(leg, q, dq, dqr, ddqr) -> np.ndarray:
    """Y(q, q̇, q̇_r, q̈_r), shape (n, 10·bodies), for the leg's inertial parameters π."""
    zero = np.zeros(leg.n)
    inertial = leg.torque_regressor(q, zero, ddqr)
    plus = leg.torque_regressor(q, dq + dqr, zero)
    minus = leg.torque_regressor(q, dq - dqr, zero)
    return inertial + 0.25 * (plus - minus)


def extra_columns(dqr, ddqr) -> np.ndarray:
    """The rotor-inertia, viscous and Coulomb columns, shape (n, 3n): joint i's three in a row
    (q̈_r,i, q̇_r,i, sign q̇_r,i)."""
    n = len(dqr)
    out = np.zeros((n, 3 * n))
    for i in range(n):
        out[i, 3 * i: 3 * i + 3] = (ddqr[i], dqr[i], np.sign(dqr[i]))
    return out


def extended_regressor(leg, q, dq, dqr, ddqr) -> np.ndarray:
    """[Y | rotor inertia, viscous, Coulomb per joint], shape (n, 10·bodies + 3n)."""
    return np.hstack([slotine_li_regressor(leg, q, dq, dqr, ddqr), extra_columns(dqr, ddqr)])

