"""The docs' comparison of exciting trajectories (robustness.md, "Identifying a leg"): for
each shipped URDF leg, the condition number of its stacked base regressor along the trajectory
``adaptleg excite`` designs and along its scenario's sinusoids; and the same for the knee on
the fixed shin against knee-sim's cosine."""

from __future__ import annotations

import functools

import numpy as np

from adaptleg.identification.excitation import (
    Excitation,
    condition_number,
    design_excitation,
    sample_times,
    shown_condition,
    sinusoid_states,
    stacked_base_regressor,
)
from adaptleg.identification.knee_excitation import knee_excitation, knee_sinusoid_condition
from adaptleg.identification.knee_identification import PARAMETERS
from adaptleg.identification.urdf_identification import urdf_identification

PERIOD_S, HARMONICS = 10.0, 3  # ``adaptleg excite``'s defaults
LEGS = (("thor_sagittal.urdf", "urdf-sagittal-tracking"), ("thor_6dof.urdf", "urdf-tracking"))


def sinusoids_condition(identification, config: dict) -> float:
    """The condition number of the base regressor stacked along a URDF scenario's sinusoids
    (its ``trajectory.*``), 400 samples over its ``duration_s``."""
    t = sample_times(float(config["duration_s"]), 400)
    sines = sinusoid_states(np.radians(config["trajectory.offset_deg"]),
                            np.radians(config["trajectory.amplitude_deg"]),
                            config["trajectory.omega_rad_per_s"],
                            config["trajectory.phase_rad"], t)  # fmt: skip
    return condition_number(stacked_base_regressor(identification.regressor,
                                                   identification.base, *sines))  # fmt: skip


@functools.cache
def shipped_excitation(file: str) -> Excitation:
    """The trajectory ``adaptleg excite`` designs for a shipped leg (``file``) by default:
    designed once for both of the docs' tables."""
    from adaptleg.models.strut_actuators import load_struts
    from adaptleg.models.urdf_leg import UrdfLeg, shipped_leg
    from adaptleg.scenarios.urdf_simulations import struts_file

    path = shipped_leg(file)
    sidecar = struts_file(path, "")
    identification = urdf_identification(UrdfLeg.from_urdf(path),
                                         load_struts(sidecar) if sidecar else ())  # fmt: skip
    return design_excitation(identification.regressor, identification.base,
                             identification.cad, identification.limits, PERIOD_S, HARMONICS,
                             strut_loads=identification.strut_loads)  # fmt: skip


def excitation_rows(scenario_config) -> list[list[str]]:
    """[leg, base parameters, designed, the scenario's sinusoids] per shipped leg;
    ``scenario_config(name)`` is a scenario's resolved configuration."""
    from adaptleg.models.urdf_leg import UrdfLeg, shipped_leg

    rows = []
    for file, scenario in LEGS:
        identification = urdf_identification(UrdfLeg.from_urdf(shipped_leg(file)))
        designed = shipped_excitation(file)
        thesis_like = sinusoids_condition(identification, scenario_config(scenario))
        rows.append([f"`{file}`", str(identification.base.count),
                     shown_condition(designed.condition_number),
                     f"{shown_condition(thesis_like)} (`{scenario}`)"])  # fmt: skip
    knee = knee_excitation(None, None, PERIOD_S, HARMONICS)
    cosine = knee_sinusoid_condition(scenario_config("knee-sim"))
    rows.append(["`knee` (the fixed shin of 5.3)", str(len(PARAMETERS)),
                 shown_condition(knee.condition_number),
                 f"{shown_condition(cosine)} (`knee-sim`)"])  # fmt: skip
    return rows
