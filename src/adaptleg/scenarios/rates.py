"""The rate keys every simulated scenario shares, and their ``Timing``."""

from __future__ import annotations

from adaptleg.simulation.timing import Timing, make_timing

RATE_DEFAULTS = {
    "duration_s": 20.0,
    "plant_rate_hz": 10_000.0,  # RK4 at 10 kHz (docs/design.md, section 2)
    "ideal": True,  # controller at the plant rate, perfect sensors: the thesis's setting
    "controller_rate_hz": 1000.0,  # used when ideal = false (the hardware's 1 kHz loop)
    "log_rate_hz": 1000.0,
}


def timing_from_config(config: dict) -> Timing:
    """``Timing`` of a resolved configuration."""
    return make_timing(
        config["duration_s"],
        config["plant_rate_hz"],
        None if config["ideal"] else config["controller_rate_hz"],
        config["log_rate_hz"],
    )
