"""Run keys the scenarios share: the joint-space scenarios' rates (their ``Timing``), and the
engine every scenario takes.

``engine`` chooses how the closed loop runs: ``"compiled"``, the fused numba loop (the default,
≈ 100× faster), or ``"composed"``, the same loop built from the Python components (plant,
controller objects, scheduler, declared log; ``simulation.composed_loops``) — the same signals,
to the bit, and the form to start from when composing a loop of your own.
"""

from __future__ import annotations

import contextvars
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from adaptleg.errors import ConfigurationError
from adaptleg.scenarios.lab_realism import REALISM_DEFAULTS
from adaptleg.simulation.timing import Timing, make_timing

ENGINES = ("compiled", "composed")

RATE_DEFAULTS = {
    "duration_s": 20.0,
    "plant_rate_hz": 10_000.0,  # RK4 at 10 kHz (docs/design.md, section 2)
    "ideal": True,  # controller at the plant rate, perfect sensors: the thesis's setting
    "controller_rate_hz": 1000.0,  # used when ideal = false (the hardware's 1 kHz loop)
    "log_rate_hz": 1000.0,
    "engine": "compiled",
    **REALISM_DEFAULTS,  # these scenarios run "ideal" only (no ``lab_effects``: registry)
}


class ChecksPassedSignal(Exception):  # noqa: N818 (a signal, not an error)
    """Raised in place of the simulation under ``checks_only``: every check before it passed."""


# Whether runners stop where the simulation would start (``adaptleg show``'s validation).
_checking: contextvars.ContextVar[bool] = contextvars.ContextVar("checking", default=False)


@contextmanager
def checks_only() -> Iterator[None]:
    """Within the block, a scenario's runner makes every check and builds everything it runs,
    then raises ``ChecksPassedSignal`` instead of simulating: validation exactly as a run's, because
    it is the run's own code (every runner picks its simulation through ``engine_from_config``)."""
    token = _checking.set(True)
    try:
        yield
    finally:
        _checking.reset(token)


def _stop_before_simulating(*args: Any, **kwargs: Any) -> Any:
    raise ChecksPassedSignal


def engine_from_config(config: dict, compiled: Callable[..., Any], composed: Callable[..., Any]):
    """The simulate function the configuration's ``engine`` names."""
    engine = config["engine"]
    if engine not in ENGINES:
        raise ConfigurationError(f"engine = {engine!r} (allowed: {', '.join(ENGINES)})")
    if _checking.get():
        return _stop_before_simulating
    return compiled if engine == "compiled" else composed


def timing_from_config(config: dict) -> Timing:
    """``Timing`` of a resolved configuration."""
    return make_timing(
        config["duration_s"],
        config["plant_rate_hz"],
        None if config["ideal"] else config["controller_rate_hz"],
        config["log_rate_hz"],
    )
