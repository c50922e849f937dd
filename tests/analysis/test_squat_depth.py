"""The force error by squat depth on a squat whose errors are placed by hand."""

from __future__ import annotations

import numpy as np
import pytest

from adaptleg.analysis.squat_depth import force_error_by_depth
from adaptleg.simulation.run import Run

T = np.arange(0.0, 20.0, 1e-3)
# from 0 down to −50° and back every 10 s: bottoms at 5 s and 15 s
DESIRED = np.radians(-25.0 + 25.0 * np.cos(2 * np.pi * T / 10.0))


def _metrics(error, settled=None):
    run = Run("squat", T, {"qd_knee_rad": DESIRED}, {"qd_knee_rad": "rad"}, {})
    return {k: m.value for k, m in force_error_by_depth(
        run, error, np.ones(T.size, bool) if settled is None else settled).items()}  # fmt: skip


def test_each_third_of_the_depth_has_its_own_rms_and_largest_error():
    depth_deg = -np.degrees(DESIRED)  # 0 at the top, 50 at the bottom
    error = np.select([depth_deg < 50 / 3, depth_deg < 100 / 3], [1.0, 2.0], 4.0)
    metrics = _metrics(error)
    for name, value in (("top", 1.0), ("mid", 2.0), ("bottom", 4.0)):
        assert metrics[f"force.rms_error_{name}"] == pytest.approx(value)
        assert metrics[f"force.max_abs_error_{name}"] == value


def test_the_largest_error_is_timed_from_the_nearest_bottom():
    for at_s, expected in ((15.3, 0.3), (4.6, -0.4), (9.0, 4.0)):  # out of, into, at the top
        error = np.where(np.abs(T - at_s) < 5e-4, -80.0, 1.0)
        assert _metrics(error)["force.largest_error_from_bottom_s"] == pytest.approx(
            expected, abs=1e-3)


def test_only_settled_samples_count_and_a_knee_that_does_not_squat_has_none():
    error = np.where(T < 0.5, 500.0, 1.0)  # the start-up's transient, at the top
    metrics = _metrics(error, settled=T >= 0.5)
    assert metrics["force.max_abs_error_top"] == 1.0
    run = Run("still", T, {"qd_knee_rad": np.full(T.size, -0.3)}, {"qd_knee_rad": "rad"}, {})
    assert force_error_by_depth(run, error, T >= 0.5) == {}
