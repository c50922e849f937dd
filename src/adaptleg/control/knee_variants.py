"""The controllers a hybrid scenario's knee can run (``controller=...``), for comparison.

All run through ``knee_adaptive_step`` with the scenario's K1, K2, λ_p and reference model:

* ``adaptive``: the thesis's law (5.22)–(5.28) from θ(0) of the configuration.
* ``pd``: no model — θ ≡ 0 and no adaptation: F_A = (−K1·e − K2·e_v)/f_m(q2).
* ``computed-torque``: (5.16) with the configuration's θ(0) (the CAD thigh with 20 lb), fixed.
* ``ideal``: (5.16) with the true θ* = (F_g·l_cm2x, −F_g·l_cm2y, J) (5.19)–(5.21) of the
  simulated thigh, payload and print included, fixed: the best this law can do while it
  neglects the shin (5.4.3).

The reduced laws of ``sagittal_variants`` have nothing to reduce here: θ has three entries, one
inertia and two gravity terms, all of them base parameters.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from adaptleg.models.knee_model import knee_model_of_thigh
from adaptleg.models.parameters import LinkParameters
from adaptleg.registry import Registry


def knee_theta_star(thigh: LinkParameters, gravity_m_per_s2: float) -> np.ndarray:
    """θ* of (5.19)–(5.21) for a thigh (payload folded in): J about the knee."""
    model = knee_model_of_thigh(thigh)
    weight = model.mass_kg * gravity_m_per_s2
    return np.array([weight * model.com_x_m, -weight * model.com_y_m, model.inertia_kg_m2])


# name -> setup(Γ, θ(0) of the configuration, thigh, g) -> (adaptation gains, θ(0))
KNEE_CONTROLLERS: Registry[Callable[..., tuple[np.ndarray, np.ndarray]]] = Registry(
    "knee controller (the knee law has three base parameters; the reduced laws are for the "
    "sagittal scenarios)"
)


def knee_controller_setup(name: str, adaptation_gain, theta0, thigh, gravity_m_per_s2: float):
    """(adaptation gains, θ(0)) of controller ``name`` (a name of ``KNEE_CONTROLLERS``).

    Raises:
        ConfigurationError: A controller this law does not have (the registered ones are listed).
    """
    setup = KNEE_CONTROLLERS.get(name)
    gamma, start = np.asarray(adaptation_gain, dtype=float), np.asarray(theta0, dtype=float)
    return setup(gamma, start, thigh, gravity_m_per_s2)


_ZERO = np.zeros(3)


@KNEE_CONTROLLERS.register("adaptive")
def _adaptive(gamma, theta0, thigh, gravity_m_per_s2):
    return gamma, theta0


@KNEE_CONTROLLERS.register("pd")
def _pd(gamma, theta0, thigh, gravity_m_per_s2):
    return _ZERO, _ZERO


@KNEE_CONTROLLERS.register("computed-torque")
def _computed_torque(gamma, theta0, thigh, gravity_m_per_s2):
    return _ZERO, theta0


@KNEE_CONTROLLERS.register("ideal")
def _ideal(gamma, theta0, thigh, gravity_m_per_s2):
    return _ZERO, knee_theta_star(thigh, gravity_m_per_s2)
