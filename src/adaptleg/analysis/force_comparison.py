"""``adaptleg compare force``: chapter 4's force controllers side by side: a table, a figure."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adaptleg.simulation.run_directory import atomic_directory

COLUMNS = (
    ("force.rms_error_pct", "RMS error [% p-p]", "{:.2f}"),
    ("force.rms_error", "RMS error [N]", "{:.2f}"),
    ("force.oscillation", ">5 Hz error [N]", "{:.2f}"),
    ("current.max_abs", "max |i| [A]", "{:.2f}"),
    ("current.limit_hit", "limit hit", "{}"),
)


def comparison_table(results) -> str:
    """Text table: setup | controller | the metrics of ``COLUMNS``."""
    header = ["setup", "controller", *(title for _, title, _ in COLUMNS)]
    rows = [header]
    for setup, controller, run in results:
        rows.append(
            [setup, controller, *(fmt.format(run.metrics[k].value) for k, _, fmt in COLUMNS)]
        )
    widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
    return "\n".join(
        " | ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows
    )


def comparison_figure(results, path: Path) -> None:
    """A grid: one row per setup, one column per controller, force and desired force."""
    from adaptleg.analysis.figures import plt, save_figure

    setups = list(dict.fromkeys(setup for setup, _, _ in results))
    controllers = list(dict.fromkeys(c for _, c, _ in results))
    figure, axes = plt.subplots(
        len(setups),
        len(controllers),
        figsize=(4 * len(controllers), 3 * len(setups)),
        squeeze=False,
        sharex=True,
    )
    for setup, controller, run in results:
        axis = axes[setups.index(setup), controllers.index(controller)]
        desired, force = run.signal("desired_force_n"), run.signal("force_n")
        axis.plot(run.time_s, desired, ":", label="desired")
        axis.plot(run.time_s, force, lw=0.8, label="load cell")
        title = f"{controller} on the {setup}"
        # The y-range of the run after its start-up (the metrics' window): a step at t = 0 of
        # hundreds of newtons would set it otherwise, and flatten what the loop then does.
        start_s = float(run.config.get("metrics_start_s", 0.5))
        settled = run.time_s >= min(start_s, run.time_s[-1])
        low = min(desired[settled].min(), force[settled].min())
        high = max(desired[settled].max(), force[settled].max())
        pad = 0.1 * max(high - low, 1.0)
        axis.set_ylim(low - pad, high + pad)
        peak = float(np.max(np.abs(force[~settled]))) if (~settled).any() else 0.0
        if peak > max(abs(low), abs(high)) + pad:
            title += f"\n(start-up peak {peak:.0f} N off the scale)"
        axis.set_title(title, fontsize=10)
        axis.set_ylabel("force [N]")
    for axis in axes[-1]:
        axis.set_xlabel("time [s]")
    axes[0, 0].legend(loc="upper right")
    save_figure(figure, path)


def write_comparison(results, directory: str | Path) -> Path:
    """Write ``comparison.txt``, ``comparison.csv`` and ``comparison.png``, atomically."""
    with atomic_directory(directory) as partial:
        (partial / "comparison.txt").write_text(comparison_table(results) + "\n")
        lines = ["setup,controller," + ",".join(k for k, _, _ in COLUMNS)]
        for setup, controller, run in results:
            values = ",".join(str(np.asarray(run.metrics[k].value).item()) for k, _, _ in COLUMNS)
            lines.append(f"{setup},{controller},{values}")
        (partial / "comparison.csv").write_text("\n".join(lines) + "\n")
        comparison_figure(results, partial / "comparison.png")
    return Path(directory)
