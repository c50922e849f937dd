"""Figures of a robustness sweep: the distribution of each judged metric (histogram and CDF),
and each judged metric against each drawn key (where the gains stop working)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adaptleg.analysis.figures import plt, save_figure
from adaptleg.analysis.metric_labels import metric_label
from adaptleg.studies.sweep import Sweep, metric_values


def figure_metrics(sweep: Sweep) -> list[str]:
    """The metrics worth a figure: the criterion's numeric ones, else every position error."""
    numeric = [k for k, v in sweep.metrics[0].items() if isinstance(v, float)]
    judged = [k for k, _ in sweep.criterion if k in numeric]
    return judged or [k for k in numeric if k.endswith("max_abs_position_error")]


def metric_distribution(sweep: Sweep, key: str, path: Path) -> None:
    """Histogram and empirical CDF of ``key`` over the samples, with its bound if it has one."""
    values = np.sort(metric_values(sweep, key))
    values = values[np.isfinite(values)]
    bound = dict(sweep.criterion).get(key)
    label = metric_label(key, sweep.units.get(key, ""))
    figure, (hist, cdf) = plt.subplots(1, 2, figsize=(10, 3.6))
    hist.hist(values, bins=min(40, max(5, values.size // 5)))
    hist.set_xlabel(label)
    hist.set_ylabel("samples")
    cdf.step(values, np.arange(1, values.size + 1) / max(values.size, 1), where="post")
    cdf.set_xlabel(label)
    cdf.set_ylabel("fraction of samples ≤ x")
    cdf.set_ylim(0, 1.02)
    for axis in (hist, cdf):
        if bound is not None:
            axis.axvline(bound, color="k", linestyle="--", label=f"bound {bound:g}")
            axis.legend(loc="best")
    figure.suptitle(f"{sweep.scenario}: {sweep.samples} samples, seed {sweep.seed}")
    save_figure(figure, path)


def _drawn_unit(key: str) -> str:
    """A drawn key's unit, from its name (``payload_lb``, ``plant.thigh_com_x_mm``; a scale and
    a seed have none)."""
    for suffix, unit in (("_lb", "lb"), ("_kg", "kg"), ("_mm", "mm"), ("_deg", "deg"),
                         ("_percent", "%")):  # fmt: skip
        if key.endswith(suffix):
            return unit
    return ""


def metric_against_draws(sweep: Sweep, key: str, path: Path) -> None:
    """``key`` of each sample against each drawn key, failed samples marked, the bound drawn:
    where along a drawn value a law stops meeting the thesis's figure."""
    drawn = [k for k in sweep.distributions if isinstance(sweep.variants[0][k], (int, float))]
    if not drawn:
        return
    columns = min(3, len(drawn))
    rows = -(-len(drawn) // columns)
    figure, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.2 * rows), sharey=True,
                                squeeze=False)  # fmt: skip
    values = metric_values(sweep, key)
    failed = np.array([p is False for p in sweep.passed])
    bound = dict(sweep.criterion).get(key)
    for axis, draw_key in zip(axes.flat, drawn):
        x = np.array([float(v[draw_key]) for v in sweep.variants])
        axis.plot(x[~failed], values[~failed], ".", ms=4, label="meets the criterion")
        axis.plot(x[failed], values[failed], "x", color="tab:red", ms=5, label="fails it")
        if bound is not None:
            axis.axhline(bound, color="k", linestyle="--", lw=1, label=f"bound {bound:g}")
        axis.set_xlabel(metric_label(draw_key, _drawn_unit(draw_key)))
        axis.set_ylabel(metric_label(key, sweep.units.get(key, "")))
    for axis in list(axes.flat)[len(drawn):]:
        axis.set_visible(False)
    axes[0, 0].legend(loc="best", fontsize="small")
    figure.suptitle(f"{sweep.scenario}: {sweep.samples} samples, seed {sweep.seed}")
    save_figure(figure, path)


def write_sweep_figures(sweep: Sweep, directory: Path) -> None:
    """Per metric of ``figure_metrics``: ``distribution_<metric>.png`` and
    ``against_draws_<metric>.png``."""
    for key in figure_metrics(sweep):
        name = key.replace(".", "_")
        metric_distribution(sweep, key, directory / f"distribution_{name}.png")
        metric_against_draws(sweep, key, directory / f"against_draws_{name}.png")
