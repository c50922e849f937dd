"""Edits of a URDF leg's inertial parameters π (10 per body, Pinocchio's order: m, m·c,
Ixx, Ixy, Iyy, Ixz, Iyz, Izz about the body's joint frame): what the printed, loaded leg has
that its drawing does not.

* A payload: a point mass m_p at p in a link's frame adds m_p to m, m_p·p to m·c and
  m_p·(‖p‖²·1 − p·pᵀ) to the inertia about the frame's origin (the parallel-axis theorem, as
  ``payload.thigh_with_hip_payload`` does for the sagittal model).
* Printing variation: each body's π scaled by its own factor 1 + u, u uniform in ±fraction —
  a density change (infill, plastic) that keeps every body's inertia physical.
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.errors import ConfigurationError
from adaptleg.models.urdf_leg import PARAMETERS_PER_BODY


def with_point_mass(leg, inertial: np.ndarray, link: str, mass_kg: float,
                    point_m) -> np.ndarray:  # fmt: skip
    """π with a point mass ``mass_kg`` at ``point_m`` (in ``link``'s frame) added."""
    if not math.isfinite(mass_kg) or mass_kg < 0.0:
        raise ConfigurationError(f"payload_kg = {mass_kg}: must be a finite number >= 0 [kg]")
    out = np.array(inertial, dtype=float)
    if mass_kg == 0.0:  # (the link is not read: another URDF need not have the default's)
        return out
    model = leg.model
    if not model.existBodyName(link):
        bodies = [f.name for f in model.frames if f.type == leg.pin.FrameType.BODY]
        raise ConfigurationError(f"payload.link = {link!r}: no such link in {leg.name} "
                                 f"(links: {', '.join(bodies)})")  # fmt: skip
    frame = model.frames[model.getBodyId(link)]
    if frame.parentJoint == 0:
        raise ConfigurationError(f"payload.link = {link!r}: fixed to the ground, it carries "
                                 "nothing (name a link above a joint)")  # fmt: skip
    p = frame.placement.act(np.asarray(point_m, dtype=float))  # in the joint's frame
    block = out[PARAMETERS_PER_BODY * (frame.parentJoint - 1):][:PARAMETERS_PER_BODY]
    block[0] += mass_kg
    block[1:4] += mass_kg * p
    inertia = mass_kg * (p @ p * np.eye(3) - np.outer(p, p))
    block[4:] += inertia[[0, 0, 1, 0, 1, 2], [0, 1, 1, 2, 2, 2]]
    return out


def printing_variation(inertial: np.ndarray, fraction: float, seed: int) -> np.ndarray:
    """π with each body's parameters scaled by 1 + u, u ~ U(−fraction, fraction)."""
    if not math.isfinite(fraction) or not 0.0 <= fraction < 1.0:
        raise ConfigurationError(f"plant.variation_percent = {100 * fraction:g}: must be in "
                                 "[0, 100) (a body's parameters scaled by 1 ± it)")  # fmt: skip
    bodies = len(inertial) // PARAMETERS_PER_BODY
    scale = 1.0 + np.random.default_rng(seed).uniform(-fraction, fraction, size=bodies)
    return np.asarray(inertial, dtype=float) * np.repeat(scale, PARAMETERS_PER_BODY)
