"""The scenarios on two physics: adaptleg's own plant equations and MuJoCo's, side by side.

Every figure adaptleg reports comes from its own plant, derived from the same thesis as the
controllers; the same runs on MuJoCo (``physics = "mujoco"``: ``simulation.mujoco_plant``, the
leg built from the same parameters but moved by MuJoCo's algorithms) check that plant. Each row:
a scenario's thesis metric on both plants and their relative difference.
``python -m adaptleg.studies.plant_cross_check`` prints the table docs/physics.md shows (a test
checks that the page's is this one).
"""

from __future__ import annotations

import sys
from typing import NamedTuple

from adaptleg.scenarios.registry import get_scenario
from adaptleg.studies.figure_format import to_markdown

PLANTS = ("adaptleg", "mujoco")


class Check(NamedTuple):
    """A scenario's metric that the thesis reports (with ``overrides`` of its configuration, and
    ``on_mujoco``: MuJoCo's run's own, a modelling difference only it has, as a standing foot)."""

    scenario: str
    metric: str
    label: str
    unit: str
    overrides: tuple[str, ...] = ()
    on_mujoco: tuple[str, ...] = ()

    @property
    def run_name(self) -> str:
        """The scenario and its overrides, as the table names the run."""
        return " ".join([self.scenario, *self.overrides])

    def settings(self, plant: str) -> tuple[str, ...]:
        """The overrides of the run on ``plant``."""
        return (*self.overrides, *(self.on_mujoco if plant == "mujoco" else ()))


GROUND = ("foot.mode=ground",)  # MuJoCo's foot standing on the ground, adaptleg's bolted down


CHECKS = (
    Check("knee-sim", "knee.max_abs_position_error", r"max \|e\| knee", "°"),
    Check("knee-sim", "knee.max_abs_velocity_error", r"max \|ė\| knee", "°/s"),
    Check("sagittal-tracking", "ankle.max_abs_position_error", r"max \|e\| ankle", "°"),
    Check("sagittal-tracking", "knee.max_abs_position_error", r"max \|e\| knee", "°"),
    Check("sagittal-regulation-push", "ankle.peak_push_deflection", "worst push, ankle", "°"),
    Check("sagittal-regulation-push", "knee.peak_push_deflection", "worst push, knee", "°"),
    Check("sagittal-tracking-push", "ankle.peak_push_deflection", "worst push, ankle", "°"),
    Check("sagittal-tracking-push", "knee.peak_push_deflection", "worst push, knee", "°"),
    Check("urdf-sagittal-tracking", "tracking.max_abs_position_error", r"max \|e\|, worst joint",
          "°"),
    Check("urdf-tracking", "tracking.max_abs_position_error", r"max \|e\|, worst joint", "°"),
    Check("urdf-squat", "tracking.max_abs_position_error", r"max \|e\|, worst joint", "°"),
    Check("urdf-squat", "tracking.max_abs_position_error",
          r"max \|e\|, worst joint; MuJoCo's foot on the ground", "°", on_mujoco=GROUND),
    *(check for lb in (20, 45, 70) for check in (
        Check("squat", "knee.rms_position_error", "rms e knee", "°", (f"payload_lb={lb}",)),
        Check("squat", "ankle.max_abs_position_error", r"max \|e\| ankle", "°",
              (f"payload_lb={lb}",)),
        Check("squat", "force.rms_error", "rms force error", " N", (f"payload_lb={lb}",)),
    )),
    Check("squat", "knee.rms_position_error", "rms e knee; MuJoCo's foot on the ground", "°",
          ("payload_lb=70",), GROUND),
)


def _worst(value) -> float:
    """A metric's value, or the worst of a per-push list."""
    return float(max(value)) if isinstance(value, (list, tuple)) else float(value)


def cross_check(overrides: tuple[str, ...] = ()) -> list[tuple[Check, float, float]]:
    """(check, adaptleg's value, MuJoCo's) for every check, each scenario run once per plant."""
    metrics: dict[tuple[str, tuple[str, ...], str], dict] = {}
    for check in CHECKS:
        for plant in PLANTS:
            key = (check.scenario, check.settings(plant), plant)
            if key not in metrics:  # each run once
                definition = get_scenario(check.scenario)
                config = definition.check([*key[1], *overrides, f"physics={plant}"])
                metrics[key] = {k: m.value for k, m in definition.run(config).metrics.items()}
    return [(c, *(_worst(metrics[(c.scenario, c.settings(p), p)][c.metric]) for p in PLANTS))
            for c in CHECKS]  # type: ignore[misc]  # fmt: skip


def markdown_table(rows: list[tuple[Check, float, float]]) -> str:
    """The cross-check table: values to three significant digits, the relative difference to one
    (below 1e-6: the two agree to the rounding of their RK4s)."""
    table = []
    for check, ours, theirs in rows:
        difference = abs(theirs - ours) / max(abs(ours), 1e-300)
        shown = "< 1e-6" if difference < 1e-6 else f"{difference:.0e}"
        table.append([f"`{check.run_name}`", check.label, f"{ours:.3g}{check.unit}",
                      f"{theirs:.3g}{check.unit}", shown])  # fmt: skip
    return to_markdown(["scenario", "metric", "adaptleg's plant", "MuJoCo", "difference"],
                       table)  # fmt: skip


if __name__ == "__main__":
    sys.stdout.write(markdown_table(cross_check()) + "\n")
