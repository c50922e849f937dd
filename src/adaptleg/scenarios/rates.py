"""Run keys the joint-space scenarios share: their rates (their ``Timing``) and engine."""

from __future__ import annotations

from adaptleg.scenarios.engines import ENGINE_DEFAULTS
from adaptleg.scenarios.lab_realism import REALISM_DEFAULTS
from adaptleg.simulation.timing import Timing, make_timing

RATE_DEFAULTS = {
    "duration_s": 20.0,
    "plant_rate_hz": 10_000.0,  # RK4 at 10 kHz (docs/design.md, section 2)
    "ideal": True,  # controller at the plant rate, perfect sensors: the thesis's setting
    "controller_rate_hz": 1000.0,  # used when ideal = false (the hardware's 1 kHz loop)
    "log_rate_hz": 1000.0,
    **ENGINE_DEFAULTS,  # or engine = "composed" (scenarios.engines)
    **REALISM_DEFAULTS,  # these scenarios run "ideal" only (no ``lab_effects``: registry)
}


def timing_from_config(config: dict) -> Timing:
    """``Timing`` of a resolved configuration."""
    return make_timing(
        config["duration_s"],
        config["plant_rate_hz"],
        None if config["ideal"] else config["controller_rate_hz"],
        config["log_rate_hz"],
    )
