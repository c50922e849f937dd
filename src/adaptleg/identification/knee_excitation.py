"""An exciting trajectory for the knee on the fixed shin of 5.3 (``adaptleg excite knee``).

It is ``excitation.design_excitation``'s Fourier series for the one joint. Its knee regressor
(``knee_identification.knee_rows`` with q1 = 0: cos φ, sin φ, φ̈, friction and the load cell's
offset), stacked over the period, is best conditioned, within:
* the leg file's knee range;
* the knee's velocity limit, thor_sagittal.urdf's (the URDF of the same leg; the leg and
  actuator files give none);
* the knee actuator's force, F = τ/f_m(q2) (3.8), at most what its drive's peak current pushes
  through its ball screw, 2π·η·k_t·I_peak/lead.

The torques the limits bound are those of the leg file's knee (θ* of (5.19)–(5.21), no
friction). ``knee-sim`` tracks the file (``trajectory.file``); the boards of 5.4 take a sine.
"""

from __future__ import annotations

import numpy as np

from adaptleg.identification.excitation import (
    Excitation,
    LegLimits,
    condition_number,
    design_excitation,
)
from adaptleg.identification.knee_identification import PARAMETERS, knee_rows
from adaptleg.identification.least_squares import Motion
from adaptleg.models.base_parameters import BaseParameters
from adaptleg.scenarios.knee_sim import KNEE_JOINT

__all__ = ["KNEE_JOINT", "knee_excitation", "knee_sinusoid_condition"]

VELOCITY_LIMIT_RAD_PER_S = 5.0  # thor_sagittal.urdf's knee_pitch limit


def knee_excitation(leg_file: str | None, actuator_file: str | None, period_s: float,
                    harmonics: int, seed: int = 0) -> Excitation:  # fmt: skip
    """The knee's excitation for the leg file (None: THOR's) and actuator file (None: THOR's).

    Raises:
        AdaptLegError: A period or harmonics count out of range, or no start met the limits.
    """
    from adaptleg.control.knee_variants import knee_theta_star
    from adaptleg.models.actuator_geometry import moment_arm
    from adaptleg.models.parameter_file import load_leg_description
    from adaptleg.simulation.actuator_parameters import (
        load_actuator_description,
        screw_force_per_amp,
    )

    leg = load_leg_description(leg_file)
    sagittal, actuator = leg.sagittal, load_actuator_description(actuator_file)
    g, geometry = sagittal.gravity_m_per_s2, sagittal.knee_actuator
    force_limit_n = screw_force_per_amp(actuator.motor, actuator.transmission) * (
        actuator.motor.peak_current_a)  # fmt: skip
    cad = np.concatenate([knee_theta_star(leg.knee_model, g), np.zeros(len(PARAMETERS) - 3)])

    def regressor(q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        motion = Motion(np.zeros(1), np.array([[0.0, q[0]]]), np.array([[0.0, dq[0]]]),
                        np.array([[0.0, ddq[0]]]), np.zeros((1, 1)), 1.0, 1)  # fmt: skip
        return knee_rows(motion, sagittal.shin.length_m, g, geometry)

    def force_loads(q: np.ndarray, torque: np.ndarray) -> np.ndarray:
        arms = np.array([moment_arm(float(angle), geometry) for angle in q[:, 0]])
        return np.abs(torque[:, 0] / arms)[:, None] / force_limit_n

    joint_range = leg.joint_range
    limits = LegLimits(np.array([joint_range.knee_min_rad]), np.array([joint_range.knee_max_rad]),
                       np.array([VELOCITY_LIMIT_RAD_PER_S]), np.array([np.inf]))  # fmt: skip
    columns = len(PARAMETERS)
    every_column = BaseParameters(np.arange(columns), np.zeros(0, dtype=int),
                                  np.zeros((columns, 0)))  # fmt: skip
    return design_excitation(regressor, every_column, cad, limits, period_s, harmonics,
                             seed=seed, strut_loads=force_loads)  # fmt: skip


def knee_sinusoid_condition(config: dict) -> float:
    """The condition number of the same regressor along knee-sim's cosine (its configuration's
    ``trajectory.*``), sampled as a design is: the trajectory the excitation is compared with."""
    from adaptleg.identification.excitation import SAMPLES_PER_PERIOD, sinusoid_states
    from adaptleg.models.parameter_file import load_leg_description

    sagittal = load_leg_description(config["leg_file"] or None).sagittal
    omega = config["trajectory.omega_rad_per_s"]
    t = np.linspace(0.0, 2.0 * np.pi / omega, SAMPLES_PER_PERIOD, endpoint=False)
    q, dq, ddq = sinusoid_states([np.radians(config["trajectory.offset_deg"])],
                                 [np.radians(config["trajectory.amplitude_deg"])], [omega],
                                 [config["trajectory.phase_rad"]], t)  # fmt: skip
    zero = np.zeros_like(q)
    motion = Motion(t, np.hstack([zero, q]), np.hstack([zero, dq]), np.hstack([zero, ddq]),
                    np.zeros((len(t), 1)), 1.0, 1)  # fmt: skip
    rows = knee_rows(motion, sagittal.shin.length_m, sagittal.gravity_m_per_s2,
                     sagittal.knee_actuator)  # fmt: skip
    return condition_number(rows)
