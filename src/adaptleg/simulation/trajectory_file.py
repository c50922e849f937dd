"""An exciting trajectory as a file (TOML): what ``adaptleg excite`` writes, for a leg's
identification runs to track and the host to send (``FourierTrajectory``'s coefficients, the
joints they drive, the condition number they were designed for)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import tomli_w

from adaptleg.config import read_command_file
from adaptleg.errors import AdaptLegError, ConfigurationError
from adaptleg.simulation.trajectory import FourierTrajectory, SineTrajectory, trajectory_from_config

FORMAT = "fourier"


def trajectory_text(trajectory: FourierTrajectory, joints: tuple[str, ...], leg: str,
                    condition_number: float) -> str:  # fmt: skip
    """The file's text."""
    document = {
        "format": FORMAT,
        "leg": leg,
        "joints": list(joints),
        "period_s": float(trajectory.period_s),
        "harmonics": int(trajectory.harmonics),
        "condition_number": float(condition_number),
        "offsets_rad": [float(v) for v in trajectory.offsets_rad],
        "sine_rad_per_s": [[float(v) for v in row] for row in trajectory.sine],
        "cosine_rad_per_s": [[float(v) for v in row] for row in trajectory.cosine],
    }
    header = ("# An exciting trajectory (adaptleg excite), per joint i and harmonic l = 1..N:\n"
              "# q_i(t) = offset_i + sum_l a_il/(w l) sin(w l t) - b_il/(w l) cos(w l t), "
              "w = 2 pi / period_s\n"
              "# (Swevers et al. 1997, eq. 5); a = sine_rad_per_s, b = cosine_rad_per_s.\n")
    return header + tomli_w.dumps(document)


def read_trajectory(path: str | Path) -> tuple[FourierTrajectory, tuple[str, ...]]:
    """(the trajectory, its joints) of a file ``trajectory_text`` wrote.

    Raises:
        AdaptLegError: The file is unreadable, not TOML, or not such a trajectory.
    """
    path = Path(path)
    document = read_command_file(path, FORMAT, "trajectory", "adaptleg excite")
    try:
        joints = tuple(str(j) for j in document["joints"])
        period = float(document["period_s"])
        offsets = np.asarray(document["offsets_rad"], float)
        sine = np.asarray(document["sine_rad_per_s"], float)
        cosine = np.asarray(document["cosine_rad_per_s"], float)
    except (KeyError, TypeError, ValueError) as error:
        raise AdaptLegError(f"{path}: not a trajectory of adaptleg excite ({error})") from None
    n = len(joints)
    shapes_ok = offsets.shape == (n,) and sine.ndim == 2 and sine.shape[0] == n
    if not (shapes_ok and cosine.shape == sine.shape and sine.shape[1] >= 1):
        raise AdaptLegError(f"{path}: offsets_rad, sine_rad_per_s and cosine_rad_per_s must "
                            f"have a row per joint ({n}) and the same harmonics")  # fmt: skip
    values = np.concatenate([offsets, sine.ravel(), cosine.ravel(), [period]])
    if not (np.all(np.isfinite(values)) and period > 0.0 and math.isfinite(period)):
        raise AdaptLegError(f"{path}: its numbers must be finite and its period above 0 s")
    return FourierTrajectory(period, offsets, sine, cosine), joints


def configured_trajectory(config: dict,
                          joints: tuple[str, ...]) -> SineTrajectory | FourierTrajectory:
    """A run's desired trajectory: its ``trajectory.*`` sines, or the series of the file its
    ``trajectory.file`` names, which must drive ``joints`` (the run's, by their URDF names).

    Raises:
        AdaptLegError: The file is unreadable or not a trajectory, or it drives other joints.
    """
    if not config.get("trajectory.file"):
        return trajectory_from_config(config)
    trajectory, its_joints = read_trajectory(config["trajectory.file"])
    if its_joints != joints:
        raise ConfigurationError(
            f"trajectory.file {config['trajectory.file']}: drives joints "
            f"{', '.join(its_joints)}, this run's are {', '.join(joints)} (allowed: a file of "
            "adaptleg excite for the run's leg and joints)")  # fmt: skip
    return trajectory
