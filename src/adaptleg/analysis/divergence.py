"""Whether a run diverged: a signal became non-finite, or a joint went past its actuator's
singular angle (where f_m of (3.8) is zero and the model stops describing the leg).

The compiled loops run to their end whatever happens (stopping them would cost a branch in every
10 kHz step), so divergence is found afterwards, at the first sample where it shows. A diverged
run is a failure: ``run.diverged`` is true in its metrics, it never passes its scenario's
criterion, and ``adaptleg run`` exits non-zero.
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.models.actuator_geometry import moment_arm_at
from adaptleg.models.parameters import ActuatorGeometry
from adaptleg.simulation.run import Metric, Run


def _first_non_finite(run: Run) -> tuple[int, str] | None:
    first: tuple[int, str] | None = None
    for name, values in run.signals.items():
        bad = np.flatnonzero(~np.isfinite(np.asarray(values, dtype=float)))
        if bad.size and (first is None or bad[0] < first[0]):
            first = (int(bad[0]), f"{name} is not finite")
    return first


def _first_singularity_crossing(
    run: Run, actuators: dict[str, ActuatorGeometry]
) -> tuple[int, str] | None:
    """The first sample whose moment arm has the other sign than at t = 0."""
    first: tuple[int, str] | None = None
    for signal, geometry in actuators.items():
        q = np.asarray(run.signals[signal], dtype=float)
        finite = np.isfinite(q)
        if not finite.any():
            continue
        arm = np.where(finite, moment_arm_at(np.where(finite, q, 0.0), geometry), np.nan)
        flipped = np.flatnonzero(np.sign(arm) == -np.sign(arm[np.flatnonzero(finite)[0]]))
        if flipped.size and (first is None or flipped[0] < first[0]):
            first = (int(flipped[0]), f"{signal} passed its actuator's singular angle")
    return first


def divergence_metrics(run: Run, actuators: dict[str, ActuatorGeometry] | None = None) -> dict:
    """``run.diverged``, ``run.diverged_at_s`` (NaN when not) and ``run.divergence`` (why).

    Args:
        actuators: Joint-angle signal → the geometry of the actuator that drives that joint.
    """
    found = [f for f in (_first_non_finite(run), _first_singularity_crossing(run, actuators or {}))
             if f is not None]  # fmt: skip
    if not found:
        return {"run.diverged": Metric(False, ""), "run.diverged_at_s": Metric(math.nan, "s"),
                "run.divergence": Metric("", "")}  # fmt: skip
    index, reason = min(found)
    at_s = float(run.time_s[index]) if index < len(run.time_s) else math.nan
    return {"run.diverged": Metric(True, ""), "run.diverged_at_s": Metric(at_s, "s"),
            "run.divergence": Metric(reason, "")}  # fmt: skip
