"""Sagittal 2-DOF dynamics (3.9)-(3.28), (3.81): structure, energy, Jacobians, inputs."""

import math

import numpy as np
import pytest
from hypothesis import given

from adaptleg import InvalidInputError, SagittalLeg
from adaptleg.models.sagittal_dynamics import joint_trig
from adaptleg.simulation.rk4 import rk4_advance
from adaptleg.simulation.sagittal_plant import SagittalLegPlant

from conftest import joint_angles, joint_rates, vector2
from integration_helpers import rk4_step


def _mass_rate(leg, q, dq, h=1e-6):
    """Ḋ = dD/dt along q̇, by a central difference."""
    return (leg.mass_matrix(q + h * dq) - leg.mass_matrix(q - h * dq)) / (2 * h)


def test_mass_matrix_symmetric_positive_definite_over_range(thor):
    """D(q) is symmetric positive definite on a grid over the joint range."""
    r = thor.joint_range
    for q1 in np.linspace(r.ankle_min_rad, r.ankle_max_rad, 15):
        for q2 in np.linspace(r.knee_min_rad, r.knee_max_rad, 15):
            d = thor.mass_matrix([q1, q2])
            assert d[0, 1] == d[1, 0]
            assert np.all(np.linalg.eigvalsh(d) > 0)


@given(q=joint_angles, dq=joint_rates)
def test_mass_rate_minus_twice_coriolis_is_skew(thor, q, dq):
    """Ḋ − 2C is skew-symmetric (the property the proofs of (3.61), (3.70) use)."""
    n = _mass_rate(thor, q, dq) - 2 * thor.coriolis_matrix(q, dq)
    np.testing.assert_allclose(n + n.T, 0.0, atol=1e-8)


@given(q=joint_angles, dq=joint_rates, u=vector2(-500, 500), force=vector2(-100, 100))
def test_power_balance(thor, q, dq, u, force):
    """dE/dt = q̇ᵀ·(B·u + J_Hᵀ·F): the forward dynamics spends exactly the input power."""
    ddq = thor.forward_dynamics(q, dq, u, hip_force=force)
    d = thor.mass_matrix(q)
    energy_rate = dq @ d @ ddq + 0.5 * dq @ _mass_rate(thor, q, dq) @ dq + thor.gravity(q) @ dq
    power = dq @ (thor.input_matrix(q) @ u) + (thor.hip_jacobian(q) @ dq) @ force
    assert energy_rate == pytest.approx(power, abs=1e-6 * (1 + abs(power)))


@given(q=joint_angles)
def test_gravity_is_gradient_of_potential(thor, q):
    """G(q) = ∂V/∂q (3.12), by central differences."""
    h = 1e-6
    grad = [
        (thor.potential_energy(q + h * e) - thor.potential_energy(q - h * e)) / (2 * h)
        for e in np.eye(2)
    ]
    np.testing.assert_allclose(thor.gravity(q), grad, atol=1e-7)


@given(q=joint_angles)
def test_hip_jacobian_is_derivative_of_hip_position(thor, q):
    """J_H(q) agrees with a finite difference of the hip position."""
    h = 1e-6
    columns = [
        (thor.hip_position(q + h * e) - thor.hip_position(q - h * e)) / (2 * h) for e in np.eye(2)
    ]
    np.testing.assert_allclose(thor.hip_jacobian(q), np.column_stack(columns), atol=1e-9)


def test_upright_hip_and_gravity(thor):
    """Upright (q = 0) the hip is at (0, L1 + L2) and gravity acts through the centres of mass."""
    p = thor.parameters
    np.testing.assert_allclose(thor.hip_position([0, 0]), [0.0, p.shin.length_m + p.thigh.length_m])
    g2 = p.thigh.mass_kg * p.gravity_m_per_s2 * p.thigh.com_x_m
    g1 = p.shin.mass_kg * p.gravity_m_per_s2 * p.shin.com_x_m + g2
    np.testing.assert_allclose(thor.gravity([0, 0]), [g1, g2])


def _rk4(leg, q, dq, dt, steps):
    """``steps`` RK4 steps of the plant the simulator integrates, with u = 0 and no pushes."""
    x = np.concatenate([q, dq])
    rk4_advance(SagittalLegPlant(leg.parameters, np.zeros((0, 4))), x, (0.0, 0.0), 0, dt, steps)
    return x


def test_the_compiled_plant_is_the_models_forward_dynamics(thor):
    """The plant the loops integrate steps as an RK4 of the model's q̈ (3.14)-(3.16) does."""
    zero = np.zeros(2)

    def f(x):
        return np.concatenate([x[2:], thor.forward_dynamics(x[:2], x[2:], zero)])

    x = np.array([0.2, -0.5, 0.0, 1.0])
    expected = x.copy()
    for _ in range(200):
        expected = rk4_step(f, expected, 1e-3)
    np.testing.assert_allclose(_rk4(thor, x[:2], x[2:], 1e-3, 200), expected, rtol=1e-12)


@pytest.mark.parametrize("payload_kg", [0.0, 20.0])
def test_free_plant_conserves_energy(payload_kg):
    """With u = 0 and no damping, K + V is constant to 1e-6 over 5 s of a fine RK4 (0.2 ms)."""
    leg = SagittalLeg.thor(payload_kg)
    q0, dq0 = np.array([0.2, -0.5]), np.array([0.0, 1.0])
    energy0 = leg.kinetic_energy(q0, dq0) + leg.potential_energy(q0)
    x = _rk4(leg, q0, dq0, dt=2e-4, steps=25_000)
    energy = leg.kinetic_energy(x[:2], x[2:]) + leg.potential_energy(x[:2])
    assert abs(x[0] - q0[0]) > 1.0, "the leg must actually have fallen and swung"
    assert abs(energy - energy0) <= 1e-6 * abs(energy0)


def test_bad_inputs_are_rejected(thor):
    """A wrong shape or a non-finite value gives a one-line InvalidInputError."""
    with pytest.raises(InvalidInputError, match=r"q: expected shape \(2,\)"):
        thor.mass_matrix([0.0, 0.0, 0.0])
    with pytest.raises(InvalidInputError, match="dq: non-finite"):
        thor.coriolis_matrix([0.0, 0.0], [np.nan, 0.0])
    with pytest.raises(InvalidInputError, match="hip_force"):
        thor.forward_dynamics([0, 0], [0, 0], [0, 0], hip_force=[np.inf, 0.0])


@given(q=joint_angles)
def test_joint_trig_angle_sums_agree_with_the_sine_of_the_sum(q):
    """sin φ and cos φ by the angle-sum identities equal sin(q1 + q2), cos(q1 + q2) to a few ulp
    (the dynamics and the regressor take them that way to save a sine-cosine pair). The largest
    difference over 2·10⁶ random angles of the joint range was 3.3·10⁻¹⁶; a wrong sign is O(1)."""
    s1, c1, s2, c2, s12, c12 = joint_trig(q[0], q[1])
    assert (s1, c1, s2, c2) == (math.sin(q[0]), math.cos(q[0]), math.sin(q[1]), math.cos(q[1]))
    assert abs(s12 - math.sin(q[0] + q[1])) <= 1e-15
    assert abs(c12 - math.cos(q[0] + q[1])) <= 1e-15
