"""The knee of 5.3 with the shin fixed, as a plant: the thigh on the knee, driven by F_A.

State x = [φ, φ̇] in rad, rad/s (q1 ≡ 0, so φ = q2); actuation u = [F_A] in N. The dynamics are
(5.7) with v_K = 0 (``knee_model.fixed_knee_angular_acceleration``).
"""

from __future__ import annotations

from typing import NamedTuple

from adaptleg.compiled import kernel
from adaptleg.models.knee_model import fixed_knee_angular_acceleration
from adaptleg.models.parameters import ActuatorGeometry, KneeModelParameters
from adaptleg.simulation.rk4 import register_plant


class FixedShinKnee(NamedTuple):
    """The thigh (5.3's knee model) and the knee actuator's geometry, gravity [m/s²]."""

    STATE_SIZE = 2

    model: KneeModelParameters
    geometry: ActuatorGeometry
    gravity_m_per_s2: float


@kernel(inline="always")
def fixed_shin_knee_derivative(plant, x, u, t):
    """(φ̇, φ̈) of (5.7) with v_K = 0 for F_A = u[0], in N."""
    acceleration = fixed_knee_angular_acceleration(
        x[0], x[0], u[0], plant.model, plant.geometry, plant.gravity_m_per_s2
    )
    return (x[1], acceleration)


# One RK4 step of this plant, for the loops that integrate it alone (``rk4.register_plant``).
fixed_shin_knee_step = register_plant(FixedShinKnee, fixed_shin_knee_derivative)
