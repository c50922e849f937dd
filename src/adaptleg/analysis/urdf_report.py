"""``adaptleg model --urdf``: a URDF leg's joints, struts and base parameters as text."""

from __future__ import annotations

import math
import textwrap

import numpy as np

from adaptleg.models.base_parameters import base_parameters, stacked_regressor
from adaptleg.models.slotine_li_regressor import slotine_li_regressor

BASE_SAMPLES = 200


def urdf_report(leg, struts=None) -> str:
    """The leg's joints (range, mass below), its struts (length and moment-arm ranges over their
    first joint's range) and the number of base parameters of its Slotine–Li regressor."""
    model = leg.model
    lines = [f"{leg.name}: {leg.n} joints, {leg.body_count} bodies, "
             f"{sum(i.mass for i in model.inertias[1:]):.3f} kg"]  # fmt: skip
    for j, name in enumerate(leg.joint_names):
        low, high = model.lowerPositionLimit[j], model.upperPositionLimit[j]
        lines.append(f"  joint {name:<22} [{math.degrees(low):7.1f}, {math.degrees(high):7.1f}] deg"
                     f"   body {model.inertias[j + 1].mass:.3f} kg")  # fmt: skip
    if struts is not None:
        for strut, (l_min, l_max, a_min, a_max) in zip(struts.struts, struts.moment_arm_ranges()):
            lines.append(
                f"  strut {strut.name:<22} on {', '.join(strut.joints)}: length "
                f"{1e3 * l_min:.1f}-{1e3 * l_max:.1f} mm (stroke {1e3 * strut.stroke_m[0]:.0f}-"
                f"{1e3 * strut.stroke_m[1]:.0f}), dL/dq {1e3 * a_min:.1f} to {1e3 * a_max:.1f} "
                "mm/rad")  # fmt: skip
            if l_min < strut.stroke_m[0] or l_max > strut.stroke_m[1]:
                lines.append(f"    warning: the joint's range takes strut {strut.name} outside "
                             "its stroke")  # fmt: skip

    def draw(rng: np.random.Generator) -> np.ndarray:
        return slotine_li_regressor(leg, leg.random_state(rng), *rng.normal(size=(3, leg.n)))

    base = base_parameters(stacked_regressor(draw, BASE_SAMPLES))
    lines.append(f"  base parameters: {base.count} of {10 * leg.body_count} (pivoted QR of the "
                 f"regressor on {BASE_SAMPLES} random states), led by:")  # fmt: skip
    lines += textwrap.wrap(", ".join(base.names(leg.parameter_names())), 96,
                           initial_indent="    ", subsequent_indent="    ")  # fmt: skip
    return "\n".join(lines)
