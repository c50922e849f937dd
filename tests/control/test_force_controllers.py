"""Force loops of chapter 4 and 5.4.3: PI, gain-scheduled PI, MRAC, ADP-PI; saturation."""

import math

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

from adaptleg.compiled import spare_state
from adaptleg.control.force_adppi import adppi_initial_state, adppi_step, make_adppi_params
from adaptleg.control.force_mrac import make_mrac_params, mrac_initial_state, mrac_step
from adaptleg.control.force_pi import force_pi_initial_state, force_pi_step, make_force_pi_params
from adaptleg.control.linear_discretization import zoh_1x1
from adaptleg.errors import InvalidInputError

DT = 1e-3

# The start of each law, also its spare: PI's and MRAC's states hold no arrays.
PI_START, MRAC_START = force_pi_initial_state(), mrac_initial_state()

def _first_order(a, b, x, u):
    """Exact step of ẋ = a·x + b·u with u held for DT."""
    phi, gamma = zoh_1x1(a, b, DT)
    return phi * x + gamma * u


def _run_pi(params, target, steps, a=-5.0, b=-20.0):
    """PI on ẋ = a·x + b·u; b < 0 is the thesis hardware's sign (docs/design.md E7)."""
    state, x, log = force_pi_initial_state(), 0.0, []
    for _ in range(steps):
        u, state = force_pi_step(params, state, x, target, DT, state)
        log.append((x, u, state.integral))
        x = _first_order(a, b, x, u)
    return np.array(log)


def test_pi_tracks_a_step():
    """PI (4.2) with the gains of Fig. 4.6 settles on a step."""
    log = _run_pi(make_force_pi_params(0.2, 0.4), target=40.0, steps=12_000)
    assert abs(log[-1, 0] - 40.0) < 1e-3 * 40.0


def test_gain_schedule():
    """k_p,m = min(k_p + ε|e_f|, k_p,max) (5.42): grows with the error, saturates."""
    params = make_force_pi_params(0.05, 0.0, kp_slope=1e-3, kp_max=0.1, output_limits=None)
    for error, expected in ((10.0, 0.06), (-30.0, 0.08), (500.0, 0.1)):
        u, _ = force_pi_step(params, PI_START, error, 0.0, DT, PI_START)
        assert u == pytest.approx(expected * error)


def test_anti_windup_holds_integral_while_saturated():
    """A target the drive cannot reach: the integral stops once the output saturates;
    without limits it winds up."""
    limited = make_force_pi_params(0.2, 0.4, output_limits=(-1.0, 1.0))
    log = _run_pi(limited, target=1000.0, steps=3000)
    saturated = np.abs(log[:, 1]) >= 1.0
    first = int(np.argmax(saturated))
    assert saturated[first:].all()
    assert np.ptp(log[first + 1 :, 2]) == 0.0
    unlimited = _run_pi(make_force_pi_params(0.2, 0.4, output_limits=None), 1000.0, 3000, b=-0.001)
    assert abs(unlimited[-1, 2]) > 10 * abs(log[-1, 2])


def test_unsaturated_form_is_reachable():
    """output_limits=None gives the thesis's law u = k_p·e + k_I·∫e exactly."""
    params = make_force_pi_params(0.6, 0.5, output_limits=None)
    u, state = force_pi_step(params, PI_START, 1e6, 0.0, DT, PI_START)
    assert u == pytest.approx(0.6 * 1e6 + 0.5 * 1e6 * DT)


def test_mrac_converges_to_reference_model():
    """MRAC (4.3)-(4.18) on ẋ = a·x + b·u (a, b unknown to it) follows ẋ_r = a_m·x_r + b_m·r."""
    params = make_mrac_params(-5.0, 5.0, gamma_x=2.0, gamma_r=2.0, output_limits=None)
    state, x, errors = mrac_initial_state(), 0.0, []
    for k in range(60_000):
        t = k * DT
        r = 2.0 * math.sin(1.0 * t) + 1.0 * math.sin(3.7 * t)
        u, state = mrac_step(params, state, x, r, DT, state)
        errors.append(abs(x - state.reference))
        x = _first_order(-1.0, 3.0, x, u)
    errors = np.array(errors)
    assert errors[-5000:].max() < 0.05 * errors[:5000].max()
    assert state.theta_x == pytest.approx((-5.0 + 1.0) / 3.0, rel=0.05)  # (4.6)
    assert state.theta_r == pytest.approx(5.0 / 3.0, rel=0.05)  # (4.7)


def test_mrac_rejects_positive_am():
    """a_m ≥ 0 is refused (4.3 needs a_m < 0; docs/design.md E9)."""
    with pytest.raises(InvalidInputError, match="a_m"):
        make_mrac_params(5.0, 5.0, 1e-7, 1e-7)


def test_adppi_lyapunov_matrix():
    """P solves A_rᵀP + PA_r + Q = 0 and is symmetric positive definite."""
    params = make_adppi_params(0.6, 0.5, a=-0.01, b=100.0)
    a_r, p = params.reference_a, params.lyapunov_p
    np.testing.assert_allclose(a_r.T @ p + p @ a_r + np.eye(2), 0.0, atol=1e-12)
    np.testing.assert_allclose(p, p.T, atol=1e-14)
    assert np.all(np.linalg.eigvalsh(p) > 0)
    np.testing.assert_allclose(p, solve_continuous_lyapunov(a_r.T, -np.eye(2)))


def _run_adppi(params, seconds=40.0, lam=0.6, w_star=2.0, a=-1.0, b=10.0):
    """ẋ = a·x + b·λ*·(u + W*·x) (4.19): λ*, W* unknown to the controller."""
    state = adppi_initial_state(params)
    spare = spare_state(state)
    x, errors = 0.0, []
    for k in range(int(seconds / DT)):
        xd = 5.0 * math.sin(1.0 * k * DT) + 2.0
        u, new = adppi_step(params, state, x, xd, DT, spare)
        errors.append(abs(x - state.reference[0]))
        x = _first_order(a + b * lam * w_star, b * lam, x, u)
        state, spare = new, state
    return np.array(errors), state


def test_adppi_adaptation_reduces_tracking_error():
    """With a matched nonlinearity and λ* ≠ 1 the adaptive gains shrink e_a; fixed gains do not."""
    kwargs = dict(a=-1.0, b=10.0, phi_poly=(1.0,), output_limits=None)
    adaptive = make_adppi_params(0.6, 0.5, gamma_k=(0.5, 0.5), gamma_w=(0.5,), **kwargs)
    fixed = make_adppi_params(0.6, 0.5, gamma_k=(0.0, 0.0), gamma_w=(0.0,), **kwargs)
    errors, _ = _run_adppi(adaptive)
    errors_fixed, _ = _run_adppi(fixed)
    assert errors[-5000:].max() < 0.3 * errors[:5000].max()
    assert errors[-5000:].max() < 0.3 * errors_fixed[-5000:].max()


def test_adppi_gain_bounds():
    """Bounded gains (4.4.2) never exceed their bounds, through the projection operator."""
    params = make_adppi_params(
        0.6, 0.5, a=-1.0, b=10.0, phi_poly=(1.0,), gamma_k=(50.0, 50.0), gamma_w=(50.0,),
        k_bounds=(0.8, 1.6), output_limits=None,
    )  # fmt: skip
    _, state = _run_adppi(params, seconds=10.0)
    assert abs(state.k_hat[0]) <= 0.8 + 1e-12 and abs(state.k_hat[1]) <= 1.6 + 1e-12


def test_adppi_regressor_terms():
    """φ = [c·x, sin(ω·t)] as in the second experiment of 4.4.2."""
    params = make_adppi_params(
        0.6, 0.5, a=-0.01, b=100.0, phi_poly=(0.012,), phi_sine_rad_per_s=(13.74 * 2 * math.pi,),
        gamma_w=(1e-6, 1.0),
    )  # fmt: skip
    state = adppi_initial_state(params)._replace(time=0.01)
    _, new = adppi_step(params, state, 50.0, 40.0, DT, spare_state(state))
    np.testing.assert_allclose(new.regressor, [0.6, math.sin(13.74 * 2 * math.pi * 0.01)])


def test_adppi_rejects_unstable_reference():
    """A_r not Hurwitz: no P, a clear error."""
    with pytest.raises(InvalidInputError, match="Hurwitz"):
        make_adppi_params(-0.6, 0.5, a=-0.01, b=100.0)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_input_holds_every_force_loop(bad):
    """PI, MRAC and ADP-PI hold their output and state on a non-finite measurement."""
    pi = make_force_pi_params(0.2, 0.4)
    u, s = force_pi_step(pi, PI_START, 10.0, 0.0, DT, PI_START)
    held, s2 = force_pi_step(pi, s, bad, 0.0, DT, s)
    assert held == u and s2.integral == s.integral and s2.fault_count == 1

    mrac = make_mrac_params(-5.0, 5.0, 1.0, 1.0)
    u, s = mrac_step(mrac, MRAC_START, 1.0, 2.0, DT, MRAC_START)
    held, s2 = mrac_step(mrac, s, 1.0, bad, DT, s)
    assert held == u and (s2.theta_x, s2.theta_r) == (s.theta_x, s.theta_r) and s2.fault_count == 1

    adppi = make_adppi_params(0.6, 0.5, a=-0.01, b=100.0)
    state = adppi_initial_state(adppi)
    u, s = adppi_step(adppi, state, 10.0, 0.0, DT, spare_state(state))
    held, s2 = adppi_step(adppi, s, bad, 0.0, DT, spare_state(s))
    assert held == u and s2.fault_count == 1 and s2.integral == s.integral
    np.testing.assert_array_equal(s2.k_hat, s.k_hat)


def test_adppi_integral_holds_while_saturated():
    """ADP-PI's x_I stops while the current is saturated toward an unreachable force."""
    params = make_adppi_params(0.6, 0.5, a=-0.01, b=100.0, output_limits=(-1.0, 1.0))
    state = adppi_initial_state(params)
    spare = spare_state(state)
    integrals = []
    for _ in range(2000):
        u, new = adppi_step(params, state, 0.0, 500.0, DT, spare)  # the force never moves
        integrals.append(new.integral)
        state, spare = new, state
    assert abs(u) == 1.0
    assert integrals[-1] == integrals[100]
