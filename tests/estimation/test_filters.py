"""Single-pole low-pass filter and backward difference."""

import math

import pytest

from adaptleg.estimation.filters import (
    BackwardDifferenceParams,
    backward_difference_step,
    filter_initial_state,
    low_pass_step,
    make_low_pass_params,
)

START = filter_initial_state()  # the steps' spare too: their states hold no arrays
NONE = BackwardDifferenceParams()

def test_low_pass_step_response_is_exact():
    """A unit step: y_k = 1 − e^{−2π·f_c·k·dt} at every sample."""
    params, dt = make_low_pass_params(5.0), 1e-3
    y, state = low_pass_step(params, START, 0.0, dt, START)
    for k in range(1, 500):
        y, state = low_pass_step(params, state, 1.0, dt, state)
        assert y == pytest.approx(1 - math.exp(-2 * math.pi * 5.0 * k * dt), abs=1e-12)


def test_backward_difference_of_ramp():
    """(x_k − x_{k−1})/dt of a ramp is its slope, 0 on the first sample."""
    d, state = backward_difference_step(NONE, START, 1.0, 0.01, START)
    assert d == 0.0
    for k in range(1, 10):
        d, state = backward_difference_step(NONE, state, 1.0 + 3.0 * k * 0.01, 0.01, state)
        assert d == pytest.approx(3.0)


def test_non_finite_holds():
    """NaN in: the last output out, fault counted."""
    params = make_low_pass_params(5.0)
    y, state = low_pass_step(params, START, 2.0, 1e-3, START)
    held, state2 = low_pass_step(params, state, math.inf, 1e-3, state)
    assert held == y and state2.fault_count == 1
    d, bstate = backward_difference_step(NONE, START, 1.0, 1e-3, START)
    held, bstate2 = backward_difference_step(NONE, bstate, math.nan, 1e-3, bstate)
    assert held == d and bstate2.fault_count == 1
