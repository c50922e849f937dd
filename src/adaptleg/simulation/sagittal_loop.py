"""Closed loop of the sagittal 2-DOF leg (chapter 3): a joint-space law, pushes, RK4.

The plant (``sagittal_plant.SagittalLegPlant``: (3.14)–(3.16) with the hip force (3.81)) is
integrated with its RK4 step (``rk4.register_plant``, inlined), or is MuJoCo's leg stepped by
MuJoCo (``mujoco_plant``); the controller — any registered
sagittal law (``control.joint_laws.SAGITTAL_LAWS``; the thesis's is ``sagittal_adaptive_step``)
— runs every ``controller_steps`` plant steps with its forces held in between (zero-order hold);
in ideal mode it runs every step. Sensors are perfect here (the sensor models belong to the hardware
scenarios) and sampled when the controller runs.

``sagittal_loop`` is a template: ``LOOPS.of(law, plant)`` compiles it for a law's step and logged
values and the plant's step (``adaptleg.compiled.specialized``), so each runs in a loop of its
own, inline.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from adaptleg.compiled import ByName, borrowed, buffer_of, buffer_pair, store_into
from adaptleg.control.joint_laws import (
    SAGITTAL_JOINTS,
    SAGITTAL_LAWS,
    JointLaw,
    law_columns,
    theta_names,
)
from adaptleg.control.reference_model import gains_for_period
from adaptleg.simulation.law_on_plant import LawOnPlantLoops
from adaptleg.simulation.pushes import hip_force_into
from adaptleg.simulation.run import Run, RunLayout, fused_run
from adaptleg.simulation.sagittal_plant import SagittalLegPlant
from adaptleg.simulation.timing import Timing
from adaptleg.simulation.trajectory import desired_into

JOINTS = SAGITTAL_JOINTS
# The loop's own columns; the law's (``JointLaw.logged_columns``) follow them.
LOOP_COLUMNS = (
    tuple((name.format(j=j), unit) for name, unit in (
        ("q_{j}_rad", "rad"), ("dq_{j}_rad_per_s", "rad/s"), ("qd_{j}_rad", "rad"),
        ("force_{j}_n", "N")) for j in JOINTS)
    + (("hip_force_x_n", "N"), ("hip_force_y_n", "N"))
)  # fmt: skip


def columns_of(law: JointLaw, state) -> tuple[tuple[str, str], ...]:
    """The columns a run of ``law`` from ``state`` logs: the loop's, then the law's."""
    return LOOP_COLUMNS + law_columns(law, JOINTS, state)


def sagittal_loop(
    plant,
    gains,
    buffers,
    x0,
    trajectory,
    dt,
    controller_steps,
    log_steps,
    n_steps,
    log,
):
    """Run the closed loop for ``n_steps`` plant steps, writing rows of ``columns_of(law)`` into
    ``log``; ``buffers`` is the law's initial state as an ``adaptleg.compiled.buffer_pair``.
    A template: ``law_step`` and ``law_logged_into`` are the law's (``LOOPS``)."""
    # Non-owning views of the arguments: the loop then does no reference counting on them.
    plant, gains, trajectory, buffers = borrowed((plant, gains, trajectory, buffers))
    newest = 0  # the buffer that holds the newest state; the step writes into the other
    x = x0.copy()
    u = np.zeros(2)
    force = np.zeros(2)
    qd, dqd, ddqd = np.empty(2), np.empty(2), np.empty(2)
    row = 0
    period = dt * controller_steps
    # Due steps counted up, not k % steps (why: the ``adaptleg.simulation`` docstring).
    next_control = 0
    next_log = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k == next_control:
            next_control += controller_steps
            desired_into(trajectory, t, qd, dqd, ddqd)
            forces, new = law_step(  # noqa: F821  (bound by LOOPS)
                gains, buffer_of(buffers, newest), x[:2], x[2:], qd, dqd, ddqd, period,
                buffer_of(buffers, 1 - newest),
            )  # fmt: skip
            store_into(buffers, 1 - newest, new)
            u[0], u[1] = forces[0], forces[1]
            newest = 1 - newest
        if k == next_log and row < log.shape[0]:
            next_log += log_steps
            hip_force_into(force, plant.pushes, t)
            log[row, 0] = t
            for j in range(2):
                log[row, 1 + j] = x[j]
                log[row, 3 + j] = x[2 + j]
                log[row, 5 + j] = qd[j]
                log[row, 7 + j] = u[j]
            log[row, 9] = force[0]
            log[row, 10] = force[1]
            # the state this sample used (intact until the next step) and the one it made
            law_logged_into(  # noqa: F821  (bound by LOOPS)
                gains, buffer_of(buffers, 1 - newest), buffer_of(buffers, newest), log[row, 11:]
            )
            row += 1
        if k < n_steps:
            plant_step(plant, x, (u[0], u[1]), t, dt)  # noqa: F821  (bound by LOOPS)
    return row


# ``sagittal_loop`` compiled for each law and plant it runs (``LOOPS.of(law, plant)``).
LOOPS = LawOnPlantLoops(sagittal_loop, SagittalLegPlant,
                        ByName("adaptleg.simulation.sagittal_plant", "sagittal_leg_step"),
                        ByName("adaptleg.simulation.mujoco_plant", "mujoco_leg_step"))  # fmt: skip


class SagittalLoopSetup(NamedTuple):
    """What a chapter-3 run starts from.

    Attributes:
        plant: The true leg and its pushes (``SagittalLegPlant``: payload included), or the
            same on MuJoCo's physics (``mujoco_plant.MujocoLegPlant``).
        gains: A registered sagittal law's gains (``control.joint_laws.SAGITTAL_LAWS``;
            prepared for the controller's period by the run); state: its initial state.
        q0_rad: q(0) (ankle, knee) [rad]; q̇(0) = 0.
        trajectory: The desired joint angles (``SineTrajectory``).
    """

    plant: Any  # SagittalLegPlant | mujoco_plant.MujocoLegPlant (an extra: not imported here)
    gains: Any
    state: Any
    q0_rad: np.ndarray
    trajectory: Any


def simulate_sagittal(setup: SagittalLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """The fused loop's run (metrics are the caller's; the sensors are perfect, so ``seed`` is
    not used)."""
    law = SAGITTAL_LAWS.of(setup.gains)
    columns = columns_of(law, setup.state)

    def arguments() -> tuple:  # *timing: dt, controller, log and all steps, the loop's order
        x0 = np.concatenate([np.asarray(setup.q0_rad, float), np.zeros(2)])
        return (setup.plant, gains_for_period(setup.gains, timing.controller_period_s),
                buffer_pair(setup.state), x0, setup.trajectory, *timing)  # fmt: skip

    layout = RunLayout(joints=JOINTS, theta=theta_names(columns))
    return fused_run(LOOPS.of(law, setup.plant), arguments, columns, timing.log_rows, layout)
