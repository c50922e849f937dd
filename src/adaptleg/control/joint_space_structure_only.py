"""The structure-only law (``sagittal_structure_only``, docs/design.md D27) for any leg of n
joints: M̂ (symmetric), Ĉ and ĝ adapted as constants, no model of how they vary with q.

    φ = (M̂_ab for a ≤ b, row by row; Ĉ_ab row by row; ĝ_a): n(n+1)/2 + n² + n numbers
    τ = M̂·q̇_rv + Ĉ·q_rv + ĝ − K_s·e − K_d·e_v = Y(q_rv, q̇_rv)·φ − K_s·e − K_d·e_v
    φ̇ = Proj(φ, −Γ·Yᵀ·e_v)

Y is never stored: the column of M̂_ab holds q̇_rv,b in row a and q̇_rv,a in row b (a ≠ b),
that of Ĉ_ab q_rv,b in row a, that of ĝ_a a 1 in row a. The law needs the leg's joint count
only, which is its point; what it costs is measured by the runs (no φ* makes Y·φ* the leg's
dynamics, so boundedness is the projection's).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import copy_arrays_into, kernel
from adaptleg.control import gain_checks
from adaptleg.control.gain_checks import Rule
from adaptleg.control.joint_laws import URDF_LAWS, JointLaw
from adaptleg.control.joint_space_adaptive import (
    joint_space_logged_columns,
    joint_space_logged_into,
)
from adaptleg.control.nonfinite import all_finite, next_fault_count, valid_period
from adaptleg.control.projection import projected_euler_step_into
from adaptleg.control.reference_model import (
    ReferenceModelParams,
    make_reference_params,
    tracking_errors_into,
)
from adaptleg.errors import InvalidInputError


def structure_size(n: int) -> int:
    """How many numbers φ holds for n joints."""
    return n * (n + 1) // 2 + n * n + n


def structure_vector(mass_matrix, coriolis_matrix, gravity) -> np.ndarray:
    """φ of a symmetric M, a C and a g (n × n, n × n, n), in the law's order."""
    m, c, g = (np.asarray(x, dtype=float) for x in (mass_matrix, coriolis_matrix, gravity))
    upper = m[np.triu_indices(g.size)]
    return np.concatenate([upper, c.ravel(), g])


def structure_gain_scale(n: int) -> np.ndarray:
    """E‖Y_j‖² of each column of Y for q_rv, q̇_rv of unit variance: 2 for M̂'s off-diagonal
    entries (two rows), 1 for the rest; the URDF law's Γ_j = γ / E‖Y_j‖² (docs/design.md D19)
    then gives every entry of φ one time scale."""
    rows, cols = np.triu_indices(n)
    return np.concatenate([np.where(rows == cols, 1.0, 2.0), np.ones(n * n + n)])


class JointSpaceStructureParams(NamedTuple):
    """The structure-only law's gains on n joints.

    Attributes:
        reference: Reference models per joint; stiffness: K_s [N·m/rad]; damping: K_d
            [N·m·s/rad], (n,) each.
        adaptation_gain: Γ, one per entry of φ (``structure_size(n)``).
        theta_max, theta_epsilon: Projection bound (3.75) on φ; ``inf`` disables it.
    """

    reference: ReferenceModelParams
    stiffness: np.ndarray
    damping: np.ndarray
    adaptation_gain: np.ndarray
    theta_max: float
    theta_epsilon: float


class JointSpaceStructureState(NamedTuple):
    """State and buffers: [[q_r, q̇_r] per joint] (n, 2); φ; [q_rv; q̇_rv] (2, n); [e; e_v]
    (2n,); φ̇ before projection; τ (n,); consecutive faults."""

    reference: np.ndarray
    theta: np.ndarray
    velocity_reference: np.ndarray
    errors: np.ndarray
    adaptation_rate: np.ndarray
    torques: np.ndarray
    fault_count: int


def _joints(gains) -> int:
    return int(np.size(gains.reference.omega_n_rad_per_s))


gain_checks.rules_for(JointSpaceStructureParams, {
    "reference": Rule(gain_checks.part(ReferenceModelParams)),
    "stiffness": Rule(gain_checks.positive, _joints),
    "damping": Rule(gain_checks.positive, _joints),
    "adaptation_gain": Rule(gain_checks.non_negative, lambda g: structure_size(_joints(g))),
    "theta_max": Rule(gain_checks.bound),
    "theta_epsilon": Rule(gain_checks.positive),
})  # fmt: skip


def make_joint_space_structure_params(n, stiffness, damping, adaptation_gain, omega_n_rad_per_s,
                                      zeta, lambda_p_per_s, theta_max=math.inf,
                                      theta_epsilon=0.1) -> JointSpaceStructureParams:  # fmt: skip
    """Validated gains for n joints (scalars of the reference model apply to every joint)."""
    return gain_checks.checked(JointSpaceStructureParams(
        make_reference_params(omega_n_rad_per_s, zeta, lambda_p_per_s, n), stiffness, damping,
        adaptation_gain, float(theta_max), float(theta_epsilon)))  # fmt: skip


def joint_space_structure_initial_state(params: JointSpaceStructureParams, q0, phi0, dq0=None):
    """State at t = 0: q_r(0) = q(0), q̇_r(0) = q̇(0), φ(0) = φ0 (one line on a bad value)."""
    n = _joints(params)
    values = {"q0": q0, "dq0": np.zeros(n) if dq0 is None else dq0, "phi0": phi0}
    sizes = {"q0": n, "dq0": n, "phi0": structure_size(n)}
    arrays = {}
    for name, value in values.items():
        array = np.array(value, dtype=float)
        if array.shape != (sizes[name],) or not np.all(np.isfinite(array)):
            raise InvalidInputError(f"{name}: expected {sizes[name]} finite values, got shape "
                                    f"{array.shape}")  # fmt: skip
        arrays[name] = array
    return JointSpaceStructureState(
        np.column_stack([arrays["q0"], arrays["dq0"]]), arrays["phi0"], np.zeros((2, n)),
        np.zeros(2 * n), np.zeros(structure_size(n)), np.zeros(n), 0)  # fmt: skip



@kernel
def joint_space_structure_step(params, state, q, dq, qd, dqd, ddqd, dt, spare):
    """One sample of the structure-only law on n joints: returns (torques τ [N·m], new state)."""
    n = q.size
    finite = all_finite(q) and all_finite(dq) and all_finite(qd) and all_finite(dqd)
    finite = finite and all_finite(ddqd) and valid_period(dt)
    errors = spare.errors
    tracking_errors_into(params.reference, state.reference, q, dq, qd, dqd, ddqd, dt, n, errors,
                         spare.velocity_reference, spare.reference)  # fmt: skip
    qrv, dqrv = spare.velocity_reference[0], spare.velocity_reference[1]
    tau, rate, phi = spare.torques, spare.adaptation_rate, state.theta
    for i in range(n):
        tau[i] = -params.stiffness[i] * errors[i] - params.damping[i] * errors[n + i]
    k = 0
    for a in range(n):  # M̂, its upper triangle
        for b in range(a, n):
            tau[a] += phi[k] * dqrv[b]
            along = errors[n + a] * dqrv[b]
            if a != b:
                tau[b] += phi[k] * dqrv[a]
                along += errors[n + b] * dqrv[a]
            rate[k] = -params.adaptation_gain[k] * along
            k += 1
    for a in range(n):  # Ĉ
        for b in range(n):
            tau[a] += phi[k] * qrv[b]
            rate[k] = -params.adaptation_gain[k] * errors[n + a] * qrv[b]
            k += 1
    for a in range(n):  # ĝ
        tau[a] += phi[k]
        rate[k] = -params.adaptation_gain[k] * errors[n + a]
        k += 1
    projected_euler_step_into(spare.theta, phi, rate, dt, params.theta_max,
                              params.theta_epsilon)  # fmt: skip
    finite = finite and math.isfinite(np.sum(tau) + np.sum(spare.theta))
    faults = 0
    if not finite:
        copy_arrays_into(state, spare)
        faults = next_fault_count(state.fault_count, False)
    new = JointSpaceStructureState(spare.reference, spare.theta, spare.velocity_reference,
                                   spare.errors, spare.adaptation_rate, spare.torques, faults)
    return new.torques, new


URDF_LAWS.register(JointSpaceStructureParams, JointLaw(
    joint_space_structure_step, joint_space_logged_into, joint_space_logged_columns))  # fmt: skip
