"""Identifying the knee of chapter 5's rigs from a log: the regressor is the sagittal dynamics'
knee row; exact samples give θ back to 1e-6; a 70 lb squat of a leg whose thigh was printed
30 % off identifies that thigh, not the CAD; with the lab's sensors the truth lies within ±3σ;
``knee.theta0_file`` starts a run there; the command's table and its one-line errors."""

import math

import numpy as np
import pytest

from adaptleg.cli import main
from adaptleg.control.knee_variants import knee_theta_star
from adaptleg.errors import AdaptLegError
from adaptleg.identification.knee_identification import (
    identify_knee_log,
    knee_prediction_rms,
    knee_rows,
    read_knee_log,
)
from adaptleg.identification.least_squares import Motion, filtered_motion, fit_base_parameters
from adaptleg.models.actuator_geometry import moment_arm
from adaptleg.models.identified_file import read_full_parameters, read_knee_theta
from adaptleg.models.knee_model import knee_model_of_thigh
from adaptleg.models.sagittal_dynamics import coriolis_matrix, gravity_vector, mass_matrix
from adaptleg.models.sagittal_leg import SagittalLeg
from adaptleg.scenarios import get_scenario
from adaptleg.simulation.sensors import encoder_reading

PAYLOAD_KG = 70 * 0.45359237
# The thigh printed 30 % off its CAD, at the corners of the URDF legs' ±30 % (robustness.md):
# heavier, and with less inertia about its centre of mass.
PRINTED = {"plant.thigh_mass_scale": 1.3, "plant.thigh_inertia_scale": 0.7}
SQUAT = {**PRINTED, "payload_lb": 70.0, "duration_s": 30.0}
ENCODER_BITS = 15  # the Gurley A19's
LOAD_CELL_NOISE_N = 1.4  # the lab profile's 5 mV RMS (1 count), in newtons


def _knee_row_of_dynamics(p, q, dq, ddq) -> float:
    """The knee's entry of D(q)·q̈ + C(q, q̇)·q̇ + G(q), (3.9)."""
    return float((mass_matrix(q, p) @ ddq + coriolis_matrix(q, dq, p) @ dq
                  + gravity_vector(q, p))[1])  # fmt: skip


def test_the_regressor_is_the_sagittal_dynamics_knee_row():
    """For thighs of any mass, centre of mass and inertia, and any state: the knee row's
    regressor times (θ*, b, f_c, F_0) is the knee's torque of the sagittal dynamics (3.9),
    plus the friction, plus the load cell's offset through the moment arm (3.8)."""
    rng = np.random.default_rng(2)
    nominal = SagittalLeg.thor(PAYLOAD_KG).parameters
    for _ in range(20):
        thigh = nominal.thigh._replace(
            mass_kg=nominal.thigh.mass_kg * rng.uniform(0.5, 1.5),
            com_x_m=rng.uniform(-0.05, 0.05), com_y_m=rng.uniform(0.1, 0.5),
            inertia_kg_m2=nominal.thigh.inertia_kg_m2 * rng.uniform(0.5, 1.5))  # fmt: skip
        p = nominal._replace(thigh=thigh)
        q, dq, ddq = rng.uniform(-1, 1, 2), rng.uniform(-3, 3, 2), rng.uniform(-10, 10, 2)
        friction, offset = rng.uniform(0, 2, 2), rng.uniform(-2, 2)
        motion = Motion(np.zeros(1), q[None], dq[None], ddq[None], np.zeros((1, 1)), 1.0, 1)
        row = knee_rows(motion, p.shin.length_m, p.gravity_m_per_s2, p.knee_actuator)[0]
        theta = knee_theta_star(knee_model_of_thigh(thigh), p.gravity_m_per_s2)
        expected = (_knee_row_of_dynamics(p, q, dq, ddq)
                    + friction[0] * dq[1] + friction[1] * math.copysign(1.0, dq[1])
                    + moment_arm(q[1], p.knee_actuator) * offset)  # fmt: skip
        values = np.concatenate([theta, friction, [offset]])
        assert row @ values == pytest.approx(expected, rel=1e-12, abs=1e-9)


def test_exact_samples_of_a_moving_shin_give_theta_back_to_1e_6():
    """Both joints moving (two sines of unrelated frequencies) and torques from the inverse
    dynamics with viscous friction and a load-cell offset: filtered, differentiated and
    fitted, θ, the friction and the offset come back to 1e-6 of the vector's size. (Coulomb
    friction is 0 here, as in the URDF legs' test: its step, filtered, is not the step of the
    filtered velocity.)"""
    p = SagittalLeg.thor(PAYLOAD_KG).parameters
    time = np.arange(0.0, 20.0, 1e-3)
    q = np.column_stack([0.3 * np.sin(0.9 * time), -0.5 + 0.6 * np.sin(2.3 * time + 0.4)])
    dq = np.column_stack([0.27 * np.cos(0.9 * time), 1.38 * np.cos(2.3 * time + 0.4)])
    ddq = np.column_stack([-0.243 * np.sin(0.9 * time), -3.174 * np.sin(2.3 * time + 0.4)])
    friction, offset = np.array([0.4, 0.0]), -0.7
    truth = np.concatenate([knee_theta_star(knee_model_of_thigh(p.thigh), p.gravity_m_per_s2),
                            friction, [offset]])  # fmt: skip
    torque = np.array([_knee_row_of_dynamics(p, *s) + friction[0] * s[1][1]
                       + moment_arm(s[0][1], p.knee_actuator) * offset
                       for s in zip(q, dq, ddq, strict=True)])  # fmt: skip
    motion = filtered_motion(time, q, torque[:, None], 4.0)
    fit = fit_base_parameters(knee_rows(motion, p.shin.length_m, p.gravity_m_per_s2,
                                        p.knee_actuator), motion.torque, "ols")  # fmt: skip
    assert np.max(np.abs(fit.values - truth)) < 1e-6 * np.linalg.norm(truth)


@pytest.fixture(scope="module")
def printed_squat(tmp_path_factory):
    """The 70 lb squat (adaptive, from the configured θ(0)) on the printed thigh, 30 s."""
    root = tmp_path_factory.mktemp("knee")
    return get_scenario("squat").run(SQUAT).save(root / "run", plots=False)


def test_a_squat_of_a_printed_thigh_identifies_that_thigh(printed_squat):
    """The closed loop, noise-free: θ within 1e-4 of the printed thigh's (with the payload)
    where the CAD's is 5e-3 away (the payload, known, dominates θ; the CAD's θ1 alone is 20 %
    off); the model predicts the knee's torque to 1 %."""
    log = read_knee_log(printed_squat)
    identified = identify_knee_log(log)
    truth, cad = identified.truth[:3], identified.cad[:3]

    def distance(theta):
        return np.linalg.norm(theta - truth) / np.linalg.norm(truth)

    assert distance(identified.theta) < 1e-4 and distance(cad) > 5e-3
    assert abs(cad[0] - truth[0]) > 0.2 * abs(truth[0])
    error, size = knee_prediction_rms(identified, log)
    assert error < 0.01 * size


def _noisy(log, rng: np.random.Generator):
    """The log as the lab's sensors read it: the encoders' 15-bit steps, and the load cell's
    noise through the knee's moment arm."""
    from adaptleg.models.actuator_geometry import moment_arm

    geometry = SagittalLeg.thor(PAYLOAD_KG).parameters.knee_actuator
    q = np.vectorize(lambda v: encoder_reading(v, ENCODER_BITS))(log.q_rad)
    arms = np.array([moment_arm(float(q2), geometry) for q2 in log.q_rad[:, 1]])
    noise = arms * rng.normal(0.0, LOAD_CELL_NOISE_N, size=arms.size)
    return log._replace(q_rad=q, torque_n_m=log.torque_n_m + noise[:, None])


def test_under_the_lab_sensors_noise_the_truth_lies_within_3_sigma(printed_squat):
    """Over 8 noise draws, ≥ 95 % of the parameters (θ, and the friction and offset, whose
    truth is 0) lie within ±3σ of the plant's."""
    log = read_knee_log(printed_squat)
    rng = np.random.default_rng(5)
    inside = []
    for _ in range(8):
        identified = identify_knee_log(_noisy(log, rng))
        inside.extend(np.abs(identified.fit.values - identified.truth) <= 3 * identified.fit.std)
    assert np.mean(inside) >= 0.95


def test_a_run_started_from_the_identified_file_starts_there(tmp_path, capsys, printed_squat):
    """``adaptleg identify`` prints the table and writes the file; ``knee.theta0_file``
    starts the squat (and the fixed-shin knee) from its θ, a fixed law keeping it; a file with
    ``knee.theta0 = payload``, with the ideal controller, or of a URDF leg, and a knee's file
    for a URDF law, are refused in one line."""
    out = tmp_path / "knee.toml"
    assert main(["identify", str(printed_squat), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "6 parameters" in printed and "theta_3 = J" in printed and "simulated plant" in printed
    theta = read_knee_theta(out)
    short = {**SQUAT, "duration_s": 0.05, "controller": "computed-torque",
             "knee.theta0_file": str(out)}  # fmt: skip
    run = get_scenario("squat").run(short)
    np.testing.assert_allclose(run.metrics["theta_final"].value, theta, rtol=1e-12)
    knee_sim = get_scenario("knee-sim").run({"duration_s": 0.05, "controller": "computed-torque",
                                             "knee.theta0_file": str(out)})  # fmt: skip
    np.testing.assert_allclose(knee_sim.signals["theta_2"][0], theta[1], rtol=1e-12)
    refused = [({**short, "knee.theta0": "payload"}, "both say where θ starts"),
               ({**short, "controller": "ideal"}, "does not start from a configured θ")]
    for settings, message in refused:
        with pytest.raises(AdaptLegError, match=message):
            get_scenario("squat").run(settings)
    with pytest.raises(AdaptLegError, match="not of a URDF leg's joints"):
        read_full_parameters(out, ("ankle_pitch", "knee_pitch"))
    urdf_file = tmp_path / "urdf.toml"
    urdf_file.write_text(out.read_text().replace('model = "knee"\n', ""))
    with pytest.raises(AdaptLegError, match="not of the knee"):
        read_knee_theta(urdf_file)
    assert main(["identify", str(printed_squat), "--out", str(out)]) == 2  # it exists
    assert main(["identify", str(printed_squat), "--cutoff-hz", "900",
                 "--out", str(tmp_path / "b.toml")]) == 2  # fmt: skip
    errors = capsys.readouterr().err.strip().splitlines()
    assert len(errors) == 2 and all(line.startswith("adaptleg: error:") for line in errors)
    assert not (tmp_path / "b.toml").exists()


@pytest.mark.slow
def test_the_fixed_shin_of_5_3_identifies_its_knee(tmp_path):
    """``knee-sim``'s 20 s cosine: θ* of the 5.3 knee (5.19)–(5.21) to 1e-3."""
    run = get_scenario("knee-sim").run({}).save(tmp_path / "run", plots=False)
    identified = identify_knee_log(read_knee_log(run))
    truth = identified.truth[:3]
    assert np.linalg.norm(identified.theta - truth) < 1e-3 * np.linalg.norm(truth)


@pytest.mark.slow
def test_the_emulated_boards_log_identifies_as_the_simulated_one(tmp_path, printed_squat):
    """The same squat on the emulated boards (``adaptleg emulate`` + ``hardware run``): its
    log has the encoders' steps, the ADC's counts and the board's filtered force, and no
    truth. θ comes within ±3σ of the plant's, and as close to it as the simulated log's with
    the lab's sensor noise added (within twice their mean distance); the load cell's offset
    is found, below 0 (the ADC truncates)."""
    import subprocess
    import sys

    from emulator_process import EmulatorProcess

    overrides = [f"{key}={value}" for key, value in SQUAT.items()]
    emulator = EmulatorProcess(overrides)
    try:
        command = [sys.executable, "-m", "adaptleg", "hardware", "run", "squat", "--knee",
                   emulator.urls["knee"], "--ankle", emulator.urls["ankle"], "--out",
                   str(tmp_path / "run"), "--no-plots",
                   *(a for o in overrides for a in ("--set", o))]  # fmt: skip
        process = subprocess.run(command, capture_output=True, text=True, timeout=600)
        emulator.report()
    finally:
        emulator.kill()
    assert process.returncode == 0, process.stderr
    boards = read_knee_log(tmp_path / "run")
    assert boards.truth is None and boards.torque_delay_s < 0.0  # (the filter's lag)
    simulated = read_knee_log(printed_squat)
    truth = identify_knee_log(simulated).truth
    identified = identify_knee_log(boards)
    theta, std = identified.fit.values[:3], identified.fit.std[:3]
    assert np.all(np.abs(theta - truth[:3]) <= 3.0 * std)
    rng = np.random.default_rng(5)
    noisy = [identify_knee_log(_noisy(simulated, rng)).theta for _ in range(8)]

    def distance(values):
        return np.linalg.norm(values - truth[:3]) / np.linalg.norm(truth[:3])

    assert distance(theta) < 2.0 * np.mean([distance(t) for t in noisy])
    assert identified.fit.values[5] < 0.0


@pytest.fixture(scope="module")
def knee_designed():
    from adaptleg.identification.knee_excitation import knee_excitation

    return knee_excitation(None, None, 10.0, 3)


def test_the_knee_excitation_keeps_its_limits_and_beats_the_cosine(knee_designed):
    """Checked at 20 times the design's samples: within the knee's range and velocity limit,
    and the knee actuator's force (CAD torques through the moment arm) within its drive's
    peak; its condition number below that of knee-sim's cosine (3300) by 3 times at least."""
    from adaptleg.identification.knee_excitation import (
        VELOCITY_LIMIT_RAD_PER_S,
        knee_sinusoid_condition,
    )
    from adaptleg.models.parameter_file import load_leg_description
    from adaptleg.simulation.actuator_parameters import (
        load_actuator_description,
        screw_force_per_amp,
    )

    leg = load_leg_description(None)
    actuator = load_actuator_description(None)
    limit_n = screw_force_per_amp(actuator.motor, actuator.transmission) * (
        actuator.motor.peak_current_a)  # fmt: skip
    q, dq, ddq = knee_designed.trajectory.at(np.linspace(0.0, 10.0, 1201))
    assert leg.joint_range.knee_min_rad <= q.min() and q.max() <= leg.joint_range.knee_max_rad
    assert np.abs(dq).max() <= VELOCITY_LIMIT_RAD_PER_S
    theta = knee_theta_star(leg.knee_model, leg.sagittal.gravity_m_per_s2)
    torque = (theta[0] * np.cos(q) + theta[1] * np.sin(q) + theta[2] * ddq)[:, 0]
    arms = np.array([moment_arm(float(v), leg.sagittal.knee_actuator) for v in q[:, 0]])
    assert np.abs(torque / arms).max() <= limit_n
    cosine = knee_sinusoid_condition(get_scenario("knee-sim").check([]))
    assert cosine > 3000 and knee_designed.condition_number < cosine / 3


def test_knee_sim_tracks_the_excitation_and_identifies_its_knee(tmp_path, knee_designed):
    """``adaptleg excite knee`` writes the file; knee-sim tracks it (``trajectory.file``) and
    its log identifies θ* of the 5.3 knee to 1e-4; a file of another joint is refused."""
    from adaptleg.simulation.trajectory_file import trajectory_text

    path = tmp_path / "knee.toml"
    path.write_text(trajectory_text(knee_designed.trajectory, ("knee_pitch",), "knee",
                                    knee_designed.condition_number))  # fmt: skip
    run = get_scenario("knee-sim").run({"trajectory.file": str(path)})
    identified = identify_knee_log(read_knee_log(run.save(tmp_path / "run", plots=False)))
    truth = identified.truth[:3]
    assert np.linalg.norm(identified.theta - truth) < 1e-4 * np.linalg.norm(truth)
    two = tmp_path / "two.toml"
    two.write_text(path.read_text().replace('"knee_pitch"', '"ankle_pitch"'))
    with pytest.raises(AdaptLegError, match="this run's are knee_pitch"):
        get_scenario("knee-sim").run({"trajectory.file": str(two)})


def test_excite_knee_is_a_command_and_refuses_a_leg_file_for_a_urdf(tmp_path, capsys):
    assert main(["excite", "knee", "--harmonics", "1", "--duration-s", "8",
                 "--out", str(tmp_path / "k.toml")]) == 0  # fmt: skip
    printed = capsys.readouterr().out
    assert "knee-sim's cosine" in printed and (tmp_path / "k.toml").is_file()
    assert main(["excite", "thor_sagittal", "--leg-file", "x.toml",
                 "--out", str(tmp_path / "s.toml")]) == 2  # fmt: skip
    assert capsys.readouterr().err.strip().startswith("adaptleg: error: --leg-file")
    assert not (tmp_path / "s.toml").exists()
