"""Ankle pitch/roll PID (5.36) with current mixing (5.37)."""

import math

import numpy as np
import pytest

from adaptleg.compiled import spare_state
from adaptleg.control.ankle_pid import (
    ankle_pid_initial_state,
    ankle_pid_step,
    make_ankle_pid_params,
    mix_currents,
)

DT = 1e-3


def _step(params, state, q, qd=(0.0, 0.0)):
    return ankle_pid_step(
        params, state, np.asarray(q, float), np.asarray(qd, float), DT, spare_state(state)
    )


def test_mixing():
    """(5.37): pitch drives both currents alike, roll drives them oppositely."""
    assert mix_currents(2.0, 0.0) == (-2.0, -2.0)
    assert mix_currents(0.0, 1.5) == (-1.5, 1.5)


def test_proportional_action_and_sign():
    """e = q − q_d (5.4.1) through k_P and the mixing: a pitch error gives equal currents."""
    params = make_ankle_pid_params(kp=(3.0, 5.0), ki=0.0, kd=0.0, current_limits=None)
    currents, _ = _step(params, ankle_pid_initial_state(), q=(0.1, 0.0), qd=(0.0, 0.0))
    np.testing.assert_allclose(currents, [-0.3, -0.3])
    currents, _ = _step(params, ankle_pid_initial_state(), q=(0.0, 0.02))
    np.testing.assert_allclose(currents, [-0.1, 0.1])


def test_filtered_derivative_of_a_ramp():
    """For e = v·t the filtered derivative is 0 on the first sample and tends to v."""
    params = make_ankle_pid_params(
        kp=0.0, ki=0.0, kd=1.0, derivative_time_constant_s=0.01, current_limits=None
    )
    state, v = ankle_pid_initial_state(), 0.5
    currents, state = _step(params, state, q=(0.0, 0.0))
    assert currents[0] == 0.0
    for k in range(1, 200):
        currents, state = _step(params, state, q=(v * k * DT, 0.0))
    assert state.derivative[0] == pytest.approx(v, rel=1e-6)
    assert currents[0] == pytest.approx(-v, rel=1e-6)


def test_integral_does_not_wind_up_when_saturated():
    """A large constant error saturates the currents; the integrals then stop."""
    params = make_ankle_pid_params(kp=10.0, ki=50.0, kd=0.0, current_limits=(-2.0, 2.0))
    state = ankle_pid_initial_state()
    history = []
    for _ in range(500):
        currents, state = _step(params, state, q=(0.5, 0.0))
        history.append(state.integral[0])
    assert np.all(np.abs(currents) == 2.0)
    assert history[-1] == history[10]


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_input_holds(bad):
    """A non-finite angle: currents held, integrals untouched, fault counted."""
    params = make_ankle_pid_params(kp=3.0, ki=1.0, kd=0.1)
    currents, state = _step(params, ankle_pid_initial_state(), q=(0.1, 0.02))
    held, state2 = _step(params, state, q=(bad, 0.0))
    np.testing.assert_array_equal(held, currents)
    np.testing.assert_array_equal(state2.integral, state.integral)
    assert state2.fault_count == 1
