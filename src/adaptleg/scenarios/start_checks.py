"""Refusing a start the model cannot describe, before anything runs: the same for every scenario.

A start outside the leg's joint range (which the leg file keeps clear of the actuators'
singular angles) cannot be a valid run: the leg would begin past a stop, or past the angle where
its actuator's moment arm (3.8) vanishes.
"""

from __future__ import annotations

import math

from adaptleg.errors import ConfigurationError
from adaptleg.models.parameters import JointRange


def check_start(
    key: str, ankle_rad: float | None, knee_rad: float, joint_range: JointRange
) -> None:
    """One line naming ``key`` when the ankle or knee start is outside ``joint_range``."""
    bounds = {"ankle": (ankle_rad, joint_range.ankle_min_rad, joint_range.ankle_max_rad),
              "knee": (knee_rad, joint_range.knee_min_rad, joint_range.knee_max_rad)}  # fmt: skip
    for joint, (q, low, high) in bounds.items():
        if q is not None and not math.isfinite(q):
            raise ConfigurationError(f"{key}: the {joint} start is {q}, expected a finite angle")
        if q is not None and not low <= q <= high:
            raise ConfigurationError(
                f"{key}: the {joint} starts at {math.degrees(q):.4g}°, outside its range "
                f"{math.degrees(low):.4g}° to {math.degrees(high):.4g}° (the leg file's)"
            )
