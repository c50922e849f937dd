"""The force-control experiments of chapter 4 (section 4.4), on the simulated stand and leg.

The controllers get the thesis's gains in the thesis's units — filtered ADC counts in, drive
current out — through the sensor and actuator models of ``thor_actuator.toml``, so the gains
apply unchanged. The force loop runs at 1 kHz; the plant (RK4) at 10 kHz.

Sign (docs/design.md E7): the PI (4.1)–(4.2) and the MRAC of 4.4.1 are run with the actuator
file's ``command_sign = −1`` (a positive output lowers the count; MRAC's sign(b) = −1 follows);
ADP-PI's law is written u = −K*ᵀξ − … (4.26), the opposite convention, so it gets +1.
a_m = −5 for MRAC (erratum 9).

Chosen here (the thesis does not state them):
* the stand's preload: 271 N, the 2240 counts of Fig. 4.6 (192 counts above zero force);
* trajectories: centred on the preload on the stand, on zero force on the inverted leg; cosines
  start at their peak (t = 0);
* the inverted leg: 5 kg at the hip (the steel rod and fittings), knee damping 1 N·m·s/rad, start
  at the hanging equilibrium with zero force; the ramp falls to −100 N in 3 s from t = 1 s,
  holds 1 s and returns in 3 s;
* MRAC runs 15 s, ADP-PI 10 s, PI 3–10 s; metrics from t = 0.5 s (the step: from t = 0).
Two-trajectory experiments are one scenario with a switch: ``trajectory=slow|fast`` (stand MRAC,
ADP-PI), ``trajectory=ramp|cosine`` (inverted PI), ``experiment=1|2`` (inverted ADP-PI).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from adaptleg.analysis.force_metrics import (
    adaptive_gain_bound_metrics,
    force_metrics,
    knee_angle_range,
)
from adaptleg.control.force_laws import FORCE_CONTROLLERS
from adaptleg.errors import ConfigurationError
from adaptleg.estimation.filters import make_low_pass_params
from adaptleg.models.actuator_geometry import actuator_length
from adaptleg.models.knee_model import knee_model_of_thigh
from adaptleg.models.parameter_file import load_leg_description
from adaptleg.models.payload import thigh_with_hip_payload
from adaptleg.scenarios.conditioning_options import CONDITIONING_DEFAULTS, conditioned_chain
from adaptleg.scenarios.engines import ENGINE_DEFAULTS, engine_from_config
from adaptleg.scenarios.lab_realism import REALISM_DEFAULTS, realism_from_config
from adaptleg.scenarios.registry import Scenario, register
from adaptleg.simulation.actuator_parameters import (
    load_actuator_description,
    reflected_mass,
    screw_force_per_amp,
)
from adaptleg.simulation.composed_loops import simulate_force_rig_composed
from adaptleg.simulation.force_loop import ForceLoopSetup, simulate_force_rig
from adaptleg.simulation.force_rig import ForceRig
from adaptleg.simulation.force_trajectory import force_trajectory
from adaptleg.simulation.linear_actuator import stretch_holding
from adaptleg.simulation.sensors import counts_per_newton
from adaptleg.simulation.timing import make_timing

PRELOAD_N = 192.0 / (40.0 / 56.5)  # 2240 counts − 2048 at zero force, Fig. 4.6
COSINE = math.pi / 2

RIG_DEFAULTS = {
    "duration_s": 10.0,
    "plant_rate_hz": 10_000.0,
    "controller_rate_hz": 1000.0,
    "actuator_file": "",  # empty: the built-in THOR actuator
    "seed": 1,  # sensor noise
    "metrics_start_s": 0.5,
    **ENGINE_DEFAULTS,  # or engine = "composed" (scenarios.engines): the same run, composed
    **REALISM_DEFAULTS,  # or realism = "lab" (scenarios.lab_realism)
    **CONDITIONING_DEFAULTS,  # the load cell's analog filter, oversampling (conditioning_options)
}
INVERTED = {"leg_file": "", "payload_kg": 5.0, "joint_damping_n_m_s": 1.0}

PI_GAINS = {"gains.kp": 0.6, "gains.ki": 0.5, "gains.kp_slope": 0.0, "gains.kp_max": 1e9}
MRAC_GAINS = {"gains.a_m": -5.0, "gains.b_m": 5.0, "gains.gamma_x": 5e-7, "gains.gamma_r": 5e-7}
ADPPI_GAINS = {
    "gains.kp": 0.6, "gains.ki": 0.5, "gains.a": -0.01, "gains.b": 100.0,
    "gains.gamma_k": [0.001, 0.01], "gains.gamma_w": [1e-6], "gains.phi_poly": [0.012],
    "gains.phi_sine_rad_per_s": [], "gains.k_bounds": [1e9, 1e9],
}  # fmt: skip

# trajectory presets: (base times, base values, amplitude, omega, phase), forces [N]
STAND_TRAJECTORIES = {
    "step": ([1.0, 1.0], [PRELOAD_N, PRELOAD_N - 56.5], 0.0, 0.0, 0.0),
    "sine": ([0.0], [PRELOAD_N], 106.0, 10.0, 0.0),
    "mrac-slow": ([0.0], [PRELOAD_N], 41.5, 1.0, COSINE),
    "mrac-fast": ([0.0], [PRELOAD_N], 78.5, 3.0, COSINE),
    "adppi-slow": ([0.0], [PRELOAD_N], 63.5, 1.0, COSINE),
    "adppi-fast": ([0.0], [PRELOAD_N], 85.0, 13.0, COSINE),
}
LEG_TRAJECTORIES = {
    "ramp": ([1.0, 4.0, 5.0, 8.0], [0.0, -100.0, -100.0, 0.0], 0.0, 0.0, 0.0),
    "cosine": ([0.0], [0.0], 70.0, 1.0, COSINE),
    "adppi-1": ([0.0], [0.0], 56.5, 1.0, COSINE),
    "adppi-2": ([0.0], [0.0], 42.5, 1.0, COSINE),
}


# The lab effects each setup has a place for: the stand's rod end is fixed (no knee, no clamp).
STAND_EFFECTS = ("load_cell_noise", "mains_pickup", "pwm_pickup", "drive_bandwidth",
                 "drive_foldback", "pwm_resolution", "screw_friction", "mount_damping")  # fmt: skip
LEG_EFFECTS = (*STAND_EFFECTS, "knee_backlash", "knee_friction", "clamp_compliance")


def build_force_rig(config: dict, inverted: bool, command_sign: float):
    """(actuator description, ``ForceRig``, q0) of the stand or the inverted leg for ``config``,
    with its realism's effects."""
    realism = realism_from_config(config, LEG_EFFECTS if inverted else STAND_EFFECTS)
    actuator = realism.actuator(load_actuator_description(config["actuator_file"] or None))
    actuator = dataclasses.replace(actuator, load_cell=conditioned_chain(config,
                                                                         actuator.load_cell))
    motor = actuator.motor._replace(command_sign=command_sign)
    transmission = actuator.transmission
    leg = load_leg_description(config.get("leg_file") or None)
    thigh = knee_model_of_thigh(
        thigh_with_hip_payload(leg.sagittal.thigh, config.get("payload_kg", 0.0))
    )
    geometry = leg.sagittal.knee_actuator
    # The hanging thigh's equilibrium with g reversed: l_cm2x·cos q = l_cm2y·sin q.
    q0 = math.atan2(thigh.com_x_m, thigh.com_y_m) if inverted else 0.0
    rig = ForceRig(
        fixed_output=not inverted,
        motor=motor,
        transmission=transmission,
        force_per_amp=screw_force_per_amp(motor, transmission),
        mass_kg=reflected_mass(motor, transmission),
        thigh=thigh,
        gravity_m_per_s2=-leg.sagittal.gravity_m_per_s2
        if inverted
        else leg.sagittal.gravity_m_per_s2,
        geometry=geometry,
        joint_damping_n_m_s=config.get("joint_damping_n_m_s", 0.0),
        rod_length_0_m=float(actuator_length(q0, geometry)),
        knee_play_m=realism.knee_play_m,
        knee_friction_n_m=realism.knee_friction[0],
        knee_friction_velocity_rad_per_s=realism.knee_friction[1],
    )
    stiffness, damping, inertia = realism.clamp()
    rig = rig._replace(clamp_stiffness_n_m_per_rad=stiffness, clamp_damping_n_m_s_per_rad=damping,
                       clamp_inertia_kg_m2=inertia)  # fmt: skip
    return actuator, rig, q0


def _check_metrics_window(config: dict) -> None:
    """The metrics skip the first ``metrics_start_s``: the run must go on past it."""
    start, duration = config["metrics_start_s"], config["duration_s"]
    if not (math.isfinite(start) and 0.0 <= start < duration):
        raise ConfigurationError(
            f"metrics_start_s = {start!r} s with duration_s = {duration!r} s "
            f"(allowed: 0 <= metrics_start_s < duration_s)"
        )


def _run(name: str, law_name: str, inverted: bool, preset, config: dict):
    _check_metrics_window(config)
    law = FORCE_CONTROLLERS.get(law_name)
    actuator, rig, q0 = build_force_rig(config, inverted, law.command_sign)
    chain = actuator.load_cell
    timing = make_timing(
        config["duration_s"], config["plant_rate_hz"], config["controller_rate_hz"],
        config["controller_rate_hz"],
    )  # fmt: skip
    trajectory = force_trajectory(*preset)
    gains = law.gains_from_config(config)
    start_force = PRELOAD_N if not inverted else 0.0
    # Start at rest holding the initial force: the nut offset carries it, the controller's
    # integral the current that holds it (so the loop starts in equilibrium, as the thesis's did).
    x0 = np.array([stretch_holding(start_force, rig.transmission, rig.knee_play_m), 0.0, q0, 0.0,
                   0.0, 0.0, 0.0])  # fmt: skip
    holding_current = start_force / rig.force_per_amp
    count0 = counts_per_newton(chain) * start_force + chain.adc_levels / 2
    state = law.holding_state(gains, count0, holding_current / rig.motor.command_sign)
    setup = ForceLoopSetup(rig, x0, chain,
                           make_low_pass_params(chain.filter_cutoff_hz), law_name, gains, state,
                           trajectory)  # fmt: skip
    simulate = engine_from_config(name, config, simulate_force_rig, simulate_force_rig_composed)
    run = simulate(setup, timing, config["seed"])
    run.metrics.update(
        force_metrics(run, config["metrics_start_s"], actuator.motor)
    )
    if inverted:
        run.metrics.update(knee_angle_range(run, config["metrics_start_s"]))
    if law_name == "ADP-PI":
        run.metrics.update(adaptive_gain_bound_metrics(run, config["gains.k_bounds"]))
    return run


COMPARISON_TRAJECTORIES = {
    "stand": ([0.0], [PRELOAD_N], 63.5, 1.0, COSINE),  # the 127 N, 1 rad/s cosine of Fig. 4.10
    "inverted leg": ([0.0], [0.0], 56.5, 1.0, COSINE),  # the 113 N, 1 rad/s cosine of Fig. 4.17
}
COMPARISON_GAINS = {"PI": PI_GAINS, "MRAC": MRAC_GAINS, "ADP-PI": ADPPI_GAINS}


def compare_force_controllers(duration_s: float = 10.0) -> list[tuple[str, str, object]]:
    """PI, MRAC and ADP-PI with the thesis's gains on the same stand and leg trajectories.

    On the leg ADP-PI uses the gains and bounds of 4.4.2's first experiment. Returns
    (setup, controller, Run) for each pair.
    """
    start = RIG_DEFAULTS["metrics_start_s"]
    if not (math.isfinite(duration_s) and duration_s > start):
        raise ConfigurationError(
            f"duration_s = {duration_s:g} s: allowed more than {start:g} s (the metrics skip "
            f"the first {start:g} s)"
        )
    results = []
    for setup, preset in COMPARISON_TRAJECTORIES.items():
        inverted = setup != "stand"
        for label, gains in COMPARISON_GAINS.items():
            config = {**RIG_DEFAULTS, **(INVERTED if inverted else {}), **gains}
            if inverted and label == "ADP-PI":
                config.update({"gains.gamma_k": [0.01, 0.01], "gains.k_bounds": [0.8, 1.6]})
            config["duration_s"] = duration_s
            results.append(
                (setup, label, _run(f"compare-{setup}-{label}", label, inverted, preset, config))
            )
    return results


def _switch(config: dict, key: str, choices: dict[str, str]):
    value = str(config[key])
    if value not in choices:
        raise ConfigurationError(f"{key} = {value!r} (allowed: {', '.join(choices)})")
    return choices[value]


def _scenario(name, description, thesis, law_name, inverted, defaults, preset_of):
    def runner(config):
        return _run(name, law_name, inverted, preset_of(config), config)

    effects = LEG_EFFECTS if inverted else STAND_EFFECTS
    register(Scenario(name, description, thesis, defaults, runner, lab_effects=effects))


def _preset(table: dict, key: str, choices: dict[str, str]):
    return lambda config: table[_switch(config, key, choices)]


STAND_PI = {**RIG_DEFAULTS, **PI_GAINS}
_scenario(
    "stand-pi-step",
    "test stand, PI (k_p 0.2, k_I 0.4), a 40-count (56.5 N) step",
    "4.4.1, Fig 4.6",
    "PI", False,
    {**STAND_PI, "duration_s": 3.0, "metrics_start_s": 0.0, "gains.kp": 0.2, "gains.ki": 0.4},
    lambda config: STAND_TRAJECTORIES["step"],
)  # fmt: skip
_scenario(
    "stand-pi-sine",
    "test stand, PI (k_p 0.6, k_I 0.5), 10 rad/s sine, 212 N peak-to-peak",
    "4.4.1, Fig 4.7",
    "PI", False, {**STAND_PI, "duration_s": 4.0},
    lambda config: STAND_TRAJECTORIES["sine"],
)  # fmt: skip
_scenario(
    "stand-mrac",
    "test stand, MRAC of 4.4.1; trajectory=slow (1 rad/s, 83 N) | fast (3 rad/s, 157 N)",
    "4.4.1, Figs 4.8-4.9",
    "MRAC", False, {**RIG_DEFAULTS, **MRAC_GAINS, "duration_s": 15.0, "trajectory": "slow"},
    _preset(STAND_TRAJECTORIES, "trajectory", {"slow": "mrac-slow", "fast": "mrac-fast"}),
)  # fmt: skip
_scenario(
    "stand-adppi",
    "test stand, ADP-PI of 4.4.1; trajectory=slow (1 rad/s, 127 N) | fast (13 rad/s, 170 N)",
    "4.4.1, Figs 4.10-4.13",
    "ADP-PI", False, {**RIG_DEFAULTS, **ADPPI_GAINS, "trajectory": "slow"},
    _preset(STAND_TRAJECTORIES, "trajectory", {"slow": "adppi-slow", "fast": "adppi-fast"}),
)  # fmt: skip
_scenario(
    "inverted-pi",
    "inverted leg, PI (k_p 0.6, k_I 0.5); trajectory=ramp | cosine (1 rad/s, 140 N)",
    "4.4.2, Figs 4.15-4.16",
    "PI", True, {**RIG_DEFAULTS, **INVERTED, **PI_GAINS, "trajectory": "cosine"},
    _preset(LEG_TRAJECTORIES, "trajectory", {"ramp": "ramp", "cosine": "cosine"}),
)  # fmt: skip


def _inverted_adppi_preset(config):
    return LEG_TRAJECTORIES[_switch(config, "experiment", {"1": "adppi-1", "2": "adppi-2"})]


INVERTED_ADPPI = {
    **RIG_DEFAULTS, **INVERTED, **ADPPI_GAINS, "experiment": 1,
    "gains.gamma_k": [0.01, 0.01], "gains.k_bounds": [0.8, 1.6],
}  # fmt: skip


def _run_inverted_adppi(config):
    config = dict(config)
    if str(config["experiment"]) == "2":
        # The second experiment: |K̂1| ≤ 1.2 and φ = [0.012·x, sin(13.74·2π·t)], Γ_W = diag(1e-6, 1).
        defaults = INVERTED_ADPPI
        for key, value in (
            ("gains.k_bounds", [1.2, 1.6]), ("gains.phi_sine_rad_per_s", [13.74 * 2 * math.pi]),
            ("gains.gamma_w", [1e-6, 1.0]),
        ):  # fmt: skip
            if config[key] == defaults[key]:
                config[key] = value
    return _run("inverted-adppi", "ADP-PI", True, _inverted_adppi_preset(config), config)


register(Scenario(
    "inverted-adppi",
    "inverted leg, ADP-PI of 4.4.2; experiment=1 (113 N) | 2 (85 N, sine term in φ)",
    "4.4.2, Figs 4.17-4.20", INVERTED_ADPPI, _run_inverted_adppi, lab_effects=LEG_EFFECTS,
))  # fmt: skip
