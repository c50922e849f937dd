"""Figures of a robustness sweep: the distribution of each judged metric, histogram and CDF."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adaptleg.analysis.figures import plt, save_figure
from adaptleg.studies.sweep import Sweep


def figure_metrics(sweep: Sweep) -> list[str]:
    """The metrics worth a figure: the criterion's numeric ones, else every position error."""
    numeric = [k for k, v in sweep.metrics[0].items() if isinstance(v, float)]
    judged = [k for k, _ in sweep.criterion if k in numeric]
    return judged or [k for k in numeric if k.endswith("max_abs_position_error")]


def metric_distribution(sweep: Sweep, key: str, path: Path) -> None:
    """Histogram and empirical CDF of ``key`` over the samples, with its bound if it has one."""
    values = np.sort([float(m[key]) for m in sweep.metrics])
    values = values[np.isfinite(values)]
    bound = dict(sweep.criterion).get(key)
    unit = sweep.units.get(key, "")
    label = f"{key} [{unit}]" if unit else key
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


def write_sweep_figures(sweep: Sweep, directory: Path) -> None:
    """One ``distribution_<metric>.png`` per metric of ``figure_metrics``."""
    for key in figure_metrics(sweep):
        metric_distribution(sweep, key, directory / f"distribution_{key.replace('.', '_')}.png")
