"""Sensor models: encoder quantization, the load-cell chain's range, clipping, calibration."""

import math

import numpy as np
import pytest

from adaptleg.simulation.actuator_parameters import load_actuator_description
from adaptleg.simulation.sensors import (
    adc_counts,
    counts_from_force,
    counts_per_newton,
    encoder_reading,
    force_from_counts,
    sensor_noise,
)


@pytest.fixture(scope="module")
def chain():
    return load_actuator_description().load_cell


def test_encoder_quantization_step():
    """15 bits: readings are whole multiples of 2π/2^15, within half a step of the angle."""
    step = 2 * math.pi / 2**15
    for q in np.linspace(-1.5, 1.5, 1001):
        reading = encoder_reading(q, 15)
        assert abs(reading - q) <= step / 2 + 1e-15
        assert reading / step == pytest.approx(round(reading / step), abs=1e-9)
    assert encoder_reading(step * 0.49, 15) == 0.0 and encoder_reading(step * 0.51, 15) == step


def test_calibration_forty_counts_is_56_5_newtons(chain):
    """Fig. 4.6: 56.5 N moves the reading by 40 counts."""
    assert counts_per_newton(chain) * 56.5 == pytest.approx(40.0)
    assert adc_counts(271.0, 0.0, 0.0, chain) - adc_counts(271.0 - 56.5, 0.0, 0.0, chain) in (
        39,
        40,
        41,
    )


def test_zero_force_reads_mid_scale(chain):
    """0 N reads 2048 of 4096 counts."""
    assert adc_counts(0.0, 0.0, 0.0, chain) == 2048.0


def test_range_and_clipping(chain):
    """Whole counts in [0, 4095]; beyond the amplifier's ±10 V the reading saturates."""
    limit_n = chain.amplifier_limit_v / chain.volts_per_newton
    assert adc_counts(10 * limit_n, 0.0, 0.0, chain) == 4095.0
    assert adc_counts(-10 * limit_n, 0.0, 0.0, chain) == 0.0
    assert adc_counts(1.1 * limit_n, 0.0, 0.0, chain) == adc_counts(2 * limit_n, 0.0, 0.0, chain)
    for force in np.linspace(-3000, 3000, 101):
        count = adc_counts(force, 0.0, 0.0, chain)
        assert count == int(count) and 0 <= count <= 4095


def test_calibration_inverse(chain):
    """force_from_counts undoes counts_from_force."""
    for force in (-500.0, 0.0, 271.0, 1200.0):
        assert force_from_counts(counts_from_force(force, chain), chain) == pytest.approx(force)


def test_noise_is_seeded(chain):
    """The same seed gives the same noise; another seed, other noise; the level is the RMS."""
    a, b, c = (
        sensor_noise(20_000, 0.002, 7),
        sensor_noise(20_000, 0.002, 7),
        sensor_noise(20_000, 0.002, 8),
    )
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert np.std(a) == pytest.approx(0.002, rel=0.03)


def test_interference_tone(chain):
    """A tone adds tone_v·sin(2π·f·t) at the amplifier: a quarter period in, its full amplitude."""
    toned = chain._replace(tone_v=0.05, tone_hz=60.0)
    shift = adc_counts(0.0, 0.0, 1 / 240, toned) - adc_counts(0.0, 0.0, 0.0, toned)
    assert shift == pytest.approx(0.05 / chain.amplifier_limit_v * chain.adc_levels / 2, abs=1.0)


def test_encoder_component_rounds_to_its_step_and_counts_whole_steps():
    """A 15-bit encoder reads the nearest multiple of 2π/2^15, a whole number of counts."""
    import math

    from adaptleg.simulation.encoder import Encoder

    encoder = Encoder(15)
    step = 2 * math.pi / 2**15
    assert encoder.step_rad == step
    for q in (0.3, -1.2345, 3.4 * step, 3.6 * step):
        reading = encoder.read(q)
        assert abs(reading - q) <= step / 2 + 1e-15
        assert encoder.counts(reading) == pytest.approx(round(q / step), abs=1e-9)
