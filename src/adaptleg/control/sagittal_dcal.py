"""Sadegh and Horowitz's desired compensation adaptation law (DCAL) on the sagittal leg: the
thesis's chapter 1 names it ([23]: N. Sadegh, R. Horowitz, "Stability and robustness analysis of
a class of adaptive controllers for robotic manipulators", IJRR 9(3), 1990) without its
equations; here it is in the thesis's notation, reparameterization (3.54), (3.55) and reference
model (3.29)–(3.37), so that it differs from the thesis's law (3.65) in one thing only: the
regressor is evaluated on the trajectory the leg is to follow, not on the measured state.

The trajectory to follow is the reference model's q_r (the plan filtered by (3.29), from q(0)),
whose q̇_r and q̈_r = −ω_n²·q_r − 2ζω_n·q̇_r + r (3.32) are known ahead like the plan's:

    W_d = W(q_r, q̇_r, q̇_r, q̈_r),   so that W_d·θ* = D(q_r)·q̈_r + C(q_r, q̇_r)·q̇_r + G(q_r)
    e = q − q_r,   e_v = ė + Λ_p·e                            (3.35), (3.37): the filtered error
    τ = W_d·θ − K_s·e − K_d·e_v − k_a·‖e‖²·e_v,   u = B⁻¹(q)·τ   (3.13)
    θ̇ = Proj(θ, −Γ·W_dᵀ·e_v)                                 (3.76)

W_d depends on the plan only, so it can be computed ahead (or on another core) and costs the
loop nothing; that is what DCAL was for. The price: W(q, …)·θ* − W_d·θ* is no longer zero off
the reference. Sadegh and Horowitz bound that mismatch by terms linear and quadratic in ‖e‖
(the quadratic part from the Coriolis and gravity terms' curvature); the cubic feedback
k_a·‖e‖²·e_v dominates the quadratic part for a large enough k_a, and K_s, K_d large enough
against the linear part and the reference's bounded rates make V = ½e_vᵀD·e_v + ½eᵀK_s·e +
½θ̃ᵀΓ⁻¹θ̃ decrease, so e → 0.

Gains (docs/design.md, D25): the thesis's K_s, K_d, Λ_p, reference model and Γ; k_a per joint
such that the cubic term equals the linear damping K_d at ‖e‖ = ``DCAL_CROSSOVER_RAD``.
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
from adaptleg.control.sagittal_adaptive import THETA_UNITS, with_fault_count
from adaptleg.models.actuator_geometry import moment_arm_of
from adaptleg.models.parameters import ActuatorGeometry
from adaptleg.models.regressor import THETA_SIZE, regressor_of_into
from adaptleg.models.sagittal_dynamics import joint_trig

# The error at which the cubic feedback k_a·‖e‖²·s is as strong as the linear K_d·s: 5°, five
# times the ±1° the sagittal scenarios judge tracking by. Inside the band a run is judged in,
# the law is the linear one the thesis's gains were chosen for; outside it, where the mismatch
# of W_d grows with ‖e‖², the cubic term takes over (module docstring).
DCAL_CROSSOVER_RAD = math.radians(5.0)


class SagittalDcalParams(NamedTuple):
    """Gains of DCAL on the sagittal leg and what it knows of the leg (its actuator geometry).

    Attributes:
        reference: Reference models of ankle and knee (their Λ_p that of e_v).
        stiffness: K_s diagonal [N·m/rad]; damping: K_d diagonal [N·m·s/rad].
        error_gain: k_a per joint [N·m·s/rad³] (the cubic feedback).
        adaptation_gain: Γ diagonal, shape (10,).
        theta_max, theta_epsilon: Projection bound (3.75); ``inf`` disables projection.
        ankle_actuator, knee_actuator: Geometry for B(q) (3.13).
    """

    reference: ReferenceModelParams
    stiffness: np.ndarray
    damping: np.ndarray
    error_gain: np.ndarray
    adaptation_gain: np.ndarray
    theta_max: float
    theta_epsilon: float
    ankle_actuator: ActuatorGeometry
    knee_actuator: ActuatorGeometry


gain_checks.rules_for(SagittalDcalParams, {
    "reference": Rule(gain_checks.part(ReferenceModelParams)),
    "stiffness": Rule(gain_checks.positive, 2),
    "damping": Rule(gain_checks.positive, 2),
    "error_gain": Rule(gain_checks.non_negative, 2),
    "adaptation_gain": Rule(gain_checks.non_negative, THETA_SIZE),
    "theta_max": Rule(gain_checks.bound),
    "theta_epsilon": Rule(gain_checks.positive),
    "ankle_actuator": Rule(gain_checks.part(ActuatorGeometry)),
    "knee_actuator": Rule(gain_checks.part(ActuatorGeometry)),
})  # fmt: skip


def make_sagittal_dcal_params(leg_parameters, stiffness, damping, adaptation_gain,
                              omega_n_rad_per_s, zeta, lambda_p_per_s, theta_max=math.inf,
                              theta_epsilon=0.1,
                              crossover_rad=DCAL_CROSSOVER_RAD) -> SagittalDcalParams:
    """Validated gains; k_a = K_d / ``crossover_rad``² per joint (module docstring)."""
    damping = np.asarray(damping, dtype=float)
    return gain_checks.checked(SagittalDcalParams(
        reference=make_reference_params(omega_n_rad_per_s, zeta, lambda_p_per_s, 2),
        stiffness=np.asarray(stiffness, dtype=float), damping=damping,
        error_gain=damping / crossover_rad**2,
        adaptation_gain=np.asarray(adaptation_gain, dtype=float), theta_max=float(theta_max),
        theta_epsilon=float(theta_epsilon), ankle_actuator=leg_parameters.ankle_actuator,
        knee_actuator=leg_parameters.knee_actuator,
    ))  # fmt: skip


@kernel(inline="always")
def sagittal_dcal_step(params, state, q, dq, qd, dqd, ddqd, dt, spare):
    """One sample of DCAL: returns (forces u [N], new state). Allocation-free; the inputs of
    every sagittal law (``joint_laws.SAGITTAL_LAWS``), and the state of the thesis's law
    (``SagittalAdaptiveState``, from ``sagittal_initial_state``): the regressor its W_d, the
    errors e and e_v of q_r."""
    finite = all_finite(q) and all_finite(dq) and all_finite(qd) and all_finite(dqd)
    finite = finite and all_finite(ddqd) and valid_period(dt)
    errors = spare.errors
    tracking_errors_into(params.reference, state.reference, q, dq, qd, dqd, ddqd, dt, 2, errors,
                         spare.velocity_reference, spare.reference)  # fmt: skip
    # q_r, q̇_r, q̈_r of this sample: the reference model's, which no measurement reaches
    # (tuples: the step allocates nothing)
    qr = (state.reference[0, 0], state.reference[1, 0])
    dqr = (state.reference[0, 1], state.reference[1, 1])
    ddqr = (reference_acceleration(params.reference, 0, qd, dqd, ddqd, state.reference),
            reference_acceleration(params.reference, 1, qd, dqd, ddqd, state.reference))
    w = spare.regressor
    regressor_of_into(w, joint_trig(qr[0], qr[1]), dqr, dqr, ddqr)  # W_d
    e, ev = errors[:2], errors[2:]
    squared = e[0] * e[0] + e[1] * e[1]
    for j in range(2):
        compensation = 0.0
        for k in range(THETA_SIZE):
            compensation += w[j, k] * state.theta[k]
        spare.torques[j] = (compensation - params.stiffness[j] * e[j]
                            - (params.damping[j] + params.error_gain[j] * squared) * ev[j])
    for k in range(THETA_SIZE):
        spare.adaptation_rate[k] = -params.adaptation_gain[k] * (w[0, k] * ev[0] + w[1, k] * ev[1])
    trig = joint_trig(q[0], q[1])
    s1, c1, s2, c2 = trig[0], trig[1], trig[2], trig[3]
    spare.forces[0] = spare.torques[0] / moment_arm_of(c1, s1, params.ankle_actuator)  # (3.13)
    spare.forces[1] = spare.torques[1] / moment_arm_of(c2, s2, params.knee_actuator)
    projected_euler_step_into(spare.theta, state.theta, spare.adaptation_rate, dt,
                              params.theta_max, params.theta_epsilon)  # fmt: skip
    faults = 0
    finite = finite and math.isfinite(spare.forces[0] + spare.forces[1] + np.sum(spare.theta))
    if not finite:
        copy_arrays_into(state, spare)
        faults = next_fault_count(state.fault_count, False)
    new = with_fault_count(spare, faults)
    return new.forces, new


@kernel(inline="always")
def sagittal_dcal_logged_into(params, used, state, out):
    """q_r and q̇_r of the sample (the reference ``used`` tracked), the torques, and θ."""
    for j in range(2):
        out[j] = used.reference[j, 0]
        out[2 + j] = used.reference[j, 1]
        out[4 + j] = state.torques[j]
    for k in range(THETA_SIZE):
        out[6 + k] = state.theta[k]


def sagittal_dcal_logged_columns(joints, state) -> tuple[tuple[str, str], ...]:
    return required_columns(joints) + theta_columns(THETA_SIZE, THETA_UNITS)


SAGITTAL_LAWS.register(SagittalDcalParams, JointLaw(
    sagittal_dcal_step, sagittal_dcal_logged_into, sagittal_dcal_logged_columns))  # fmt: skip
