"""``knee-sim``: the knee model with the shin fixed, section 5.3, Figs 5.4–5.8.

q_d = 20°·cos(0.5·t) for 20 s; the plant is (5.7) with v_K = 0 and the 5.3 values of the leg file
(J = 1.7346 kg·m², l_cm2 = (0.0074, 0.3838) m, F_g = 9.81·10.765 N); gains K1 = 30, K2 = 10,
λ_p = 0.5, γ = (300, 100, 0.1), ω_n = 3, ζ = 1; φ(0) = 0.05 rad, q_r(0) = φ(0),
θ(0) = (0.9 N·m, −45 N·m, 1.9 kg·m²). Nothing here is unstated in the thesis.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from adaptleg.analysis.divergence import divergence_metrics
from adaptleg.analysis.tracking_metrics import force_and_theta_metrics, joint_tracking_metrics
from adaptleg.control.knee_adaptive import make_knee_adaptive_params
from adaptleg.control.knee_variants import KNEE_CONTROLLERS, knee_controller_setup, knee_theta_star
from adaptleg.models.parameter_file import load_leg_description
from adaptleg.scenarios.engines import PHYSICS_DEFAULTS, engine_from_config, physics_from_config
from adaptleg.scenarios.rates import RATE_DEFAULTS, timing_from_config
from adaptleg.scenarios.registry import Scenario, register
from adaptleg.scenarios.start_checks import check_start, identified_knee_theta
from adaptleg.simulation.composed_loops import simulate_knee_composed
from adaptleg.simulation.knee_loop import KneeLoopSetup, simulate_knee
from adaptleg.simulation.knee_plant import FixedShinKnee
from adaptleg.simulation.trajectory_file import configured_trajectory

KNEE_JOINT = "knee_pitch"  # the knee's name in a trajectory file (thor_sagittal's)

NAME = "knee-sim"
THESIS = {
    "knee.max_abs_position_error": "within ±0.2° (Fig. 5.6)",
    "knee.max_abs_velocity_error": "within ±0.7 °/s (Fig. 5.6)",
}
# The thesis's own bounds are the criterion: a run above them is reported as above, not passed
# by a wider bound (ours: 0.206° and 0.761 °/s at the ideal 10 kHz controller).
BOUNDS = {"knee.max_abs_position_error": (0.2, "°"), "knee.max_abs_velocity_error": (0.7, "°/s")}

DEFAULTS = {
    **RATE_DEFAULTS,
    **PHYSICS_DEFAULTS,
    "leg_file": "",  # empty: the built-in THOR leg; its [knee_model] is the plant
    "controller": "adaptive",  # or a name of control.knee_variants.KNEE_CONTROLLERS
    "trajectory.amplitude_deg": 20.0,
    "trajectory.omega_rad_per_s": 0.5,
    "trajectory.phase_rad": math.pi / 2,  # a cosine
    "trajectory.offset_deg": 0.0,
    "trajectory.file": "",  # a file of adaptleg excite knee instead of the cosine (empty: it)
    "initial.q_rad": 0.05,
    "initial.theta": [0.9, -45.0, 1.9],
    "knee.theta0_file": "",  # a file of adaptleg identify to start from instead of initial.theta
    "gains.stiffness": 30.0,
    "gains.damping": 10.0,
    "gains.lambda_p_per_s": 0.5,
    "gains.adaptation_gain": [300.0, 100.0, 0.1],
    "gains.omega_n_rad_per_s": 3.0,
    "gains.zeta": 1.0,
}


def run_knee_sim(config: dict):
    """Run ``knee-sim`` with a resolved configuration; returns the ``Run`` with its metrics."""
    leg = load_leg_description(config["leg_file"] or None)
    gravity = leg.sagittal.gravity_m_per_s2
    check_start("initial.q_rad", None, config["initial.q_rad"], leg.joint_range)
    gains = make_knee_adaptive_params(
        leg.sagittal.knee_actuator,
        stiffness=config["gains.stiffness"],
        damping=config["gains.damping"],
        adaptation_gain=config["gains.adaptation_gain"],
        omega_n_rad_per_s=config["gains.omega_n_rad_per_s"],
        zeta=config["gains.zeta"],
        lambda_p_per_s=config["gains.lambda_p_per_s"],
        gravity_m_per_s2=gravity,
    )
    trajectory = configured_trajectory(config, (KNEE_JOINT,))
    identified = identified_knee_theta(config)
    theta0 = config["initial.theta"] if identified is None else identified
    controller = knee_controller_setup(config["controller"], gains, theta0,
                                       config["initial.q_rad"], leg.knee_model, gravity)
    timing = timing_from_config(config)
    plant: Any = FixedShinKnee(leg.knee_model, leg.sagittal.knee_actuator, gravity)
    if physics_from_config(config) == "mujoco":
        from adaptleg.simulation.mujoco_plant import fixed_shin_knee_mujoco

        mujoco_knee = fixed_shin_knee_mujoco(plant, leg.sagittal.shin.length_m,
                                             config["initial.q_rad"], timing.plant_dt_s)
        plant = mujoco_knee.plant  # its MuJoCo objects live in mujoco_knee until the end
    setup = KneeLoopSetup(plant, controller.gains, controller.state, config["initial.q_rad"],
                          trajectory)  # fmt: skip
    simulate = engine_from_config(NAME, config, simulate_knee, simulate_knee_composed)
    run = simulate(setup, timing)
    true = knee_theta_star(leg.knee_model, gravity)  # (5.19)-(5.21) of the simulated knee
    run.layout = dataclasses.replace(run.layout, theta_true=tuple(map(float, true)))
    run.metrics.update(joint_tracking_metrics(run, "knee", THESIS))
    for key, (bound, unit) in BOUNDS.items():
        metric = run.metrics[key]
        if metric.value > bound:  # say so where it is read
            above = f"{metric.thesis}: above it by {metric.value - bound:.3g} {unit}"
            run.metrics[key] = metric._replace(thesis=above)
    run.metrics.update(force_and_theta_metrics(run, ("knee",), run.layout.theta))
    run.metrics.update(divergence_metrics(run, {"q_knee_rad": leg.sagittal.knee_actuator}))
    return run


register(
    Scenario(
        name=NAME,
        description="knee model, shin fixed, 20° cosine at 0.5 rad/s (adaptive torque control)",
        thesis="5.3, Figs 5.4-5.8",
        defaults=DEFAULTS,
        runner=run_knee_sim,
        success=tuple((key, bound) for key, (bound, _) in BOUNDS.items()),
        controller_choices=KNEE_CONTROLLERS,
    )
)
