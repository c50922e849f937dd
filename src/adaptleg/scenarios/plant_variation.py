"""Scenario keys that make the simulated leg differ from its drawing (``models.leg_variation``).

``plant.*`` keys change the plant only: the controllers keep what the leg file says (θ(0) is
computed from the unvaried leg), as on a printed robot whose CAD is all its controller knows.
They are what ``adaptleg sweep`` draws by default.
"""

from __future__ import annotations

from adaptleg.models.leg_variation import LinkVariation, vary_leg
from adaptleg.models.parameters import LegDescription

LINKS = ("shin", "thigh")
PLANT_VARIATION_DEFAULTS = {
    key: value
    for link in LINKS
    for key, value in (
        (f"plant.{link}_mass_scale", 1.0),
        (f"plant.{link}_inertia_scale", 1.0),
        (f"plant.{link}_com_dx_mm", 0.0),
        (f"plant.{link}_com_dy_mm", 0.0),
    )
}


def link_variation(config: dict, link: str) -> LinkVariation:
    """The ``LinkVariation`` of ``link`` ("shin" or "thigh") from a resolved configuration."""
    return LinkVariation(
        mass_scale=config[f"plant.{link}_mass_scale"],
        inertia_scale=config[f"plant.{link}_inertia_scale"],
        com_dx_m=1e-3 * config[f"plant.{link}_com_dx_mm"],
        com_dy_m=1e-3 * config[f"plant.{link}_com_dy_mm"],
    )


def plant_description(config: dict, description: LegDescription) -> LegDescription:
    """The leg as the configuration's ``plant.*`` keys print it."""
    return vary_leg(description, link_variation(config, "shin"), link_variation(config, "thigh"))
