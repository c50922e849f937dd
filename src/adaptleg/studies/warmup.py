"""``adaptleg warmup``: compile every scenario's kernels ahead, so no later run waits for numba.

Each scenario runs for one simulated second (a push scenario until its first push has acted:
its pushes are part of its loop) with each controller it offers (a controller of another law
type is another compiled loop); what numba compiles goes to its cache on disk, and
every later process loads it from there. A scenario whose optional modules are not installed
(the URDF legs without ``adaptleg[urdf]``) is skipped.
"""

from __future__ import annotations

import time
from collections.abc import Callable

WARMUP_DURATION_S = 1.0


def warmup_duration_s(defaults: dict) -> float:
    """How long a scenario runs to warm up: one second, or past its first push's end."""
    starts = defaults.get("pushes.starts_s") or ()
    if not starts:
        return WARMUP_DURATION_S
    return max(WARMUP_DURATION_S, min(starts) + defaults["pushes.duration_s"])


def warm_up(on_done: Callable[[str, float], object] | None = None) -> int:
    """Run every scenario × controller briefly; ``on_done(label, seconds)`` after each.

    Returns the number of runs.
    """
    from adaptleg.scenarios import get_scenario, scenario_names

    count = 0
    for name in scenario_names():
        scenario = get_scenario(name)
        if not scenario.available:
            continue
        for controller in scenario.controllers or (None,):
            overrides: dict = {"duration_s": warmup_duration_s(scenario.defaults)}
            if controller is not None:
                overrides["controller"] = controller
            start = time.perf_counter()
            scenario.run(overrides)
            count += 1
            if on_done:
                label = name if controller is None else f"{name} (controller={controller})"
                on_done(label, time.perf_counter() - start)
    return count
