"""The conditioning study: each figure the mean of the scenario's own runs, the response rows
from the filter's closed forms, and the recommendation's rule."""

import math

import numpy as np
import pytest

from adaptleg.cli import main
from adaptleg.scenarios import get_scenario
from adaptleg.studies.conditioning_study import (
    NONE,
    Column,
    Conditioning,
    Observation,
    conditioning_study,
    harmless,
    markdown_table,
    mount_resonance_hz,
    recommended,
)

SHORT = Observation("stand PI error", "stand-pi-sine", ("duration_s=1.0",), "force.rms_error", "N")
RC = Conditioning("RC 1 kHz", 1, 1000.0)


def test_each_figure_is_the_mean_over_the_seeds_of_the_scenarios_runs():
    columns = conditioning_study((NONE, RC), (SHORT,), seeds=(1, 2))
    bench, rc = columns
    for column, overrides in ((bench, []), (rc, RC.overrides)):
        values = [get_scenario("stand-pi-sine").run(
            ["realism=lab", f"seed={seed}", "duration_s=1.0", *overrides]).metrics[
                "force.rms_error"].value for seed in (1, 2)]  # fmt: skip
        assert column.means == (pytest.approx(np.mean(values), rel=1e-12),)
    # the response rows: nothing for the bench; the RC's closed forms
    assert bench.delay_ms == 0.0 and bench.pickup_gain == 1.0
    assert rc.delay_ms == pytest.approx(1e3 / (2 * math.pi * 1000.0), rel=1e-4)  # 1/ω_c
    assert rc.phase_at_resonance_deg == pytest.approx(
        -math.degrees(math.atan(mount_resonance_hz() / 1000.0)), rel=1e-9)
    assert rc.pickup_gain == pytest.approx(1 / math.hypot(1, 20_008.0 / 1000.0), rel=1e-9)
    # the noise read: about σ·√(f_c/(f_B + f_c)) in counts (1 count ≈ 4.9 mV), 20 000 samples
    counts_per_volt = 4096 / 20.0
    assert rc.noise_counts_rms == pytest.approx(5e-3 * math.sqrt(1000 / 6000) * counts_per_volt,
                                                rel=0.03)  # fmt: skip
    lines = markdown_table(columns, (SHORT,)).splitlines()
    assert lines[0] == ("| observation | run (realism=lab) | unit | none (the thesis's bench) "
                        "| RC 1 kHz |")
    assert lines[-1].startswith("Recommended: ")


def _column(label, means, spreads, pickup):
    return Column(Conditioning(label) if label != NONE.label else NONE, tuple(means),
                  tuple(spreads), 0.0, 0.0, pickup, 0.0)  # fmt: skip


def test_the_recommendation_is_the_least_pickup_among_the_harmless():
    bench = _column(NONE.label, [10.0, 1.0], [0.1, 0.5], 1.0)
    slightly_worse = _column("a", [10.9, 1.0], [0.1, 0.5], 0.3)  # within 10 %
    noisy = _column("b", [10.0, 1.5], [0.1, 0.5], 0.2)  # 0.5 above, within 2 s.e. (0.5)
    worse = _column("c", [12.0, 1.0], [0.1, 0.1], 0.01)  # 20 % worse, far beyond its noise
    columns = [bench, slightly_worse, noisy, worse]
    assert [harmless(c, bench, seeds=4) for c in columns] == [True, True, True, False]
    assert recommended(columns, seeds=4) is noisy
    assert recommended([bench, worse], seeds=4) is bench


def test_the_cli_refuses_an_out_in_a_missing_directory(tmp_path, capsys):
    assert main(["conditioning-study", "--out", str(tmp_path / "no" / "t.md")]) == 2
    assert "does not exist" in capsys.readouterr().err
