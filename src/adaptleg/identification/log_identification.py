"""A leg identified from a run's log (``adaptleg identify``): the base parameters by least
squares (``least_squares``), the physical leg nearest them (``physical_consistency``), a
validation on a second log, and the file a scenario starts from (``models.identified_file``,
``law.theta0_file``)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptleg.errors import AdaptLegError
from adaptleg.identification.joint_log import JointLog
from adaptleg.identification.least_squares import (
    Fit,
    Motion,
    filtered_motion,
    fit_base_parameters,
    log_motion,
)
from adaptleg.identification.physical_consistency import (
    CONSISTENT_SIGMAS,
    PhysicalFit,
    physical_parameters,
)
from adaptleg.identification.urdf_identification import UrdfIdentification, urdf_identification
from adaptleg.models.identified_file import identification_columns, identified_text


class Identified(NamedTuple):
    """What a log identifies."""

    joints: tuple[str, ...]
    names: list[str]  # each base parameter's leading column
    fit: Fit
    physical: PhysicalFit  # the physical leg nearest the identified base parameters
    bandwidth_hz: float
    motion: Motion
    cad: np.ndarray  # the base parameters of the CAD
    truth: np.ndarray | None  # those of the simulated plant (None: a hardware run)

    @property
    def consistent(self) -> bool:
        """A physical leg's base parameters lie within ``CONSISTENT_SIGMAS`` of these."""
        return self.physical.worst_sigmas <= CONSISTENT_SIGMAS

    def consistency(self) -> str:
        """The physical check in words."""
        worst = self.physical.worst_sigmas
        if self.consistent:
            return f"physically consistent: a physical leg lies within {worst:.2g}σ of each"
        return (f"not physically consistent: no physical leg lies within {worst:.3g}σ of every "
                f"base parameter (the nearest misses {self.names[self.physical.worst]} by "
                "that)")  # fmt: skip


def identify_log(log: JointLog, method: str = "wls",
                 cutoff_hz: float | None = None) -> Identified:  # fmt: skip
    """Identify ``log``'s leg; the filter's cutoff ``least_squares.log_motion``'s unless
    given."""
    identification = urdf_identification(log.leg)
    bandwidth, motion = log_motion(log.time_s, log.q_rad, log.torque_n_m, log.q_desired_rad,
                                   0.5 * log.torque_hold_s, cutoff_hz)  # fmt: skip
    fit = fit_base_parameters(stacked_rows(identification, motion), motion.torque, method)
    joints = log.leg.joint_names
    physical = physical_parameters(identification.base, fit.values, fit.std,
                                   identification.cad, len(joints))  # fmt: skip
    names = identification.base.names(identification_columns(joints))
    return Identified(joints, names, fit, physical, bandwidth, motion,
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
    motion = filtered_motion(log.time_s, log.q_rad, log.torque_n_m, identified.motion.cutoff_hz,
                             0.5 * log.torque_hold_s)  # fmt: skip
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
               "condition_number": fit.condition_number,
               "physically_consistent": identified.consistent,
               "physical_misfit_sigmas": identified.physical.worst_sigmas}  # fmt: skip
    base = list(zip(identified.names, fit.values, fit.std, strict=True))
    return identified_text(identified.joints, summary, base, identified.physical.full)
