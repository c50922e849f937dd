"""The hybrid loop of Fig. 5.9: mixing, the measured-angle ankle law, payloads, the start."""

import numpy as np
import pytest

from adaptleg.errors import ConfigurationError
from adaptleg.models.squat_kinematics import fit_squat_line
from adaptleg.scenarios import get_scenario
from adaptleg.simulation.sensors import encoder_reading


@pytest.fixture(scope="module")
def held_still():
    """The leg asked to stay where it starts, with θ = θ* (20 lb) and no adaptation."""
    return get_scenario("knee-regulation").run(
        {"duration_s": 2.0, "initial.q2_deg": -4.0, "knee.adaptation_gain_per_deg": [0.0, 0.0, 0.0]}
    )


def test_starts_in_static_equilibrium(held_still):
    """The initial actuator forces and integrators hold the leg: < 0.02° in the first 0.2 s."""
    early = held_still.time_s <= 0.2
    for joint in ("knee", "ankle"):
        q = np.degrees(held_still.signal(f"q_{joint}_rad"))[early]
        assert np.max(np.abs(q - q[0])) < 0.02, joint


def test_ankle_mixing_holds_pitch_and_roll(held_still):
    """(5.37) with the ankle PID keeps pitch at 0 and the (unstable) roll at 0."""
    assert np.max(np.abs(np.degrees(held_still.signal("q_ankle_rad")))) < 0.1
    assert np.max(np.abs(np.degrees(held_still.signal("q_roll_rad")))) < 0.01


def test_equal_ankle_currents_without_roll_error(held_still):
    """With no roll error the two ankle actuators get nearly the same current (pitch only)."""
    i1, i2 = held_still.signal("current_ankle_1_a"), held_still.signal("current_ankle_2_a")
    assert np.max(np.abs(i1 - i2)) < 0.05 * max(1.0, np.max(np.abs(i1)))


def test_squat_ankle_law_uses_the_measured_knee_angle():
    """(5.47): q_1,d = slope·q2 as the encoder reads it, with the fitted slope (−0.4892)."""
    run = get_scenario("squat").run({"duration_s": 1.0})
    slope = fit_squat_line(0.4354, 0.418).slope
    measured = np.array([encoder_reading(q, 15) for q in run.signal("q_knee_rad")])
    np.testing.assert_allclose(run.signal("qd_ankle_rad"), slope * measured, atol=1e-12)
    np.testing.assert_array_equal(run.signal("qm_knee_rad"), measured)


@pytest.mark.parametrize("payload_lb", [0.0, 45.0, 80.0])
def test_payload_changes_the_holding_force(payload_lb):
    """A heavier payload needs a larger knee force to hold the same pose (0 to 80 lb allowed)."""
    run = get_scenario("knee-regulation").run({"duration_s": 0.05, "payload_lb": payload_lb})
    light = get_scenario("knee-regulation").run({"duration_s": 0.05, "payload_lb": 0.0})
    if payload_lb > 0:
        assert abs(run.signal("force_knee_n")[0]) > abs(light.signal("force_knee_n")[0])


@pytest.mark.parametrize("payload_lb", [-1.0, 81.0])
def test_payload_out_of_range(payload_lb):
    """Payloads outside 0 to 80 lb are refused in one line."""
    with pytest.raises(ConfigurationError, match="0 to 80 lb"):
        get_scenario("squat").run({"payload_lb": payload_lb, "duration_s": 0.1})


def test_knee_rate_must_divide_the_force_loop():
    """The 100 Hz knee loop must be a whole number of 1 kHz force-loop periods."""
    with pytest.raises(ConfigurationError, match="knee_rate_hz"):
        get_scenario("knee-regulation").run({"knee_rate_hz": 300.0, "duration_s": 0.1})


def test_leaving_the_joint_range_is_reported(held_still):
    """A leg that stays put stays inside its joint range, and the metric says so."""
    assert held_still.metrics["leg.left_joint_range"].value is False


@pytest.mark.parametrize("payload_lb", [20.0, 45.0, 70.0])
def test_squat_within_two_degrees_for_every_payload(payload_lb):
    """5.4.3's figure: the same gains and θ(0) keep |e| ≤ 2° at 20, 45 and 70 lb, within 12 A."""
    metrics = get_scenario("squat").run({"payload_lb": payload_lb}).metrics
    assert metrics["knee.max_abs_position_error"].value <= 2.0
    assert not metrics["current.limit_hit"].value
    assert not metrics["leg.left_joint_range"].value
    assert metrics["ankle.max_abs_position_error"].value < 0.5


def test_squat_learns_the_payload():
    """θ2 moves from the 20 lb value toward the heavier payload's −F_g·l_cm2y (5.20)."""
    theta2_0 = get_scenario("squat").defaults["initial.theta"][1]
    final = get_scenario("squat").run({"payload_lb": 70.0}).metrics["theta_final"].value
    assert final[1] < theta2_0 - 20.0


def test_regulation_steady_state_error():
    """Figs 5.11–5.12: at −4° from −1.8° the steady-state error is ≤ 0.3° (thesis ≈ 0.2°)."""
    metrics = get_scenario("knee-regulation").run().metrics
    assert metrics["knee.steady_state_error"].value <= 0.3


def test_every_push_yields_and_recovers_before_the_next():
    """Figs 5.15–5.18: each push bends the knee, which is back within 0.5° before the next."""
    run = get_scenario("knee-regulation-push").run()
    starts = run.config["pushes.starts_s"]
    gap = min(b - a for a, b in zip(starts, starts[1:])) - run.config["pushes.duration_s"]
    assert run.metrics["knee.peak_push_deflection"].value > 1.0
    assert run.metrics["knee.push_recovery_time"].value < gap
    each = run.metrics["knee.peak_push_deflection_each"].value
    assert len(each) == len(starts) and min(each) > 1.0


def test_a_folding_knee_is_reported():
    """No gravity compensation and almost no stiffness: the knee folds and the metric says so."""
    metrics = (
        get_scenario("knee-regulation")
        .run(
            {
                "duration_s": 3.0,
                "payload_lb": 80.0,
                "initial.theta": [0.0, 0.0, 1.69],
                "knee.adaptation_gain_per_deg": [0.0, 0.0, 0.0],
                "knee.stiffness_n_m_per_deg": 0.01,
            }
        )
        .metrics
    )
    assert metrics["leg.left_joint_range"].value is True


@pytest.mark.slow
def test_the_all_degree_theta3_reading_pumps_theta3_and_ours_does_not():
    """docs/design.md E11's measurement: with q̇_rv in deg/s² for θ3 the pushes drive θ3 (an
    inertia, ≈ 1.7 kg·m²) past 1000 kg·m² and the knee off by > 4°; a bound on ‖θ‖ (the law's
    projection, θ_max = 60) still lets θ3 reach 30×; with rad/s² θ3 stays within 20 %."""
    scenario = get_scenario("knee-regulation-push")
    ours = scenario.run(["knee.theta3_reading=rad"])
    all_degree = scenario.run(["knee.theta3_reading=deg"])
    bounded = scenario.run(["knee.theta3_reading=deg", "knee.theta_max=60"])
    theta3_0 = ours.signal("theta_3")[0]
    assert np.max(np.abs(ours.signal("theta_3") - theta3_0)) < 0.2 * theta3_0
    assert np.max(all_degree.signal("theta_3")) > 1000.0
    assert np.max(bounded.signal("theta_3")) > 30 * theta3_0
    error = "knee.max_abs_position_error"
    assert all_degree.metrics[error].value > 4.0 > 2.0 > ours.metrics[error].value
