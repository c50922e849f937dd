"""Sweeps: reproducible draws, one row per sample, success judged by the scenario's criterion."""

import json

import pyarrow.parquet as pq
import pytest

from adaptleg.cli import main
from adaptleg.errors import ConfigurationError
from adaptleg.scenarios import get_scenario
from adaptleg.studies.distributions import Distribution
from adaptleg.studies.sweep import (
    default_distributions,
    draw_variants,
    run_sweep,
    sweep_summary,
    sweep_table,
)

SHORT = {"duration_s": 1.0}


@pytest.fixture(scope="module")
def small_sweep():
    return run_sweep("squat", 4, seed=5, fixed=SHORT, workers=1)


def test_defaults_model_printing_variability():
    """Each link's mass and inertia in [0.7, 1.3], CoM ±15 mm, payload 0–80 lb, a noise seed."""
    d = default_distributions(get_scenario("squat").defaults)
    assert d["plant.thigh_mass_scale"] == Distribution("uniform", (0.7, 1.3))
    assert d["plant.shin_com_dy_mm"] == Distribution("uniform", (-15.0, 15.0))
    assert d["payload_lb"] == Distribution("uniform", (0.0, 80.0))
    assert d["seed"].kind == "integers"
    sagittal = default_distributions(get_scenario("sagittal-tracking").defaults)
    assert sagittal["payload_kg"].args[1] == pytest.approx(36.287, abs=1e-3)


def test_draws_are_reproducible_with_the_seed():
    """The same seed draws the same variants; another seed other ones."""
    defaults = get_scenario("squat").defaults
    dists = default_distributions(defaults)
    assert draw_variants(defaults, dists, 10, 3) == draw_variants(defaults, dists, 10, 3)
    assert draw_variants(defaults, dists, 10, 3) != draw_variants(defaults, dists, 10, 4)


def test_adding_a_key_leaves_the_others_draws():
    """Varying one more key does not change what the other keys draw."""
    defaults = get_scenario("squat").defaults
    dists = default_distributions(defaults)
    more = {**dists, "knee.lambda_p_per_s": Distribution("uniform", (0.4, 0.6))}
    base, extended = draw_variants(defaults, dists, 8, 1), draw_variants(defaults, more, 8, 1)
    assert [{k: v[k] for k in base[0]} for v in extended] == base


def test_sweep_rows_and_summary(small_sweep):
    """One row per sample with its draws, metrics and passed; the summary's rate counts them."""
    table = sweep_table(small_sweep)
    assert table.num_rows == 4
    assert {"payload_lb", "plant.thigh_mass_scale", "knee.max_abs_position_error", "passed"} <= set(
        table.column_names
    )
    summary = sweep_summary(small_sweep)
    rate = summary["success"]["rate"]
    assert rate == sum(small_sweep.passed) / 4
    error = summary["metrics"]["knee.max_abs_position_error"]
    assert error["p5"] <= error["median"] <= error["p95"] <= error["worst"] == error["max"]
    assert error["bound"] == 2.0


def test_sweep_sample_equals_the_single_run(small_sweep):
    """A sample's metrics are those of a single run with its drawn values."""
    sample = small_sweep.variants[2]
    single = get_scenario("squat").run({**SHORT, **sample}).metrics
    assert small_sweep.metrics[2]["knee.max_abs_position_error"] == (
        single["knee.max_abs_position_error"].value
    )


def test_whole_number_keys_refuse_fractions():
    """seed drawn from uniform() is refused with what to use instead."""
    defaults = get_scenario("squat").defaults
    with pytest.raises(ConfigurationError, match="integers"):
        draw_variants(defaults, {"seed": Distribution("uniform", (0.0, 9.0))}, 2, 0)


def test_cli_sweep_writes_its_directory(tmp_path, capsys):
    """adaptleg sweep: samples.parquet, summary.json, sweep.toml, a figure; the rate printed."""
    out = tmp_path / "sweep"
    code = main(["sweep", "squat", "--samples", "3", "--seed", "2", "--set", "duration_s=1.0",
                 "--vary", "payload_lb=[20, 70]", "--workers", "1", "--out", str(out)])  # fmt: skip
    assert code == 0
    assert "success:" in capsys.readouterr().out
    assert pq.read_table(out / "samples.parquet").num_rows == 3
    summary = json.loads((out / "summary.json").read_text())
    assert summary["distributions"]["payload_lb"] == "[20, 70]"
    assert summary["fixed"] == {"duration_s": 1.0}
    assert list(out.glob("distribution_*.png"))


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--vary", "no_such_key=uniform(0, 1)"], "unknown key"),
        (["--vary", "payload_lb=uniform(1, 0)"], "needs a < b"),
        (["--vary", "payload_lb"], "expected KEY=DIST"),
        (["--samples", "0"], "allowed 1 to 1,000,000"),
        (["--set", "payload_lb=20", "--vary", "payload_lb=[1, 2]"], "both fixed"),
    ],
)
def test_cli_sweep_bad_input(tmp_path, capsys, argv, message):
    """Bad sweep input: one line, exit 2, nothing on disk."""
    out = tmp_path / "sweep"
    args = ["sweep", "squat", "--samples", "2", *argv, "--out", str(out)]
    assert main(args) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_a_scenario_with_nothing_to_draw_asks_for_vary(tmp_path, capsys):
    """knee-sim has no printed-leg keys: the sweep says to pass --vary, and writes nothing."""
    out = tmp_path / "sweep"
    assert main(["sweep", "knee-sim", "--samples", "2", "--out", str(out)]) == 2
    assert "pass --vary" in capsys.readouterr().err
    assert not out.exists()
    with pytest.raises(ConfigurationError, match="nothing to draw"):
        run_sweep("knee-sim", 2)


def test_a_fixed_key_is_not_drawn():
    """--set payload_lb=45 keeps every sample at 45 lb; fixing a varied key is an error."""
    sweep = run_sweep("squat", 2, seed=1, fixed={**SHORT, "payload_lb": 45.0}, workers=1)
    assert "payload_lb" not in sweep.distributions
    with pytest.raises(ConfigurationError, match="both fixed"):
        run_sweep("squat", 2, fixed={"payload_lb": 45.0},
                  vary={"payload_lb": Distribution("uniform", (0.0, 1.0))})  # fmt: skip


def test_a_distribution_that_draws_a_negative_scale_is_refused():
    """normal(1, 0.5) for a mass scale draws values ≤ 0 somewhere: refused before running."""
    with pytest.raises(ConfigurationError, match="scale ≤ 0"):
        run_sweep("squat", 200, vary={"plant.thigh_mass_scale": Distribution("normal", (1, 0.5))})


def test_a_diverged_samples_missing_metrics_count_as_non_finite():
    """A diverged sample's NaN metrics come back from its worker as None: the summary counts
    them as non-finite and takes the others' statistics (it raised a TypeError)."""
    from adaptleg.studies.sweep import Sweep, sweep_summary

    sweep = Sweep("x", 3, 0, {}, {}, [{}, {}, {}],
                  [{"e": 0.5, "run.diverged": False}, {"e": None, "run.diverged": True},
                   {"e": 0.7, "run.diverged": False}], {"e": "deg"}, [True, False, True],
                  (("e", 1.0),))  # fmt: skip
    summary = sweep_summary(sweep)
    entry = summary["metrics"]["e"]
    assert entry["non_finite"] == 1 and entry["max"] == 0.7


def test_a_draw_its_run_would_refuse_is_named_before_any_sample_runs(tmp_path, capsys,
                                                                     monkeypatch):
    """A list with one duration of -1 s: the sweep stops before its first run, in one line that
    names the sample and its draws (it ran the samples before it, then stopped without saying
    which, and kept none)."""
    import adaptleg.studies.batch as batch

    ran = []
    monkeypatch.setattr(batch, "_run_variant", lambda job: ran.append(job) or {})
    out = tmp_path / "sweep"
    argv = ["sweep", "knee-sim", "--samples", "40", "--vary", "duration_s=[0.2, -1.0]",
            "--workers", "1", "--no-plots", "--out", str(out)]  # fmt: skip
    assert main(argv) == 2
    err = [line for line in capsys.readouterr().err.splitlines() if "error" in line]
    assert len(err) == 1 and " of 40 (duration_s = -1.0): duration_s = -1.0: must be > 0" in err[0]
    assert err[0].split("error: ")[1].startswith("sample ")
    assert ran == [] and not out.exists()
