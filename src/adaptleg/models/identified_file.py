"""The file of an identified leg (``adaptleg identify`` writes it; ``law.theta0_file`` and
``knee.theta0_file`` read it): its base parameters with their standard deviations, and what a
law starts from. For a URDF leg that is the full parameters of the physical leg nearest them, in
the identification regressor's columns (``identification_columns``); for the knee of a rig of
chapter 5 it is the knee law's θ (``model = "knee"``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import tomli_w

from adaptleg.config import read_command_file
from adaptleg.errors import AdaptLegError
from adaptleg.models.urdf_leg import BODY_PARAMETER_NAMES

FORMAT = "identified"
EXTRA_NAMES = ("rotor_inertia", "viscous", "coulomb")  # each joint's, after the bodies'


def identification_columns(joints: tuple[str, ...]) -> list[str]:
    """The identification regressor's columns: each body's (named by its joint) 10 inertial
    parameters, then each joint's 3 extras."""
    return ([f"{j}.{p}" for j in joints for p in BODY_PARAMETER_NAMES]
            + [f"{j}.{e}" for j in joints for e in EXTRA_NAMES])  # fmt: skip


def identified_text(joints: tuple[str, ...], summary: dict, base: list[tuple[str, float, float]],
                    full: np.ndarray) -> str:  # fmt: skip
    """The file's text: ``summary`` (source, method, cutoff…), the base parameters as
    (name, value, σ), and the full parameters of the physical leg nearest them."""
    document = {
        "format": FORMAT,
        **summary,
        "joints": list(joints),
        "base": [{"name": name, "value": float(v), "std": float(s)} for name, v, s in base],
        "full": {"names": identification_columns(joints), "values": [float(v) for v in full]},
    }  # fmt: skip
    header = ("# A leg identified from a log (adaptleg identify): its base parameters (each "
              "named by its leading\n# column, with its standard deviation), and the full "
              "parameters of the physical leg nearest\n# them (what a scenario starts from: "
              "law.theta0_file).\n")
    return header + tomli_w.dumps(document)


KNEE_MODEL = "knee"


def knee_identified_text(summary: dict, base: list[tuple[str, float, float]],
                         theta: np.ndarray) -> str:  # fmt: skip
    """The file's text for the knee of a rig: ``summary``, the identified parameters as
    (name, value, σ), and the knee law's θ among them."""
    document = {
        "format": FORMAT,
        "model": KNEE_MODEL,
        **summary,
        "joints": ["knee"],
        "base": [{"name": name, "value": float(v), "std": float(s)} for name, v, s in base],
        "knee_theta": [float(v) for v in theta],
    }  # fmt: skip
    header = ("# The knee of a rig identified from a log (adaptleg identify): the knee law's "
              "theta (5.19)-(5.21)\n# and the knee's friction, each with its standard "
              "deviation; knee_theta is what a scenario\n# starts from (knee.theta0_file).\n")
    return header + tomli_w.dumps(document)


def read_knee_theta(path: str | Path) -> np.ndarray:
    """The knee law's θ of an identification file of a rig's knee.

    Raises:
        AdaptLegError: unreadable, not an identification, or a URDF leg's.
    """
    path = Path(path)
    document = _identification(path)
    if document.get("model") != KNEE_MODEL:
        raise AdaptLegError(f"{path}: an identification of a URDF leg's joints, not of the "
                            "knee (allowed: a file adaptleg identify wrote from a run of "
                            "knee-sim, knee-regulation or squat)")  # fmt: skip
    try:
        theta = np.asarray(document["knee_theta"], dtype=float)
    except (KeyError, TypeError, ValueError) as error:
        raise AdaptLegError(f"{path}: not a file of adaptleg identify ({error})") from None
    if theta.shape != (3,) or not np.all(np.isfinite(theta)):
        raise AdaptLegError(f"{path}: knee_theta must be 3 finite numbers (θ1, θ2, θ3)")
    return theta


def _identification(path: Path) -> dict:
    return read_command_file(path, FORMAT, "identified parameters", "adaptleg identify")


def read_full_parameters(path: str | Path, joints: tuple[str, ...]) -> np.ndarray:
    """The full parameters of an identification file, for a leg of ``joints``.

    Raises:
        AdaptLegError: unreadable, not an identification, a knee's, or of other joints.
    """
    path = Path(path)
    document = _identification(path)
    if document.get("model") == KNEE_MODEL:
        raise AdaptLegError(f"{path}: an identification of a rig's knee law, not of a URDF "
                            "leg's joints (allowed: a file adaptleg identify wrote from a run "
                            "of a URDF leg)")  # fmt: skip
    try:
        found = tuple(str(j) for j in document["joints"])
        values = np.asarray(document["full"]["values"], dtype=float)
    except (KeyError, TypeError, ValueError) as error:
        raise AdaptLegError(f"{path}: not a file of adaptleg identify ({error})") from None
    if found != tuple(joints):
        raise AdaptLegError(f"{path}: identified joints {', '.join(found)}, not the run's "
                            f"{', '.join(joints)}")  # fmt: skip
    size = len(identification_columns(found))
    if values.shape != (size,) or not np.all(np.isfinite(values)):
        raise AdaptLegError(f"{path}: full.values must be {size} finite numbers (10 per body, "
                            "3 per joint)")  # fmt: skip
    return values
