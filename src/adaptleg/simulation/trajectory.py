"""Desired joint trajectories q_d(t) = offset + A·sin(ω·t + φ), per joint, with q̇_d and q̈_d.

The thesis's trajectories are all of this form: −20°·sin t and 30°·sin t (3.4), 20°·cos(0.5·t)
(5.3, φ = π/2), constant set points (A = 0), and the squat −25°·(1 − cos(2π·t/10)).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel


class SineTrajectory(NamedTuple):
    """Per-joint arrays [rad, rad, rad/s, rad]."""

    offset_rad: np.ndarray
    amplitude_rad: np.ndarray
    omega_rad_per_s: np.ndarray
    phase_rad: np.ndarray


def sine_trajectory(offset_deg, amplitude_deg, omega_rad_per_s, phase_rad) -> SineTrajectory:
    """Build from degrees (the scenarios' unit); each argument has one entry per joint."""
    arrays = [np.atleast_1d(np.asarray(v, dtype=float)) for v in (offset_deg, amplitude_deg)]
    return SineTrajectory(
        np.radians(arrays[0]),
        np.radians(arrays[1]),
        np.atleast_1d(np.asarray(omega_rad_per_s, dtype=float)),
        np.atleast_1d(np.asarray(phase_rad, dtype=float)),
    )


@kernel
def desired_at(trajectory, joint, t):
    """(q_d, q̇_d, q̈_d) of one joint at time t [rad, rad/s, rad/s²]."""
    angle = trajectory.omega_rad_per_s[joint] * t + trajectory.phase_rad[joint]
    return _desired_of(trajectory, joint, math.sin(angle), math.cos(angle))


@kernel(inline="always")
def desired_into(trajectory, t, qd, dqd, ddqd):
    """``desired_at`` of every joint into ``qd``, ``dqd``, ``ddqd`` (shape (joints,)).

    A joint whose angle ω·t + φ equals the previous joint's reuses its sine and cosine (the
    thesis's sagittal trajectories share ω and φ): sagittal-tracking 0.97× with it, and the
    result the same to the bit.
    """
    previous, s, c = math.nan, 0.0, 0.0
    for joint in range(qd.size):
        angle = trajectory.omega_rad_per_s[joint] * t + trajectory.phase_rad[joint]
        if angle != previous:
            s, c, previous = math.sin(angle), math.cos(angle), angle
        qd[joint], dqd[joint], ddqd[joint] = _desired_of(trajectory, joint, s, c)


@kernel(inline="always")
def _desired_of(trajectory, joint, sin_angle, cos_angle):
    """(q_d, q̇_d, q̈_d) of one joint from the sine and cosine of its angle ω·t + φ."""
    a = trajectory.amplitude_rad[joint]
    w = trajectory.omega_rad_per_s[joint]
    return (
        trajectory.offset_rad[joint] + a * sin_angle,
        a * w * cos_angle,
        -a * w * w * sin_angle,
    )


def trajectory_from_config(config: dict) -> SineTrajectory:
    """The ``trajectory.*`` keys of a scenario configuration (a number or one per joint)."""
    return sine_trajectory(
        config["trajectory.offset_deg"],
        config["trajectory.amplitude_deg"],
        config["trajectory.omega_rad_per_s"],
        config["trajectory.phase_rad"],
    )
