"""Adaptive joint-space impedance controller of the sagittal leg, (3.65), (3.67), and the ideal
controller (3.56) for comparison.

At each sample, with the reference of ``reference_model`` and W of (3.54):

    τ = W·θ − K_s·e − K_d·e_v,   u = B⁻¹(q)·τ                                   (3.65)
    θ̇ = Proj(θ, −Γ·Wᵀ·e_v)                                                     (3.67), (3.76)

Discretization: the output uses θ_k; θ_{k+1} = θ_k + dt·Proj(θ_k, −Γ·Wᵀ·e_v) (forward Euler,
then the radial safeguard of ``projection``); the reference advances exactly. The ideal controller
(3.56) is the same step with θ ≡ θ* and no adaptation, using K_d·e_v (docs/design.md E4).

Variants (``control.sagittal_variants``) run through the same step: a ``parameter_map`` P
(10 × n) adapts n parameters θ_p with θ = P·θ_p, so τ = W·P·θ_p and θ̇_p = −Γ_p·Pᵀ·Wᵀ·e_v;
``diagonal_inertia`` uses the regressor of a diagonal D
(``regressor.diagonal_inertia_regressor_into``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import copy_arrays_into, kernel
from adaptleg.control import gain_checks
from adaptleg.control.gain_checks import Rule
from adaptleg.control.joint_laws import (
    SAGITTAL_LAWS,
    JointLaw,
    required_columns,
    theta_columns,
)
from adaptleg.control.nonfinite import all_finite, next_fault_count, valid_period
from adaptleg.control.projection import projected_euler_step_into
from adaptleg.control.reference_model import (
    ReferenceModelParams,
    make_reference_params,
    tracking_errors_into,
)
from adaptleg.control.sagittal_law import (
    FullLaw,
    ReducedLaw,
    full_torques_and_rates_into,
    is_full_law,
    theta_into,
    torques_and_rates_into,
)
from adaptleg.models.actuator_geometry import moment_arm_of
from adaptleg.models.parameters import ActuatorGeometry
from adaptleg.models.regressor import (
    THETA_LABELS,
    THETA_SIZE,
    diagonal_inertia_regressor_of_into,
    regressor_of_into,
)
from adaptleg.models.sagittal_dynamics import joint_trig

THETA_UNITS = tuple(unit for _, _, unit in THETA_LABELS)  # of (3.55)'s θ, in its order


class SagittalAdaptiveParams(NamedTuple):
    """Gains of (3.65), (3.67) and what the controller knows of the leg (its actuator geometry).

    Attributes:
        reference: Reference models of ankle and knee.
        stiffness: K_s diagonal [N·m/rad]; damping: K_d diagonal [N·m·s/rad].
        adaptation_gain: Γ diagonal, shape (10,) (zeros: no adaptation).
        theta_max, theta_epsilon: Projection bound (3.75); ``inf`` disables projection.
        ankle_actuator, knee_actuator: Geometry for B(q) (3.13).
        law: ``FullLaw()`` (the thesis's 10 parameters) or ``ReducedLaw(P)`` with θ = P·θ_p
            (``sagittal_law``); a type, so each form compiles on its own.
        diagonal_inertia: Model D as diagonal (the off-diagonal terms of W_Drv dropped).
    """

    reference: ReferenceModelParams
    stiffness: np.ndarray
    damping: np.ndarray
    adaptation_gain: np.ndarray
    theta_max: float
    theta_epsilon: float
    ankle_actuator: ActuatorGeometry
    knee_actuator: ActuatorGeometry
    law: FullLaw | ReducedLaw
    diagonal_inertia: bool


class SagittalAdaptiveState(NamedTuple):
    """Controller state; arrays are buffers (see ``adaptleg.control`` for double buffering).

    Attributes:
        reference: [[q_r, q̇_r] per joint], shape (2, 2) [rad, rad/s].
        theta: θ (or θ_p of a mapped variant), shape (n,).
        regressor: W of the last step, shape (2, 10).
        velocity_reference: [q_rv; q̇_rv] of the last step, shape (2, 2) [rad/s, rad/s²].
        errors: [e_1, e_2, e_v1, e_v2] of the last step [rad, rad/s] ((3.35), (3.37)).
        adaptation_rate: −Γ·Wᵀ·e_v of the last step, before projection, shape (10,).
        forces: Last actuator forces u [N], shape (2,) (ankle sum, knee).
        torques: Last joint torques τ [N·m], shape (2,).
        fault_count: Consecutive steps with non-finite input.
    """

    reference: np.ndarray
    theta: np.ndarray
    regressor: np.ndarray
    velocity_reference: np.ndarray
    errors: np.ndarray
    adaptation_rate: np.ndarray
    forces: np.ndarray
    torques: np.ndarray
    fault_count: int


def make_sagittal_adaptive_params(
    leg_parameters,
    stiffness=(150.0, 50.0),
    damping=(15.0, 5.0),
    adaptation_gain=(0.1, 0.1, 0.1, 0.1, 1.0, 1.0, 0.5, 0.5, 0.5, 0.5),
    omega_n_rad_per_s=3.0,
    zeta=1.0,
    lambda_p_per_s=1.0,
    theta_max=math.inf,
    theta_epsilon=0.1,
    parameter_map=None,
    diagonal_inertia=False,
) -> SagittalAdaptiveParams:
    """Validated gains; the defaults are those of the thesis's simulations (section 3.4).

    Args:
        leg_parameters: ``SagittalParameters`` of the leg (only its actuator geometry is used).
        parameter_map: P (10 × n) of a reduced law, or None for the thesis's 10 parameters;
            ``adaptation_gain`` then has n entries.
        diagonal_inertia: Use the regressor of a diagonal mass matrix.
    """
    law = FullLaw() if parameter_map is None else ReducedLaw(parameter_map)
    return gain_checks.checked(SagittalAdaptiveParams(
        reference=make_reference_params(omega_n_rad_per_s, zeta, lambda_p_per_s, 2),
        stiffness=stiffness, damping=damping, adaptation_gain=adaptation_gain,
        theta_max=theta_max, theta_epsilon=theta_epsilon,
        ankle_actuator=leg_parameters.ankle_actuator,
        knee_actuator=leg_parameters.knee_actuator,
        law=law, diagonal_inertia=bool(diagonal_inertia),
    ))  # fmt: skip


def _theta_size(gains: SagittalAdaptiveParams) -> int:
    """How many parameters the law adapts: 10, or the columns of a reduced law's P."""
    if isinstance(gains.law, ReducedLaw):
        return int(np.shape(gains.law.parameter_map)[-1]) if np.ndim(gains.law.parameter_map) else 0
    return THETA_SIZE


def _sagittal_relation(gains: SagittalAdaptiveParams, where: str) -> None:
    if gains.reference.omega_n_rad_per_s.size != 2:
        raise gain_checks.InvalidInputError(
            f"{where}reference: the sagittal leg's has two joints, got "
            f"{gains.reference.omega_n_rad_per_s.size}")


def _checked_law(name: str, law):
    """``FullLaw()``, or a ``ReducedLaw`` whose P is a finite (10, n) array, n ≥ 1."""
    if isinstance(law, FullLaw):
        return law
    if not isinstance(law, ReducedLaw):
        raise gain_checks.InvalidInputError(
            f"{name} = {type(law).__name__}: must be FullLaw() or ReducedLaw(P)")
    try:
        p = np.array(law.parameter_map, dtype=float)
    except (TypeError, ValueError):
        p = np.zeros(0)
    rows, cols = (p.shape[0], p.shape[-1]) if p.ndim == 2 else (0, 0)
    if rows != THETA_SIZE or cols == 0 or not np.all(np.isfinite(p)):
        raise gain_checks.InvalidInputError(
            f"{name}.parameter_map: expected finite values of shape ({THETA_SIZE}, n), n >= 1, "
            f"got shape {p.shape}")
    return ReducedLaw(p)


gain_checks.rules_for(SagittalAdaptiveParams, {
    "reference": Rule(gain_checks.part(ReferenceModelParams)),
    "ankle_actuator": Rule(gain_checks.part(ActuatorGeometry)),
    "knee_actuator": Rule(gain_checks.part(ActuatorGeometry)),
    "stiffness": Rule(gain_checks.positive, 2),
    "damping": Rule(gain_checks.positive, 2),
    "adaptation_gain": Rule(gain_checks.non_negative, _theta_size),
    "theta_max": Rule(gain_checks.bound),
    "theta_epsilon": Rule(gain_checks.positive),
    "law": Rule(_checked_law),
    "diagonal_inertia": Rule(gain_checks.flag),
}, _sagittal_relation)  # fmt: skip


def make_ideal_params(params: SagittalAdaptiveParams) -> SagittalAdaptiveParams:
    """The ideal controller (3.56): the same gains, no adaptation (start it with θ = θ*)."""
    return params._replace(
        adaptation_gain=np.zeros_like(params.adaptation_gain), theta_max=math.inf
    )


def sagittal_initial_state(q0, theta0, dq0=(0.0, 0.0), theta_size=THETA_SIZE):
    """State at t = 0: q_r(0) = q(0), q̇_r(0) = q̇(0) (section 3.4), θ(0) = θ0.

    Args:
        q0, dq0: Joint angles [rad] and rates [rad/s] at t = 0, 2 values each.
        theta0: θ(0), ``theta_size`` finite values (10 for the thesis's law; n of a mapped
            variant: ``gains.adaptation_gain.size``).

    Raises:
        InvalidInputError: A shape or a value that is not allowed (one line).
    """
    q0 = _joint_vector("q0", q0)
    dq0 = _joint_vector("dq0", dq0)
    theta = np.array(theta0, dtype=float)
    if theta.shape != (theta_size,) or not np.all(np.isfinite(theta)):
        raise gain_checks.InvalidInputError(
            f"theta0: expected {theta_size} finite values (the law's parameters), "
            f"got shape {theta.shape}"
        )
    return SagittalAdaptiveState(
        reference=np.column_stack([q0, dq0]),
        theta=theta,
        regressor=np.zeros((2, THETA_SIZE)),
        velocity_reference=np.zeros((2, 2)),
        errors=np.zeros(4),
        adaptation_rate=np.zeros(theta.size),
        forces=np.zeros(2),
        torques=np.zeros(2),
        fault_count=0,
    )


def _joint_vector(name: str, value) -> np.ndarray:
    """Two finite values [ankle, knee], or one line saying what is wrong."""
    array = np.array(value, dtype=float)
    if array.shape != (2,) or not np.all(np.isfinite(array)):
        raise gain_checks.InvalidInputError(
            f"{name}: expected 2 finite values (ankle, knee), got {np.asarray(value).tolist()}"
        )
    return array


@kernel(inline="always")
def with_fault_count(buffers, fault_count):
    """A state of ``buffers``' arrays and ``fault_count`` (what the step returns)."""
    return SagittalAdaptiveState(
        buffers.reference,
        buffers.theta,
        buffers.regressor,
        buffers.velocity_reference,
        buffers.errors,
        buffers.adaptation_rate,
        buffers.forces,
        buffers.torques,
        fault_count,
    )



@kernel(inline="always")
def sagittal_adaptive_step(params, state, q, dq, qd, dqd, ddqd, dt, spare):
    """One sample of (3.65), (3.67): returns (forces u [N], new state). Allocation-free.

    Args:
        params: ``SagittalAdaptiveParams``; state: ``SagittalAdaptiveState`` (not modified).
        q, dq: Measured joint angles [rad] and velocities [rad/s], shape (2,).
        qd, dqd, ddqd: Desired trajectory and its derivatives, shape (2,).
        dt: Controller period [s].
        spare: A state whose arrays receive the new state (must not share arrays with ``state``).
    """
    # One return path for both cases: an early return of the held state slowed every step.
    finite = all_finite(q) and all_finite(dq) and all_finite(qd) and all_finite(dqd)
    finite = finite and all_finite(ddqd) and valid_period(dt)
    # The sines and cosines of q for W and B, taken once and before the step writes its buffers
    # (after a write the compiler must assume q changed, as an array may alias another).
    trig = joint_trig(q[0], q[1])
    errors = spare.errors
    tracking_errors_into(params.reference, state.reference, q, dq, qd, dqd, ddqd, dt, 2, errors,
                         spare.velocity_reference, spare.reference)  # fmt: skip
    qrv, dqrv = spare.velocity_reference[0], spare.velocity_reference[1]
    if params.diagonal_inertia:
        diagonal_inertia_regressor_of_into(spare.regressor, trig, dq, qrv, dqrv)
    else:
        regressor_of_into(spare.regressor, trig, dq, qrv, dqrv)
    w = spare.regressor
    tau = spare.torques
    rate = spare.adaptation_rate
    if is_full_law(params.law):
        full_torques_and_rates_into(
            params.stiffness, params.damping, params.adaptation_gain, w, state.theta, errors,
            tau, rate,
        )  # fmt: skip
    else:
        torques_and_rates_into(
            params.law, params.stiffness, params.damping, params.adaptation_gain, w,
            state.theta, errors, tau, rate,
        )  # fmt: skip
    s1, c1, s2, c2, _, _ = trig
    spare.forces[0] = tau[0] / moment_arm_of(c1, s1, params.ankle_actuator)  # B⁻¹, (3.13)
    spare.forces[1] = tau[1] / moment_arm_of(c2, s2, params.knee_actuator)
    projected_euler_step_into(
        spare.theta, state.theta, rate, dt, params.theta_max, params.theta_epsilon
    )
    faults = 0
    # A finite input can still overflow (a velocity of 1e200): the result is a fault too.
    # (One sum, not a test per entry: a sum is non-finite when any term is.)
    finite = finite and math.isfinite(spare.forces[0] + spare.forces[1] + np.sum(spare.theta))
    if not finite:  # hold: the last output, θ and the references frozen, one more fault
        copy_arrays_into(state, spare)
        faults = next_fault_count(state.fault_count, False)
    new = with_fault_count(spare, faults)
    return new.forces, new


@kernel(inline="always")
def sagittal_logged_into(params, used, state, out):
    """What the thesis's law logs (``joint_laws.JointLaw``): q_r and q̇_r of the sample (the
    reference ``used`` tracked), the torques τ of (3.65), and θ in the thesis's 10 parameters
    (θ itself, or P·θ_p of a reduced variant)."""
    for j in range(2):  # by element: numba's slice assignment is slower for two values
        out[j] = used.reference[j, 0]
        out[2 + j] = used.reference[j, 1]
        out[4 + j] = state.torques[j]
    theta_into(params.law, state.theta, out[6:])


def sagittal_logged_columns(joints, state) -> tuple[tuple[str, str], ...]:
    """The reference, the torques, θ in the thesis's 10 parameters."""
    return required_columns(joints) + theta_columns(THETA_SIZE, THETA_UNITS)


SAGITTAL_LAWS.register(SagittalAdaptiveParams, JointLaw(
    sagittal_adaptive_step, sagittal_logged_into, sagittal_logged_columns))  # fmt: skip
