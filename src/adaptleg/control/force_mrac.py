"""Direct MRAC force loop on a first-order actuator model, (4.3)–(4.18).

    ẋ_r = a_m·x_r + b_m·r          (4.3)   reference model, a_m < 0 (docs/design.md E9)
    u = θ_x·x + θ_r·r              (4.12)  e = x − x_r (4.8)
    θ̇_x = −γ_x·sign(b)·x·e,  θ̇_r = −γ_r·sign(b)·r·e        (4.17)–(4.18)

r is the desired force. Discretization: output with θ_k, forward-Euler update of θ, exact
reference model with r held. Saturation (default ±12 A) with anti-windup: while the output is
saturated, the adaptation step is skipped when it would push the output further past the limit.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from adaptleg.compiled import kernel
from adaptleg.control import gain_checks
from adaptleg.control.force_pi import DRIVE_PEAK_CURRENT_A
from adaptleg.control.gain_checks import Rule
from adaptleg.control.linear_discretization import zoh_1x1
from adaptleg.control.nonfinite import next_fault_count, valid_period
from adaptleg.control.saturation import integration_allowed, saturate


class MRACParams(NamedTuple):
    """Reference model, adaptation gains, sign of b, output limits."""

    a_m: float
    b_m: float
    gamma_x: float
    gamma_r: float
    sign_b: float
    output_min: float
    output_max: float


class MRACState(NamedTuple):
    """x_r, θ_x, θ_r, last output, consecutive faults."""

    reference: float
    theta_x: float
    theta_r: float
    output: float
    fault_count: int


def make_mrac_params(
    a_m: float,
    b_m: float,
    gamma_x: float,
    gamma_r: float,
    sign_b: float = 1.0,
    output_limits=(-DRIVE_PEAK_CURRENT_A, DRIVE_PEAK_CURRENT_A),
) -> MRACParams:
    """Validated MRAC gains (4.3), (4.17)–(4.18); a_m must be < 0 (docs/design.md E9)."""
    low, high = gain_checks.output_limits("output_limits", output_limits)
    return gain_checks.checked(MRACParams(a_m, b_m, gamma_x, gamma_r, sign_b, low, high))


gain_checks.rules_for(MRACParams, {
    "a_m": Rule(gain_checks.negative),  # a stable reference model (4.3)
    "b_m": Rule(gain_checks.finite),
    "gamma_x": Rule(gain_checks.non_negative),
    "gamma_r": Rule(gain_checks.non_negative),
    "sign_b": Rule(gain_checks.sign),
    "output_min": Rule(gain_checks.limit),
    "output_max": Rule(gain_checks.limit),
}, lambda gains, where: gain_checks.ordered_limits(gains, where, "output_min", "output_max"))


def mrac_initial_state(x0: float = 0.0, theta_x0: float = 0.0, theta_r0: float = 0.0) -> MRACState:
    """x_r(0) = x(0) and the initial gains (zero in 4.4.1)."""
    return MRACState(float(x0), float(theta_x0), float(theta_r0), 0.0, 0)


@kernel
def mrac_step(params, state, measured, desired, dt, spare):
    """One sample of (4.3)–(4.18): returns (output, new state). The state holds no arrays:
    ``spare`` (the common signature's) is not written."""
    if not (math.isfinite(measured - desired) and valid_period(dt)):
        return _held(state)
    x, r = measured, desired
    error = x - state.reference  # (4.8)
    output, side = saturate(
        state.theta_x * x + state.theta_r * r, params.output_min, params.output_max
    )  # (4.12)
    d_theta_x = -params.gamma_x * params.sign_b * x * error * dt
    d_theta_r = -params.gamma_r * params.sign_b * r * error * dt
    theta_x, theta_r = state.theta_x, state.theta_r
    if integration_allowed(side, d_theta_x * x + d_theta_r * r):
        theta_x += d_theta_x
        theta_r += d_theta_r
    phi, gamma = zoh_1x1(params.a_m, params.b_m, dt)
    reference = phi * state.reference + gamma * r  # (4.3)
    if not math.isfinite(output + theta_x + theta_r + reference):  # finite inputs overflowed
        return _held(state)
    return output, MRACState(reference, theta_x, theta_r, output, 0)


@kernel(inline="always")
def _held(state):
    """(output, state) of a fault: the last output, gains and reference frozen, one more fault."""
    return state.output, MRACState(
        state.reference, state.theta_x, state.theta_r, state.output,
        next_fault_count(state.fault_count, False),
    )  # fmt: skip
