"""Adaptive and ideal joint-space impedance controllers (3.56), (3.65), (3.67)."""

import math

import numpy as np
import pytest

from adaptleg import SagittalLeg
from adaptleg.compiled import spare_state
from adaptleg.control.sagittal_adaptive import (
    make_ideal_params,
    make_sagittal_adaptive_params,
    sagittal_adaptive_step,
    sagittal_initial_state,
)
from adaptleg.models.sagittal_dynamics import forward_dynamics, mass_matrix

from integration_helpers import rk4_step

AMP = np.radians([-20.0, 30.0])  # section 3.4, at 1 rad/s (docs/design.md E8)
Q0 = np.radians([-4.0, -6.0])  # q(0) of section 3.4


def _desired(t):
    return AMP * math.sin(t), AMP * math.cos(t), -AMP * math.sin(t)


def _lyapunov(leg, params, state, q, theta_star, gamma=None):
    """(3.68): ½e_vᵀDe_v + ½eᵀK_se + ½θ̃ᵀΓ⁻¹θ̃; without Γ, (3.59)."""
    e, ev = state.errors[:2], state.errors[2:]
    value = 0.5 * ev @ mass_matrix(q, leg.parameters) @ ev + 0.5 * e @ (params.stiffness * e)
    if gamma is not None:
        tilde = state.theta - theta_star
        value += 0.5 * tilde @ (tilde / gamma)
    return value


def _closed_loop(leg, params, theta0, duration, dt, q0=Q0, offset=0.0):
    """Ideal mode: controller at the plant step, perfect sensors, ZOH on u; yields per step.

    The reference starts at q(0) + offset (the thesis: offset 0)."""
    p = leg.parameters
    state = sagittal_initial_state(q0 + offset, theta0)
    spare = spare_state(state)
    x = np.concatenate([q0, np.zeros(2)])
    zero = np.zeros(2)
    for k in range(int(round(duration / dt))):
        qd, dqd, ddqd = _desired(k * dt)
        q, dq = x[:2].copy(), x[2:].copy()
        u, new = sagittal_adaptive_step(params, state, q, dq, qd, dqd, ddqd, dt, spare)
        yield k * dt, q, new
        u = u.copy()
        x = rk4_step(
            lambda s, u=u: np.concatenate([s[2:], forward_dynamics(s[:2], s[2:], u, zero, p)]),
            x,
            dt,
        )
        state, spare = new, state


@pytest.fixture(scope="module")
def leg():
    return SagittalLeg.thor()


def test_lyapunov_function_does_not_increase(leg):
    """Along the exact closed loop, V (3.68) never rises beyond integration error (dt = 0.2 ms)."""
    params = make_sagittal_adaptive_params(leg.parameters)
    theta_star = leg.theta_star()
    gamma = params.adaptation_gain
    values = [
        _lyapunov(leg, params, s, q, theta_star, gamma)
        for _, q, s in _closed_loop(leg, params, 0.5 * theta_star, duration=4.0, dt=2e-4)
    ]
    increases = np.diff(values[1:])  # V at step k uses the errors measured at step k
    assert increases.max() <= 1e-6 * values[1]
    assert values[-1] < values[1]


def _late_error_and_lyapunov(leg, params, theta_star, gamma):
    errors, values = [], []
    for t, q, s in _closed_loop(leg, params, 0.5 * theta_star, duration=12.0, dt=1e-3):
        values.append(_lyapunov(leg, params, s, q, theta_star, gamma))
        if t > 8.0:
            errors.append(np.abs(s.errors[:2]).max())
    return max(errors), np.array(values)


def test_adaptation_sign_reduces_error_and_lyapunov(leg):
    """On the leg, exactly linear in θ* (3.38), the update law (Γ 20× the thesis's) beats fixed
    θ(0) = θ*/2 and never raises V (3.68); the same test with the law's sign flipped fails."""
    base = make_sagittal_adaptive_params(leg.parameters)
    gamma = 20 * base.adaptation_gain
    theta_star = leg.theta_star()
    err_fixed, _ = _late_error_and_lyapunov(
        leg, base._replace(adaptation_gain=np.zeros(10)), theta_star, gamma
    )

    def passes(params):
        err, values = _late_error_and_lyapunov(leg, params, theta_star, gamma)
        never_rises = np.diff(values[1:]).max() <= 1e-6 * values[1]
        return err < 0.8 * err_fixed and never_rises and values[-1] < values[1]

    assert passes(base._replace(adaptation_gain=gamma))
    with np.errstate(all="ignore"):
        assert not passes(base._replace(adaptation_gain=-gamma))


def test_ideal_controller_tracks_exponentially(leg):
    """The ideal controller (3.56), θ = θ*, drives e to zero and V (3.59) down."""
    params = make_ideal_params(make_sagittal_adaptive_params(leg.parameters))
    theta_star = leg.theta_star()
    errors, values = [], []
    for _, q, s in _closed_loop(leg, params, theta_star, 8.0, 1e-3, offset=np.array([0.1, -0.1])):
        errors.append(np.abs(s.errors[:2]).max())
        values.append(_lyapunov(leg, params, s, q, theta_star))
    assert max(errors[6000:]) < 1e-3 * errors[0]
    assert np.diff(values).max() <= 1e-6 * values[0]


def test_outputs_are_the_control_law(leg):
    """u·f_m = τ = W·θ − K_s·e − K_d·e_v, with W from the model's own regressor."""
    params = make_sagittal_adaptive_params(leg.parameters)
    theta = 0.7 * leg.theta_star()
    state = sagittal_initial_state([0.05, -0.3], theta, dq0=[0.1, 0.0])
    q, dq = np.array([0.1, -0.25]), np.array([0.3, -0.4])
    qd, dqd, ddqd = _desired(0.3)
    u, new = sagittal_adaptive_step(params, state, q, dq, qd, dqd, ddqd, 1e-3, spare_state(state))
    e, ev = new.errors[:2], new.errors[2:]
    qrv, dqrv = new.velocity_reference
    tau = leg.regressor(q, dq, qrv, dqrv) @ theta - params.stiffness * e - params.damping * ev
    np.testing.assert_allclose(new.torques, tau, rtol=1e-12)
    np.testing.assert_allclose(u * np.diag(leg.input_matrix(q)), tau, rtol=1e-12)
    np.testing.assert_array_equal(state.theta, theta)  # the step is pure


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_input_holds_output_and_theta(leg, bad):
    """A non-finite measurement: last output held, θ untouched, fault counted, then recovery."""
    params = make_sagittal_adaptive_params(leg.parameters)
    state = sagittal_initial_state([0.0, 0.0], 0.5 * leg.theta_star())
    spare = spare_state(state)
    good = (np.array([0.01, -0.02]), np.zeros(2), *_desired(0.1))
    u, state2 = sagittal_adaptive_step(params, state, *good, 1e-3, spare)
    u_good, theta_good = u.copy(), state2.theta.copy()
    for i in range(5):
        inputs = list(good)
        inputs[i] = inputs[i].copy()
        inputs[i][1] = bad
        u, held = sagittal_adaptive_step(params, state2, *inputs, 1e-3, spare_state(state2))
        np.testing.assert_array_equal(u, u_good)
        np.testing.assert_array_equal(held.theta, theta_good)
        assert held.fault_count == 1 and np.all(np.isfinite(held.theta))
    _, recovered = sagittal_adaptive_step(params, held, *good, 1e-3, spare_state(held))
    assert recovered.fault_count == 0
