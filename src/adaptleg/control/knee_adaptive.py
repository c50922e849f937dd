"""Adaptive torque controller of the knee, (5.13)–(5.28), as used in the hardware experiments.

With φ = q1 + q2 the thigh's angle and the reference of ``reference_model`` (one joint):

    τ_d = θ3·q̇_rv − K1·e − K2·e_v                                             (5.23)
    F_A = (τ_d + θ1·cos φ + θ2·sin φ + [v_K × P]) / f_m(q2)                    (5.22)
    θ̇1 = −γ1·e_v·cos φ,  θ̇2 = −γ2·e_v·sin φ,  θ̇3 = −γ3·e_v·q̇_rv                (5.26)–(5.28)

θ estimates θ* = (F_g·l_cm2x, −F_g·l_cm2y, J) (5.19)–(5.21).

The optional v_K × P term (off in 5.4.3): with P = m·(v_K + ω × r_com) it equals
φ̇·(v_K · m·r_com), which needs only m·r_com, and m·r_com = R(φ)·[θ1, −θ2]/g in the world frame.
So it is computed from θ itself, adding no unknowns (our decision; the thesis does not say).

Discretization: as in ``sagittal_adaptive``: output with θ_k, forward-Euler update through the
projection operator (``theta_max = inf``: no bound, the thesis's form), exact reference.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.control import gain_checks
from adaptleg.control.gain_checks import Rule
from adaptleg.control.joint_laws import KNEE_LAWS, JointLaw, required_columns, theta_columns
from adaptleg.control.nonfinite import all_finite, next_fault_count, valid_period
from adaptleg.control.projection import projected_euler_step_into
from adaptleg.control.reference_model import (
    ReferenceModelParams,
    make_reference_params,
    reference_advance,
    reference_advance_joint,
    reference_input,
    velocity_reference,
)
from adaptleg.models.actuator_geometry import moment_arm
from adaptleg.models.parameters import ActuatorGeometry

KNEE_THETA_SIZE = 3
KNEE_THETA_UNITS = ("N·m", "N·m", "kg·m²")  # θ* = (F_g·l_cm2x, −F_g·l_cm2y, J), (5.19)-(5.21)


class KneeAdaptiveParams(NamedTuple):
    """Gains of (5.22)–(5.28).

    Attributes:
        reference: Reference model of the knee (one joint).
        stiffness: K1 [N·m/rad]; damping: K2 [N·m·s/rad].
        adaptation_gain: (γ1, γ2, γ3).
        theta_max, theta_epsilon: Projection bound (3.75); ``inf`` disables it.
        knee_actuator: Geometry for f_m(q2) (3.8).
        use_knee_velocity_term: Include v_K × P in (5.22).
        gravity_m_per_s2: g, to turn θ1, θ2 into m·r_com for the v_K × P term.
    """

    reference: ReferenceModelParams
    stiffness: float
    damping: float
    adaptation_gain: np.ndarray
    theta_max: float
    theta_epsilon: float
    knee_actuator: ActuatorGeometry
    use_knee_velocity_term: bool
    gravity_m_per_s2: float


class KneeAdaptiveState(NamedTuple):
    """Knee controller state (``theta`` and ``adaptation_rate`` are double-buffered arrays).

    Attributes:
        reference_position, reference_velocity: q_r1, q_r2 of (5.8) [rad, rad/s].
        theta: (θ1 [N·m], θ2 [N·m], θ3 [kg·m²]).
        adaptation_rate: θ̇ of the last step before projection.
        error, velocity_error: e (5.13), e_v (5.15) of the last step.
        desired_torque: τ_d (5.23) [N·m]; force: F_A (5.22) [N].
        fault_count: Consecutive steps with non-finite input.
    """

    reference_position: float
    reference_velocity: float
    theta: np.ndarray
    adaptation_rate: np.ndarray
    error: float
    velocity_error: float
    desired_torque: float
    force: float
    fault_count: int


def make_knee_adaptive_params(
    knee_actuator: ActuatorGeometry,
    stiffness=17.0,
    damping=1.0,
    adaptation_gain=(1.25, 20.0, 0.03),
    omega_n_rad_per_s=3.0,
    zeta=1.0,
    lambda_p_per_s=0.5,
    theta_max=math.inf,
    theta_epsilon=0.1,
    use_knee_velocity_term=False,
    gravity_m_per_s2=9.81,
) -> KneeAdaptiveParams:
    """Validated gains; the defaults are the loaded-squat gains of 5.4.3."""
    return gain_checks.checked(KneeAdaptiveParams(
        reference=make_reference_params(omega_n_rad_per_s, zeta, lambda_p_per_s, 1),
        stiffness=stiffness, damping=damping, adaptation_gain=adaptation_gain,
        theta_max=theta_max, theta_epsilon=theta_epsilon, knee_actuator=knee_actuator,
        use_knee_velocity_term=bool(use_knee_velocity_term), gravity_m_per_s2=gravity_m_per_s2,
    ))  # fmt: skip


def _knee_relation(gains: KneeAdaptiveParams, where: str) -> None:
    if gains.reference.omega_n_rad_per_s.size != 1:
        raise gain_checks.InvalidInputError(
            f"{where}reference: the knee's has one joint, got "
            f"{gains.reference.omega_n_rad_per_s.size}")


gain_checks.rules_for(KneeAdaptiveParams, {
    "reference": Rule(gain_checks.part(ReferenceModelParams)),
    "knee_actuator": Rule(gain_checks.part(ActuatorGeometry)),
    "stiffness": Rule(gain_checks.positive),
    "damping": Rule(gain_checks.positive),
    "adaptation_gain": Rule(gain_checks.non_negative, KNEE_THETA_SIZE),
    "theta_max": Rule(gain_checks.bound),
    "theta_epsilon": Rule(gain_checks.positive),
    "use_knee_velocity_term": Rule(gain_checks.flag),
    "gravity_m_per_s2": Rule(gain_checks.positive),
}, _knee_relation)  # fmt: skip


def knee_initial_state(q2_0: float, theta0, dq2_0: float = 0.0) -> KneeAdaptiveState:
    """State at t = 0: q_r(0) = q2(0) (5.3), θ(0) = θ0."""
    theta = np.array(theta0, dtype=float)
    if theta.shape != (KNEE_THETA_SIZE,) or not np.all(np.isfinite(theta)):
        raise gain_checks.InvalidInputError("theta0: expected 3 finite values (θ1, θ2, θ3)")
    q2_0, dq2_0 = gain_checks.finite("q2_0", q2_0), gain_checks.finite("dq2_0", dq2_0)
    return KneeAdaptiveState(q2_0, dq2_0, theta, np.zeros(KNEE_THETA_SIZE), 0.0, 0.0, 0.0, 0.0, 0)


@kernel(inline="always")
def knee_adaptive_step(params, state, q1, q2, dq1, dq2, knee_velocity, qd, dqd, ddqd, dt, spare):
    """One sample of (5.22)–(5.28): returns (F_A [N], new state). Allocation-free.

    Args:
        q1, q2, dq1, dq2: Measured ankle and knee angles [rad] and rates [rad/s].
        knee_velocity: v_K in the world frame [m/s], shape (2,) (used only with the v_K × P term).
        qd, dqd, ddqd: Desired knee angle and its derivatives.
        dt: Controller period [s].
        spare: A state whose arrays receive the new θ (must not share arrays with ``state``).
    """
    # A sum is non-finite when any term is (or overflows, itself a fault).
    inputs = q1 + q2 + dq1 + dq2 + qd + dqd + ddqd + knee_velocity[0] + knee_velocity[1]
    if not (math.isfinite(inputs) and valid_period(dt)):
        return _held(state, spare)
    ref, theta = params.reference, state.theta
    wn, zeta = ref.omega_n_rad_per_s[0], ref.zeta[0]
    r = reference_input(wn, zeta, qd, dqd, ddqd)
    e, ev, _, dqrv = velocity_reference(
        wn,
        zeta,
        ref.lambda_p_per_s[0],
        q2,
        dq2,
        state.reference_position,
        state.reference_velocity,
        r,
    )
    position, velocity = reference_advance_joint(
        ref, 0, state.reference_position, state.reference_velocity, r, dt
    )
    phi = q1 + q2
    c, s = math.cos(phi), math.sin(phi)
    tau_d = theta[2] * dqrv - params.stiffness * e - params.damping * ev  # (5.23)
    numerator = tau_d + theta[0] * c + theta[1] * s
    if params.use_knee_velocity_term:
        # v_K × P = φ̇·(v_K · m·r_com) with m·r_com = R(φ)·[θ1, −θ2]/g (see module docstring).
        mr_x = (c * theta[0] + s * theta[1]) / params.gravity_m_per_s2
        mr_y = (s * theta[0] - c * theta[1]) / params.gravity_m_per_s2
        numerator += (dq1 + dq2) * (knee_velocity[0] * mr_x + knee_velocity[1] * mr_y)
    force = numerator / moment_arm(q2, params.knee_actuator)  # (5.22)
    rate = spare.adaptation_rate
    rate[0] = -params.adaptation_gain[0] * ev * c  # (5.26)
    rate[1] = -params.adaptation_gain[1] * ev * s  # (5.27)
    rate[2] = -params.adaptation_gain[2] * ev * dqrv  # (5.28)
    projected_euler_step_into(spare.theta, theta, rate, dt, params.theta_max, params.theta_epsilon)
    if not (math.isfinite(force) and all_finite(spare.theta)):  # finite inputs that overflowed
        return _held(state, spare)
    new = KneeAdaptiveState(position, velocity, spare.theta, rate, e, ev, tau_d, force, 0)
    return force, new


@kernel(inline="always")
def _held(state, spare):
    """(F_A, state) of a fault: the last force, θ and the reference frozen, one more fault."""
    spare.theta[:] = state.theta
    spare.adaptation_rate[:] = state.adaptation_rate
    return state.force, KneeAdaptiveState(
        state.reference_position, state.reference_velocity, spare.theta,
        spare.adaptation_rate, state.error, state.velocity_error, state.desired_torque,
        state.force, next_fault_count(state.fault_count, False),
    )  # fmt: skip


@kernel(inline="always")
def knee_logged_into(params, used, state, out):
    """What the thesis's knee law logs (``joint_laws.JointLaw``): q_r and q̇_r of the sample
    (the reference ``used`` tracked), τ_d (5.23) and θ."""
    out[0] = used.reference_position
    out[1] = used.reference_velocity
    out[2] = state.desired_torque
    for i in range(KNEE_THETA_SIZE):
        out[3 + i] = state.theta[i]


@kernel(inline="always")
def knee_reference_between(params, used, qd, dqd, ddqd, elapsed):
    """(q_r, q̇_r) ``elapsed`` [s] after a sample from ``used``: its reference model (5.8) run on
    with the input r (5.10) of that sample's desired values held."""
    wn, zeta = params.reference.omega_n_rad_per_s[0], params.reference.zeta[0]
    r = reference_input(wn, zeta, qd, dqd, ddqd)
    return reference_advance(wn, zeta, used.reference_position, used.reference_velocity, r,
                             elapsed)  # fmt: skip


def knee_logged_columns(joints, state) -> tuple[tuple[str, str], ...]:
    """The reference, τ_d, θ."""
    return required_columns(joints) + theta_columns(KNEE_THETA_SIZE, KNEE_THETA_UNITS)


KNEE_LAWS.register(KneeAdaptiveParams, JointLaw(
    knee_adaptive_step, knee_logged_into, knee_logged_columns, knee_reference_between))  # fmt: skip
