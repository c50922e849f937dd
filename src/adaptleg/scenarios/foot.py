"""Where a scenario's foot is: bolted to a plate, as on the thesis's stand, or standing on the
ground (MuJoCo only: adaptleg's plants have the thesis's fixed foot).

``foot.mode = "ground"`` puts a sole under the leg's foot (the sagittal leg's ankle, a URDF
leg's root link) on a free joint, in contact with a ground plane (``mjcf_leg.Foot``). The sole is
assumed, the thesis giving no foot: an adult-sized humanoid's, 24 × 12 cm, the ankle 8 cm above
it (below the ankle struts' foot pivots, 5.6 cm down) and 8 cm ahead of the heel; 1 kg of
printed plastic, struts' mounts and bolts; rubber on a floor, μ = 1.
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.errors import ConfigurationError
from adaptleg.simulation.run import Metric

FOOT_MODES = ("fixed", "ground")
FOOT_DEFAULTS = {
    "foot.mode": "fixed",
    "foot.length_m": 0.24,
    "foot.width_m": 0.12,
    "foot.heel_m": 0.08,
    "foot.sole_below_ankle_m": 0.08,
    "foot.thickness_m": 0.02,
    "foot.mass_kg": 1.0,
    "foot.friction": 1.0,
}


def foot_from_config(config: dict, physics: str):
    """None for the fixed foot, else the ``mjcf_leg.Foot`` standing on the ground (checked:
    MuJoCo's physics, every dimension a finite number > 0)."""
    mode = config["foot.mode"]
    if mode not in FOOT_MODES:
        raise ConfigurationError(f"foot.mode = {mode!r} (allowed: {', '.join(FOOT_MODES)})")
    if mode == "fixed":
        return None
    if physics != "mujoco":
        raise ConfigurationError('foot.mode = "ground" needs physics = "mujoco" (adaptleg\'s '
                                 'plant has the thesis\'s foot, fixed: foot.mode = "fixed")')
    from adaptleg.models.mjcf_leg import Foot

    values = {f: config[f"foot.{f}"] for f in Foot._fields}
    bad = [f"foot.{f} = {v!r}" for f, v in values.items() if not (math.isfinite(v) and v > 0)]
    if bad:
        raise ConfigurationError(f"{bad[0]}: must be a finite number > 0")
    return Foot(**values)


def foot_metrics(mujoco_leg) -> dict:
    """How far a standing foot (its free joint first in ``mujoco_leg``'s qpos) moved from where
    the run started it, at the run's end: slid along the ground [mm], sank into it [mm] (the
    contact's give) and tilted [deg]: a foot that tipped has stopped standing."""
    start, end = mujoco_leg.model.qpos0[:7], mujoco_leg.data.qpos[:7]
    slide = float(np.hypot(*(end[:2] - start[:2])))
    alignment = min(1.0, abs(float(np.dot(start[3:], end[3:]))))  # |cos(tilt / 2)|
    return {
        "foot.slide_at_end": Metric(1e3 * slide, "mm"),
        "foot.sink_at_end": Metric(1e3 * float(start[2] - end[2]), "mm"),
        "foot.tilt_at_end": Metric(float(np.degrees(2.0 * np.arccos(alignment))), "deg"),
    }
