"""The force controllers of chapter 4 by name: what the force rigs run, log and plot.

A ``ForceLaw`` is everything a force-rig run needs of a controller: its gains from the
configuration's ``gains.*`` keys, its state holding the start, the actuator sign its convention
needs (docs/design.md E7, E13), and two compiled kernels — one sample of the law, and the values
of its state the run logs, declared with their names and units. Adding a force controller is one
``FORCE_CONTROLLERS.register(name)(ForceLaw(...))``; ``force_law_step`` and ``force_law_logged``
dispatch to it by the class of its gains when the loop is compiled (no integer kinds, no branch
per law in the loop).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple

from adaptleg.compiled import compiled_overload, kernel
from adaptleg.control.force_adppi import (
    ADPPIParams,
    adppi_initial_state,
    adppi_step,
    make_adppi_params,
)
from adaptleg.control.force_mrac import MRACParams, make_mrac_params, mrac_initial_state, mrac_step
from adaptleg.control.force_pi import (
    ForcePIParams,
    force_pi_initial_state,
    force_pi_step,
    make_force_pi_params,
)
from adaptleg.registry import Registry

_NO_LIMITS = (-math.inf, math.inf)  # the drive limits the current (the thesis had no software one)


class ForceLaw(NamedTuple):
    """A force controller as the force rigs run it.

    Attributes:
        gains_from_config: config → its gains (reads the ``gains.*`` keys it declares).
        holding_state: (gains, counts at the start, output holding the start force) → the
            state the law starts from, in equilibrium as the thesis's runs did.
        command_sign: The drive's sign for this law's convention (−1: PI, MRAC; +1: ADP-PI).
        step: The law's compiled step, in the one signature of every law (``adaptleg.control``):
            (gains, state, measured, desired, dt, spare) → (output, new state).
        logged: Compiled (state) → a tuple of floats, the values of ``logged_columns``.
        logged_columns: (signal name, unit, axis label) of each logged value.
    """

    gains_from_config: Callable[[dict], Any]
    holding_state: Callable[[Any, float, float], Any]
    command_sign: float
    step: Any
    logged: Any
    logged_columns: tuple[tuple[str, str, str], ...]


FORCE_CONTROLLERS: Registry[ForceLaw] = Registry("force controller")
_BY_GAINS: dict[type, ForceLaw] = {}


def register_force_law(name: str, gains_class: type, law: ForceLaw) -> ForceLaw:
    """Register ``law`` under ``name``; its gains are of ``gains_class``, which the compiled
    dispatch goes by, so each law has a gains class of its own."""
    if gains_class in _BY_GAINS:
        raise ValueError(f"{gains_class.__name__} already belongs to another force law")
    FORCE_CONTROLLERS.register(name)(law)
    _BY_GAINS[gains_class] = law
    return law


def force_law_step(gains, state, measured, desired, dt, spare) -> tuple:
    """One sample of the law whose gains these are: (output, new state) (compiled only)."""
    raise NotImplementedError("called from compiled code only")


def force_law_logged(gains, state) -> tuple:
    """The logged values of the law whose gains these are (compiled only)."""
    raise NotImplementedError("called from compiled code only")


def _law_of(gains) -> ForceLaw | None:
    return _BY_GAINS.get(getattr(gains, "instance_class", None))  # type: ignore[arg-type]


@compiled_overload(force_law_step)
def _force_law_step(gains, state, measured, desired, dt, spare):
    law = _law_of(gains)
    if law is None:
        return None
    step = law.step

    def impl(gains, state, measured, desired, dt, spare):
        return step(gains, state, measured, desired, dt, spare)

    return impl


@compiled_overload(force_law_logged)
def _force_law_logged(gains, state):
    law = _law_of(gains)
    if law is None:
        return None
    logged = law.logged

    def impl(gains, state):
        return logged(state)

    return impl


# --- PI / gain-scheduled PI (4.1)–(4.2), (5.41)–(5.42) ---------------------------------------


@kernel(inline="always")
def _pi_logged(state):
    return (state.integral,)


def _pi_gains(config: dict):
    return make_force_pi_params(
        config["gains.kp"], config["gains.ki"], kp_slope=config["gains.kp_slope"],
        kp_max=config["gains.kp_max"], output_limits=_NO_LIMITS,
    )  # fmt: skip


def _pi_holding(gains, counts0: float, output0: float):
    return force_pi_initial_state()._replace(integral=output0 / gains.ki)


# --- direct MRAC (4.3)–(4.18) -------------------------------------------------------------------


@kernel(inline="always")
def _mrac_logged(state):
    return (state.theta_x, state.theta_r, state.reference)


def _mrac_gains(config: dict):
    return make_mrac_params(
        config["gains.a_m"], config["gains.b_m"], config["gains.gamma_x"],
        config["gains.gamma_r"], sign_b=-1.0, output_limits=_NO_LIMITS,
    )  # fmt: skip


def _mrac_holding(gains, counts0: float, output0: float):
    return mrac_initial_state(counts0)


# --- ADP-PI (4.19)–(4.38) -----------------------------------------------------------------------


@kernel(inline="always")
def _adppi_logged(state):
    w2 = state.w_hat[1] if state.w_hat.size > 1 else 0.0
    return (state.k_hat[0], state.k_hat[1], state.w_hat[0], w2)


def _adppi_gains(config: dict):
    return make_adppi_params(
        config["gains.kp"], config["gains.ki"], a=config["gains.a"], b=config["gains.b"],
        gamma_k=config["gains.gamma_k"], gamma_w=config["gains.gamma_w"],
        phi_poly=config["gains.phi_poly"], phi_sine_rad_per_s=config["gains.phi_sine_rad_per_s"],
        k_bounds=config["gains.k_bounds"], output_limits=_NO_LIMITS,
    )  # fmt: skip


def _adppi_holding(gains, counts0: float, output0: float):
    # ADP-PI's holding current comes from its integral state: u = −k_I·x_I at zero error.
    integral0 = -output0 / gains.ki
    state = adppi_initial_state(gains, counts0)._replace(integral=integral0)
    state.reference[1] = integral0
    return state


register_force_law("PI", ForcePIParams, ForceLaw(
    _pi_gains, _pi_holding, -1.0, force_pi_step, _pi_logged,
    (("integral_counts_s", "counts·s", "∫e_f [counts·s]"),),
))  # fmt: skip
register_force_law("MRAC", MRACParams, ForceLaw(
    _mrac_gains, _mrac_holding, -1.0, mrac_step, _mrac_logged,
    (("theta_x", "-", "θ_x"), ("theta_r", "-", "θ_r"),
     ("reference_counts", "counts", "x_r [counts]")),
))  # fmt: skip
register_force_law("ADP-PI", ADPPIParams, ForceLaw(
    _adppi_gains, _adppi_holding, 1.0, adppi_step, _adppi_logged,
    (("k_hat_1", "-", "K̂1"), ("k_hat_2", "-", "K̂2"), ("w_hat_1", "-", "Ŵ1"),
     ("w_hat_2", "-", "Ŵ2")),
))  # fmt: skip


@kernel
def force_law_sample(gains, state, measured, desired, dt, spare) -> tuple:
    """``force_law_step`` callable from Python: (output, new state) of one sample."""
    return force_law_step(gains, state, measured, desired, dt, spare)


@kernel
def force_law_values(gains, state) -> tuple:
    """``force_law_logged`` callable from Python: the law's logged values."""
    return force_law_logged(gains, state)
