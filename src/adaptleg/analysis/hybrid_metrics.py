"""Metrics of the 5.4 hardware experiments (hybrid loop of Fig. 5.9), with the thesis's figures."""

from __future__ import annotations

import numpy as np

from adaptleg.analysis.tracking_metrics import (
    joint_range_metric,
    joint_tracking_metrics,
    push_metrics,
)
from adaptleg.models.parameters import JointRange
from adaptleg.simulation.run import Metric, Run

THESIS_FIGURES = {  # scenario → metric → the thesis's figure
    "knee-regulation": {"knee.steady_state_error": "≈ 0.2 (Fig. 5.12)"},
    "knee-regulation-push": {
        "knee.peak_push_deflection": "yields (Fig. 5.16)",
        "knee.push_recovery_time": "back upright before the next push",
    },
    "squat": {"knee.max_abs_position_error": "±2 at 20, 45 and 70 lb"},
}


def hybrid_metrics(
    run: Run, pushes: np.ndarray, continuous_current_a: float, joint_range: JointRange, name: str
) -> dict[str, Metric]:
    """Tracking, force, current and push metrics of a hybrid run (the hardware issue's list).

    Args:
        run: A run of ``simulation.hybrid_loop``.
        pushes: The push table (start, duration, F_x, F_y); empty for none.
        continuous_current_a: The drive's continuous rating, against each current's RMS.
        joint_range: The leg's range: leaving it (the leg fell) is reported, not modelled as stops.
        name: The scenario, for the thesis's figures in ``THESIS_FIGURES``.
    """
    t = run.time_s
    metrics = {k: m for k, m in joint_tracking_metrics(run, "knee").items() if "velocity" not in k}
    ankle_error = np.degrees(run.signal("q_ankle_rad") - run.signal("qd_ankle_rad"))
    metrics["ankle.max_abs_position_error"] = Metric(float(np.max(np.abs(ankle_error))), "deg")
    hip = run.signal("hip_x_m")
    metrics["hip.max_abs_x_drift"] = Metric(float(1e3 * np.max(np.abs(hip - hip[0]))), "mm")
    force_error = run.signal("force_knee_n") - run.signal("desired_force_knee_n")
    settled = t >= min(0.5, t[-1])  # after the loops' start-up (all of a shorter run)
    metrics["force.rms_error"] = Metric(float(np.sqrt(np.mean(force_error[settled] ** 2))), "N")
    currents = np.column_stack(
        [run.signal(f"current_{n}_a") for n in ("knee", "ankle_1", "ankle_2")]
    )
    metrics["current.max_abs"] = Metric(float(np.max(np.abs(currents))), "A")
    metrics["current.limit_hit"] = Metric(bool(np.any(run.signal("current_limited") > 0)), "")
    rms = np.sqrt(np.mean(currents**2, axis=0))
    metrics["current.continuous_exceeded"] = Metric(bool(np.any(rms > continuous_current_a)), "")
    metrics["theta_final"] = Metric([float(run.signal(f"theta_{i}")[-1]) for i in (1, 2, 3)], "")
    e = np.degrees(run.signal("q_knee_rad") - run.signal("qr_knee_rad"))
    metrics["knee.steady_state_error"] = Metric(float(np.mean(np.abs(e[t >= t[-1] - 2.0]))), "deg")
    if len(pushes):
        metrics.update(push_metrics(run, "knee", pushes))
    metrics.update(joint_range_metric(run, joint_range))
    for key, text in THESIS_FIGURES.get(name, {}).items():
        metrics[key] = metrics[key]._replace(thesis=text)
    return metrics
