"""PI force loop (4.1)–(4.2) and its gain-scheduled form (5.41)–(5.42), with saturation.

    e_f = x − x_d                                   (4.1)   x: measured force, x_d: desired
    k_p,m = min(k_p + ε·|e_f|, k_p,max)             (5.42)  (ε = 0: the plain PI of (4.2))
    u = k_p,m·e_f + k_I·∫e_f dt                     (4.2), (5.41)  u: motor current command

The gains are the thesis's, positive, with e_f = x − x_d: that only stabilizes with the thesis
hardware's sign between current and measured force, which belongs to the actuator/sensor
configuration (docs/design.md E7), not here.

Discretization: the integral includes the current sample (∫ ← ∫ + e_f·dt, then u). The output is
clipped to [output_min, output_max] (default ±12 A, the AZBDC12A8's peak current) with
conditional-integration anti-windup; ``output_limits=None`` gives the thesis's unsaturated law.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from adaptleg.compiled import kernel
from adaptleg.config import shown
from adaptleg.control import gain_checks
from adaptleg.control.gain_checks import Rule
from adaptleg.control.nonfinite import next_fault_count, valid_period
from adaptleg.control.saturation import integration_allowed, saturate

DRIVE_PEAK_CURRENT_A = 12.0  # AMC AZBDC12A8 datasheet: 12 A peak, 6 A continuous


class ForcePIParams(NamedTuple):
    """Gains of (4.2) / (5.41)–(5.42) and the output limits.

    Attributes:
        kp: k_p, nominal proportional gain [output/force unit].
        ki: k_I, integral gain [output/(force unit·s)].
        kp_slope: ε of (5.42) [output/force unit²] (0: plain PI).
        kp_max: Saturation of k_p,m (5.4.3) (inf: none).
        output_min, output_max: Output limits (±inf: the thesis's unsaturated law).
    """

    kp: float
    ki: float
    kp_slope: float
    kp_max: float
    output_min: float
    output_max: float


class ForcePIState(NamedTuple):
    """Integral ∫e_f dt, last output, consecutive faults."""

    integral: float
    output: float
    fault_count: int


def make_force_pi_params(
    kp: float,
    ki: float,
    kp_slope: float = 0.0,
    kp_max: float = math.inf,
    output_limits=(-DRIVE_PEAK_CURRENT_A, DRIVE_PEAK_CURRENT_A),
) -> ForcePIParams:
    """Validated PI gains; ``kp_slope > 0`` gives the gain-scheduled PI of (5.41)–(5.42)."""
    low, high = gain_checks.output_limits("output_limits", output_limits)
    return gain_checks.checked(ForcePIParams(kp, ki, kp_slope, kp_max, low, high))


def _force_pi_relation(gains: ForcePIParams, where: str) -> None:
    if gains.kp_max < gains.kp:
        raise gain_checks.InvalidInputError(f"{where}kp_max = {shown(gains.kp_max)}: must be "
                                            f">= kp = {shown(gains.kp)}")  # fmt: skip
    gain_checks.ordered_limits(gains, where, "output_min", "output_max")


gain_checks.rules_for(ForcePIParams, {
    "kp": Rule(gain_checks.non_negative),
    "ki": Rule(gain_checks.non_negative),
    "kp_slope": Rule(gain_checks.non_negative),
    "kp_max": Rule(gain_checks.bound),
    "output_min": Rule(gain_checks.limit),
    "output_max": Rule(gain_checks.limit),
}, _force_pi_relation)  # fmt: skip


def force_pi_initial_state() -> ForcePIState:
    """Zero integral and output."""
    return ForcePIState(0.0, 0.0, 0)


@kernel
def force_pi_step(params, state, measured, desired, dt, spare):
    """One sample of (4.1)–(4.2) / (5.41)–(5.42): returns (output, new state). The state holds
    no arrays: ``spare`` (the common signature's) is not written."""
    if not (math.isfinite(measured - desired) and valid_period(dt)):
        return _held(state)
    error = measured - desired  # (4.1)
    kp = min(params.kp + params.kp_slope * abs(error), params.kp_max)  # (5.42)
    integral = state.integral + error * dt
    output, side = saturate(kp * error + params.ki * integral, params.output_min, params.output_max)
    if not integration_allowed(side, params.ki * error):
        integral = state.integral
        output, _ = saturate(
            kp * error + params.ki * integral, params.output_min, params.output_max
        )
    if not math.isfinite(output):  # finite inputs that overflowed
        return _held(state)
    return output, ForcePIState(integral, output, 0)


@kernel(inline="always")
def _held(state):
    """(output, state) of a fault: the last output and the integral frozen, one more fault."""
    return state.output, ForcePIState(
        state.integral, state.output, next_fault_count(state.fault_count, False)
    )
