"""The 5.4 knee gains read with e, e_v in degrees: converted SI gains give the same law."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from adaptleg import SagittalLeg
from adaptleg.compiled import spare_state
from adaptleg.control.knee_adaptive import (
    knee_adaptive_step,
    knee_initial_state,
    make_knee_adaptive_params,
)
from adaptleg.control.knee_gain_units import knee_gains_from_degree_units
from adaptleg.models.actuator_geometry import moment_arm

SQUAT_GAINS = (17.0, 1.0, (1.25, 20.0, 0.03))  # 5.4.3, as printed
angle = st.floats(-0.6, 0.3)
rate = st.floats(-1.0, 1.0)


@settings(max_examples=50, deadline=None)
@given(q1=angle, q2=angle, dq2=rate, qr=angle, dqr=rate, qd=angle)
def test_si_step_equals_the_law_evaluated_in_degrees(q1, q2, dq2, qr, dqr, qd):
    """τ_d (5.23), F_A (5.22) and θ̇ (5.26)–(5.28) equal the law with e [deg], e_v [deg/s]."""
    leg = SagittalLeg.thor()
    k1_deg, k2_deg, gamma_deg = SQUAT_GAINS
    gains = knee_gains_from_degree_units(k1_deg, k2_deg, gamma_deg)
    lambda_p = 0.5
    params = make_knee_adaptive_params(
        leg.parameters.knee_actuator, gains.stiffness, gains.damping, gains.adaptation_gain,
        lambda_p_per_s=lambda_p,
    )  # fmt: skip
    theta = np.array([-0.8, -40.0, 1.7])
    state = knee_initial_state(qr, theta)._replace(reference_velocity=dqr)
    force, new = knee_adaptive_step(
        params, state, q1, q2, 0.0, dq2, np.zeros(2), qd, 0.0, 0.0, 0.01, spare_state(state)
    )
    # Independently, in degrees: e = q − q_r1, e_v = q̇ − q_r2 + λ_p·e, q̇_rv in rad/s².
    e_deg, ev_deg = math.degrees(q2 - qr), math.degrees(dq2 - dqr + lambda_p * (q2 - qr))
    wn, zeta = 3.0, 1.0
    r = wn**2 * qd
    dqrv = -(wn**2) * qr - 2 * zeta * wn * dqr + r - lambda_p * (dq2 - dqr)
    tau = theta[2] * dqrv - k1_deg * e_deg - k2_deg * ev_deg
    phi = q1 + q2
    expected_rate = -np.array(gamma_deg) * ev_deg * np.array([math.cos(phi), math.sin(phi), dqrv])
    expected_force = (tau + theta[0] * math.cos(phi) + theta[1] * math.sin(phi)) / moment_arm(
        q2, leg.parameters.knee_actuator
    )
    assert math.isclose(new.desired_torque, tau, rel_tol=1e-12, abs_tol=1e-9)
    assert math.isclose(force, expected_force, rel_tol=1e-12, abs_tol=1e-9)
    np.testing.assert_allclose(new.adaptation_rate, expected_rate, rtol=1e-12, atol=1e-9)


def test_every_gain_scales_by_degrees_per_radian():
    """K1, K2 and each γ scale by 180/π; zero adaptation stays zero."""
    gains = knee_gains_from_degree_units(2.0, 0.1, (1.0, 0.0, 0.03))
    c = 180.0 / math.pi
    assert math.isclose(gains.stiffness, 2.0 * c) and math.isclose(gains.damping, 0.1 * c)
    np.testing.assert_allclose(gains.adaptation_gain, (c, 0.0, 0.03 * c))


def test_the_all_degree_reading_adapts_theta3_c_squared_faster():
    """With q̇_rv in deg/s² too, θ3° [N·m/(deg/s²)] = θ3/c adapts at −γ3°·e_v°·q̇_rv°, i.e.
    θ̇3 = −c³·γ3°·e_v·q̇_rv in SI: only γ3 changes, by c²; an unknown reading is refused."""
    c = 180.0 / math.pi
    ours = knee_gains_from_degree_units(17.0, 1.0, (1.25, 20.0, 0.03))
    all_degree = knee_gains_from_degree_units(17.0, 1.0, (1.25, 20.0, 0.03), "deg")
    assert all_degree.adaptation_gain[:2] == ours.adaptation_gain[:2]
    assert math.isclose(all_degree.adaptation_gain[2], 0.03 * c**3)
    assert math.isclose(all_degree.adaptation_gain[2] / ours.adaptation_gain[2], c**2)
    with pytest.raises(ValueError, match="allowed: rad, deg"):
        knee_gains_from_degree_units(17.0, 1.0, (1.25, 20.0, 0.03), "grad")
