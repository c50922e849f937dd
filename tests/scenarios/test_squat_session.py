"""A session of squats: each trial is the single squat it says it is (its payload, its start),
a carried start is the previous trial's end, and a bad session is refused before anything runs."""

from __future__ import annotations

import numpy as np
import pytest

from adaptleg.errors import ConfigurationError
from adaptleg.scenarios import get_scenario

SHORT = {"duration_s": 3.0}


def _same_metrics(session, k: int, single) -> None:
    for key, metric in single.metrics.items():
        assert repr(session.metrics[f"trial_{k}.{key}"].value) == repr(metric.value), key


def test_a_carried_start_is_the_previous_trials_end():
    session = get_scenario("squat-session").run({**SHORT, "session.payloads_lb": [20.0, 45.0]})
    squat = get_scenario("squat")
    first = squat.run({**SHORT, "payload_lb": 20.0})
    _same_metrics(session, 1, first)
    second = squat.run({**SHORT, "payload_lb": 45.0,
                        "initial.theta": list(first.metrics["theta_final"].value)})  # fmt: skip
    _same_metrics(session, 2, second)
    errors = session.metrics["session.knee.max_abs_position_error_each"].value
    assert errors == [first.metrics["knee.max_abs_position_error"].value,
                      second.metrics["knee.max_abs_position_error"].value]  # fmt: skip


@pytest.mark.parametrize("protocol", ["cad", "payload"])
def test_without_carrying_each_trial_is_a_single_squat(protocol):
    session = get_scenario("squat-session").run(
        {**SHORT, "session.payloads_lb": [45.0, 20.0], "knee.theta0": protocol})
    for k, lb in enumerate((45.0, 20.0), start=1):
        single = get_scenario("squat").run({**SHORT, "payload_lb": lb, "knee.theta0": protocol})
        _same_metrics(session, k, single)


def test_the_trials_are_end_to_end_in_one_log():
    session = get_scenario("squat-session").run({**SHORT, "session.payloads_lb": [20.0, 70.0]})
    t = session.time_s
    assert np.all(np.diff(t) > 0) and t[-1] == pytest.approx(2 * 3.0 + 1e-3)
    trial, payload = session.signals["trial"], session.signals["payload_lb"]
    assert set(trial) == {1.0, 2.0} and np.all(payload[trial == 2.0] == 70.0)
    assert not session.metrics["run.diverged"].value


@pytest.mark.parametrize("settings, says", [
    ({"session.payloads_lb": [20.0, 90.0]}, "payload_lb = 90.0: allowed 0 to 80 lb"),
    ({"session.payloads_lb": []}, "session.payloads_lb = []"),
    ({"session.payloads_lb": [20.0] * 11}, "a list of 1 to 10 payloads"),
    ({"session.payloads_lb": [True]}, "session.payloads_lb"),
    ({"knee.theta0": "last"}, "allowed in a session: carried, cad, payload"),
])  # fmt: skip
def test_a_bad_session_is_refused_before_any_trial_runs(settings, says):
    with pytest.raises(ConfigurationError, match=says.replace("[", r"\[").replace("]", r"\]")):
        get_scenario("squat-session").check(settings)


def test_a_session_stops_at_the_trial_that_diverged_and_says_when():
    """80 lb with the drives folding back: the first trial's knee folds past its actuator's
    singular angle (8.0 s, the drive folded back at 7 s);
    the 20 lb trial after it is not run, and the session's divergence is the first trial's."""
    session = get_scenario("squat-session").run(
        {"duration_s": 9.0, "session.payloads_lb": [80.0, 20.0], "realism": "lab",
         "lab.effects": ["drive_foldback"]})  # fmt: skip
    assert session.metrics["run.diverged"].value
    assert 7.0 < session.metrics["run.diverged_at_s"].value < 9.0
    assert set(session.signals["trial"]) == {1.0} and "trial_2.run.diverged" not in session.metrics
