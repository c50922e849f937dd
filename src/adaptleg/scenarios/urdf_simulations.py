"""Scenarios of legs from a URDF (the ``urdf`` extra): the thesis's adaptive impedance law
(3.65), (3.67) with the generated regressor, on the 6-joint THOR-like leg standing on its fixed
foot, and on THOR's sagittal leg written as a URDF (to set beside ``sagittal-tracking``).

Chosen here (docs/design.md D19), the thesis having no n-joint leg:
* the controller knows the leg as drawn (the URDF), with no rotor inertia and no friction; the
  plant is that leg with each body's parameters scaled by 1 ± ``plant.variation_percent`` (a
  printing's density, drawn with ``plant.seed``), the payload as a point mass, and the
  ``plant.*`` rotor inertias and friction;
* ``parameters = "base"`` adapts the base parameters (pivoted QR), ``"full"`` all 10 per body
  and 3 per joint; ``controller`` is ``adaptive`` (θ(0) = fraction·θ*_CAD, adapting),
  ``fixed`` (the same θ(0), Γ = 0: what the adaptation buys) or ``ideal`` (θ*_CAD, Γ = 0),
  or one of the laws the thesis compares itself with: ``dcal`` (``joint_space_dcal``),
  ``reduced`` and ``reduced-no-gravity`` (``joint_space_reduced``: their parameters are the
  reduced model's own base parameters, or the columns it keeps), and ``structure-only``
  (``joint_space_structure_only``: M, C, g as constants, φ(0) the drawn leg's at q(0));
* Γ_j = γ / E‖Y_j‖² with E over 200 random states of the leg (``gains.adaptation_gain`` = γ):
  each parameter then adapts on a comparable time scale whatever its unit (kg, kg·m, kg·m²),
  where one Γ for all would leave the inertias' columns, 100× smaller than the masses', still;
* the squat: the knee −25°·(1 − cos(2π·t/10)) of the hardware squats (5.4), the ankle pitch
  −0.4892·q_knee (5.47), the hip pitch −(q_ankle + q_knee) (the pelvis upright), 20 lb on the
  pelvis.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from adaptleg.analysis.divergence import divergence_metrics
from adaptleg.analysis.tracking_metrics import joint_tracking_metrics
from adaptleg.control.joint_space_adaptive import (
    EXTRA_COLUMNS_PER_JOINT,
    joint_space_initial_state,
    make_joint_space_adaptive_params,
)
from adaptleg.control.joint_space_dcal import (
    joint_space_dcal_initial_state,
    make_joint_space_dcal_params,
)
from adaptleg.control.joint_space_reduced import (
    joint_space_reduced_initial_state,
    make_joint_space_reduced_params,
    reduced_regressor,
)
from adaptleg.control.joint_space_structure_only import (
    joint_space_structure_initial_state,
    make_joint_space_structure_params,
    structure_gain_scale,
    structure_size,
    structure_vector,
)
from adaptleg.control.strut_allocation import actuator_names, make_actuation_map
from adaptleg.errors import ConfigurationError
from adaptleg.models.base_parameters import base_parameters, stacked_regressor
from adaptleg.models.inertial_edits import printing_variation, with_point_mass
from adaptleg.models.payload import KG_PER_LB
from adaptleg.models.slotine_li_regressor import extra_columns
from adaptleg.models.urdf_leg import shipped_leg
from adaptleg.registry import Registry
from adaptleg.scenarios.engines import PHYSICS_DEFAULTS, engine_from_config, physics_from_config
from adaptleg.scenarios.foot import FOOT_DEFAULTS, foot_from_config, foot_metrics
from adaptleg.scenarios.rates import RATE_DEFAULTS, timing_from_config
from adaptleg.scenarios.registry import Scenario, register
from adaptleg.simulation.composed_loops import simulate_urdf_composed
from adaptleg.simulation.run import Metric, Run
from adaptleg.simulation.trajectory_file import configured_trajectory
from adaptleg.simulation.urdf_leg_plant import make_urdf_leg_plant
from adaptleg.simulation.urdf_loop import UrdfLoopLeg, UrdfLoopSetup, simulate_urdf


class UrdfController(NamedTuple):
    """What ``controller = NAME`` runs on a URDF leg: the law (``"thesis"``: the URDF law of
    (3.65), (3.67); ``"dcal"``: ``joint_space_dcal``; ``"reduced"``, ``"reduced-no-gravity"``:
    ``joint_space_reduced``; ``"structure-only"``: ``joint_space_structure_only``), whether it
    adapts, and θ(0) as a fraction of θ*_CAD (None: the
    configured ``initial.theta_fraction``)."""

    law: str
    adapts: bool
    fraction: float | None


URDF_CONTROLLERS: Registry[UrdfController] = Registry("URDF leg controller")
URDF_CONTROLLERS.register("adaptive")(UrdfController("thesis", True, None))
# the same θ(0), Γ = 0: what adaptation buys
URDF_CONTROLLERS.register("fixed")(UrdfController("thesis", False, None))
URDF_CONTROLLERS.register("ideal")(UrdfController("thesis", False, 1.0))  # θ*_CAD, Γ = 0
URDF_CONTROLLERS.register("dcal")(UrdfController("dcal", True, None))
URDF_CONTROLLERS.register("reduced")(UrdfController("reduced", True, None))
URDF_CONTROLLERS.register("reduced-no-gravity")(
    UrdfController("reduced-no-gravity", True, None))
URDF_CONTROLLERS.register("structure-only")(UrdfController("structure-only", True, None))
PARAMETER_SETS = ("base", "full")
# Which of each joint's extra columns (rotor inertia, viscous, Coulomb) the law may adapt.
FRICTION_COLUMNS = {"none": (), "viscous": (0, 1), "coulomb": (0, 1, 2)}
NORMALIZING_STATES = 200
SQUAT_ANKLE_PER_KNEE = -0.4892  # (5.47)
SQUAT_DEPTH_DEG = 25.0  # q_knee = −25°·(1 − cos(2π·t/10)), 5.4
SQUAT_OMEGA = 2.0 * math.pi / 10.0

PER_JOINT_KEYS = ("initial.q_deg", "gains.stiffness", "gains.damping", "gains.lambda_p_per_s",
                  "gains.omega_n_rad_per_s", "gains.zeta", "trajectory.amplitude_deg",
                  "trajectory.omega_rad_per_s", "trajectory.phase_rad", "trajectory.offset_deg",
                  "plant.rotor_inertia_kg_m2", "plant.viscous_n_m_s_per_rad",
                  "plant.coulomb_n_m")  # fmt: skip


def _six(*values) -> list[float]:
    return [float(v) for v in values]


SIX_JOINTS = {  # thor_6dof.urdf: ankle roll, ankle pitch, knee, hip pitch, hip roll, hip yaw
    **RATE_DEFAULTS,
    **PHYSICS_DEFAULTS,
    **FOOT_DEFAULTS,  # the root link (the foot) bolted down, or (MuJoCo) standing on the ground
    "ideal": False,  # the 1 kHz controller over the 10 kHz plant
    "urdf_file": "",  # empty: the shipped thor_6dof.urdf
    "actuators_file": "",  # empty: the URDF's "<stem>_actuators.toml" if shipped; "none": none
    "joints": [],  # empty: every movable joint
    "controller": "adaptive",
    "parameters": "base",
    "law.friction_columns": "none",  # or "viscous" (rotor inertia, viscous) or "coulomb" (+ it)
    "initial.theta_fraction": 0.5,
    # A file of ``adaptleg identify`` to start θ from instead of theta_fraction·θ*_CAD (its
    # joints the run's; empty: the fraction):
    "law.theta0_file": "",
    "initial.q_deg": _six(-2, -4, -31, 2, 2, -3),  # 2-6° off the reference's start
    "gains.stiffness": _six(300, 300, 150, 100, 100, 20),
    "gains.damping": _six(30, 30, 15, 10, 10, 2),
    "gains.lambda_p_per_s": _six(1, 1, 1, 1, 1, 1),
    "gains.omega_n_rad_per_s": _six(3, 3, 3, 3, 3, 3),
    "gains.zeta": _six(1, 1, 1, 1, 1, 1),
    "gains.adaptation_gain": 1000.0,
    "gains.theta_max": 500.0,
    "gains.theta_epsilon": 0.1,
    "payload_kg": 0.0,
    "payload.link": "pelvis",
    "payload.point_mm": [0.0, 50.0, 0.0],
    "plant.variation_percent": 0.0,
    "plant.seed": 0,
    "plant.rotor_inertia_kg_m2": _six(0, 0, 0, 0, 0, 0),
    "plant.viscous_n_m_s_per_rad": _six(0, 0, 0, 0, 0, 0),
    "plant.coulomb_n_m": _six(0, 0, 0, 0, 0, 0),
    "trajectory.amplitude_deg": _six(5, -20, 20, -10, 8, 15),
    "trajectory.omega_rad_per_s": _six(1, 1, 1, 1, 1.3, 0.7),
    "trajectory.phase_rad": _six(0, 0, 0, 0, 0, 0),
    "trajectory.offset_deg": _six(0, 0, -25, 0, 0, 0),  # the knee bent: -45° to -5°
    # A trajectory file of ``adaptleg excite`` instead of the sines above (empty: the sines):
    # its joints must be the run's.
    "trajectory.file": "",
}
_KNEE_PEAK = SQUAT_DEPTH_DEG  # the cosine's amplitude; offsets make each joint start at 0
SQUAT = {
    **SIX_JOINTS,
    "payload_kg": 20.0 * KG_PER_LB,
    "initial.q_deg": _six(0, 0, 0, 0, 0, 0),
    "trajectory.offset_deg": _six(0, SQUAT_ANKLE_PER_KNEE * -_KNEE_PEAK, -_KNEE_PEAK,
                                  (1 + SQUAT_ANKLE_PER_KNEE) * _KNEE_PEAK, 0, 0),
    "trajectory.amplitude_deg": _six(0, SQUAT_ANKLE_PER_KNEE * _KNEE_PEAK, _KNEE_PEAK,
                                     -(1 + SQUAT_ANKLE_PER_KNEE) * _KNEE_PEAK, 0, 0),
    "trajectory.omega_rad_per_s": _six(*[SQUAT_OMEGA] * 6),
    "trajectory.phase_rad": _six(*[math.pi / 2] * 6),
}
SAGITTAL = {  # sagittal-tracking's values (3.4), on thor_sagittal.urdf
    **SIX_JOINTS,
    "ideal": True,
    "urdf_file": "",  # empty here: the shipped thor_sagittal.urdf
    "payload.link": "thigh",
    "payload.point_mm": [0.0, 418.0, 0.0],  # the hip, as payload.thigh_with_hip_payload
    "initial.q_deg": [-4.0, -6.0],
    "gains.stiffness": [150.0, 50.0],
    "gains.damping": [15.0, 5.0],
    "gains.lambda_p_per_s": [1.0, 1.0],
    "gains.omega_n_rad_per_s": [3.0, 3.0],
    "gains.zeta": [1.0, 1.0],
    "plant.rotor_inertia_kg_m2": [0.0, 0.0],
    "plant.viscous_n_m_s_per_rad": [0.0, 0.0],
    "plant.coulomb_n_m": [0.0, 0.0],
    "trajectory.amplitude_deg": [-20.0, 30.0],
    "trajectory.omega_rad_per_s": [1.0, 1.0],
    "trajectory.phase_rad": [0.0, 0.0],
    "trajectory.offset_deg": [0.0, 0.0],
}
TRACKING_SUCCESS_DEG = 1.0  # sagittal-tracking's ±1° (Fig. 3.7), at every joint


# Each scenario's leg where its urdf_file is empty (a shipped URDF, its sidecar beside it).
DEFAULT_LEGS = {"urdf-tracking": "thor_6dof.urdf", "urdf-squat": "thor_6dof.urdf",
                "urdf-sagittal-tracking": "thor_sagittal.urdf"}  # fmt: skip


def run_leg_files(config: dict, scenario: str) -> tuple[Path, Path | None]:
    """The URDF and the strut sidecar (or None) a run of ``scenario`` with ``config`` used."""
    if not config["urdf_file"] and scenario not in DEFAULT_LEGS:
        raise ConfigurationError(f"urdf_file is empty and {scenario!r} has no leg of its own "
                                 f"(allowed: {', '.join(DEFAULT_LEGS)})")  # fmt: skip
    return _leg_files(config, DEFAULT_LEGS.get(scenario, ""))


def _leg_files(config: dict, default: str) -> tuple[Path, Path | None]:
    urdf = Path(config["urdf_file"]) if config["urdf_file"] else shipped_leg(default)
    return urdf, struts_file(urdf, config["actuators_file"])


def struts_file(urdf: Path, actuators: str) -> Path | None:
    """The struts' sidecar of a leg: ``actuators`` if given, none for ``"none"``, else the
    URDF's ``<stem>_actuators.toml`` beside it if there is one."""
    if actuators == "none":
        return None
    if actuators:
        return Path(actuators)
    sidecar = urdf.with_name(f"{urdf.stem}_actuators.toml")
    return sidecar if sidecar.exists() else None


def plant_parameters(config: dict, leg) -> tuple[np.ndarray, list[np.ndarray]]:
    """(π, [rotor inertias, viscous, Coulomb]) of the leg a run with ``config`` simulates: the
    drawn leg's bodies varied by ``plant.variation_percent``, the payload added, the
    ``plant.*`` friction."""
    varied = printing_variation(leg.inertial_parameters(),
                                config["plant.variation_percent"] / 100.0, config["plant.seed"])
    true = with_point_mass(leg, varied, config["payload.link"], config["payload_kg"],
                           np.asarray(config["payload.point_mm"]) / 1e3)  # fmt: skip
    friction = [np.asarray(config[f"plant.{k}"], dtype=float)
                for k in ("rotor_inertia_kg_m2", "viscous_n_m_s_per_rad", "coulomb_n_m")]
    return true, friction


def extended_parameters(inertial: np.ndarray, rotor, viscous, coulomb) -> np.ndarray:
    """π followed by each joint's (rotor inertia, viscous, Coulomb): the extended columns'."""
    return np.concatenate([inertial, np.column_stack([rotor, viscous, coulomb]).ravel()])


def _check_per_joint(config: dict, joints: tuple[str, ...]) -> None:
    for key in PER_JOINT_KEYS:
        if len(config[key]) != len(joints):
            raise ConfigurationError(f"{key}: expected {len(joints)} values, one per joint "
                                     f"({', '.join(joints)}), got {len(config[key])}")


def _stacked(leg, generated, law: str, rng: np.random.Generator) -> np.ndarray:
    """The extended regressor of ``law``'s model at a random state: the full model's, or the
    reduced one's (``joint_space_reduced``)."""
    q = leg.random_state(rng)
    dq, dqr, ddqr = rng.normal(size=(3, leg.n))
    if law.startswith("reduced"):
        inertial = reduced_regressor(generated, q, ddqr, gravity=law == "reduced")
    else:
        inertial = generated.slotine_li(q, dq, dqr, ddqr)
    return np.hstack([inertial, extra_columns(dqr, ddqr)])


class UrdfSetup:
    """What a URDF run is made of, from its configuration (checked on the way)."""

    def __init__(self, config: dict, default_leg: str) -> None:
        from adaptleg.models.leg_codegen import GeneratedLeg
        from adaptleg.models.strut_actuators import StrutKinematics, load_struts
        from adaptleg.models.urdf_leg import UrdfLeg

        self.controller = URDF_CONTROLLERS.get(config["controller"])
        for key, allowed in (("parameters", PARAMETER_SETS),
                             ("law.friction_columns", tuple(FRICTION_COLUMNS))):
            if config[key] not in allowed:
                raise ConfigurationError(f"{key} = {config[key]!r} (allowed: "
                                         f"{', '.join(allowed)})")  # fmt: skip
        urdf, actuators = _leg_files(config, default_leg)
        self.leg = UrdfLeg.from_urdf(urdf, list(config["joints"]) or None)
        self.joints = self.leg.joint_names
        _check_per_joint(config, self.joints)
        struts = load_struts(actuators) if actuators is not None else ()
        self.struts = struts
        if struts:
            StrutKinematics(self.leg, struts)  # checks the struts' joints and links
        self.generated = GeneratedLeg(self.leg, struts)
        drawn = self.leg.inertial_parameters()
        true, friction = plant_parameters(config, self.leg)
        # Two maps: the plant's and the controller's, each with its own scratch arrays.
        plant = make_urdf_leg_plant(self.generated,
                                    make_actuation_map(self.generated, struts, self.joints),
                                    true, *friction)  # fmt: skip
        leg_plant: object = plant
        physics = physics_from_config(config)
        foot = foot_from_config(config, physics)
        if physics == "mujoco":
            leg_plant = self._on_mujoco(config, urdf, struts, true, friction, foot)
        self.loop_leg = UrdfLoopLeg(self.joints, tuple(actuator_names(struts, self.joints)),
                                    tuple(s.name for s in struts), leg_plant,
                                    make_actuation_map(self.generated, struts, self.joints))
        zeros = np.zeros(self.leg.n)
        law = self.controller.law
        stacked = stacked_regressor(lambda rng: _stacked(self.leg, self.generated, law, rng),
                                    NORMALIZING_STATES)  # fmt: skip
        self.theta_star_cad, self.theta_star_true, self.columns = self._parameter_set(
            config, stacked, extended_parameters(drawn, zeros, zeros, zeros),
            extended_parameters(true, *friction))
        identified = self._identified(config)
        self.theta_identified = None if identified is None else self._parameter_set(
            config, stacked, extended_parameters(drawn, zeros, zeros, zeros), identified)[1]
        if law == "structure-only":  # φ: the leg's M, C = 0 and g at q(0), as drawn and true
            q0 = np.radians(config["initial.q_deg"])
            self.theta_star_cad, self.theta_star_true = (
                structure_vector(*self._mass_and_gravity(q0, pi)) for pi in (drawn, true))
            if identified is not None:
                self.theta_identified = structure_vector(
                    *self._mass_and_gravity(q0, identified[: drawn.size]))
            self.columns = np.arange(structure_size(self.leg.n))
        # E‖Y_j‖² over the stacked states (n rows each), for Γ_j = γ / E‖Y_j‖²
        energy = np.mean(stacked.reshape(-1, self.leg.n, stacked.shape[1]) ** 2,
                         axis=(0, 1)) * self.leg.n  # fmt: skip
        self.gains, self.state = self._gains(config, energy[self.columns])

    def _identified(self, config) -> np.ndarray | None:
        """The full parameters of ``law.theta0_file`` (None when it is empty)."""
        if not config["law.theta0_file"]:
            return None
        if self.controller.fraction is not None:
            raise ConfigurationError(f"law.theta0_file with controller = "
                                     f"{config['controller']!r}, which starts from θ*_CAD "
                                     "(allowed: a controller that starts from "
                                     "initial.theta_fraction, e.g. fixed or adaptive)")  # fmt: skip
        from adaptleg.models.identified_file import read_full_parameters

        return read_full_parameters(config["law.theta0_file"], self.joints)

    def _on_mujoco(self, config, urdf, struts, true: np.ndarray, friction, foot) -> object:
        """The leg on MuJoCo's physics (kept alive by this setup): the same π, rotor inertias
        and friction, its root fixed or its ``foot`` standing on the ground."""
        from adaptleg.simulation.mujoco_plant import urdf_mujoco_leg

        driven = {j for strut in struts for j in strut.joints}
        rotary = [j for j in self.joints if j not in driven]
        self.mujoco_leg = urdf_mujoco_leg(urdf, struts, self.joints, rotary, true, friction,
                                          np.radians(config["initial.q_deg"]),
                                          timing_from_config(config).plant_dt_s, foot)  # fmt: skip
        return self.mujoco_leg.plant

    def _parameter_set(self, config, stacked: np.ndarray, cad: np.ndarray, true: np.ndarray):
        """(θ*_CAD, θ*_true, columns) of the configured set."""
        inertial = self.generated.columns
        kinds = FRICTION_COLUMNS[config["law.friction_columns"]]
        allowed = np.array([c for c in range(cad.size)
                            if c < inertial or (c - inertial) % EXTRA_COLUMNS_PER_JOINT in kinds])
        if config["parameters"] == "full":
            if self.controller.law.startswith("reduced"):  # the columns the model keeps
                allowed = allowed[np.any(stacked[:, allowed] != 0.0, axis=0)]
            return cad[allowed], true[allowed], allowed
        base = base_parameters(stacked[:, allowed])
        # (a plant's friction outside the allowed columns is left out of θ*_true)
        cad_b, true_b = base.of(cad[allowed]), base.of(true[allowed])
        return cad_b, true_b, allowed[base.independent]

    def _mass_and_gravity(self, q0: np.ndarray, pi: np.ndarray):
        """(M(q0), C = 0, g(q0)) of the leg with inertial parameters π."""
        mass, gravity = self.generated.dynamics(q0, np.zeros(self.leg.n), pi)
        return mass, np.zeros_like(mass), gravity

    def _structure_gains(self, config, theta0: np.ndarray):
        """The structure-only law's gains: Γ_j = γ / E‖Y_j‖² as the URDF law's."""
        adaptive = self.controller.adapts
        n = self.leg.n
        gamma = config["gains.adaptation_gain"] / structure_gain_scale(n) if adaptive else (
            np.zeros(structure_size(n)))
        gains = make_joint_space_structure_params(
            n, config["gains.stiffness"], config["gains.damping"], gamma,
            config["gains.omega_n_rad_per_s"], config["gains.zeta"],
            config["gains.lambda_p_per_s"],
            config["gains.theta_max"] if adaptive else math.inf, config["gains.theta_epsilon"])
        q0 = np.radians(config["initial.q_deg"])
        return gains, joint_space_structure_initial_state(gains, q0, theta0)

    def _gains(self, config, energy: np.ndarray):
        law, adaptive, fraction = self.controller
        fraction = config["initial.theta_fraction"] if fraction is None else fraction
        theta0 = fraction * self.theta_star_cad
        if self.theta_identified is not None:
            theta0 = self.theta_identified
        if law == "structure-only":
            return self._structure_gains(config, theta0)
        gamma = config["gains.adaptation_gain"] / np.maximum(energy, 1e-12) if adaptive else (
            np.zeros(self.columns.size))
        gains = make_joint_space_adaptive_params(
            self.generated, self.columns, config["gains.stiffness"], config["gains.damping"],
            gamma, config["gains.omega_n_rad_per_s"], config["gains.zeta"],
            config["gains.lambda_p_per_s"],
            config["gains.theta_max"] if adaptive else math.inf, config["gains.theta_epsilon"],
        )  # fmt: skip
        q0 = np.radians(config["initial.q_deg"])
        if law == "dcal":
            gains = make_joint_space_dcal_params(gains)
            return gains, joint_space_dcal_initial_state(gains, q0, theta0)
        if law.startswith("reduced"):
            gains = make_joint_space_reduced_params(gains, gravity=law == "reduced")
            return gains, joint_space_reduced_initial_state(gains, q0, theta0)
        return gains, joint_space_initial_state(gains, q0, theta0)


def _metrics(run: Run, setup: UrdfSetup) -> dict:
    metrics: dict = {}
    for joint in setup.joints:
        metrics |= joint_tracking_metrics(run, joint)
    worst = max(metrics[f"{j}.max_abs_position_error"].value for j in setup.joints)
    metrics["tracking.max_abs_position_error"] = Metric(worst, "deg", "within ±1° at every "
                                                        "joint (as Fig. 3.7)")  # fmt: skip
    torques = np.column_stack([run.signal(f"torque_{j}_n_m") for j in setup.joints])
    metrics["max_abs_torque"] = Metric(float(np.max(np.abs(torques))), "N·m")
    theta = np.array([run.signal(name)[-1] for name in run.layout.theta])
    star = setup.theta_star_true
    metrics["theta.distance_to_true"] = Metric(
        float(np.linalg.norm(theta - star) / np.linalg.norm(star)), "")
    metrics["theta.count"] = Metric(int(theta.size), "")
    outside_stroke = False
    for strut in setup.struts:
        force = run.signal(f"force_{strut.name}_n")
        metrics[f"strut.{strut.name}.max_abs_force"] = Metric(float(np.max(np.abs(force))), "N")
        length = run.signal(f"length_{strut.name}_m")
        low, high = strut.stroke_m
        outside_stroke |= bool(np.any((length < low) | (length > high)))
    if setup.struts:
        metrics["struts.left_stroke"] = Metric(outside_stroke, "")
    model = setup.leg.model
    q = np.column_stack([run.signal(f"q_{j}_rad") for j in setup.joints])
    outside = (q < model.lowerPositionLimit) | (q > model.upperPositionLimit)
    metrics["leg.left_joint_range"] = Metric(bool(np.any(outside)), "")
    metrics |= divergence_metrics(run)
    return metrics


def _runner(name: str):
    def run(config: dict) -> Run:
        setup = UrdfSetup(config, DEFAULT_LEGS[name])
        trajectory = configured_trajectory(config, setup.joints)
        loop = UrdfLoopSetup(setup.loop_leg, setup.gains, setup.state,
                             np.radians(config["initial.q_deg"]), trajectory)
        simulate = engine_from_config(name, config, simulate_urdf, simulate_urdf_composed)
        result = simulate(loop, timing_from_config(config))
        result.metrics.update(_metrics(result, setup))
        if config["foot.mode"] == "ground":
            result.metrics.update(foot_metrics(setup.mujoco_leg))
        return result

    return run


SUCCESS = (("tracking.max_abs_position_error", TRACKING_SUCCESS_DEG),)
NEEDS = ("pinocchio", "casadi")  # the urdf extra
register(Scenario(
    "urdf-tracking", "6-joint THOR-like leg from its URDF, sinusoids at every joint, adaptive "
    "impedance control with the generated regressor", "3.65, 3.67 generalized (chapter 6)",
    SIX_JOINTS, _runner("urdf-tracking"), SUCCESS, URDF_CONTROLLERS,
    needs=NEEDS,
))  # fmt: skip
register(Scenario(
    "urdf-squat", "6-joint leg on its fixed foot squatting 25° (knee) with 20 lb on the pelvis",
    "5.4's squat, 3.65, 3.67 generalized", SQUAT, _runner("urdf-squat"),
    SUCCESS, URDF_CONTROLLERS, needs=NEEDS,
))  # fmt: skip
register(Scenario(
    "urdf-sagittal-tracking", "sagittal-tracking on THOR's 2-DOF leg read from its URDF "
    "(generated regressor, base parameters)", "3.4, Figs 3.6-3.9", SAGITTAL,
    _runner("urdf-sagittal-tracking"), SUCCESS, URDF_CONTROLLERS,
    needs=NEEDS,
))  # fmt: skip
