"""Single-pole low-pass filter (the software filter of 5.4.4) and the backward difference.

Low-pass: y⁺ = y + α·(x − y) with α = 1 − e^{−2π·f_c·dt}, the exact discretization of
ẏ = 2π·f_c·(x − y) for x held over dt; the first sample initializes y = x.
Backward difference: (x_k − x_{k−1})/dt, zero on the first sample: the naive derivative the
AIVSDE is compared with (5.4.2).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from adaptleg.compiled import kernel
from adaptleg.control import gain_checks
from adaptleg.control.nonfinite import next_fault_count, valid_period


class LowPassParams(NamedTuple):
    """Cutoff frequency f_c [Hz]."""

    cutoff_hz: float


class FilterState(NamedTuple):
    """Last input/output, whether a sample was seen, consecutive faults."""

    value: float
    output: float
    primed: bool
    fault_count: int


class BackwardDifferenceParams(NamedTuple):
    """The backward difference has no gains (the common signature's first argument)."""


def make_low_pass_params(cutoff_hz: float) -> LowPassParams:
    """Validated cutoff."""
    return gain_checks.checked(LowPassParams(cutoff_hz))


gain_checks.rules_for(LowPassParams, {"cutoff_hz": gain_checks.Rule(gain_checks.positive)})


def filter_initial_state() -> FilterState:
    """No sample seen yet."""
    return FilterState(0.0, 0.0, False, 0)


@kernel
def low_pass_step(params, state, x, dt, spare):
    """One sample of the single-pole filter: returns (y, new state); ``spare`` is not written
    (the state holds no arrays)."""
    if not (math.isfinite(x) and valid_period(dt)):
        return state.output, FilterState(
            state.value, state.output, state.primed, next_fault_count(state.fault_count, False)
        )
    if not state.primed:
        return x, FilterState(x, x, True, 0)
    alpha = -math.expm1(-2.0 * math.pi * params.cutoff_hz * dt)
    y = state.output + alpha * (x - state.output)
    return y, FilterState(x, y, True, 0)


@kernel
def backward_difference_step(params, state, x, dt, spare):
    """(x_k − x_{k−1})/dt: returns (derivative, new state); ``params`` is a
    ``BackwardDifferenceParams`` (it has none), ``spare`` is not written."""
    if not (math.isfinite(x) and valid_period(dt)):
        return state.output, FilterState(
            state.value, state.output, state.primed, next_fault_count(state.fault_count, False)
        )
    derivative = (x - state.value) / dt if state.primed else 0.0
    return derivative, FilterState(x, derivative, True, 0)
