"""The knee's force error by squat depth, read the way Fig. 5.20 is read (5.4.4: the errors are
"largest at the deepest points", and "the most notable peak occurs when the knee joint is moving
out from the bottom of the squat").

The desired knee angle's range is cut into three bins of equal width — ``top``, ``mid`` and
``bottom`` (flexion is negative: the bottom is the lowest third) — and each bin has its RMS and
its largest |F − F_d| over the settled samples: ``force.rms_error_{top,mid,bottom}``,
``force.max_abs_error_{top,mid,bottom}`` [N], like with like, each over its own samples. The
largest error's time from the squat's nearest bottom (a minimum of the desired angle),
``force.largest_error_from_bottom_s`` [s], is negative on the way down into the bottom, positive
on the way out.
"""

from __future__ import annotations

import numpy as np

from adaptleg.simulation.run import Metric, Run

BINS = ("top", "mid", "bottom")
MIN_RANGE_RAD = np.radians(1.0)  # a knee that moves less does not squat


def _bottoms_s(time_s: np.ndarray, desired: np.ndarray) -> np.ndarray:
    """The times of the desired angle's minima (interior samples no larger than either
    neighbour, within a thousandth of its range of the lowest)."""
    low = desired.min() + 1e-3 * np.ptp(desired)
    middle = desired[1:-1]
    inner = (middle <= desired[:-2]) & (middle <= desired[2:]) & (middle <= low)
    return time_s[1:-1][inner]


def force_error_by_depth(run: Run, force_error_n: np.ndarray, settled: np.ndarray) -> dict:
    """The metrics of the module docstring; none for a knee that does not squat (its desired
    angle spans less than 1°), and a bin with no settled sample is left out."""
    desired, t = run.signal("qd_knee_rad"), run.time_s
    span = float(np.ptp(desired))
    if span < MIN_RANGE_RAD:
        return {}
    # 0 for the top third, 2 for the bottom one (the lowest angle in it too)
    depth = np.minimum(((desired.max() - desired) / span * 3.0).astype(int), 2)
    metrics = {}
    for index, name in enumerate(BINS):
        errors = force_error_n[(depth == index) & settled]
        if errors.size:
            metrics[f"force.rms_error_{name}"] = Metric(float(np.sqrt(np.mean(errors**2))), "N")
            metrics[f"force.max_abs_error_{name}"] = Metric(float(np.max(np.abs(errors))), "N")
    bottoms = _bottoms_s(t, desired)
    if bottoms.size and np.any(settled):
        largest = int(np.argmax(np.where(settled, np.abs(force_error_n), -np.inf)))
        nearest = bottoms[np.argmin(np.abs(bottoms - t[largest]))]
        metrics["force.largest_error_from_bottom_s"] = Metric(float(t[largest] - nearest), "s")
    return metrics
