"""The hardware experiments of 5.4, simulated: knee torque control with ankle position control.

``knee-regulation`` (Figs 5.11–5.14), ``knee-regulation-push`` (Figs 5.15–5.18) and ``squat``
(Figs 5.19–5.33) run the hybrid loop of Fig. 5.9 (``simulation.hybrid_loop``) with the gains of
5.4.4 and 5.4.3, read with the knee's errors in degrees (``control.knee_gain_units``: K1 = 17
N·m/deg is 974 N·m/rad). Chosen here, as the thesis does not state them (docs/design.md E8):

* the AIVSDE's unit: encoder counts (its 5.4.2 values work there; see ``estimation.aivsde``);
* the ankle PID: k_P = 150 A/rad, k_I = 300 A/(rad·s), k_D = 20 A·s/rad for pitch and roll, a
  5 ms derivative filter: "relatively high" (5.4.1) against the leg's ≈ 300 N·m/rad of toppling
  gravity (two actuators give ≈ 11.8 N·m per ampere of u_p);
* θ(0) = (−0.77 N·m, −40.35 N·m, 1.69 kg·m²), θ* of the CAD thigh with the 20 lb the gains were
  tuned for (5.4.3), for every payload; regulation runs with that 20 lb payload;
* the roll axis: J_roll = D11(q = 0) (the leg's inertia about the ankle), toppling stiffness
  k_g = m·g·h of the leg and payload, damping 1 N·m·s/rad;
* the squat: q_2,d = −25°·(1 − cos(2π·t/10 s)) for 20 s, q_1,d = slope·q2 measured with the slope
  fitted by ``squat_kinematics`` (−0.4892);
* the regulation pushes: 10 N along +x at the hip, 1 s long (the thesis: "a few seconds", but
  pushes 2–2.5 s apart leave no time to recover from 2 s ones). 10 N bends the knee ≈ 2°; from
  15 N on, the adaptation takes the push for a change of gravity (θ1 moves ≈ 5 N·m at 20 N),
  and the release overshoots by ≈ 2°, which takes longer than the 1 s gap to die out.
The run starts in static equilibrium: actuator forces that hold the leg at q(0), and integrators
holding the currents they need.
"""

from __future__ import annotations

import dataclasses
import functools
import math

from adaptleg.analysis.divergence import divergence_metrics
from adaptleg.analysis.hybrid_metrics import hybrid_metrics
from adaptleg.control.knee_variants import KNEE_CONTROLLERS
from adaptleg.scenarios.conditioning_options import CONDITIONING_DEFAULTS
from adaptleg.scenarios.engines import (
    ENGINE_DEFAULTS,
    PHYSICS_DEFAULTS,
    engine_from_config,
    physics_from_config,
)
from adaptleg.scenarios.foot import FOOT_DEFAULTS, foot_from_config, foot_metrics
from adaptleg.scenarios.hybrid_setup import HYBRID_EFFECTS, hybrid_setup_from_config
from adaptleg.scenarios.lab_realism import REALISM_DEFAULTS
from adaptleg.scenarios.plant_variation import PLANT_VARIATION_DEFAULTS
from adaptleg.scenarios.registry import Scenario, register
from adaptleg.simulation.composed_loops import simulate_hybrid_composed
from adaptleg.simulation.hybrid_loop import simulate_hybrid
from adaptleg.simulation.run import Run

COMMON = {
    **PLANT_VARIATION_DEFAULTS,
    "controller": "adaptive",  # or a name of control.knee_variants.KNEE_CONTROLLERS
    "duration_s": 10.0,
    "plant_rate_hz": 10_000.0,
    "force_rate_hz": 1000.0,  # force loops, ankle PID, estimators
    "knee_rate_hz": 100.0,  # the adaptive torque controller
    "leg_file": "",
    "actuator_file": "",
    "seed": 1,
    **ENGINE_DEFAULTS,  # or engine = "composed" (scenarios.engines): the same run, composed
    **PHYSICS_DEFAULTS,  # or physics = "mujoco": the same leg on MuJoCo's physics
    **REALISM_DEFAULTS,  # or realism = "lab" (scenarios.lab_realism)
    **CONDITIONING_DEFAULTS,  # the load cell's analog filter, oversampling (conditioning_options)
    "payload_lb": 20.0,
    "squat": False,
    "initial.q2_deg": 0.0,
    "initial.theta": [-0.77, -40.35, 1.69],  # θ* of the CAD thigh with 20 lb
    "knee.theta0": "cad",  # start from initial.theta, or "payload": θ* with the run's payload
    "knee.theta0_file": "",  # a file of adaptleg identify to start from instead of initial.theta
    "trajectory.offset_deg": 0.0,
    "trajectory.amplitude_deg": 0.0,
    "trajectory.omega_rad_per_s": 0.0,
    "trajectory.phase_rad": 0.0,
    # 5.4.4's gains, in the degree units of ``control.knee_gain_units`` (our reading)
    "knee.stiffness_n_m_per_deg": 2.0,
    "knee.damping_n_m_s_per_deg": 0.1,
    "knee.lambda_p_per_s": 2.0,
    "knee.adaptation_gain_per_deg": [1.0, 10.0, 0.03],
    "knee.theta3_reading": "rad",  # q̇_rv in rad/s² for θ3 (docs/design.md E11); or "deg"
    "knee.theta_max": 0.0,  # the projection (3.74)-(3.76)'s bound on ‖θ‖; 0: none (the thesis's)
    "knee.omega_n_rad_per_s": 3.0,
    "knee.zeta": 1.0,
    "force.kp": 0.23,
    "force.ki": 0.15,
    "force.kp_slope": 0.0,
    "force.kp_max": 1e9,
    "ankle.kp": [150.0, 150.0],
    "ankle.ki": [300.0, 300.0],
    "ankle.kd": [20.0, 20.0],
    "ankle.derivative_time_constant_s": 0.005,
    "aivsde.k1": 10.0,
    "aivsde.k2": 20.0,
    "aivsde.kb": 5.0,
    "aivsde.alpha_r": 0.1,
    "aivsde.mu": 1.0,
    "aivsde.k_r0": 0.1,
    "roll.damping_n_m_s": 1.0,
    **FOOT_DEFAULTS,  # bolted to a plate, as in the thesis, or (MuJoCo) on the ground
    "pushes.magnitude_n": 10.0,
    "pushes.duration_s": 1.0,
    "pushes.starts_s": [],
    "pushes.directions": [],
}
REGULATION = {**COMMON, "initial.q2_deg": -1.8, "trajectory.offset_deg": -4.0}  # 5.4.4
REGULATION_PUSH = {
    **REGULATION,
    "duration_s": 20.0,
    "pushes.starts_s": [5.5, 7.5, 10.0, 12.5, 15.0, 17.5],
    "pushes.directions": ["+x"] * 6,
}
SQUAT = {
    **COMMON,
    "duration_s": 20.0,
    "payload_lb": 20.0,
    "squat": True,
    "trajectory.offset_deg": -25.0,  # −25°·(1 − cos(2π·t/10)) = −25° + 25°·sin(2π·t/10 + π/2)
    "trajectory.amplitude_deg": 25.0,
    "trajectory.omega_rad_per_s": 2 * math.pi / 10.0,
    "trajectory.phase_rad": math.pi / 2,
    "knee.stiffness_n_m_per_deg": 17.0,  # 5.4.3, degree units as above
    "knee.damping_n_m_s_per_deg": 1.0,
    "knee.lambda_p_per_s": 0.5,
    "knee.adaptation_gain_per_deg": [1.25, 20.0, 0.03],
    "force.kp": 0.05,
    "force.ki": 0.08,
    "force.kp_slope": 1e-3,
    "force.kp_max": 0.1,
}


def run_hybrid(name: str, config: dict) -> Run:
    """A run of the hybrid scenario ``name`` (its resolved ``config``), with its metrics."""
    setup = hybrid_setup_from_config(config)
    loop = setup.loop
    physics = physics_from_config(config)
    foot = foot_from_config(config, physics)
    if physics == "mujoco":
        from adaptleg.simulation.mujoco_plant import hybrid_mujoco_leg

        # its MuJoCo objects live in mujoco_leg until the run ends
        mujoco_leg = hybrid_mujoco_leg(setup.plant, setup.x0, setup.timing.plant_dt_s,
                                       foot=foot)  # fmt: skip
        loop = loop._replace(physics=mujoco_leg.plant)
    simulate = engine_from_config(name, config, simulate_hybrid, simulate_hybrid_composed)
    run = simulate(loop, setup.timing, config["seed"])
    run.layout = dataclasses.replace(run.layout, theta_true=tuple(map(float,
                                                                      setup.knee_theta_true)))
    add_hybrid_metrics(run, setup, name)
    if foot is not None:
        run.metrics.update(foot_metrics(mujoco_leg))
    return run




def add_hybrid_metrics(run: Run, setup, name: str) -> None:
    """The metrics of a hybrid run — simulated, with the boards' C code, or a hardware log."""
    run.metrics.update(hybrid_metrics(
        run, setup.plant.pushes, setup.actuator.motor,
        setup.leg.joint_range, name,
    ))  # fmt: skip
    arms = setup.leg.parameters
    run.metrics.update(divergence_metrics(run, {
        "q_ankle_rad": arms.ankle_actuator, "q_knee_rad": arms.knee_actuator}))  # fmt: skip


# The scenarios of Fig. 5.9's leg, whose start ``hybrid_setup_from_config`` builds.
HYBRID_SCENARIOS = ("knee-regulation", "knee-regulation-push", "squat")


def _register(name: str, description: str, thesis: str, defaults: dict, success=()) -> None:
    runner = functools.partial(run_hybrid, name)
    register(
        Scenario(name, description, thesis, defaults, runner, tuple(success), KNEE_CONTROLLERS,
                 lab_effects=HYBRID_EFFECTS)  # fmt: skip
    )


# What counts as reproducing the thesis's figure (a sweep's success rate): the leg must also stay
# in its range and within the drive's peak current.
HOLDS = (("current.limit_hit", 0.0), ("leg.left_joint_range", 0.0))


_register(
    "knee-regulation",
    "hybrid loop (Fig. 5.9): knee to -4° from -1.8°, ankle PID at 0, 20 lb (gains of 5.4.4)",
    "5.4.4, Figs 5.11-5.14",
    REGULATION,
    (("knee.steady_state_error", 0.3), *HOLDS),
)
_register(
    "knee-regulation-push",
    "knee-regulation with six +x pushes near the hip from 5.5 s to 17.5 s",
    "5.4.4, Figs 5.15-5.18",
    REGULATION_PUSH,
)
_register(
    "squat",
    "loaded squat, hip above the ankle; payload_lb=0..80 (gains of 5.4.3 for every payload)",
    "5.4.3, Figs 5.19-5.33",
    SQUAT,
    (("knee.max_abs_position_error", 2.0), *HOLDS),
)
