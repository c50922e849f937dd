"""The chapter-3 simulations of the sagittal 2-DOF leg, section 3.4, Figs 3.6–3.15.

Gains of 3.4: K_s = diag(150, 50), K_d = diag(15, 5), Λ_p = I, Γ = diag(0.1, 0.1, 0.1, 0.1, 1, 1,
0.5, 0.5, 0.5, 0.5), ω_n = 3, ζ = 1; q(0) = (−4°, −6°), q̇(0) = 0, q_r(0) = q(0).

Chosen here because the thesis does not state them (docs/design.md E8):
* the sinusoids' frequency: 1 rad/s (q_d,1 = −20°·sin t, q_d,2 = 30°·sin t);
* θ(0) = 0.5·θ* of the leg as drawn (the leg file, no payload, no ``plant.*`` variation): the
  controller starts with half the nominal parameters;
* the projection bound θ_max = 500 (ε_θ = 0.1): ‖θ*‖ = 13.3 for THOR (θ_G2 = m2·g·L1 + m1·g·l_cm1y
  dominates) and 231 for the heaviest leg a sweep draws (80 lb at the hip, links 30 % heavier),
  so the bound admits every leg a sweep simulates, twice over; never active in the thesis's runs
  (‖θ‖ ≤ 7), a guard against drift (3.3.4);
* the pushes (100 N, 0.25 s, at the hip along +x, −x, +y, −y): at 2, 6, 10 and 14 s, 4 s apart,
  so the leg settles between them (it recovers in well under 3 s); 18 s in all;
* regulation holds q = 0 from q(0) = 0.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np

from adaptleg.analysis.divergence import divergence_metrics
from adaptleg.analysis.tracking_metrics import (
    force_and_theta_metrics,
    joint_range_metric,
    joint_tracking_metrics,
    push_metrics,
)
from adaptleg.control.sagittal_variants import SAGITTAL_CONTROLLERS, controller_setup
from adaptleg.models.parameter_file import load_leg_description
from adaptleg.models.sagittal_leg import SagittalLeg
from adaptleg.scenarios.engines import PHYSICS_DEFAULTS, engine_from_config, physics_from_config
from adaptleg.scenarios.plant_variation import PLANT_VARIATION_DEFAULTS, plant_description
from adaptleg.scenarios.rates import RATE_DEFAULTS, timing_from_config
from adaptleg.scenarios.registry import Scenario, register
from adaptleg.scenarios.start_checks import check_start
from adaptleg.simulation.composed_loops import simulate_sagittal_composed
from adaptleg.simulation.pushes import push_table
from adaptleg.simulation.sagittal_loop import JOINTS, SagittalLoopSetup, simulate_sagittal
from adaptleg.simulation.sagittal_plant import SagittalLegPlant

if TYPE_CHECKING:
    from adaptleg.simulation.mujoco_plant import MujocoLegPlant
from adaptleg.simulation.trajectory_file import configured_trajectory

TRACKING_THESIS = {f"{j}.max_abs_position_error": "within ±1° (Fig. 3.7)" for j in JOINTS}
# A tracking run succeeds within ±1° at both joints. (Not leg.left_joint_range: the thesis's
# 30° knee sinusoid reaches THOR's +30° limit, so a run that tracks it may graze past it.)
TRACKING_SUCCESS = tuple((f"{j}.max_abs_position_error", 1.0) for j in JOINTS)

# The leg's joints as its URDF (thor_sagittal.urdf, the same angles) names them: a trajectory
# file of ``adaptleg excite thor_sagittal`` drives these.
URDF_JOINT_NAMES = ("ankle_pitch", "knee_pitch")

COMMON = {
    **RATE_DEFAULTS,
    **PHYSICS_DEFAULTS,
    **PLANT_VARIATION_DEFAULTS,
    "controller": "adaptive",  # or a name of control.sagittal_variants.SAGITTAL_CONTROLLERS
    "leg_file": "",  # empty: the built-in THOR leg
    "payload_kg": 0.0,
    "initial.q_deg": [-4.0, -6.0],
    "initial.theta_fraction": 0.5,  # θ(0) = fraction·θ* (unstated in the thesis)
    "gains.stiffness": [150.0, 50.0],
    "gains.damping": [15.0, 5.0],
    "gains.lambda_p_per_s": [1.0, 1.0],
    "gains.adaptation_gain": [0.1, 0.1, 0.1, 0.1, 1.0, 1.0, 0.5, 0.5, 0.5, 0.5],
    "gains.omega_n_rad_per_s": [3.0, 3.0],
    "gains.zeta": [1.0, 1.0],
    "gains.theta_max": 500.0,
    "gains.theta_epsilon": 0.1,
    "trajectory.amplitude_deg": [-20.0, 30.0],
    "trajectory.omega_rad_per_s": [1.0, 1.0],
    "trajectory.phase_rad": [0.0, 0.0],
    "trajectory.offset_deg": [0.0, 0.0],
    "trajectory.file": "",  # a file of adaptleg excite thor_sagittal instead (empty: the sines)
    "pushes.magnitude_n": 100.0,
    "pushes.duration_s": 0.25,
    "pushes.starts_s": [2.0, 6.0, 10.0, 14.0],
    "pushes.directions": ["+x", "-x", "+y", "-y"],
}
TRACKING = {**COMMON, "pushes.starts_s": [], "pushes.directions": []}
TRACKING_PUSH = {**COMMON, "duration_s": 18.0}
REGULATION_PUSH = {
    **COMMON,
    "duration_s": 18.0,
    "initial.q_deg": [0.0, 0.0],
    "trajectory.amplitude_deg": [0.0, 0.0],
}


def _simulate(name: str, config: dict, pushes: np.ndarray, drawn):
    """One closed-loop run of the leg ``drawn`` (its ``LegDescription``), printed per config."""
    nominal = SagittalLeg(drawn)  # what the controller knows
    plant = SagittalLeg(plant_description(config, drawn), config["payload_kg"])
    q0 = np.radians(config["initial.q_deg"])
    gains, state = controller_setup(config["controller"], config, nominal.parameters,
                                    plant.parameters, q0)  # fmt: skip
    timing = timing_from_config(config)
    leg_plant: SagittalLegPlant | MujocoLegPlant = SagittalLegPlant(plant.parameters, pushes)
    if physics_from_config(config) == "mujoco":
        from adaptleg.simulation.mujoco_plant import sagittal_mujoco_leg

        mujoco_leg = sagittal_mujoco_leg(plant.parameters, pushes, q0, plant.payload_kg,
                                         timing.plant_dt_s)  # fmt: skip
        leg_plant = mujoco_leg.plant  # its MuJoCo objects live in mujoco_leg until the end
    setup = SagittalLoopSetup(leg_plant, gains, state, q0,
                              configured_trajectory(config, URDF_JOINT_NAMES))  # fmt: skip
    simulate = engine_from_config(name, config, simulate_sagittal, simulate_sagittal_composed)
    run = simulate(setup, timing)
    true = plant.theta_star()
    if len(run.layout.theta) == len(true):  # θ of (3.55): the plant's own θ*
        run.layout = dataclasses.replace(run.layout, theta_true=tuple(map(float, true)))
    return run


def _runner(name: str, with_pushes: bool, thesis: dict):
    def run(config: dict):
        pushes = push_table(
            config["pushes.magnitude_n"], config["pushes.duration_s"],
            config["pushes.starts_s"], config["pushes.directions"], config["duration_s"],
        )  # fmt: skip
        drawn = load_leg_description(config["leg_file"] or None)  # read once per run
        q0_deg = config["initial.q_deg"]
        if len(q0_deg) == 2:  # (another length: the controller's one-line error)
            ankle_rad, knee_rad = np.radians(q0_deg)
            check_start("initial.q_deg", float(ankle_rad), float(knee_rad), drawn.joint_range)
        result = _simulate(name, config, pushes, drawn)
        for joint in JOINTS:
            result.metrics.update(joint_tracking_metrics(result, joint, thesis))
        result.metrics.update(
            force_and_theta_metrics(result, JOINTS, result.layout.theta)
        )
        result.metrics.update(joint_range_metric(result, drawn.joint_range))
        arms = drawn.sagittal
        actuators = {"q_ankle_rad": arms.ankle_actuator, "q_knee_rad": arms.knee_actuator}
        result.metrics.update(divergence_metrics(result, actuators))
        if with_pushes and len(pushes):
            tracking = np.any(np.asarray(config["trajectory.amplitude_deg"]) != 0.0)
            # While tracking, measure what the pushes add to the unpushed run (tracking_metrics).
            baseline = _simulate(name, config, np.zeros((0, 4)), drawn) if tracking else None
            for joint in JOINTS:
                result.metrics.update(push_metrics(result, joint, pushes, baseline))
        result.layout = dataclasses.replace(result.layout, pushes=pushes)
        return result

    return run


register(Scenario(
    "sagittal-tracking", "2-DOF leg, -20°/30° sinusoids at 1 rad/s, adaptive impedance control",
    "3.4, Figs 3.6-3.9", TRACKING, _runner("sagittal-tracking", False, TRACKING_THESIS),
    TRACKING_SUCCESS, SAGITTAL_CONTROLLERS,
))  # fmt: skip
register(Scenario(
    "sagittal-regulation-push", "2-DOF leg holding q = 0, 100 N 0.25 s pushes at the hip ±x, ±y",
    "3.4, Figs 3.10-3.12", REGULATION_PUSH, _runner("sagittal-regulation-push", True, {}),
    controller_choices=SAGITTAL_CONTROLLERS,
))  # fmt: skip
register(Scenario(
    "sagittal-tracking-push", "2-DOF tracking with the same pushes at the hip",
    "3.4, Figs 3.13-3.15", TRACKING_PUSH, _runner("sagittal-tracking-push", True, {}),
    controller_choices=SAGITTAL_CONTROLLERS,
))  # fmt: skip
