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
    a = trajectory.amplitude_rad[joint]
    w = trajectory.omega_rad_per_s[joint]
    angle = w * t + trajectory.phase_rad[joint]
    s, c = math.sin(angle), math.cos(angle)
    return trajectory.offset_rad[joint] + a * s, a * w * c, -a * w * w * s


def trajectory_from_config(config: dict) -> SineTrajectory:
    """The ``trajectory.*`` keys of a scenario configuration (a number or one per joint)."""
    return sine_trajectory(
        config["trajectory.offset_deg"],
        config["trajectory.amplitude_deg"],
        config["trajectory.omega_rad_per_s"],
        config["trajectory.phase_rad"],
    )
