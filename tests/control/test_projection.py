"""Projection operator (3.74)-(3.76): identity in Ω_0, θ stays in Ω_1, continuity."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from adaptleg.control.projection import (
    project_into,
    projected_euler_step_into,
    projection_function,
)

THETA_MAX, EPS = 2.0, 0.2
vec3 = st.lists(st.floats(-50, 50), min_size=3, max_size=3).map(np.array)


def _proj(theta, y):
    out = np.empty_like(y)
    project_into(out, theta, y, THETA_MAX, EPS)
    return out


@given(theta=vec3, y=vec3)
def test_unchanged_inside_omega0(theta, y):
    """Proj(θ, y) = y wherever f(θ) < 0."""
    if projection_function(theta, THETA_MAX, EPS) < 0:
        np.testing.assert_array_equal(_proj(theta, y), y)


@given(theta=vec3, y=vec3)
def test_inward_directions_unchanged(theta, y):
    """Where ∇fᵀy ≤ 0 the law is not modified, even outside Ω_0."""
    if theta @ y <= 0:
        np.testing.assert_array_equal(_proj(theta, y), y)


@given(
    start=vec3,
    steps=st.lists(st.tuples(vec3, st.floats(1e-4, 0.5)), min_size=1, max_size=40),
)
def test_theta_never_leaves_omega1(start, steps):
    """For any sequence of laws y and steps dt, θ stays in Ω_1 = {f ≤ 1} (erratum 5)."""
    theta = start
    if np.linalg.norm(theta) > THETA_MAX:  # start inside Ω_0
        theta = theta / np.linalg.norm(theta) * THETA_MAX * 0.99
    for y, dt in steps:
        new = np.empty(3)
        projected_euler_step_into(new, theta, y * 100, dt, THETA_MAX, EPS)
        theta = new
        assert projection_function(theta, THETA_MAX, EPS) <= 1.0 + 1e-12


@given(direction=vec3, y=vec3)
def test_continuous_across_boundary(direction, y):
    """Across ∂Ω_0 the operator changes by O(δ): no jump."""
    norm = np.linalg.norm(direction)
    if norm < 1e-3:
        return
    unit = direction / norm
    inside = unit * THETA_MAX * (1 - 1e-9)
    outside = unit * THETA_MAX * (1 + 1e-9)
    np.testing.assert_allclose(
        _proj(inside, y), _proj(outside, y), atol=1e-6 * (1 + np.abs(y).max())
    )


def test_outward_component_removed_on_omega1_boundary():
    """On ∂Ω_1 (f = 1) an outward law loses its radial component: θᵀ·Proj = 0."""
    theta = np.array([1.0, 1.0, 0.0]) / math.sqrt(2) * THETA_MAX * math.sqrt(1 + EPS)
    y = np.array([3.0, 1.0, -2.0])
    assert theta @ _proj(theta, y) == pytest.approx(0.0, abs=1e-12)


def test_disabled_with_infinite_bound():
    """θ_max = inf: Proj(θ, y) = y and the step is plain Euler."""
    theta, y = np.array([1e6, 0.0, 0.0]), np.array([1.0, 2.0, 3.0])
    out = np.empty(3)
    project_into(out, theta, y, math.inf, EPS)
    np.testing.assert_array_equal(out, y)
    projected_euler_step_into(out, theta, y, 0.1, math.inf, EPS)
    np.testing.assert_allclose(out, theta + 0.1 * y)
