"""Every scenario's figures, looked at as a person would: a title naming the run, axes labelled
with units, a legend wherever an axis has more than one labelled line, no flat signal blown up,
and no two lines of one axis that lie on one another at the figure's resolution unless the
figure draws their difference on an axis of its own."""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest

from adaptleg.analysis.figures import _DPI, figure_set, finish, plt
from adaptleg.scenarios.registry import get_scenario, scenario_names
from adaptleg.studies.warmup import warmup_duration_s

UNIT = re.compile(r"\[[^\]]+\]")
INDISTINGUISHABLE_PX = 1.5  # two lines closer than this everywhere look like one


def _run(name: str):
    scenario = get_scenario(name)
    if not scenario.available:
        pytest.skip(f"{name}: its extra is not installed")
    return scenario.run([f"duration_s={max(2.0, warmup_duration_s(scenario.defaults))}"])


def _lines_apart_px(axis, first, second) -> float:
    """The largest vertical distance between two lines drawn over the same times, in pixels."""
    x1, y1 = (np.asarray(v, dtype=float) for v in first.get_data())
    x2, y2 = (np.asarray(v, dtype=float) for v in second.get_data())
    if x1.shape != x2.shape or not np.array_equal(x1, x2):
        return np.inf
    to_px = axis.transData.transform
    return float(np.max(np.abs(to_px(np.column_stack([x1, y1]))[:, 1]
                               - to_px(np.column_stack([x2, y2]))[:, 1])))


@pytest.mark.slow
@pytest.mark.parametrize("name", scenario_names())
def test_every_figure_of_every_scenario_reads(name):
    run = _run(name)
    for filename, draw in figure_set(run).items():
        figure = finish(draw(run), run)
        figure.set_dpi(_DPI)
        figure.canvas.draw()
        shown = getattr(figure, "differences", set())
        assert figure._suptitle is not None and name in figure._suptitle.get_text(), filename
        for axis in figure.axes:
            lines = [line for line in axis.get_lines() if len(line.get_xdata()) > 1]
            if not lines:
                continue
            where = f"{name}/{filename}: {axis.get_ylabel()!r}"
            assert UNIT.search(axis.get_ylabel()), f"{where}: no unit in its label"
            labelled = [line for line in lines if not line.get_label().startswith("_")]
            if len(labelled) > 1:
                assert axis.get_legend() is not None, f"{where}: lines without a legend"
            low, high = axis.get_ylim()
            assert high - low >= 1e-6, f"{where}: a flat line blown up to {high - low:.1e}"
            for first, second in itertools.combinations(labelled, 2):
                pair = (first.get_label(), second.get_label())
                if pair in shown or pair[::-1] in shown:
                    continue
                assert _lines_apart_px(axis, first, second) > INDISTINGUISHABLE_PX, (
                    f"{where}: {pair} lie on one another")
        bottom = [a for a in figure.axes if a.get_lines()][-1]
        assert UNIT.search(bottom.get_xlabel()), f"{name}/{filename}: no x label with a unit"
        plt.close(figure)


def test_theta_panels_draw_the_simulated_legs_own_theta_star():
    """knee-sim's θ* is (5.19)-(5.21) of its knee model (F_g·l_cm2x, −F_g·l_cm2y, J), computed
    here from the leg file's numbers; sagittal-tracking's is the plant's (3.55); the figure
    draws each as a line at that value."""
    import adaptleg
    from adaptleg.analysis.figures import adaptive_parameters
    from adaptleg.models.parameter_file import load_leg_description

    knee = load_leg_description().knee_model
    weight = 9.81 * knee.mass_kg
    run = get_scenario("knee-sim").run(["duration_s=0.5"])
    np.testing.assert_allclose(run.layout.theta_true,
                               [weight * knee.com_x_m, -weight * knee.com_y_m,
                                knee.inertia_kg_m2], rtol=1e-12)  # fmt: skip
    tracking = get_scenario("sagittal-tracking").run(["duration_s=0.5"])
    np.testing.assert_allclose(tracking.layout.theta_true,
                               adaptleg.SagittalLeg.thor().theta_star(), rtol=1e-12)
    figure = adaptive_parameters(run)
    drawn = [line.get_ydata()[0] for axis in figure.axes for line in axis.get_lines()
             if line.get_label() == "θ* of the leg"]  # fmt: skip
    np.testing.assert_allclose(drawn, run.layout.theta_true)
    plt.close(figure)


def test_a_pis_gains_panel_names_its_fixed_gains_beside_its_integral():
    from adaptleg.analysis.figures import force_loop_gains

    run = get_scenario("stand-pi-step").run(["duration_s=0.5", "gains.kp=0.25"])
    figure = force_loop_gains(run)
    assert "kp = 0.25" in figure.axes[0].get_title() and "ki = 0.4" in figure.axes[0].get_title()
    plt.close(figure)
