"""The figures the README and the docs print, each from the run that makes it.

A page marks every figure it prints with what computes it, in an HTML comment a reader does not
see: a metric of a scenario's run, inline; a table of ``TABLES``, on lines of its own; or a
figure of ``FIGURES`` that no run's metrics hold (a page's own example run), inline::

    at 70 lb <!-- metric: squat payload_lb=70 | knee.max_abs_position_error -->1.8<!-- /metric -->°
    <!-- table: hardware-runs -->
    | … |
    <!-- /table -->
    ends at <!-- figure: library-composed | composed-at-5s -->−3.994<!-- /figure -->°

A metric marker names the run (the scenario and its ``KEY=VALUE`` overrides), the metric, and how
it is printed: a format spec (``.3g`` unless given) after a reduction of a per-push list
(``max:``, ``min:``, ``range:`` for "a–b", ``[i]:`` for its i-th element).

``python -m adaptleg.studies.printed_figures`` recomputes every marked figure and names each one
a page prints differently (exit 1); ``--write`` rewrites the pages with what the code gives,
each whole or not at all. A test runs the check: a printed
figure cannot drift from the code. Only stable digits are printed (three significant ones unless
a marker says otherwise): the runs are seeded, but a quantized sensor turns a bit-level change of
the arithmetic into a count, which moves a fourth digit.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

from adaptleg.bundled_sources import CHECKOUT_ROOT
from adaptleg.errors import InvalidInputError
from adaptleg.partial_output import hidden_name, partial_tag
from adaptleg.studies import robustness_tables
from adaptleg.studies.figure_format import printed, to_markdown
from adaptleg.studies.figure_runs import Runs

MARKER = re.compile(r"<!-- (metric|table|figure): (.*?) -->(.*?)<!-- /\1 -->", re.S)
CHECKOUT = CHECKOUT_ROOT  # of a source checkout (an editable install)
PAGES = ("docs/physics.md", "docs/experiments.md", "docs/hardware.md", "docs/robustness.md",
         "docs/library.md", "docs/design.md", "docs/leg-file.md")  # the pages with markers


def metric_figure(runs: Runs, spec: str) -> str:
    """The figure of a ``metric:`` marker: ``RUN | METRIC [| HOW]``."""
    parts = [part.strip() for part in spec.split("|")]
    if len(parts) not in (2, 3) or not parts[0]:
        raise InvalidInputError(f"metric marker {spec!r}: expected 'RUN | METRIC [| FORMAT]'")
    return printed(runs.value(parts[0], parts[1]), parts[2] if len(parts) == 3 else ".3g")


# --- the tables ---------------------------------------------------------------------------------


class Cell(NamedTuple):
    """A table cell: the row's run's ``metric``, printed with ``how`` (``printed``), and
    ``unit`` after it."""

    metric: str
    how: str = ".3g"
    unit: str = ""


def _cells(runs: Runs, run: str, cells: tuple[Cell, ...]) -> list[str]:
    return [printed(runs.value(run, c.metric), c.how) + c.unit for c in cells]


def _thesis_simulations(runs: Runs) -> str:
    rows = [
        ("knee-sim", "5.3, Figs 5.4–5.8", (Cell("knee.max_abs_position_error", unit="°"),
                                           Cell("knee.max_abs_velocity_error", unit=" °/s")),
         r"max \|q − q_r\|, max \|q̇ − q̇_r\|", "±0.2°, ±0.7 °/s"),
        ("sagittal-tracking", "3.4, Figs 3.6–3.9",
         (Cell("ankle.max_abs_position_error", unit="°"),
          Cell("knee.max_abs_position_error", unit="°")), r"max \|q − q_r\| ankle, knee", "±1°"),
        *((name, figs, (Cell("ankle.peak_push_deflection", unit="°"),
                        Cell("knee.peak_push_deflection", unit="°"),
                        Cell("ankle.push_recovery_time", ".2f", " s"),
                        Cell("knee.push_recovery_time", ".2f", " s")),
           "worst push: peak deflection ankle, knee; recovery ankle, knee", thesis)
          for name, figs, thesis in (
              ("sagittal-regulation-push", "3.4, Figs 3.10–3.12",
               '"yields, returns like a mass-spring-damper"'),
              ("sagittal-tracking-push", "3.4, Figs 3.13–3.15", "same"))),
    ]  # fmt: skip
    table = []
    for scenario, figures, cells, label, thesis in rows:
        ideal = ", ".join(_cells(runs, f"{scenario} ideal=true", cells))
        rate = ", ".join(_cells(runs, f"{scenario} ideal=false controller_rate_hz=1000", cells))
        table.append([f"`{scenario}`", figures, label, ideal, rate, thesis])
    return to_markdown(["scenario", "thesis", "figure", "ideal (controller at the plant step)",
                       "controller at 1 kHz", "thesis"], table)  # fmt: skip


_FORCE_CELLS = (
    Cell("force.rms_error_pct"), Cell("force.rms_error"), Cell("force.rms_error_counts"),
    Cell("force.oscillation"), Cell("current.max_abs", ".2g"), Cell("current.limit_hit"),
    Cell("force.step_at_start"),
)  # fmt: skip
_FORCE_RUNS = (  # scenario (figures), the switch's key and its values
    ("stand-pi-step", "Fig 4.6", "", ()),
    ("stand-pi-sine", "Fig 4.7", "", ()),
    ("stand-mrac", "Figs 4.8–4.9", "trajectory", ("slow", "fast")),
    ("stand-adppi", "Figs 4.10–4.13", "trajectory", ("slow", "fast")),
    ("inverted-pi", "Figs 4.15–4.16", "trajectory", ("ramp", "cosine")),
    ("inverted-adppi", "Figs 4.17–4.20", "experiment", ("1", "2")),
)


def _force_loops(runs: Runs) -> str:
    rows = []
    for scenario, figures, key, values in _FORCE_RUNS:
        variants = [f"{scenario} {key}={v}" for v in values] or [scenario]
        cells = [_cells(runs, run, _FORCE_CELLS) for run in variants]
        inverted = scenario.startswith("inverted")
        if inverted:
            cells = [c + [printed(runs.value(run, "knee.angle_range"))]
                     for c, run in zip(cells, variants, strict=True)]  # fmt: skip
        joined = [" / ".join(column) for column in zip(*cells, strict=True)]
        rows.append([f"`{scenario}` ({figures})", " / ".join(values), *joined,
                     *([] if inverted else [""])])  # fmt: skip
    return to_markdown(["scenario", "switch", "RMS error [% p-p]", "RMS error [N]",
                       "RMS error [filtered counts]", "> 5 Hz [N]", "max \\|i\\| [A]",
                       "limit hit", "step at t = 0 [N]", "knee range [deg]"], rows)  # fmt: skip


_HARDWARE_CELLS = (
    Cell("knee.max_abs_position_error"), Cell("knee.rms_position_error"),
    Cell("ankle.max_abs_position_error"), Cell("hip.max_abs_x_drift"), Cell("force.rms_error"),
    Cell("current.max_abs"), Cell("current.limit_hit"), Cell("theta_final"),
)  # fmt: skip


def _hardware_runs(runs: Runs) -> str:
    rows = [[f"`squat`, {lb} lb", *_cells(runs, f"squat payload_lb={lb}", _HARDWARE_CELLS), "±2°"]
            for lb in (20, 45, 70)]  # fmt: skip
    rows.append(["`knee-regulation` (20 lb)", *_cells(runs, "knee-regulation", _HARDWARE_CELLS),
                 "steady state ≈ 0.2°"])  # fmt: skip
    return to_markdown(["scenario", "knee max \\|e\\| [deg]", "knee RMS e [deg]",
                       "ankle max \\|e\\| [deg]", "hip x drift [mm]", "force RMS e [N]",
                       "max \\|i\\| [A]", "limit hit", "θ final (N·m, N·m, kg·m²)", "thesis"],
                       rows)  # fmt: skip


def _theta0_protocols(runs: Runs) -> str:
    """The squats under each start of the knee's adaptation (``knee.theta0``), ideal and lab:
    the knee's largest error and the force error's RMS by depth (``analysis.squat_depth``)."""
    rows = []
    for protocol in ("cad", "payload"):
        for lb in (20, 45, 70):
            cells = []
            for realism in ("ideal", "lab"):
                run = f"squat payload_lb={lb} knee.theta0={protocol} realism={realism}"
                cells.append(printed(runs.value(run, "knee.max_abs_position_error")))
                cells.append(" / ".join(printed(runs.value(run, f"force.rms_error_{part}"))
                                        for part in ("top", "mid", "bottom")))  # fmt: skip
            rows.append([f"`{protocol}`", f"{lb} lb", *cells])
    return to_markdown(["knee.theta0", "payload", "knee max \\|e\\| [deg], ideal",
                       "force RMS e top / mid / bottom [N], ideal", "knee max \\|e\\| [deg], lab",
                       "force RMS e top / mid / bottom [N], lab"], rows)  # fmt: skip


_THETA3_RUNS = (  # the run (its overrides) and how the table names it
    *((f"squat payload_lb={lb}", f"`squat`, {lb} lb") for lb in (20, 45, 70)),
    ("knee-regulation", "`knee-regulation`"),
    ("knee-regulation-push", "`knee-regulation-push`"),
    *((f"knee-regulation-push knee.theta_max={bound}", f"`knee-regulation-push`, θ_max = {bound}")
      for bound in (60, 160)),
)  # fmt: skip


def _theta3_reading(runs: Runs) -> str:
    """The knee's θ3 with q̇_rv read in rad/s² (ours) against the all-degree reading
    (``knee.theta3_reading = deg``): θ3's peak, how far it moves, and the knee's errors."""
    rows = []
    for run, name in _THETA3_RUNS:
        ours, degrees = run, f"{run} knee.theta3_reading=deg"

        def both(metric: str, how: str = ".3g", of=(ours, degrees)) -> str:
            return " / ".join(printed(runs.value(r, metric), how) for r in of)

        rows.append([name, both("theta_peak_abs", "[2]:.3g"),
                     printed(runs.value(ours, "theta_largest_change"), "[2]:.1%"),
                     both("knee.max_abs_position_error"), both("knee.steady_state_error")])
    return to_markdown(["run", "θ3 peak [kg·m²], ours / all-degree",
                        "θ3's largest move from θ3(0), ours", "knee max \\|e\\| [deg]",
                        "knee mean \\|e\\|, last 2 s [deg]"], rows)  # fmt: skip


def _lab_sensitivity(runs: Runs) -> str:
    from adaptleg.studies.lab_sensitivity import markdown_table, sensitivity_table

    return markdown_table(sensitivity_table()).rstrip("\n")


def _conditioning_study(runs: Runs) -> str:
    from adaptleg.studies.conditioning_study import conditioning_study, markdown_table

    return markdown_table(conditioning_study()).rstrip("\n")


def _excitation(runs: Runs) -> str:
    from adaptleg.identification.excitation_table import HARMONICS, PERIOD_S, excitation_rows
    from adaptleg.scenarios.registry import get_scenario

    rows = excitation_rows(lambda name: get_scenario(name).check([]))
    return to_markdown(["leg", "base parameters",
                        f"`adaptleg excite` ({HARMONICS} harmonics, {PERIOD_S:g} s)",
                        "its scenario's sinusoids"], rows)  # fmt: skip


def _identification(runs: Runs) -> str:
    from adaptleg.identification.identification_table import DURATION_S, identification_tables

    return to_markdown(["leg (printed ±30 %)", "base parameters", "CAD's distance to it",
                        f"identified's distance ({DURATION_S:g} s log)", "within ±3σ",
                        "a physical leg within 3σ"], identification_tables()[0])  # fmt: skip


def _identified_squat(runs: Runs) -> str:
    from adaptleg.identification.identification_table import identification_tables

    return to_markdown(["run (printed ±30 %, Γ = 0)", "θ from", "max \\|e\\| [deg]"],
                       identification_tables()[1])  # fmt: skip


def _identified_knee(runs: Runs) -> str:
    from adaptleg.identification.identification_table import knee_identification_rows

    return to_markdown(["70 lb squat (thigh printed 30 % off): θ(0) from", "θ1 [N·m]",
                        "θ2 [N·m]", "θ3 [kg·m²]", "max \\|e\\| Γ = 0 [deg]",
                        "max \\|e\\| adaptive [deg]"],
                       [[label, *(printed(v, "#.3g").rstrip(".") for v in theta0),
                         *(printed(e, ".2g") for e in errors)]
                        for label, theta0, errors in knee_identification_rows()])  # fmt: skip


def _plant_cross_check(runs: Runs) -> str:
    from adaptleg.studies.plant_cross_check import cross_check, markdown_table

    return markdown_table(cross_check())


def _leg_file_keys(runs: Runs) -> str:
    """Every key of a leg file (``models.leg_file_guide``): unit, range, meaning, THOR's value."""
    from adaptleg.models.leg_file_guide import leg_file_keys

    def shown(value) -> str:
        return f"{len(value)} keys" if isinstance(value, list) else f"`{value}`"

    return to_markdown(["key", "unit", "allowed", "what it is", "THOR"],
                       [[f"`{k.name}`", k.unit, k.allowed, k.meaning, shown(k.thor_value)]
                        for k in leg_file_keys()])  # fmt: skip


TABLES: dict[str, Callable[[Runs], str]] = {
    "thesis-simulations": _thesis_simulations,
    "force-loops": _force_loops,
    "hardware-runs": _hardware_runs,
    "theta0-protocols": _theta0_protocols,
    "lab-sensitivity": _lab_sensitivity,
    "conditioning-study": _conditioning_study,
    "excitation": _excitation,
    "identification": _identification,
    "identified-squat": _identified_squat,
    "identified-knee": _identified_knee,
    "plant-cross-check": _plant_cross_check,
    "theta3-reading": _theta3_reading,
    "leg-file-keys": _leg_file_keys,
    "squat-comparison": robustness_tables.squat_comparison,
    "sagittal-comparison": robustness_tables.sagittal_comparison,
    "urdf-legs": robustness_tables.urdf_legs,
    "urdf-laws": robustness_tables.urdf_laws,
    "sagittal-laws": robustness_tables.sagittal_laws,
}


# --- the pages ------------------------------------------------------------------------------------


class Figure(NamedTuple):
    """A marked figure of a page: its kind, what it names, what the page prints, what the code
    gives."""

    page: str
    kind: str
    spec: str
    printed: str
    computed: str


def markers(text: str) -> list[tuple[str, str, str]]:
    """(kind, spec, what is printed) of each marker of a page's text, in order."""
    return [(m.group(1), m.group(2).strip(), m.group(3)) for m in MARKER.finditer(text)]


def _library_composed(runs: Runs) -> dict[str, str]:
    from adaptleg.studies.library_example import composed_figures

    return runs.computed("library-composed", lambda: composed_figures(CHECKOUT / "docs/library.md"))


# Figures a run's metrics do not hold: ``FIGURES[group](runs)`` gives each of a group's printed.
FIGURES: dict[str, Callable[[Runs], dict[str, str]]] = {"library-composed": _library_composed}


def named_figure(runs: Runs, spec: str) -> str:
    """The figure of a ``figure:`` marker: ``GROUP | NAME`` of ``FIGURES``."""
    group, _, name = (part.strip() for part in spec.partition("|"))
    if group not in FIGURES:
        raise InvalidInputError(f"figure marker {spec!r}: no group {group!r} (groups: "
                                f"{', '.join(FIGURES)})")  # fmt: skip
    shown = FIGURES[group](runs)
    if name not in shown:
        raise InvalidInputError(f"figure marker {spec!r}: {group} has {', '.join(shown)}")
    return shown[name]


def _computed(runs: Runs, kind: str, spec: str) -> str:
    if kind == "metric":
        return metric_figure(runs, spec)
    if kind == "figure":
        return named_figure(runs, spec)
    if spec not in TABLES:
        raise InvalidInputError(f"table marker {spec!r}: no such table (tables: "
                                f"{', '.join(TABLES)})")  # fmt: skip
    return f"\n{TABLES[spec](runs)}\n"


def figures(root: Path, pages=PAGES, runs: Runs | None = None) -> list[Figure]:
    """Every marked figure of ``pages`` (paths under ``root``), with what the code gives."""
    runs = runs or Runs()
    return [Figure(page, kind, spec, shown, _computed(runs, kind, spec))
            for page in pages for kind, spec, shown in markers((root / page).read_text("utf-8"))]


def rewritten(text: str, runs: Runs) -> str:
    """A page's text with each marked figure as the code gives it."""

    def figure(match: re.Match) -> str:
        kind, spec = match.group(1), match.group(2)
        return f"<!-- {kind}: {spec} -->{_computed(runs, kind, spec.strip())}<!-- /{kind} -->"

    return MARKER.sub(figure, text)


def _replace_whole(path: Path, text: str) -> None:
    """``path``'s text replaced by ``text`` whole or not at all (a hidden partial, renamed)."""
    partial = path.with_name(hidden_name(path.name, partial_tag()))
    try:
        partial.write_text(text, encoding="utf-8")
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)


def write(root: Path, pages=PAGES, runs: Runs | None = None) -> list[str]:
    """Rewrite each page whose figures are not the code's; the pages rewritten."""
    runs = runs or Runs()
    changed = []
    for page in pages:
        text = (root / page).read_text("utf-8")
        new = rewritten(text, runs)
        if new != text:
            _replace_whole(root / page, new)
            changed.append(page)
    return changed


def main(argv: list[str], root: Path = CHECKOUT) -> int:
    """Check every page's figures (exit 1 naming the stale ones), or ``--write`` them."""
    if argv == ["--write"]:
        for page in write(root):
            sys.stdout.write(f"{page}: rewritten\n")
        return 0
    if argv:
        sys.stderr.write("usage: python -m adaptleg.studies.printed_figures [--write]\n")
        return 2
    stale = [f for f in figures(root) if f.printed != f.computed]
    for f in stale:
        sys.stdout.write(f"{f.page}: {f.kind} {f.spec}: prints {f.printed.strip()!r}, the code "
                         f"gives {f.computed.strip()!r}\n")  # fmt: skip
    return 1 if stale else 0


if __name__ == "__main__":
    from adaptleg.bundled_sources import checkout_root

    checkout_root("python -m adaptleg.studies.printed_figures")  # (its pages are a checkout's)
    sys.exit(main(sys.argv[1:]))
