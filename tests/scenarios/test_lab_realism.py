"""The lab realism profile: its effects' kernels, its configuration errors, and what it shows."""

import math
from pathlib import Path

import numpy as np
import pytest

from adaptleg.cli import main
from adaptleg.errors import ConfigurationError, ParameterFileError
from adaptleg.scenarios import get_scenario
from adaptleg.scenarios.force_experiments import build_force_rig
from adaptleg.scenarios.lab_realism import LAB_EFFECTS, load_lab_profile
from adaptleg.simulation.actuator_parameters import load_actuator_description
from adaptleg.simulation.force_rig import rig_derivative
from adaptleg.simulation.linear_actuator import (
    compliance_force,
    compliance_force_with_play,
    drive_current,
    joint_friction_torque,
)
from adaptleg.simulation.sensors import adc_counts

PROFILE = Path(__file__).parents[2] / "src/adaptleg/data/lab_realism.toml"


# --- the effects' kernels ---------------------------------------------------------------------


def test_play_carries_no_force_inside_it_and_the_shifted_spring_outside():
    transmission = load_actuator_description().transmission
    play = 1e-4
    for stretch in np.linspace(-0.49e-4, 0.49e-4, 7):
        assert compliance_force_with_play(stretch, 0.3, transmission, play) == 0.0
    for stretch, rate in ((2e-4, 0.01), (-3e-4, -0.02)):
        shifted = stretch - math.copysign(play / 2, stretch)
        assert compliance_force_with_play(stretch, rate, transmission, play) == pytest.approx(
            compliance_force(shifted, rate, transmission), rel=1e-15)  # fmt: skip
        # without play it is the compliance itself, to the bit
        assert compliance_force_with_play(stretch, rate, transmission, 0.0) == compliance_force(
            stretch, rate, transmission)  # fmt: skip


def test_the_pwm_resolution_rounds_the_current_to_its_steps():
    motor = load_actuator_description().motor._replace(command_sign=1.0)
    step = 0.024
    stepped = motor._replace(command_step_a=step)
    for command in np.linspace(-11.9, 11.9, 101):
        current, limited = drive_current(command, stepped, 0.0)
        assert not limited
        assert abs(current / step - round(current / step)) < 1e-9  # a whole number of steps
        assert abs(current - command) <= step / 2 + 1e-12
        assert drive_current(command, motor, 0.0) == (command, False)  # no step: unchanged


def test_the_pwm_pickup_sampled_at_1_khz_is_its_alias():
    """A 20 008 Hz tone read at 1 kHz is an 8 Hz tone: why an unfiltered ADC sees the drives."""
    chain = load_actuator_description().load_cell._replace(noise_v_rms=0.0)
    picked = chain._replace(pickup_v=0.5, pickup_hz=20_008.0)
    aliased = chain._replace(tone_v=0.5, tone_hz=8.0)
    for k in range(0, 1000, 37):
        t = k * 1e-3
        assert adc_counts(100.0, 0.0, t, picked) == adc_counts(100.0, 0.0, t, aliased)


def test_joint_friction_opposes_motion_and_saturates_at_its_coulomb_torque():
    assert joint_friction_torque(0.0, 2.0, 1e-3) == 0.0
    assert joint_friction_torque(1.0, 2.0, 1e-3) == pytest.approx(2.0, rel=1e-6)
    assert joint_friction_torque(-1.0, 2.0, 1e-3) == pytest.approx(-2.0, rel=1e-6)


def test_the_clamp_passes_the_knee_torque_to_the_shin_and_keeps_angular_momentum():
    """Without gravity and with the clamp's spring at rest, the actuator's torque is internal:
    J·(q̈ + φ̈) + J_c·φ̈ = 0 (the thigh's absolute and the shin's accelerations), for any state."""
    config = {**get_scenario("inverted-pi").defaults, "realism": "lab",
              "lab.effects": ["clamp_compliance"]}  # fmt: skip
    _, rig, q0 = build_force_rig(config, inverted=True, command_sign=-1.0)
    rig = rig._replace(gravity_m_per_s2=0.0)
    assert rig.clamp_stiffness_n_m_per_rad > 0.0
    rng = np.random.default_rng(5)
    for _ in range(20):
        x = np.array([rng.normal(0, 1e-4), rng.normal(0, 1e-2), q0 + rng.normal(0, 0.3),
                      rng.normal(0, 1.0), 0.0, 0.0, 0.0])  # fmt: skip
        dx = rig_derivative(rig, x, (rng.normal(0, 3.0),), 0.0)
        ddq, ddphi = dx[3], dx[6]
        momentum_rate = rig.thigh.inertia_kg_m2 * (ddq + ddphi) + rig.clamp_inertia_kg_m2 * ddphi
        assert abs(momentum_rate) < 1e-12 * (1.0 + abs(rig.thigh.inertia_kg_m2 * ddq))
        assert ddphi != 0.0 or x[3] == 0.0  # the shin does feel the knee


# --- configuration ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "settings", "words"),
    [
        ("stand-pi-step", {"realism": "real"}, "allowed: ideal, lab"),
        ("stand-pi-step", {"lab.effects": ["load_cell_noise"]}, "with realism = 'ideal'"),
        ("stand-pi-step", {"realism": "lab", "lab.effects": ["knee_backlash"]}, "no place"),
        ("squat", {"realism": "lab", "lab.effects": ["clamp_compliance"]}, "no place"),
        ("squat", {"realism": "lab", "lab.effects": ["gremlins"]}, "a list of"),
        ("knee-sim", {"realism": "lab"}, "allowed: 'ideal'"),
        ("sagittal-tracking", {"realism": "lab"}, "allowed: 'ideal'"),
    ],
)
def test_a_wrong_realism_is_one_clear_error(name, settings, words):
    with pytest.raises(ConfigurationError, match=words):
        get_scenario(name).check(settings)


def test_a_broken_profile_file_names_the_field(tmp_path):
    broken = tmp_path / "broken.toml"
    broken.write_text(PROFILE.read_text("utf-8").replace("play_mm = ", "play_um = "), "utf-8")
    with pytest.raises(ParameterFileError, match="knee_backlash"):
        get_scenario("squat").check({"realism": "lab", "lab.profile_file": str(broken)})


def test_the_built_in_profile_has_every_effect():
    assert set(load_lab_profile()) == set(LAB_EFFECTS)


def test_the_cli_refuses_a_wrong_realism_with_one_line(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(["run", "squat", "--set", "realism=noisy", "--out", str(out), "--no-plots"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "realism" in err[0]
    assert not out.exists()


# --- what the lab shows (issue 18, item 2) -----------------------------------------------------


def _metric(name: str, settings: dict, key: str) -> float:
    return float(get_scenario(name).run(settings).metrics[key].value)


def test_lab_mrac_rings_on_the_stand_where_adppi_does_not():
    """Figs 4.8-4.10: MRAC oscillates on the stand, ADP-PI tracks well; ideal MRAC does not."""
    lab = {"realism": "lab"}
    mrac = _metric("stand-mrac", lab, "force.oscillation")
    assert mrac > 5.0 * _metric("stand-adppi", lab, "force.oscillation")
    assert mrac > 5.0 * _metric("stand-mrac", {}, "force.oscillation")
    # the printed mounts' lighter damping is what does it
    alone = {"realism": "lab", "lab.effects": ["mount_damping"]}
    assert _metric("stand-mrac", alone, "force.oscillation") > 0.8 * mrac


def test_the_knee_joints_friction_holds_regulation_off_its_target():
    """The knee's friction alone leaves more error at rest than the ideal bench (which the
    adaptation's gravity term otherwise removes); at the profile's reasoned 0.4 N·m it stays far
    below Fig. 5.12's ≈ 0.2° (docs/experiments.md says so: not reproduced)."""
    friction = {"realism": "lab", "lab.effects": ["knee_friction"]}
    error = _metric("knee-regulation", friction, "knee.steady_state_error")
    ideal = _metric("knee-regulation", {}, "knee.steady_state_error")
    assert ideal < error < 0.1


def test_knee_backlash_drives_the_inverted_adppi_gain_to_its_bound_within_seconds():
    """Fig. 4.18: K̂1 reaches its bound ≈ 1.5 s into the inverted ADP-PI run (ideal: 11 % of it)."""
    run = get_scenario("inverted-adppi").run({"realism": "lab", "lab.effects": ["knee_backlash"]})
    assert run.metrics["adppi.k_hat_1_bound_time_s"].value <= 3.0
    ideal = get_scenario("inverted-adppi").run({})
    assert ideal.metrics["adppi.k_hat_1_peak_of_bound"].value < 0.2


@pytest.mark.slow
def test_lab_squats_stay_within_two_degrees_and_vibrate_more():
    """5.4.4: within ±2° at 20, 45 and 70 lb; the velocity vibrates more than the ideal's."""
    for payload in (20.0, 45.0, 70.0):
        run = get_scenario("squat").run({"realism": "lab", "payload_lb": payload})
        assert run.metrics["knee.max_abs_position_error"].value <= 2.0
        assert not run.metrics["run.diverged"].value
    lab = _metric("squat", {"realism": "lab"}, "knee.velocity_oscillation")
    assert lab > 1.2 * _metric("squat", {}, "knee.velocity_oscillation")


@pytest.mark.slow
def test_mount_damping_makes_the_70_lb_oscillation_visible_and_not_the_20_lb_one():
    """5.4.4: "not significantly visible in the position tracking up until a 70 lbs payload"."""
    alone = {"realism": "lab", "lab.effects": ["mount_damping"]}
    key = "knee.position_oscillation_visible"
    assert get_scenario("squat").run({**alone, "payload_lb": 70.0}).metrics[key].value
    assert not get_scenario("squat").run({**alone, "payload_lb": 20.0}).metrics[key].value


def test_the_hybrid_legs_drives_lag_their_commands_and_start_holding_the_leg():
    """With the lab's current-loop bandwidth each drive's current is a state, di/dt = (i_cmd −
    i)·2π·f; at x(0) with the holding commands the leg starts at rest (no acceleration)."""
    from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config
    from adaptleg.simulation.hybrid_plant import hybrid_derivative

    config = get_scenario("squat").check({"realism": "lab", "lab.effects": ["drive_bandwidth"]})
    setup = hybrid_setup_from_config(config)
    bandwidth = setup.plant.knee_motor.current_bandwidth_hz
    assert bandwidth > 0.0
    holding = tuple(setup.x0[12:15])
    at_rest = hybrid_derivative(setup.plant, setup.x0, holding, 0.0)
    assert max(abs(v) for v in at_rest) < 1e-9
    x = setup.x0.copy()
    x[12] += 0.5  # the knee's current 0.5 A above its command
    rates = hybrid_derivative(setup.plant, x, holding, 0.0)
    assert rates[12] == pytest.approx(-0.5 * 2.0 * math.pi * bandwidth)
    assert rates[13] == rates[14] == 0.0


def test_the_payload_protocol_starts_the_knee_law_from_the_trials_own_theta_star():
    """``knee.theta0 = "payload"``: θ(0) is θ* (5.19)–(5.21) of the CAD thigh with the run's
    payload, written out here from the thigh's numbers; ``cad`` is the configuration's
    ``initial.theta`` whatever the payload."""
    from adaptleg.models.parameter_file import load_leg_description
    from adaptleg.models.payload import KG_PER_LB
    from adaptleg.models.sagittal_leg import SagittalLeg
    from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config

    squat = get_scenario("squat")
    for lb in (20.0, 70.0):
        thigh = SagittalLeg(load_leg_description(), lb * KG_PER_LB).parameters.thigh
        g = 9.81
        weight = thigh.mass_kg * g
        about_knee = thigh.inertia_kg_m2 + thigh.mass_kg * (thigh.com_x_m**2 + thigh.com_y_m**2)
        expected = [weight * thigh.com_x_m, -weight * thigh.com_y_m, about_knee]
        setup = hybrid_setup_from_config(squat.check({"payload_lb": lb, "knee.theta0": "payload"}))
        np.testing.assert_allclose(setup.states.knee.theta, expected, rtol=1e-12)
        cad = hybrid_setup_from_config(squat.check({"payload_lb": lb}))
        np.testing.assert_array_equal(cad.states.knee.theta, [-0.77, -40.35, 1.69])
