"""Closed loop of a URDF leg: an n-joint law (``control.joint_laws.URDF_LAWS``; the thesis's is
the adaptive impedance law of ``joint_space_adaptive``) on ``UrdfLegPlant``, fused and compiled
for the law (``LOOPS``, as ``sagittal_loop``); ``composed_loops.simulate_urdf_composed`` is
the same loop from components, to the bit.

Order per plant step k (t = k·dt), the compiled loops' order: the controller when due (its
torques turned into strut forces and rotary torques at the sample's q, ``strut_allocation``,
held in between), the log row when due, then one RK4 step. Sensors are perfect.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from adaptleg.compiled import ByName, buffer_of, buffer_pair, store_into
from adaptleg.control.joint_laws import URDF_LAWS, JointLaw, law_columns, theta_names
from adaptleg.control.reference_model import gains_for_period
from adaptleg.control.strut_allocation import (
    ActuationMap,
    actuation_from_torques_into,
    strut_lengths_into,
)
from adaptleg.simulation.law_on_plant import LawOnPlantLoops
from adaptleg.simulation.run import Run, RunLayout, fused_run
from adaptleg.simulation.timing import Timing
from adaptleg.simulation.trajectory import desired_into
from adaptleg.simulation.urdf_leg_plant import UrdfLegPlant

_PER_JOINT = (("q_{j}_rad", "rad"), ("dq_{j}_rad_per_s", "rad/s"), ("qd_{j}_rad", "rad"))


class UrdfLoopLeg(NamedTuple):
    """What the loop needs of the leg besides the law: names, the plant, the controller's map."""

    joints: tuple[str, ...]
    actuators: tuple[str, ...]  # the actuation vector's: struts, then rotary joints
    struts: tuple[str, ...]
    plant: object  # UrdfLegPlant, or MuJoCo's (``mujoco_plant.MujocoLegPlant``)
    actuation: ActuationMap  # the controller's (its own scratch)


def columns_of(leg: UrdfLoopLeg, law: JointLaw, state) -> tuple[tuple[str, str], ...]:
    """The log's columns: per quantity, one per joint (in joint order); the actuation (forces
    [N] of the struts, torques [N·m] of the rotary joints); the struts' lengths; then the law's
    (``JointLaw.logged_columns``)."""
    per_joint = tuple((name.format(j=j), unit) for name, unit in _PER_JOINT for j in leg.joints)
    m = len(leg.struts)
    actuation = tuple((f"force_{a}_n", "N") if k < m else (f"motor_{a}_n_m", "N·m")
                      for k, a in enumerate(leg.actuators))  # fmt: skip
    lengths = tuple((f"length_{s}_m", "m") for s in leg.struts)
    return per_joint + actuation + lengths + law_columns(law, leg.joints, state)


def urdf_loop(plant, actuation, gains, buffers, x0, trajectory, dt, controller_steps,
              log_steps, n_steps, log):  # fmt: skip
    """Run ``n_steps`` plant steps, writing rows of ``columns_of`` into ``log``; ``buffers``
    is the law's initial state as an ``adaptleg.compiled.buffer_pair``. A template:
    ``law_step`` and ``law_logged_into`` are the law's (``LOOPS``)."""
    newest = 0  # the buffer that holds the newest state; the step writes into the other
    n = x0.size // 2
    m = actuation.driven.size
    x = x0.copy()
    tau, u = np.zeros(n), np.zeros(n)
    qd, dqd, ddqd = np.empty(n), np.empty(n), np.empty(n)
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
            torques, new = law_step(  # noqa: F821  (bound by LOOPS)
                gains, buffer_of(buffers, newest), x[:n], x[n:], qd, dqd, ddqd, period,
                buffer_of(buffers, 1 - newest),
            )  # fmt: skip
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
                log[row, 1 + 2 * n + j] = qd[j]
                log[row, 1 + 3 * n + j] = u[j]
            strut_lengths_into(actuation, x[:n], log[row, 1 + 4 * n: 1 + 4 * n + m])
            # the state this sample used (intact until the next step) and the one it made
            law_logged_into(  # noqa: F821  (bound by LOOPS)
                gains, buffer_of(buffers, 1 - newest), buffer_of(buffers, newest),
                log[row, 1 + 4 * n + m:],
            )  # fmt: skip
            row += 1
        if k < n_steps:
            plant_step(plant, x, u, dt)  # noqa: F821  (bound by LOOPS)
    return row


# ``urdf_loop`` compiled for each law and plant it runs (``LOOPS.of(law, plant)``).
LOOPS = LawOnPlantLoops(urdf_loop, UrdfLegPlant,
                        ByName("adaptleg.simulation.urdf_leg_plant", "urdf_rk4_step"),
                        ByName("adaptleg.simulation.mujoco_plant", "mujoco_urdf_step"))  # fmt: skip


def urdf_layout(leg: UrdfLoopLeg, columns) -> RunLayout:
    return RunLayout(family="urdf", joints=leg.joints, theta=theta_names(columns))


class UrdfLoopSetup(NamedTuple):
    """What a URDF leg's run starts from.

    Attributes:
        leg: The leg's names, plant and the controller's actuation map (``UrdfLoopLeg``).
        gains: A registered n-joint law's gains (``control.joint_laws.URDF_LAWS``; prepared for
            the controller's period by the run); state: its initial state.
        q0_rad: q(0) [rad], one per joint; q̇(0) = 0.
        trajectory: The desired joint angles (``SineTrajectory``).
    """

    leg: UrdfLoopLeg
    gains: Any
    state: Any
    q0_rad: np.ndarray
    trajectory: Any


def simulate_urdf(setup: UrdfLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """The fused loop's run (metrics are the caller's; the sensors are perfect, so ``seed`` is
    not used)."""
    leg = setup.leg
    law = URDF_LAWS.of(setup.gains)
    columns = columns_of(leg, law, setup.state)

    def arguments() -> tuple:  # *timing: dt, controller, log and all steps, the loop's order
        x0 = np.concatenate([np.asarray(setup.q0_rad, float), np.zeros(len(leg.joints))])
        return (leg.plant, leg.actuation, gains_for_period(setup.gains, timing.controller_period_s),
                buffer_pair(setup.state), x0, setup.trajectory, *timing)  # fmt: skip

    return fused_run(LOOPS.of(law, leg.plant), arguments, columns, timing.log_rows,
                     urdf_layout(leg, columns))  # fmt: skip
