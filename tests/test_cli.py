"""The command line: ``adaptleg model`` and its error paths."""

import subprocess
import sys

import pytest

from adaptleg.cli import main


def test_model_prints_summary(capsys):
    """`adaptleg model` prints θ*, the moment arms, the cubic fits and the squat slope."""
    assert main(["model"]) == 0
    out = capsys.readouterr().out
    for expected in ("theta_G2", "f_m(0) = 65.860 mm", "cubic fit", "-0.4892", "(assumed)"):
        assert expected in out


def test_model_with_payload(capsys):
    """--payload-kg folds the payload into the thigh."""
    assert main(["model", "--payload-kg", "9"]) == 0
    assert "payload at the hip: 9 kg" in capsys.readouterr().out


def test_bad_leg_file_exits_2_with_one_line(tmp_path, capsys):
    """A bad parameter file: exit code 2, one line on stderr naming file and field."""
    path = tmp_path / "bad.toml"
    path.write_text("name = 'x'\n", encoding="utf-8")
    assert main(["model", "--leg", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and "gravity_m_per_s2" in lines[0]


def test_missing_leg_file_exits_2(tmp_path, capsys):
    """A path that does not exist: exit code 2."""
    assert main(["model", "--leg", str(tmp_path / "none.toml")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_negative_payload_exits_2(capsys):
    """A negative payload: exit code 2, one line."""
    assert main(["model", "--payload-kg", "-3"]) == 2
    assert "payload_kg" in capsys.readouterr().err


def test_unknown_command_exits_2():
    """argparse refuses an unknown command with exit code 2."""
    with pytest.raises(SystemExit) as info:
        main(["fly"])
    assert info.value.code == 2


def test_module_entry_point_runs():
    """`python -m adaptleg model` works as an installed program would."""
    result = subprocess.run(
        [sys.executable, "-m", "adaptleg", "model"], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stderr
    assert "Squat ankle law" in result.stdout


def test_list_names_every_scenario(capsys):
    """`adaptleg list` shows each scenario with its thesis figures."""
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "knee-sim" in out and "Figs 5.4-5.8" in out and "sagittal-regulation-push" in out


def test_show_prints_toml_that_set_accepts(capsys):
    """`adaptleg show` prints TOML; its keys are what --set takes."""
    assert main(["show", "knee-sim", "--set", "duration_s=5"]) == 0
    out = capsys.readouterr().out
    assert "duration_s = 5.0" in out and "[gains]" in out


def test_run_writes_directory_and_prints_table(tmp_path, capsys):
    """`adaptleg run` prints metric | value | unit | thesis and writes the run directory."""
    out_dir = tmp_path / "run"
    assert (
        main(["run", "knee-sim", "--out", str(out_dir), "--set", "duration_s=2", "--no-plots"]) == 0
    )
    printed = capsys.readouterr().out
    assert "knee.max_abs_position_error" in printed and "within ±0.2°" in printed
    assert (out_dir / "metrics.json").exists() and not list(out_dir.glob("*.png"))


def test_run_rate_option(tmp_path, capsys):
    """--rate-hz runs the controller at that rate (recorded in the configuration)."""
    out_dir = tmp_path / "run"
    assert (
        main(
            [
                "run",
                "knee-sim",
                "--out",
                str(out_dir),
                "--set",
                "duration_s=1",
                "--rate-hz",
                "500",
                "--no-plots",
            ]
        )
        == 0
    )
    config = (out_dir / "config.toml").read_text()
    assert "ideal = false" in config and "controller_rate_hz = 500.0" in config


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["run", "knee-simm"], "scenario='knee-simm': not a scenario (allowed: sagittal-tracking"),
        (["run", "knee-sim", "--set", "gains.stifness=3"], "unknown key 'gains.stifness'"),
        (["run", "knee-sim", "--set", "duration_s=soon"], "expected a number"),
        (["run", "knee-sim", "--rate-hz", "3000"], "does not divide"),
        (["show", "nope"], "not a scenario"),
    ],
)
def test_run_errors_exit_2_and_write_nothing(tmp_path, capsys, monkeypatch, argv, expected):
    """Unknown scenario or key, malformed value, bad rate: one line, exit 2, nothing on disk."""
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and expected in err[0]
    assert list(tmp_path.iterdir()) == []


def test_run_refuses_existing_out(tmp_path, capsys):
    """An existing --out directory is refused before anything runs."""
    assert main(["run", "knee-sim", "--out", str(tmp_path)]) == 2
    assert "exists already" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["compare", "force", "--set", "duration_s=1"], "compare force: --set not allowed"),
        (["compare", "force", "--samples", "3"], "compare force: --samples not allowed"),
        (["compare", "squat", "--samples", "1", "--duration-s", "3"], "--set duration_s=S"),
    ],
)
def test_compare_refuses_the_other_kinds_options(tmp_path, capsys, argv, message):
    """An option the chosen comparison would ignore is an error, and nothing is written."""
    out = tmp_path / "compare"
    assert main([*argv, "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0]
    assert not out.exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["sweep", "squat", "--samples", "1", "--workers", "0"],
        ["sweep", "squat", "--samples", "1", "--seed", "-1"],
        ["compare", "squat", "--samples", "1", "--seed", "1.5"],
        ["bench", "--repeats", "0"],
    ],
)
def test_counts_and_seeds_must_be_whole_numbers_in_range(capsys, argv):
    """--workers, --repeats ≥ 1 and --seed ≥ 0, refused by the parser with exit code 2."""
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert "allowed a whole number" in capsys.readouterr().err


def test_an_interrupt_is_reported_on_a_line_of_its_own(monkeypatch, capsys):
    """A progress bar that Ctrl-C cut short leaves its line unfinished (seen in CI): the
    message still starts a line of its own, and the exit code says interrupted."""
    import adaptleg.cli.commands as cli_main
    from adaptleg.cli.exit_codes import EXIT_INTERRUPTED

    def cut_short(args):
        print("squat:   0%|          | 0/200", end="", file=sys.stderr)
        raise KeyboardInterrupt

    monkeypatch.setattr(cli_main, "_command_list", cut_short)
    assert main(["list"]) == EXIT_INTERRUPTED
    assert capsys.readouterr().err.splitlines()[-1] == "adaptleg: interrupted (nothing written)"


def test_model_json_has_what_a_board_needs_and_its_cubic_is_the_moment_arm(capsys):
    """--json: the moment arms' cubic coefficients, the joint ranges and the singular angles;
    the cubic evaluated over the range is (3.8)'s moment arm within the fit error it reports."""
    import json

    import numpy as np

    from adaptleg.models.actuator_geometry import moment_arm
    from adaptleg.models.sagittal_leg import SagittalLeg

    assert main(["model", "--json", "--payload-kg", "9"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["payload_kg"] == 9.0
    params = SagittalLeg.thor().parameters
    for joint, geometry in (("knee", params.knee_actuator), ("ankle", params.ankle_actuator)):
        j = summary[joint]
        low, high = np.radians(j["range_deg"])
        q = np.linspace(low, high, 501)
        gap_mm = 1e3 * np.abs(np.polyval(j["cubic_fit_coefficients"], q) - moment_arm(q, geometry))
        assert gap_mm.max() <= j["cubic_fit_max_error_mm"] * (1 + 1e-9)
        assert len(j["singular_angles_deg"]) == 2
        assert all(not low <= np.radians(z) <= high for z in j["singular_angles_deg"])
    assert summary["sagittal"]["knee_actuator"]["x1_m"] == params.knee_actuator.x1_m


def test_model_template_loads_as_thors_leg_and_names_every_key(tmp_path, capsys):
    from adaptleg.models.leg_file_guide import leg_file_keys
    from adaptleg.models.parameter_file import load_leg_description

    assert main(["model", "--template"]) == 0
    template = capsys.readouterr().out
    (tmp_path / "my_leg.toml").write_text(template, encoding="utf-8")
    mine = load_leg_description(tmp_path / "my_leg.toml")
    thor = load_leg_description()
    for field in ("name", "sagittal", "joint_range", "knee_model", "ankle_lateral", "assumed"):
        assert getattr(mine, field) == getattr(thor, field), field
    for key in leg_file_keys():  # each key with its meaning and what it allows
        assert key.meaning in template and key.allowed in template, key.name
    assert main(["model", "--leg", str(tmp_path / "my_leg.toml")]) == 0


@pytest.mark.parametrize("argv, says", [
    (["model", "--template", "--leg", "x.toml"], "--template takes no other option (given: --leg)"),
    (["model", "--json", "--urdf", "x.urdf"], "--json goes with a leg file"),
])  # fmt: skip
def test_model_options_that_do_not_go_together_are_one_line(argv, says, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and len(err.splitlines()) == 1
