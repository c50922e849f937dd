"""The top-level workflow: ``adaptleg.scenario_names()``, ``adaptleg.run``, ``Run.save``."""

import json

import numpy as np
import pytest

import adaptleg
from adaptleg.cli import main


def test_scenario_names_lists_every_registered_name_before_and_after_importing_the_package():
    """The function and the imported package both list the scenarios, the thesis's order; the
    package is a plain module (no callable-module trick)."""
    listed = adaptleg.scenario_names()
    import adaptleg.scenarios as package

    assert adaptleg.scenario_names() == listed == package.scenario_names()
    assert listed[0] == "sagittal-tracking" and "squat" in listed
    assert type(package) is type(adaptleg) and not callable(package)


def test_run_returns_a_run_with_typed_metadata():
    """Keyword and dotted settings both reach the configuration; the layout is typed."""
    run = adaptleg.run("knee-sim", {"gains.zeta": 1.0}, duration_s=1.0)
    assert isinstance(run, adaptleg.Run)
    assert run.config["duration_s"] == 1.0 and run.time_s[-1] == pytest.approx(1.0)
    assert run.layout.joints == ("knee",) and run.layout.theta == ("theta_1", "theta_2", "theta_3")
    assert run.metrics["knee.max_abs_position_error"].unit == "deg"


def test_numpy_and_tuple_settings_are_accepted():
    """A θ(0) given as a numpy array or a tuple is the same setting as the list."""
    theta = [0.9, -45.0, 1.9]
    runs = [adaptleg.run("knee-sim", {"initial.theta": v}, duration_s=0.2)
            for v in (theta, tuple(theta), np.array(theta))]  # fmt: skip
    for other in runs[1:]:
        np.testing.assert_array_equal(other.signals["theta_2"], runs[0].signals["theta_2"])


def test_bad_settings_are_one_line_errors():
    """An unknown scenario or key, or a value of the wrong type."""
    for call, message in (
        (lambda: adaptleg.run("no-such"), "scenario='no-such': not a scenario"),
        (lambda: adaptleg.run("knee-sim", payload=3), "unknown key 'payload'"),
        (lambda: adaptleg.run("knee-sim", duration_s="long"), "duration_s: got 'long'"),
    ):
        with pytest.raises(adaptleg.ConfigurationError, match=message) as info:
            call()
        assert "\n" not in str(info.value)


def test_save_writes_what_the_cli_writes(tmp_path):
    """Run.save and `adaptleg run` give the same metrics and the same files."""
    adaptleg.run("knee-sim", duration_s=0.5).save(tmp_path / "api")
    assert main(["run", "knee-sim", "--set", "duration_s=0.5", "--out", str(tmp_path / "cli")]) == 0
    files = sorted(p.name for p in (tmp_path / "api").iterdir())
    assert files == sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert "position_tracking.png" in files
    documents = [json.loads((tmp_path / d / "metrics.json").read_text()) for d in ("api", "cli")]
    assert documents[0] == documents[1]
    with pytest.raises(adaptleg.ConfigurationError, match="exists already"):
        adaptleg.run("knee-sim", duration_s=0.1).save(tmp_path / "api")


def test_the_package_shows_the_workflow():
    """dir(adaptleg) lists the workflow's names, no numpy or private kernels."""
    names = dir(adaptleg)
    assert "np" not in names and not any(n.startswith("_") and n != "__version__" for n in names)
    for name in ("SagittalLeg", "SagittalAdaptiveController", "run", "scenario_names", "Run"):
        assert name in names and getattr(adaptleg, name) is not None
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        adaptleg.nothing  # noqa: B018
