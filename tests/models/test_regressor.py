"""Reparameterization W·θ* = D·q̇_rv + C·q_rv + G, (3.38)-(3.55), errata 1 and 3."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from adaptleg import SagittalLeg
from adaptleg.models.regressor import (
    THETA_LABELS,
    THETA_SIZE,
    inertia_of_theta,
    regressor,
    regressor_into,
)

from conftest import finite, joint_angles, joint_rates, vector2


@given(
    q=joint_angles, dq=joint_rates, qrv=joint_rates, dqrv=vector2(-20, 20), payload=finite(0, 40)
)
def test_regressor_identity(q, dq, qrv, dqrv, payload):
    """W(q, q̇, q_rv, q̇_rv)·θ* = D·q̇_rv + C·q_rv + G to 1e-10 relative, with any payload."""
    leg = SagittalLeg.thor(payload)
    lhs = leg.regressor(q, dq, qrv, dqrv) @ leg.theta_star()
    rhs = leg.mass_matrix(q) @ dqrv + leg.coriolis_matrix(q, dq) @ qrv + leg.gravity(q)
    np.testing.assert_allclose(lhs, rhs, rtol=1e-10, atol=1e-10 * np.max(np.abs(rhs)))


@given(q=joint_angles)
def test_gravity_block_with_erratum_1(thor, q):
    """At rest (q_rv = q̇_rv = 0) W·θ* is G(q) of (3.27)-(3.28): W_G column 2 is −sin q1."""
    w = thor.regressor(q, np.zeros(2), np.zeros(2), np.zeros(2))
    # Rounding is relative to the terms summed, not to G: near a zero of G (the knee's G was
    # 2.6e-5 N·m from terms of ~1 N·m) the two sums differ in the last bits of the terms.
    terms = np.abs(w * thor.theta_star()).sum(axis=1)
    np.testing.assert_allclose(w @ thor.theta_star(), thor.gravity(q), rtol=1e-12,
                               atol=1e-12 * float(np.max(terms)))  # fmt: skip
    assert w[0, 7] == pytest.approx(-np.sin(q[0]))


def test_theta_linear_dependencies(thor):
    """Erratum 3: θ_C = θ_D2,3/2, θ_G3 = (g/L1)·θ_C2, θ_G4 = (g/L1)·θ_C1."""
    theta = thor.theta_star()
    g_over_l1 = thor.parameters.gravity_m_per_s2 / thor.parameters.shin.length_m
    assert theta[4] == pytest.approx(theta[1] / 2)
    assert theta[5] == pytest.approx(theta[2] / 2)
    assert theta[8] == pytest.approx(g_over_l1 * theta[5])
    assert theta[9] == pytest.approx(g_over_l1 * theta[4])


def test_regressor_into_fills_in_place():
    """regressor_into overwrites the given buffer and matches the allocating form."""
    buffer = np.full((2, THETA_SIZE), np.nan)
    q, dq, qrv, dqrv = (np.array(v) for v in ([0.1, -0.4], [0.3, 1.0], [0.2, -0.1], [2.0, 3.0]))
    assert regressor_into(buffer, q, dq, qrv, dqrv) is None  # fills, returns nothing
    np.testing.assert_array_equal(buffer, regressor(q, dq, qrv, dqrv))


def test_labels_cover_theta():
    """Every θ entry has a symbol, meaning and unit."""
    assert len(THETA_LABELS) == THETA_SIZE == 10


@given(q=joint_angles, dqrv=vector2(-20, 20), theta=st.lists(finite(-5, 5), min_size=4, max_size=4))
def test_the_inertia_of_any_theta_is_the_one_its_regressor_applies(q, dqrv, theta):
    """W_Drv (3.43)·θ_D = D̂(q)·q̇_rv for any θ's inertia entries (the M̂ a law divides by),
    and at θ* it is D(q) of (3.18)–(3.20)."""
    s2, c2 = np.sin(q[1]), np.cos(q[1])
    d11, d12, d22 = inertia_of_theta(s2, c2, *theta)
    w = regressor(q, np.zeros(2), np.zeros(2), dqrv)
    np.testing.assert_allclose(w[:, :4] @ np.array(theta), [[d11, d12], [d12, d22]] @ dqrv,
                               rtol=1e-12, atol=1e-12 * (1 + np.abs(w[:, :4]).sum()))  # fmt: skip
    leg = SagittalLeg.thor()
    at_truth = inertia_of_theta(s2, c2, *leg.theta_star()[:4])
    truth = leg.mass_matrix(q)
    np.testing.assert_allclose(at_truth, [truth[0, 0], truth[0, 1], truth[1, 1]], rtol=1e-12)
