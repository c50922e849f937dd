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
