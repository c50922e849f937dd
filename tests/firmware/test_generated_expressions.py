"""The firmware's f_m is generated from the symbolic model, and equals the model's closed form."""

import math

import numpy as np
import sympy as sp

from adaptleg.firmware.generated_expressions import (
    GENERATED,
    moment_arm_expression,
    moment_arm_header,
)
from adaptleg.firmware.host_library import firmware_directory
from adaptleg.models.actuator_geometry import moment_arm_at
from adaptleg.models.parameters import ActuatorGeometry


def test_the_checked_in_header_is_the_generators():
    checked_in = (firmware_directory().parent / GENERATED).read_text()
    assert checked_in == moment_arm_header(), (
        f"regenerate: python -m adaptleg.firmware.generated_expressions > {GENERATED}"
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
