"""The drive's peak time as its I²t protection enforces it (a lab effect, docs/design.md D22):
the limit folds back to the continuous current once the heat of the peak held for the peak time
is used up, and comes back as the heat drains; off, nothing changes, to the bit."""

from __future__ import annotations

import numpy as np
import pytest

from adaptleg.scenarios import get_scenario
from adaptleg.simulation.actuator_parameters import load_actuator_description
from adaptleg.simulation.linear_actuator import Drives

MOTOR = load_actuator_description().motor  # 12 A peak, 6 A continuous, 2 s, command_sign −1
DT = 1e-3


def _drive(motor, commands_a):
    drives = Drives((motor,), DT)
    out = [(drives.currents((c,))[0], drives.folded_back) for c in commands_a]
    return np.array([c for c, _ in out]), np.array([f for _, f in out])


def test_the_peak_lasts_the_peak_time_then_the_limit_folds_back_until_the_heat_drains():
    folding = MOTOR._replace(foldback=True)
    demand = np.r_[np.full(3000, -20.0), np.zeros(100), np.full(100, -20.0)]  # → +20 A asked
    current, folded = _drive(folding, demand)
    first = int(np.argmax(folded))
    # (144 − 36) A² × 2 s = 216 A²·s, at 0.108 A²·s a sample: the 2000th (rounding: ±1)
    assert abs(first - 2000) <= 1
    assert np.all(current[:first] == 12.0) and np.all(current[first:3000] == 6.0)
    # at 6 A the heat holds; at 0 A it drains 0.036 A²·s a sample: the peak is back at once
    assert np.all(current[3000:3100] == 0.0) and current[3100] == 12.0
    # from 100 samples' drain under the rating's heat (3.6 A²·s), 12 A folds it again in 34
    again = 3100 + int(np.argmax(folded[3100:]))
    assert abs(again - 3134) <= 1 and np.all(current[3100:again] == 12.0)
    assert np.all(current[again:] == 6.0)


def test_a_drive_that_does_not_fold_back_holds_its_peak():
    current, folded = _drive(MOTOR, np.full(5000, -20.0))
    assert np.all(current == 12.0) and not folded.any()


def test_fold_back_changes_nothing_until_it_folds():
    """The 20 lb squat never uses up its drives' peak time: with fold-back on it is the ideal
    run to the bit."""
    squat = get_scenario("squat")
    ideal = squat.run({"duration_s": 4.0})
    folding = squat.run({"duration_s": 4.0, "realism": "lab", "lab.effects": ["drive_foldback"]})
    for name, values in ideal.signals.items():
        np.testing.assert_array_equal(values, folding.signals[name], err_msg=name)
    assert folding.metrics["current.foldback_time_s"].value == 0.0


@pytest.mark.slow
def test_an_80_lb_squat_folds_its_knee_drive_back_alike_in_both_engines():
    """At 80 lb the knee's drive stays above 6 A long enough to fold back (at 7 s): the fused
    loop and the composed one fold at the same sample and agree to the bit; while folded no
    current passes 6 A, and the leg, short of torque, sinks."""
    squat = get_scenario("squat")
    settings = {"payload_lb": 80.0, "duration_s": 8.0, "realism": "lab",
                "lab.effects": ["drive_foldback"]}  # fmt: skip
    fused, composed = squat.run(settings), squat.run({**settings, "engine": "composed"})
    for name, values in fused.signals.items():
        np.testing.assert_array_equal(values, composed.signals[name], err_msg=name)
    folded = fused.signals["current_folded_back"] > 0
    folded_s = np.count_nonzero(folded) * DT
    assert fused.metrics["current.foldback_time_s"].value == pytest.approx(folded_s)
    assert np.count_nonzero(folded) > 100
    assert np.all(np.abs(fused.signals["current_knee_a"][folded]) <= 6.0)
    ideal = squat.run({"payload_lb": 80.0, "duration_s": 8.0})
    assert np.max(np.abs(ideal.signals["current_knee_a"][folded])) > 6.0  # what it took
    sag = fused.signals["q_knee_rad"][-1] - ideal.signals["q_knee_rad"][-1]
    assert abs(sag) > np.radians(1.0)
