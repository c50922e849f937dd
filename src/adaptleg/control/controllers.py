"""The thesis's controllers as objects: what a notebook or a hardware host holds.

Each owns its gains (a private copy), its state and buffers, and its period, and its ``step``
takes the measurements by name and returns values the caller owns — never a buffer a later step
overwrites (docs/design.md, section 4). ``state`` is a snapshot, ``reset()`` starts again. The
gains come from each law's ``make_*_params``, and are checked again here by the same rule table
(``gain_checks``), so gains changed since meet the same rules; underneath runs the same compiled
step as the simulator's loops.

    leg = adaptleg.SagittalLeg.thor()
    ctl = SagittalAdaptiveController(make_sagittal_adaptive_params(leg.parameters),
                                     q0=[0.0, -0.1], theta0=0.5 * leg.theta_star(), period_s=1e-3)
    forces = ctl.step(q, dq, qd, dqd, ddqd)                       # u [N], a new array every step
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from adaptleg.compiled import flat_function
from adaptleg.control import gain_checks
from adaptleg.control.ankle_pid import AnklePIDParams, ankle_pid_initial_state, ankle_pid_step
from adaptleg.control.force_adppi import ADPPIParams, adppi_initial_state, adppi_step
from adaptleg.control.force_mrac import MRACParams, mrac_initial_state, mrac_step
from adaptleg.control.force_pi import ForcePIParams, force_pi_initial_state, force_pi_step
from adaptleg.control.joint_laws import (
    KNEE_JOINTS,
    KNEE_LAWS,
    SAGITTAL_JOINTS,
    SAGITTAL_LAWS,
    LawRegistry,
    law_columns,
)
from adaptleg.control.knee_adaptive import KneeAdaptiveParams, knee_initial_state
from adaptleg.control.reference_model import gains_for_period
from adaptleg.control.sagittal_adaptive import SagittalAdaptiveParams, sagittal_initial_state
from adaptleg.control.stepped import SteppedAlgorithm
from adaptleg.errors import InvalidInputError

_JOINTS = np.zeros(2)


class JointLawController(SteppedAlgorithm):
    """Any registered joint-space law of one family (``control.joint_laws``) as an object.

    Subclasses set ``LAWS`` (the family's registry), ``JOINTS``, ``INPUTS`` and
    ``EXAMPLE_INPUTS``, and a ``step`` with the family's inputs.

    Args:
        gains: The law's gains; state: its initial state (what the family's presets make);
            period_s: the controller's period [s].
    """

    LAWS: ClassVar[LawRegistry]
    JOINTS: ClassVar[tuple[str, ...]]
    EXAMPLE_INPUTS: ClassVar[tuple]
    GAINS: Any = None  # any registered law's; an object of one law sets its gains' class
    _logged_into = None  # compiled when first asked for (most users never log)

    def __init__(self, gains, state, period_s: float) -> None:
        self._start(gains, lambda: state, period_s)

    def _start(self, gains, make_state, period_s: float) -> None:
        if self.GAINS is not None:
            self._check_gains_class(gains)
        try:
            self.law = self.LAWS.of(gains)
        except ValueError as error:
            raise InvalidInputError(f"{type(self).__name__}: {error}") from None
        self.STEP, self.GAINS = self.law.step, type(gains)
        super().__init__(gains, make_state, period_s, self.EXAMPLE_INPUTS)
        self.logged_columns = law_columns(self.law, self.JOINTS, self._initial)
        self._logged = np.empty(len(self.logged_columns))

    def _prepared(self, gains):
        return gains_for_period(gains, self._period_s)  # a reference's transition, once

    def logged(self) -> np.ndarray:
        """The law's logged values (``logged_columns``) of the last sample: from the state it
        used and the one it made (a new array)."""
        if self._logged_into is None:
            self._logged_into = flat_function(
                self.law.logged_into, (self._gains_layout, self._layout, self._layout),
                (self._logged,),
            )  # fmt: skip
        # after a step the spare vector holds the state it started from, intact
        self._logged_into(self._gains_vector, self._spare_vector, self._state_vector,
                          self._logged)  # fmt: skip
        return self._logged.copy()


class SagittalLawController(JointLawController):
    """A sagittal law (``SAGITTAL_LAWS``; the thesis's or one registered) as an object."""

    LAWS, JOINTS = SAGITTAL_LAWS, SAGITTAL_JOINTS
    INPUTS = ("q", "dq", "qd", "dqd", "ddqd")
    EXAMPLE_INPUTS = (_JOINTS,) * 5

    def step(self, q, dq, qd, dqd, ddqd) -> np.ndarray:
        """One sample: measured q [rad], q̇ [rad/s], desired q_d, q̇_d, q̈_d → forces u [N] (2,)."""
        return self._advance((q, dq, qd, dqd, ddqd))


class SagittalAdaptiveController(SagittalLawController):
    """The adaptive impedance controller (3.65), (3.67) of the 2-DOF leg (or a variant's gains).

    Args:
        gains: ``make_sagittal_adaptive_params(...)`` (a mapped variant adapts its n parameters).
        q0, dq0: Joint angles [rad] and rates [rad/s] at t = 0 (q_r(0) = q0).
        theta0: θ(0), as many entries as ``gains.adaptation_gain``.
        period_s: The controller's period [s].
    """

    GAINS = SagittalAdaptiveParams

    def __init__(self, gains, q0, theta0, period_s: float, dq0=(0.0, 0.0)) -> None:
        def make_state():
            size = np.size(gains.adaptation_gain)
            return sagittal_initial_state(q0, theta0, dq0, theta_size=size)

        self._start(gains, make_state, period_s)


class KneeLawController(JointLawController):
    """A knee law (``KNEE_LAWS``; the thesis's or one registered) as an object, φ = q1 + q2."""

    LAWS, JOINTS = KNEE_LAWS, KNEE_JOINTS
    INPUTS = ("q1", "q2", "dq1", "dq2", "knee_velocity", "qd", "dqd", "ddqd")
    EXAMPLE_INPUTS = (0.0, 0.0, 0.0, 0.0, _JOINTS, 0.0, 0.0, 0.0)
    _reference_between = None  # compiled when first asked for

    def step(self, q1, q2, dq1, dq2, qd, dqd, ddqd, knee_velocity=_JOINTS) -> float:
        """One sample: ankle and knee angles [rad] and rates [rad/s], the desired knee angle and
        its derivatives, the knee's velocity v_K [m/s] (only a law that uses it) → F_A [N]."""
        return self._advance((q1, q2, dq1, dq2, knee_velocity, qd, dqd, ddqd))

    def reference_between(self, qd: float, dqd: float, ddqd: float,
                          elapsed_s: float) -> tuple[float, float]:  # fmt: skip
        """(q_r, q̇_r) ``elapsed_s`` after the last sample, whose desired values were
        ``qd``, ``dqd``, ``ddqd`` (``JointLaw.reference_between``)."""
        if self._reference_between is None:  # compiled when first asked for
            self._reference_between = flat_function(
                self.law.reference_between, (self._gains_layout, self._layout), (0.0,) * 4
            )
        return self._reference_between(self._gains_vector, self._spare_vector, qd, dqd, ddqd,
                                       elapsed_s)  # fmt: skip


class KneeAdaptiveController(KneeLawController):
    """The knee's adaptive torque controller (5.22)–(5.28), φ = q1 + q2.

    Args:
        gains: ``make_knee_adaptive_params(...)``; q0: q2(0) [rad]; theta0: (θ1, θ2, θ3)(0);
        period_s: The controller's period [s]; dq0: q̇2(0) [rad/s].
    """

    GAINS = KneeAdaptiveParams

    def __init__(self, gains, q0: float, theta0, period_s: float, dq0: float = 0.0) -> None:
        q0, dq0 = gain_checks.finite("q0", q0), gain_checks.finite("dq0", dq0)
        self._start(gains, lambda: knee_initial_state(q0, theta0, dq0), period_s)


class ForcePIController(SteppedAlgorithm):
    """The (gain-scheduled) PI force loop (4.1)–(4.2), (5.41)–(5.42), output-limited."""

    STEP = staticmethod(force_pi_step)
    GAINS = ForcePIParams
    INPUTS = ("measured", "desired")

    def __init__(self, gains, period_s: float, state=None) -> None:
        """``state``: a ``ForcePIState`` to start from (default: zero integral and output)."""
        start = force_pi_initial_state if state is None else (lambda: state)
        super().__init__(gains, start, period_s, (0.0, 0.0))

    def step(self, measured, desired) -> float:
        """One sample: measured and desired force (the gains' unit, e.g. counts) → current [A]."""
        return self._advance((measured, desired))


class ForceMRACController(SteppedAlgorithm):
    """The direct MRAC force loop (4.3)–(4.18)."""

    STEP = staticmethod(mrac_step)
    GAINS = MRACParams
    INPUTS = ("measured", "desired")

    def __init__(self, gains, period_s: float, x0: float = 0.0) -> None:
        super().__init__(gains, lambda: mrac_initial_state(x0), period_s, (0.0, 0.0))

    def step(self, measured, desired) -> float:
        """One sample: measured and desired force → the command."""
        return self._advance((measured, desired))


class ForceADPPIController(SteppedAlgorithm):
    """The ADP-PI force loop (4.19)–(4.38)."""

    STEP = staticmethod(adppi_step)
    GAINS = ADPPIParams
    INPUTS = ("measured", "desired")

    def __init__(self, gains, period_s: float, x0: float = 0.0) -> None:
        super().__init__(gains, lambda: adppi_initial_state(gains, x0), period_s, (0.0, 0.0))

    def step(self, measured, desired) -> float:
        """One sample: measured and desired force → the command."""
        return self._advance((measured, desired))


class AnklePIDController(SteppedAlgorithm):
    """The ankle's pitch/roll PID (5.36) with the two-actuator mixing (5.37)."""

    STEP = staticmethod(ankle_pid_step)
    GAINS = AnklePIDParams
    INPUTS = ("q", "qd")

    def __init__(self, gains, period_s: float, state=None) -> None:
        """``state``: an ``AnklePIDState`` to start from (default: zero integrals)."""
        start = ankle_pid_initial_state if state is None else (lambda: state)
        super().__init__(gains, start, period_s, (_JOINTS, _JOINTS))

    def step(self, q, qd) -> np.ndarray:
        """One sample: measured and desired (pitch, roll) [rad] → motor currents [A] (2,)."""
        return self._advance((q, qd))
