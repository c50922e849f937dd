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
                # one digit: the physical search ends where the σ's last bits lead it (the
                # identified start's error printed 0.0046, then 0.0047, when the covariance's
                # product Y_wᵀ·Y_w was formed from one array instead of two equal ones)
                squat_rows.append([f"`{squat}`", label, "{:.1g}".format(
                    result.metrics["tracking.max_abs_position_error"].value)])
    return identified_rows, squat_rows


# The knee of the hardware experiments' leg: the 70 lb squat, its thigh printed 30 % off (the
# URDF legs' ±30 % at its corners: heavier, with less inertia about its centre of mass).
KNEE_PRINTING = {"plant.thigh_mass_scale": 1.3, "plant.thigh_inertia_scale": 0.7}
KNEE_SQUAT = {**KNEE_PRINTING, "payload_lb": 70.0}
KNEE_LOG_S = 30.0  # three squats: the 0.1 Hz motion's filter keeps 18 s of them


@functools.cache
def knee_identification_rows() -> list[tuple[str, tuple, tuple]]:
    """A row per start of the 70 lb squat on the printed thigh: (what it starts from, its
    θ(0), the knee's max |e| [deg] without adaptation (Γ = 0) and with it). The identified θ
    is from a 30 s squat's log (adaptive, from the configured θ(0))."""
    from adaptleg.identification.knee_identification import (
        identify_knee_log,
        knee_identification_file,
        read_knee_log,
    )
    from adaptleg.models.identified_file import knee_identified_text
    from adaptleg.scenarios.registry import get_scenario

    squat = get_scenario("squat")
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        root = Path(scratch)
        log = squat.run({**KNEE_SQUAT, "duration_s": KNEE_LOG_S}).save(root / "log", plots=False)
        identified = identify_knee_log(read_knee_log(log))
        assert identified.truth is not None  # (a simulated run's)
        (root / "identified.toml").write_text(knee_identification_file(identified, str(log)))
        (root / "truth.toml").write_text(knee_identified_text(
            {"source": "the simulated plant"}, [], identified.truth[:3]))  # fmt: skip
        starts = (("`initial.theta` (θ* of the CAD thigh with 20 lb)", {}),
                  ("`knee.theta0 = payload` (θ* of the CAD thigh with 70 lb)",
                   {"knee.theta0": "payload"}),
                  ("the identified file", {"knee.theta0_file": str(root / "identified.toml")}),
                  ("the printed leg's own", {"knee.theta0_file": str(root / "truth.toml")}))
        for label, start in starts:
            results = [squat.run({**KNEE_SQUAT, "controller": controller, **start})
                       for controller in ("computed-torque", "adaptive")]  # fmt: skip
            theta0 = results[0].metrics["theta_final"].value  # (Γ = 0 keeps θ(0))
            rows.append((label, tuple(theta0), tuple(
                r.metrics["knee.max_abs_position_error"].value for r in results)))
    return rows
