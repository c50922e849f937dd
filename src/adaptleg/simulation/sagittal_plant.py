"""The sagittal 2-DOF leg of chapter 3 as a plant, pushed at the hip.

State x = [q1, q2, q̇1, q̇2] in rad, rad/s; actuation u = [u_ankle, u_knee], the actuator forces
[N] (τ = B(q)·u, (3.13)). The dynamics are (3.14)–(3.16) with the hip force of (3.81): the pushes
(``pushes.push_table`` rows) are part of the plant, a function of time.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.models.parameters import SagittalParameters
from adaptleg.models.sagittal_dynamics import forward_dynamics_scalars
from adaptleg.simulation.pushes import hip_force_at
from adaptleg.simulation.rk4 import register_plant


class SagittalLegPlant(NamedTuple):
    """The true leg (payload included) and its pushes (rows of start, duration, F_x, F_y)."""

    STATE_SIZE = 4

    leg: SagittalParameters
    pushes: np.ndarray


@kernel(inline="always")
def sagittal_leg_derivative(plant, x, u, t):
    """(q̇1, q̇2, q̈1, q̈2) of (3.14) with the pushes' hip force at t, for forces u [N]."""
    fx, fy = hip_force_at(plant.pushes, t)
    ddq1, ddq2 = forward_dynamics_scalars(x[0], x[1], x[2], x[3], u[0], u[1], fx, fy, plant.leg)
    return (x[2], x[3], ddq1, ddq2)


# One RK4 step of this plant, for the loops that integrate it alone (``rk4.register_plant``).
sagittal_leg_step = register_plant(SagittalLegPlant, sagittal_leg_derivative)
