"""Exciting trajectories: a design on THOR's sagittal URDF that holds the leg's limits between
its samples too and beats the scenario's sinusoids by orders of magnitude, its file, a run
that tracks it, and the command's errors."""

import math

import numpy as np
import pytest

from adaptleg.cli import main
from adaptleg.errors import AdaptLegError
from adaptleg.identification.excitation import (
    LIMIT_MARGIN,
    condition_number,
    design_excitation,
    sample_times,
    sinusoid_states,
    stacked_base_regressor,
)
from adaptleg.simulation.trajectory_file import read_trajectory, trajectory_text

pytest.importorskip("pinocchio")


@pytest.fixture(scope="module")
def designed(sagittal):
    return design_excitation(sagittal.regressor, sagittal.base, sagittal.cad, sagittal.limits,
                             8.0, 2)  # fmt: skip


def test_a_design_holds_the_legs_limits_between_its_samples_too(sagittal, designed):
    limits, cad = sagittal.limits, sagittal.cad
    t = np.linspace(0.0, designed.trajectory.period_s, 4001)
    q, dq, ddq = designed.trajectory.at(t)
    tau = np.array([sagittal.regressor(q[k], dq[k], ddq[k]) @ cad for k in range(len(t))])
    centre = (limits.upper_rad + limits.lower_rad) / 2
    half = (limits.upper_rad - limits.lower_rad) / 2
    assert np.all(np.abs(q - centre) <= half)
    assert np.all(np.abs(dq) <= limits.velocity_rad_per_s)
    assert np.all(np.abs(tau) <= limits.effort)
    # and at its samples within the margin it was designed to
    qs, dqs, _ = designed.trajectory.at(sample_times(designed.trajectory.period_s))
    assert np.all(np.abs(qs - centre) <= LIMIT_MARGIN * half + 1e-6)
    assert np.all(np.abs(dqs) <= LIMIT_MARGIN * limits.velocity_rad_per_s + 1e-6)


def test_the_struts_forces_are_bounded_where_their_drives_limit_them(sagittal, designed):
    """A strut's load is its force over its drive's peak, the force that gives its joint's
    torque through the moment arm (F·∂L/∂q = τ); with limits tight enough that the unbounded
    design would exceed them, the design keeps every strut within 90 % of its limit."""
    from adaptleg.identification.urdf_identification import urdf_identification
    from adaptleg.models.strut_actuators import load_struts
    from adaptleg.models.urdf_leg import shipped_leg

    struts = load_struts(shipped_leg("thor_sagittal_actuators.toml"))
    with_struts = urdf_identification(sagittal.leg, struts)
    assert with_struts.strut_force_limits_n == pytest.approx(
        [2 * math.pi * 0.9 * 0.0274 * 12.0 / 0.002] * 2, rel=0.05)  # 2π·η·k_t·I_peak/lead
    t = np.linspace(0.0, designed.trajectory.period_s, 200)
    q, dq, ddq = designed.trajectory.at(t)
    tau = np.array([sagittal.regressor(q[k], dq[k], ddq[k]) @ sagittal.cad for k in range(200)])
    loads = with_struts.strut_loads(q, tau)
    _, arms = with_struts.struts.lengths_and_moment_arms(q[50])
    knee, ankle = sagittal.leg.joint_names.index("knee_pitch"), 0
    forces = loads[50] * with_struts.strut_force_limits_n
    np.testing.assert_allclose(forces * np.abs([arms[0, knee], arms[1, ankle]]),
                               np.abs(tau[50, [knee, ankle]]), rtol=1e-12)  # fmt: skip
    tight = with_struts._replace(
        strut_force_limits_n=with_struts.strut_force_limits_n * np.max(loads, axis=0) / 1.2)
    bounded = design_excitation(tight.regressor, tight.base, tight.cad, tight.limits, 8.0, 2,
                                samples=30, strut_loads=tight.strut_loads)  # fmt: skip
    q, dq, ddq = bounded.trajectory.at(sample_times(8.0, 30))  # where the design bounds them
    tau = np.array([tight.regressor(q[k], dq[k], ddq[k]) @ tight.cad for k in range(len(q))])
    assert np.max(tight.strut_loads(q, tau)) <= LIMIT_MARGIN + 1e-3
    assert bounded.condition_number < 1e3


def test_it_identifies_every_base_parameter_where_the_scenarios_sinusoids_cannot(sagittal,
                                                                                 designed):
    t = sample_times(designed.trajectory.period_s)
    stacked = stacked_base_regressor(sagittal.regressor, sagittal.base, *designed.trajectory.at(t))
    assert np.linalg.matrix_rank(stacked) == sagittal.base.count == 11
    assert condition_number(stacked) == pytest.approx(designed.condition_number, rel=1e-9)
    assert designed.condition_number < 1e3
    # urdf-sagittal-tracking: ankle −20° and knee 30° sines at 1 rad/s, in phase
    sines = sinusoid_states([0.0, 0.0], np.radians([-20.0, 30.0]), [1.0, 1.0], [0.0, 0.0],
                            sample_times(20.0, 400))  # fmt: skip
    thesis_like = condition_number(stacked_base_regressor(sagittal.regressor, sagittal.base,
                                                          *sines))  # fmt: skip
    assert thesis_like > 1e6 * designed.condition_number


def test_the_trajectory_file_reads_back_to_the_bit_and_a_bad_one_is_one_line(tmp_path, designed):
    path = tmp_path / "excite.toml"
    path.write_text(trajectory_text(designed.trajectory, ("ankle_pitch", "knee_pitch"),
                                    "thor_sagittal", designed.condition_number))  # fmt: skip
    trajectory, joints = read_trajectory(path)
    assert joints == ("ankle_pitch", "knee_pitch")
    for read, written in zip(trajectory, designed.trajectory, strict=True):
        np.testing.assert_array_equal(read, written)
    for old, new in (('format = "fourier"', 'format = "spline"'),
                     ("period_s = 8.0", "period_s = -1.0"),
                     ('    "knee_pitch",\n', "")):
        bad = tmp_path / "bad.toml"
        bad.write_text(path.read_text().replace(old, new, 1))
        with pytest.raises(AdaptLegError) as error:
            read_trajectory(bad)
        assert "\n" not in str(error.value)


def test_the_command_writes_the_file_and_refuses_what_it_cannot_design(tmp_path, capsys):
    out = tmp_path / "sagittal.toml"
    assert main(["excite", "thor_sagittal", "--duration-s", "8", "--harmonics", "2",
                 "--out", str(out)]) == 0  # fmt: skip
    printed = capsys.readouterr().out
    assert "11 base parameters" in printed and "urdf-sagittal-tracking's sinusoids" in printed
    assert read_trajectory(out)[1] == ("ankle_pitch", "knee_pitch")
    assert main(["excite", "thor_sagittal", "--out", str(out)]) == 2  # exists
    assert main(["excite", "thor_sagittal", "--harmonics", "0", "--out",
                 str(tmp_path / "x.toml")]) == 2  # fmt: skip
    assert main(["excite", str(tmp_path / "no.urdf"), "--out", str(tmp_path / "y.toml")]) == 2
    errors = capsys.readouterr().err.strip().splitlines()
    assert len(errors) == 3 and all(line.startswith("adaptleg: error:") for line in errors)
    assert not (tmp_path / "x.toml").exists() and not (tmp_path / "y.toml").exists()
    assert math.isfinite(read_trajectory(out)[0].period_s)


@pytest.mark.parametrize("scenario, knee", [("urdf-sagittal-tracking", "qd_knee_pitch_rad"),
                                            ("sagittal-tracking", "qd_knee_rad")])
def test_a_run_tracks_the_file_alike_fused_and_composed(tmp_path, designed, scenario, knee):
    """``trajectory.file`` on the sagittal leg, from its URDF and as the thesis's model: the
    reference the run logs is the file's series, the leg follows it without diverging, fused
    and composed to the bit; a file for other joints is refused in one line."""
    from adaptleg.scenarios import get_scenario

    path = tmp_path / "excite.toml"
    path.write_text(trajectory_text(designed.trajectory, ("ankle_pitch", "knee_pitch"),
                                    "thor_sagittal", designed.condition_number))  # fmt: skip
    settings = {"trajectory.file": str(path), "duration_s": 4.0}
    fused = get_scenario(scenario).run(settings)
    composed = get_scenario(scenario).run({**settings, "engine": "composed"})
    q, _, _ = designed.trajectory.at(fused.time_s)
    np.testing.assert_allclose(fused.signals[knee], q[:, 1], atol=1e-12)
    assert not fused.metrics["run.diverged"].value
    assert fused.metrics["knee_pitch.max_abs_position_error" if "urdf" in scenario else
                         "knee.max_abs_position_error"].value < 3.0  # fmt: skip
    for name, values in fused.signals.items():
        np.testing.assert_array_equal(values, composed.signals[name], err_msg=name)
    with pytest.raises(AdaptLegError, match="drives joints ankle_pitch, knee_pitch, this run's"):
        get_scenario("urdf-tracking").run({"trajectory.file": str(path), "duration_s": 0.1})
