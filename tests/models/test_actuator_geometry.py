"""Actuator geometry (3.1)-(3.8): closed form, vector form, length, Jacobian, singularities."""

import math

import numpy as np
import pytest

import adaptleg
from adaptleg.models.actuator_geometry import (
    actuator_length,
    actuator_vectors,
    actuator_velocity,
    mechanism_jacobian,
    moment_arm,
    moment_arm_from_vectors,
    moment_arm_of,
    moment_arm_zeros,
    range_contains_singularity,
)
from adaptleg.models.parameters import ActuatorGeometry


def _joints(leg):
    r, p = leg.joint_range, leg.parameters
    return [
        (r.ankle_min_rad, r.ankle_max_rad, p.ankle_actuator),
        (r.knee_min_rad, r.knee_max_rad, p.knee_actuator),
    ]


def test_closed_form_equals_vector_form_over_range(thor):
    """(3.8) equals Jᵀ·l_A/‖l_A‖ from the vectors (3.2)-(3.6) to 1e-12 m on a 0.1° grid."""
    for q_min, q_max, geometry in _joints(thor):
        for q in np.arange(q_min, q_max, math.radians(0.1)):
            assert moment_arm(q, geometry) == pytest.approx(
                moment_arm_from_vectors(q, geometry), abs=1e-12
            )


def test_moment_arm_is_derivative_of_actuator_length(thor):
    """f_m(q) agrees with a central finite difference of ‖l_A(q)‖."""
    h = 1e-6
    for q_min, q_max, geometry in _joints(thor):
        for q in np.linspace(q_min, q_max, 41):
            fd = (actuator_length(q + h, geometry) - actuator_length(q - h, geometry)) / (2 * h)
            assert moment_arm(q, geometry) == pytest.approx(fd, abs=1e-9)


def test_mechanism_jacobian_is_derivative_of_actuator_vector(thor):
    """J(q) = ∂l_A/∂q agrees with a finite difference of l_A."""
    h = 1e-6
    for q_min, q_max, geometry in _joints(thor):
        for q in np.linspace(q_min, q_max, 13):
            fd = (actuator_vectors(q + h, geometry)[2] - actuator_vectors(q - h, geometry)[2]) / (
                2 * h
            )
            np.testing.assert_allclose(mechanism_jacobian(q, geometry), fd, atol=1e-9)


def test_actuator_velocity_is_rate_of_length(thor):
    """d‖l_A‖/dt along q(t) = sin t equals f_m(q)·q̇."""
    geometry = thor.parameters.knee_actuator
    h = 1e-6
    for t in np.linspace(0.0, 3.0, 7):
        rate = (
            actuator_length(math.sin(t + h), geometry) - actuator_length(math.sin(t - h), geometry)
        ) / (2 * h)
        assert actuator_velocity(math.sin(t), math.cos(t), geometry) == pytest.approx(
            rate, abs=1e-9
        )


def test_moment_arm_positive_over_thor_range(thor):
    """Both moment arms stay positive over THOR's joint ranges (B(q) invertible, 3.13)."""
    for q_min, q_max, geometry in _joints(thor):
        assert np.all(moment_arm(np.linspace(q_min, q_max, 1001), geometry) > 0.03)


def test_zeros_are_where_moment_arm_vanishes(thor):
    """f_m is zero at the reported singular angles and changes sign across them."""
    for _, _, geometry in _joints(thor):
        for zero in moment_arm_zeros(geometry):
            assert abs(moment_arm(zero, geometry)) < 1e-12
            assert moment_arm(zero - 1e-3, geometry) * moment_arm(zero + 1e-3, geometry) < 0


def test_knee_singularity_near_64_6_degrees(thor):
    """The knee mechanism is singular near q2 = +64.6° (docs/design.md, section 3)."""
    upper = max(moment_arm_zeros(thor.parameters.knee_actuator))
    assert math.degrees(upper) == pytest.approx(64.6, abs=0.1)


def test_range_contains_singularity():
    """A range over a zero is flagged, one beside it is not, across the ±180° seam too."""
    geometry = ActuatorGeometry(0.098101, 0.311072, 0.060438, -0.056243)
    low, high = moment_arm_zeros(geometry)
    assert range_contains_singularity(high - 0.1, high + 0.1, geometry)
    assert range_contains_singularity(low - 0.1, low + 0.1, geometry)
    assert not range_contains_singularity(low + 0.1, high - 0.1, geometry)
    # A zero at angle z is also at z - 2π: a range just below -π + (z - π) must see it.
    assert range_contains_singularity(high - 2 * math.pi - 0.1, high - 2 * math.pi + 0.1, geometry)


def test_public_moment_arm_shapes(thor):
    """adaptleg.moment_arm returns a float for a scalar and keeps an array's shape."""
    geometry = thor.parameters.knee_actuator
    assert isinstance(adaptleg.moment_arm(0.1, geometry), float)
    grid = np.zeros((3, 4))
    assert adaptleg.moment_arm(grid, geometry).shape == (3, 4)
    assert adaptleg.moment_arm(0.0, geometry) == pytest.approx(0.0658596, abs=1e-6)


def test_the_moment_arm_from_a_callers_sine_and_cosine_is_the_same_number():
    """The loops pass the sines and cosines they have (``moment_arm_of``): to the bit the same."""
    geometry = adaptleg.SagittalLeg.thor().parameters.knee_actuator
    for q in np.linspace(-2.0, 0.5, 41):
        assert moment_arm_of(math.cos(q), math.sin(q), geometry) == moment_arm(q, geometry)
