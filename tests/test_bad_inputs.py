"""A table of bad inputs, through the command line and the Python API, as a new user types them.

Each CLI case must give its exit code, one line on stderr (``adaptleg: error: ...``) naming the
problem, no traceback, and nothing on disk; each API case its exception type and a one-line
message. The classes behind the holes found (issue 14): special files as inputs, implausible
magnitudes, values at and past every validated bound, wrong types for every option.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import adaptleg
from adaptleg.cli import main
from adaptleg.errors import AdaptLegError

SCENARIOS = adaptleg.scenario_names()
_SHIPPED_URDF = str(Path(adaptleg.__file__).parent / "data" / "legs" / "thor_sagittal.urdf")


def _cli(argv: list[str], tmp_path: Path, monkeypatch, capsys) -> tuple[int, str, list[Path]]:
    """(exit code, stderr, what the command left in its working directory)."""
    work = tmp_path / "work"
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    try:
        code = main(argv)
    except SystemExit as exit_:  # argparse's own exits (its errors are one line too)
        code = int(exit_.code or 0)
    return code, capsys.readouterr().err, sorted(work.rglob("*"))


def _assert_one_line_error(err: str, fragment: str) -> None:
    """One line of error (besides the compile notice a process prints when it compiles a
    kernel: a developer's first run after an edit, or a second suite that shares the cache)."""
    from adaptleg.compiled.notice import MESSAGE

    lines = [line for line in err.strip().splitlines() if line != MESSAGE]
    assert len(lines) == 1, err
    assert lines[0].startswith("adaptleg: error: "), err
    assert fragment in lines[0], (fragment, err)
    assert "Traceback" not in err


# --- the command line: options of the wrong type or out of range -------------------------------

OPTION_CASES = [
    (["frob"], "invalid choice"),
    (["run"], "required: NAME"),
    (["run", "nope"], "not a scenario"),
    (["run", "squat", "--frob"], "unrecognized arguments"),
    (["run", "squat", "--rate-hz", "x"], "invalid float value"),
    (["run", "squat", "--ideal", "--rate-hz", "5"], "not allowed with"),
    (["show"], "required: NAME"),
    (["show", "nope"], "not a scenario"),
    (["show", "squat", "--set", "nokey=1"], "unknown key"),
    (["model", "--payload-kg", "x"], "invalid float value"),
    (["model", "--payload-kg", "-5"], "payload_kg = -5"),
    (["model", "--payload-kg", "1e9"], "payload_kg = 1e+09"),
    (["model", "--payload-kg", "nan"], "payload_kg = nan"),
    (["model", "--payload-kg", "inf"], "payload_kg = inf"),
    (["model", "--leg", "missing.toml"], "cannot read file"),
    (["model", "--leg", "/dev/zero"], "not a regular file"),
    (["model", "--leg", "/dev/null"], "not a regular file"),
    (["model", "--leg", "/"], "a directory"),
    (["sweep", "squat"], "required: --samples"),
    (["sweep", "squat", "--samples", "x"], "invalid int value"),
    (["sweep", "squat", "--samples", "0"], "allowed 1 to"),
    (["sweep", "squat", "--samples", "-3"], "allowed 1 to"),
    (["sweep", "squat", "--samples", "99999999999"], "allowed 1 to"),
    (["sweep", "squat", "--samples", "1.5"], "invalid int value"),
    (["sweep", "squat", "--samples", "2", "--seed", "-1"], "allowed a whole number >= 0"),
    (["sweep", "squat", "--samples", "2", "--seed", "x"], "allowed a whole number >= 0"),
    (["sweep", "squat", "--samples", "2", "--workers", "0"], "allowed a whole number >= 1"),
    (["sweep", "squat", "--samples", "2", "--workers", "two"], "allowed a whole number >= 1"),
    (["sweep", "squat", "--samples", "2", "--vary", "payload_lb"], "expected KEY=DIST"),
    (["sweep", "squat", "--samples", "2", "--vary", "payload_lb=wild(1)"], "payload_lb"),
    (["sweep", "squat", "--samples", "2", "--vary", "nokey=uniform(0, 1)"], "unknown key"),
    (["sweep", "squat", "--samples", "2", "--vary", "seed=uniform(0, 1)"], "whole number"),
    (["sweep", "squat", "--samples", "2", "--set", "payload_lb=5", "--vary",
      "payload_lb=uniform(0, 1)"], "both fixed"),
    (["sweep", "nope", "--samples", "2"], "not a scenario"),
    (["compare"], "required: NAME"),
    (["compare", "force", "--samples", "3"], "--samples not allowed"),
    (["compare", "force", "--duration-s", "0"], "allowed more than 0.5 s"),
    (["compare", "force", "--duration-s", "-1"], "allowed more than 0.5 s"),
    (["compare", "force", "--duration-s", "nan"], "allowed more than 0.5 s"),
    (["compare", "force", "--duration-s", "x"], "invalid float value"),
    (["compare", "stand-pi-sine", "--samples", "2"], "no controller= key"),
    (["compare", "knee-sim", "--samples", "2"], "nothing to draw by default"),
    (["compare", "squat"], "--samples N is required"),
    (["compare", "squat", "--samples", "0"], "allowed 1 to"),
    (["compare", "squat", "--samples", "2", "--controllers", "nope"], "nope"),
    (["compare", "squat", "--samples", "2", "--set", "controller=adaptive"], "--controllers"),
    (["compare", "squat", "--samples", "2", "--duration-s", "3"], "--duration-s is for"),
    (["bench", "--repeats", "0"], "allowed a whole number >= 1"),
    (["bench", "--repeats", "x"], "allowed a whole number >= 1"),
    (["run", "squat", "--set", "ideal"], "expected KEY=VALUE"),
    (["run", "sagittal-tracking", "--set", "ideal"], "the flag --ideal"),
    (["run", "squat", "--set", "=5"], "expected KEY=VALUE"),
    (["run", "squat", "--set", "payload_lb=heavy"], "expected a number"),
    (["run", "squat", "--set", "payload_lb=81"], "allowed 0 to 80 lb"),
    (["run", "squat", "--set", "payload_lb=-1"], "allowed 0 to 80 lb"),
    (["run", "squat", "--set", "payload_lb=nan"], "expected a finite number"),
    (["run", "squat", "--set", "payload_lb=inf"], "expected a finite number"),
    (["run", "squat", "--set", "payloadlb=20"], "did you mean 'payload_lb'"),
    (["run", "squat", "--set", "knee_rate_hz=300"], "knee_rate_hz = 300"),
    (["run", "squat", "--set", "initial.q2_deg=-200"], "outside its range"),
    (["run", "squat", "--set", "initial.q2_deg=100"], "outside its range"),
    (["run", "knee-regulation", "--set", "initial.q2_deg=nan"], "expected a finite number"),
    (["run", "sagittal-tracking", "--set", "initial.q_deg=[0, 1e9]"], "outside its range"),
    (["run", "sagittal-tracking", "--set", "initial.q_deg=[1e9, 0]"], "outside its range"),
    (["run", "sagittal-tracking", "--set", "initial.q_deg=[nan, 0]"], "finite"),
    (["run", "sagittal-tracking", "--set", "initial.q_deg=[0, 0, 0]"], "2 finite values"),
    (["run", "sagittal-tracking", "--set", "initial.q_deg=5"], "expected a list"),
    (["run", "sagittal-tracking", "--set", "gains.stiffness=[1]"], "stiffness"),
    (["run", "sagittal-tracking", "--set", "gains.adaptation_gain=1e12"], "expected a list"),
    (["run", "sagittal-tracking", "--set", "controller=nope"], "nope"),
    (["run", "knee-sim", "--set", "initial.q_rad=1e9"], "outside its range"),
    (["run", "knee-sim", "--set", "initial.q_rad=-10"], "outside its range"),
    (["run", "knee-sim", "--set", "initial.theta=[1, 2]"], "theta"),
    (["run", "squat", "--set", "force.kp=1e6"], "kp"),
    (["run", "squat", "--set", "knee.theta3_reading=grad"], "allowed: rad, deg"),
    (["run", "squat", "--set", "knee.theta_max=-1"], "theta_max"),
    (["run", "squat", "--set", "knee.theta0=carried"],
     "knee.theta0 = 'carried' (allowed: cad, payload)"),
    (["run", "knee-regulation", "--set", "knee.theta0=CAD"], "allowed: cad, payload"),
    (["run", "squat", "--set", "knee.theta0=1"], "knee.theta0"),
    (["run", "stand-pi-step", "--set", "metrics_start_s=5"], "metrics_start_s"),
    (["run", "stand-pi-step", "--set", "controller_rate_hz=3000"], "does not divide"),
    (["run", "squat", "--set", "plant_rate_hz=7"], "does not divide"),
    (["run", "squat", "--set", "leg_file=/dev/zero"], "not a regular file"),
    (["run", "squat", "--set", "actuator_file=/dev/zero"], "not a regular file"),
    (["run", "squat", "--set", "actuator_file=missing.toml"], "cannot read file"),
    (["run", "squat", "--batch", "missing.csv"], "cannot read batch file"),
    (["run", "squat", "--batch", "/dev/zero"], "not a regular file"),
    (["run", "squat", "--batch", "/"], "a directory"),
    (["run", "squat", "--batch", "x.csv", "--set", "seed=2"], "put every override"),
    (["run", "squat", "--out", "/proc/adaptleg-cannot"], "cannot create it"),
    # options that would change nothing, or mean the opposite of what they say (issue 31)
    (["run", "squat", "--set", "lab.profile_file=lab.toml"], "with realism = 'ideal'"),
    (["model", "--float32"], "--float32 goes with --emit-c"),
    (["model", "--urdf", _SHIPPED_URDF, "--payload-kg", "5"], "not --urdf"),
    (["model", "--urdf", _SHIPPED_URDF, "--leg", "leg.toml"], "not --urdf"),
    (["compare", "squat", "--controllers", "", "--samples", "1"], "names none"),
    (["compare", "squat", "--controllers", ",", "--samples", "1"], "names none"),
    (["emulate", "squat", "--inject", "cut_at_s=nan"], "must be a finite number >= 0"),
    (["emulate", "squat", "--inject", "cut_at_s=-1"], "must be a finite number >= 0"),
    (["emulate", "squat", "--inject", "stuck_knee_encoder_at_s=inf"], "finite number >= 0"),
    (["run", "squat", "--set", "seed=99999999999999999999"], "TOML's 64 bits"),
    (["run", "squat", "--set", "seed=-99999999999999999999"], "expected an integer >= 0"),
]  # fmt: skip

# A push scenario shorter than its first push, or a push before the start (issue 31).
for _name in ("sagittal-regulation-push", "sagittal-tracking-push", "knee-regulation-push"):
    OPTION_CASES += [
        (["run", _name, "--set", "duration_s=0.5"], "every push starts after the run"),
        (["run", _name, "--set", "pushes.starts_s=[-1.0]", "--set", "pushes.directions=['+x']"],
         "a push before the run starts"),
    ]  # fmt: skip

# Every scenario refuses the same classes of value for the keys it shares.
for _name in SCENARIOS:
    OPTION_CASES += [
        (["run", _name, "--set", "duration_s=0"], "duration_s"),
        (["run", _name, "--set", "duration_s=-1"], "duration_s"),
        (["run", _name, "--set", "duration_s=nan"], "expected a finite number"),
        (["run", _name, "--set", "duration_s=inf"], "expected a finite number"),
        (["run", _name, "--set", "duration_s=[1]"], "expected a number"),
        (["run", _name, "--set", "plant_rate_hz=0"], "plant_rate_hz"),
        (["run", _name, "--set", "plant_rate_hz=-100"], "plant_rate_hz"),
        # runs that could not measure what they report, or would not end (issue 31)
        (["run", _name, "--set", "plant_rate_hz=1e12"], "allowed: up to 1e+06 Hz"),
        (["run", _name, "--set", "duration_s=1e9"], "plant steps (allowed: up to 1e+09)"),
        (["run", _name, "--set", "duration_s=1e-7"], "duration_s = 1e-07"),
        (["run", _name, "--set", "engine=fast"], "engine"),
        (["run", _name, "--set", "nokey=1"], "unknown key"),
        (["run", _name, "--set", "seed=-1"], "seed"),
        (["run", _name, "--set", "seed=1.5"], "seed"),
        (["run", _name, "--set", "seed=99999999999999999999"], "seed"),
        (["show", _name, "--set", "duration_s=nan"], "expected a finite number"),
        (["show", _name, "--set", "nokey=1"], "unknown key"),
    ]


@pytest.mark.parametrize(
    ("argv", "fragment"), OPTION_CASES, ids=[" ".join(a) for a, _ in OPTION_CASES]
)
def test_cli_refuses_with_one_line_and_writes_nothing(
    argv, fragment, tmp_path, monkeypatch, capsys
):
    code, err, left = _cli(argv, tmp_path, monkeypatch, capsys)
    assert code == 2, err
    _assert_one_line_error(err, fragment)
    assert left == []


# --- batch files ----------------------------------------------------------------------------------

BATCH_CASES = {
    "binary": (b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe", "not a CSV text file"),
    "nul bytes": (b"payload_lb\n\x00\x00\n", "expected a number"),
    "empty": (b"", "needs a header"),
    "header only": (b"payload_lb\n", "needs a header"),
    "duplicate column": (b"payload_lb,payload_lb\n20,45\n", "names 'payload_lb' twice"),
    "ragged row": (b"payload_lb,seed\n20\n", "line 2 has 1 cells"),
    "unknown key": (b"payloadlb\n20\n", "did you mean"),
    "bad value": (b"payload_lb\nheavy\n", "expected a number"),
    "out of range": (b"payload_lb\n200\n", "payload_lb"),
}


@pytest.mark.parametrize("case", list(BATCH_CASES))
def test_bad_batch_files_are_refused(case, tmp_path, monkeypatch, capsys):
    content, fragment = BATCH_CASES[case]
    (tmp_path / "batch.csv").write_bytes(content)
    code, err, left = _cli(["run", "squat", "--batch", str(tmp_path / "batch.csv")], tmp_path,
                           monkeypatch, capsys)  # fmt: skip
    if case == "out of range":  # found when the variant runs (in the parent, first)
        assert code == 2 and "Traceback" not in err
    else:
        assert code == 2, err
        _assert_one_line_error(err, fragment)
    assert left == []


@pytest.mark.parametrize(
    "content",
    [b"\xef\xbb\xbfpayload_lb,duration_s\n20,1\n", b"payload_lb,duration_s\n20,1\n\n\n",
     b"payload_lb,duration_s\n\n20,1\n"],
    ids=["Excel byte-order mark", "trailing blank lines", "blank line inside"],
)  # fmt: skip
def test_harmless_batch_file_forms_are_accepted(content, tmp_path):
    from adaptleg.studies.batch import read_batch_file

    (tmp_path / "batch.csv").write_bytes(content)
    assert read_batch_file(tmp_path / "batch.csv") == [{"payload_lb": 20, "duration_s": 1}]


# --- output directories --------------------------------------------------------------------------


def test_out_through_a_regular_file_is_refused_before_running(tmp_path, monkeypatch, capsys):
    (tmp_path / "work").mkdir()
    (tmp_path / "work" / "afile").write_text("")
    monkeypatch.chdir(tmp_path / "work")
    assert main(["run", "knee-sim", "--out", "afile/sub", "--no-plots"]) == 2
    _assert_one_line_error(capsys.readouterr().err, "afile is a file")


def test_an_existing_out_is_refused_before_running(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "taken").mkdir()
    assert main(["run", "knee-sim", "--out", "taken", "--no-plots"]) == 2
    _assert_one_line_error(capsys.readouterr().err, "exists already")
    assert list((tmp_path / "taken").iterdir()) == []


def test_concurrent_default_names_never_collide(tmp_path):
    """Claims made in the same second get distinct names (the run names' 1 s resolution)."""
    from adaptleg.simulation.run_directory import claimed_directory

    with (claimed_directory(None, "x") as a, claimed_directory(None, "x") as b,
          claimed_directory(None, "x") as c):  # fmt: skip
        assert len({a, b, c}) == 3
        assert all(p.is_dir() for p in (a, b, c))
    assert not any(p.exists() for p in (a, b, c))  # never written: the claims are removed


def test_same_out_twice_the_second_is_refused_at_once(tmp_path):
    from adaptleg.errors import ConfigurationError
    from adaptleg.simulation.run_directory import claimed_directory

    with (
        claimed_directory(tmp_path / "out"),
        pytest.raises(ConfigurationError, match="exists"),
        claimed_directory(tmp_path / "out"),
    ):
        pass


# --- runs that diverge ---------------------------------------------------------------------------

DIVERGING = [
    (["run", "sagittal-tracking", "--set", "plant_rate_hz=7"], "singular angle"),
    (["run", "sagittal-tracking", "--set", "plant_rate_hz=50", "--set", "duration_s=3"],
     "diverged at t ="),
]  # fmt: skip


@pytest.mark.parametrize(("argv", "fragment"), DIVERGING)
def test_a_diverged_run_exits_3_says_so_and_keeps_its_record(argv, fragment, tmp_path, monkeypatch,
                                                             capsys):  # fmt: skip
    import json
    import warnings

    with warnings.catch_warnings():  # numpy's overflow warnings of its metrics are no message
        warnings.simplefilter("error", RuntimeWarning)
        code, err, _ = _cli([*argv, "--out", "r", "--no-plots"], tmp_path, monkeypatch, capsys)
    assert code == 3, err
    _assert_one_line_error(err, fragment)
    metrics = json.loads((tmp_path / "work" / "r" / "metrics.json").read_text())["metrics"]
    assert metrics["run.diverged"]["value"] is True
    assert math.isfinite(metrics["run.diverged_at_s"]["value"])


def test_a_diverged_run_never_passes_its_criterion():
    run = adaptleg.run("sagittal-tracking", plant_rate_hz=7.0)
    from adaptleg.scenarios import get_scenario

    assert run.metrics["run.diverged"].value
    values = {k: m.value for k, m in run.metrics.items()}
    assert get_scenario("sagittal-tracking").passed(values) is False


# --- the Python API ------------------------------------------------------------------------------


def _api_cases():
    from adaptleg import SagittalLeg
    from adaptleg.control.force_pi import make_force_pi_params
    from adaptleg.control.knee_adaptive import make_knee_adaptive_params

    leg = SagittalLeg.thor()
    knee = make_knee_adaptive_params(leg.parameters.knee_actuator)
    pi = make_force_pi_params(0.6, 0.5)
    cases = {
        "from_file(None)": lambda: SagittalLeg.from_file(None),
        "from_file(5)": lambda: SagittalLeg.from_file(5),
        "from_file(/dev/zero)": lambda: SagittalLeg.from_file("/dev/zero"),
        "thor(payload_kg='5')": lambda: SagittalLeg.thor(payload_kg="5"),
        "thor(payload_kg=-1)": lambda: SagittalLeg.thor(payload_kg=-1.0),
        "thor(payload_kg=nan)": lambda: SagittalLeg.thor(payload_kg=math.nan),
        "thor(payload_kg=1e9)": lambda: SagittalLeg.thor(payload_kg=1e9),
        "thor(payload_kg=True)": lambda: SagittalLeg.thor(payload_kg=True),
        "with_payload(None)": lambda: leg.with_payload(None),
        "SagittalLeg(dict)": lambda: SagittalLeg({}),
        "run(nope)": lambda: adaptleg.run("nope"),
        "run(nokey)": lambda: adaptleg.run("squat", nokey=1),
        "run(payload text)": lambda: adaptleg.run("squat", payload_lb="x"),
        "run(duration nan)": lambda: adaptleg.run("squat", duration_s=math.nan),
        "run(q0 numpy nan)": lambda: adaptleg.run("sagittal-tracking",
                                                   {"initial.q_deg": np.array([np.nan, 0.0])}),
        "hybrid_setup(knee-sim)": lambda: adaptleg.hybrid_setup("knee-sim"),
        "knee period 0": lambda: adaptleg.KneeAdaptiveController(knee, 0.0, (1, 1, 1), 0.0),
        "knee period -1": lambda: adaptleg.KneeAdaptiveController(knee, 0.0, (1, 1, 1), -1.0),
        "knee period nan": lambda: adaptleg.KneeAdaptiveController(knee, 0.0, (1, 1, 1), math.nan),
        "knee period inf": lambda: adaptleg.KneeAdaptiveController(knee, 0.0, (1, 1, 1), math.inf),
        "knee theta0 size": lambda: adaptleg.KneeAdaptiveController(knee, 0.0, (1, 1), 1e-2),
        "PI with knee gains": lambda: adaptleg.ForcePIController(knee, 1e-3),
        "PI kp nan": lambda: adaptleg.ForcePIController(pi._replace(kp=math.nan), 1e-3),
        "PI input list": lambda: adaptleg.ForcePIController(pi, 1e-3).step([1.0], 2.0),
        "PI input words": lambda: adaptleg.ForcePIController(pi, 1e-3).step("fast", 2.0),
        "PI input None": lambda: adaptleg.ForcePIController(pi, 1e-3).step(None, 2.0),
        "PI input array": lambda: adaptleg.ForcePIController(pi, 1e-3).step(np.zeros(2), 2.0),
        "Task period 0": lambda: adaptleg.Scheduler(_knee_plant(leg),
                                                    [adaptleg.Task(0.0, lambda t: None)]),
        "Task period not dividing": lambda: adaptleg.Scheduler(
            _knee_plant(leg), [adaptleg.Task(1.5e-4, lambda t: None)]),
        # gains of the wrong type, and initial states that are not finite (issue 31)
        **{f"make_force_pi_params(kp={v!r})": (lambda v=v: make_force_pi_params(v, 0.5))
           for v in ("a", "0.6", None, True, 1j, [0.6], np.ma.masked)},
        **{f"make_force_pi_params(ki={v!r})": (lambda v=v: make_force_pi_params(0.6, v))
           for v in ("a", None, False, 2j)},
        **{f"AIVSDE r0={v!r}": (lambda v=v: adaptleg.AIVSDEEstimator(_aivsde(), v, 1e-3))
           for v in (math.nan, math.inf, "0", None)},
        "AIVSDE k_r0=nan": lambda: adaptleg.AIVSDEEstimator(_aivsde(), 0.0, 1e-3, math.nan),
        **{f"knee q0={v!r}": (lambda v=v: adaptleg.KneeAdaptiveController(knee, v, (1, 1, 1),
                                                                           1e-2))
           for v in (math.nan, math.inf, "0.1", None)},
        "knee theta0 nan": lambda: adaptleg.KneeAdaptiveController(knee, 0.0, (1, math.nan, 1),
                                                                   1e-2),
        "knee dq0 inf": lambda: adaptleg.KneeAdaptiveController(knee, 0.0, (1, 1, 1), 1e-2,
                                                                math.inf),
        "scheduler duration half a step": lambda: adaptleg.Scheduler(
            _knee_plant(leg), [adaptleg.Task(1e-4, lambda t: None)]).run(0.5e-4),
    }  # fmt: skip
    return cases


def _aivsde():
    from adaptleg.estimation.aivsde import make_aivsde_params

    return make_aivsde_params(10.0, 20.0, 5.0, 0.1, 1.0)


def _knee_plant(leg):
    description = adaptleg.load_leg_description()
    arm = description.sagittal.knee_actuator
    return adaptleg.Plant(adaptleg.FixedShinKnee(description.knee_model, arm, 9.81), [0.0, 0.0],
                          1e-4, 1)  # fmt: skip


API_CASES = list(_api_cases())


@pytest.mark.parametrize("case", API_CASES)
def test_api_refuses_with_a_one_line_error(case):
    with pytest.raises(AdaptLegError) as info:
        _api_cases()[case]()
    assert "\n" not in str(info.value) and str(info.value)


# Gains changed after they were made (``._replace``), into the object that runs them: each ruled
# field of each gains class broken in each way its check refuses, and a fixed-size vector given
# one value too many (issue 31). The object must refuse it in one line naming the field.
_BREAKERS = {
    "positive": (0.0, -1.0, math.nan, math.inf, "1"),
    "non_negative": (-1.0, math.nan, math.inf, None),
    "finite": (math.nan, math.inf, None),
    "bound": (0.0, -1.0, math.nan),
    "negative": (0.0, 1.0, math.nan),
    "sign": (0.0, 2.0, math.nan),
    "flag": (1, "yes", None),
    "limit": (math.nan, None),
}
_DT = 1e-3


def _gains_objects():
    """label -> (gains as made, the object built from gains like them)."""
    from adaptleg import SagittalLeg
    from adaptleg.control.ankle_pid import make_ankle_pid_params
    from adaptleg.control.force_adppi import make_adppi_params
    from adaptleg.control.force_mrac import make_mrac_params
    from adaptleg.control.force_pi import make_force_pi_params
    from adaptleg.control.knee_adaptive import make_knee_adaptive_params
    from adaptleg.control.reference_model import make_reference_params
    from adaptleg.control.sagittal_adaptive import make_sagittal_adaptive_params
    from adaptleg.estimation.filters import make_low_pass_params

    leg = SagittalLeg.thor()
    sagittal = make_sagittal_adaptive_params(leg.parameters)

    def sagittal_controller(gains):
        return adaptleg.SagittalAdaptiveController(gains, [0.0, -0.1], leg.theta_star(), _DT)

    return {
        "force_pi": (make_force_pi_params(0.6, 0.5, kp_slope=0.01, kp_max=2.0),
                     lambda g: adaptleg.ForcePIController(g, _DT)),
        "ankle_pid": (make_ankle_pid_params(1.0, 0.5, 0.01),
                      lambda g: adaptleg.AnklePIDController(g, _DT)),
        "adppi": (make_adppi_params(0.6, 0.5, -50.0, 20.0),
                  lambda g: adaptleg.ForceADPPIController(g, _DT)),
        "mrac": (make_mrac_params(-50.0, 50.0, 1.0, 1.0),
                 lambda g: adaptleg.ForceMRACController(g, _DT)),
        "reference": (make_reference_params(10.0, 0.9, 5.0, 2),
                      lambda g: sagittal_controller(sagittal._replace(reference=g))),
        "knee": (make_knee_adaptive_params(leg.parameters.knee_actuator),
                 lambda g: adaptleg.KneeAdaptiveController(g, -0.3, (0.9, -45.0, 1.9), _DT)),
        "sagittal": (sagittal, sagittal_controller),
        "aivsde": (_aivsde(), lambda g: adaptleg.AIVSDEEstimator(g, 0.0, _DT)),
        "low_pass": (make_low_pass_params(20.0), lambda g: adaptleg.LowPassFilter(g, _DT)),
    }  # fmt: skip


def _gains_cases():
    from adaptleg.control import gain_checks

    for label, (gains, _) in _gains_objects().items():
        fields, _ = gain_checks._RULES[type(gains)]
        for name, rule in fields.items():
            for bad in _BREAKERS.get(getattr(rule.check, "__name__", ""), (None,)):
                yield f"{label}.{name}={bad!r}"
            if isinstance(rule.size, int) and rule.size != gain_checks.ANY_SIZE:
                yield f"{label}.{name}:size+1"


GAINS_CASES = list(_gains_cases())


@pytest.fixture(scope="module")
def gains_objects():
    return _gains_objects()


@pytest.mark.parametrize("case", GAINS_CASES)
def test_objects_refuse_gains_changed_after_they_were_made(case, gains_objects):
    from adaptleg.control import gain_checks

    label, rest = case.split(".", 1)
    gains, build = gains_objects[label]
    name = rest.split("=")[0].split(":")[0]
    if rest.endswith(":size+1"):
        bad = np.ones(gain_checks._RULES[type(gains)][0][name].size + 1)
    else:
        bad = next(b for b in _BREAKERS.get(
            getattr(gain_checks._RULES[type(gains)][0][name].check, "__name__", ""), (None,))
            if f"{name}={b!r}" == rest)  # fmt: skip
    build(gains)  # as made: accepted
    with pytest.raises(AdaptLegError) as refused:
        build(gains._replace(**{name: bad}))
    message = str(refused.value)
    assert "\n" not in message and f"{name}" in message.split(":")[0], message


def test_there_are_at_least_200_cases():
    total = len(OPTION_CASES) + len(BATCH_CASES) + len(DIVERGING) + len(API_CASES)
    assert total >= 200, total
    assert len(GAINS_CASES) >= 200, len(GAINS_CASES)


# --- the compiled steps: a period or a measurement that cannot be, counted as a fault ----------

BAD_PERIODS = [math.nan, math.inf, -math.inf, 0.0, -1e-3, 1e6]


def _sagittal_step_with(dt, dq):
    from adaptleg.compiled import spare_state
    from adaptleg.control.sagittal_adaptive import (
        make_sagittal_adaptive_params,
        sagittal_adaptive_step,
        sagittal_initial_state,
    )

    leg = adaptleg.SagittalLeg.thor()
    state = sagittal_initial_state(np.array([0.05, -0.3]), 0.5 * leg.theta_star())
    z = np.zeros(2)
    gains = make_sagittal_adaptive_params(leg.parameters)
    _, new = sagittal_adaptive_step(gains, state, np.array([0.05, -0.3]), dq, z, z, z, dt,
                                    spare_state(state))  # fmt: skip
    return state, new


@pytest.mark.parametrize("dt", BAD_PERIODS)
def test_sagittal_step_counts_a_bad_period_as_a_fault(dt):
    """θ does not move (dt = 1e6 moved it by 461 before) and the fault is counted."""
    state, new = _sagittal_step_with(dt, np.zeros(2))
    assert new.fault_count == 1
    np.testing.assert_array_equal(new.theta, state.theta)
    np.testing.assert_array_equal(new.forces, state.forces)


@pytest.mark.parametrize("velocity", [1e200, -1e300, 1e308])
def test_sagittal_step_counts_an_overflowing_input_as_a_fault(velocity):
    """A finite velocity so large that θ or the forces overflow holds them and counts a fault."""
    state, new = _sagittal_step_with(1e-3, np.array([velocity, 0.0]))
    assert new.fault_count == 1
    np.testing.assert_array_equal(new.theta, state.theta)
    assert np.all(np.isfinite(new.forces))


def _scalar_steps():
    from adaptleg.control.force_mrac import make_mrac_params, mrac_initial_state, mrac_step
    from adaptleg.control.force_pi import (
        force_pi_initial_state,
        force_pi_step,
        make_force_pi_params,
    )
    from adaptleg.estimation.aivsde import aivsde_initial_state, aivsde_step, make_aivsde_params
    from adaptleg.estimation.filters import (
        filter_initial_state,
        low_pass_step,
        make_low_pass_params,
    )

    pi, mrac = force_pi_initial_state(), mrac_initial_state(2200.0)
    aivsde, low_pass = aivsde_initial_state(2200.0), filter_initial_state()
    # (each state is its own step's spare: they hold no arrays)
    return {
        "PI": lambda dt, x: force_pi_step(make_force_pi_params(0.6, 0.5), pi, x, 2200.0, dt, pi),
        "MRAC": lambda dt, x: mrac_step(make_mrac_params(-5.0, 5.0, 1e-4, 1e-4), mrac, x, 2200.0,
                                        dt, mrac),
        "AIVSDE": lambda dt, x: aivsde_step(make_aivsde_params(), aivsde, x, dt, aivsde),
        "low-pass": lambda dt, x: low_pass_step(make_low_pass_params(50.0), low_pass, x, dt,
                                                low_pass),
    }  # fmt: skip


@pytest.mark.parametrize("dt", BAD_PERIODS)
@pytest.mark.parametrize("law", ["PI", "MRAC", "AIVSDE", "low-pass"])
def test_scalar_steps_count_a_bad_period_as_a_fault(law, dt):
    _, new = _scalar_steps()[law](dt, 2210.0)
    assert new.fault_count == 1


def test_mrac_step_counts_an_overflow_as_a_fault():
    """(The PI's output is limited, so a huge error saturates it instead of overflowing.)"""
    output, new = _scalar_steps()["MRAC"](1e-3, 1e308)
    assert new.fault_count == 1 and math.isfinite(output)


def test_knee_step_counts_bad_periods_and_overflow_as_faults():
    from adaptleg.compiled import spare_state
    from adaptleg.control.knee_adaptive import (
        knee_adaptive_step,
        knee_initial_state,
        make_knee_adaptive_params,
    )

    gains = make_knee_adaptive_params(adaptleg.SagittalLeg.thor().parameters.knee_actuator)
    state = knee_initial_state(-0.3, (0.9, -45.0, 1.9))
    for dt, dq2 in [*((d, 0.1) for d in BAD_PERIODS), (1e-2, 1e305)]:
        force, new = knee_adaptive_step(gains, state, 0.0, -0.3, 0.0, dq2, np.zeros(2), -0.2, 0.0,
                                        0.0, dt, spare_state(state))  # fmt: skip
        assert new.fault_count == 1, dt
        np.testing.assert_array_equal(new.theta, state.theta)
        assert force == state.force


SHOWN = [(argv, fragment) for argv, fragment in OPTION_CASES
         if argv[0] == "run" and len(argv) == 4 and argv[2] == "--set"]  # fmt: skip


@pytest.mark.parametrize(("argv", "fragment"), SHOWN, ids=[" ".join(a) for a, _ in SHOWN])
def test_show_validates_exactly_as_run(argv, fragment, tmp_path, monkeypatch, capsys):
    """``show NAME --set ...`` refuses what ``run`` refuses, with the same line."""
    run_code, run_err, _ = _cli(argv, tmp_path / "run", monkeypatch, capsys)
    show_code, show_err, _ = _cli(["show", *argv[1:]], tmp_path / "show", monkeypatch, capsys)
    assert (show_code, show_err) == (run_code, run_err)


@pytest.mark.parametrize("what", ["--urdf", "--actuators"])
@pytest.mark.parametrize("kind", ["fifo", "device", "directory"])
def test_a_leg_file_that_is_no_regular_file_is_refused_at_once(what, kind, tmp_path):
    """A FIFO would block the URDF's or the struts' reader forever, a device never end: both
    refused in one line before anything reads them (run in a process of its own, bounded)."""
    import os
    import subprocess
    import sys

    pytest.importorskip("pinocchio")
    legs = Path(adaptleg.__file__).parent / "data" / "legs"
    path = {"fifo": tmp_path / "pipe", "device": Path("/dev/urandom"), "directory": tmp_path}[kind]
    if kind == "fifo":
        os.mkfifo(path)
    files = {"--urdf": str(legs / "thor_sagittal.urdf"),
             "--actuators": str(legs / "thor_sagittal_actuators.toml")}  # fmt: skip
    files[what] = str(path)
    done = subprocess.run([sys.executable, "-m", "adaptleg", "model", "--urdf", files["--urdf"],
                           "--actuators", files["--actuators"]],
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert str(path) in lines[0] and "cannot read file" in lines[0]


@pytest.mark.parametrize("value, shown", [
    (np.float64(-1.0), "kp = -1.0:"), (np.array(-2.0), "kp = -2.0:"),
    (np.int64(-3), "kp = -3:"), (np.ma.masked, "kp = masked:"), ("a", "kp = 'a':"),
])  # fmt: skip
def test_a_refused_gain_is_shown_as_typed_not_as_numpys_repr(value, shown):
    from adaptleg.control.force_pi import make_force_pi_params

    with pytest.raises(AdaptLegError) as info:
        make_force_pi_params(value, 0.5)
    assert str(info.value).startswith(shown) and "np." not in str(info.value)


_INERTIAL = ('<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" '
             'iyz="0"/></inertial>')


def _urdf(links: str, joints: list[tuple[str, str]]) -> str:
    body = "".join(f'<link name="{n}">{_INERTIAL}</link>' for n in links)
    body += "".join(f'<joint name="j{i}" type="revolute"><parent link="{p}"/><child link="{c}"/>'
                    '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
                    "</joint>" for i, (p, c) in enumerate(joints))  # fmt: skip
    return f'<robot name="bad">{body}</robot>'


@pytest.mark.parametrize("text, says", [
    (_urdf("ab", [("a", "b"), ("b", "a")]), "not a valid tree"),  # a cycle: no root
    (_urdf("abc", [("a", "c"), ("b", "c")]), "Two root links found"),  # a link with two parents
    ("<robot name='x'><link name='a'>", "cannot read the URDF"),  # cut short
])  # fmt: skip
def test_a_urdf_that_is_no_tree_is_one_line_of_ours(text, says, tmp_path):
    """urdfdom prints its own reason on the process's stderr: it becomes part of our one line
    (exit 2), nothing else is printed (``adaptleg model --urdf``, in a process of its own)."""
    import subprocess
    import sys

    pytest.importorskip("pinocchio")
    urdf = tmp_path / "bad.urdf"
    urdf.write_text(text)
    done = subprocess.run([sys.executable, "-m", "adaptleg", "model", "--urdf", str(urdf)],
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 2
    _assert_one_line_error(done.stderr, says)


@pytest.mark.parametrize("key", ["leg_file", "actuator_file"])
def test_toml_nested_deeper_than_its_parser_goes_is_one_line(key, tmp_path, monkeypatch, capsys):
    """A parameter file of 2,000 nested arrays: "not valid TOML", not a RecursionError; a
    --set value that deep is echoed cut to a line a person reads."""
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * 2000 + "]" * 2000 + "\n")
    code, err, left = _cli(["run", "squat", "--set", f"{key}={deep}"], tmp_path, monkeypatch,
                           capsys)  # fmt: skip
    assert code == 2 and left == []
    _assert_one_line_error(err, "nested too deeply")
    code, err, _ = _cli(["run", "squat", "--set", "duration_s=" + "[" * 2000 + "]" * 2000],
                        tmp_path / "again", monkeypatch, capsys)  # fmt: skip
    assert code == 2 and len(err) < 200
    _assert_one_line_error(err, "(4002 characters)")


def _edited_shipped_urdf(tmp_path, pattern: str, replacement: str) -> Path:
    import re

    text = Path(_SHIPPED_URDF).read_text()
    edited, count = re.subn(pattern, replacement, text, count=1)
    assert count == 1
    path = tmp_path / "edited.urdf"
    path.write_text(edited)
    return path


@pytest.mark.parametrize("pattern, replacement, says", [
    (r'<mass value="2.25"/>', '<mass value="-2.25"/>', "mass -2.25 kg"),
    (r'<mass value="2.25"/>', '<mass value="1e400"/>', "mass [1e400] is not a float"),
    (r'<mass value="2.25"/>', '<mass value="nan"/>', "mass [nan] is not a float"),
    (r'ixx="[^"]*"', 'ixx="5.0"', "each at most the sum of the other two"),
    (r'ixx="[^"]*"', 'ixx="-0.5"', "principal moments"),
    (r'<axis xyz="[^"]*"/>', '<axis xyz="0 0 0"/>', "a joint moves no mass"),
    (r'type="revolute"', 'type="fixed"', None),  # one joint left: still a leg
    (r'lower="([^"]*)" upper="([^"]*)"', r'lower="\2" upper="\1"',
     "has limits lower = 0.785398, upper = -0.785398 (allowed: lower <= upper)"),
    (r'lower="[^"]*"', 'lower="nan"', "lower value (nan) is not a valid float"),
])  # fmt: skip
def test_a_urdf_no_rigid_body_could_be_is_refused(pattern, replacement, says, tmp_path):
    """Physically impossible inertial data or a joint that moves nothing: one line naming the
    joint's body and what is allowed (it was a massless link, or a divergence later)."""
    pytest.importorskip("pinocchio")
    from adaptleg.models.urdf_leg import UrdfLeg

    path = _edited_shipped_urdf(tmp_path, pattern, replacement)
    if says is None:
        assert UrdfLeg.from_urdf(path).n == 1
        return
    with pytest.raises(AdaptLegError) as info:
        UrdfLeg.from_urdf(path)
    assert says in str(info.value) and "\n" not in str(info.value)


def test_a_urdf_without_a_movable_joint_is_refused(tmp_path):
    pytest.importorskip("pinocchio")
    from adaptleg.models.urdf_leg import UrdfLeg

    text = Path(_SHIPPED_URDF).read_text().replace('type="revolute"', 'type="fixed"')
    path = tmp_path / "rigid.urdf"
    path.write_text(text)
    with pytest.raises(AdaptLegError, match="no movable joint"):
        UrdfLeg.from_urdf(path)


_DATA = Path(adaptleg.__file__).parent / "data"
_IMPLAUSIBLE = [  # (file, scenario key, text, replacement, what the one line says)
    ("thor_leg.toml", "leg_file", "length_m = 0.4354", "length_m = 1e-300",
     "shin.length_m: got 1e-300 (allowed: a number in [0.001, 10])"),
    ("thor_leg.toml", "leg_file", "mass_kg = 2.25", "mass_kg = 1e300",
     "shin.mass_kg: got 1e+300 (allowed: a number in [0.001, 10000])"),
    ("thor_leg.toml", "leg_file", "y1_mm", "y1_mm = 1e300 #", "a number in [-10000, 10000]"),
    ("thor_actuator.toml", "actuator_file", "continuous_current_a = 6.0",
     "continuous_current_a = 20.0", "got 20, above peak_current_a = 12"),
    ("thor_actuator.toml", "actuator_file", "peak_time_s = 2.0", "peak_time_s = 1e-300",
     "drive.peak_time_s: got 1e-300 (allowed: a number in [0.001, 10000])"),
    ("thor_actuator.toml", "actuator_file", "peak_time_s = 2.0", "peak_time_s = -2.0",
     "drive.peak_time_s: got -2.0 (allowed: a number in [0.001, 10000])"),
    ("thor_actuator.toml", "actuator_file", "peak_time_s = 2.0\n", "\n",
     "drive.peak_time_s"),
    ("thor_actuator.toml", "actuator_file", "current_bandwidth_hz = 0.0",
     "current_bandwidth_hz = 1e-300", "a number in [1, 1e+06] or 0"),
    ("thor_actuator.toml", "actuator_file", "lead_mm = 2.0", "lead_mm = 1e-300",
     "ball_screw.lead_mm: got 1e-300 (allowed: a number in [0.1, 100])"),
    ("legs/thor_sagittal_actuators.toml", "actuators_file", "lead_mm = 2.0", "lead_mm = 1e-300",
     "lead_mm = 1e-300 (allowed: a number in [0.1, 100])"),
    ("legs/thor_sagittal_actuators.toml", "actuators_file", "point_b_mm = [60.438, 379.157, 0.0]",
     "point_b_mm = [98.101, 746.472, 0.0]",  # the thigh's pivot at q = 0
     "mm apart (allowed: pivots at least 1 mm apart at every angle)"),
    ("legs/thor_sagittal_actuators.toml", "actuators_file", "point_b_mm = [60.438, 379.157, 0.0]",
     "point_b_mm = [196.202, 1057.544, 0.0]", "its moment arm reaches 0"),  # radial at q = 0
    ("legs/thor_sagittal_actuators.toml", "actuators_file", "point_a_mm = [98.101, 311.072, 0.0]",
     "point_a_mm = [1e300, 311.072, 0.0]", "each a number in [-10000, 10000]"),
]


@pytest.mark.parametrize("file, key, text, replacement, says", _IMPLAUSIBLE)
def test_an_implausible_leg_actuator_or_strut_is_refused_where_it_is_written(
        file, key, text, replacement, says, tmp_path):
    """The plausibility ranges (``parameter_schema``: written once) on the leg file, the actuator
    file and a URDF leg's strut sidecar: a typo's 1e-300 or 1e300 (it overflowed in ``show``, or
    divided by nothing later), a drive's continuous current above its peak, struts whose pivots
    coincide or whose moment arm crosses zero: one line that names the field, before any run."""
    scenario = "urdf-sagittal-tracking" if key == "actuators_file" else "squat"
    if scenario.startswith("urdf"):
        pytest.importorskip("pinocchio")
    shipped = (_DATA / file).read_text(encoding="utf-8")
    assert text in shipped
    edited = tmp_path / Path(file).name
    edited.write_text(shipped.replace(text, replacement, 1), encoding="utf-8")
    with pytest.raises(AdaptLegError) as refused:
        adaptleg.run(scenario, duration_s=0.01, **{key: str(edited)})
    assert says in str(refused.value) and "\n" not in str(refused.value)
