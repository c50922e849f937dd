"""The firmware's f_m and knee regressor are generated from the symbolic models, and equal the
package's closed forms."""

import math

import numpy as np
import sympy as sp

from adaptleg.firmware.generated_expressions import (
    GENERATED,
    knee_regressor_terms,
    knee_torque_in_theta,
    moment_arm_expression,
)
from adaptleg.firmware.host_library import firmware_directory
from adaptleg.models.actuator_geometry import moment_arm_at
from adaptleg.models.knee_model import knee_gravity_torque, knee_velocity_cross_momentum
from adaptleg.models.parameters import ActuatorGeometry, KneeModelParameters


def test_the_checked_in_headers_are_the_generators():
    for path, text in GENERATED.items():
        checked_in = (firmware_directory().parent / path).read_text()
        assert checked_in == text(), (
            f"{path}: regenerate: python -m adaptleg.firmware.generated_expressions"
        )


def test_the_derived_expression_is_the_closed_form_of_3_8():
    """On random geometries and angles, the sympy derivation gives the package's f_m."""
    expression, symbols = moment_arm_expression()
    f = sp.lambdify(symbols, expression, "math")
    rng = np.random.default_rng(3)
    for _ in range(500):
        x1, y1, x2, y2 = rng.uniform(-0.4, 0.4, 4)
        q = rng.uniform(-math.pi, math.pi)
        arm = moment_arm_at(q, ActuatorGeometry(x1, y1, x2, y2))
        assert math.isclose(f(x1, y1, x2, y2, math.sin(q), math.cos(q)), arm, rel_tol=1e-12,
                            abs_tol=1e-15)  # fmt: skip


def test_the_knee_regressor_gives_the_torque_of_the_knee_model():
    """Y·θ + v_K × P, from the derivation, equals J·α − (gravity's torque) + v_K × P computed
    by the package's kernels of (5.5)–(5.7), on random thighs and states; and Y is (5.24)–(5.25)'s
    (cos φ, sin φ, q̈_r)."""
    row, coupling = knee_regressor_terms()
    _, theta, signals = knee_torque_in_theta()
    c, s, a = signals[:3]
    assert row == [c, s, a]
    torque = sp.lambdify((*theta, *signals), sum(y * t for y, t in zip(row, theta)) + coupling)
    rng = np.random.default_rng(5)
    g = 9.81
    for _ in range(500):
        thigh = KneeModelParameters(rng.uniform(0.01, 1.0), *rng.uniform(-0.3, 0.3, 2),
                                    rng.uniform(0.5, 40.0))  # fmt: skip
        phi, dphi, alpha = rng.uniform(-3, 3), rng.uniform(-5, 5), rng.uniform(-50, 50)
        knee_velocity = rng.uniform(-1, 1, 2)
        weight = thigh.mass_kg * g
        theta_values = (weight * thigh.com_x_m, -weight * thigh.com_y_m, thigh.inertia_kg_m2)
        expected = (thigh.inertia_kg_m2 * alpha - knee_gravity_torque(phi, thigh, g)
                    + knee_velocity_cross_momentum(phi, dphi, knee_velocity, thigh))  # fmt: skip
        got = torque(*theta_values, math.cos(phi), math.sin(phi), alpha, dphi, *knee_velocity, g)
        assert math.isclose(got, expected, rel_tol=1e-11, abs_tol=1e-11)
