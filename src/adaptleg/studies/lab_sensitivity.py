"""Which bench effect explains which hardware observation: the lab profile one effect at a time.

For each of the thesis's hardware observations (issue 18's list, docs/design.md D20), the metric
that measures it in ``ideal``, in ``lab`` (every effect the scenario has a place for), and with
each lab effect alone. ``adaptleg lab-sensitivity`` prints it as a Markdown table
(docs/experiments.md, "Why the hardware was worse than the simulation").
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import NamedTuple

from adaptleg.scenarios.hybrid_setup import THETA0_PROTOCOLS
from adaptleg.scenarios.lab_realism import LAB_EFFECTS
from adaptleg.scenarios.registry import get_scenario
from adaptleg.studies.figure_format import to_markdown


class Observation(NamedTuple):
    """A hardware observation and the metric of a scenario run that measures it."""

    text: str  # what the thesis saw
    scenario: str
    overrides: tuple[str, ...]  # KEY=VALUE
    metric: str
    unit: str


# What the thesis saw in its squats: (what, payload [lb], the metric that measures it, unit).
SQUAT_OBSERVATIONS = (
    ("within ±2° (Fig. 5.20)", 20, "knee.max_abs_position_error", "°"),
    ("within ±2°, like 20 lb (Fig. 5.26)", 45, "knee.max_abs_position_error", "°"),
    ("within ±2°, like 20 lb (Fig. 5.31)", 70, "knee.max_abs_position_error", "°"),
    ("oscillation visible in position", 70, "knee.position_oscillation_p2p", "° p-p"),
    ("not visible in position", 20, "knee.position_oscillation_p2p", "° p-p"),
    ("velocity vibrates (Fig. 5.21)", 20, "knee.velocity_oscillation", "°/s"),
    ("force error largest at the deepest points (RMS, bottom third)", 20,
     "force.rms_error_bottom", "N"),
    ("... against the top third", 20, "force.rms_error_top", "N"),
    ("largest force error moving out of the bottom (Fig. 5.20): its time after it", 20,
     "force.largest_error_from_bottom_s", "s"),
)

OBSERVATIONS = (
    Observation("MRAC oscillates on the stand (Figs 4.8-4.9)", "stand-mrac", (),
                "force.oscillation", "N"),
    Observation("... while ADP-PI tracks well there (Fig. 4.10)", "stand-adppi", (),
                "force.oscillation", "N"),
    Observation("inverted leg: force tracking worse (PI, Fig. 4.16)", "inverted-pi", (),
                "force.rms_error", "N"),
    Observation("inverted ADP-PI: K̂1 at its bound ≈ 1.5 s (Fig. 4.18)", "inverted-adppi", (),
                "adppi.k_hat_1_peak_of_bound", "of bound"),
    Observation("inverted ADP-PI: K̂2 at its bound ≈ 4.5 s (Fig. 4.18)", "inverted-adppi", (),
                "adppi.k_hat_2_peak_of_bound", "of bound"),
    Observation("regulation steady-state error ≈ 0.2° (Fig. 5.12)", "knee-regulation", (),
                "knee.steady_state_error", "°"),
    # the squats, under each start of the knee's adaptation (``knee.theta0``, docs/design.md D23)
    *(Observation(f"squat {lb} lb, θ(0) {protocol}: {text}", "squat",
                  (f"payload_lb={lb}", f"knee.theta0={protocol}"), metric, unit)
      for protocol in THETA0_PROTOCOLS for text, lb, metric, unit in SQUAT_OBSERVATIONS),
)  # fmt: skip

IDEAL, LAB = "ideal", "lab"
COLUMNS = (IDEAL, LAB, *LAB_EFFECTS)


def _column_overrides(column: str) -> list[str]:
    if column == IDEAL:
        return ["realism=ideal"]
    if column == LAB:
        return ["realism=lab"]
    return ["realism=lab", f'lab.effects=["{column}"]']


def sensitivity_table(
    observations: Iterable[Observation] = OBSERVATIONS,
    columns: tuple[str, ...] = COLUMNS,
    progress: Callable[[str], None] | None = None,
) -> list[tuple[Observation, dict[str, float]]]:
    """Each observation's metric per column (``ideal``, ``lab``, then each effect alone); an
    effect the scenario has no place for is NaN. Each distinct run is made once."""
    runs: dict[tuple, dict] = {}
    rows = []
    for observation in observations:
        values = {}
        for column in columns:
            scenario = get_scenario(observation.scenario)
            if column not in (IDEAL, LAB) and column not in scenario.lab_effects:
                values[column] = math.nan
                continue
            key = (observation.scenario, observation.overrides, column)
            if key not in runs:
                if progress:
                    progress(f"{observation.scenario} {' '.join(observation.overrides)} {column}")
                overrides = [*observation.overrides, *_column_overrides(column)]
                runs[key] = scenario.run(overrides).metrics
            values[column] = float(runs[key][observation.metric].value)
        rows.append((observation, values))
    return rows


def markdown_table(rows: list[tuple[Observation, dict[str, float]]]) -> str:
    """The table as Markdown: one row per observation, its unit, one column per realism."""
    columns = list(rows[0][1]) if rows else []
    table = []
    for observation, values in rows:
        scenario = " ".join((observation.scenario, *observation.overrides))
        cells = ["" if math.isnan(values[c]) else f"{values[c]:.3g}" for c in columns]
        table.append([observation.text, scenario, observation.unit, *cells])
    return to_markdown(["observation", "scenario", "unit", *columns], table) + "\n"
