"""The n-joint laws (``control.joint_laws.URDF_LAWS``; the thesis's is ``joint_space_adaptive``)
as objects, for composed loops and hosts: each owns its gains (prepared for its period), its
state and the spare buffers, and its ``step`` returns torques the caller owns.

Not a ``SteppedAlgorithm``: those flatten their gains to float vectors, and these gains carry the
leg's generated regressor kernel. A step from Python goes through numba's dispatch (a few µs);
the fused loop (``simulation.urdf_loop``) calls the same compiled step with none.

    generated = GeneratedLeg(UrdfLeg.from_urdf("thor_6dof.urdf"))
    gains = make_joint_space_adaptive_params(generated, columns, K_s, K_d, gamma)
    ctl = JointSpaceAdaptiveController(gains, q0, theta0, period_s=1e-3)
    tau = ctl.step(q, dq, qd, dqd, ddqd)                               # [N·m], a new array
"""

from __future__ import annotations

import numpy as np

from adaptleg.compiled import spare_state
from adaptleg.control import gain_checks
from adaptleg.control.joint_laws import URDF_LAWS, law_columns
from adaptleg.control.joint_space_adaptive import (
    JointSpaceAdaptiveParams,
    joint_space_initial_state,
)
from adaptleg.control.reference_model import gains_for_period
from adaptleg.errors import InvalidInputError


class UrdfLawController:
    """Any registered n-joint law (``control.joint_laws.URDF_LAWS``; the thesis's too).

    Args:
        gains: The law's gains; state: its initial state; period_s: the controller's period [s];
        joints: the joints' names (n of them; the law's logged columns are named by them).
    """

    def __init__(self, gains, state, period_s: float, joints) -> None:
        try:
            self.law = URDF_LAWS.of(gains)
        except ValueError as error:
            raise InvalidInputError(f"{type(self).__name__}: {error}") from None
        self.period_s = gain_checks.positive("period_s", period_s)
        gains = gain_checks.checked(gains, f"{type(self).__name__} gains.")  # as made, or since
        self.gains = gains_for_period(gains, self.period_s)
        self.joints = tuple(joints)
        self.n = len(self.joints)
        self._initial = spare_state(state)
        self.logged_columns = law_columns(self.law, self.joints, self._initial)
        self.reset()

    def reset(self) -> None:
        """Back to the initial state."""
        self._state = spare_state(self._initial)
        self._spare = spare_state(self._initial)

    @property
    def state(self):
        """A snapshot of the state after the last step (arrays are copies)."""
        return spare_state(self._state)

    def read(self, name: str):
        """One field of the state after the last step (a number, or a new array)."""
        if name not in type(self._state)._fields:
            raise InvalidInputError(
                f"{type(self).__name__}.read({name!r}): not a field of its state "
                f"(allowed: {', '.join(type(self._state)._fields)})"
            )
        value = getattr(self._state, name)
        return value.copy() if isinstance(value, np.ndarray) else value

    def logged(self) -> np.ndarray:
        """The law's logged values (``logged_columns``) of the last sample, from the state it
        used and the one it made (a new array)."""
        out = np.empty(len(self.logged_columns))
        self.law.logged_into(self.gains, self._spare, self._state, out)
        return out

    def step(self, q, dq, qd, dqd, ddqd) -> np.ndarray:
        """One sample: measured q [rad], q̇ [rad/s], desired q_d, q̇_d, q̈_d → τ [N·m] (n,)."""
        inputs = []
        for name, value in zip(("q", "dq", "qd", "dqd", "ddqd"), (q, dq, qd, dqd, ddqd),
                               strict=True):  # fmt: skip
            array = np.ascontiguousarray(value, dtype=float)
            if array.shape != (self.n,):
                raise InvalidInputError(f"{name}: expected shape ({self.n},), got {array.shape}")
            inputs.append(array)
        q, dq, qd, dqd, ddqd = inputs
        torques, new = self.law.step(self.gains, self._state, q, dq, qd, dqd, ddqd,
                                     self.period_s, self._spare)  # fmt: skip
        self._state, self._spare = new, self._state
        return torques.copy()


class JointSpaceAdaptiveController(UrdfLawController):
    """(3.65), (3.67) for n joints.

    Args:
        gains: ``make_joint_space_adaptive_params(...)``.
        q0, dq0: Joint angles [rad] and rates [rad/s] at t = 0 (q_r(0) = q0).
        theta0: θ(0), one per adapted column.
        period_s: The controller's period [s].
        joints: The joints' names (default ``joint_1`` …).
    """

    def __init__(self, gains: JointSpaceAdaptiveParams, q0, theta0, period_s: float,
                 dq0=None, joints=None) -> None:  # fmt: skip
        if not isinstance(gains, JointSpaceAdaptiveParams):
            raise InvalidInputError("gains: expected make_joint_space_adaptive_params(...)")
        n = gains.stiffness.size
        names = tuple(f"joint_{i + 1}" for i in range(n)) if joints is None else joints
        super().__init__(gains, joint_space_initial_state(gains, q0, theta0, dq0), period_s,
                         names)  # fmt: skip
