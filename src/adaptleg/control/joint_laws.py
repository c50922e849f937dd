"""The sagittal leg's joint-space laws by the class of their gains: what its loops run.

A ``JointLaw`` is what the fused sagittal loop (``simulation.sagittal_loop``) and the composed
one need of a law for the two joints (ankle, knee): its compiled step in the one signature of
every law (``adaptleg.control``) and the values it logs. The fused loop is compiled for each law
(``adaptleg.compiled.specialized``), so a law costs nothing for being a plug-in.

Adding a law is one module (gains and state NamedTuples, an initial state, the step, its logged
values), one ``register_sagittal_law(gains class, JointLaw(...))`` and a preset in
``sagittal_variants.SAGITTAL_CONTROLLERS`` that makes its gains and state from a scenario's
configuration (what ``controller = "name"`` runs, and ``adaptleg compare``). The thesis's law
is registered this way in ``sagittal_adaptive``.
"""

from __future__ import annotations

from typing import Any, NamedTuple

SAGITTAL_JOINTS = ("ankle", "knee")
# What every sagittal law logs, for the tracking metrics and figures: the reference it tracked
# at each sample (q_r, q̇_r; a law without a reference model logs q_d) and its torques.
REQUIRED_COLUMNS = tuple(
    (name.format(j=j), unit)
    for name, unit in (("qr_{j}_rad", "rad"), ("dqr_{j}_rad_per_s", "rad/s"),
                       ("torque_{j}_n_m", "N·m"))
    for j in SAGITTAL_JOINTS
)  # fmt: skip


class JointLaw(NamedTuple):
    """A sagittal joint-space law as its loops run it.

    Attributes:
        step: Compiled (gains, state, q, dq, qd, dqd, ddqd, dt, spare) → (u, new state): the
            two actuator forces u [N] (ankle, knee) from the measured q [rad], q̇ [rad/s] and
            the desired q_d, q̇_d, q̈_d (arrays of 2).
        logged_into: Compiled (gains, used, state, out): the logged values into ``out`` in the
            order of ``logged_columns``, from the state the last sample used and the one it made.
        logged_columns: (name, unit) of each logged value: ``REQUIRED_COLUMNS`` first, then any
            of the law's own (adapted parameters named ``theta_<i>``, which the figures plot).
    """

    step: Any
    logged_into: Any
    logged_columns: tuple[tuple[str, str], ...]

    @property
    def theta_names(self) -> tuple[str, ...]:
        """The logged adapted parameters."""
        return tuple(name for name, _ in self.logged_columns if name.startswith("theta_"))


_BY_GAINS: dict[type, JointLaw] = {}


def register_sagittal_law(gains_class: type, law: JointLaw) -> JointLaw:
    """Register ``law`` for gains of ``gains_class`` (each law has a gains class of its own)."""
    if gains_class in _BY_GAINS:
        raise ValueError(f"{gains_class.__name__} already belongs to another sagittal law")
    if law.logged_columns[: len(REQUIRED_COLUMNS)] != REQUIRED_COLUMNS:
        raise ValueError(
            f"a sagittal law logs {', '.join(n for n, _ in REQUIRED_COLUMNS)} first "
            f"(got {', '.join(n for n, _ in law.logged_columns[:6])})"
        )
    _BY_GAINS[gains_class] = law
    return law


def sagittal_law_of(gains) -> JointLaw:
    """The registered law whose gains ``gains`` are."""
    try:
        return _BY_GAINS[type(gains)]
    except KeyError:
        raise ValueError(
            f"{type(gains).__name__} is no registered sagittal law's gains "
            f"(registered: {', '.join(c.__name__ for c in _BY_GAINS)})"
        ) from None
