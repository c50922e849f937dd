"""Run keys the scenarios share: the joint-space scenarios' rates (their ``Timing``), and the
engine every scenario takes.

``engine`` chooses how the closed loop runs: ``"compiled"``, the fused numba loop (the default,
≈ 100× faster), or ``"composed"``, the same loop built from the Python components (plant,
controller objects, scheduler, declared log; ``simulation.composed_loops``) — the same signals,
to the bit, and the form to start from when composing a loop of your own.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from adaptleg.errors import ConfigurationError
from adaptleg.simulation.timing import Timing, make_timing

ENGINES = ("compiled", "composed")

RATE_DEFAULTS = {
    "duration_s": 20.0,
    "plant_rate_hz": 10_000.0,  # RK4 at 10 kHz (docs/design.md, section 2)
    "ideal": True,  # controller at the plant rate, perfect sensors: the thesis's setting
    "controller_rate_hz": 1000.0,  # used when ideal = false (the hardware's 1 kHz loop)
    "log_rate_hz": 1000.0,
    "engine": "compiled",
}


def engine_from_config(config: dict, compiled: Callable[..., Any], composed: Callable[..., Any]):
    """The simulate function the configuration's ``engine`` names."""
    engine = config["engine"]
    if engine not in ENGINES:
        raise ConfigurationError(f"engine = {engine!r} (allowed: {', '.join(ENGINES)})")
    return compiled if engine == "compiled" else composed


def timing_from_config(config: dict) -> Timing:
    """``Timing`` of a resolved configuration."""
    return make_timing(
        config["duration_s"],
        config["plant_rate_hz"],
        None if config["ideal"] else config["controller_rate_hz"],
        config["log_rate_hz"],
    )
