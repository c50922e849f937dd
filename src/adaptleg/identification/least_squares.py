"""The base parameters of a leg from its log, by least squares (the classic identification of
Gautier and Khalil: the inverse dynamics' regressor stacked over the samples, docs/design.md
D30).

1. **Filtering.** The angles and the torques go through one zero-phase Butterworth low-pass
   (``FILTER_ORDER``, run forward and backward: no phase, the same gain on both sides of
   τ = Y_b·π_b, so the fit sees one filtered dynamics). Its cutoff is ``CUTOFF_PER_BANDWIDTH``
   times the motion's bandwidth (``trajectory_bandwidth_hz`` of the measured angles and of the
   reference, the larger): the motion passes, the
   encoder's steps and the force loop's ripple do not. The velocities and accelerations are the
   filtered angles' central differences. ``SETTLING_PER_CUTOFF``/f_c seconds are cut at each end,
   where the filter starts and stops (and a run's first transient). A torque held for a
   control period T between its samples drove the leg as its samples' curve delayed by T/2:
   the filtered torque is read T/2 earlier than each sample (on the 6-joint leg at 1 kHz this
   takes the noise-free fit's error from 1.1e-2 to 2.8e-3; a half-sample either way is worse).
2. **Decimation.** Every m-th filtered sample is kept, m = f_s / (2·f_c): the filtered signals
   carry nothing faster, and the residuals of samples closer than that would be correlated,
   which would make the least-squares covariance (and every σ below) too small.
3. **The fit.** ``ols``: π_b = argmin ‖Y_b·π_b − τ‖, σ² = ‖r‖²/(N − p), cov = σ²·(Y_bᵀY_b)⁻¹.
   ``wls``: each joint's rows weighted by 1/σ_j, σ_j its OLS residuals' RMS (Gautier 1997: the
   joints' torques differ in size and noise), cov = s²·(Y_wᵀY_w)⁻¹ with s² the weighted residuals'
   variance. ``ml``: the maximum-likelihood fit for each joint's torque noise Gaussian and
   white with a variance of its own, unknown: the likelihood, maximized over the variances, is
   −(N/2)·Σ_j log‖r_j(π)‖², and its stationary point is where the weights of ``wls``, taken
   from the fit's own residuals, give the fit back; it is reached by repeating ``wls`` until
   the weights stop changing (the angles' noise is not modelled: errors in the variables are
   left out). Its covariance is ``wls``'s at that point. A parameter's relative standard
   deviation is σ_i/|π_i|.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import scipy.signal

from adaptleg.errors import AdaptLegError
from adaptleg.identification.excitation import condition_number

FILTER_ORDER = 4
# The cutoff over the trajectory's bandwidth: a 4th-order Butterworth's gain is 1 − 5e-9 at a
# tenth of its cutoff (what it costs the motion), and the encoder's and load cell's noise and
# the 28 Hz mount resonance lie above it.
CUTOFF_PER_BANDWIDTH = 10.0
# Cut at each end [1/f_c]: a 4th-order Butterworth's response has settled to 1e-4 of a step
# after about 1/f_c; the run's first transient (the controller pulling in its start error) has
# energy far above the band, whose filtered tail is measured to last longer.
SETTLING_PER_CUTOFF = 6.0
BANDWIDTH_ENERGY = 0.99  # of the velocity's spectral energy below the bandwidth
# Where the bandwidth is read, the angles are first low-passed here: above the motion of a
# leg's joints (its tracking loops' bandwidths are a few Hz), and below most of the encoders'
# steps, which differentiated are white to the log's Nyquist frequency (a tenth of their
# energy passes at 1 kHz).
PREFILTER_HZ = 50.0
MAX_CUTOFF_PER_RATE = 0.2  # a default cutoff at most a fifth of the log's rate
METHODS = ("ols", "wls", "ml")
ML_ITERATIONS = 50  # of ``ml``'s reweighting (it converges in under ten on the shipped legs)
ML_TOLERANCE = 1e-10  # the weights' largest relative change at its end


class Motion(NamedTuple):
    """Filtered, differentiated, trimmed and decimated samples of a log."""

    time_s: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    torque: np.ndarray
    cutoff_hz: float
    decimation: int


class Fit(NamedTuple):
    """Identified base parameters."""

    method: str
    values: np.ndarray  # π_b
    std: np.ndarray  # σ of each
    joint_residual_rms: np.ndarray  # per joint, of the (weighted-fit) residuals [N·m]
    condition_number: float  # of the stacked base regressor
    rows: int

    @property
    def relative_std(self) -> np.ndarray:
        """σ_i/|π_i| (∞ for a parameter identified as 0)."""
        with np.errstate(divide="ignore"):
            return np.where(self.values != 0.0, self.std / np.abs(self.values), math.inf)


def sampling_hz(time_s: np.ndarray) -> float:
    """The log's rate, which must be uniform (to 1 %)."""
    steps = np.diff(time_s)
    step = float(np.median(steps))
    if not (step > 0.0 and np.all(np.abs(steps - step) <= 0.01 * step)):
        raise AdaptLegError("the log's samples are not evenly spaced in time (allowed: one "
                            "rate, as a run logs)")  # fmt: skip
    return 1.0 / step


def trajectory_bandwidth_hz(time_s: np.ndarray, angles: np.ndarray) -> float:
    """The frequency below which ``BANDWIDTH_ENERGY`` of the angles' velocity spectrum lies
    (every joint's together), the angles first low-passed at ``PREFILTER_HZ`` so that the
    encoders' steps, differentiated, do not count as motion: what the filter must pass."""
    fs = sampling_hz(time_s)
    if 0.5 * fs > PREFILTER_HZ:
        sos = scipy.signal.butter(FILTER_ORDER, PREFILTER_HZ, fs=fs, output="sos")
        angles = scipy.signal.sosfiltfilt(sos, angles, axis=0,
                                          padlen=min(len(angles) - 1, int(3 * fs / PREFILTER_HZ)))
    velocity = np.diff(angles, axis=0) * fs
    power = np.sum(np.abs(np.fft.rfft(velocity - velocity.mean(axis=0), axis=0)) ** 2, axis=1)
    frequencies = np.fft.rfftfreq(len(velocity), 1.0 / fs)
    cumulative = np.cumsum(power)
    if cumulative[-1] <= 0.0:
        raise AdaptLegError("the log's joints do not move: nothing to identify from")
    return float(frequencies[np.searchsorted(cumulative, BANDWIDTH_ENERGY * cumulative[-1])])


def default_cutoff_hz(time_s: np.ndarray, bandwidth_hz: float) -> float:
    """``CUTOFF_PER_BANDWIDTH`` times the bandwidth, at most ``MAX_CUTOFF_PER_RATE`` of the
    log's rate."""
    return min(CUTOFF_PER_BANDWIDTH * bandwidth_hz, MAX_CUTOFF_PER_RATE * sampling_hz(time_s))


def log_motion(time_s: np.ndarray, q: np.ndarray, torque: np.ndarray,
               q_desired: np.ndarray | None, torque_delay_s: float,
               cutoff_hz: float | None) -> tuple[float, Motion]:  # fmt: skip
    """(the motion's bandwidth [Hz], the log's ``filtered_motion`` at ``cutoff_hz``, or by
    default at ``default_cutoff_hz`` of that bandwidth). What moved the leg is read from the
    measured angles (a loop that tracks poorly moves faster than its reference) and from the
    reference where the log has it, the larger."""
    bandwidth = max(trajectory_bandwidth_hz(time_s, angles)
                    for angles in (q, q_desired) if angles is not None)  # fmt: skip
    cutoff = default_cutoff_hz(time_s, bandwidth) if cutoff_hz is None else cutoff_hz
    return bandwidth, filtered_motion(time_s, q, torque, cutoff, torque_delay_s)


def filtered_motion(time_s: np.ndarray, q: np.ndarray, torque: np.ndarray, cutoff_hz: float,
                    torque_delay_s: float = 0.0) -> Motion:  # fmt: skip
    """The log filtered at ``cutoff_hz``, differentiated, trimmed and decimated, its torques
    the leg driven at t by the logged torques' curve at t − ``torque_delay_s`` (module
    docstring, steps 1–2: T/2 for a torque held for T; negative for a log that lags the leg).

    Raises:
        AdaptLegError: the cutoff is not below the log's Nyquist frequency, or the log is too
            short to keep anything after the trim.
    """
    fs = sampling_hz(time_s)
    if not (math.isfinite(cutoff_hz) and 0.0 < cutoff_hz < 0.25 * fs):
        raise AdaptLegError(f"cutoff {cutoff_hz:g} Hz (allowed: above 0 and below a quarter of "
                            f"the log's {fs:g} Hz)")  # fmt: skip
    sos = scipy.signal.butter(FILTER_ORDER, cutoff_hz, fs=fs, output="sos")
    pad = min(len(time_s) - 1, int(3 * fs / cutoff_hz))
    q_f = scipy.signal.sosfiltfilt(sos, q, axis=0, padlen=pad)
    torque_f = scipy.signal.sosfiltfilt(sos, torque, axis=0, padlen=pad)
    if torque_delay_s != 0.0:  # (the filtered torque is smooth: linear interpolation is exact
        # to (2π·f_c/f_s)²/8, 2e-6 at 3 Hz in 1 kHz)
        torque_f = np.column_stack([np.interp(time_s - torque_delay_s, time_s, column)
                                    for column in torque_f.T])  # fmt: skip
    dq = np.gradient(q_f, 1.0 / fs, axis=0)
    ddq = np.gradient(dq, 1.0 / fs, axis=0)
    trim = int(math.ceil(SETTLING_PER_CUTOFF / cutoff_hz * fs))
    decimation = max(1, int(fs / (2.0 * cutoff_hz)))
    kept = np.arange(trim, len(time_s) - trim, decimation)
    if kept.size < 2:
        raise AdaptLegError(f"the log lasts {time_s[-1] - time_s[0]:.3g} s: too short to keep "
                            f"anything after {trim / fs:.3g} s are cut at each end (the "
                            f"filter's settling at {cutoff_hz:g} Hz)")  # fmt: skip
    return Motion(time_s[kept], q_f[kept], dq[kept], ddq[kept], torque_f[kept], cutoff_hz,
                  decimation)  # fmt: skip


def fit_base_parameters(stacked: np.ndarray, torque: np.ndarray, method: str) -> Fit:
    """The fit of τ (samples, joints) by the stacked base regressor (samples·joints, p), whose
    rows are each sample's joints in order (module docstring, step 3).

    Raises:
        AdaptLegError: an unknown method, fewer rows than parameters, or a regressor that is
            rank deficient (the trajectory does not excite every base parameter).
    """
    if method not in METHODS:
        raise AdaptLegError(f"--method {method!r} (allowed: {', '.join(METHODS)})")
    samples, joints = torque.shape
    rows, p = stacked.shape
    if rows != samples * joints:
        raise ValueError(f"{rows} regressor rows for {samples} samples of {joints} joints")
    if rows <= p:
        raise AdaptLegError(f"{rows} equations for {p} base parameters: a longer log is "
                            "needed (allowed: more equations than parameters)")  # fmt: skip
    condition = condition_number(stacked)
    if not condition < 1e10:
        raise AdaptLegError(f"the log's base regressor has condition number {condition:.3g}: "
                            "its trajectory does not excite every base parameter (allowed: "
                            "below 1e10; track a trajectory of adaptleg excite)")  # fmt: skip
    tau = torque.reshape(-1)
    values, residuals = _least_squares(stacked, tau)
    row_weights = np.ones(rows)
    for _ in range({"ols": 0, "wls": 1, "ml": ML_ITERATIONS}[method]):
        previous = row_weights
        row_weights = np.tile(1.0 / np.maximum(_joint_rms(residuals, joints), 1e-300), samples)
        values, _ = _least_squares(stacked * row_weights[:, None], tau * row_weights)
        residuals = tau - stacked @ values
        if method == "ml" and np.max(np.abs(row_weights / previous - 1.0)) < ML_TOLERANCE:
            break
    else:
        if method == "ml":
            raise AdaptLegError(f"--method ml: the weights still changed after {ML_ITERATIONS} "
                                "reweightings (allowed: a fit that converges; try wls)")
    weighted_stacked = stacked * row_weights[:, None]
    weighted_residuals = residuals * row_weights
    variance = float(weighted_residuals @ weighted_residuals) / (rows - p)
    covariance = variance * np.linalg.pinv(weighted_stacked.T @ weighted_stacked)
    return Fit(method, values, np.sqrt(np.maximum(np.diag(covariance), 0.0)),
               _joint_rms(residuals, joints), condition, rows)  # fmt: skip


def _least_squares(stacked: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    values = np.linalg.lstsq(stacked, tau, rcond=None)[0]
    return values, tau - stacked @ values


def _joint_rms(residuals: np.ndarray, joints: int) -> np.ndarray:
    return np.sqrt(np.mean(residuals.reshape(-1, joints) ** 2, axis=0))
