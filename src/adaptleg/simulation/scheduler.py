"""A multi-rate scheduler: a plant, tasks at their own periods, a log with declared columns.

Every period must be a whole number of plant steps (docs/design.md, D9): a task at 1 kHz over a
10 kHz plant runs every 10 steps, and what it sets (the plant's actuation, a set point another
task reads) is held until it runs again — zero-order hold. At plant step k (t = k·dt) the due
tasks run in the order given, then the log takes its row if due, then the plant advances one
step: the order of the compiled loops, so a composition reproduces them to the bit.

    plant = Plant(...)
    ctl = KneeAdaptiveController(gains, q0=0.05, theta0=theta0, period_s=1e-3)
    def control(t):
        q, dq = plant.state
        plant.actuation = (ctl.step(0.0, q, 0.0, dq, *desired(t)),)
    log = Logger([Column("q_knee_rad", "rad", lambda: plant.state[0])], period_s=1e-3)  # logger.py
    table = Scheduler(plant, [Task(1e-3, control)], log).run(duration_s=5.0)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np

from adaptleg.simulation.logger import Logger
from adaptleg.simulation.plant import Plant
from adaptleg.simulation.timing import steps_per_period


class Task(NamedTuple):
    """``run(t)`` every ``period_s`` [s], from t = 0."""

    period_s: float
    run: Callable[[float], object]


class Scheduler:
    """Runs ``tasks`` at their periods over ``plant``, logging with ``logger``.

    Raises:
        ConfigurationError: A task's or the log's period is not a whole number of plant steps.
    """

    def __init__(self, plant: Plant, tasks: Sequence[Task], logger: Logger | None = None) -> None:
        self.plant = plant
        self.tasks = tuple(tasks)
        self.logger = logger
        self._task_steps = tuple(
            steps_per_period(f"task {i + 1} period_s", task.period_s, plant.dt_s)
            for i, task in enumerate(self.tasks)
        )
        self._log_steps = (
            steps_per_period("log period_s", logger.period_s, plant.dt_s) if logger else 0
        )

    def run(self, duration_s: float) -> np.ndarray:
        """Run for ``duration_s`` from the plant's current step; returns the log's table (the
        rows at every log period, both ends included).

        Raises:
            ConfigurationError: ``duration_s`` is not a whole number (> 0) of plant steps.
        """
        plant, logger = self.plant, self.logger
        k = plant.steps
        end = k + steps_per_period("duration_s", duration_s, plant.dt_s)
        # the tasks in order, then the log: each with its steps between runs
        runs = [task.run for task in self.tasks] + ([logger.take] if logger is not None else [])
        steps = [*self._task_steps, *([self._log_steps] if logger is not None else [])]
        # the step at which each is next due (a multiple of its period), then the end's
        due = [k + (-k) % n for n in steps] + [end]
        numbered = list(enumerate(runs))
        dt, advance = plant.dt_s, plant.advance
        while True:
            t = k * dt
            for i, run in numbered:
                if due[i] == k:
                    run(t)
                    due[i] += steps[i]
            if k == end:
                break
            # Nothing runs before the next due step: the plant goes there in one call (the same
            # RK4 steps with the same held actuation as one call a step).
            until = min(due)
            advance(until - k)
            k = until
        return logger.table() if logger is not None else np.empty((0, 1))
