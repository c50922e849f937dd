"""Closed loop of the knee model with the shin fixed (section 5.3): a knee law, RK4.

The plant is ``knee_plant.FixedShinKnee`` ((5.7) with v_K = 0 and q1 ≡ 0, so φ = q2),
integrated with its RK4 step (``rk4.register_plant``, inlined); the controller — any registered
knee law (``control.joint_laws.KNEE_LAWS``; the thesis's is ``knee_adaptive_step``) — runs every
``controller_steps`` plant steps with F_A held. Sensors are perfect and sampled when the
controller runs.

``knee_loop`` is a template: ``LOOPS.of(law, plant)`` compiles it for a law's step, its logged
values and the plant's step (adaptleg's RK4 or MuJoCo's ``mj_step``)
(``adaptleg.compiled.specialized``), as ``sagittal_loop`` does.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from adaptleg.compiled import ByName, borrowed, buffer_of, buffer_pair, store_into
from adaptleg.control.joint_laws import KNEE_JOINTS, KNEE_LAWS, JointLaw, law_columns, theta_names
from adaptleg.control.reference_model import gains_for_period
from adaptleg.simulation.knee_plant import FixedShinKnee
from adaptleg.simulation.law_on_plant import LawOnPlantLoops
from adaptleg.simulation.run import Run, RunLayout, fused_run
from adaptleg.simulation.timing import Timing
from adaptleg.simulation.trajectory import desired_at

# The loop's own columns; the law's (``JointLaw.logged_columns``) follow them.
LOOP_COLUMNS = (
    ("q_knee_rad", "rad"),
    ("dq_knee_rad_per_s", "rad/s"),
    ("qd_knee_rad", "rad"),
    ("force_knee_n", "N"),
)


def columns_of(law: JointLaw, state) -> tuple[tuple[str, str], ...]:
    """The columns a run of ``law`` from ``state`` logs: the loop's, then the law's."""
    return LOOP_COLUMNS + law_columns(law, KNEE_JOINTS, state)


def knee_loop(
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
    """Run the fixed-shin knee loop, writing rows of ``columns_of(law)`` into ``log``;
    ``buffers`` is the law's initial state as an ``adaptleg.compiled.buffer_pair``. A template:
    ``law_step`` and ``law_logged_into`` are the law's (``LOOPS``)."""
    # Non-owning views of the arguments: the loop then does no reference counting on them.
    buffers, gains = borrowed(buffers), borrowed(gains)
    newest = 0  # the buffer that holds the newest state; the step writes into the other
    x = x0.copy()
    force = 0.0
    qd = 0.0
    zero = np.zeros(2)
    period = dt * controller_steps
    row = 0
    # Due steps counted up, not k % steps (why: the ``adaptleg.simulation`` docstring).
    next_control = 0
    next_log = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k == next_control:
            next_control += controller_steps
            qd, dqd, ddqd = desired_at(trajectory, 0, t)
            force, new = law_step(  # noqa: F821  (bound by LOOPS)
                gains, buffer_of(buffers, newest), 0.0, x[0], 0.0, x[1], zero, qd, dqd, ddqd,
                period, buffer_of(buffers, 1 - newest),
            )  # fmt: skip
            store_into(buffers, 1 - newest, new)
            newest = 1 - newest
        if k == next_log and row < log.shape[0]:
            next_log += log_steps
            log[row, 0] = t
            log[row, 1] = x[0]
            log[row, 2] = x[1]
            log[row, 3] = qd
            log[row, 4] = force
            # the state this sample used (intact until the next step) and the one it made
            law_logged_into(  # noqa: F821  (bound by LOOPS)
                gains, buffer_of(buffers, 1 - newest), buffer_of(buffers, newest), log[row, 5:]
            )
            row += 1
        if k < n_steps:
            plant_step(plant, x, (force,), t, dt)  # noqa: F821  (bound by LOOPS)
    return row


# ``knee_loop`` compiled for each law and plant it runs (``LOOPS.of(law, plant)``).
LOOPS = LawOnPlantLoops(knee_loop, FixedShinKnee,
                        ByName("adaptleg.simulation.knee_plant", "fixed_shin_knee_step"),
                        ByName("adaptleg.simulation.mujoco_plant", "mujoco_knee_step"))  # fmt: skip


class KneeLoopSetup(NamedTuple):
    """What a knee-sim run starts from.

    Attributes:
        plant: The fixed-shin knee (``FixedShinKnee``: the true thigh, the knee actuator, g),
            or the same on MuJoCo's physics (``mujoco_plant.MujocoLegPlant``).
        gains: A registered knee law's gains (``control.joint_laws.KNEE_LAWS``; prepared for
            the controller's period by the run); state: its initial state.
        q0_rad: φ(0) = q2(0) [rad]; φ̇(0) = 0.
        trajectory: The desired knee angle (``SineTrajectory``).
    """

    plant: Any  # FixedShinKnee | mujoco_plant.MujocoLegPlant (an extra: not imported here)
    gains: Any
    state: Any
    q0_rad: float
    trajectory: Any


def simulate_knee(setup: KneeLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """The fused loop's run (metrics are the caller's; the sensors are perfect, so ``seed`` is
    not used)."""
    law = KNEE_LAWS.of(setup.gains)
    columns = columns_of(law, setup.state)

    def arguments() -> tuple:  # *timing: dt, controller, log and all steps, the loop's order
        return (setup.plant, gains_for_period(setup.gains, timing.controller_period_s),
                buffer_pair(setup.state), np.array([setup.q0_rad, 0.0]), setup.trajectory,
                *timing)  # fmt: skip

    layout = RunLayout(joints=KNEE_JOINTS, theta=theta_names(columns))
    return fused_run(LOOPS.of(law, setup.plant), arguments, columns, timing.log_rows, layout)
