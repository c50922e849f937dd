"""The sagittal leg on MuJoCo's physics: a plant for the same compiled loops, the same laws.

``mujoco_leg_step`` takes the place of the RK4 step of ``sagittal_plant`` in the sagittal loop:
it writes the actuator forces and the pushes' hip force into the model's controls and calls
MuJoCo's ``mj_step`` (its RK4 at the model's 0.1 ms, ``models.mjcf_leg``) through its C library,
inside the compiled loop: no Python between steps. The state x = [q1, q2, q̇1, q̇2] is read back
from MuJoCo's own after each step, so the controller sees MuJoCo's leg, not adaptleg's equations.

MuJoCo's data lives in memory its Python objects own: ``MujocoLegPlant`` carries their addresses
and views of the arrays the loop touches, and ``mujoco_leg_plant`` keeps the objects alive with
it (``MujocoLeg``). Importing this module loads MuJoCo's library (the ``mujoco`` extra).
"""

from __future__ import annotations

import glob
import os
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel, library_function
from adaptleg.errors import ConfigurationError
from adaptleg.models.mjcf_leg import (
    fixed_shin_knee_spec,
    import_mujoco,
    sagittal_model,
    urdf_spec,
    with_true_leg,
)
from adaptleg.models.parameters import SagittalParameters
from adaptleg.simulation.pushes import hip_force_at


def _mj_step_function():
    """MuJoCo's ``mj_step(const mjModel*, mjData*)`` as a function the compiled loop calls by
    its symbol (its library loaded into the process once: the loop's cache stays valid)."""
    mujoco = import_mujoco()
    libraries = glob.glob(os.path.join(os.path.dirname(mujoco.__file__), "libmujoco.so*"))
    if not libraries:
        raise ConfigurationError("physics = mujoco: the mujoco package has no libmujoco.so")
    return library_function(libraries[0], "mj_step", 2)


class MujocoLegPlant(NamedTuple):
    """What the compiled step reads: MuJoCo's model and data (addresses), views of the data's
    qpos, qvel and ctrl, and the pushes (rows of start, duration, F_x, F_y)."""

    model: int
    data: int
    qpos: np.ndarray
    qvel: np.ndarray
    ctrl: np.ndarray
    pushes: np.ndarray


class MujocoLeg:
    """A MuJoCo model and its data from q(0) at rest, alive as long as this object; ``plant``
    for the loop (``pushes``: the hip's, for the sagittal leg's push actuators)."""

    def __init__(self, model, q0_rad, dt_s: float, pushes: np.ndarray | None = None) -> None:
        mujoco = import_mujoco()
        if abs(model.opt.timestep - dt_s) > 1e-15:
            raise ConfigurationError(f"physics = mujoco: its step is {model.opt.timestep:g} s, "
                                     f"the run's plant step {dt_s:g} s (plant_rate_hz = 10000)")
        self.model, self.data = model, mujoco.MjData(model)
        self.data.qpos[:] = np.atleast_1d(np.asarray(q0_rad, float))
        mujoco.mj_forward(self.model, self.data)
        pushes = np.zeros((0, 4)) if pushes is None else np.asarray(pushes, float)
        self.plant = MujocoLegPlant(self.model._address, self.data._address, self.data.qpos,
                                    self.data.qvel, self.data.ctrl, pushes)  # fmt: skip


def sagittal_mujoco_leg(leg: SagittalParameters, pushes: np.ndarray, q0_rad, payload_kg: float,
                        dt_s: float) -> MujocoLeg:
    """The sagittal leg (``models.mjcf_leg.sagittal_model``) with its pushes, from q(0)."""
    return MujocoLeg(sagittal_model(leg, payload_kg), q0_rad, dt_s, pushes)


def fixed_shin_knee_mujoco(plant, shin_length_m: float, q0_rad: float, dt_s: float) -> MujocoLeg:
    """5.3's fixed-shin knee (``knee_plant.FixedShinKnee``'s parameters) on MuJoCo, from φ(0)."""
    spec = fixed_shin_knee_spec(plant.model, plant.geometry, plant.gravity_m_per_s2,
                                shin_length_m)  # fmt: skip
    return MujocoLeg(spec.compile(), q0_rad, dt_s)


# Bound when this module is imported, which a run does only on physics = mujoco (an extra).
mj_step = _mj_step_function()


def urdf_mujoco_leg(urdf, struts, joint_names, rotary_joints, inertial, rotor_inertia_kg_m2,
                    viscous_n_m_s_per_rad, q0_rad, dt_s: float) -> MujocoLeg:
    """A URDF leg on MuJoCo as ``urdf_leg_plant.UrdfLegPlant`` models it: the true π, the
    rotor inertias and viscous friction; the struts' forces then the rotary joints' torques as
    its controls (``strut_allocation``'s actuation vector)."""
    spec = with_true_leg(urdf_spec(urdf, struts, list(joint_names)), joint_names, rotary_joints,
                         inertial, rotor_inertia_kg_m2, viscous_n_m_s_per_rad)  # fmt: skip
    return MujocoLeg(spec.compile(), q0_rad, dt_s)


@kernel(inline="always")
def mujoco_urdf_step(plant, x, u, dt):
    """One step of MuJoCo's URDF leg with the actuation u (struts' forces [N], then the rotary
    joints' torques [N·m]) held: x = [q, q̇] of its n joints."""
    for i in range(u.size):
        plant.ctrl[i] = u[i]
    mj_step(plant.model, plant.data)
    n = plant.qpos.size
    for i in range(n):
        x[i], x[n + i] = plant.qpos[i], plant.qvel[i]


@kernel(inline="always")
def mujoco_knee_step(plant, x, u, t, dt):
    """One step of MuJoCo's fixed-shin knee with the strut's force u[0] [N]: x = [φ, φ̇]."""
    plant.ctrl[0] = u[0]
    mj_step(plant.model, plant.data)
    x[0], x[1] = plant.qpos[0], plant.qvel[0]


@kernel(inline="always")
def mujoco_leg_step(plant, x, u, t, dt):
    """One step of MuJoCo's leg with actuator forces u [N] and the pushes' hip force at t: the
    new state into x. (dt is the model's own step, checked when the plant was made.)"""
    fx, fy = hip_force_at(plant.pushes, t)
    plant.ctrl[0], plant.ctrl[1], plant.ctrl[2], plant.ctrl[3] = u[0], u[1], fx, fy
    mj_step(plant.model, plant.data)
    x[0], x[1], x[2], x[3] = plant.qpos[0], plant.qpos[1], plant.qvel[0], plant.qvel[1]
