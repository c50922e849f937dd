"""A plant as a component: its dynamics, its state, its held actuation, one integration step.

The dynamics are a plant NamedTuple registered with ``rk4.register_plant`` (``FixedShinKnee``,
``SagittalLegPlant``, ``ForceRig``, ``HybridPlant``, or one of your own), or a plant whose state
size is its own (``UrdfLegPlant``: 2n for n joints) that brings its integrator as
``integrate(x, actuation, first_step, dt, steps)`` and its ``state_size``. ``Plant`` holds the state
and the actuation (held between controller samples: zero-order hold) and advances with the shared
RK4, step k starting at t = k·dt exactly as the compiled loops do, so a loop composed of
components integrates to the bit what the fused loop integrates.

    plant = Plant(SagittalLegPlant(leg.parameters, no_pushes), x0=[0, 0, 0, 0], dt_s=1e-4)
    plant.actuation = (400.0, 900.0)          # actuator forces [N], held
    plant.advance()                           # one RK4 step
    q_ankle, q_knee, dq_ankle, dq_knee = plant.state
"""

from __future__ import annotations

import numpy as np

from adaptleg.compiled import compiled_entry
from adaptleg.control import gain_checks
from adaptleg.errors import InvalidInputError
from adaptleg.simulation.rk4 import registered_plant, rk4_advance


class Plant:
    """State, actuation and time of one plant, integrated with RK4 at ``dt_s``.

    Args:
        dynamics: A registered plant NamedTuple (its parameters).
        x0: The initial state, ``STATE_SIZE`` finite values.
        dt_s: The integration step [s].
        actuation_size: How many actuation values the dynamics read (held, zero at first).
    """

    def __init__(self, dynamics, x0, dt_s: float, actuation_size: int) -> None:
        own_integrator = callable(getattr(dynamics, "integrate", None))
        if not own_integrator:
            registered_plant(dynamics)
        size = dynamics.state_size if own_integrator else type(dynamics).STATE_SIZE
        state = np.array(x0, dtype=float)
        if state.shape != (size,) or not np.all(np.isfinite(state)):
            raise InvalidInputError(
                f"x0: expected {size} finite values for {type(dynamics).__name__}, "
                f"got shape {state.shape}"
            )
        self.dynamics = dynamics
        self._own_integrator = own_integrator
        self.dt_s = gain_checks.positive("dt_s", dt_s)
        self._x = state
        self._actuation = (0.0,) * actuation_size
        self.steps = 0
        self._rk4 = None  # the integrator for this plant's argument types (first advance)

    @property
    def state(self) -> np.ndarray:
        """A copy of the state."""
        return self._x.copy()

    @property
    def time_s(self) -> float:
        """The time of the state: steps·dt [s]."""
        return self.steps * self.dt_s

    @property
    def actuation(self) -> tuple[float, ...]:
        """The held actuation (what the dynamics read until it is set again)."""
        return self._actuation

    @actuation.setter
    def actuation(self, values) -> None:
        held = tuple(map(float, values))
        if len(held) != len(self._actuation):
            raise InvalidInputError(
                f"actuation: expected {len(self._actuation)} values, got {len(held)}"
            )
        self._actuation = held

    def advance(self, steps: int = 1) -> None:
        """Integrate ``steps`` RK4 steps with the actuation held."""
        if self._rk4 is None:
            self._rk4 = self._integrator()
        self._rk4(self.dynamics, self._x, self._actuation, self.steps, self.dt_s, steps)
        self.steps += steps

    def _integrator(self):
        """(dynamics, x, actuation, first step, dt, steps) → None, for these argument types."""
        if self._own_integrator:
            return lambda dynamics, x, actuation, first, dt, steps: dynamics.integrate(
                x, actuation, first, dt, steps)
        # without numba's dispatch: the arguments keep their types from here on
        return compiled_entry(rk4_advance, self.dynamics, self._x, self._actuation, self.steps,
                              self.dt_s, 1)  # fmt: skip
