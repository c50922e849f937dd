"""Joint torques and actuator commands of a URDF leg, both ways: (3.13) generalized.

The actuators are the sidecar's m struts (forces f along them [N]) and a rotary motor at every
joint no strut drives (its torque [N·m]); the actuation vector is u = [f_1 … f_m, τ_rotary…].
With A(q) = ∂L/∂q (m × n, the generated ``struts`` kernel), the leg feels

    τ = A(q)ᵀ·f + S·τ_rotary                                           (3.13): τ = B(q)·u

and the controller commands, at its sample's q, the forces that give its torques on the joints
the struts drive: A_d(q)ᵀ·f = τ_d (A_d: A's columns of those m joints, square; solved by
Gaussian elimination with partial pivoting, as u = B⁻¹(q)·τ). The forces are held between
samples while A(q) moves with the leg, as on the hardware.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.errors import ConfigurationError
from adaptleg.models.strut_actuators import driven_joints


class ActuationMap(NamedTuple):
    """The struts' kernel, which joints they drive and which are rotary, and scratch arrays
    (each user of a map needs its own: the plant's stages and the controller's sample)."""

    struts: object  # GeneratedLeg.struts
    driven: np.ndarray  # int64 (m,): the joints the struts drive, ascending
    rotary: np.ndarray  # int64 (n − m,): the other joints, ascending
    lengths: np.ndarray  # L [m], one per strut: scratch
    arms: np.ndarray  # ∂L/∂q [m/rad], n × struts (A column-major): scratch
    matrix: np.ndarray  # A_dᵀ, struts × struts: scratch
    torques: np.ndarray  # τ [N·m], one per joint: scratch


def make_actuation_map(generated, struts, joint_names) -> ActuationMap:
    """The map of the leg whose kernels are ``generated`` (with ``struts``, maybe none).

    Raises:
        ConfigurationError: The struts do not drive as many distinct joints as there are struts.
    """
    n, m = generated.n, len(struts)
    driven = driven_joints(struts, joint_names)
    if len(driven) != m:
        names = ", ".join(joint_names[j] for j in driven)
        raise ConfigurationError(f"{m} struts drive {len(driven)} joints ({names}): the forces "
                                 "that give the joints' torques need as many struts as joints")
    rotary = [j for j in range(n) if j not in driven]
    return ActuationMap(generated.struts, np.array(driven, dtype=np.int64),
                        np.array(rotary, dtype=np.int64), np.zeros(m), np.zeros((n, m)),
                        np.zeros((m, m)), np.zeros(n))  # fmt: skip


def actuator_names(struts, joint_names) -> list[str]:
    """The actuation vector's entries: the struts' names, then the rotary joints'."""
    driven = driven_joints(struts, joint_names)
    return [s.name for s in struts] + [j for i, j in enumerate(joint_names) if i not in driven]


@kernel
def _arms_at(actuation, q):
    actuation.struts(q.ctypes.data, actuation.lengths.ctypes.data, actuation.arms.ctypes.data)


@kernel
def torques_from_actuation_into(actuation, q, u, tau):
    """τ = A(q)ᵀ·f + S·τ_rotary into ``tau``."""
    m = actuation.driven.size
    if m:
        _arms_at(actuation, q)
    for i in range(tau.size):
        total = 0.0
        for k in range(m):
            total += actuation.arms[i, k] * u[k]  # arms[i, k] = ∂L_k/∂q_i (column-major A)
        tau[i] = total
    for r in range(actuation.rotary.size):
        tau[actuation.rotary[r]] += u[m + r]


@kernel
def actuation_from_torques_into(actuation, q, tau, u):
    """u with A_d(q)ᵀ·f = τ_d and the rotary torques copied, into ``u``."""
    m = actuation.driven.size
    a, b = actuation.matrix, u[:m]
    if m:
        _arms_at(actuation, q)
    for row in range(m):  # A_dᵀ[row, k] = ∂L_k/∂q_driven[row]
        joint = actuation.driven[row]
        for k in range(m):
            a[row, k] = actuation.arms[joint, k]
        b[row] = tau[joint]
    _solve_into(a, b)
    for r in range(actuation.rotary.size):
        u[m + r] = tau[actuation.rotary[r]]


@kernel
def _solve_into(a, b):
    """b ← a⁻¹·b by Gaussian elimination with partial pivoting (a is overwritten)."""
    m = b.size
    for col in range(m):
        pivot = col
        for row in range(col + 1, m):
            if abs(a[row, col]) > abs(a[pivot, col]):
                pivot = row
        if pivot != col:
            for k in range(m):
                a[col, k], a[pivot, k] = a[pivot, k], a[col, k]
            b[col], b[pivot] = b[pivot], b[col]
        for row in range(col + 1, m):
            factor = a[row, col] / a[col, col]
            for k in range(col, m):
                a[row, k] -= factor * a[col, k]
            b[row] -= factor * b[col]
    for row in range(m - 1, -1, -1):
        total = b[row]
        for k in range(row + 1, m):
            total -= a[row, k] * b[k]
        b[row] = total / a[row, row]


@kernel
def actuation_from_torques(actuation, q, tau):
    """u for torques τ at q, a new array (from Python: the composed loop)."""
    u = np.empty(tau.size)
    actuation_from_torques_into(actuation, q, tau, u)
    return u


@kernel
def strut_lengths_into(actuation, q, out):
    """L(q) [m] of the struts into ``out`` (a log's columns)."""
    if actuation.driven.size:
        _arms_at(actuation, q)
        out[:] = actuation.lengths
