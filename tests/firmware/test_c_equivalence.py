"""The firmware's C steps (float32) against the Python steps (float64): the controllers exist
twice, so these tests fail on any divergence.

Each law runs on 10,000 random states and inputs in the boards' ranges plus edge cases (NaN, ±inf,
bad periods). Both sides see the same float32-rounded inputs; an output or state entry may differ
by at most 1e-4 of the magnitude of the terms it is computed from (float32 rounding of a sum of
terms is relative to the terms, not to a result that cancels them), and faults must agree exactly:
the same count, and the held values equal.
"""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest

from adaptleg.compiled import spare_state
from adaptleg.control.force_pi import ForcePIState, force_pi_step
from adaptleg.control.knee_adaptive import KneeAdaptiveState, knee_adaptive_step
from adaptleg.estimation.aivsde import AIVSDEState, aivsde_step
from adaptleg.estimation.filters import FilterState, low_pass_step

fw = pytest.importorskip("adaptleg.firmware.bindings")

CASES = 10_000
RTOL = 1e-4
EDGE_VALUES = (math.nan, math.inf, -math.inf)


@pytest.fixture(scope="module")
def lib():
    return fw.library()


@pytest.fixture(scope="module")
def squat():
    import adaptleg

    return adaptleg.hybrid_setup("squat")


def f32(x):
    """x rounded to float32, as a Python float (what both sides are given)."""
    return float(np.float32(x))


def _close(c, py, scale, what):
    bound = RTOL * max(scale, abs(py), 1e-30)
    assert abs(c - py) <= bound, f"{what}: C {c!r} vs Python {py!r} (bound {bound:.3g})"


def _close_step(c_new, py_new, old, increment_scale, what):
    """A state entry advanced by a small increment: the increments must agree to 1e-4 of their
    terms, less the rounding of a float32 sum at ``old``'s magnitude (two units in the last
    place). Comparing the new values alone would let an increment be wrong by far more."""
    ulp = float(np.spacing(np.float32(abs(old) + abs(py_new))))
    bound = RTOL * increment_scale + 2.0 * ulp
    c_step, py_step = c_new - old, py_new - old
    assert abs(c_step - py_step) <= bound, (
        f"{what}: C step {c_step!r} vs Python {py_step!r} (bound {bound:.3g})"
    )


# --- the knee adaptive controller (5.22)-(5.28) --------------------------------------------------


def _knee_case(rng, theta_max):
    theta = np.array([-0.77, -40.35, 1.69]) * rng.uniform(0.5, 1.5, 3)
    if math.isfinite(theta_max):
        theta *= rng.uniform(0.9, 1.3)  # at and past the bound too
    state = KneeAdaptiveState(
        f32(rng.uniform(-1.5, 0.5)), f32(rng.uniform(-3, 3)), np.array([f32(t) for t in theta]),
        np.zeros(3), 0.0, 0.0, 0.0, f32(rng.uniform(-500, 500)), int(rng.integers(0, 3)),
    )  # fmt: skip
    inputs = [
        f32(rng.uniform(-0.5, 0.5)), f32(rng.uniform(-1.5, 0.5)), f32(rng.uniform(-3, 3)),
        f32(rng.uniform(-3, 3)), np.array([f32(v) for v in rng.uniform(-1, 1, 2)]),
        f32(rng.uniform(-1.5, 0.5)), f32(rng.uniform(-2, 2)), f32(rng.uniform(-5, 5)),
    ]  # fmt: skip
    return state, inputs


def _knee_scales(gains, state, inputs):
    """Magnitudes of the terms each result is a sum of (float64, independently of the step)."""
    q1, q2, dq1, dq2, _, qd, dqd, ddqd = inputs
    ref = gains.reference
    wn, zeta, lam = ref.omega_n_rad_per_s[0], ref.zeta[0], ref.lambda_p_per_s[0]
    pos, vel = state.reference_position, state.reference_velocity
    r_terms = np.abs([wn * wn * qd, 2 * zeta * wn * dqd, ddqd])
    e = q2 - pos
    qrv = vel - lam * e
    dqrv = -wn * wn * pos - 2 * zeta * wn * vel + np.sum(r_terms) - lam * (dq2 - vel)
    ev = dq2 - qrv
    dqrv_scale = (abs(wn * wn * pos) + abs(2 * zeta * wn * vel) + r_terms.sum()
                  + abs(lam * dq2) + abs(lam * vel))  # fmt: skip
    ev_scale = abs(dq2) + abs(vel) + abs(lam * q2) + abs(lam * pos)
    theta = state.theta
    from adaptleg.models.actuator_geometry import moment_arm_at

    arm = abs(moment_arm_at(q2, gains.knee_actuator))
    force = (abs(theta[2]) * dqrv_scale + gains.stiffness * (abs(q2) + abs(pos))
             + gains.damping * ev_scale + abs(theta[0]) + abs(theta[1])) / arm  # fmt: skip
    m = ref.transition[0]
    position = abs(m[0] * pos) + abs(m[1] * vel) + abs(m[4]) * r_terms.sum()
    velocity = abs(m[2] * pos) + abs(m[3] * vel) + abs(m[5]) * r_terms.sum()
    rates = np.abs(gains.adaptation_gain) * np.array([ev_scale, ev_scale, ev_scale * dqrv_scale])
    step_scale = ref.period_s * rates
    if math.isfinite(gains.theta_max):  # the projection's terms: of θ's size
        step_scale = step_scale + np.abs(theta)
    return force, position, velocity, step_scale, abs(dqrv) + abs(ev)


def _run_knee_c(lib, c_gains, state, inputs, dt):
    c_state = fw.knee_state(state)
    q1, q2, dq1, dq2, kv, qd, dqd, ddqd = inputs
    out = lib.al_knee_step(ctypes.byref(c_gains), ctypes.byref(c_state), q1, q2, dq1, dq2,
                           fw.F2(*kv), qd, dqd, ddqd, dt)  # fmt: skip
    return out, c_state


@pytest.mark.parametrize("variant", ["squat", "with v_K x P", "projected"])
def test_knee_step_equals_python_on_10000_inputs(lib, squat, variant):
    rng = np.random.default_rng({"squat": 1, "with v_K x P": 2, "projected": 3}[variant])
    gains = squat.controllers.knee
    if variant == "with v_K x P":
        gains = gains._replace(use_knee_velocity_term=True)
    if variant == "projected":
        gains = gains._replace(theta_max=45.0)
    c_gains = fw.knee_params(gains)
    dt = f32(gains.reference.period_s)
    gains = gains._replace(reference=gains.reference._replace(period_s=dt))
    for case in range(CASES):
        state, inputs = _knee_case(rng, gains.theta_max)
        force, new = knee_adaptive_step(gains, state, *inputs[:4], inputs[4], *inputs[5:], dt,
                                        spare_state(state))  # fmt: skip
        c_force, c_state = _run_knee_c(lib, c_gains, state, inputs, dt)
        assert c_state.fault_count == new.fault_count == 0, case
        scale_force, scale_pos, scale_vel, scale_step, _ = _knee_scales(gains, state, inputs)
        _close(c_force, force, scale_force, f"case {case} force")
        _close(c_state.reference_position, new.reference_position, scale_pos, f"case {case} q_r")
        _close(c_state.reference_velocity, new.reference_velocity, scale_vel, f"case {case} dq_r")
        for i in range(3):
            _close_step(c_state.theta[i], new.theta[i], state.theta[i], scale_step[i],
                        f"case {case} theta[{i}]")  # fmt: skip


@pytest.mark.parametrize("where", range(8))
@pytest.mark.parametrize("value", EDGE_VALUES)
def test_knee_step_holds_on_the_same_faults(lib, squat, where, value):
    """A non-finite measurement anywhere: both hold force, θ and reference, and count one."""
    gains = squat.controllers.knee
    rng = np.random.default_rng(where)
    state, inputs = _knee_case(rng, math.inf)
    if where == 4:
        inputs[4] = np.array([value, 0.0])
    else:
        inputs[where] = value
    dt = gains.reference.period_s
    force, new = knee_adaptive_step(gains, state, *inputs[:4], inputs[4], *inputs[5:], dt,
                                    spare_state(state))  # fmt: skip
    c_force, c_state = _run_knee_c(lib, fw.knee_params(gains), state, inputs, f32(dt))
    assert new.fault_count == c_state.fault_count == state.fault_count + 1
    assert c_force == f32(force) == f32(state.force)
    assert list(c_state.theta) == [f32(t) for t in new.theta] == [f32(t) for t in state.theta]
    assert c_state.reference_position == f32(new.reference_position)


@pytest.mark.parametrize("dt", [math.nan, math.inf, 0.0, -0.01, 2.0])
def test_knee_step_counts_the_same_bad_periods(lib, squat, dt):
    gains = squat.controllers.knee
    state, inputs = _knee_case(np.random.default_rng(7), math.inf)
    _, new = knee_adaptive_step(gains, state, *inputs[:4], inputs[4], *inputs[5:], dt,
                                spare_state(state))  # fmt: skip
    _, c_state = _run_knee_c(lib, fw.knee_params(gains), state, inputs, dt)
    assert new.fault_count == c_state.fault_count == state.fault_count + 1


def test_knee_board_refuses_a_period_it_is_not_configured_for(lib, squat):
    """The board's transition is for its own period: another valid period is a fault in C
    (the Python step would compute that period's transition)."""
    gains = squat.controllers.knee
    state, inputs = _knee_case(np.random.default_rng(8), math.inf)
    _, c_state = _run_knee_c(lib, fw.knee_params(gains), state, inputs, 0.001)
    assert c_state.fault_count == state.fault_count + 1


# --- the force loop, the filter and the estimator ----------------------------------------------


def _pi_case(rng):
    state = ForcePIState(f32(rng.uniform(-2e4, 2e4)), f32(rng.uniform(-12, 12)), 0)
    return state, f32(rng.uniform(0, 4095)), f32(rng.uniform(0, 4095))


@pytest.mark.parametrize("limits", ["drive limits", "unsaturated"])
def test_force_pi_equals_python_on_10000_inputs(lib, squat, limits):
    gains = squat.controllers.force
    if limits == "unsaturated":
        gains = gains._replace(output_min=-math.inf, output_max=math.inf)
    c_gains = fw.force_pi_params(gains)
    rng = np.random.default_rng(11)
    dt = 1e-3
    for case in range(CASES):
        state, measured, desired = _pi_case(rng)
        output, new = force_pi_step(gains, state, measured, desired, f32(dt), state)
        c_state = fw.CForcePIState(1, state.integral, state.output, 0)
        c_out = lib.al_force_pi_step(ctypes.byref(c_gains), ctypes.byref(c_state), measured,
                                     desired, f32(dt))  # fmt: skip
        error = abs(measured) + abs(desired)
        kp = min(gains.kp + gains.kp_slope * error, gains.kp_max)
        scale = kp * error + gains.ki * (abs(state.integral) + error * dt)
        _close(c_out, output, scale, f"case {case} output")
        _close_step(c_state.integral, new.integral, state.integral, error * dt, f"case {case} ∫")


@pytest.mark.parametrize("value", EDGE_VALUES)
@pytest.mark.parametrize("which", ["measured", "desired", "dt"])
def test_force_pi_holds_on_the_same_faults(lib, squat, value, which):
    gains = squat.controllers.force
    args = {"measured": 2100.0, "desired": 2000.0, "dt": 1e-3, which: value}
    state = ForcePIState(5.0, 1.5, 2)
    output, new = force_pi_step(gains, state, args["measured"], args["desired"], args["dt"], state)
    c_state = fw.CForcePIState(1, 5.0, 1.5, 2)
    c_out = lib.al_force_pi_step(ctypes.byref(fw.force_pi_params(gains)), ctypes.byref(c_state),
                                 args["measured"], args["desired"], args["dt"])  # fmt: skip
    assert new.fault_count == c_state.fault_count == 3
    assert c_out == f32(output) == 1.5 and c_state.integral == f32(new.integral)


def test_low_pass_equals_python_on_10000_inputs(lib, squat):
    gains = squat.controllers.force_filter
    c_gains = fw.low_pass_params(gains, f32(1e-3))
    rng = np.random.default_rng(12)
    for case in range(CASES):
        primed = bool(rng.integers(0, 2))
        value, output, x = (f32(v) for v in rng.uniform(0, 4095, 3))
        if case % 100 == 0:
            x = EDGE_VALUES[case // 100 % 3]
        state = FilterState(value, output, primed, 0)
        y, new = low_pass_step(gains, state, x, f32(1e-3), state)
        c_state = fw.CLowPassState(1, value, output, int(primed), 0)
        c_y = lib.al_low_pass_step(ctypes.byref(c_gains), ctypes.byref(c_state), x, f32(1e-3))
        assert c_state.fault_count == new.fault_count, case
        _close(c_y, y, abs(output) + abs(x) if math.isfinite(x) else abs(output), f"case {case}")


def test_aivsde_equals_python_on_10000_inputs(lib, squat):
    gains = squat.controllers.estimator
    c_gains = fw.aivsde_params(gains)
    rng = np.random.default_rng(13)
    at_switch = 0
    for case in range(CASES):
        x0 = f32(rng.uniform(-2000, 2000))
        state = AIVSDEState(x0, f32(rng.uniform(-50, 50)), f32(rng.uniform(0, 5)),
                            f32(rng.uniform(-100, 100)), 0)  # fmt: skip
        r = f32(x0 + rng.normal(0, 5)) if case % 100 else EDGE_VALUES[case // 100 % 3]
        estimate, new = aivsde_step(gains, state, r, f32(1e-3), state)
        c_state = fw.CAIVSDEState(1, state.x0, state.integral, state.k_r, state.estimate, 0)
        c_est = lib.al_aivsde_step(ctypes.byref(c_gains), ctypes.byref(c_state), r, f32(1e-3))
        assert c_state.fault_count == new.fault_count, case
        if not math.isfinite(r):
            assert c_est == f32(estimate) == f32(state.estimate)
            continue
        sigma_scale = gains.k2 * (abs(r) + abs(x0)) + gains.k1 * abs(state.integral)
        sigma = gains.k2 * (r - x0) + gains.k1 * state.integral
        if abs(sigma) < 1e-5 * sigma_scale or abs(abs(sigma) - gains.mu) < 1e-5 * sigma_scale:
            at_switch += 1  # float32 may take the other side of a switching surface of (5.38)
            continue
        scale = state.k_r + gains.kb * sigma_scale + gains.k1 / gains.k2 * abs(x0)
        _close(c_est, estimate, scale, f"case {case} estimate")
        _close_step(c_state.x0, new.x0, x0, 1e-3 * scale, f"case {case} x0")
        _close_step(c_state.integral, new.integral, state.integral, 1e-3 * (abs(r) + abs(x0)),
                    f"case {case} integral")  # fmt: skip
    assert at_switch < CASES // 100  # rare: the comparison covers the law, not its edge


def test_the_firmwares_sine_and_cosine_are_within_2_ulp(lib):
    """al_sincosf (the same bits on every build) against the float64 sine and cosine."""
    spread = np.random.default_rng(5).uniform(-100, 100, 5_000)
    xs = np.float32(np.concatenate([np.linspace(-12.0, 12.0, 20_001), spread]))
    s, c = ctypes.c_float(), ctypes.c_float()
    worst = 0.0
    for x in xs:
        lib.al_sincosf(float(x), ctypes.byref(s), ctypes.byref(c))
        for got, exact in ((s.value, math.sin(float(x))), (c.value, math.cos(float(x)))):
            ulp = float(np.spacing(np.float32(max(abs(exact), 2.0**-24))))
            worst = max(worst, abs(got - exact) / ulp)
    assert worst <= 2.0, worst


def test_moment_arm_equals_python(lib, squat):
    from adaptleg.models.actuator_geometry import moment_arm_at

    arm = squat.controllers.knee.knee_actuator
    c_arm = fw.geometry(arm)
    for q in np.float32(np.linspace(-1.6, 0.6, 2_001)):
        py = moment_arm_at(float(q), arm)
        _close(lib.al_moment_arm(ctypes.byref(c_arm), float(q)), py, abs(py), f"f_m({q})")


# --- the ankle PID (5.36) with the mixing (5.37) -------------------------------------------------


def _ankle_case(rng):
    from adaptleg.control.ankle_pid import AnklePIDState

    def pair(low, high):
        return np.array([f32(v) for v in rng.uniform(low, high, 2)])

    q, qd = pair(-0.05, 0.05), pair(-0.05, 0.05)
    # The error a millisecond ago: as the ankle moves (up to 0.5 rad/s), not a random jump.
    previous = np.array([f32(v) for v in (q - qd) - 1e-3 * rng.uniform(-0.5, 0.5, 2)])
    state = AnklePIDState(pair(-0.01, 0.01), previous, pair(-0.5, 0.5), pair(-12, 12),
                          bool(rng.integers(0, 2)), 0)  # fmt: skip
    return state, q, qd


@pytest.mark.parametrize("limits", ["drive limits", "unlimited"])
def test_ankle_pid_equals_python_on_10000_inputs(lib, squat, limits):
    from adaptleg.control.ankle_pid import ankle_pid_step

    step = fw.declare_ankle_pid(lib)
    bound = 12.0 if limits == "drive limits" else math.inf
    gains = squat.controllers.ankle._replace(current_min=-bound, current_max=bound)
    dt = f32(1e-3)
    c_gains = fw.ankle_pid_params(gains, dt)
    rng = np.random.default_rng(14)
    for case in range(CASES):
        state, q, qd = _ankle_case(rng)
        currents, new = ankle_pid_step(gains, state, q, qd, dt, spare_state(state))
        c_state = fw.ankle_pid_state(state)
        step(ctypes.byref(c_gains), ctypes.byref(c_state), fw.F2(*q), fw.F2(*qd), dt)
        assert c_state.fault_count == new.fault_count == 0
        e = np.abs(q) + np.abs(qd)
        raw = (e + np.abs(state.previous_error)) / dt if state.primed else 0.0
        derivative = np.abs(state.derivative) + raw * (1.0 - math.exp(-dt / 0.005))
        axis = gains.kp * e + gains.ki * (np.abs(state.integral) + e * dt) + gains.kd * derivative
        scale = float(axis[0] + axis[1])
        for i in range(2):
            _close(c_state.currents[i], currents[i], scale, f"case {case} current {i}")
            _close_step(c_state.integral[i], new.integral[i], state.integral[i], e[i] * dt,
                        f"case {case} integral {i}")  # fmt: skip


@pytest.mark.parametrize("value", EDGE_VALUES)
@pytest.mark.parametrize("where", ["pitch", "roll", "desired pitch", "dt"])
def test_ankle_pid_holds_on_the_same_faults(lib, squat, value, where):
    from adaptleg.control.ankle_pid import ankle_pid_step

    step = fw.declare_ankle_pid(lib)
    gains = squat.controllers.ankle
    state, q, qd = _ankle_case(np.random.default_rng(15))
    dt = 1e-3
    if where == "dt":
        dt = value
    elif where == "desired pitch":
        qd[0] = value
    else:
        q[0 if where == "pitch" else 1] = value
    currents, new = ankle_pid_step(gains, state, q, qd, dt, spare_state(state))
    c_state = fw.ankle_pid_state(state)
    step(ctypes.byref(fw.ankle_pid_params(gains, f32(1e-3))), ctypes.byref(c_state), fw.F2(*q),
         fw.F2(*qd), dt)  # fmt: skip
    assert c_state.fault_count == new.fault_count == 1
    assert list(c_state.currents) == [f32(c) for c in currents] == [f32(c) for c in state.currents]


def test_aivsde_holds_when_a_finite_reading_overflows_its_arithmetic(lib, squat):
    """A reading near each twin's largest float (float64 in Python, float32 on the board):
    σ overflows, and the step holds its estimate and state and counts a fault, as it does for
    a non-finite reading (the estimate was ±inf before)."""
    gains = squat.controllers.estimator
    assert gains.k2 > 1.0  # so that k2·r overflows at r near the largest float
    state = AIVSDEState(10.0, 1.0, 2.0, 3.0, 0)
    estimate, new = aivsde_step(gains, state, 1.5e308, 1e-3, state)
    assert estimate == 3.0 and new == state._replace(fault_count=1)
    c_state = fw.CAIVSDEState(1, 10.0, 1.0, 2.0, 3.0, 0)
    c_est = lib.al_aivsde_step(ctypes.byref(fw.aivsde_params(gains)), ctypes.byref(c_state),
                               3.0e38, f32(1e-3))  # fmt: skip
    assert c_est == 3.0 and c_state.fault_count == 1
    assert (c_state.x0, c_state.integral, c_state.k_r) == (10.0, 1.0, 2.0)
