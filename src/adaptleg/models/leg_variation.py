"""A printed leg that differs from its drawing: link masses, inertias and centres of mass varied.

3D-printed links come out heavier or lighter than CAD (infill, plastic, printer), with their
centre of mass moved. ``vary_leg`` applies such a variation to a ``LegDescription``: each link's
mass and centroidal inertia are scaled and its centre of mass offset in the link frame. It changes
the *plant*; what a controller is told (θ(0), gains) still comes from the unvaried description.
Not in the thesis: the robustness sweeps of ``studies.sweep`` are built on it.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

from adaptleg.errors import ConfigurationError
from adaptleg.models.parameters import LegDescription, LinkParameters


class LinkVariation(NamedTuple):
    """How one printed link differs from its drawing.

    Attributes:
        mass_scale: Factor on the mass (> 0).
        inertia_scale: Factor on the centroidal inertia (> 0).
        com_dx_m, com_dy_m: Offset of the centre of mass in the link frame [m].
    """

    mass_scale: float = 1.0
    inertia_scale: float = 1.0
    com_dx_m: float = 0.0
    com_dy_m: float = 0.0


NO_VARIATION = LinkVariation()


def vary_link(link: LinkParameters, variation: LinkVariation, name: str = "link") -> LinkParameters:
    """The link as printed.

    Raises:
        ConfigurationError: A scale is not a finite positive number, or an offset not finite.
    """
    for field, value in zip(LinkVariation._fields, variation):
        if not math.isfinite(value) or (field.endswith("scale") and value <= 0.0):
            allowed = "> 0" if field.endswith("scale") else "a finite number"
            raise ConfigurationError(f"{name} {field} = {value}: allowed {allowed}")
    return link._replace(
        mass_kg=link.mass_kg * variation.mass_scale,
        inertia_kg_m2=link.inertia_kg_m2 * variation.inertia_scale,
        com_x_m=link.com_x_m + variation.com_dx_m,
        com_y_m=link.com_y_m + variation.com_dy_m,
    )


def vary_leg(
    description: LegDescription,
    shin: LinkVariation = NO_VARIATION,
    thigh: LinkVariation = NO_VARIATION,
) -> LegDescription:
    """The leg as printed: its sagittal shin and thigh varied (geometry and ranges unchanged).

    The 5.3 knee model of the file (``knee_model``) is left as it is: it describes the thigh
    with the thesis's payload, and is used only by the fixed-shin ``knee-sim``.
    """
    if shin == NO_VARIATION and thigh == NO_VARIATION:
        return description
    sagittal = description.sagittal._replace(
        shin=vary_link(description.sagittal.shin, shin, "shin"),
        thigh=vary_link(description.sagittal.thigh, thigh, "thigh"),
    )
    return dataclasses.replace(description, sagittal=sagittal)
