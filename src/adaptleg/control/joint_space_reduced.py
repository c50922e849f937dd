"""The reduced adaptation of the thesis's chapter 6 (after Horowitz and Tomizuka) for any leg of
n joints: the URDF law (``joint_space_adaptive``) on a regressor with the Coriolis and
centripetal terms left out and only the diagonal of the mass matrix, gravity kept or dropped.

The generated Slotine–Li regressor gives Y(q, q̇, v, a)·π = M(q)·a + C(q, q̇)·v + g(q), with C
linear in q̇. Row i of the reduced regressor is therefore

    Y_red,i = row i of Y(q, 0, 0, q̇_rv,i·e_i)  (− row i of Y(q, 0, 0, 0) without gravity)

so that Y_red·π = diag(M(q))·q̇_rv + g(q) (or without g): C(q, 0) = 0 drops the Coriolis and
centripetal terms, and a = q̇_rv,i·e_i keeps M's column i, of which row i is M_ii. The extended
columns (rotor inertia, viscous, Coulomb) are diagonal already and kept. Its cost: n + 1
regressor evaluations a step (n + 2 without gravity) for the full law's one.

What the law adapts is the reduced model's own base parameters (``reduced_regressor`` stacked
over random states, then ``models.base_parameters``): fewer than the full law's, how many
depends on the leg (``theta.count`` of a run). As on the sagittal leg, the model is a
simplification, not an identity, so (3.68) does not hold: the run shows what it costs.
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
    joint_space_initial_state,
    joint_space_logged_columns,
    joint_space_logged_into,
    joint_space_relation,
)
from adaptleg.control.nonfinite import all_finite, next_fault_count, valid_period
from adaptleg.control.projection import projected_euler_step_into
from adaptleg.control.reference_model import ReferenceModelParams, tracking_errors_into


class JointSpaceReducedParams(NamedTuple):
    """The reduced law's gains: the URDF law's fields (``JointSpaceAdaptiveParams``) and
    ``gravity``, whether g(q) stays in the model."""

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
    gravity: bool


class JointSpaceReducedState(NamedTuple):
    """The URDF law's state (``JointSpaceAdaptiveState``'s fields, ``regressor`` the reduced
    one) and the step's scratch: one evaluation of Y, g(q)'s rows, the zero and unit-axis
    inputs, (n·10·bodies,), (n·10·bodies,), (n,), (n,)."""

    reference: np.ndarray
    theta: np.ndarray
    regressor: np.ndarray
    velocity_reference: np.ndarray
    errors: np.ndarray
    adaptation_rate: np.ndarray
    torques: np.ndarray
    scratch: np.ndarray
    gravity_rows: np.ndarray
    zeros: np.ndarray
    axis: np.ndarray
    fault_count: int


gain_checks.rules_for(JointSpaceReducedParams, {
    **JOINT_SPACE_RULES, "gravity": Rule(gain_checks.flag),
}, joint_space_relation)  # fmt: skip


def make_joint_space_reduced_params(law: JointSpaceAdaptiveParams,
                                    gravity: bool = True) -> JointSpaceReducedParams:  # fmt: skip
    """The reduced law with the URDF law's gains ``law`` (whose ``columns`` are the reduced
    model's: ``reduced_base_columns``)."""
    return gain_checks.checked(JointSpaceReducedParams(*law, gravity=gravity))


def joint_space_reduced_initial_state(params: JointSpaceReducedParams, q0, theta0, dq0=None):
    """State at t = 0, as the URDF law's (one line on a bad value)."""
    base = joint_space_initial_state(params, q0, theta0, dq0)
    n = base.torques.size
    return JointSpaceReducedState(*base[:-1], scratch=np.zeros(base.regressor.size),
                                  gravity_rows=np.zeros(base.regressor.size), zeros=np.zeros(n),
                                  axis=np.zeros(n), fault_count=0)  # fmt: skip


def reduced_regressor(generated, q, dqrv, gravity: bool = True) -> np.ndarray:
    """Y_red (n × 10·bodies) at q and q̇_rv, from the generated Y (module docstring): the
    reference the step's kernel is tested against, and what the base parameters stack."""
    n = len(q)
    zeros = np.zeros(n)
    rows = np.zeros((n, generated.columns))
    offset = np.zeros((n, generated.columns)) if gravity else generated.slotine_li(
        q, zeros, zeros, zeros)
    for i in range(n):
        axis = np.zeros(n)
        axis[i] = dqrv[i]
        rows[i] = generated.slotine_li(q, zeros, zeros, axis)[i] - offset[i]
    return rows



@kernel
def _reduced_regressor_into(params, q, dqrv, spare):
    """Y_red into ``spare.regressor`` (column-major, as the generated kernel writes Y)."""
    n = q.size
    zero = spare.zeros.ctypes.data
    if not params.gravity:
        params.regressor(q.ctypes.data, zero, zero, zero, spare.gravity_rows.ctypes.data)
    for i in range(n):
        for k in range(n):
            spare.axis[k] = 0.0
        spare.axis[i] = dqrv[i]
        params.regressor(q.ctypes.data, zero, zero, spare.axis.ctypes.data,
                         spare.scratch.ctypes.data)  # fmt: skip
        for c in range(params.inertial_columns):
            value = spare.scratch[c * n + i]
            if not params.gravity:
                value -= spare.gravity_rows[c * n + i]
            spare.regressor[c * n + i] = value


@kernel
def joint_space_reduced_step(params, state, q, dq, qd, dqd, ddqd, dt, spare):
    """One sample of the reduced law on n joints: returns (torques τ [N·m], new state)."""
    n = q.size
    finite = all_finite(q) and all_finite(dq) and all_finite(qd) and all_finite(dqd)
    finite = finite and all_finite(ddqd) and valid_period(dt)
    errors = spare.errors
    tracking_errors_into(params.reference, state.reference, q, dq, qd, dqd, ddqd, dt, n, errors,
                         spare.velocity_reference, spare.reference)  # fmt: skip
    _reduced_regressor_into(params, q, spare.velocity_reference[1], spare)
    tau, rate = spare.torques, spare.adaptation_rate
    for i in range(n):
        tau[i] = -params.stiffness[i] * errors[i] - params.damping[i] * errors[n + i]
    add_model_and_rates_into(params, spare, state.theta, errors, tau, rate)
    projected_euler_step_into(spare.theta, state.theta, rate, dt, params.theta_max,
                              params.theta_epsilon)  # fmt: skip
    finite = finite and math.isfinite(np.sum(tau) + np.sum(spare.theta))
    faults = 0
    if not finite:
        copy_arrays_into(state, spare)
        faults = next_fault_count(state.fault_count, False)
    new = JointSpaceReducedState(spare.reference, spare.theta, spare.regressor,
                                 spare.velocity_reference, spare.errors, spare.adaptation_rate,
                                 spare.torques, spare.scratch, spare.gravity_rows, spare.zeros,
                                 spare.axis, faults)  # fmt: skip
    return new.torques, new


URDF_LAWS.register(JointSpaceReducedParams, JointLaw(
    joint_space_reduced_step, joint_space_logged_into, joint_space_logged_columns))  # fmt: skip
