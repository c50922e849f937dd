"""A leg identified from a run's log (``adaptleg identify``): the base parameters by least
squares (``least_squares``), the full parameters nearest the CAD with their physical check
(``physical_consistency``), a validation on a second log, and the file a scenario starts from
(``models.identified_file``, ``law.theta0_file``)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptleg.errors import AdaptLegError
from adaptleg.identification.joint_log import JointLog
from adaptleg.identification.least_squares import (
    CUTOFF_PER_BANDWIDTH,
    Fit,
    Motion,
    filtered_motion,
    fit_base_parameters,
    trajectory_bandwidth_hz,
)
from adaptleg.identification.physical_consistency import nearest_full_parameters, violations
from adaptleg.identification.urdf_identification import UrdfIdentification, urdf_identification
from adaptleg.models.identified_file import identification_columns, identified_text


class Identified(NamedTuple):
    """What a log identifies."""

    joints: tuple[str, ...]
    names: list[str]  # each base parameter's leading column
    fit: Fit
    full: np.ndarray  # the full parameters nearest the CAD with the identified base ones
    violations: list[str]
    bandwidth_hz: float
    motion: Motion
    cad: np.ndarray  # the base parameters of the CAD
    truth: np.ndarray | None  # those of the simulated plant (None: a hardware run)


def identify_log(log: JointLog, method: str = "wls",
                 cutoff_hz: float | None = None) -> Identified:  # fmt: skip
    """Identify ``log``'s leg; the filter's cutoff ``CUTOFF_PER_BANDWIDTH`` times the
    trajectory's bandwidth unless given."""
    identification = urdf_identification(log.leg)
    reference = log.q_desired_rad if log.q_desired_rad is not None else log.q_rad
    bandwidth = trajectory_bandwidth_hz(log.time_s, reference)
    cutoff = CUTOFF_PER_BANDWIDTH * bandwidth if cutoff_hz is None else cutoff_hz
    motion = filtered_motion(log.time_s, log.q_rad, log.torque_n_m, cutoff)
    fit = fit_base_parameters(stacked_rows(identification, motion), motion.torque, method)
    joints = log.leg.joint_names
    full = nearest_full_parameters(identification.base, fit.values, identification.cad,
                                   len(joints))  # fmt: skip
    names = identification.base.names(identification_columns(joints))
    uncertainty = np.zeros(full.size)  # σ of the full parameters that are base ones alone
    alone = ~np.any(identification.base.folding != 0.0, axis=1)
    uncertainty[identification.base.independent[alone]] = fit.std[alone]
    return Identified(joints, names, fit, full, violations(full, joints, uncertainty),
                      bandwidth, motion,
                      identification.base.of(identification.cad),
                      _simulated_truth(log, identification))  # fmt: skip


def stacked_rows(identification: UrdfIdentification, motion: Motion) -> np.ndarray:
    """Y_b at each of ``motion``'s samples, stacked (samples·joints, base)."""
    base = identification.base
    return np.vstack([base.regressor(identification.regressor(q, dq, ddq))
                      for q, dq, ddq in zip(motion.q, motion.dq, motion.ddq, strict=True)])


def prediction_rms(identified: Identified, log: JointLog) -> tuple[np.ndarray, np.ndarray]:
    """(RMS of τ − Y_b·π_b, RMS of τ) per joint on another log of the leg [N·m], filtered at
    the identification's cutoff."""
    if log.leg.joint_names != identified.joints:
        raise AdaptLegError(f"{log.directory}: joints {', '.join(log.leg.joint_names)}, not the "
                            f"identified {', '.join(identified.joints)}")  # fmt: skip
    motion = filtered_motion(log.time_s, log.q_rad, log.torque_n_m, identified.motion.cutoff_hz)
    predicted = stacked_rows(urdf_identification(log.leg), motion) @ identified.fit.values
    error = motion.torque - predicted.reshape(motion.torque.shape)
    return np.sqrt(np.mean(error**2, axis=0)), np.sqrt(np.mean(motion.torque**2, axis=0))


def _simulated_truth(log: JointLog, identification: UrdfIdentification) -> np.ndarray | None:
    """The base parameters of the leg a simulated run moved (None for a hardware run's log,
    whose leg nobody knows)."""
    from adaptleg.scenarios.urdf_simulations import extended_parameters, plant_parameters

    if "plant.variation_percent" not in log.config:
        return None
    true, friction = plant_parameters(log.config, log.leg)
    return identification.base.of(extended_parameters(true, *friction))


def identification_file(identified: Identified, source: str) -> str:
    """The identification's file (``models.identified_file``)."""
    fit = identified.fit
    summary = {"source": source, "method": fit.method,
               "cutoff_hz": float(identified.motion.cutoff_hz),
               "condition_number": fit.condition_number}  # fmt: skip
    base = list(zip(identified.names, fit.values, fit.std, strict=True))
    return identified_text(identified.joints, summary, base, identified.full,
                           identified.violations)  # fmt: skip
