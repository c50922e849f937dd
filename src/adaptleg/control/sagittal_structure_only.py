"""A structure-only adaptive law on the sagittal leg, in the spirit of Khan et al. (the thesis's
[15]: a model reference adaptive compliance controller on BERT II's arm, which "only
considers the rough structure" of the mass matrix, the Coriolis and centripetal terms and
gravity, with "simple linear differential equations" in the filtered tracking error as its
adaptation). The thesis gives no equations of it; these are ours, in the thesis's joint space
and notation (its reference model (3.29)–(3.37) and gains), and say what "structure" means:

* the law knows that τ = M·q̇_rv + C·q_rv + g has a symmetric 2 × 2 M, a 2 × 2 C and a 2-vector
  g, and nothing of how they vary with q: it adapts them as constants,
  φ = (M11, M12, M22, C11, C12, C21, C22, g1, g2), nine numbers;
* τ = M̂·q̇_rv + Ĉ·q_rv + ĝ − K_s·e − K_d·e_v = Y(q_rv, q̇_rv)·φ − K_s·e − K_d·e_v, u = B⁻¹(q)·τ,
  with Y of the velocity reference alone (no sine or cosine of q anywhere);
* φ̇ = Proj(φ, −Γ·Yᵀ·e_v): linear in e_v, the thesis's projection keeping φ bounded.

What this buys and costs: no model to derive (a leg's joint count fixes Y), and a step of a
few multiplications; but the true M(q), C(q, q̇), G(q) are not constants, so no φ* makes
Y·φ* the leg's dynamics and the Lyapunov argument of (3.68) does not go through: the
adaptation chases the dynamics along the trajectory (φ acts as a time-varying estimate, as
in Khan et al.'s compliance law), and boundedness rests on the projection. docs/design.md D27.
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
    tracking_errors_into,
)
from adaptleg.control.sagittal_adaptive import (
    sagittal_initial_state,
    with_fault_count,
)
from adaptleg.models.actuator_geometry import moment_arm_of
from adaptleg.models.parameters import ActuatorGeometry

STRUCTURE_SIZE = 9
# (name, unit) of φ's entries, in its order
STRUCTURE_LABELS = (("M11", "kg·m²"), ("M12", "kg·m²"), ("M22", "kg·m²"),
                    ("C11", "N·m·s/rad"), ("C12", "N·m·s/rad"), ("C21", "N·m·s/rad"),
                    ("C22", "N·m·s/rad"), ("g1", "N·m"), ("g2", "N·m"))  # fmt: skip


class SagittalStructureParams(NamedTuple):
    """Gains of the structure-only law and what it knows of the leg (its actuator geometry).

    Attributes:
        reference: Reference models of ankle and knee (their Λ_p that of e_v).
        stiffness: K_s diagonal [N·m/rad]; damping: K_d diagonal [N·m·s/rad].
        adaptation_gain: Γ diagonal, one per entry of φ, shape (9,).
        theta_max, theta_epsilon: Projection bound (3.75) on φ; ``inf`` disables it.
        ankle_actuator, knee_actuator: Geometry for B(q) (3.13).
    """

    reference: ReferenceModelParams
    stiffness: np.ndarray
    damping: np.ndarray
    adaptation_gain: np.ndarray
    theta_max: float
    theta_epsilon: float
    ankle_actuator: ActuatorGeometry
    knee_actuator: ActuatorGeometry


gain_checks.rules_for(SagittalStructureParams, {
    "reference": Rule(gain_checks.part(ReferenceModelParams)),
    "stiffness": Rule(gain_checks.positive, 2),
    "damping": Rule(gain_checks.positive, 2),
    "adaptation_gain": Rule(gain_checks.non_negative, STRUCTURE_SIZE),
    "theta_max": Rule(gain_checks.bound),
    "theta_epsilon": Rule(gain_checks.positive),
    "ankle_actuator": Rule(gain_checks.part(ActuatorGeometry)),
    "knee_actuator": Rule(gain_checks.part(ActuatorGeometry)),
})  # fmt: skip


def make_sagittal_structure_params(leg_parameters, stiffness, damping, adaptation_gain,
                                   omega_n_rad_per_s, zeta, lambda_p_per_s, theta_max=math.inf,
                                   theta_epsilon=0.1) -> SagittalStructureParams:  # fmt: skip
    """Validated gains."""
    return gain_checks.checked(SagittalStructureParams(
        reference=make_reference_params(omega_n_rad_per_s, zeta, lambda_p_per_s, 2),
        stiffness=stiffness, damping=damping, adaptation_gain=adaptation_gain,
        theta_max=float(theta_max), theta_epsilon=float(theta_epsilon),
        ankle_actuator=leg_parameters.ankle_actuator, knee_actuator=leg_parameters.knee_actuator,
    ))  # fmt: skip


def structure_of(mass_matrix, coriolis_matrix, gravity) -> np.ndarray:
    """φ of a symmetric M, a C and a g: (M11, M12, M22, C11, C12, C21, C22, g1, g2)."""
    m, c, g = (np.asarray(x, dtype=float) for x in (mass_matrix, coriolis_matrix, gravity))
    return np.array([m[0, 0], m[0, 1], m[1, 1], c[0, 0], c[0, 1], c[1, 0], c[1, 1], g[0], g[1]])


def sagittal_structure_initial_state(q0, phi0, dq0=(0.0, 0.0)):
    """State at t = 0: q_r(0) = q(0), q̇_r(0) = q̇(0), φ(0) = φ0 (nine values)."""
    state = sagittal_initial_state(q0, phi0, dq0, theta_size=STRUCTURE_SIZE)
    return state._replace(regressor=np.zeros((2, STRUCTURE_SIZE)))


@kernel(inline="always")
def structure_regressor_into(out, qrv, dqrv):
    """Y(q_rv, q̇_rv) (2 × 9) with Y·φ = M·q̇_rv + C·q_rv + g for φ of ``structure_of``."""
    for j in range(2):
        for k in range(STRUCTURE_SIZE):
            out[j, k] = 0.0
    out[0, 0], out[0, 1] = dqrv[0], dqrv[1]  # M11·q̇_rv1 + M12·q̇_rv2
    out[1, 1], out[1, 2] = dqrv[0], dqrv[1]  # M21·q̇_rv1 + M22·q̇_rv2
    out[0, 3], out[0, 4] = qrv[0], qrv[1]
    out[1, 5], out[1, 6] = qrv[0], qrv[1]
    out[0, 7] = 1.0
    out[1, 8] = 1.0


@kernel(inline="always")
def sagittal_structure_step(params, state, q, dq, qd, dqd, ddqd, dt, spare):
    """One sample of the structure-only law: returns (forces u [N], new state).
    Allocation-free; the inputs of every sagittal law and the thesis's law's state
    (``SagittalAdaptiveState``, from ``sagittal_structure_initial_state``)."""
    finite = all_finite(q) and all_finite(dq) and all_finite(qd) and all_finite(dqd)
    finite = finite and all_finite(ddqd) and valid_period(dt)
    errors = spare.errors
    tracking_errors_into(params.reference, state.reference, q, dq, qd, dqd, ddqd, dt, 2, errors,
                         spare.velocity_reference, spare.reference)  # fmt: skip
    w = spare.regressor
    structure_regressor_into(w, spare.velocity_reference[0], spare.velocity_reference[1])
    ev = errors[2:]
    for j in range(2):
        model = 0.0
        for k in range(STRUCTURE_SIZE):
            model += w[j, k] * state.theta[k]
        spare.torques[j] = model - params.stiffness[j] * errors[j] - params.damping[j] * ev[j]
    for k in range(STRUCTURE_SIZE):
        spare.adaptation_rate[k] = -params.adaptation_gain[k] * (w[0, k] * ev[0] + w[1, k] * ev[1])
    s1, c1 = math.sin(q[0]), math.cos(q[0])
    s2, c2 = math.sin(q[1]), math.cos(q[1])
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
def sagittal_structure_logged_into(params, used, state, out):
    """q_r and q̇_r of the sample, the torques, and φ."""
    for j in range(2):
        out[j] = used.reference[j, 0]
        out[2 + j] = used.reference[j, 1]
        out[4 + j] = state.torques[j]
    for k in range(STRUCTURE_SIZE):
        out[6 + k] = state.theta[k]


def sagittal_structure_logged_columns(joints, state) -> tuple[tuple[str, str], ...]:
    return required_columns(joints) + theta_columns(
        STRUCTURE_SIZE, tuple(unit for _, unit in STRUCTURE_LABELS))


SAGITTAL_LAWS.register(SagittalStructureParams, JointLaw(
    sagittal_structure_step, sagittal_structure_logged_into,
    sagittal_structure_logged_columns))  # fmt: skip
