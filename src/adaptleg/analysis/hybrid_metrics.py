"""Metrics of the 5.4 hardware experiments (hybrid loop of Fig. 5.9), with the thesis's figures."""

from __future__ import annotations

import math

import numpy as np

from adaptleg.analysis.current_metrics import current_rating_metrics
from adaptleg.analysis.squat_depth import force_error_by_depth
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


OSCILLATION_CUTOFF_HZ = 2.0  # above the squat's 0.1 Hz and the pushes' recovery
VISIBLE_DEG = 0.05  # peak to peak: a line's width on the ±2° scale of Figs 5.20, 5.26, 5.31


def _oscillation_metrics(run: Run, error_deg: np.ndarray, settled: np.ndarray) -> dict:
    """The vibration the thesis saw (5.4.4): ``knee.position_oscillation_p2p`` [deg], the peak to
    peak (0.5–99.5 percentile) of the knee's error above 2 Hz, and ``knee.position_oscillation_
    visible``, whether it reaches ``VISIBLE_DEG``; ``knee.velocity_oscillation`` [deg/s], the RMS
    of the estimated knee velocity above 2 Hz (Fig. 5.21). None for a run shorter than a period
    of the cutoff (0.5 s), which has no oscillation above it to measure (the filter run both
    ways needs more samples than that, too)."""
    if run.time_s[-1] - run.time_s[0] < 1.0 / OSCILLATION_CUTOFF_HZ:
        return {}
    rate_hz = 1.0 / float(run.time_s[1] - run.time_s[0])
    shake = _high_pass(error_deg, rate_hz)[settled]
    p2p = float(np.percentile(shake, 99.5) - np.percentile(shake, 0.5))
    velocity = _high_pass(np.degrees(run.signal("dq_knee_estimate_rad_per_s")), rate_hz)
    return {
        "knee.position_oscillation_p2p": Metric(p2p, "deg"),
        "knee.position_oscillation_visible": Metric(bool(p2p >= VISIBLE_DEG), ""),
        "knee.velocity_oscillation": Metric(float(np.sqrt(np.mean(velocity[settled] ** 2))),
                                            "deg/s"),
    }  # fmt: skip


def _high_pass(signal: np.ndarray, rate_hz: float) -> np.ndarray:
    """``signal`` above ``OSCILLATION_CUTOFF_HZ``: a 2nd-order Butterworth run forwards and
    backwards (no phase lag; unlike an FFT's cut, no wrap-around step where a run's end differs
    from its start)."""
    from scipy.signal import butter, sosfiltfilt

    sos = butter(2, OSCILLATION_CUTOFF_HZ, "highpass", fs=rate_hz, output="sos")
    return sosfiltfilt(sos, signal)


def _theta_metrics(run: Run) -> dict[str, Metric]:
    """Each adapted parameter's final value, its largest magnitude, and how far it moved from
    its start as a fraction of that start (NaN for a start of 0), in θ's order."""
    theta = [run.signal(name) for name in run.layout.theta]
    moved = [float(np.max(np.abs(v - v[0])) / abs(v[0])) if v[0] else math.nan for v in theta]
    return {
        "theta_final": Metric([float(v[-1]) for v in theta], ""),
        "theta_peak_abs": Metric([float(np.max(np.abs(v))) for v in theta], ""),
        "theta_largest_change": Metric(moved, "fraction of |θ(0)|"),
    }


def hybrid_metrics(
    run: Run, pushes: np.ndarray, motor, joint_range: JointRange, name: str
) -> dict[str, Metric]:
    """Tracking, force, current and push metrics of a hybrid run (the hardware issue's list).

    Args:
        run: A run of ``simulation.hybrid_loop``.
        pushes: The push table (start, duration, F_x, F_y); empty for none.
        motor: The drives' ``MotorDrive`` (their ratings, ``analysis.current_metrics``).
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
    # (a hardware log written before the drives' fold-back was logged has no such column)
    folded = run.signals.get("current_folded_back", np.zeros(t.size))
    metrics.update(current_rating_metrics(t, currents, motor, folded))
    metrics.update(_theta_metrics(run))
    e = np.degrees(run.signal("q_knee_rad") - run.signal("qr_knee_rad"))
    metrics["knee.steady_state_error"] = Metric(float(np.mean(np.abs(e[t >= t[-1] - 2.0]))), "deg")
    metrics.update(_oscillation_metrics(run, e, settled))
    metrics.update(force_error_by_depth(run, force_error, settled))
    if len(pushes):
        metrics.update(push_metrics(run, "knee", pushes))
    metrics.update(joint_range_metric(run, joint_range))
    for key, text in THESIS_FIGURES.get(name, {}).items():
        metrics[key] = metrics[key]._replace(thesis=text)
    return metrics
