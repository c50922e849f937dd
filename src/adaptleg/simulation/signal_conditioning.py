"""Conditioning of the load cell's signal before its ADC: the thesis's first recommendation
(chapter 6: filter and condition the analog signals, since the load cell's noise "induced
oscillations in the leg"), as options of the sensor chain (docs/design.md D29).

* An analog anti-aliasing filter between the amplifier and the ADC: first order (a passive RC,
  H = ω_c/(s + ω_c)) or second order (a unity-gain Sallen–Key, Butterworth: Q = 1/√2,
  H = ω_c²/(s² + √2·ω_c·s + ω_c²)); ``analog_cutoff_hz`` is the −3 dB frequency of either.
* Oversampling with decimation: ``oversampling`` conversions evenly spread over each control
  period (a timer-triggered sequencer at N kHz), the last at the sampling instant, averaged and
  rounded to a whole count before the board reads it (a boxcar decimator: its zeros at every
  multiple of the control rate fall on the drives' 20 kHz and its harmonics).

What the filter does to each part of the amplifier's output, which superposes:

* the force: the filter's state advanced through each sub-interval with the force linear
  between the control samples (exact for a force that is; its content is below 50 Hz);
* the broadband noise: the amplifier's output noise, white up to ``noise_bandwidth_hz`` (a
  first-order band: an OU process of the given RMS), then the filter; drawn in advance at the
  sub-sample instants from the exact discretization of that linear system, from its
  stationary state, so a run is reproducible and every loop reads the same samples;
* the tones (mains, PWM pickup): the filter's steady-state gain and phase at their frequency.

Without conditioning (order 0, one conversion) every reading is ``sensors.adc_counts`` of the
same noise sample as before: the bench of the thesis, unchanged to the bit.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import scipy.linalg

from adaptleg.compiled import kernel
from adaptleg.simulation.sensors import adc_counts, counts_of_volts, sensor_noise

ANALOG_ORDERS = (0, 1, 2)  # none, RC, Sallen–Key Butterworth
MAX_OVERSAMPLING = 64


def conditioned(chain) -> bool:
    """Whether ``chain`` (a ``LoadCellChain``) conditions its signal at all."""
    return chain.analog_order > 0 or chain.oversampling > 1


class ConditioningParams(NamedTuple):
    """The compiled reading's numbers (``conditioning_params``): the filter's step over one
    sub-interval (Φ, Γ₁ for the input at its start, Γ₂ for its rise over it), its output row,
    and the tones' gains and phases through it."""

    active: bool
    filtered: bool
    oversampling: int
    sub_step_s: float
    phi: np.ndarray  # (2, 2)
    gamma_start: np.ndarray  # (2,)
    gamma_rise: np.ndarray  # (2,)
    output: np.ndarray  # (2,)
    tone_gain: float
    tone_phase_rad: float
    pickup_gain: float
    pickup_phase_rad: float


def analog_state_space(order: int, cutoff_hz: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C) of the analog filter, two states (order 1 leaves the second at rest); the
    output is the first state, and the DC gain 1."""
    w = 2.0 * math.pi * cutoff_hz
    if order == 1:
        a = np.array([[-w, 0.0], [0.0, 0.0]])
        b = np.array([w, 0.0])
    elif order == 2:
        a = np.array([[0.0, 1.0], [-w * w, -math.sqrt(2.0) * w]])
        b = np.array([0.0, w * w])
    else:
        raise ValueError(f"analog order {order}: allowed 1 or 2")
    return a, b, np.array([1.0, 0.0])


def analog_response(chain, frequency_hz: float) -> complex:
    """The analog filter's H(j·2π·f) (1 without one)."""
    if chain.analog_order == 0:
        return 1.0 + 0.0j
    s = 2j * math.pi * frequency_hz
    w = 2.0 * math.pi * chain.analog_cutoff_hz
    if chain.analog_order == 1:
        return w / (s + w)
    return w * w / (s * s + math.sqrt(2.0) * w * s + w * w)


def decimator_response(oversampling: int, frequency_hz: float, period_s: float) -> complex:
    """The boxcar decimator's response at f: the mean of N samples h = T/N apart, the last
    at the sampling instant (1 for N = 1)."""
    h = period_s / oversampling
    delays = np.arange(oversampling) * h
    return complex(np.mean(np.exp(-2j * math.pi * frequency_hz * delays)))


def chain_response(chain, frequency_hz: float, period_s: float) -> complex:
    """The whole conditioning's response at f: analog filter, then decimator."""
    return (analog_response(chain, frequency_hz)
            * decimator_response(chain.oversampling, frequency_hz, period_s))  # fmt: skip


def _step_matrices(a: np.ndarray, b: np.ndarray, h: float):
    """(Φ, Γ₁, Γ₂) of x' = A·x + B·u over h with u linear from u₀ to u₁ (Van Loan's block
    exponential): x(h) = Φ·x(0) + Γ₁·u₀ + Γ₂·(u₁ − u₀)."""
    n = len(b)
    block = np.zeros((n + 2, n + 2))
    block[:n, :n] = a * h
    block[:n, n] = b * h
    block[n, n + 1] = 1.0  # the input's rise over the step, normalized: u₀ + (u₁ − u₀)·τ/h
    exp = scipy.linalg.expm(block)
    return exp[:n, :n], exp[:n, n], exp[:n, n + 1]


def conditioning_params(chain, period_s: float) -> ConditioningParams:
    """The compiled reading's numbers for ``chain`` sampled every ``period_s``."""
    n = int(chain.oversampling)
    h = period_s / n
    filtered = chain.analog_order > 0
    if filtered:
        a, b, c = analog_state_space(chain.analog_order, chain.analog_cutoff_hz)
        phi, gamma_start, gamma_rise = _step_matrices(a, b, h)
    else:
        phi, gamma_start, gamma_rise, c = np.eye(2), np.zeros(2), np.zeros(2), np.zeros(2)
    tone = analog_response(chain, chain.tone_hz)
    pickup = analog_response(chain, chain.pickup_hz)
    return ConditioningParams(
        conditioned(chain), filtered, n, h, np.ascontiguousarray(phi),
        np.ascontiguousarray(gamma_start), np.ascontiguousarray(gamma_rise), c, abs(tone),
        float(np.angle(tone)), abs(pickup), float(np.angle(pickup)),
    )  # fmt: skip


def initial_state() -> np.ndarray:
    """The reading's state: the filter's two states and the last force's volts (NaN: no
    reading yet; the first starts the filter settled at its force)."""
    return np.array([0.0, 0.0, math.nan])


@kernel
def conditioned_counts(params, state, force_n, noise_row, t, chain):
    """The count the board reads at time t of load-cell force ``force_n``: ``noise_row`` is
    the sample's noise at each of its conversions (``conditioned_noise``); ``state``
    (``initial_state``) is advanced in place."""
    if not params.active:
        return adc_counts(force_n, noise_row[0], t, chain)
    volts = chain.volts_per_newton * force_n
    if math.isnan(state[2]):  # settled at the first reading's force (DC gain 1)
        state[0], state[1], state[2] = volts, 0.0, volts
    n = params.oversampling
    h = params.sub_step_s
    start = state[2]
    rise = (volts - start) / n
    total = 0.0
    for j in range(n):
        u0 = start + rise * j
        if params.filtered:
            x0 = state[0]
            x1 = state[1]
            state[0] = (params.phi[0, 0] * x0 + params.phi[0, 1] * x1
                        + params.gamma_start[0] * u0 + params.gamma_rise[0] * rise)  # fmt: skip
            state[1] = (params.phi[1, 0] * x0 + params.phi[1, 1] * x1
                        + params.gamma_start[1] * u0 + params.gamma_rise[1] * rise)  # fmt: skip
            signal = params.output[0] * state[0] + params.output[1] * state[1]
        else:
            signal = u0 + rise
        at = t - (n - 1 - j) * h  # this conversion's instant
        signal += noise_row[j]
        signal += (params.tone_gain * chain.tone_v
                   * math.sin(2.0 * math.pi * chain.tone_hz * at + params.tone_phase_rad))
        if chain.pickup_v > 0.0:
            signal += (params.pickup_gain * chain.pickup_v
                       * math.sin(2.0 * math.pi * chain.pickup_hz * at + params.pickup_phase_rad))
        total += counts_of_volts(signal, chain)
    state[2] = volts
    return math.floor(total / n + 0.5)  # the decimator's mean, to a whole count


def conditioned_noise(chain, samples: int, period_s: float, seed: int) -> np.ndarray:
    """The noise [V] at each conversion of each sample, (samples, oversampling): without
    conditioning ``sensors.sensor_noise``'s samples (white at the control rate, the band far
    above it); else the amplifier's band-limited noise through the filter, at the conversions'
    instants, from its stationary state."""
    n, rms_v = int(chain.oversampling), chain.noise_v_rms
    if not conditioned(chain):
        return sensor_noise(samples, rms_v, seed).reshape(samples, 1)
    if rms_v <= 0.0:
        return np.zeros((samples, n))
    h = period_s / n
    band = 2.0 * math.pi * chain.noise_bandwidth_hz
    # z' = −ω_B·z + ω_B·ξ (ξ white, two-sided density 2σ²/ω_B: var z = σ²), then the filter.
    order = chain.analog_order
    if order > 0:  # (the filter's own states only: order 1 has no second)
        a, b, c = analog_state_space(order, chain.analog_cutoff_hz)
        system = np.zeros((1 + order, 1 + order))
        system[0, 0] = -band
        system[1:, 0] = b[:order]
        system[1:, 1:] = a[:order, :order]
        output = np.concatenate(([0.0], c[:order]))
    else:
        system, output = np.array([[-band]]), np.array([1.0])
    drive = np.zeros(len(output))
    drive[0] = band
    density = 2.0 * rms_v**2 / band
    phi, covariance, stationary = _discrete_noise(system, drive, density, h)
    draws = np.random.default_rng(seed).standard_normal((samples * n + 1, len(output)))
    values = _noise_run(np.ascontiguousarray(phi), _factor(covariance), _factor(stationary),
                        output, draws)  # fmt: skip
    return values.reshape(samples, n)


def _discrete_noise(system: np.ndarray, drive: np.ndarray, density: float, h: float):
    """(Φ, Q, P): s(k+1) = Φ·s(k) + w, w ~ N(0, Q), of s' = M·s + G·ξ over h, and its
    stationary covariance P (M·P + P·Mᵀ + G·S·Gᵀ = 0). Q = P − Φ·P·Φᵀ, exact for a stationary
    process and free of the cancellation of Van Loan's e^{−M·h} (its fast pole at 31 per
    millisecond overflowed it)."""
    phi = scipy.linalg.expm(system * h)
    stationary = scipy.linalg.solve_continuous_lyapunov(system,
                                                        -np.outer(drive, drive) * density)
    stationary = 0.5 * (stationary + stationary.T)
    covariance = stationary - phi @ stationary @ phi.T
    return phi, 0.5 * (covariance + covariance.T), stationary


def _factor(covariance: np.ndarray) -> np.ndarray:
    """L with L·Lᵀ = covariance (positive semi-definite: the filter's states are correlated
    tightly at a small step), by its eigen-decomposition."""
    values, vectors = np.linalg.eigh(covariance)
    return np.ascontiguousarray(vectors * np.sqrt(np.clip(values, 0.0, None)))


@kernel
def _noise_run(phi, step_factor, start_factor, output, draws):
    """The noise's output at each step: the state from its stationary law (the first draw),
    then s ← Φ·s + L·w (one draw a step)."""
    dims = phi.shape[0]
    steps = draws.shape[0] - 1
    state = start_factor @ draws[0]
    values = np.empty(steps)
    for k in range(steps):
        state = phi @ state + step_factor @ draws[k + 1]
        total = 0.0
        for i in range(dims):
            total += output[i] * state[i]
        values[k] = total
    return values
