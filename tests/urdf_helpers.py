"""The shipped URDF legs, their generated kernels and random states, for the tests of the n-joint
law, plant and scenarios (one build per leg per session: the kernels' cache is the session's)."""

from __future__ import annotations

import functools
from importlib import resources

import numpy as np

LEGS = resources.files("adaptleg.data").joinpath("legs")


@functools.cache
def urdf_leg(name: str):
    from adaptleg.models.urdf_leg import UrdfLeg

    return UrdfLeg.from_urdf(str(LEGS / f"{name}.urdf"))


@functools.cache
def generated_leg(name: str):
    from adaptleg.models.leg_codegen import GeneratedLeg

    return GeneratedLeg(urdf_leg(name))


def random_joint_states(leg, count: int, seed: int):
    """(q within the limits, three vectors of scale 1) per state."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield (leg.random_state(rng), *rng.normal(size=(3, leg.n)))
