"""Craig, Hsu and Sastry's adaptive computed torque on the sagittal leg: the thesis's chapter 1
names it ([5]: J. J. Craig, P. Hsu, S. S. Sastry, "Adaptive control of mechanical
manipulators", IJRR 6(2), 1987) as the law that keeps the parameters a designer knows and
adapts the others, for full dynamics compensation. Its equations are the paper's, in the
thesis's notation (W of (3.54) on θ of (3.55), the reference model (3.29)–(3.37)):

    e = q − q_r,  ė = q̇ − q̇_r,  e_v = ė + Λ_p·e       (the tracked trajectory is q_r, as DCAL's)
    a = q̈_r − K_v·ė − K_p·e                            the servo's acceleration
    τ = M̂(q)·a + Ĉ(q, q̇)·q̇ + Ĝ(q) = W(q, q̇, q̇, a)·θ̂    computed torque on the estimates
    θ̂ = θ_known + P·θ_u                                 the known entries fixed, θ_u adapted
    θ̇_u = Proj(θ_u, −Γ·Pᵀ·W(q, q̇, q̇, q̈)ᵀ·M̂⁻¹(q)·e_v)      Craig et al.'s update

On the leg D(q)·q̈ + C·q̇ + G = τ this gives Craig et al.'s error equation
ë + K_v·ė + K_p·e = −M̂⁻¹·W(q, q̇, q̇, q̈)·θ̃ (θ̃ = θ̂ − θ*), and their update uses the filtered
error E1 = ė + Ψ·e with (s + Ψ)/(s² + K_v·s + K_p) strictly positive real, which holds for
0 < Ψ < K_v: Ψ = Λ_p here, so E1 is the thesis's e_v. Two things the paper assumes and the
leg does not give, and how this law supplies them (docs/design.md D26):

* the joint accelerations q̈, in W of the update: estimated by the backward difference of the
  measured q̇, low-passed at ``ACCELERATION_CUTOFF_HZ``;
* an M̂ that stays invertible (the paper bounds the estimates): the update is held for a
  sample whose M̂(q) is not positive definite with det M̂ ≥ ``min_inertia_det``.

Gains: K_p, K_v give each joint the error dynamics the thesis's law has on the nominal leg at
q(0) (``craig_servo_gains``), so the laws differ in how they compensate, not in how stiff
they are; Γ, the bound and θ(0) are the thesis's.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import copy_arrays_into, kernel
from adaptleg.control import gain_checks
from adaptleg.control.gain_checks import Rule
from adaptleg.control.joint_laws import SAGITTAL_LAWS, JointLaw, required_columns, theta_columns
from adaptleg.control.nonfinite import all_finite, next_fault_count, valid_period
from adaptleg.control.projection import projected_euler_step_into
from adaptleg.control.reference_model import (
    ReferenceModelParams,
    make_reference_params,
    reference_acceleration,
    tracking_errors_into,
)
from adaptleg.control.sagittal_adaptive import THETA_UNITS, sagittal_initial_state
from adaptleg.models.actuator_geometry import moment_arm_of
from adaptleg.models.parameters import ActuatorGeometry
from adaptleg.models.regressor import THETA_SIZE, inertia_of_theta, regressor_of_into
from adaptleg.models.sagittal_dynamics import joint_trig

# The acceleration estimate's low-pass: 20 Hz, ten times the slowest pole of the thesis's
# closed loop on the THOR leg (11.7 rad/s ≈ 1.9 Hz), far above the plan's motion; it feeds the
# update only, not the servo, and cuts the 1 kHz difference of a noisy q̇ eightfold at 160 Hz.
# (On this leg the result does not depend on it: 126 Hz and 1 kHz track the same to 0.01°.)
ACCELERATION_CUTOFF_HZ = 20.0
# The smallest det M̂ the update divides by, as a fraction of the nominal leg's det D(q(0)):
# M̂ at a tenth of the nominal in each of its two directions (θ(0) = ½·θ* is a quarter).
MIN_INERTIA_DET_FRACTION = 0.01


class SagittalCraigParams(NamedTuple):
    """Gains of Craig et al.'s law on the sagittal leg and what it knows of the leg.

    Attributes:
        reference: Reference models of ankle and knee (their Λ_p the filter Ψ of E1).
        position_gain: K_p per joint [1/s²]; velocity_gain: K_v per joint [1/s].
        adaptation_gain: Γ diagonal, one per adapted parameter, shape (m,).
        parameter_map: P (10 × m): which of θ's entries θ_u adapts (columns of the identity).
        known_theta: The known entries of θ (the adapted ones 0), shape (10,).
        acceleration_cutoff_hz: The q̈ estimate's low-pass cutoff [Hz].
        min_inertia_det: The smallest det M̂ the update divides by [kg²·m⁴].
        theta_max, theta_epsilon: Projection bound (3.75) on θ_u; ``inf`` disables it.
        ankle_actuator, knee_actuator: Geometry for B(q) (3.13).
    """

    reference: ReferenceModelParams
    position_gain: np.ndarray
    velocity_gain: np.ndarray
    adaptation_gain: np.ndarray
    parameter_map: np.ndarray
    known_theta: np.ndarray
    acceleration_cutoff_hz: float
    min_inertia_det: float
    theta_max: float
    theta_epsilon: float
    ankle_actuator: ActuatorGeometry
    knee_actuator: ActuatorGeometry


class SagittalCraigState(NamedTuple):
    """Controller state; arrays are buffers (double-buffered as every law's).

    Attributes:
        reference: [[q_r, q̇_r] per joint], shape (2, 2) [rad, rad/s].
        theta: θ_u, the adapted parameters, shape (m,).
        regressor: W(q, q̇, q̇, q̈) of the last update, shape (2, 10).
        velocity_reference: [q_rv; q̇_rv] of the last step, shape (2, 2) (logged as every law's).
        errors: [e_1, e_2, e_v1, e_v2] of the last step [rad, rad/s].
        acceleration: [q̇ of the last sample; the q̈ estimate], shape (2, 2) [rad/s, rad/s²].
        adaptation_rate: θ̇_u of the last step, before projection, shape (m,).
        forces: Last actuator forces u [N], shape (2,); torques: last τ [N·m], shape (2,).
        fault_count: Consecutive steps with non-finite input.
    """

    reference: np.ndarray
    theta: np.ndarray
    regressor: np.ndarray
    velocity_reference: np.ndarray
    errors: np.ndarray
    acceleration: np.ndarray
    adaptation_rate: np.ndarray
    forces: np.ndarray
    torques: np.ndarray
    fault_count: int


def _adapted_size(gains: SagittalCraigParams) -> int:
    return int(np.shape(gains.parameter_map)[-1]) if np.ndim(gains.parameter_map) == 2 else 0


def _parameter_map(name: str, value) -> np.ndarray:
    """P as a float array of shape (10, m), m ≥ 1 (the relation checks that it selects)."""
    try:
        p = np.array(value, dtype=float)
    except (TypeError, ValueError):
        p = np.zeros((0, 0))
    if p.ndim != 2 or p.shape[0] != THETA_SIZE or p.shape[1] == 0:
        raise gain_checks.InvalidInputError(
            f"{name}: expected shape ({THETA_SIZE}, m), m >= 1, got {p.shape}")
    return p


def _craig_relation(gains: SagittalCraigParams, where: str) -> None:
    """P is a selection of θ's entries, and the known θ is 0 where P adapts."""
    p = gains.parameter_map
    selects = np.all((p == 0.0) | (p == 1.0)) and np.all(p.sum(axis=0) == 1.0)
    if not selects or np.any(p.sum(axis=1) > 1.0):
        raise gain_checks.InvalidInputError(
            f"{where}parameter_map: must select entries of θ (columns of the identity)")
    if np.any(np.asarray(gains.known_theta)[p.sum(axis=1) == 1.0] != 0.0):
        raise gain_checks.InvalidInputError(
            f"{where}known_theta: must be 0 at the entries the law adapts")


gain_checks.rules_for(SagittalCraigParams, {
    "reference": Rule(gain_checks.part(ReferenceModelParams)),
    "position_gain": Rule(gain_checks.positive, 2),
    "velocity_gain": Rule(gain_checks.positive, 2),
    "adaptation_gain": Rule(gain_checks.non_negative, _adapted_size),
    "parameter_map": Rule(_parameter_map),
    "known_theta": Rule(gain_checks.finite, THETA_SIZE),
    "acceleration_cutoff_hz": Rule(gain_checks.positive),
    "min_inertia_det": Rule(gain_checks.positive),
    "theta_max": Rule(gain_checks.bound),
    "theta_epsilon": Rule(gain_checks.positive),
    "ankle_actuator": Rule(gain_checks.part(ActuatorGeometry)),
    "knee_actuator": Rule(gain_checks.part(ActuatorGeometry)),
}, _craig_relation)  # fmt: skip


def craig_servo_gains(nominal_inertia, stiffness, damping, lambda_p_per_s):
    """K_p, K_v per joint [1/s², 1/s] whose error dynamics have the poles of the thesis's law
    on the nominal leg (n joints).

    The thesis's closed loop D·ė_v + K_d·e_v + K_s·e = 0 (e_v = ė + Λ_p·e), linearized with
    the nominal D, has 2n poles λ: those of D·s² + (K_d + D·Λ_p)·s + K_s + K_d·Λ_p. Craig's
    ë + K_v·ė + K_p·e = 0 has, per joint, s² + K_v,j·s + K_p,j: two poles each. A complex pair
    stays together, the real poles pair in order of magnitude; the faster pairs (the larger
    |λ₁·λ₂|) go to the joints of the smaller D_jj, which the fast poles move in the thesis's
    loop too. Then K_p,j = λ₁·λ₂, K_v,j = −(λ₁ + λ₂).
    """
    d = np.asarray(nominal_inertia, dtype=float)
    n = d.shape[0]
    ks = np.diag(np.asarray(stiffness, float))
    kd = np.diag(np.asarray(damping, float))
    lam = np.diag(np.asarray(lambda_p_per_s, float))
    system = np.block([[np.zeros((n, n)), np.eye(n)],
                       [-np.linalg.solve(d, ks + kd @ lam), -np.linalg.solve(d, kd + d @ lam)]])
    poles = np.linalg.eigvals(system)
    upper = [p for p in poles if p.imag > 1e-9 * abs(p)]  # one of each complex pair
    real = sorted((p.real for p in poles if abs(p.imag) <= 1e-9 * abs(p)), key=abs)
    pairs = [(p, np.conj(p)) for p in upper] + list(zip(real[0::2], real[1::2]))
    products = np.array([float(np.real(a * b)) for a, b in pairs])
    sums = np.array([float(-np.real(a + b)) for a, b in pairs])
    by_speed = np.argsort(-products)  # the fastest pair first
    by_lightness = np.argsort(np.diag(d), kind="stable")  # the lightest joint first
    position, velocity = np.zeros(n), np.zeros(n)
    position[by_lightness], velocity[by_lightness] = products[by_speed], sums[by_speed]
    return position, velocity


def craig_adaptation_gain(nominal_inertia, thesis_gain):
    """Γ of Craig's update: the thesis's Γ times the nominal D's smallest eigenvalue [kg·m²], so
    that at M̂ = D, Γ·Wᵀ·M̂⁻¹·e_v is no faster than the thesis's Γ·Wᵀ·e_v in any direction."""
    return np.asarray(thesis_gain, float) * float(np.linalg.eigvalsh(nominal_inertia)[0])


def make_sagittal_craig_params(leg_parameters, position_gain, velocity_gain, adaptation_gain,
                               omega_n_rad_per_s, zeta, lambda_p_per_s, parameter_map=None,
                               known_theta=None, min_inertia_det=1e-6, theta_max=math.inf,
                               theta_epsilon=0.1, acceleration_cutoff_hz=ACCELERATION_CUTOFF_HZ,
                               ) -> SagittalCraigParams:  # fmt: skip
    """Validated gains; no ``parameter_map``: all 10 entries of θ adapted, none known."""
    p = np.eye(THETA_SIZE) if parameter_map is None else np.asarray(parameter_map, float)
    known = np.zeros(THETA_SIZE) if known_theta is None else known_theta
    return gain_checks.checked(SagittalCraigParams(
        reference=make_reference_params(omega_n_rad_per_s, zeta, lambda_p_per_s, 2),
        position_gain=position_gain, velocity_gain=velocity_gain,
        adaptation_gain=adaptation_gain, parameter_map=p, known_theta=known,
        acceleration_cutoff_hz=float(acceleration_cutoff_hz),
        min_inertia_det=float(min_inertia_det), theta_max=float(theta_max),
        theta_epsilon=float(theta_epsilon), ankle_actuator=leg_parameters.ankle_actuator,
        knee_actuator=leg_parameters.knee_actuator,
    ))  # fmt: skip


def sagittal_craig_initial_state(q0, theta0, dq0=(0.0, 0.0)) -> SagittalCraigState:
    """State at t = 0: q_r(0) = q(0), q̇_r(0) = q̇(0), θ_u(0) = θ0, no acceleration."""
    theta0 = np.asarray(theta0, dtype=float)
    base = sagittal_initial_state(q0, theta0, dq0, theta_size=theta0.size)
    return SagittalCraigState(
        reference=base.reference, theta=base.theta, regressor=base.regressor,
        velocity_reference=base.velocity_reference, errors=base.errors,
        acceleration=np.vstack([base.reference[:, 1], np.zeros(2)]),
        adaptation_rate=base.adaptation_rate, forces=base.forces, torques=base.torques,
        fault_count=0)  # fmt: skip


@kernel(inline="always")
def _estimate(params, j, theta_u):
    """θ̂_j = θ_known,j + (P·θ_u)_j."""
    value = params.known_theta[j]
    for c in range(theta_u.size):
        value += params.parameter_map[j, c] * theta_u[c]
    return value


@kernel(inline="always")
def _servo_acceleration(params, j, qd, dqd, ddqd, reference, errors):
    """a_j = q̈_r − K_v·ė − K_p·e of joint ``j``, with ė = e_v − Λ_p·e."""
    e = errors[j]
    de = errors[2 + j] - params.reference.lambda_p_per_s[j] * e
    ddqr = reference_acceleration(params.reference, j, qd, dqd, ddqd, reference)
    return ddqr - params.velocity_gain[j] * de - params.position_gain[j] * e


@kernel(inline="always")
def sagittal_craig_step(params, state, q, dq, qd, dqd, ddqd, dt, spare):
    """One sample of Craig et al.'s law: returns (forces u [N], new state). Allocation-free;
    the inputs of every sagittal law (``joint_laws.SAGITTAL_LAWS``)."""
    finite = all_finite(q) and all_finite(dq) and all_finite(qd) and all_finite(dqd)
    finite = finite and all_finite(ddqd) and valid_period(dt)
    trig = joint_trig(q[0], q[1])
    errors = spare.errors
    tracking_errors_into(params.reference, state.reference, q, dq, qd, dqd, ddqd, dt, 2, errors,
                         spare.velocity_reference, spare.reference)  # fmt: skip
    # q̈ ≈ the low-passed backward difference of q̇ (module docstring)
    smoothing = dt / (dt + 1.0 / (2.0 * math.pi * params.acceleration_cutoff_hz))
    for j in range(2):
        difference = (dq[j] - state.acceleration[0, j]) / dt
        spare.acceleration[0, j] = dq[j]
        spare.acceleration[1, j] = state.acceleration[1, j] + smoothing * (
            difference - state.acceleration[1, j])
    servo = (_servo_acceleration(params, 0, qd, dqd, ddqd, state.reference, errors),
             _servo_acceleration(params, 1, qd, dqd, ddqd, state.reference, errors))
    w = spare.regressor
    regressor_of_into(w, trig, dq, dq, servo)  # W(q, q̇, q̇, a): the computed torque's
    for j in range(2):
        total = 0.0
        for k in range(THETA_SIZE):
            total += w[j, k] * _estimate(params, k, state.theta)
        spare.torques[j] = total
    s2, c2 = trig[2], trig[3]
    d11, d12, d22 = inertia_of_theta(  # M̂(q): the estimates' inertia entries
        s2, c2, _estimate(params, 0, state.theta), _estimate(params, 1, state.theta),
        _estimate(params, 2, state.theta), _estimate(params, 3, state.theta))  # fmt: skip
    det = d11 * d22 - d12 * d12
    invertible = d11 > 0.0 and det >= params.min_inertia_det
    ev = errors[2:]
    filtered = (0.0, 0.0)  # M̂⁻¹·e_v
    if invertible:
        filtered = ((d22 * ev[0] - d12 * ev[1]) / det, (d11 * ev[1] - d12 * ev[0]) / det)
    accel = (spare.acceleration[1, 0], spare.acceleration[1, 1])
    regressor_of_into(w, trig, dq, dq, accel)  # W(q, q̇, q̇, q̈) of the update
    for c in range(state.theta.size):
        projected = 0.0
        for k in range(THETA_SIZE):
            projected += params.parameter_map[k, c] * (w[0, k] * filtered[0]
                                                       + w[1, k] * filtered[1])
        spare.adaptation_rate[c] = -params.adaptation_gain[c] * projected
    s1, c1 = trig[0], trig[1]
    spare.forces[0] = spare.torques[0] / moment_arm_of(c1, s1, params.ankle_actuator)  # (3.13)
    spare.forces[1] = spare.torques[1] / moment_arm_of(c2, s2, params.knee_actuator)
    projected_euler_step_into(spare.theta, state.theta, spare.adaptation_rate, dt,
                              params.theta_max, params.theta_epsilon)  # fmt: skip
    faults = 0
    finite = finite and math.isfinite(spare.forces[0] + spare.forces[1] + np.sum(spare.theta)
                                      + spare.acceleration[1, 0] + spare.acceleration[1, 1])
    if not finite:
        copy_arrays_into(state, spare)
        faults = next_fault_count(state.fault_count, False)
    new = SagittalCraigState(spare.reference, spare.theta, spare.regressor,
                             spare.velocity_reference, spare.errors, spare.acceleration,
                             spare.adaptation_rate, spare.forces, spare.torques, faults)
    return new.forces, new


@kernel(inline="always")
def sagittal_craig_logged_into(params, used, state, out):
    """q_r and q̇_r of the sample, the torques, and θ̂ in the thesis's 10 parameters."""
    for j in range(2):
        out[j] = used.reference[j, 0]
        out[2 + j] = used.reference[j, 1]
        out[4 + j] = state.torques[j]
    for k in range(THETA_SIZE):
        out[6 + k] = _estimate(params, k, state.theta)


def sagittal_craig_logged_columns(joints, state) -> tuple[tuple[str, str], ...]:
    return required_columns(joints) + theta_columns(THETA_SIZE, THETA_UNITS)


SAGITTAL_LAWS.register(SagittalCraigParams, JointLaw(
    sagittal_craig_step, sagittal_craig_logged_into, sagittal_craig_logged_columns))  # fmt: skip
