"""Sadegh and Horowitz's DCAL for any leg of n joints: the sagittal DCAL (``sagittal_dcal``,
docs/design.md D25) with the thesis's W·θ replaced by the generated Slotine–Li regressor of a
URDF leg, as ``joint_space_adaptive`` replaces it in the thesis's law.

    Y_d = Y_s(q_r, q̇_r, q̇_r, q̈_r)     the regressor on the reference model's trajectory
    τ = Y_d·θ − K_s·e − K_d·e_v − k_a·‖e‖²·e_v
    θ̇ = Proj(θ, −Γ·Y_dᵀ·e_v)

with the extended columns (rotor inertia, viscous, Coulomb) at the reference too: q̈_r,i, q̇_r,i
and sat(q̇_r,i/ε). Y_d depends on the plan alone: no measurement reaches it. Gains: the URDF
law's (``JointSpaceAdaptiveParams``), and k_a = K_d/(5°)² per joint.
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
    JOINT_SPACE_RULES,
    JointSpaceAdaptiveParams,
    add_model_and_rates_into,
    joint_count,
    joint_space_initial_state,
    joint_space_logged_columns,
    joint_space_logged_into,
    joint_space_relation,
)
from adaptleg.control.nonfinite import all_finite, next_fault_count, valid_period
from adaptleg.control.projection import projected_euler_step_into
from adaptleg.control.reference_model import (
    ReferenceModelParams,
    reference_acceleration,
    tracking_errors_into,
)
from adaptleg.control.sagittal_dcal import DCAL_CROSSOVER_RAD


class JointSpaceDcalParams(NamedTuple):
    """DCAL's gains on an n-joint leg: the URDF law's (``JointSpaceAdaptiveParams``, the same
    fields: K_s, K_d, Λ_p, Γ, bound, columns, the regressor kernel) and ``error_gain``, k_a per
    joint [N·m·s/rad³] (the cubic feedback), (n,)."""

    reference: ReferenceModelParams
    stiffness: np.ndarray
    damping: np.ndarray
    adaptation_gain: np.ndarray
    theta_max: float
    theta_epsilon: float
    columns: np.ndarray
    inertial_columns: int
    regressor: object
    coulomb_boundary_rad_per_s: float
    error_gain: np.ndarray


class JointSpaceDcalState(NamedTuple):
    """The URDF law's state (``JointSpaceAdaptiveState``'s fields), with ``velocity_reference``
    holding the reference's own rates [q̇_r; q̈_r] (Y_d's arguments, which the extended columns
    read), and ``reference_point`` q_r, (n,) [rad]."""

    reference: np.ndarray
    theta: np.ndarray
    regressor: np.ndarray
    velocity_reference: np.ndarray
    errors: np.ndarray
    adaptation_rate: np.ndarray
    torques: np.ndarray
    reference_point: np.ndarray
    fault_count: int


gain_checks.rules_for(JointSpaceDcalParams, {
    **JOINT_SPACE_RULES, "error_gain": Rule(gain_checks.non_negative, joint_count),
}, joint_space_relation)  # fmt: skip


def make_joint_space_dcal_params(law: JointSpaceAdaptiveParams,
                                 crossover_rad: float = DCAL_CROSSOVER_RAD,
                                 ) -> JointSpaceDcalParams:  # fmt: skip
    """DCAL with the URDF law's gains ``law``; k_a = K_d / ``crossover_rad``² per joint."""
    return gain_checks.checked(JointSpaceDcalParams(
        *law, error_gain=np.asarray(law.damping, dtype=float) / crossover_rad**2))  # fmt: skip


def joint_space_dcal_initial_state(params: JointSpaceDcalParams, q0, theta0, dq0=None):
    """State at t = 0, as the URDF law's (one line on a bad value)."""
    base = joint_space_initial_state(params, q0, theta0, dq0)
    return JointSpaceDcalState(*base[:-1], reference_point=np.zeros(base.torques.size),
                               fault_count=0)  # fmt: skip



@kernel
def joint_space_dcal_step(params, state, q, dq, qd, dqd, ddqd, dt, spare):
    """One sample of DCAL on n joints: returns (torques τ [N·m], new state). Allocation-free."""
    n = q.size
    finite = all_finite(q) and all_finite(dq) and all_finite(qd) and all_finite(dqd)
    finite = finite and all_finite(ddqd) and valid_period(dt)
    errors = spare.errors
    tracking_errors_into(params.reference, state.reference, q, dq, qd, dqd, ddqd, dt, n, errors,
                         spare.velocity_reference, spare.reference)  # fmt: skip
    # Y_d's point: q_r, q̇_r, q̈_r of this sample (the reference model's, no measurement)
    rates = spare.velocity_reference
    for i in range(n):
        spare.reference_point[i] = state.reference[i, 0]
        rates[0, i] = state.reference[i, 1]
        rates[1, i] = reference_acceleration(params.reference, i, qd, dqd, ddqd, state.reference)
    qr, dqr, ddqr = spare.reference_point, rates[0], rates[1]
    params.regressor(qr.ctypes.data, dqr.ctypes.data, dqr.ctypes.data, ddqr.ctypes.data,
                  spare.regressor.ctypes.data)  # fmt: skip
    squared = 0.0
    for i in range(n):
        squared += errors[i] * errors[i]
    tau, rate = spare.torques, spare.adaptation_rate
    for i in range(n):
        damping = params.damping[i] + params.error_gain[i] * squared
        tau[i] = -params.stiffness[i] * errors[i] - damping * errors[n + i]
    add_model_and_rates_into(params, spare, state.theta, errors, tau, rate)
    projected_euler_step_into(spare.theta, state.theta, rate, dt, params.theta_max,
                              params.theta_epsilon)  # fmt: skip
    finite = finite and math.isfinite(np.sum(tau) + np.sum(spare.theta))
    faults = 0
    if not finite:
        copy_arrays_into(state, spare)
        faults = next_fault_count(state.fault_count, False)
    new = JointSpaceDcalState(spare.reference, spare.theta, spare.regressor,
                              spare.velocity_reference, spare.errors, spare.adaptation_rate,
                              spare.torques, spare.reference_point, faults)  # fmt: skip
    return new.torques, new


URDF_LAWS.register(JointSpaceDcalParams, JointLaw(
    joint_space_dcal_step, joint_space_logged_into, joint_space_logged_columns))  # fmt: skip
