"""Knee adaptive torque controller (5.13)-(5.28) on the knee model (5.7)."""

import math

import numpy as np
import pytest

from adaptleg import SagittalLeg
from adaptleg.compiled import spare_state
from adaptleg.control.knee_adaptive import (
    knee_adaptive_step,
    knee_initial_state,
    make_knee_adaptive_params,
)
from adaptleg.models.actuator_geometry import moment_arm
from adaptleg.models.knee_model import knee_angular_acceleration, knee_velocity_cross_momentum

from integration_helpers import rk4_step

G = 9.81
AMP, W = math.radians(20.0), 0.5  # section 5.3: 20° cosine at 0.5 rad/s
ZERO2 = np.zeros(2)


@pytest.fixture(scope="module")
def setup():
    leg = SagittalLeg.thor()
    model = leg.description.knee_model  # J = 1.7346, l_cm2 = (0.0074, 0.3838), m = 10.765
    params = make_knee_adaptive_params(
        leg.parameters.knee_actuator,
        stiffness=30.0,
        damping=10.0,
        adaptation_gain=(300.0, 100.0, 0.1),
        lambda_p_per_s=0.5,
    )  # fmt: skip  (the gains of 5.3)
    weight = model.mass_kg * G
    theta_star = np.array([weight * model.com_x_m, -weight * model.com_y_m, model.inertia_kg_m2])
    return leg, model, params, theta_star


def _lyapunov(model, params, state, theta_star):
    """(5.31) with the true J."""
    tilde = state.theta - theta_star
    return (
        0.5 * model.inertia_kg_m2 * state.velocity_error**2
        + 0.5 * params.stiffness * state.error**2
        + 0.5 * np.sum(tilde**2 / params.adaptation_gain)
    )


def _closed_loop(setup, params, theta0, duration=20.0, dt=1e-3):
    """The fixed-shin plant of 5.3 (v_K = 0, q1 = 0), controller at the plant step."""
    leg, model, _, _ = setup
    geometry = leg.parameters.knee_actuator
    x = np.array([0.05, 0.0])  # φ(0) = 0.05 rad, φ̇(0) = 0
    state = knee_initial_state(x[0], theta0)
    spare = spare_state(state)
    for k in range(int(round(duration / dt))):
        t = k * dt
        qd, dqd, ddqd = (
            AMP * math.cos(W * t),
            -AMP * W * math.sin(W * t),
            -AMP * W * W * math.cos(W * t),
        )
        force, new = knee_adaptive_step(
            params, state, 0.0, x[0], 0.0, x[1], ZERO2, qd, dqd, ddqd, dt, spare
        )
        yield t, new

        def f(s, force=force):
            alpha = knee_angular_acceleration(s[0], s[1], s[0], force, ZERO2, model, geometry, G)
            return np.array([s[1], alpha])

        x = rk4_step(f, x, dt)
        state, spare = new, state


def test_ideal_parameters_track(setup):
    """With θ = θ* and no adaptation the closed loop of (5.7) follows the reference."""
    _, _, params, theta_star = setup
    fixed = params._replace(adaptation_gain=np.zeros(3))
    errors = [abs(s.error) for t, s in _closed_loop(setup, fixed, theta_star, 10.0) if t > 2.0]
    assert max(errors) < math.radians(0.01)


def test_lyapunov_derivative_non_positive_and_thesis_accuracy(setup):
    """From θ(0) of 5.3, V (5.31) never rises, and |e| stays near the thesis's ±0.2°
    (this reproduction: 0.206° at t ≈ 11.2 s, the same at 1 ms and 0.2 ms steps)."""
    _, model, params, theta_star = setup
    values, errors = [], []
    for _, s in _closed_loop(setup, params, np.array([0.9, -45.0, 1.9])):
        values.append(_lyapunov(model, params, s, theta_star))
        errors.append(abs(s.error))
    assert np.diff(values[1:]).max() <= 1e-6 * values[1]
    assert math.degrees(max(errors)) < 0.21


def test_knee_velocity_term_is_v_cross_p(setup):
    """With θ = θ*, the optional term adds exactly (v_K × P)/f_m(q2) of the knee model."""
    leg, model, params, theta_star = setup
    q1, q2, dq1, dq2 = 0.2, -0.6, 0.4, -0.9
    v_knee = np.array([-0.3, 0.12])
    state = knee_initial_state(q2, theta_star)
    args = (q1, q2, dq1, dq2, v_knee, -0.5, 0.0, 0.0, 1e-3)
    without, _ = knee_adaptive_step(params, state, *args, spare_state(state))
    with_term = params._replace(use_knee_velocity_term=True)
    force, _ = knee_adaptive_step(with_term, state, *args, spare_state(state))
    cross = knee_velocity_cross_momentum(q1 + q2, dq1 + dq2, v_knee, model)
    assert (force - without) * moment_arm(q2, leg.parameters.knee_actuator) == pytest.approx(
        cross, rel=1e-12
    )


@pytest.mark.parametrize("position", range(7))
def test_non_finite_input_holds(setup, position):
    """Any non-finite input: force held, θ untouched, fault counted."""
    _, _, params, theta_star = setup
    state = knee_initial_state(0.0, theta_star)
    args = [0.0, -0.1, 0.0, 0.2, ZERO2, -0.2, 0.0, 0.0]
    force, good = knee_adaptive_step(params, state, *args, 1e-3, spare_state(state))
    args[position if position < 4 else position + 1] = math.nan
    held_force, held = knee_adaptive_step(params, good, *args, 1e-3, spare_state(good))
    assert held_force == force and held.fault_count == 1
    np.testing.assert_array_equal(held.theta, good.theta)
