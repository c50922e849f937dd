"""Identifying a leg from a log: exact data give the base parameters back to 1e-6; a simulated
closed-loop run of a leg printed 30 % off its CAD gives that leg back, not the CAD; with the
lab's sensor noise added the truth lies within ±3σ; the physical check; the file a run starts
from; the command's errors."""

import numpy as np
import pytest

from adaptleg.cli import main
from adaptleg.errors import AdaptLegError
from adaptleg.identification.least_squares import (
    filtered_motion,
    fit_base_parameters,
    trajectory_bandwidth_hz,
)
from adaptleg.simulation.sensors import encoder_reading

pytest.importorskip("pinocchio")

from adaptleg.identification.excitation import design_excitation  # noqa: E402
from adaptleg.identification.joint_log import JointLog, read_joint_log  # noqa: E402
from adaptleg.identification.log_identification import (  # noqa: E402
    identify_log,
    prediction_rms,
    stacked_rows,
)
from adaptleg.identification.physical_consistency import (  # noqa: E402
    physical_parameters,
    pseudo_inertia,
    violations,
)
from adaptleg.models.identified_file import read_full_parameters  # noqa: E402
from adaptleg.simulation.trajectory_file import trajectory_text  # noqa: E402

JOINTS = ("ankle_pitch", "knee_pitch")
RATE_HZ = 1000.0
ENCODER_BITS = 15  # the Gurley A19's
LOAD_CELL_NOISE_N = 1.4  # the lab profile's 5 mV RMS (1 count), in newtons


@pytest.fixture(scope="module")
def designed(sagittal):
    return design_excitation(sagittal.regressor, sagittal.base, sagittal.cad, sagittal.limits,
                             10.0, 3)  # fmt: skip


@pytest.fixture(scope="module")
def varied_run(tmp_path_factory, designed):
    """urdf-sagittal-tracking on the designed file, its leg printed ±30 % off the CAD, 20 s."""
    from adaptleg.scenarios import get_scenario

    root = tmp_path_factory.mktemp("identify")
    path = root / "excite.toml"
    path.write_text(trajectory_text(designed.trajectory, JOINTS, "thor_sagittal",
                                    designed.condition_number))  # fmt: skip
    run = get_scenario("urdf-sagittal-tracking").run({
        "trajectory.file": str(path), "duration_s": 20.0, "controller": "ideal",
        "plant.variation_percent": 30.0, "plant.seed": 3})  # fmt: skip
    return run.save(root / "run", plots=False)


def test_exact_data_give_the_base_parameters_back_to_1e_6(sagittal, designed):
    """Angles sampled from the series and torques from the inverse dynamics of a leg with
    viscous friction and rotor inertias: filtered, differentiated and fitted, every base
    parameter comes back to 1e-6 of the vector's size, by both methods."""
    time = np.arange(0.0, 20.0, 1.0 / RATE_HZ)
    q, dq, ddq = designed.trajectory.at(time)
    full = sagittal.cad.copy()
    full[-6:] = (0.01, 0.5, 0.0, 0.02, 0.8, 0.0)  # (rotor, viscous, Coulomb) per joint
    torque = np.array([sagittal.regressor(*state) @ full for state in zip(q, dq, ddq)])
    truth = sagittal.base.of(full)
    bandwidth = trajectory_bandwidth_hz(time, q)
    assert bandwidth == pytest.approx(0.3, abs=0.01)  # the third harmonic of a 10 s period
    motion = filtered_motion(time, q, torque, 10 * bandwidth)
    for method in ("ols", "wls"):
        fit = fit_base_parameters(stacked_rows(sagittal, motion), motion.torque, method)
        assert np.max(np.abs(fit.values - truth)) < 1e-6 * np.linalg.norm(truth), method


def test_a_run_of_a_leg_printed_30_percent_off_identifies_that_leg(varied_run):
    """The closed loop at 1 kHz, noise-free: the plant's base parameters to 2e-3 (what its
    sampling allows: docs/design.md D30), where the CAD is ≥ 10 % away; a physical leg lies
    within 3σ of them; the fitted model predicts the log's torques to 1 %."""
    log = read_joint_log(varied_run)
    identified = identify_log(log, "wls")
    truth, cad = identified.truth, identified.cad
    assert truth is not None
    assert np.linalg.norm(identified.fit.values - truth) < 2e-3 * np.linalg.norm(truth)
    assert np.linalg.norm(cad - truth) > 0.1 * np.linalg.norm(truth)
    assert identified.consistent and violations(identified.physical.full, JOINTS) == []
    assert identified.motion.cutoff_hz >= 3.0  # 10 × the reference's third harmonic at least
    error, size = prediction_rms(identified, log)
    assert np.all(error < 0.01 * size)


def _moment_arms(log: JointLog) -> np.ndarray:
    """∂L/∂q of each strut at each sample of ``log`` (samples, struts, joints)."""
    from adaptleg.models.strut_actuators import StrutKinematics, load_struts
    from adaptleg.scenarios.urdf_simulations import run_leg_files

    _, actuators = run_leg_files(log.config, log.scenario)
    kinematics = StrutKinematics(log.leg, load_struts(actuators))
    return np.array([kinematics.lengths_and_moment_arms(q)[1] for q in log.q_rad])


def _noisy(log: JointLog, arms: np.ndarray, rng: np.random.Generator) -> JointLog:
    """The log as the lab's sensors read it: the 15-bit encoders' steps, and the load cells'
    noise through the moment arms ``arms`` (at the true angles: the steps move them by 1e-4)."""
    q = np.vectorize(lambda v: encoder_reading(v, ENCODER_BITS))(log.q_rad)
    noise = rng.normal(0.0, LOAD_CELL_NOISE_N, size=arms.shape[:2])
    return log._replace(q_rad=q, torque_n_m=log.torque_n_m + np.einsum("ksj,ks->kj", arms, noise))


def test_under_the_lab_sensors_noise_the_truth_lies_within_3_sigma(varied_run):
    """Over 8 noise draws, ≥ 95 % of the base parameters lie within ±3σ of the plant's, the σ
    being what each fit reports."""
    log = read_joint_log(varied_run)
    arms, rng = _moment_arms(log), np.random.default_rng(7)
    inside = []
    for _ in range(8):
        identified = identify_log(_noisy(log, arms, rng), "wls")
        z = np.abs(identified.fit.values - identified.truth) / identified.fit.std
        inside.extend(z <= 3.0)
    assert np.mean(inside) >= 0.95


def test_the_physical_check_finds_a_printed_leg_and_proves_an_impossible_one(sagittal):
    """Base parameters of a leg printed 20 % off: the program finds a physical leg with them
    (t* < 1e-6σ), physical by numpy's own eigenvalues. Base parameters no leg has (a negative
    viscous coefficient, 0.3 against a resolution of 1e-3) give t* = 300σ, the parameter named.
    t* is a global minimum: for those base parameters with 1 % noise, no physical leg (the
    printed one, and ten legs drawn about it) misses every one by less; with one coefficient
    set 5 tolerances below 0, t* is 5. The pseudo-inertia of the CAD's bodies is positive definite;
    a broken body, a negative mass and a negative coefficient are each named."""
    from adaptleg.identification.physical_consistency import base_map, misfit_tolerance
    from adaptleg.models.inertial_edits import printing_variation

    varied = sagittal.cad.copy()
    varied[:20] = printing_variation(sagittal.cad[:20], 0.2, 1)
    varied[-6:] = (0.01, 0.5, 0.1, 0.02, 0.8, 0.2)
    target = sagittal.base.of(varied)
    std = 1e-6 * np.abs(target) + 1e-9
    found = physical_parameters(sagittal.base, target, std, sagittal.cad, 2)
    assert found.worst_sigmas < 1e-6 and violations(found.full, JOINTS) == []
    impossible = target.copy()
    impossible[-1] = -0.3  # (a viscous or Coulomb column: negative)
    impossible_fit = physical_parameters(sagittal.base, impossible, std, sagittal.cad, 2)
    assert impossible_fit.worst_sigmas == pytest.approx(300.0, rel=1e-5)
    assert impossible_fit.worst == impossible.size - 1
    noisy_std = 0.01 * np.abs(target) + 1e-6
    noisy = target + np.random.default_rng(4).normal(0.0, noisy_std)
    noisy_fit = physical_parameters(sagittal.base, noisy, noisy_std, sagittal.cad, 2)
    a = base_map(sagittal.base, sagittal.cad.size)
    tolerance = misfit_tolerance(sagittal.base, noisy_std, sagittal.cad, 2)
    legs = [varied] + [np.concatenate([printing_variation(varied[:20], 0.05, seed),
                                       varied[20:] * (1 + 0.05 * seed)]) for seed in range(10)]
    for leg in legs:
        assert violations(leg, JOINTS) == []
        misses = np.max(np.abs(a @ leg - noisy) / tolerance)
        assert misses >= noisy_fit.worst_sigmas * (1 - 1e-6)
    # a coefficient 5 tolerances below 0, the rest a physical leg's: t* is 5 exactly
    five_below = noisy.copy()
    five_below[-1] = -5.0 * tolerance[-1]
    assert physical_parameters(sagittal.base, five_below, noisy_std, sagittal.cad,
                               2).worst_sigmas == pytest.approx(5.0, rel=1e-5)
    for b in range(2):
        body = sagittal.cad[10 * b:10 * b + 10]
        assert np.linalg.eigvalsh(pseudo_inertia(body))[0] > 0
    assert violations(sagittal.cad, JOINTS) == []
    broken = sagittal.cad.copy()
    broken[10 + 9] = 10 * (broken[10 + 4] + broken[10 + 6])  # Izz > Ixx + Iyy
    broken[0] = -1.0
    broken[-2] = -0.5  # the knee's viscous
    found_lines = violations(broken, JOINTS)
    assert len(found_lines) == 3
    assert "mass" in found_lines[0] and "pseudo-inertia" in found_lines[1]
    assert "viscous" in found_lines[2]


def test_a_run_started_from_the_identified_file_starts_at_the_plants_theta(tmp_path,
                                                                            varied_run):
    """``law.theta0_file``: θ(0) is the plant's to 2e-3 where the CAD fraction is far; a file
    of other joints and one for the ideal controller are refused in one line."""
    from adaptleg.scenarios import get_scenario

    out = tmp_path / "leg.toml"
    assert main(["identify", str(varied_run), "--out", str(out)]) == 0
    assert read_full_parameters(out, JOINTS).shape == (26,)
    settings = {"plant.variation_percent": 30.0, "plant.seed": 3, "duration_s": 0.01,
                "controller": "fixed"}  # fmt: skip
    from_file = get_scenario("urdf-sagittal-tracking").run(
        {**settings, "law.theta0_file": str(out)})
    from_cad = get_scenario("urdf-sagittal-tracking").run(settings)
    assert from_file.metrics["theta.distance_to_true"].value < 2e-3
    assert from_cad.metrics["theta.distance_to_true"].value > 0.3
    with pytest.raises(AdaptLegError, match="not the run's"):
        read_full_parameters(out, ("ankle_pitch",))
    with pytest.raises(AdaptLegError, match="starts from θ\\*_CAD"):
        get_scenario("urdf-sagittal-tracking").run(
            {**settings, "controller": "ideal", "law.theta0_file": str(out)})


def test_the_command_prints_its_table_validates_and_refuses_in_one_line(tmp_path, capsys,
                                                                         varied_run):
    out = tmp_path / "id.toml"
    assert main(["identify", str(varied_run), "--method", "ols", "--validate",
                 str(varied_run), "--out", str(out)]) == 0  # fmt: skip
    printed = capsys.readouterr().out
    assert "11 base parameters" in printed and "validation on" in printed
    assert "physically consistent" in printed
    assert main(["identify", str(varied_run), "--out", str(out)]) == 2  # exists
    assert main(["identify", str(tmp_path), "--out", str(tmp_path / "a.toml")]) == 2
    assert main(["identify", str(varied_run), "--cutoff-hz", "900",
                 "--out", str(tmp_path / "b.toml")]) == 2  # fmt: skip
    errors = capsys.readouterr().err.strip().splitlines()
    assert len(errors) == 3 and all(line.startswith("adaptleg: error:") for line in errors)
    assert not (tmp_path / "a.toml").exists() and not (tmp_path / "b.toml").exists()


def test_without_cvxpy_the_physical_check_names_the_install(sagittal, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "cvxpy", None)  # (an import of it raises ImportError)
    target = sagittal.base.of(sagittal.cad)
    with pytest.raises(AdaptLegError, match=r"pip install 'adaptleg\[urdf\]'"):
        physical_parameters(sagittal.base, target, np.abs(target) + 1.0, sagittal.cad, 2)


def test_ml_is_the_fixed_point_of_reweighting_and_the_likeliest_fit():
    """Two joints whose torques carry noise of 0.1 and 3 N·m: ``ml``'s fit is given back by a
    fit weighted with its own residuals' RMS (to 1e-9), and its concentrated likelihood,
    −(N/2)·Σ_j log‖r_j‖², is at least OLS's and WLS's; its residual RMS per joint comes near
    each joint's noise."""
    rng = np.random.default_rng(11)
    samples, joints, p = 400, 2, 5
    stacked = rng.normal(size=(samples * joints, p))
    stacked[1::2] *= 0.2  # the second joint's rows smaller, as a lighter joint's
    truth = rng.normal(size=p)
    noise = np.tile([0.1, 3.0], samples) * rng.normal(size=samples * joints)
    torque = (stacked @ truth + noise).reshape(samples, joints)
    fits = {m: fit_base_parameters(stacked, torque, m) for m in ("ols", "wls", "ml")}
    ml = fits["ml"]
    weights = np.tile(1.0 / ml.joint_residual_rms, samples)
    again = np.linalg.lstsq(stacked * weights[:, None], torque.reshape(-1) * weights,
                            rcond=None)[0]  # fmt: skip
    np.testing.assert_allclose(again, ml.values, rtol=1e-9, atol=1e-12)

    def likelihood(fit) -> float:
        return -0.5 * samples * float(np.sum(np.log(fit.joint_residual_rms**2)))

    assert likelihood(ml) >= max(likelihood(fits["ols"]), likelihood(fits["wls"])) - 1e-9
    np.testing.assert_allclose(ml.joint_residual_rms, [0.1, 3.0], rtol=0.1)
