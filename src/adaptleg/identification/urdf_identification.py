"""What identifying a URDF leg needs of it: its identification regressor (Pinocchio's joint
torque regressor with each joint's rotor-inertia, viscous and Coulomb columns), the base
parameters of that regressor, the torques its CAD parameters ask, and its limits (the URDF's
position, velocity and effort limits, and its struts' forces: what the drives' peak current
pushes through each ball screw)."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from adaptleg.identification.excitation import LegLimits
from adaptleg.models.base_parameters import BaseParameters, base_parameters, stacked_regressor
from adaptleg.models.slotine_li_regressor import extra_columns
from adaptleg.models.strut_actuators import driven_joints
from adaptleg.simulation.actuator_parameters import screw_force_per_amp

if TYPE_CHECKING:
    from adaptleg.models.strut_actuators import StrutKinematics
    from adaptleg.models.urdf_leg import UrdfLeg

BASE_STATES = 200  # random states the base parameters are found over (as the URDF law's)


class UrdfIdentification(NamedTuple):
    leg: UrdfLeg
    base: BaseParameters
    cad: np.ndarray  # π of the drawn leg, with no rotor inertia or friction
    struts: StrutKinematics | None = None  # (None: no struts)
    strut_force_limits_n: np.ndarray = np.zeros(0)  # each strut's, from its drive's peak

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


    def strut_loads(self, q: np.ndarray, torque: np.ndarray) -> np.ndarray:
        """|F|/F_max of each strut at each sample (samples, struts): the forces that give the
        strut-driven joints' torques at the angles q (arms(q)ᵀ·F = τ, one strut per driven
        joint)."""
        if self.struts is None:
            return np.zeros((len(q), 0))
        kinematics = self.struts
        driven = driven_joints(kinematics.struts, self.leg.joint_names)
        loads = np.empty((len(q), len(kinematics.struts)))
        for k in range(len(q)):
            _, arms = kinematics.lengths_and_moment_arms(q[k])
            forces = np.linalg.solve(arms[:, driven].T, torque[k, driven])
            loads[k] = np.abs(forces) / self.strut_force_limits_n
        return loads


def strut_force_limit_n(strut, actuator) -> float:
    """What a strut's drive pushes at its peak current through its ball screw (its own lead,
    the actuator's motor, drive and efficiency): 2π·η·k_t·I_peak / lead [N]."""
    screw = actuator.transmission._replace(lead_m=strut.lead_m)
    return screw_force_per_amp(actuator.motor, screw) * actuator.motor.peak_current_a


def urdf_identification(leg: UrdfLeg, struts: tuple = ()) -> UrdfIdentification:
    """The identification of ``leg`` (a ``UrdfLeg``), driven by ``struts`` (``Strut``s of its
    sidecar, each with THOR's motor and drive) where it has them."""

    def at_random(rng: np.random.Generator) -> np.ndarray:
        q = leg.random_state(rng)
        dq, ddq = rng.normal(size=(2, leg.n))
        return np.hstack([leg.torque_regressor(q, dq, ddq), extra_columns(dq, ddq)])

    base = base_parameters(stacked_regressor(at_random, BASE_STATES))
    cad = np.concatenate([leg.inertial_parameters(), np.zeros(3 * leg.n)])
    if not struts:
        return UrdfIdentification(leg, base, cad)
    from adaptleg.models.strut_actuators import StrutKinematics
    from adaptleg.simulation.actuator_parameters import load_actuator_description

    actuator = load_actuator_description()
    limits = np.array([strut_force_limit_n(strut, actuator) for strut in struts])
    return UrdfIdentification(leg, base, cad, StrutKinematics(leg, struts), limits)
