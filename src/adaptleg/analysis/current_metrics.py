"""The drive currents of a run against the drive's ratings: its continuous current I_c, carried
without a time limit, and up to its peak current I_p for at most its peak time t_p.

``current.longest_above_continuous_s`` [s]: the longest stretch a drive's |i| stayed above I_c.
``current.continuous_exceeded``: whether some stretch of a run heated a drive beyond what its
rating allows, as the drive's I²t protection counts it: ∫(i² − I_c²) dt over the stretch above
(I_p² − I_c²)·t_p, the heat of the peak current held for the peak time — where the drive folds
back to I_c. Any stretch: a sliding window of every length, so that neither a whole run's RMS
(which hid 3.5 s at 10 A between light stretches) nor a window of fixed length decides it.
``current.foldback_time_s`` [s]: how long a drive that folds back (a lab effect) had its limit
at I_c, from the loop's ``current_folded_back`` signal.
"""

from __future__ import annotations

import numpy as np

from adaptleg.simulation.linear_actuator import drive_rated_heat_a2_s
from adaptleg.simulation.run import Metric


def _longest_stretch_s(above: np.ndarray, dt_s: float) -> float:
    """The longest run of True samples, in seconds (each sample held for ``dt_s``)."""
    if not np.any(above):
        return 0.0
    edges = np.diff(np.concatenate(([0], above.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return float(np.max(ends - starts)) * dt_s


def _heat_exceeds(current: np.ndarray, dt_s: float, motor) -> bool:
    """Whether ∫(i² − I_c²) dt over some stretch of samples exceeds (I_p² − I_c²)·t_p: the
    largest sum of a contiguous run, from the cumulative sums and their running minimum."""
    excess = (current * current - motor.continuous_current_a**2) * dt_s
    sums = np.concatenate(([0.0], np.cumsum(excess)))
    largest = float(np.max(sums[1:] - np.minimum.accumulate(sums[:-1])))
    return largest > drive_rated_heat_a2_s(motor)


def current_rating_metrics(time_s: np.ndarray, currents: np.ndarray, motor,
                           folded_back: np.ndarray) -> dict[str, Metric]:  # fmt: skip
    """The rating metrics (module docstring) of ``currents`` (samples × drives, or one drive's
    samples) at ``time_s`` [s], against ``motor``'s ratings (a ``MotorDrive``); ``folded_back``:
    the samples at which a drive's limit was folded back (> 0)."""
    columns = currents.reshape(len(time_s), -1)
    dt_s = float(np.median(np.diff(time_s))) if len(time_s) > 1 else 0.0
    limit = motor.continuous_current_a
    longest = max(_longest_stretch_s(np.abs(c) > limit, dt_s) for c in columns.T)
    exceeded = any(_heat_exceeds(c, dt_s, motor) for c in columns.T)
    return {
        "current.longest_above_continuous_s": Metric(longest, "s"),
        "current.continuous_exceeded": Metric(exceeded, ""),
        "current.foldback_time_s": Metric(float(np.count_nonzero(folded_back > 0)) * dt_s, "s"),
    }
