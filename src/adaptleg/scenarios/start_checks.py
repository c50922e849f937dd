"""Refusing a start the model cannot describe, before anything runs: the same for every scenario;
and the knee law's start from an identified file (``knee.theta0_file``).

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


# The knee controllers that start from the configured θ(0) (``ideal`` starts from θ*, ``pd``
# has none): those a ``knee.theta0_file`` can start.
KNEE_THETA0_FILE_KEY = "knee.theta0_file"


def identified_knee_theta(config: dict):
    """θ(0) of the knee law from ``knee.theta0_file`` (None when it is empty).

    Raises:
        ConfigurationError: A controller that does not start from a configured θ.
        AdaptLegError: The file is not an identification of a rig's knee.
    """
    path = config[KNEE_THETA0_FILE_KEY]
    if not path:
        return None
    if config["controller"] in ("ideal", "pd"):
        raise ConfigurationError(f"{KNEE_THETA0_FILE_KEY} with controller = "
                                 f"{config['controller']!r}, which does not start from a "
                                 "configured θ (allowed: adaptive, computed-torque, or a law "
                                 "of one's own)")  # fmt: skip
    from adaptleg.models.identified_file import read_knee_theta

    return read_knee_theta(path)
