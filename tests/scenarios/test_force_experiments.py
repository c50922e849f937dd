"""The chapter-4 force experiments: figures to reach and the thesis's qualitative findings."""

import pytest

from adaptleg.errors import ConfigurationError
from adaptleg.scenarios import get_scenario
from adaptleg.scenarios.force_experiments import compare_force_controllers


@pytest.fixture(scope="module")
def comparison():
    return {(s, c): run for s, c, run in compare_force_controllers(duration_s=6.0)}


def test_stand_pi_sine_within_ten_percent():
    """stand-pi-sine (Fig. 4.7): RMS force error ≤ 10 % of the 212 N peak-to-peak."""
    metrics = get_scenario("stand-pi-sine").run().metrics
    assert metrics["force.rms_error_pct"].value <= 10.0
    assert not metrics["current.limit_hit"].value


def test_stand_pi_step_settles_at_the_new_force():
    """stand-pi-step (Fig. 4.6): the force settles 56.5 N (40 counts) lower."""
    run = get_scenario("stand-pi-step").run()
    final_error = run.signal("force_n")[-500:] - run.signal("desired_force_n")[-500:]
    assert abs(final_error.mean()) < 2.0


@pytest.mark.parametrize("controller", ["PI", "ADP-PI"])
def test_stand_tracks_better_than_the_moving_leg(comparison, controller):
    """The thesis's finding (4.4.2): PI and ADP-PI track better on the stand than on the leg."""
    stand = comparison[("stand", controller)].metrics["force.rms_error_pct"].value
    leg = comparison[("inverted leg", controller)].metrics["force.rms_error_pct"].value
    assert stand < leg


def test_inverted_leg_moves_the_knee():
    """On the inverted leg the force swings the hanging thigh (knee.angle_range reported)."""
    metrics = get_scenario("inverted-pi").run({"duration_s": 6.0}).metrics
    assert 1.0 < metrics["knee.angle_range"].value < 90.0


def test_current_limit_hit_is_reported():
    """A force the drive cannot reach: the limit is hit and the metric says so."""
    metrics = get_scenario("stand-pi-sine").run({"gains.kp": 5.0, "duration_s": 1.0}).metrics
    assert metrics["current.limit_hit"].value and metrics["current.max_abs"].value == 12.0


def test_unknown_switch_value():
    """A switch value outside its choices is one line naming them."""
    with pytest.raises(ConfigurationError, match="allowed: slow, fast"):
        get_scenario("stand-mrac").run({"trajectory": "medium"})


@pytest.mark.parametrize("name", ["stand-pi-sine", "inverted-adppi"])
def test_a_run_shorter_than_the_metrics_window_is_refused(name):
    """duration_s ≤ metrics_start_s would leave no samples to measure: one line, before running."""
    with pytest.raises(ConfigurationError, match="allowed: 0 <= metrics_start_s < duration_s"):
        get_scenario(name).run({"duration_s": 0.05})


def test_a_short_run_from_the_cli_exits_2_and_writes_nothing(tmp_path, capsys):
    """The CLI says it in one line, exits 2 and leaves no run directory behind."""
    from adaptleg.cli import main

    out = tmp_path / "run"
    assert main(["run", "stand-mrac", "--set", "duration_s=0.2", "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "metrics_start_s" in lines[0]
    assert not out.exists()
