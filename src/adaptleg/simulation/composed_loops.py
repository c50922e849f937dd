"""Every scenario's closed loop composed of components: a plant, controllers, sensors, a
scheduler and a declared log — the same runs as the fused compiled loops, written the way a user
composes a loop of their own.

``simulate_knee_composed``, ``simulate_sagittal_composed``, ``simulate_force_rig_composed`` and
``simulate_hybrid_composed`` take the arguments of the fused loops' ``simulate_knee``,
``simulate_sagittal``, ``simulate_force_rig`` and ``simulate_hybrid`` and return a ``Run`` with
the same columns; ``engine = "composed"`` in a scenario's configuration runs them. The
equivalence test (tests/simulation/test_composed_loops.py) requires their signals to equal the
fused loops' to the bit, so neither can drift from the other. Joint sensors are perfect in
chapters 3 and 5.3, as in the fused loops; the force rigs read the load cell through
``LoadCellADC`` and the software ``LowPassFilter``; the hardware loops of 5.4 add the
``Encoder`` and the AIVSDE.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from adaptleg.control.controllers import (
    AnklePIDController,
    ForcePIController,
    KneeAdaptiveController,
    SagittalLawController,
)
from adaptleg.control.force_laws import FORCE_CONTROLLERS, force_law_sample, force_law_values
from adaptleg.control.reference_model import reference_advance, reference_input
from adaptleg.estimation.estimators import AIVSDEEstimator, LowPassFilter
from adaptleg.models.sagittal_dynamics import hip_position_entries
from adaptleg.simulation.encoder import Encoder
from adaptleg.simulation.force_loop import COLUMNS as FORCE_COLUMNS
from adaptleg.simulation.force_rig import load_force
from adaptleg.simulation.force_trajectory import desired_force
from adaptleg.simulation.hybrid_loop import COLUMNS as HYBRID_COLUMNS
from adaptleg.simulation.hybrid_loop import THETA_NAMES
from adaptleg.simulation.hybrid_plant import actuator_forces_and_torques
from adaptleg.simulation.knee_loop import COLUMNS as KNEE_COLUMNS
from adaptleg.simulation.knee_plant import FixedShinKnee
from adaptleg.simulation.linear_actuator import drive_current
from adaptleg.simulation.load_cell import LoadCellADC
from adaptleg.simulation.logger import Column, Logger
from adaptleg.simulation.plant import Plant
from adaptleg.simulation.pushes import hip_force_at
from adaptleg.simulation.run import Run, RunLayout, run_from_log
from adaptleg.simulation.sagittal_loop import JOINTS, columns_of
from adaptleg.simulation.sagittal_plant import SagittalLegPlant
from adaptleg.simulation.scheduler import Scheduler, Task
from adaptleg.simulation.timing import Timing
from adaptleg.simulation.trajectory import desired_at, desired_into


def simulate_knee_composed(
    scenario, config, model, geometry, gravity, gains, theta0, q0, trajectory, timing: Timing
) -> Run:
    """knee-sim (5.3) from components: ``FixedShinKnee``, ``KneeAdaptiveController``."""
    plant = Plant(FixedShinKnee(model, geometry, gravity), [q0, 0.0], timing.plant_dt_s, 1)
    knee = KneeAdaptiveController(gains, q0, theta0, timing.controller_period_s)
    seen = {"reference": (float(q0), 0.0), "desired": 0.0, "force": 0.0, "state": knee.state}

    def control(t: float) -> None:
        q, dq = plant.state
        qd, dqd, ddqd = desired_at(trajectory, 0, t)
        before = seen["state"]
        seen["reference"] = (before.reference_position, before.reference_velocity)
        seen["desired"] = qd
        seen["force"] = knee.step(0.0, q, 0.0, dq, qd, dqd, ddqd)
        seen["state"] = knee.state  # what the log reads until the next sample
        plant.actuation = (seen["force"],)

    values = {
        "q_knee_rad": lambda: plant.state[0],
        "dq_knee_rad_per_s": lambda: plant.state[1],
        "qr_knee_rad": lambda: seen["reference"][0],
        "dqr_knee_rad_per_s": lambda: seen["reference"][1],
        "qd_knee_rad": lambda: seen["desired"],
        "force_knee_n": lambda: seen["force"],
        "torque_knee_n_m": lambda: seen["state"].desired_torque,
        **{f"theta_{i + 1}": (lambda i=i: seen["state"].theta[i]) for i in range(3)},
    }
    log = Logger([Column(n, u, values[n]) for n, u in KNEE_COLUMNS], _log_period(timing))
    layout = RunLayout(joints=("knee",), theta=tuple(f"theta_{i + 1}" for i in range(3)))
    return _run(scenario, config, Scheduler(plant, [Task(knee.period_s, control)], log),
                timing, layout)  # fmt: skip


def simulate_sagittal_composed(
    scenario, config, plant_parameters, gains, state, q0, trajectory, pushes, timing: Timing
) -> Run:
    """A chapter-3 run from components: ``SagittalLegPlant`` and a ``SagittalLawController`` of
    the law whose gains these are (the thesis's or a registered one)."""
    x0 = np.concatenate([np.asarray(q0, float), np.zeros(2)])
    plant = Plant(SagittalLegPlant(plant_parameters, pushes), x0, timing.plant_dt_s, 2)
    controller = SagittalLawController(gains, state, timing.controller_period_s)
    columns = columns_of(controller.law)
    signals = _SagittalSignals(np.zeros(2), np.zeros(len(controller.law.logged_columns)))

    def control(t: float) -> None:
        x = plant.state
        qd, dqd, ddqd = (np.empty(2) for _ in range(3))
        desired_into(trajectory, t, qd, dqd, ddqd)
        plant.actuation = controller.step(x[:2], x[2:], qd, dqd, ddqd)
        signals.desired = qd

    def before_the_log(t: float) -> None:  # the law's values of this sample, once a row
        signals.logged = controller.logged()

    def row() -> np.ndarray:  # the fused loop's order (sagittal_loop.columns_of)
        x = plant.state
        return np.concatenate([x[:2], x[2:], signals.desired, plant.actuation,
                               hip_force_at(pushes, plant.time_s), signals.logged])  # fmt: skip

    log_period = _log_period(timing)
    log = Logger.of_rows(columns, log_period, row)
    tasks = [Task(controller.period_s, control), Task(log_period, before_the_log)]
    layout = RunLayout(joints=JOINTS, theta=controller.law.theta_names)
    return _run(scenario, config, Scheduler(plant, tasks, log), timing, layout)


@dataclass(slots=True)
class _SagittalSignals:
    """What the sagittal log reads besides the plant: q_d and the law's values of the last
    sample."""

    desired: np.ndarray
    logged: np.ndarray


def simulate_force_rig_composed(
    scenario, config, rig, chain, filter_params, law_name, gains, states, trajectory, x0,
    timing: Timing, seed: int,
) -> Run:
    """A chapter-4 run from components: ``ForceRig``, ``LoadCellADC``, ``LowPassFilter`` and the
    force law's compiled step (``force_laws``), a row per controller sample."""
    period = timing.controller_period_s
    plant = Plant(rig, x0, timing.plant_dt_s, 1)
    load_cell = LoadCellADC(chain, timing.n_steps // timing.controller_steps + 1, seed)
    low_pass = LowPassFilter(filter_params, period)
    law = FORCE_CONTROLLERS.get(law_name)
    seen: dict = {"state": states, "logged": (0.0,) * len(law.logged_columns)}

    def control(t: float) -> None:
        x = plant.state
        force = load_force(x, rig)
        measured = low_pass.step(load_cell.read(force, t))
        target = desired_force(trajectory, t)
        desired = load_cell.counts_of(target)
        state, spare = seen["state"]
        u, new = force_law_sample(gains, state, measured, desired, period, spare)
        state, spare = new, state
        command, limited = drive_current(u, rig.motor)
        current = x[4] if rig.motor.current_bandwidth_hz > 0.0 else command
        seen.update(state=(state, spare), logged=force_law_values(gains, state))
        seen["row"] = (force, target, measured, desired, u, current, 1.0 if limited else 0.0, x[2])
        plant.actuation = (command,)

    columns = [Column(n, u, lambda i=i: seen["row"][i]) for i, (n, u) in enumerate(FORCE_COLUMNS)]
    columns += [Column(n, u, lambda i=i: seen["logged"][i])
                for i, (n, u, _) in enumerate(law.logged_columns)]  # fmt: skip
    log = Logger(columns, period)
    layout = RunLayout("force", force_controller=law_name)
    return _run(scenario, config, Scheduler(plant, [Task(period, control)], log), timing, layout)


def simulate_hybrid_composed(
    scenario, config, plant_parameters, ctl, states, x0, trajectory, timing: Timing,
    knee_steps: int, seed: int,
) -> Run:
    """5.4's loops of Fig. 5.9 from components: ``HybridPlant``; encoders and ``AIVSDEEstimator``
    at 1 kHz; the ``KneeAdaptiveController`` at the knee's rate, its force the set point of the
    ``ForcePIController`` on ``LoadCellADC`` counts through the ``LowPassFilter``; the
    ``AnklePIDController`` with the (5.37) mixing; the squat law (5.47) on the measured knee."""
    fast, slow = timing.controller_period_s, timing.plant_dt_s * knee_steps
    plant = Plant(plant_parameters, x0, timing.plant_dt_s, 3)
    knee0 = states.knee
    knee = KneeAdaptiveController(
        ctl.knee, knee0.reference_position, knee0.theta, slow, knee0.reference_velocity
    )
    force = ForcePIController(ctl.force, fast, state=states.force)
    ankle = AnklePIDController(ctl.ankle, fast, state=states.ankle)
    estimators = [AIVSDEEstimator(ctl.estimator, s.x0, fast, s.k_r)
                  for s in (states.ankle_rate, states.knee_rate)]  # fmt: skip
    low_pass = LowPassFilter(ctl.force_filter, fast)
    load_cell = LoadCellADC(ctl.load_cell, timing.n_steps // timing.controller_steps + 1, seed)
    encoder = Encoder(ctl.encoder_bits)  # one model for the three joints' encoders
    count = encoder.step_rad
    wn, zeta = ctl.knee.reference.omega_n_rad_per_s[0], ctl.knee.reference.zeta[0]
    s: dict = {"held": (knee0.reference_position, knee0.reference_velocity, 0.0), "held_r": 0.0,
               "set_point": 0.0, "knee": knee.state}  # fmt: skip

    def sense(t: float) -> None:  # 1 kHz: encoders, AIVSDE (in counts), the desired knee angle
        x = plant.state
        s["q1"], s["q2"], s["roll"] = (encoder.read(x[i]) for i in (0, 1, 4))
        s["dq1"] = estimators[0].step(encoder.counts(s["q1"])) * count
        s["dq2"] = estimators[1].step(encoder.counts(s["q2"])) * count
        s["desired"] = desired_at(trajectory, 0, t)

    def knee_loop(t: float) -> None:  # the knee's rate: (5.22)-(5.28)
        before = s["knee"]
        s["held"] = (before.reference_position, before.reference_velocity, t)
        s["held_r"] = reference_input(wn, zeta, *s["desired"])
        s["set_point"] = knee.step(s["q1"], s["q2"], s["dq1"], s["dq2"], *s["desired"])
        s["knee"] = knee.state

    def act(t: float) -> None:  # 1 kHz: the knee's force loop, the ankle PID, the drives
        x = plant.state
        held = s["held"]
        s["reference"] = reference_advance(wn, zeta, held[0], held[1], s["held_r"], t - held[2])
        s["force"] = actuator_forces_and_torques(x, plant_parameters)[0]
        measured = low_pass.step(load_cell.read(s["force"], t))
        u_knee = force.step(measured, load_cell.counts_of(s["set_point"]))
        s["qd_ankle"] = ctl.squat_slope * s["q2"]
        mixed = ankle.step(np.array([s["q1"], s["roll"]]), np.array([s["qd_ankle"], 0.0]))
        drives = (drive_current(u_knee, plant_parameters.knee_motor),
                  drive_current(mixed[1], plant_parameters.ankle_motor),  # the thesis's
                  drive_current(mixed[0], plant_parameters.ankle_motor))  # actuator 1: −offset
        s["currents"] = tuple(current for current, _ in drives)
        s["limited"] = 1.0 if any(hit for _, hit in drives) else 0.0
        s["faults"] = float(max(knee.fault_count, force.fault_count, ankle.fault_count))
        s["hip_x"] = hip_position_entries(x[0], x[1], plant_parameters.leg)[0]
        plant.actuation = s["currents"]

    states_logged = ("q_ankle_rad", "q_knee_rad", "dq_ankle_rad_per_s", "dq_knee_rad_per_s",
                     "q_roll_rad")  # fmt: skip
    read = {
        **{n: (lambda i=i: plant.state[i]) for i, n in enumerate(states_logged)},
        "qm_knee_rad": lambda: s["q2"], "dq_knee_estimate_rad_per_s": lambda: s["dq2"],
        "qr_knee_rad": lambda: s["reference"][0], "dqr_knee_rad_per_s": lambda: s["reference"][1],
        "qd_knee_rad": lambda: s["desired"][0], "qd_ankle_rad": lambda: s["qd_ankle"],
        "force_knee_n": lambda: s["force"], "desired_force_knee_n": lambda: s["set_point"],
        "current_knee_a": lambda: s["currents"][0], "current_ankle_1_a": lambda: s["currents"][1],
        "current_ankle_2_a": lambda: s["currents"][2], "current_limited": lambda: s["limited"],
        "hip_x_m": lambda: s["hip_x"],
        "hip_force_x_n": lambda: hip_force_at(plant_parameters.pushes, plant.time_s)[0],
        **{f"theta_{i + 1}": (lambda i=i: s["knee"].theta[i]) for i in range(3)},
        "fault_count": lambda: s["faults"],
    }  # fmt: skip
    log = Logger([Column(n, u, read[n]) for n, u in HYBRID_COLUMNS], fast)
    tasks = [Task(fast, sense), Task(slow, knee_loop), Task(fast, act)]
    layout = RunLayout("hybrid", joints=("knee",), theta=THETA_NAMES,
                       pushes=plant_parameters.pushes)  # fmt: skip
    return _run(scenario, config, Scheduler(plant, tasks, log), timing, layout)


def _log_period(timing: Timing) -> float:
    return timing.plant_dt_s * timing.log_steps


def _run(scenario, config, scheduler: Scheduler, timing: Timing, layout: RunLayout) -> Run:
    start = time.perf_counter()
    table = scheduler.run(timing.n_steps * timing.plant_dt_s)
    elapsed = time.perf_counter() - start
    assert scheduler.logger is not None
    return run_from_log(scenario, config, table, scheduler.logger.units, elapsed, layout)
