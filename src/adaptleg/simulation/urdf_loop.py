"""Closed loop of a URDF leg: the n-joint adaptive impedance law on ``UrdfLegPlant``, fused and
compiled, and the same loop composed from the components (``Plant``, ``Scheduler``,
``JointSpaceAdaptiveController``, ``Logger``), which reproduces it to the bit.

Order per plant step k (t = k·dt), the compiled loops' order: the controller when due (its
torques turned into strut forces and rotary torques at the sample's q, ``strut_allocation``,
held in between), the log row when due, then one RK4 step. Sensors are perfect.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import buffer_of, buffer_pair, kernel, store_into
from adaptleg.control.joint_space_adaptive import (
    joint_space_adaptive_step,
    joint_space_initial_state,
)
from adaptleg.control.joint_space_controller import JointSpaceAdaptiveController
from adaptleg.control.reference_model import gains_for_period
from adaptleg.control.strut_allocation import (
    ActuationMap,
    actuation_from_torques,
    actuation_from_torques_into,
    strut_lengths_into,
)
from adaptleg.simulation.logger import Logger
from adaptleg.simulation.plant import Plant
from adaptleg.simulation.run import Run, RunLayout, empty_log, run_from_log
from adaptleg.simulation.scheduler import Scheduler, Task
from adaptleg.simulation.timing import Timing
from adaptleg.simulation.trajectory import desired_at, desired_into
from adaptleg.simulation.urdf_leg_plant import urdf_rk4_step

_PER_JOINT = (
    ("q_{j}_rad", "rad"),
    ("dq_{j}_rad_per_s", "rad/s"),
    ("qr_{j}_rad", "rad"),
    ("dqr_{j}_rad_per_s", "rad/s"),
    ("qd_{j}_rad", "rad"),
    ("torque_{j}_n_m", "N·m"),
)


class UrdfLoopLeg(NamedTuple):
    """What the loop needs of the leg besides the law: names, the plant, the controller's map."""

    joints: tuple[str, ...]
    actuators: tuple[str, ...]  # the actuation vector's: struts, then rotary joints
    struts: tuple[str, ...]
    plant: object  # UrdfLegPlant
    actuation: ActuationMap  # the controller's (its own scratch)


def urdf_columns(leg: UrdfLoopLeg, theta_size: int) -> tuple[tuple[str, str], ...]:
    """The log's columns: per quantity, one per joint (in joint order); the actuation (forces
    [N] of the struts, torques [N·m] of the rotary joints); the struts' lengths; then θ."""
    per_joint = tuple((name.format(j=j), unit) for name, unit in _PER_JOINT for j in leg.joints)
    m = len(leg.struts)
    actuation = tuple((f"force_{a}_n", "N") if k < m else (f"motor_{a}_n_m", "N·m")
                      for k, a in enumerate(leg.actuators))  # fmt: skip
    lengths = tuple((f"length_{s}_m", "m") for s in leg.struts)
    return per_joint + actuation + lengths + tuple((f"theta_{i + 1}", "") for i in range(
        theta_size))


@kernel
def urdf_loop(plant, actuation, gains, buffers, x0, trajectory, dt, controller_steps,
              log_steps, n_steps, log):  # fmt: skip
    """Run ``n_steps`` plant steps, writing rows of ``urdf_columns`` into ``log``; ``buffers``
    is the law's initial state as an ``adaptleg.compiled.buffer_pair``."""
    newest = 0  # the buffer that holds the newest state; the step writes into the other
    n = x0.size // 2
    m = actuation.driven.size
    x = x0.copy()
    tau, u = np.zeros(n), np.zeros(n)
    qd, dqd, ddqd = np.empty(n), np.empty(n), np.empty(n)
    reference = buffer_of(buffers, newest).reference.copy()  # q_r at the last sample
    period = dt * controller_steps
    row = 0
    # Due steps counted up, not k % steps (why: the ``adaptleg.simulation`` docstring).
    next_control = 0
    next_log = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k == next_control:
            next_control += controller_steps
            desired_into(trajectory, t, qd, dqd, ddqd)
            state = buffer_of(buffers, newest)
            reference[:] = state.reference
            torques, new = joint_space_adaptive_step(
                gains, state, x[:n], x[n:], qd, dqd, ddqd, period, buffer_of(buffers, 1 - newest)
            )
            tau[:] = torques
            actuation_from_torques_into(actuation, x[:n], tau, u)
            store_into(buffers, 1 - newest, new)
            newest = 1 - newest
        if k == next_log and row < log.shape[0]:
            next_log += log_steps
            log[row, 0] = t
            for j in range(n):
                log[row, 1 + j] = x[j]
                log[row, 1 + n + j] = x[n + j]
                log[row, 1 + 2 * n + j] = reference[j, 0]
                log[row, 1 + 3 * n + j] = reference[j, 1]
                log[row, 1 + 4 * n + j] = qd[j]
                log[row, 1 + 5 * n + j] = tau[j]
                log[row, 1 + 6 * n + j] = u[j]
            strut_lengths_into(actuation, x[:n], log[row, 1 + 7 * n: 1 + 7 * n + m])
            log[row, 1 + 7 * n + m:] = buffer_of(buffers, newest).theta
            row += 1
        if k < n_steps:
            urdf_rk4_step(plant, x, u, dt)
    return row, buffer_of(buffers, newest).fault_count


def _layout(leg: UrdfLoopLeg, columns) -> RunLayout:
    theta = tuple(name for name, _ in columns if name.startswith("theta_"))
    return RunLayout(family="urdf", joints=leg.joints, theta=theta)


def simulate_urdf(scenario: str, config: dict, leg: UrdfLoopLeg, gains, theta0, q0, trajectory,
                  timing: Timing) -> Run:  # fmt: skip
    """The fused loop, packaged as a ``Run`` (metrics are the caller's).

    Args:
        gains: ``JointSpaceAdaptiveParams``; theta0: θ(0); q0: q(0) [rad] (q̇(0) = 0).
    """
    gains = gains_for_period(gains, timing.controller_period_s)
    state = joint_space_initial_state(gains, q0, theta0)
    columns = urdf_columns(leg, state.theta.size)
    log = empty_log(timing.n_steps // timing.log_steps + 1, 1 + len(columns))
    x0 = np.concatenate([np.asarray(q0, float), np.zeros(len(leg.joints))])
    start = time.perf_counter()
    written, _ = urdf_loop(leg.plant, leg.actuation, gains, buffer_pair(state), x0,
                           trajectory, timing.plant_dt_s, timing.controller_steps,
                           timing.log_steps, timing.n_steps, log)  # fmt: skip
    kernel_s = time.perf_counter() - start
    return run_from_log(scenario, config, log[:written], columns, kernel_s, _layout(leg, columns))


def simulate_urdf_composed(scenario: str, config: dict, leg: UrdfLoopLeg, gains, theta0, q0,
                           trajectory, timing: Timing) -> Run:  # fmt: skip
    """The same run from components (``engine = "composed"``)."""
    n, m = len(leg.joints), len(leg.struts)
    plant = Plant(leg.plant, np.concatenate([np.asarray(q0, float), np.zeros(n)]),
                  timing.plant_dt_s, n)  # fmt: skip
    controller = JointSpaceAdaptiveController(gains, q0, theta0, timing.controller_period_s)
    sample = _UrdfSample(controller.read("reference"), np.zeros(n), np.zeros(n))

    def control(t: float) -> None:
        x = plant.state
        desired = np.array([desired_at(trajectory, j, t) for j in range(n)])
        sample.reference, sample.desired = controller.read("reference"), desired[:, 0]
        sample.torques = controller.step(x[:n], x[n:], *desired.T)
        plant.actuation = actuation_from_torques(leg.actuation, x[:n], sample.torques)

    def row() -> np.ndarray:  # urdf_columns' order, the fused loop's
        x = plant.state
        lengths = np.zeros(m)
        strut_lengths_into(leg.actuation, x[:n], lengths)
        return np.concatenate([x[:n], x[n:], sample.reference[:, 0], sample.reference[:, 1],
                               sample.desired, sample.torques, plant.actuation, lengths,
                               controller.read("theta")])  # fmt: skip

    columns = urdf_columns(leg, controller.read("theta").size)
    log = Logger.of_rows(columns, timing.plant_dt_s * timing.log_steps, row)
    scheduler = Scheduler(plant, [Task(controller.period_s, control)], log)
    start = time.perf_counter()
    table = scheduler.run(timing.n_steps * timing.plant_dt_s)
    elapsed = time.perf_counter() - start
    return run_from_log(scenario, config, table, log.units, elapsed, _layout(leg, columns))


@dataclass(slots=True)
class _UrdfSample:
    """What the log reads of the last controller sample: the reference it tracked, q_d, τ."""

    reference: np.ndarray  # (n, 2): q_r, q̇_r
    desired: np.ndarray
    torques: np.ndarray


