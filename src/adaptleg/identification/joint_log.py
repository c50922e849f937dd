"""What identification reads of a run directory: the joint angles and the joint torques over
time, and the leg the run moved.

The torques are what a real leg measures: a strut-driven joint's from the struts' forces (the
load cells) through the moment arms at the measured angles, τ = (∂L/∂q)ᵀ·F (virtual work); any
other joint's is its logged torque (a rotary drive's, from its current). The velocities and
accelerations are not read, even where a simulation logs them: a board logs angles only
(``least_squares.filtered_motion`` differentiates them). Each torque is held for a control
period (``torque_hold_s``), which delays it by half of one against the motion.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from adaptleg.config import flatten
from adaptleg.errors import AdaptLegError
from adaptleg.export.run_files import read_run_files

if TYPE_CHECKING:
    from adaptleg.models.urdf_leg import UrdfLeg

MIN_SAMPLES = 100


class JointLog(NamedTuple):
    """A run's angles and torques, on the leg it moved."""

    directory: Path
    scenario: str
    config: dict  # flat, as the run was configured
    leg: UrdfLeg
    time_s: np.ndarray  # (samples,)
    q_rad: np.ndarray  # (samples, joints)
    torque_n_m: np.ndarray  # (samples, joints)
    q_desired_rad: np.ndarray | None  # the reference, where the log has it
    torque_hold_s: float  # how long each logged torque was held (0: it changed smoothly)


def _column(files, name: str, directory: Path) -> np.ndarray:
    if name not in files.table.column_names:
        raise AdaptLegError(f"{directory}: its signals have no {name} (identification reads "
                            "each joint's angle, and each strut's force or joint's torque)")
    return np.asarray(files.table.column(name).to_numpy(), dtype=float)


def read_joint_log(directory: str | Path) -> JointLog:
    """The angles and torques of a run of a URDF scenario (``urdf-*``, or any run whose
    configuration names its ``urdf_file``).

    Raises:
        AdaptLegError: Not a run directory, not a URDF leg's run, a signal missing, or too few
            or non-finite samples.
    """
    from adaptleg.models.strut_actuators import load_struts
    from adaptleg.models.urdf_leg import UrdfLeg
    from adaptleg.scenarios.urdf_simulations import run_leg_files

    directory = Path(directory)
    files = read_run_files(directory)
    config = flatten(files.config)
    if files.kind != "run" or "urdf_file" not in config:
        raise AdaptLegError(f"{directory}: a run of {files.scenario or 'no scenario'!r}, not of "
                            "a URDF leg (allowed: runs of urdf-tracking, urdf-squat, "
                            "urdf-sagittal-tracking or a scenario with urdf_file set)")
    urdf, actuators = run_leg_files(config, files.scenario)
    leg = UrdfLeg.from_urdf(urdf, list(config["joints"]) or None)
    struts = load_struts(actuators) if actuators is not None else ()
    time = _column(files, "time_s", directory)
    q = np.column_stack([_column(files, f"q_{j}_rad", directory) for j in leg.joint_names])
    torque = _torques(files, leg, struts, q, directory)
    if len(time) < MIN_SAMPLES or not (np.all(np.isfinite(q)) and np.all(np.isfinite(torque))):
        raise AdaptLegError(f"{directory}: {len(time)} samples (allowed: at least "
                            f"{MIN_SAMPLES}, every angle and torque finite)")  # fmt: skip
    names = [f"qd_{j}_rad" for j in leg.joint_names]
    desired = (np.column_stack([_column(files, name, directory) for name in names])
               if all(name in files.table.column_names for name in names) else None)  # fmt: skip
    return JointLog(directory, files.scenario, config, leg, time, q, torque, desired,
                    torque_hold_s(config))  # fmt: skip


def torque_hold_s(config: dict) -> float:
    """How long the leg was driven by each logged torque: a controller period, held by its
    drives until the next; none when the controller ran at the plant's rate (``ideal``)."""
    if config.get("ideal", False) or "controller_rate_hz" not in config:
        return 0.0
    return 1.0 / float(config["controller_rate_hz"])


def _torques(files, leg, struts, q: np.ndarray, directory: Path) -> np.ndarray:
    """τ per sample: the struts' forces through their moment arms at q, the other joints'
    logged torques."""
    from adaptleg.models.strut_actuators import StrutKinematics, driven_joints

    driven = driven_joints(struts, leg.joint_names)
    torque = np.column_stack([
        np.zeros(len(q)) if i in driven else _column(files, f"torque_{j}_n_m", directory)
        for i, j in enumerate(leg.joint_names)])  # fmt: skip
    if struts:
        kinematics = StrutKinematics(leg, struts)
        forces = np.column_stack([_column(files, f"force_{s.name}_n", directory)
                                  for s in struts])  # fmt: skip
        for k in range(len(q)):
            _, arms = kinematics.lengths_and_moment_arms(q[k])
            torque[k, driven] = (arms.T @ forces[k])[driven]
    return torque
