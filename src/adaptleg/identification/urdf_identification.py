"""What identifying a URDF leg needs of it: its identification regressor (Pinocchio's joint
torque regressor with each joint's rotor-inertia, viscous and Coulomb columns), the base
parameters of that regressor, the torques its CAD parameters ask, and its limits (the URDF's
position, velocity and effort limits)."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from adaptleg.identification.excitation import LegLimits
from adaptleg.models.base_parameters import BaseParameters, base_parameters, stacked_regressor
from adaptleg.models.slotine_li_regressor import extra_columns

if TYPE_CHECKING:
    from adaptleg.models.urdf_leg import UrdfLeg

BASE_STATES = 200  # random states the base parameters are found over (as the URDF law's)


class UrdfIdentification(NamedTuple):
    leg: UrdfLeg
    base: BaseParameters
    cad: np.ndarray  # π of the drawn leg, with no rotor inertia or friction

    def regressor(self, q, dq, ddq) -> np.ndarray:
        """[R(q, q̇, q̈) | rotor inertia, viscous, Coulomb per joint] (n, 10·bodies + 3n)."""
        return np.hstack([self.leg.torque_regressor(q, dq, ddq), extra_columns(dq, ddq)])

    @property
    def limits(self) -> LegLimits:
        model = self.leg.model
        low = np.where(np.isfinite(model.lowerPositionLimit), model.lowerPositionLimit, -np.pi)
        high = np.where(np.isfinite(model.upperPositionLimit), model.upperPositionLimit, np.pi)
        return LegLimits(np.asarray(low, float), np.asarray(high, float),
                         np.asarray(model.velocityLimit, float),
                         np.asarray(model.effortLimit, float))  # fmt: skip


def urdf_identification(leg: UrdfLeg) -> UrdfIdentification:
    """The identification of ``leg`` (a ``UrdfLeg``)."""

    def at_random(rng: np.random.Generator) -> np.ndarray:
        q = leg.random_state(rng)
        dq, ddq = rng.normal(size=(2, leg.n))
        return np.hstack([leg.torque_regressor(q, dq, ddq), extra_columns(dq, ddq)])

    base = base_parameters(stacked_regressor(at_random, BASE_STATES))
    cad = np.concatenate([leg.inertial_parameters(), np.zeros(3 * leg.n)])
    return UrdfIdentification(leg, base, cad)
