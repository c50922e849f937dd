"""Desired actuator force F_d(t): a piecewise-linear base plus a sinusoid (chapter 4's steps,
ramps, sines and cosines). Breakpoint times must not decrease; equal times make a step."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.errors import ConfigurationError


class ForceTrajectory(NamedTuple):
    """Breakpoints [s], [N] of the base, and A·sin(ω·t + φ) on top [N, rad/s, rad]."""

    times_s: np.ndarray
    values_n: np.ndarray
    amplitude_n: float
    omega_rad_per_s: float
    phase_rad: float


def force_trajectory(times_s, values_n, amplitude_n=0.0, omega_rad_per_s=0.0, phase_rad=0.0):
    """Validated ``ForceTrajectory``."""
    times = np.asarray(times_s, dtype=float).reshape(-1)
    values = np.asarray(values_n, dtype=float).reshape(-1)
    if times.size == 0 or times.size != values.size:
        raise ConfigurationError(
            "force trajectory: needs as many breakpoint values as times (>= 1)"
        )
    if (
        np.any(np.diff(times) < 0)
        or not np.all(np.isfinite(times))
        or not np.all(np.isfinite(values))
    ):
        raise ConfigurationError(
            "force trajectory: breakpoint times must be finite and non-decreasing"
        )
    return ForceTrajectory(
        times, values, float(amplitude_n), float(omega_rad_per_s), float(phase_rad)
    )


@kernel
def desired_force(trajectory, t):
    """F_d(t) [N]: the base held before the first and after the last breakpoint."""
    times, values = trajectory.times_s, trajectory.values_n
    if t <= times[0]:
        base = values[0]
    elif t >= times[-1]:
        base = values[-1]
    else:
        i = np.searchsorted(times, t, side="right") - 1
        span = times[i + 1] - times[i]
        base = (
            values[i + 1]
            if span == 0.0
            else values[i] + (values[i + 1] - values[i]) * (t - times[i]) / span
        )
    return base + trajectory.amplitude_n * math.sin(
        trajectory.omega_rad_per_s * t + trajectory.phase_rad
    )
