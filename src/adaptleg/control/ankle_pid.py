"""High-gain PID of the 2-DOF ankle (pitch, roll), (5.36), with the current mixing (5.37).

    e_A = q − q_d (pitch, roll)                                     (5.4.1)
    u = k_P·e_A + k_I·∫e_A dt + k_D·de_A/dt                          (5.36)
    i_1 = −(u_p + u_r),  i_2 = −(u_p − u_r)                          (5.37)

Discretization: the integral includes the current sample; the derivative is the backward
difference of e_A through a first-order low-pass of time constant τ_D (exact for a held input,
α = 1 − e^{−dt/τ_D}; τ_D = 0 is no filter), zero on the first sample. The motor currents are
clipped (default ±12 A) with anti-windup: the integrators hold when their step would push a
saturated current further past its limit.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.control import gain_checks
from adaptleg.control.force_pi import DRIVE_PEAK_CURRENT_A
from adaptleg.control.gain_checks import Rule
from adaptleg.control.nonfinite import all_finite, next_fault_count, valid_period
from adaptleg.control.saturation import integration_allowed, saturate


class AnklePIDParams(NamedTuple):
    """Diagonal gains for (pitch, roll) [A/rad, A/(rad·s), A·s/rad], filter, current limits."""

    kp: np.ndarray
    ki: np.ndarray
    kd: np.ndarray
    derivative_time_constant_s: float
    current_min: float
    current_max: float


class AnklePIDState(NamedTuple):
    """Integrals, previous error, filtered derivative (each (2,)), currents (2,), faults."""

    integral: np.ndarray
    previous_error: np.ndarray
    derivative: np.ndarray
    currents: np.ndarray
    primed: bool
    fault_count: int


def make_ankle_pid_params(
    kp,
    ki,
    kd,
    derivative_time_constant_s: float = 0.005,
    current_limits=(-DRIVE_PEAK_CURRENT_A, DRIVE_PEAK_CURRENT_A),
) -> AnklePIDParams:
    """Validated PID gains for (pitch, roll); scalars apply to both axes."""
    low, high = gain_checks.output_limits("current_limits", current_limits)
    return gain_checks.checked(AnklePIDParams(kp, ki, kd, derivative_time_constant_s, low, high))


gain_checks.rules_for(AnklePIDParams, {
    "kp": Rule(gain_checks.non_negative, 2),
    "ki": Rule(gain_checks.non_negative, 2),
    "kd": Rule(gain_checks.non_negative, 2),
    "derivative_time_constant_s": Rule(gain_checks.non_negative),
    "current_min": Rule(gain_checks.limit),
    "current_max": Rule(gain_checks.limit),
}, lambda gains, where: gain_checks.ordered_limits(gains, where, "current_min", "current_max"))


def ankle_pid_initial_state() -> AnklePIDState:
    """Zero integrals; the derivative starts on the second sample."""
    return AnklePIDState(np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2), False, 0)


@kernel
def mix_currents(u_pitch, u_roll):
    """Motor currents of the two ankle actuators from the pitch and roll inputs, (5.37)."""
    return -(u_pitch + u_roll), -(u_pitch - u_roll)


@kernel
def ankle_pid_step(params, state, q, qd, dt, spare):
    """One sample of (5.36)–(5.37): returns (currents [A] (2,), new state). Allocation-free.

    Args:
        q, qd: Measured and desired (pitch, roll) [rad], shape (2,).
    """
    if not (all_finite(q) and all_finite(qd) and valid_period(dt)):
        spare.integral[:] = state.integral
        spare.previous_error[:] = state.previous_error
        spare.derivative[:] = state.derivative
        spare.currents[:] = state.currents
        return spare.currents, AnklePIDState(
            spare.integral, spare.previous_error, spare.derivative, spare.currents, state.primed,
            next_fault_count(state.fault_count, False),
        )  # fmt: skip
    tau = params.derivative_time_constant_s
    alpha = 1.0 if tau == 0.0 else -math.expm1(-dt / tau)
    error = spare.previous_error  # becomes this sample's error
    for i in range(2):
        e = q[i] - qd[i]
        raw = (e - state.previous_error[i]) / dt if state.primed else 0.0
        spare.derivative[i] = state.derivative[i] + alpha * (raw - state.derivative[i])
        error[i] = e
        spare.integral[i] = state.integral[i] + e * dt
    i1, i2, side1, side2 = _currents(params, error, spare.integral, spare.derivative)
    step1, step2 = mix_currents(params.ki[0] * error[0] * dt, params.ki[1] * error[1] * dt)
    if not (integration_allowed(side1, step1) and integration_allowed(side2, step2)):
        spare.integral[:] = state.integral
        i1, i2, _, _ = _currents(params, error, spare.integral, spare.derivative)
    spare.currents[0] = i1
    spare.currents[1] = i2
    new = AnklePIDState(spare.integral, error, spare.derivative, spare.currents, True, 0)
    return spare.currents, new


@kernel
def _currents(params, error, integral, derivative):
    """(5.36) per axis, mixed by (5.37) and clipped: (i1, i2, side1, side2)."""
    u_pitch = params.kp[0] * error[0] + params.ki[0] * integral[0] + params.kd[0] * derivative[0]
    u_roll = params.kp[1] * error[1] + params.ki[1] * integral[1] + params.kd[1] * derivative[1]
    c1, c2 = mix_currents(u_pitch, u_roll)
    i1, side1 = saturate(c1, params.current_min, params.current_max)
    i2, side2 = saturate(c2, params.current_min, params.current_max)
    return i1, i2, side1, side2
