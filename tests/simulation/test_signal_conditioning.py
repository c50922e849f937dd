"""The load cell's conditioning (analog anti-aliasing filter, oversampling with decimation)
against independent computations: scipy's frequency response and a fine ODE integration, the
noise's variance from its spectrum by quadrature, and the unconditioned reading unchanged."""

import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

from adaptleg.errors import ConfigurationError
from adaptleg.scenarios.conditioning_options import conditioned_chain
from adaptleg.simulation.actuator_parameters import load_actuator_description
from adaptleg.simulation.sensors import adc_counts, sensor_noise
from adaptleg.simulation.signal_conditioning import (
    _step_matrices,
    analog_response,
    analog_state_space,
    chain_response,
    conditioned_counts,
    conditioned_noise,
    conditioning_params,
    initial_state,
)

PERIOD_S = 1e-3
CHAIN = load_actuator_description().load_cell


def _fine(chain):
    """A chain whose ADC resolves microvolts and never clips: the filter's own response."""
    return chain._replace(adc_levels=2.0**40, amplifier_limit_v=1e3, noise_v_rms=0.0,
                          tone_v=0.0, pickup_v=0.0)  # fmt: skip


def test_without_conditioning_every_reading_is_the_plain_adc_of_the_same_noise():
    rng = np.random.default_rng(3)
    noise = conditioned_noise(CHAIN, 500, PERIOD_S, 7)
    np.testing.assert_array_equal(noise[:, 0], sensor_noise(500, CHAIN.noise_v_rms, 7))
    params, state = conditioning_params(CHAIN, PERIOD_S), initial_state()
    for k in range(500):
        force, t = rng.uniform(-300, 300), k * PERIOD_S
        assert conditioned_counts(params, state, force, noise[k], t, CHAIN) == adc_counts(
            force, noise[k, 0], t, CHAIN)


@pytest.mark.parametrize("order", [1, 2])
def test_the_filters_state_space_is_the_named_filter(order):
    """RC: ω/(s + ω); Butterworth: scipy's analog design of order 2 at the same cutoff."""
    a, b, c = analog_state_space(order, 300.0)
    n = order
    numerator, denominator = scipy.signal.ss2tf(a[:n, :n], b[:n, None], c[None, :n], [[0.0]])
    w = 2 * math.pi * 300.0
    expected = ([w], [1, w]) if order == 1 else scipy.signal.butter(2, w, analog=True)
    np.testing.assert_allclose(np.trim_zeros(numerator[0], "f"), expected[0], rtol=1e-12)
    np.testing.assert_allclose(denominator, expected[1], rtol=1e-12)
    assert abs(abs(analog_response(CHAIN._replace(analog_order=order, analog_cutoff_hz=300.0),
                                   300.0)) - 1 / math.sqrt(2)) < 1e-12  # −3 dB at the cutoff


def test_one_step_with_a_linear_input_is_the_ode_integrated_finely():
    a, b, _ = analog_state_space(2, 400.0)
    h, x0, u0, u1 = 2.5e-4, np.array([0.3, -20.0]), 1.0, 2.0
    phi, gamma_start, gamma_rise = _step_matrices(a, b, h)
    solution = scipy.integrate.solve_ivp(lambda t, x: a @ x + b * (u0 + (u1 - u0) * t / h),
                                         (0, h), x0, rtol=1e-12, atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(phi @ x0 + gamma_start * u0 + gamma_rise * (u1 - u0),
                               solution.y[:, -1], rtol=1e-9, atol=1e-9)  # fmt: skip


@pytest.mark.parametrize("order,cutoff,oversampling", [(1, 150.0, 1), (2, 400.0, 1),
                                                       (0, 0.0, 8), (1, 300.0, 8)])
def test_a_sinusoidal_force_reads_through_the_chains_gain_and_phase(order, cutoff, oversampling):
    """A 40 Hz force, read by the compiled chain once settled: its amplitude and phase those of
    the analog filter times the boxcar decimator (``chain_response``), to the 0.5 % that the
    force's linear interpolation between samples takes off at 40 Hz (sinc²(f·T))."""
    chain = _fine(CHAIN)._replace(analog_order=order, analog_cutoff_hz=cutoff or 200.0,
                                  oversampling=oversampling)  # fmt: skip
    params, state = conditioning_params(chain, PERIOD_S), initial_state()
    noise = np.zeros(oversampling)
    f, amplitude, samples = 40.0, 100.0, 2000
    t = np.arange(samples) * PERIOD_S
    force = amplitude * np.sin(2 * math.pi * f * t)
    counts = np.array([conditioned_counts(params, state, force[k], noise, t[k], chain)
                       for k in range(samples)])  # fmt: skip
    read = (counts - chain.adc_levels / 2) / (chain.adc_levels * chain.volts_per_newton
                                               / (2 * chain.amplifier_limit_v))  # fmt: skip
    settled = slice(500, samples)  # 20 periods of the force: the filter's transient is gone
    basis = np.column_stack([np.sin(2 * math.pi * f * t), np.cos(2 * math.pi * f * t)])
    (s, c), *_ = np.linalg.lstsq(basis[settled], read[settled], rcond=None)
    expected = amplitude * chain_response(chain, f, PERIOD_S)
    assert abs(complex(s, c) - complex(expected.real, expected.imag)) < 8e-3 * amplitude


def test_a_force_linear_between_samples_reads_as_the_filter_integrated_finely():
    """The compiled reading is exact for a piecewise-linear force: against the Butterworth
    filter integrated by scipy through the same force, each of four conversions a sample."""
    chain = _fine(CHAIN)._replace(analog_order=2, analog_cutoff_hz=250.0, oversampling=4)
    params, state = conditioning_params(chain, PERIOD_S), initial_state()
    knots = np.array([10.0, 10.0, 60.0, -40.0, -35.0, 80.0, 0.0, 5.0, 5.0, 20.0])
    volts = chain.volts_per_newton * knots
    per_volt = chain.adc_levels / (2 * chain.amplifier_limit_v)
    read = []
    for k, force in enumerate(knots):
        counts = conditioned_counts(params, state, force, np.zeros(4), k * PERIOD_S, chain)
        read.append((counts - chain.adc_levels / 2) / per_volt)
    a, b, c = analog_state_space(2, 250.0)

    def rate(t, x):
        return a @ x + b * np.interp(t, np.arange(len(knots)) * PERIOD_S, volts)

    instants = np.arange(len(knots)) * PERIOD_S
    solution = scipy.integrate.solve_ivp(rate, (0, instants[-1]), [volts[0], 0.0],
                                         t_eval=instants, rtol=1e-11, atol=1e-12,
                                         max_step=PERIOD_S / 40)  # fmt: skip
    # a reading is the mean of its sample's four conversions, the last at the instant
    sub = np.arange(-3, 1) * PERIOD_S / 4
    fine = scipy.integrate.solve_ivp(rate, (0, instants[-1]), [volts[0], 0.0], dense_output=True,
                                     rtol=1e-11, atol=1e-12, max_step=PERIOD_S / 40)  # fmt: skip
    expected = [volts[0]] + [float(np.mean(c @ fine.sol(t + sub))) for t in instants[1:]]
    np.testing.assert_allclose(read, expected, atol=1e-6 * np.ptp(volts))
    assert solution.success


def _variance_by_quadrature(chain, sigma_v):
    """The filtered noise's variance from its spectrum: σ²·(ω_B/π)·∫ |H|²/(1 + (ω/ω_B)²) dω
    over ω ≥ 0 (a first-order band of total variance σ²)."""
    band = 2 * math.pi * chain.noise_bandwidth_hz

    def density(w):
        return abs(analog_response(chain, w / (2 * math.pi))) ** 2 / (1 + (w / band) ** 2)

    integral, _ = scipy.integrate.quad(density, 0, math.inf, limit=400)
    return sigma_v**2 * integral * 2 / (math.pi * band)


@pytest.mark.parametrize("order,cutoff", [(1, 200.0), (2, 500.0)])
def test_the_filtered_noises_variance_is_its_spectrums(order, cutoff):
    chain = CHAIN._replace(analog_order=order, analog_cutoff_hz=cutoff, noise_v_rms=5e-3)
    noise = conditioned_noise(chain, 200_000, PERIOD_S, 11)[:, 0]
    expected = _variance_by_quadrature(chain, 5e-3)
    if order == 1:  # the closed form: σ²·f_c/(f_B + f_c)
        assert expected == pytest.approx(25e-6 * cutoff / (5000.0 + cutoff), rel=1e-9)
    assert np.var(noise) == pytest.approx(expected, rel=0.02)
    # and its correlation one sample apart: for the RC after the band's pole (f_B ≫ f_c),
    # e^{−2π·f_c·T}·f_B/(f_B − f_c), the band's own term e^{−2π·f_B·T} gone
    if order == 1:
        lag = np.corrcoef(noise[:-1], noise[1:])[0, 1]
        exact = math.exp(-2 * math.pi * cutoff * PERIOD_S) * 5000.0 / (5000.0 - cutoff)
        assert lag == pytest.approx(exact, abs=0.006)


def test_averaging_eight_conversions_divides_the_broadband_noises_variance_by_about_eight():
    """At 8 kHz the band's samples are nearly independent (e^{−2π·5 kHz·125 µs} = 0.02): their
    mean's variance is the OU process's, σ²/N² · Σ ρ^|i−j|, computed here in closed form."""
    chain = CHAIN._replace(oversampling=8, noise_v_rms=5e-3)
    noise = conditioned_noise(chain, 100_000, PERIOD_S, 5)
    rho = math.exp(-2 * math.pi * 5000.0 * PERIOD_S / 8)
    lags = np.abs(np.subtract.outer(np.arange(8), np.arange(8)))
    expected = 25e-6 * np.sum(rho**lags) / 64
    assert np.var(noise, axis=0) == pytest.approx(np.full(8, 25e-6), rel=0.02)
    assert np.var(noise.mean(axis=1)) == pytest.approx(expected, rel=0.02)


def test_eight_conversions_a_sample_null_the_drives_pickup_that_one_aliases():
    """The lab's 20,008 Hz pickup aliases to 8 Hz sampled once a millisecond; averaged over
    eight conversions 125 µs apart it reads at the boxcar's gain there, 0.3 %."""
    lab = CHAIN._replace(noise_v_rms=0.0, pickup_v=0.5, pickup_hz=20_008.0,
                         adc_levels=2.0**40, amplifier_limit_v=1e3)  # fmt: skip
    swing = {}
    for oversampling in (1, 8):
        chain = lab._replace(oversampling=oversampling)
        params, state = conditioning_params(chain, PERIOD_S), initial_state()
        counts = [conditioned_counts(params, state, 0.0, np.zeros(oversampling), k * PERIOD_S,
                                     chain) for k in range(250)]  # fmt: skip
        swing[oversampling] = np.ptp(counts)
    gain = abs(chain_response(lab._replace(oversampling=8), 20_008.0, PERIOD_S))
    assert gain < 0.005
    assert swing[8] / swing[1] == pytest.approx(gain, rel=0.05)


@pytest.mark.parametrize("key,value,allowed", [
    ("conditioning.analog_order", 3, "0 none, 1 RC, 2 Butterworth"),
    ("conditioning.analog_cutoff_hz", 0.0, "above 0 Hz"),
    ("conditioning.noise_bandwidth_hz", math.inf, "above 0 Hz"),
    ("conditioning.oversampling", 65, "from 1 to 64"),
    ("conditioning.oversampling", 0, "from 1 to 64"),
])  # fmt: skip
def test_a_conditioning_out_of_range_is_refused_in_one_line(key, value, allowed):
    with pytest.raises(ConfigurationError, match=allowed) as error:
        conditioned_chain({key: value}, CHAIN)
    assert "\n" not in str(error.value)
