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

import functools
import math

import numpy as np

from adaptleg.analysis.hybrid_metrics import hybrid_metrics
from adaptleg.control.ankle_pid import make_ankle_pid_params
from adaptleg.control.force_pi import force_pi_initial_state, make_force_pi_params
from adaptleg.control.knee_adaptive import knee_initial_state, make_knee_adaptive_params
from adaptleg.control.knee_gain_units import knee_gains_from_degree_units
from adaptleg.control.knee_variants import KNEE_CONTROLLERS, knee_controller_setup
from adaptleg.control.reference_model import gains_for_period
from adaptleg.errors import ConfigurationError
from adaptleg.estimation.aivsde import aivsde_initial_state, make_aivsde_params
from adaptleg.estimation.filters import filter_initial_state, make_low_pass_params
from adaptleg.models.actuator_geometry import actuator_length, moment_arm
from adaptleg.models.ankle_3d import ankle_actuator_lengths
from adaptleg.models.parameter_file import load_leg_description
from adaptleg.models.payload import KG_PER_LB
from adaptleg.models.sagittal_dynamics import gravity_vector, mass_matrix
from adaptleg.models.sagittal_leg import SagittalLeg
from adaptleg.models.squat_kinematics import fit_squat_line
from adaptleg.scenarios.plant_variation import PLANT_VARIATION_DEFAULTS, plant_description
from adaptleg.scenarios.rates import engine_from_config
from adaptleg.scenarios.registry import Scenario, register
from adaptleg.simulation.actuator_parameters import (
    load_actuator_description,
    reflected_mass,
    screw_force_per_amp,
)
from adaptleg.simulation.composed_loops import simulate_hybrid_composed
from adaptleg.simulation.hybrid_loop import HybridControllers, simulate_hybrid
from adaptleg.simulation.hybrid_plant import HybridPlant
from adaptleg.simulation.pushes import push_table
from adaptleg.simulation.run import Run
from adaptleg.simulation.timing import make_timing
from adaptleg.simulation.trajectory import trajectory_from_config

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
    "engine": "compiled",  # or "composed" (scenarios.rates): the same run from components
    "payload_lb": 20.0,
    "squat": False,
    "initial.q2_deg": 0.0,
    "initial.theta": [-0.77, -40.35, 1.69],
    "trajectory.offset_deg": 0.0,
    "trajectory.amplitude_deg": 0.0,
    "trajectory.omega_rad_per_s": 0.0,
    "trajectory.phase_rad": 0.0,
    # 5.4.4's gains, in the degree units of ``control.knee_gain_units`` (our reading)
    "knee.stiffness_n_m_per_deg": 2.0,
    "knee.damping_n_m_s_per_deg": 0.1,
    "knee.lambda_p_per_s": 2.0,
    "knee.adaptation_gain_per_deg": [1.0, 10.0, 0.03],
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


def _plant(config: dict, leg: SagittalLeg, q0: np.ndarray):
    actuator = load_actuator_description(config["actuator_file"] or None)
    transmission = actuator.transmission
    p = leg.parameters
    # Toppling stiffness sideways: m·g·h = −∂G1/∂q1 at upright (the sagittal analogue).
    h = 1e-6
    k_g = float(
        -(gravity_vector(np.array([h, 0.0]), p)[0] - gravity_vector(np.array([-h, 0.0]), p)[0])
        / (2 * h)
    )
    offsets = leg.description.ankle_lateral
    return actuator, HybridPlant(
        leg=p,
        ankle_offsets=offsets,
        knee_motor=actuator.motor,  # command_sign −1: the PI of (4.2) with the stand's sign
        ankle_motor=actuator.motor._replace(command_sign=1.0),  # (5.37) carries the sign
        transmission=transmission,
        force_per_amp=screw_force_per_amp(actuator.motor, transmission),
        nut_mass_kg=reflected_mass(actuator.motor, transmission),
        roll_inertia_kg_m2=float(mass_matrix(np.zeros(2), p)[0, 0]),
        roll_gravity_n_m=k_g,
        roll_damping_n_m_s=config["roll.damping_n_m_s"],
        knee_rod_length_0_m=float(actuator_length(q0[1], p.knee_actuator)),
        ankle_rod_length_0_m=ankle_actuator_lengths(q0[0], 0.0, p.ankle_actuator, offsets),
        pushes=push_table(
            config["pushes.magnitude_n"], config["pushes.duration_s"],
            config["pushes.starts_s"], config["pushes.directions"],
        ),
    )  # fmt: skip


def _equilibrium(plant: HybridPlant, q0: np.ndarray):
    """Actuator forces holding the leg still at q0 (G = B·u) and the nut offsets that carry them."""
    g = gravity_vector(q0, plant.leg)
    knee_force = g[1] / moment_arm(q0[1], plant.leg.knee_actuator)
    ankle_force = g[0] / (2.0 * moment_arm(q0[0], plant.leg.ankle_actuator))
    k = plant.transmission.stiffness_n_per_m
    x0 = np.zeros(12)
    x0[0:2] = q0
    x0[6], x0[8], x0[10] = knee_force / k, ankle_force / k, ankle_force / k
    return knee_force, ankle_force, x0


def _run_hybrid(name: str, config: dict) -> Run:
    payload_kg = config["payload_lb"] * KG_PER_LB
    if not 0.0 <= config["payload_lb"] <= 80.0:
        raise ConfigurationError(f"payload_lb = {config['payload_lb']}: allowed 0 to 80 lb")
    drawn = load_leg_description(config["leg_file"] or None)
    leg = SagittalLeg(plant_description(config, drawn), payload_kg)  # the plant
    q0 = np.array([0.0, math.radians(config["initial.q2_deg"])])
    actuator, plant = _plant(config, leg, q0)
    knee_force, ankle_force, x0 = _equilibrium(plant, q0)
    chain = actuator.load_cell
    gamma, theta0 = knee_controller_setup(
        config["controller"], config["knee.adaptation_gain_per_deg"], config["initial.theta"],
        leg.parameters.thigh, leg.parameters.gravity_m_per_s2,
    )  # fmt: skip
    gains = knee_gains_from_degree_units(
        config["knee.stiffness_n_m_per_deg"], config["knee.damping_n_m_s_per_deg"], gamma
    )
    slope = fit_squat_line(leg.parameters.shin.length_m, leg.parameters.thigh.length_m).slope
    ctl = HybridControllers(
        knee=make_knee_adaptive_params(
            leg.parameters.knee_actuator,
            stiffness=gains.stiffness, damping=gains.damping,
            adaptation_gain=gains.adaptation_gain,
            omega_n_rad_per_s=config["knee.omega_n_rad_per_s"], zeta=config["knee.zeta"],
            lambda_p_per_s=config["knee.lambda_p_per_s"],
            gravity_m_per_s2=leg.parameters.gravity_m_per_s2,
        ),
        force=make_force_pi_params(
            config["force.kp"], config["force.ki"], kp_slope=config["force.kp_slope"],
            kp_max=config["force.kp_max"], output_limits=None,  # the drive limits the current
        ),
        ankle=make_ankle_pid_params(
            config["ankle.kp"], config["ankle.ki"], config["ankle.kd"],
            config["ankle.derivative_time_constant_s"], current_limits=None,
        ),
        estimator=make_aivsde_params(
            config["aivsde.k1"], config["aivsde.k2"], config["aivsde.kb"],
            config["aivsde.alpha_r"], config["aivsde.mu"],
        ),
        load_cell=chain,
        force_filter=make_low_pass_params(chain.filter_cutoff_hz),
        encoder_bits=actuator.encoder_bits,
        squat_slope=slope if config["squat"] else 0.0,
    )  # fmt: skip
    timing = make_timing(
        config["duration_s"],
        config["plant_rate_hz"],
        config["force_rate_hz"],
        config["force_rate_hz"],
    )
    ratio = config["force_rate_hz"] / config["knee_rate_hz"]
    if config["knee_rate_hz"] <= 0 or abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise ConfigurationError(
            f"knee_rate_hz = {config['knee_rate_hz']:g}: its period must be a whole number of "
            f"force-loop periods (force_rate_hz = {config['force_rate_hz']:g})"
        )
    knee_steps = timing.controller_steps * round(ratio)
    ctl = ctl._replace(knee=gains_for_period(ctl.knee, timing.plant_dt_s * knee_steps))
    step = 2 * math.pi / 2**actuator.encoder_bits
    knee_current = knee_force / plant.force_per_amp
    ankle_current = ankle_force / plant.force_per_amp
    pi_state = force_pi_initial_state()._replace(
        integral=knee_current / plant.knee_motor.command_sign / ctl.force.ki
    )
    ankle_state = _ankle_holding_state(ctl.ankle, ankle_current)
    states = (
        knee_initial_state(q0[1], theta0),
        pi_state,
        ankle_state,
        aivsde_initial_state(q0[0] / step, config["aivsde.k_r0"]),
        aivsde_initial_state(q0[1] / step, config["aivsde.k_r0"]),
        filter_initial_state(),
    )
    trajectory = trajectory_from_config(config)
    simulate = engine_from_config(config, simulate_hybrid, simulate_hybrid_composed)
    run = simulate(
        name, config, plant, ctl, states, x0, trajectory, timing, knee_steps, config["seed"]
    )
    run.metrics.update(hybrid_metrics(
        run, plant.pushes, actuator.motor.continuous_current_a, leg.joint_range, name
    ))  # fmt: skip
    return run


def _ankle_holding_state(params, ankle_current: float):
    """Ankle PID state whose pitch integral holds both actuators at ``ankle_current``."""
    from adaptleg.control.ankle_pid import ankle_pid_initial_state

    state = ankle_pid_initial_state()
    # (5.37): i = −(u_p ± u_r), so holding i needs u_p = −i, carried by k_I·∫e.
    state.integral[0] = -ankle_current / params.ki[0]
    return state


def _register(name: str, description: str, thesis: str, defaults: dict, success=()) -> None:
    runner = functools.partial(_run_hybrid, name)
    register(
        Scenario(name, description, thesis, defaults, runner, tuple(success), KNEE_CONTROLLERS)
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
