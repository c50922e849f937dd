"""Force-tracking metrics of a force-rig ``Run`` (chapter 4), on the true load-cell force and on
what the thesis's figures plot, the filtered ADC counts.

``force.rms_error`` and ``force.max_abs_error`` [N] of F − F_d; ``force.rms_error_pct``: the RMS
error in % of the desired force's peak-to-peak; ``force.oscillation``: the RMS of the part of the
error above 5 Hz (FFT high-pass), the chattering the thesis saw; ``force.rms_error_counts`` and
``force.max_abs_error_counts`` [counts]: the same errors as the controller saw them (filtered
counts − desired counts), like with like against Figs 4.6–4.21; ``current.max_abs`` [A],
``current.limit_hit`` (the drive's peak limit cut the command at least once), ``current.rms``,
and the drive's ratings (``analysis.current_metrics``: the longest stretch above the continuous
current, the continuous rating exceeded over the drive's peak time); for the inverted
leg ``knee.angle_range`` [deg]. Everything from ``start_s`` on (the first samples are the loop
starting up), the current's limit included. ``force.step_at_start`` [N]: |F_d(0) − F(0)|, the
step a desired force that starts away from the held one (a cosine from its peak) asks for at
t = 0 — a step response, whatever the trajectory's name.
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.analysis.current_metrics import current_rating_metrics
from adaptleg.simulation.run import Metric, Run

OSCILLATION_CUTOFF_HZ = 5.0


def high_frequency_rms(
    signal: np.ndarray, dt: float, cutoff_hz: float = OSCILLATION_CUTOFF_HZ
) -> float:
    """RMS of the components of ``signal`` above ``cutoff_hz`` (mean removed)."""
    spectrum = np.fft.rfft(signal - signal.mean())
    frequencies = np.fft.rfftfreq(signal.size, dt)
    spectrum[frequencies < cutoff_hz] = 0.0
    return float(np.sqrt(np.mean(np.fft.irfft(spectrum, n=signal.size) ** 2)))


BOUND_REACHED = 0.99  # a gain at 99 % of its bound has reached it


def adaptive_gain_bound_metrics(run: Run, bounds) -> dict:
    """ADP-PI's K̂ against its bounds (4.4.2, Figs 4.18 and 4.20): ``adppi.k_hat_j_bound_time_s``,
    when |K̂_j| first reached its bound (NaN: never, or no bound), and
    ``adppi.k_hat_j_peak_of_bound``, its largest |K̂_j| as a fraction of the bound."""
    metrics = {}
    t = run.time_s
    for j, bound in enumerate(bounds, start=1):
        k_hat = np.abs(run.signal(f"k_hat_{j}"))
        finite = math.isfinite(bound) and bound < 1e8  # the scenarios' 1e9 means unbounded
        reached = np.flatnonzero(k_hat >= BOUND_REACHED * bound) if finite else np.array([])
        metrics[f"adppi.k_hat_{j}_bound_time_s"] = Metric(
            float(t[reached[0]]) if reached.size else math.nan, "s")
        metrics[f"adppi.k_hat_{j}_peak_of_bound"] = Metric(
            float(np.max(k_hat) / bound) if finite else math.nan, "-")  # fmt: skip
    return metrics


def force_metrics(run: Run, start_s: float, motor, thesis=None) -> dict:
    """The chapter-4 metrics of a force run (see the module docstring); ``motor``: the drive's
    ``MotorDrive`` (its ratings)."""
    thesis = thesis or {}
    keep = run.time_s >= start_s
    error = run.signal("force_n")[keep] - run.signal("desired_force_n")[keep]
    desired = run.signal("desired_force_n")[keep]
    current = run.signal("current_a")[keep]
    counts_error = run.signal("measured_counts")[keep] - run.signal("desired_counts")[keep]
    dt = float(np.median(np.diff(run.time_s)))
    span = float(np.ptp(desired))
    rms = float(np.sqrt(np.mean(error**2)))
    metrics = {
        "force.rms_error": Metric(rms, "N"),
        "force.max_abs_error": Metric(float(np.max(np.abs(error))), "N"),
        "force.rms_error_pct": Metric(100.0 * rms / span if span > 0 else math.nan, "%"),
        "force.oscillation": Metric(high_frequency_rms(error, dt), "N"),
        "force.rms_error_counts": Metric(float(np.sqrt(np.mean(counts_error**2))), "counts"),
        "force.max_abs_error_counts": Metric(float(np.max(np.abs(counts_error))), "counts"),
        "force.step_at_start": Metric(
            float(abs(run.signal("desired_force_n")[0] - run.signal("force_n")[0])), "N"),
        "current.max_abs": Metric(float(np.max(np.abs(current))), "A"),
        "current.limit_hit": Metric(bool(np.any(run.signal("current_limited")[keep] > 0)), ""),
        "current.rms": Metric(float(np.sqrt(np.mean(current**2))), "A"),
        **current_rating_metrics(run.time_s[keep], current, motor,
                                 run.signal("current_folded_back")[keep]),
    }
    for key, text in thesis.items():
        metrics[key] = metrics[key]._replace(thesis=text)
    return metrics


def knee_angle_range(run: Run, start_s: float) -> dict:
    """``knee.angle_range`` [deg] of an inverted-leg run."""
    q = np.degrees(run.signal("q_knee_rad")[run.time_s >= start_s])
    return {"knee.angle_range": Metric(float(np.ptp(q)), "deg")}
