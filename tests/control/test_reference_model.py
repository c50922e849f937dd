"""Reference models (3.29)-(3.37): exactness at the samples, convergence, velocity reference."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from adaptleg.control.reference_model import (
    reference_advance,
    reference_input,
    velocity_reference,
)

WN, ZETA = 3.0, 1.0


def test_exact_discretization_equals_continuous_solution():
    """With r held over each period, the discrete states equal solve_ivp's at the samples."""
    rng = np.random.default_rng(1)
    dt, x = 0.05, np.array([0.1, -0.2])
    discrete = x.copy()
    for r in rng.uniform(-5, 5, size=40):
        sol = solve_ivp(
            lambda t, y, r=r: [y[1], -WN**2 * y[0] - 2 * ZETA * WN * y[1] + r],
            (0.0, dt), x, rtol=1e-12, atol=1e-14,
        )  # fmt: skip
        x = sol.y[:, -1]
        discrete = np.array(reference_advance(WN, ZETA, discrete[0], discrete[1], r, dt))
        np.testing.assert_allclose(discrete, x, rtol=1e-9, atol=1e-11)


@pytest.mark.parametrize("dt", [1e-3, 0.02, 0.25])
def test_set_point_converges_exponentially_at_any_period(dt):
    """For a constant q_d the error follows (e0 + (v0 + ω·e0)·t)·e^{−ω·t} (ζ = 1) exactly."""
    qd, position, velocity = 0.4, -0.1, 0.0
    r = reference_input(WN, ZETA, qd, 0.0, 0.0)
    e0 = position - qd
    for k in range(1, int(round(4.0 / dt)) + 1):
        position, velocity = reference_advance(WN, ZETA, position, velocity, r, dt)
        t = k * dt
        expected = (e0 + WN * e0 * t) * math.exp(-WN * t)
        assert position - qd == pytest.approx(expected, abs=1e-12)
    assert abs(position - qd) < 1e-3 * abs(e0)


def test_sinusoid_error_decays():
    """Tracking q_d = 20°·cos(0.5·t) from an offset start, the error shrinks by 1000× in 5 s."""
    dt, position, velocity = 1e-3, 0.0, 0.0
    amp, w = math.radians(20.0), 0.5
    errors = []
    for k in range(int(8.0 / dt)):
        t = k * dt
        qd, dqd, ddqd = (
            amp * math.cos(w * t),
            -amp * w * math.sin(w * t),
            -amp * w * w * math.cos(w * t),
        )
        errors.append(abs(position - qd))
        position, velocity = reference_advance(
            WN, ZETA, position, velocity, reference_input(WN, ZETA, qd, dqd, ddqd), dt
        )
    assert max(errors[5000:]) < 1e-3 * errors[0]


def test_velocity_reference_definitions():
    """e, e_v, q_rv, q̇_rv follow (3.35)-(3.37) and (3.57); zero errors on the reference."""
    q, dq, position, velocity, r, lam = 0.3, -0.2, 0.1, 0.5, 2.0, 1.5
    e, ev, qrv, dqrv = velocity_reference(WN, ZETA, lam, q, dq, position, velocity, r)
    assert e == pytest.approx(q - position)
    assert qrv == pytest.approx(velocity - lam * e)
    assert ev == pytest.approx(dq - qrv)
    acceleration = -(WN**2) * position - 2 * ZETA * WN * velocity + r
    assert dqrv == pytest.approx(acceleration - lam * (dq - velocity))
    e, ev, qrv, dqrv = velocity_reference(WN, ZETA, lam, position, velocity, position, velocity, r)
    assert (e, ev, qrv) == (0.0, 0.0, velocity)
    assert dqrv == pytest.approx(acceleration)


def test_velocity_reference_rate_is_its_time_derivative():
    """q̇_rv equals a finite difference of q_rv along the reference and a smooth q(t)."""
    lam, r, h = 1.0, 1.5, 1e-5
    pos, vel = 0.2, -0.3

    def q_of(t):
        return 0.1 * math.sin(2 * t), 0.2 * math.cos(2 * t)

    def qrv_at(t):
        p, v = reference_advance(WN, ZETA, pos, vel, r, t) if t > 0 else (pos, vel)
        q, dq = q_of(t)
        return velocity_reference(WN, ZETA, lam, q, dq, p, v, r)

    t0 = 0.5
    fd = (qrv_at(t0 + h)[2] - qrv_at(t0 - h)[2]) / (2 * h)
    assert qrv_at(t0)[3] == pytest.approx(fd, rel=1e-6)


@pytest.mark.parametrize("zeta", [0.5, 1.0, 2.0])  # the three closed forms of zoh_2x2
def test_transition_computed_once_equals_the_one_computed_at_each_step(zeta):
    """At its period the precomputed transition gives the closed form's numbers to the bit; at
    another period the closed form is computed then; without a period it always is."""
    from adaptleg.control.reference_model import (
        for_period,
        make_reference_params,
        reference_advance_joint,
    )

    params = make_reference_params([3.0, 7.0], zeta, 1.0, 2)
    prepared = for_period(params, 1e-3)
    for joint, wn in enumerate((3.0, 7.0)):
        for dt in (1e-3, 2.5e-3):
            expected = reference_advance(wn, zeta, 0.3, -1.2, 4.0, dt)
            assert reference_advance_joint(prepared, joint, 0.3, -1.2, 4.0, dt) == expected
            assert reference_advance_joint(params, joint, 0.3, -1.2, 4.0, dt) == expected
    assert prepared.period_s == 1e-3 and params.period_s == 0.0
