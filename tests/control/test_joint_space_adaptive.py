"""The n-joint adaptive impedance law (3.65), (3.67): one step against the same law written out
with numpy on Pinocchio's regressor (an independent computation of Y), its projection, its
fault hold, its refusals, and the controller object."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

pytest.importorskip("pinocchio")
pytest.importorskip("casadi")

from adaptleg.compiled import spare_state  # noqa: E402
from adaptleg.control.joint_space_adaptive import (  # noqa: E402
    COULOMB_BOUNDARY_RAD_PER_S,
    joint_space_adaptive_step,
    joint_space_initial_state,
    make_joint_space_adaptive_params,
)
from adaptleg.control.joint_space_controller import JointSpaceAdaptiveController  # noqa: E402
from adaptleg.control.reference_model import gains_for_period  # noqa: E402
from adaptleg.errors import InvalidInputError  # noqa: E402
from adaptleg.models.slotine_li_regressor import slotine_li_regressor  # noqa: E402
from urdf_helpers import generated_leg, random_joint_states, urdf_leg  # noqa: E402

LEG = "thor_6dof"
DT = 1e-3
OMEGA, ZETA, LAMBDA = 3.0, 1.0, 1.5


def _gains(columns, gamma=1.0, theta_max=math.inf):
    generated = generated_leg(LEG)
    n = generated.n
    gains = make_joint_space_adaptive_params(
        generated, np.asarray(columns), np.linspace(50, 150, n), np.linspace(5, 15, n),
        np.full(len(columns), gamma), OMEGA, ZETA, LAMBDA, theta_max, 0.1,
    )  # fmt: skip
    return gains_for_period(gains, DT)


def _by_hand(leg, columns, gamma, theta, reference, q, dq, qd, dqd, ddqd, stiffness, damping):
    """(τ, θ̇) of (3.65), (3.67) from (3.29)-(3.37), (3.57) and Pinocchio's regressor."""
    qr, dqr = reference[:, 0], reference[:, 1]
    r = OMEGA**2 * qd + 2 * ZETA * OMEGA * dqd + ddqd  # (3.32)
    e = q - qr  # (3.35)
    qrv = dqr - LAMBDA * e  # (3.36)
    ev = dq - qrv  # (3.37)
    ddqr = -(OMEGA**2) * qr - 2 * ZETA * OMEGA * dqr + r
    dqrv = ddqr - LAMBDA * (dq - dqr)  # (3.57)
    n = leg.n
    extra = np.zeros((n, 3 * n))
    for i in range(n):
        boundary = np.clip(qrv[i] / COULOMB_BOUNDARY_RAD_PER_S, -1, 1)
        extra[i, 3 * i: 3 * i + 3] = (dqrv[i], qrv[i], boundary)
    y = np.hstack([slotine_li_regressor(leg, q, dq, qrv, dqrv), extra])[:, columns]
    tau = y @ theta - stiffness * e - damping * ev
    return tau, -gamma * (y.T @ ev)


def test_a_step_is_the_law_written_out_on_pinocchios_regressor():
    leg = urdf_leg(LEG)
    n, total = leg.n, 10 * leg.body_count + 3 * leg.n
    rng = np.random.default_rng(3)
    columns = np.sort(rng.choice(total, size=40, replace=False))
    gains = _gains(columns, gamma=0.7)
    for q, dq, qd, dqd in random_joint_states(leg, 10, seed=4):
        ddqd = rng.normal(size=n)
        theta = rng.normal(size=columns.size)
        state = joint_space_initial_state(gains, q + 0.1 * rng.normal(size=n), theta,
                                          rng.normal(size=n))  # fmt: skip
        tau, new = joint_space_adaptive_step(gains, state, q, dq, qd, dqd, ddqd, DT,
                                             spare_state(state))  # fmt: skip
        expected_tau, rate = _by_hand(leg, columns, gains.adaptation_gain, theta,
                                      state.reference, q, dq, qd, dqd, ddqd, gains.stiffness,
                                      gains.damping)  # fmt: skip
        assert np.allclose(tau, expected_tau, rtol=1e-12, atol=1e-10)
        assert np.allclose(new.theta, theta + DT * rate, rtol=1e-12, atol=1e-12)  # Euler
        assert new.fault_count == 0 and state.theta is not new.theta


def test_the_projection_keeps_theta_in_its_bound():
    leg = urdf_leg(LEG)
    columns = np.arange(10 * leg.body_count)
    bound = 2.0
    gains = _gains(columns, gamma=1e4, theta_max=bound)
    rng = np.random.default_rng(5)
    theta = rng.normal(size=columns.size)
    theta *= 0.99 * bound / np.linalg.norm(theta)
    state = joint_space_initial_state(gains, np.zeros(leg.n), theta)
    spare = spare_state(state)
    for q, dq, qd, dqd in random_joint_states(leg, 200, seed=6):
        _, new = joint_space_adaptive_step(gains, state, q, dq, qd, dqd, np.zeros(leg.n), DT,
                                           spare)  # fmt: skip
        state, spare = new, state
        assert np.linalg.norm(state.theta) <= bound * math.sqrt(1.1) * (1 + 1e-12)


def test_a_non_finite_input_holds_the_state_and_counts_a_fault():
    leg = urdf_leg(LEG)
    gains = _gains(np.arange(12))
    state = joint_space_initial_state(gains, np.zeros(leg.n), np.ones(12))
    good = np.zeros(leg.n)
    bad = good.copy()
    bad[2] = math.nan
    tau, held = joint_space_adaptive_step(gains, state, bad, good, good, good, good, DT,
                                          spare_state(state))  # fmt: skip
    assert held.fault_count == 1 and np.all(np.isfinite(tau))
    assert np.array_equal(held.theta, state.theta)
    assert np.array_equal(held.reference, state.reference)


def test_bad_columns_and_gains_are_refused_in_one_line():
    generated = generated_leg(LEG)
    n = generated.n
    for columns in ([], [0, 0], [-1], [10 * 6 + 3 * 6], [0.5]):
        with pytest.raises(InvalidInputError, match="columns") as refused:
            make_joint_space_adaptive_params(generated, columns, np.ones(n), np.ones(n), [1.0])
        assert "\n" not in str(refused.value)
    with pytest.raises(InvalidInputError, match="stiffness"):
        make_joint_space_adaptive_params(generated, [0], np.ones(n - 1), np.ones(n), [1.0])
    with pytest.raises(InvalidInputError, match="adaptation_gain"):
        make_joint_space_adaptive_params(generated, [0], np.ones(n), np.ones(n), [-1.0])


def test_the_controller_object_is_the_compiled_step_and_returns_its_own_arrays():
    leg = urdf_leg(LEG)
    columns = np.arange(20)
    gains = make_joint_space_adaptive_params(generated_leg(LEG), columns, np.full(leg.n, 80.0),
                                             np.full(leg.n, 8.0), np.full(20, 0.3))  # fmt: skip
    theta0 = np.linspace(-1, 1, 20)
    controller = JointSpaceAdaptiveController(gains, np.zeros(leg.n), theta0, DT)
    prepared = gains_for_period(gains, DT)
    state = joint_space_initial_state(prepared, np.zeros(leg.n), theta0)
    spare = spare_state(state)
    outputs = []
    for q, dq, qd, dqd in random_joint_states(leg, 5, seed=7):
        tau = controller.step(q, dq, qd, dqd, np.zeros(leg.n))
        expected, new = joint_space_adaptive_step(prepared, state, q, dq, qd, dqd,
                                                  np.zeros(leg.n), DT, spare)  # fmt: skip
        state, spare = new, state
        assert np.array_equal(tau, expected)
        outputs.append(tau)
    assert not np.shares_memory(outputs[0], outputs[2])
    assert np.array_equal(controller.state.theta, state.theta)
    with pytest.raises(InvalidInputError, match=r"qd: expected shape \(6,\)"):
        controller.step(np.zeros(6), np.zeros(6), np.zeros(5), np.zeros(6), np.zeros(6))
    controller.reset()
    assert np.array_equal(controller.state.theta, theta0)


def test_gains_changed_after_they_were_made_are_held_to_the_same_rules():
    """``_replace`` past make_joint_space_adaptive_params: the object applies its rule table."""
    gains = _gains([0, 3, 7])
    n = gains.stiffness.size
    cases = [
        (gains._replace(stiffness=np.zeros(n)), "gains.stiffness[0] = 0.0: must be a finite"),
        (gains._replace(damping=np.ones(n + 1)), f"gains.damping: expected {n} values"),
        (gains._replace(adaptation_gain=np.ones(2)), "gains.adaptation_gain: expected 3 values"),
        (gains._replace(columns=np.array([0, 0, 7])), "gains.columns: expected distinct"),
        (gains._replace(theta_max=0.0), "gains.theta_max = 0.0: must be > 0"),
        (gains._replace(reference=None), "gains.reference = None: must be a ReferenceModelParams"),
        (gains._replace(inertial_columns=7), "gains.inertial_columns = 7: must be 10 per body"),
    ]  # fmt: skip
    JointSpaceAdaptiveController(gains, np.zeros(n), np.zeros(3), DT)
    for broken, message in cases:
        with pytest.raises(InvalidInputError, match=re.escape(message)):
            JointSpaceAdaptiveController(broken, np.zeros(n), np.zeros(3), DT)
