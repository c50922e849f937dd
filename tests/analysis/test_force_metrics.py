"""Chapter-4 metrics compare like with like: errors in the filtered counts the thesis plots as
well as in newtons, the current's limit over the same window as its peak, and a desired force
that starts away from the held one reported as the step it is."""

from __future__ import annotations

import numpy as np

from adaptleg.analysis.force_metrics import force_metrics
from adaptleg.scenarios import get_scenario
from adaptleg.simulation.actuator_parameters import load_actuator_description
from adaptleg.simulation.run import Run

MOTOR = load_actuator_description().motor._replace(continuous_current_a=1.0)


def _run(limited_at_s: float) -> Run:
    t = np.arange(0.0, 2.0, 1e-3)
    desired = 100.0 + 50.0 * np.cos(t)  # from its peak: 150 N at t = 0 while 100 N is held
    force = np.where(t < 0.2, 100.0, desired + 2.0 * np.sin(40 * t))
    signals = {
        "force_n": force, "desired_force_n": desired,
        "measured_counts": 2048 + 0.7 * force + 0.5, "desired_counts": 2048 + 0.7 * desired,
        "current_a": np.sin(t), "current_limited": (np.abs(t - limited_at_s) < 1e-4) * 1.0,
        "current_folded_back": np.zeros_like(t),
    }  # fmt: skip
    return Run("synthetic", t, signals, {k: "" for k in signals}, {})


def test_counts_errors_are_the_filtered_counts_against_the_desired_ones():
    run = _run(limited_at_s=1.0)
    metrics = force_metrics(run, start_s=0.5, motor=MOTOR)
    keep = run.time_s >= 0.5
    counts = run.signal("measured_counts")[keep] - run.signal("desired_counts")[keep]
    assert metrics["force.rms_error_counts"].value == np.sqrt(np.mean(counts**2))
    assert metrics["force.max_abs_error_counts"].value == np.max(np.abs(counts))
    assert metrics["force.step_at_start"].value == 50.0


def test_the_current_limit_is_read_over_the_metrics_window_only():
    before = force_metrics(_run(limited_at_s=0.1), start_s=0.5, motor=MOTOR)
    inside = force_metrics(_run(limited_at_s=1.0), start_s=0.5, motor=MOTOR)
    assert not before["current.limit_hit"].value and inside["current.limit_hit"].value


def test_knee_sim_is_judged_by_the_thesiss_own_bounds_and_says_where_it_is_above():
    scenario = get_scenario("knee-sim")
    assert dict(scenario.success) == {"knee.max_abs_position_error": 0.2,
                                      "knee.max_abs_velocity_error": 0.7}  # fmt: skip
    run = scenario.run({"duration_s": 20.0})
    position = run.metrics["knee.max_abs_position_error"]
    assert 0.2 < position.value < 0.21 and "above it by" in position.thesis
    assert scenario.passed({k: m.value for k, m in run.metrics.items()}) is False
