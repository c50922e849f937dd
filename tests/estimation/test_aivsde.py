"""AIVSDE (5.38)-(5.40) against the backward difference (docs/design.md E6)."""

import math

import numpy as np
import pytest

from adaptleg.estimation.aivsde import aivsde_initial_state, aivsde_step, make_aivsde_params
from adaptleg.estimation.filters import (
    BackwardDifferenceParams,
    backward_difference_step,
    filter_initial_state,
)

DT = 1e-3  # the 1 kHz loop
COUNTS_PER_RAD = 2**15 / (2 * math.pi)  # 15-bit absolute encoder (2.2.1)

NO_GAINS = BackwardDifferenceParams()

def _estimate(signal):
    params = make_aivsde_params()  # the values of 5.4.2
    state, bd_state = aivsde_initial_state(signal[0], k_r0=0.1), filter_initial_state()
    out, bd = np.empty_like(signal), np.empty_like(signal)
    for k, r in enumerate(signal):
        out[k], state = aivsde_step(params, state, r, DT, state)
        bd[k], bd_state = backward_difference_step(NO_GAINS, bd_state, r, DT, bd_state)
    return out, bd


@pytest.mark.parametrize(
    ("amplitude_deg", "omega"), [(20.0, 0.5), (25.0, 2 * math.pi / 10)]
)  # the knee simulation (5.3) and a 10 s squat
def test_ten_times_less_noisy_than_backward_difference(amplitude_deg, omega):
    """On a quantized sine in encoder counts, the AIVSDE's RMS error is ≥ 10× lower."""
    t = np.arange(0.0, 20.0, DT)
    angle = math.radians(amplitude_deg) * np.sin(omega * t)
    counts = np.round(angle * COUNTS_PER_RAD)  # the encoder's reading
    truth = math.radians(amplitude_deg) * omega * np.cos(omega * t) * COUNTS_PER_RAD
    estimate, backward = _estimate(counts)
    settled = t > 5.0
    rms = np.sqrt(np.mean((estimate[settled] - truth[settled]) ** 2))
    rms_backward = np.sqrt(np.mean((backward[settled] - truth[settled]) ** 2))
    assert rms_backward >= 10 * rms


def test_tracks_derivative_of_a_smooth_signal():
    """Without quantization the estimate converges to ṙ with only a small lag."""
    t = np.arange(0.0, 10.0, DT)
    signal = 100.0 * np.sin(t)
    estimate, _ = _estimate(signal)
    settled = t > 3.0
    assert np.max(np.abs(estimate[settled] - 100.0 * np.cos(t[settled]))) < 0.02 * 100.0


def test_non_finite_input_holds():
    """A NaN sample: estimate held, state untouched, fault counted."""
    params = make_aivsde_params()
    start = aivsde_initial_state(0.0)
    x1, state = aivsde_step(params, start, 1.0, DT, start)
    held, state2 = aivsde_step(params, state, math.nan, DT, state)
    assert held == x1 and state2.x0 == state.x0 and state2.fault_count == 1
