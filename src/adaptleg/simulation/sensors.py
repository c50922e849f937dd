"""Sensor models: the 15-bit joint encoder and the load-cell chain to 12-bit ADC counts.

Load cell → amplifier (CSG110-style, ±limit V) → conditioning onto 0..reference V → ADC:

    V = clip(volts_per_newton·F + noise + tone·sin(2π·f·t) + pickup·sin(2π·f_pwm·t), ±limit)
    counts = clip(floor((reference/2 + V·reference/(2·limit)) / reference · levels), 0, levels − 1)

so zero force reads mid-scale and ``counts_per_newton`` = levels·volts_per_newton/(2·limit)
(40 counts ≈ 56.5 N, Fig. 4.6). Noise is drawn in advance from a seeded generator, so a run is
reproducible; the software low-pass of 5.4.4 is ``estimation.filters.low_pass_step``.
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.compiled import kernel


@kernel
def encoder_reading(q_rad, bits):
    """The absolute encoder's angle: q rounded to its step 2π/2^bits [rad]."""
    step = 2.0 * math.pi / 2.0**bits
    return math.floor(q_rad / step + 0.5) * step


@kernel
def counts_per_newton(chain):
    """ADC counts per newton of the load-cell chain."""
    return chain.adc_levels * chain.volts_per_newton / (2.0 * chain.amplifier_limit_v)


@kernel
def zero_force_counts(chain):
    """The (fractional) count at zero force: mid-scale."""
    return chain.adc_levels / 2.0


@kernel
def adc_counts(force_n, noise_v, t, chain):
    """The ADC reading (a whole count) of load-cell force ``force_n`` at time t."""
    volts = chain.volts_per_newton * force_n + noise_v
    volts += chain.tone_v * math.sin(2.0 * math.pi * chain.tone_hz * t)
    if chain.pickup_v > 0.0:  # the drive's PWM, aliased by sampling without a filter
        volts += chain.pickup_v * math.sin(2.0 * math.pi * chain.pickup_hz * t)
    return counts_of_volts(volts, chain)


@kernel
def counts_of_volts(volts, chain):
    """One conversion (a whole count) of the amplifier's output ``volts`` [V]: clipped at its
    limit, mapped onto the ADC's range."""
    volts = min(max(volts, -chain.amplifier_limit_v), chain.amplifier_limit_v)
    adc_volts = 0.5 * chain.adc_reference_v * (1.0 + volts / chain.amplifier_limit_v)
    count = math.floor(adc_volts / chain.adc_reference_v * chain.adc_levels)
    return min(max(count, 0.0), chain.adc_levels - 1.0)


@kernel
def counts_from_force(force_n, chain):
    """The calibration: the (fractional) count a force should read, without noise or rounding."""
    return zero_force_counts(chain) + counts_per_newton(chain) * force_n


@kernel
def force_from_counts(counts, chain):
    """The calibration's inverse [N]."""
    return (counts - zero_force_counts(chain)) / counts_per_newton(chain)


def sensor_noise(samples: int, rms_v: float, seed: int) -> np.ndarray:
    """White noise [V] for ``samples`` readings, from a seeded generator (reproducible)."""
    return (
        np.random.default_rng(seed).normal(0.0, rms_v, samples) if rms_v > 0 else np.zeros(samples)
    )
