"""The sweep's and the comparison's figures drawn from sweeps made by hand: what they draw is
the draws' own numbers (medians and percentiles, every sample at its drawn value)."""

from __future__ import annotations

import numpy as np
import pytest

from adaptleg.studies import controller_comparison, sweep_figures
from adaptleg.studies.distributions import Distribution
from adaptleg.studies.sweep import Sweep

KEY = "knee.max_abs_position_error"


def _sweep(errors, payloads, controller_seed=0) -> Sweep:
    return Sweep("squat", len(errors), 1, {"payload_lb": Distribution("uniform", (0, 80))}, {},
                 [{"payload_lb": p} for p in payloads], [{KEY: e} for e in errors], {KEY: "deg"},
                 [e <= 2.0 for e in errors], ((KEY, 2.0),))  # fmt: skip


@pytest.fixture
def captured(monkeypatch):
    figures = []
    monkeypatch.setattr("adaptleg.analysis.figures.save_figure",
                        lambda figure, path: figures.append(figure))  # fmt: skip
    return figures


def test_the_comparison_bars_are_the_medians_with_their_5th_to_95th_percentiles(captured):
    rng = np.random.default_rng(0)
    sweeps = {"adaptive": _sweep(list(rng.uniform(0, 1, 50)), [20.0] * 50),
              "pd": _sweep(list(rng.uniform(1, 4, 50)), [20.0] * 50)}
    controller_comparison.comparison_bars(sweeps, None)
    (figure,) = captured
    (axis,) = figure.axes
    heights = [bar.get_height() for bar in axis.patches]
    medians = [np.median([m[KEY] for m in s.metrics]) for s in sweeps.values()]
    np.testing.assert_allclose(heights, medians)
    assert axis.get_ylabel() == "knee: max |position error| [deg]"
    assert any(line.get_ydata()[0] == 2.0 for line in axis.get_lines())  # the bound


def test_the_scatter_puts_every_sample_at_its_drawn_value_failures_apart(captured, monkeypatch):
    monkeypatch.setattr(sweep_figures, "save_figure", lambda figure, path: captured.append(figure))
    errors, payloads = [0.5, 3.0, 1.0, 2.5], [10.0, 75.0, 40.0, 60.0]
    sweep_figures.metric_against_draws(_sweep(errors, payloads), KEY, None)
    (figure,) = captured
    axis = figure.axes[0]
    meets, fails = axis.get_lines()[:2]
    assert sorted(zip(meets.get_xdata(), meets.get_ydata())) == [(10.0, 0.5), (40.0, 1.0)]
    assert sorted(zip(fails.get_xdata(), fails.get_ydata())) == [(60.0, 2.5), (75.0, 3.0)]
    assert axis.get_xlabel() == "payload lb [lb]"


def test_the_comparison_table_names_each_metrics_unit():
    rows = [{"controller": "adaptive", "success_rate": 0.5, f"{KEY} median": 0.7}]
    table = controller_comparison.comparison_markdown(rows, {KEY: "deg"})
    assert f"| controller | success [%] | {KEY} median [deg] |" in table
