"""The drive currents against the drive's ratings, on currents whose answer is known by hand: the
continuous current without a time limit, more only for the drive's peak time."""

from __future__ import annotations

import numpy as np
import pytest

from adaptleg.analysis.current_metrics import current_rating_metrics
from adaptleg.simulation.actuator_parameters import load_actuator_description

MOTOR = load_actuator_description().motor  # 12 A peak, 6 A continuous, 2 s peak time
DT = 1e-3
T = np.arange(0.0, 20.0, DT)


def _metrics(currents):
    metrics = current_rating_metrics(T, np.asarray(currents), MOTOR, np.zeros(T.size))
    return (metrics["current.longest_above_continuous_s"].value,
            metrics["current.continuous_exceeded"].value)  # fmt: skip


def test_the_datasheets_ratings_are_read():
    assert (MOTOR.peak_current_a, MOTOR.continuous_current_a, MOTOR.peak_time_s) == (12, 6, 2)


def test_a_stretch_within_the_peak_time_is_within_the_rating():
    """1.5 s at 10 A in a light run: above the continuous current for 1.5 s, a heat of
    (100 − 36)·1.5 = 96 A²·s against the (144 − 36)·2 = 216 the rating allows: within."""
    current = np.where((T >= 5.0) & (T < 6.5), 10.0, 1.0)
    longest, exceeded = _metrics(current)
    assert longest == pytest.approx(1.5, abs=DT) and not exceeded


def test_a_long_stretch_above_the_rating_is_caught_where_the_whole_runs_rms_hides_it():
    """3.5 s at 10 A in a 20 s run at 1 A: the whole run's RMS is 4.2 A (under 6 A), the
    stretch's heat 64·3.5 = 224 A²·s, past the 216 allowed — the drive would have folded back."""
    current = np.where((T >= 5.0) & (T < 8.5), -10.0, 1.0)  # either sign: the heat is i²
    assert np.sqrt(np.mean(current**2)) < MOTOR.continuous_current_a
    longest, exceeded = _metrics(current)
    assert longest == pytest.approx(3.5, abs=DT) and exceeded


def test_heat_carries_over_from_pulse_to_pulse():
    """11 A pulses, 0.1 s in every 0.5 s: each adds 85·0.1 = 8.5 A²·s, the pause takes
    36·0.4 = 14.4 away: within. 0.3 s in every 0.5 s: +25.5, −7.2, the heat grows past 216
    within 6 s, though no pulse is longer than 0.3 s."""
    for on_s, beyond in ((0.1, False), (0.3, True)):
        current = np.where(np.mod(T, 0.5) < on_s, 11.0, 0.0)
        longest, exceeded = _metrics(current)
        assert longest == pytest.approx(on_s, abs=DT) and exceeded == beyond


def test_every_drive_is_held_to_its_rating():
    light = np.ones_like(T)
    heavy = np.where((T >= 5.0) & (T < 8.5), 10.0, 1.0)
    longest, exceeded = _metrics(np.column_stack([light, heavy, light]))
    assert longest == pytest.approx(3.5, abs=DT) and exceeded
    assert _metrics(np.column_stack([light, light])) == (0.0, False)


def test_at_the_peak_current_for_the_peak_time_the_rating_is_met_and_no_more():
    for seconds, beyond in ((1.9, False), (2.1, True)):
        current = np.where(seconds > T, 12.0, 6.0)  # then the continuous current: no cooling
        assert _metrics(current) == (pytest.approx(seconds, abs=DT), beyond)


def test_the_largest_stretch_is_the_drives_own_i2t_counter():
    """Against the drive's counter written out as it runs (A ← max(0, A + (i² − I_c²)·dt), the
    drive folds back when A reaches the rating's heat) on random currents near the threshold."""
    rng = np.random.default_rng(3)
    allowed = (MOTOR.peak_current_a**2 - MOTOR.continuous_current_a**2) * MOTOR.peak_time_s
    outcomes = set()
    for _ in range(40):
        current = rng.normal(0.0, 1.0, T.size).cumsum() * 0.05 + rng.uniform(4.0, 8.0)
        counter = peak = 0.0
        for i in current:
            counter = max(0.0, counter + (i * i - MOTOR.continuous_current_a**2) * DT)
            peak = max(peak, counter)
        expected = peak > allowed
        assert _metrics(current)[1] == expected
        outcomes.add(expected)
    assert outcomes == {True, False}  # both answers were tried
