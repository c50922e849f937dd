"""Registries: a controller added by one registration is run, listed and compared by name."""

import numpy as np
import pytest

from adaptleg.control.sagittal_variants import SAGITTAL_CONTROLLERS, SagittalSetup, thesis_variant
from adaptleg.errors import ConfigurationError
from adaptleg.registry import Registry
from adaptleg.scenarios import get_scenario


def test_names_in_order_duplicates_refused_unknown_is_one_line():
    """Registration order is kept; a second registration of a name and an unknown name fail."""
    registry: Registry[int] = Registry("thing", key="choice")
    registry.register("b")(2)
    registry.register("a")(1)
    assert registry.names() == ("b", "a") and registry.get("a") == 1
    with pytest.raises(ValueError, match="registered twice"):
        registry.register("a")(3)
    with pytest.raises(ConfigurationError, match=r"choice='c': not a thing \(allowed: b, a\)"):
        registry.get("c")


def test_a_registered_sagittal_controller_runs_by_name():
    """A user's controller (here: the thesis's law from θ*·0.9, no adaptation of the gravity
    terms) is one registration: the scenarios list it and run it with controller=NAME."""

    def half_adaptive(nominal, plant, gamma, start):
        gains = gamma.copy()
        gains[6:] = 0.0
        return SagittalSetup(None, False, gains, start)

    thesis_variant("no-gravity-adaptation")(half_adaptive)
    try:
        scenario = get_scenario("sagittal-tracking")
        assert "no-gravity-adaptation" in scenario.controllers
        run = scenario.run({"controller": "no-gravity-adaptation", "duration_s": 0.5})
        theta = np.array([run.signals[f"theta_{i}"] for i in range(1, 11)])
        assert np.ptp(theta[6:], axis=1).max() == 0.0  # the gravity terms stay put
        assert np.ptp(theta[:6], axis=1).max() > 0.0  # the others adapt
    finally:
        SAGITTAL_CONTROLLERS._entries.pop("no-gravity-adaptation")
    assert "no-gravity-adaptation" not in get_scenario("sagittal-tracking").controllers


@pytest.mark.parametrize("overrides, logged_hz", [
    ({"log_rate_hz": 1e9}, 10_000.0),  # ideal: the controller at the plant's 10 kHz
    ({"log_rate_hz": 1e9, "ideal": False}, 1000.0),  # the 1 kHz controller
    ({"log_rate_hz": 100.0}, 100.0),  # what was asked, when it ran
])  # fmt: skip
def test_a_run_records_the_log_rate_it_ran_at(overrides, logged_hz, tmp_path):
    """A log rate above the controller's is clamped to it (every logged sample a controller
    sample): the run's configuration, and the config.toml it writes, say the rate that ran."""
    import adaptleg
    from adaptleg.config import flatten, parse_toml

    run = adaptleg.run("knee-sim", duration_s=0.2, **overrides)
    assert run.config["log_rate_hz"] == logged_hz
    assert np.allclose(np.diff(run.time_s), 1.0 / logged_hz)
    saved = run.save(tmp_path / "run", plots=False)
    written = flatten(parse_toml((saved / "config.toml").read_text(encoding="utf-8")))
    assert written["log_rate_hz"] == logged_hz
