"""The knee law's θ* = (F_g·l_cm2x, −F_g·l_cm2y, J) (5.19)–(5.21) from a log of the rigs of
chapter 5: the fixed shin of 5.3 (``knee-sim``) and the leg of Fig. 5.9 (``knee-regulation``,
``knee-regulation-push``, ``squat``, simulated or on the boards), by least squares
(docs/design.md D31).

The knee's balance is the knee row of the sagittal dynamics (3.9): W's second row (3.54) with
q_rv = q̇ and q̇_rv = q̈. It is exact on a moving shin, where (5.7) leaves out the knee's
acceleration. With θ* of (3.55) written in the knee law's three parameters (m₂·l_cm2x = θ1/g,
m₂·l_cm2y = −θ2/g, θ_D4 = θ3) and the knee's friction added, the knee row is

    f_m(q2)·F_A + (J_Hᵀ·F_d)₂ = θ1·[c12 + (L1/g)·(q̈1·s2 − q̇1²·c2)]
                                + θ2·[s12 − (L1/g)·(q̈1·c2 + q̇1²·s2)]
                                + θ3·(q̈1 + q̈2) + b·q̇2 + f_c·sign(q̇2) + f_m(q2)·F_0

with the knee's torque from its load cell through the moment arm (3.8), a push on the hip
through the hip's Jacobian (3.81), and F_0 the load cell's zero error (a reading's offset: an
ADC that truncates reads half a count low, 0.7 N; a real cell is never tared exactly). On the
fixed shin (q1 = 0) the regressor is [cos φ, sin φ, φ̈], friction and offset. The shin's length
L1, the moment arm and the hip's Jacobian are the drawn leg's (a caliper measures them); the
masses and inertias are what is identified.

What is logged as the knee's force: on the fixed shin the controller's force, held for a
controller period T (``joint_log.torque_hold_s``), which drove the leg T/2 later than logged;
on the simulated leg of Fig. 5.9 the load cell's, a physical force that is not held; on the
boards, the load cell's reading through the knee board's single-pole low-pass (5.4.4), which
lags the leg by its group delay in the motion's band, T/(e^{2π·f_c·T} − 1) for the filter
discretized at the board's period T (2.7 ms at 50 Hz and 1 kHz, as measured against the
emulated leg's own force).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import numpy as np

from adaptleg.config import flatten
from adaptleg.errors import AdaptLegError
from adaptleg.export.run_files import read_run_files
from adaptleg.identification.joint_log import MIN_SAMPLES, torque_hold_s
from adaptleg.identification.least_squares import (
    Fit,
    Motion,
    filtered_motion,
    fit_base_parameters,
    log_motion,
)

FIXED_SHIN_SCENARIOS = ("knee-sim",)
HYBRID_SCENARIOS = ("knee-regulation", "knee-regulation-push", "squat")
KNEE_RIG_SCENARIOS = (*FIXED_SHIN_SCENARIOS, *HYBRID_SCENARIOS)
# (name, unit) of each identified parameter: the knee law's θ, then the knee's friction
PARAMETERS = (("theta_1 = F_g·l_cm2x", "N·m"), ("theta_2 = -F_g·l_cm2y", "N·m"),
              ("theta_3 = J", "kg·m²"), ("knee.viscous", "N·m·s/rad"),
              ("knee.coulomb", "N·m"), ("knee.force_offset", "N"))  # fmt: skip
THETA_SIZE = 3  # the knee law's own, first


class KneeLog(NamedTuple):
    """A rig's knee torques over its ankle's and knee's angles."""

    directory: Path
    scenario: str
    config: dict  # flat, as the run was configured
    time_s: np.ndarray  # (samples,)
    q_rad: np.ndarray  # (samples, 2): ankle (0 on the fixed shin), knee
    torque_n_m: np.ndarray  # (samples, 1): f_m(q2)·F_A + (J_Hᵀ·F_d)₂
    q_desired_rad: np.ndarray | None  # the knee's reference, where logged
    torque_delay_s: float  # the leg felt the logged torque this much later (negative: earlier)
    shin_length_m: float  # L1 of the drawn leg
    knee_actuator: object  # its ActuatorGeometry (the moment arm f_m(q2), (3.8))
    gravity_m_per_s2: float
    cad: np.ndarray  # θ* of the drawn thigh with the run's payload, and no friction
    truth: np.ndarray | None  # the simulated plant's (None: the boards' log)


class KneeIdentified(NamedTuple):
    """What a rig's log identifies."""

    fit: Fit
    bandwidth_hz: float
    motion: Motion
    cad: np.ndarray
    truth: np.ndarray | None

    @property
    def theta(self) -> np.ndarray:
        """The knee law's θ (its first three)."""
        return self.fit.values[:THETA_SIZE]

    def consistency(self) -> str:
        """The physical check: the thigh's inertia about the knee positive (the masses are
        not separable from their lever arms here)."""
        j, sigma = self.fit.values[2], self.fit.std[2]
        if j > 0.0:
            return f"physically consistent: J = {j:.4g} kg·m² > 0"
        return f"not physically consistent: J = {j:.3g} kg·m² ({abs(j) / sigma:.3g}σ below 0)"


def is_knee_rig_run(directory: str | Path) -> bool:
    """Whether ``directory`` is a run of a knee rig's scenario."""
    files = read_run_files(directory)
    return files.kind == "run" and files.scenario in KNEE_RIG_SCENARIOS


def read_knee_log(directory: str | Path) -> KneeLog:
    """The knee's torques and the joints' angles of a run of ``KNEE_RIG_SCENARIOS``.

    Raises:
        AdaptLegError: Not such a run, a signal missing, or too few or non-finite samples.
    """
    directory = Path(directory)
    files = read_run_files(directory)
    if files.kind != "run" or files.scenario not in KNEE_RIG_SCENARIOS:
        raise AdaptLegError(f"{directory}: a run of {files.scenario or 'no scenario'!r}, not of "
                            f"a knee rig (allowed: {', '.join(KNEE_RIG_SCENARIOS)})")
    config = flatten(files.config)
    columns = files.table.column_names

    def column(name: str) -> np.ndarray:
        if name not in columns:
            raise AdaptLegError(f"{directory}: its signals have no {name} (identification "
                                "reads the joints' angles and the knee's force)")  # fmt: skip
        return np.asarray(files.table.column(name).to_numpy(), dtype=float)

    time, knee, force = column("time_s"), column("q_knee_rad"), column("force_knee_n")
    if files.scenario in FIXED_SHIN_SCENARIOS:
        rig = _fixed_shin(config)
        ankle, hip_torque = np.zeros_like(knee), np.zeros_like(knee)
        delay = 0.5 * torque_hold_s(config)
    else:
        boards = "knee_encoder_counts" in columns  # (the boards' raw words: a hardware run)
        rig = _hybrid(config, time, boards)
        ankle, delay = column("q_ankle_rad"), (-rig.filter_delay_s if boards else 0.0)
        assert rig.hip_torque is not None
        hip_torque = rig.hip_torque(ankle, knee)
    q = np.column_stack([ankle, knee])
    torque = (_moment_arms(knee, rig.knee_actuator) * force + hip_torque)[:, None]
    if len(time) < MIN_SAMPLES or not (np.all(np.isfinite(q)) and np.all(np.isfinite(torque))):
        raise AdaptLegError(f"{directory}: {len(time)} samples (allowed: at least "
                            f"{MIN_SAMPLES}, every angle and force finite)")  # fmt: skip
    desired = column("qd_knee_rad")[:, None] if "qd_knee_rad" in columns else None
    return KneeLog(directory, files.scenario, config, time, q, torque, desired, delay,
                   rig.shin_length_m, rig.knee_actuator, rig.gravity_m_per_s2, rig.cad,
                   rig.truth)  # fmt: skip


class _Rig(NamedTuple):
    knee_actuator: object  # ActuatorGeometry
    # (J_Hᵀ·F_d)₂ [N·m] of arrays of ankle and knee angles (None: no hip, on the fixed shin)
    hip_torque: Callable[[np.ndarray, np.ndarray], np.ndarray] | None
    shin_length_m: float
    gravity_m_per_s2: float
    cad: np.ndarray
    truth: np.ndarray | None
    filter_delay_s: float = 0.0  # the knee board's force filter's, in the motion's band


def _moment_arms(knee_rad: np.ndarray, geometry) -> np.ndarray:
    """f_m(q2) (3.8) at each knee angle [m]."""
    from adaptleg.models.actuator_geometry import moment_arm

    return np.array([moment_arm(float(q2), geometry) for q2 in knee_rad])


def _fixed_shin(config: dict) -> _Rig:
    """The rig of 5.3: the leg file's knee model, its CAD and truth alike."""
    from adaptleg.control.knee_variants import knee_theta_star
    from adaptleg.models.parameter_file import load_leg_description

    leg = load_leg_description(config["leg_file"] or None)
    g = leg.sagittal.gravity_m_per_s2
    theta = np.concatenate([knee_theta_star(leg.knee_model, g), [0.0, 0.0, 0.0]])
    return _Rig(leg.sagittal.knee_actuator, None, leg.sagittal.shin.length_m, g,
                theta, theta)  # fmt: skip


def _hybrid(config: dict, time_s: np.ndarray, boards: bool) -> _Rig:
    """The leg of Fig. 5.9: the drawn leg with the run's payload, the pushes of its plan, and
    the plant the simulation printed (not known for the boards' log)."""
    from adaptleg.control.knee_variants import knee_theta_star
    from adaptleg.models.knee_model import knee_model_of_thigh
    from adaptleg.models.parameter_file import load_leg_description
    from adaptleg.models.payload import KG_PER_LB
    from adaptleg.models.sagittal_dynamics import joint_torques_from_hip_force
    from adaptleg.models.sagittal_leg import SagittalLeg
    from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config
    from adaptleg.simulation.pushes import hip_force_at

    drawn = SagittalLeg(load_leg_description(config["leg_file"] or None),
                        config["payload_lb"] * KG_PER_LB).parameters  # fmt: skip
    g = drawn.gravity_m_per_s2
    from adaptleg.scenarios.registry import get_scenario

    # the run's plant and pushes; its θ(0) is not needed (nor its file still there), and a run
    # of an older adaptleg may lack keys added since, whose defaults change nothing
    setup = hybrid_setup_from_config({**get_scenario("squat").defaults, **config,
                                      "knee.theta0_file": "", "knee.theta0": "cad"})
    forces = np.array([hip_force_at(setup.plant.pushes, t) for t in time_s])

    def hip_torque(ankle: np.ndarray, knee: np.ndarray) -> np.ndarray:
        if not np.any(forces):
            return np.zeros_like(knee)
        return np.array([joint_torques_from_hip_force(np.array([a, k]), f, drawn)[1]
                         for a, k, f in zip(ankle, knee, forces, strict=True)])  # fmt: skip

    cad = np.concatenate([knee_theta_star(knee_model_of_thigh(drawn.thigh), g), [0.0] * 3])
    truth = None if boards else np.concatenate(
        [setup.knee_theta_true, [0.0, setup.plant.knee_friction_n_m, 0.0]])  # fmt: skip
    period = setup.timing.controller_period_s  # the knee board's, its filter's step
    delay = period / np.expm1(2.0 * np.pi * setup.controllers.force_filter.cutoff_hz * period)
    return _Rig(drawn.knee_actuator, hip_torque, drawn.shin.length_m, g, cad, truth,
                delay)  # fmt: skip


def knee_rows(motion: Motion, shin_length_m: float, gravity_m_per_s2: float,
              knee_actuator) -> np.ndarray:  # fmt: skip
    """The knee row's regressor at each of ``motion``'s samples (samples, 6) (module
    docstring)."""
    q1, q2 = motion.q.T
    dq1, dq2 = motion.dq.T
    ddq1, ddq2 = motion.ddq.T
    s2, c2, s12, c12 = np.sin(q2), np.cos(q2), np.sin(q1 + q2), np.cos(q1 + q2)
    lever = shin_length_m / gravity_m_per_s2
    return np.column_stack([c12 + lever * (ddq1 * s2 - dq1**2 * c2),
                            s12 - lever * (ddq1 * c2 + dq1**2 * s2),
                            ddq1 + ddq2, dq2, np.sign(dq2),
                            _moment_arms(q2, knee_actuator)])  # fmt: skip


def identify_knee_log(log: KneeLog, method: str = "wls",
                      cutoff_hz: float | None = None) -> KneeIdentified:  # fmt: skip
    """Identify the knee of ``log``'s rig; the filter's cutoff ``least_squares.log_motion``'s
    unless given."""
    bandwidth, motion = log_motion(log.time_s, log.q_rad, log.torque_n_m, log.q_desired_rad,
                                   log.torque_delay_s, cutoff_hz)  # fmt: skip
    rows = knee_rows(motion, log.shin_length_m, log.gravity_m_per_s2, log.knee_actuator)
    fit = fit_base_parameters(rows, motion.torque, method)
    return KneeIdentified(fit, bandwidth, motion, log.cad, log.truth)


def knee_prediction_rms(identified: KneeIdentified, log: KneeLog) -> tuple[float, float]:
    """(RMS of τ − Y·θ, RMS of τ) of the knee on another log of a rig [N·m], filtered at the
    identification's cutoff."""
    motion = filtered_motion(log.time_s, log.q_rad, log.torque_n_m, identified.motion.cutoff_hz,
                             log.torque_delay_s)  # fmt: skip
    rows = knee_rows(motion, log.shin_length_m, log.gravity_m_per_s2, log.knee_actuator)
    predicted = rows @ identified.fit.values
    error = motion.torque[:, 0] - predicted
    return float(np.sqrt(np.mean(error**2))), float(np.sqrt(np.mean(motion.torque**2)))


def knee_identification_file(identified: KneeIdentified, source: str) -> str:
    """The identification's file (``models.identified_file.knee_identified_text``)."""
    from adaptleg.models.identified_file import knee_identified_text

    fit = identified.fit
    summary = {"source": source, "method": fit.method,
               "cutoff_hz": float(identified.motion.cutoff_hz),
               "condition_number": fit.condition_number}  # fmt: skip
    base = [(name, float(v), float(s))
            for (name, _), v, s in zip(PARAMETERS, fit.values, fit.std, strict=True)]
    return knee_identified_text(summary, base, identified.theta)
