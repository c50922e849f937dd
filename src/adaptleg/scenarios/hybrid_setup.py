"""Fig. 5.9's leg ready to run: the hybrid plant, every loop's gains, the start in equilibrium.

``hybrid_setup_from_config(config)`` turns a resolved configuration of the 5.4 scenarios
(``knee-regulation``, ``knee-regulation-push``, ``squat``) into a ``HybridSetup``: what the
fused and the composed loops run, and what a user composing a loop of their own starts from
(``adaptleg.hybrid_setup``). The choices behind the values are in ``hybrid_experiments``.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from adaptleg.control.ankle_pid import AnklePIDState, ankle_pid_initial_state, make_ankle_pid_params
from adaptleg.control.force_pi import ForcePIState, force_pi_initial_state, make_force_pi_params
from adaptleg.control.knee_adaptive import make_knee_adaptive_params
from adaptleg.control.knee_gain_units import THETA3_READINGS, knee_gains_from_degree_units
from adaptleg.control.knee_variants import knee_controller_setup, knee_theta_star
from adaptleg.control.reference_model import gains_for_period
from adaptleg.errors import ConfigurationError
from adaptleg.estimation.aivsde import aivsde_initial_state, make_aivsde_params
from adaptleg.estimation.filters import filter_initial_state, make_low_pass_params
from adaptleg.models.actuator_geometry import actuator_length, moment_arm
from adaptleg.models.ankle_3d import ankle_actuator_lengths
from adaptleg.models.knee_model import knee_model_of_thigh
from adaptleg.models.parameter_file import load_leg_description
from adaptleg.models.payload import KG_PER_LB
from adaptleg.models.sagittal_dynamics import gravity_vector, mass_matrix
from adaptleg.models.sagittal_leg import SagittalLeg
from adaptleg.models.squat_kinematics import fit_squat_line
from adaptleg.scenarios.conditioning_options import conditioned_chain
from adaptleg.scenarios.lab_realism import realism_from_config
from adaptleg.scenarios.plant_variation import plant_description
from adaptleg.scenarios.start_checks import check_start, identified_knee_theta
from adaptleg.simulation.actuator_parameters import (
    ActuatorDescription,
    load_actuator_description,
    reflected_mass,
    screw_force_per_amp,
)
from adaptleg.simulation.hybrid_loop import HybridControllers, HybridLoopSetup, HybridStates
from adaptleg.simulation.hybrid_plant import HybridPlant, actuator_forces_and_torques
from adaptleg.simulation.linear_actuator import Drives, stretch_holding
from adaptleg.simulation.pushes import push_table
from adaptleg.simulation.sensors import counts_from_force
from adaptleg.simulation.timing import Timing, make_timing, steps_per_rate
from adaptleg.simulation.trajectory import SineTrajectory, desired_at, trajectory_from_config


class HybridSetup(NamedTuple):
    """Everything a run of Fig. 5.9's loops starts from (SI units; forces of the PI in counts)."""

    plant: HybridPlant
    x0: np.ndarray  # (15,): q1, q2, q̇1, q̇2, roll, roll rate, nut offsets and rates, currents
    controllers: HybridControllers  # the knee's gains prepared for its period
    force_state: ForcePIState  # its integral holds the knee current of the equilibrium
    ankle_state: AnklePIDState  # its pitch integral holds the ankle currents
    states: HybridStates  # every loop's initial state, by name
    knee_force_n: float  # the knee actuator's force holding the leg at q(0)
    trajectory: SineTrajectory  # the knee's desired angle
    timing: Timing
    knee_steps: int  # plant steps per knee-controller period
    actuator: ActuatorDescription
    leg: SagittalLeg

    @property
    def loop(self) -> HybridLoopSetup:
        """What the fused and the composed loops run."""
        return HybridLoopSetup(self.plant, self.x0, self.controllers, self.states,
                               self.trajectory, self.knee_steps)  # fmt: skip

    @property
    def knee_theta_true(self) -> np.ndarray:
        """θ* of (5.19)–(5.21) of the simulated leg's thigh with its payload (as printed, drawn
        by the ``plant.*`` keys): what the knee law's θ estimates."""
        p = self.leg.parameters
        return knee_theta_star(knee_model_of_thigh(p.thigh), p.gravity_m_per_s2)

    @property
    def knee_period_s(self) -> float:
        """The knee controller's period [s]."""
        return self.timing.plant_dt_s * self.knee_steps

    def desired(self, t: float) -> tuple[float, float, float]:
        """The knee's q_d, q̇_d, q̈_d at t [rad, rad/s, rad/s²]."""
        return desired_at(self.trajectory, 0, t)

    def knee_load_n(self, x: np.ndarray) -> float:
        """The knee load cell's force in state x [N]."""
        return float(actuator_forces_and_torques(x, self.plant)[0])

    def knee_load_counts(self, x: np.ndarray) -> float:
        """The knee load cell's reading in state x without noise or rounding [counts]."""
        return self.counts(self.knee_load_n(x))

    def counts(self, force_n: float) -> float:
        """The load-cell calibration: the count a force reads [counts] (the PI's unit)."""
        return float(counts_from_force(force_n, self.controllers.load_cell))

    def drives(self) -> Drives:
        """The knee's drive and the ankle's two for a loop of one's own, sampled at the force
        loop's period: ``drives.currents((knee PI command, mixed[1], mixed[0]))`` is the
        plant's actuation (knee, ankle 1, ankle 2) [A] — each drive's sign and limit applied;
        the thesis's actuator 1 is the second of the (5.37) mixing's currents."""
        motors = self.plant.knee_motor, self.plant.ankle_motor, self.plant.ankle_motor
        return Drives(motors, self.timing.controller_period_s)


def hybrid_setup_from_config(config: dict) -> HybridSetup:
    """The setup of a resolved 5.4 configuration; ``ConfigurationError`` for a payload outside
    0–80 lb or a knee rate whose period is not a whole number of force-loop periods."""
    if not 0.0 <= config["payload_lb"] <= 80.0:
        raise ConfigurationError(f"payload_lb = {config['payload_lb']}: allowed 0 to 80 lb")
    drawn = load_leg_description(config["leg_file"] or None)
    check_start("initial.q2_deg", None, math.radians(config["initial.q2_deg"]), drawn.joint_range)
    leg = SagittalLeg(plant_description(config, drawn), config["payload_lb"] * KG_PER_LB)
    q0 = np.array([0.0, math.radians(config["initial.q2_deg"])])
    actuator, plant = _plant(config, leg, q0)
    knee_force, ankle_force, x0 = _equilibrium(plant, q0)
    timing = make_timing(config["duration_s"], config["plant_rate_hz"],
                         config["force_rate_hz"], config["force_rate_hz"])  # fmt: skip
    knee_steps = timing.controller_steps * _force_periods_per_knee_period(config)
    theta0 = _knee_theta0(config, SagittalLeg(drawn, config["payload_lb"] * KG_PER_LB))
    controllers, knee_state = _controllers(config, leg, actuator, q0[1], theta0)
    knee_gains = gains_for_period(controllers.knee, timing.plant_dt_s * knee_steps)
    controllers = controllers._replace(knee=knee_gains)
    pi_state = force_pi_initial_state()._replace(
        integral=knee_force / plant.force_per_amp / plant.knee_motor.command_sign
        / controllers.force.ki
    )  # fmt: skip
    ankle_state = _ankle_holding_state(controllers.ankle, ankle_force / plant.force_per_amp)
    step = 2 * math.pi / 2**actuator.encoder_bits
    states = HybridStates(
        knee=knee_state,
        force=pi_state,
        ankle=ankle_state,
        ankle_rate=aivsde_initial_state(q0[0] / step, config["aivsde.k_r0"]),
        knee_rate=aivsde_initial_state(q0[1] / step, config["aivsde.k_r0"]),
        force_filter=filter_initial_state(),
    )
    return HybridSetup(plant, x0, controllers, pi_state, ankle_state, states, float(knee_force),
                       trajectory_from_config(config), timing, knee_steps, actuator,
                       leg)  # fmt: skip


# Where a trial's adaptation starts (the thesis gives no θ(0) for its experiments: a protocol of
# ours, docs/design.md D23): the configuration's ``initial.theta`` (by default θ* of the CAD thigh
# with 20 lb, for every payload), or θ* of the CAD thigh with the trial's own payload.
THETA0_PROTOCOLS = ("cad", "payload")


def _knee_theta0(config: dict, nominal: SagittalLeg):
    """θ(0) of the knee law: ``knee.theta0_file``'s where one is given, else by ``knee.theta0``
    (``THETA0_PROTOCOLS``); ``nominal``: the CAD leg with the run's payload (what the controller
    knows of it)."""
    protocol = config["knee.theta0"]
    if protocol not in THETA0_PROTOCOLS:
        raise ConfigurationError(f"knee.theta0 = {protocol!r} (allowed: "
                                 f"{', '.join(THETA0_PROTOCOLS)})")  # fmt: skip
    identified = identified_knee_theta(config)
    if identified is not None:
        if protocol != "cad":
            raise ConfigurationError(f"knee.theta0_file with knee.theta0 = {protocol!r}: both "
                                     "say where θ starts (allowed: the file with knee.theta0 "
                                     "= \"cad\", or no file)")  # fmt: skip
        return identified
    if protocol == "cad":
        return config["initial.theta"]
    p = nominal.parameters
    return knee_theta_star(knee_model_of_thigh(p.thigh), p.gravity_m_per_s2)


def _force_periods_per_knee_period(config: dict) -> int:
    return steps_per_rate("knee_rate_hz", config["knee_rate_hz"], config["force_rate_hz"],
                          "the force-loop rate force_rate_hz =")  # fmt: skip


def _theta_bound(theta_max: float) -> float:
    """The knee law's θ_max from ``knee.theta_max`` (0: no bound, as the thesis ran it)."""
    if theta_max < 0.0:
        raise ConfigurationError(f"knee.theta_max = {theta_max:g}: must be > 0 (a bound on ‖θ‖) "
                                 "or 0 (no bound)")  # fmt: skip
    return theta_max if theta_max > 0.0 else math.inf


def _controllers(config: dict, leg: SagittalLeg, actuator, q2_0: float, theta0):
    """The gains of every loop and the sensor models, and the knee law's initial state (the
    knee's gains and state are those of the configuration's ``controller``)."""
    p = leg.parameters
    reading = config["knee.theta3_reading"]
    if reading not in THETA3_READINGS:
        raise ConfigurationError(f"knee.theta3_reading = {reading!r} (allowed: "
                                 f"{', '.join(THETA3_READINGS)})")  # fmt: skip
    gains = knee_gains_from_degree_units(
        config["knee.stiffness_n_m_per_deg"], config["knee.damping_n_m_s_per_deg"],
        config["knee.adaptation_gain_per_deg"], reading,
    )  # fmt: skip
    slope = fit_squat_line(p.shin.length_m, p.thigh.length_m).slope
    chain = actuator.load_cell
    thesis_knee = make_knee_adaptive_params(
        p.knee_actuator, stiffness=gains.stiffness, damping=gains.damping,
        adaptation_gain=gains.adaptation_gain,
        omega_n_rad_per_s=config["knee.omega_n_rad_per_s"], zeta=config["knee.zeta"],
        lambda_p_per_s=config["knee.lambda_p_per_s"], gravity_m_per_s2=p.gravity_m_per_s2,
        theta_max=_theta_bound(config["knee.theta_max"]),
    )  # fmt: skip
    knee = knee_controller_setup(config["controller"], thesis_knee, theta0, q2_0,
                                 knee_model_of_thigh(p.thigh), p.gravity_m_per_s2)
    controllers = HybridControllers(
        knee=knee.gains,
        force=make_force_pi_params(
            config["force.kp"], config["force.ki"], kp_slope=config["force.kp_slope"],
            kp_max=config["force.kp_max"],
            # the drive's own limit, so the integral stops at it (anti-windup, on the board too)
            output_limits=(-actuator.motor.peak_current_a, actuator.motor.peak_current_a),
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
    return controllers, knee.state


# The lab effects the hybrid leg has a place for (all but the inverted leg's clamp).
HYBRID_EFFECTS = ("load_cell_noise", "mains_pickup", "pwm_pickup", "drive_bandwidth",
                  "drive_foldback", "pwm_resolution", "screw_friction", "mount_damping",
                  "knee_backlash", "knee_friction")  # fmt: skip


def _plant(config: dict, leg: SagittalLeg, q0: np.ndarray):
    realism = realism_from_config(config, HYBRID_EFFECTS)
    actuator = realism.actuator(load_actuator_description(config["actuator_file"] or None))
    actuator = dataclasses.replace(actuator, load_cell=conditioned_chain(config,
                                                                         actuator.load_cell))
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
            config["pushes.starts_s"], config["pushes.directions"], config["duration_s"],
        ),
        knee_play_m=realism.knee_play_m,
        knee_friction_n_m=realism.knee_friction[0],
        knee_friction_velocity_rad_per_s=realism.knee_friction[1],
    )  # fmt: skip


def _equilibrium(plant: HybridPlant, q0: np.ndarray):
    """Actuator forces holding the leg still at q0 (G = B·u) and the nut offsets that carry them."""
    g = gravity_vector(q0, plant.leg)
    knee_force = g[1] / moment_arm(q0[1], plant.leg.knee_actuator)
    ankle_force = g[0] / (2.0 * moment_arm(q0[0], plant.leg.ankle_actuator))
    screw = plant.transmission
    x0 = np.zeros(15)
    x0[0:2] = q0
    x0[6] = stretch_holding(knee_force, screw, plant.knee_play_m)  # the knee's play taken up
    x0[8] = x0[10] = stretch_holding(ankle_force, screw)
    # the currents that hold them (a drive with a current-loop lag starts at its command)
    x0[12] = knee_force / plant.force_per_amp
    x0[13] = x0[14] = ankle_force / plant.force_per_amp
    return knee_force, ankle_force, x0


def _ankle_holding_state(params, ankle_current: float):
    """Ankle PID state whose pitch integral holds both actuators at ``ankle_current``."""
    state = ankle_pid_initial_state()
    # (5.37): i = −(u_p ± u_r), so holding i needs u_p = −i, carried by k_I·∫e.
    state.integral[0] = -ankle_current / params.ki[0]
    return state
