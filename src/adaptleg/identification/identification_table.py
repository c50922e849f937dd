"""The docs' identification figures (robustness.md, "Identifying a leg"): each shipped URDF
leg printed ±30 % off its CAD tracks the trajectory ``adaptleg excite`` designs for 20 s, and
``adaptleg identify`` identifies it from the log; the 6-joint squat then runs without
adaptation from the CAD's θ*, from the identified parameters and from the printed leg's own."""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

import numpy as np

from adaptleg.identification.excitation_table import shipped_excitation
from adaptleg.identification.joint_log import read_joint_log
from adaptleg.identification.log_identification import identification_file, identify_log
from adaptleg.models.identified_file import identified_text

PRINTING = {"plant.variation_percent": 30.0, "plant.seed": 3}
DURATION_S = 20.0
# (leg, the scenario that tracks its excitation, the squat started from it or None)
LEGS = (("thor_sagittal", "urdf-sagittal-tracking", None),
        ("thor_6dof", "urdf-tracking", "urdf-squat"))  # fmt: skip


def _distance(values: np.ndarray, truth: np.ndarray) -> float:
    return float(np.linalg.norm(values - truth) / np.linalg.norm(truth))


@functools.cache
def identification_tables() -> tuple[list[list[str]], list[list[str]]]:
    """(a row per leg: its identification; a row per squat start: its tracking error)."""
    from adaptleg.models.urdf_leg import UrdfLeg, shipped_leg
    from adaptleg.scenarios.registry import get_scenario
    from adaptleg.scenarios.urdf_simulations import extended_parameters, plant_parameters
    from adaptleg.simulation.trajectory_file import trajectory_text

    identified_rows, squat_rows = [], []
    with tempfile.TemporaryDirectory() as scratch:
        root = Path(scratch)
        for name, scenario, squat in LEGS:
            leg = UrdfLeg.from_urdf(shipped_leg(f"{name}.urdf"))
            designed = shipped_excitation(f"{name}.urdf")
            excitation = root / f"{name}-excitation.toml"
            excitation.write_text(trajectory_text(designed.trajectory, leg.joint_names, name,
                                                  designed.condition_number))  # fmt: skip
            # the identified leg carries the squat's payload, as the squat's does
            squat_config = get_scenario(squat).check([]) if squat else {}
            payload = {k: squat_config[k] for k in ("payload_kg", "payload.link") if squat}
            settings = {**PRINTING, **payload, "trajectory.file": str(excitation),
                        "duration_s": DURATION_S, "controller": "ideal"}  # fmt: skip
            run = get_scenario(scenario).run(settings).save(root / name, plots=False)
            identified = identify_log(read_joint_log(run))
            truth = identified.truth
            assert truth is not None  # (a simulated run's)
            inside = np.abs(identified.fit.values - truth) <= 3.0 * identified.fit.std
            identified_rows.append([
                f"`{name}`", str(identified.fit.values.size),
                f"{_distance(identified.cad, truth):.2f}",
                f"{_distance(identified.fit.values, truth):.0e}",
                f"{np.sum(inside)} of {inside.size}",
                "yes" if identified.consistent else
                f"no ({identified.names[identified.physical.worst]})"])  # fmt: skip
            if squat is None:
                continue
            (root / "identified.toml").write_text(identification_file(identified, str(run)))
            true, friction = plant_parameters({**squat_config, **PRINTING}, leg)
            (root / "truth.toml").write_text(identified_text(
                leg.joint_names, {"source": "the simulated plant"}, [],
                extended_parameters(true, *friction)))  # fmt: skip
            starts = (("the CAD's θ*", {"initial.theta_fraction": 1.0}),
                      ("the identified parameters",
                       {"law.theta0_file": str(root / "identified.toml")}),
                      ("the printed leg's own", {"law.theta0_file": str(root / "truth.toml")}))
            for label, start in starts:
                result = get_scenario(squat).run({**PRINTING, "controller": "fixed", **start})
                squat_rows.append([f"`{squat}`", label, "{:.2g}".format(
                    result.metrics["tracking.max_abs_position_error"].value)])
    return identified_rows, squat_rows
