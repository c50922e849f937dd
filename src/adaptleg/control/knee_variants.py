"""The controllers a knee scenario can run (``controller=...``), for comparison.

Each is a preset of ``KNEE_CONTROLLERS``: the gains and initial state of a registered knee law
(``control.joint_laws.KNEE_LAWS``) from the scenario's configuration. These run the thesis's law
(``knee_adaptive_step``) with the scenario's K1, K2, λ_p and reference model
(``thesis_knee_variant``):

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

from adaptleg.control import gain_checks
from adaptleg.control.joint_laws import ControllerSetup
from adaptleg.control.knee_adaptive import knee_initial_state
from adaptleg.models.parameters import KneeModelParameters
from adaptleg.registry import Registry


def knee_theta_star(model: KneeModelParameters, gravity_m_per_s2: float) -> np.ndarray:
    """θ* of (5.19)–(5.21) of a knee model (5.7) (``models.knee_model.knee_model_of_thigh``
    makes one of a thigh, its payload folded in): J about the knee."""
    weight = model.mass_kg * gravity_m_per_s2
    return np.array([weight * model.com_x_m, -weight * model.com_y_m, model.inertia_kg_m2])


# name -> preset(gains, θ(0), q2(0), model, g) -> ControllerSetup: what ``controller = NAME``
# runs. gains: the thesis's law's ``KneeAdaptiveParams`` of the scenario's configuration (its K1,
# K2, λ_p and reference model; a law of its own may take them or not); θ(0): the configuration's;
# model: the simulated thigh's ``KneeModelParameters`` (only ``ideal`` reads it).
KNEE_CONTROLLERS: Registry[Callable[..., ControllerSetup]] = Registry(
    "knee controller (the knee law has three base parameters; the reduced laws are for the "
    "sagittal scenarios)"
)


def knee_controller_setup(name: str, gains, theta0, q0: float, model,
                          gravity_m_per_s2: float) -> ControllerSetup:  # fmt: skip
    """The gains and initial state of controller ``name`` (a name of ``KNEE_CONTROLLERS``).

    Raises:
        ConfigurationError: A controller this law does not have (the registered ones are listed).
        InvalidInputError: Gains the preset made that break their class's rules.
    """
    preset = KNEE_CONTROLLERS.get(name)
    setup = preset(gains, np.asarray(theta0, dtype=float), float(q0), model, gravity_m_per_s2)
    return setup._replace(gains=gain_checks.checked(setup.gains, f"controller {name!r} gains."))


def thesis_knee_variant(name: str):
    """Register a variant of the thesis's knee law under ``name``: the decorated
    ``variant(Γ, θ(0), model, g) -> (Γ, θ(0))`` chooses what it adapts and where it starts."""

    def register(variant: Callable[..., tuple[np.ndarray, np.ndarray]]):
        def preset(gains, theta0, q0, model, gravity_m_per_s2) -> ControllerSetup:
            gamma, start = variant(gains.adaptation_gain, theta0, model, gravity_m_per_s2)
            # (its gains are checked with every preset's: ``knee_controller_setup``)
            return ControllerSetup(gains._replace(adaptation_gain=gamma),
                                   knee_initial_state(q0, start))  # fmt: skip

        KNEE_CONTROLLERS.register(name)(preset)
        return variant

    return register


_ZERO = np.zeros(3)


@thesis_knee_variant("adaptive")
def _adaptive(gamma, theta0, model, gravity_m_per_s2):
    return gamma, theta0


@thesis_knee_variant("pd")
def _pd(gamma, theta0, model, gravity_m_per_s2):
    return _ZERO, _ZERO


@thesis_knee_variant("computed-torque")
def _computed_torque(gamma, theta0, model, gravity_m_per_s2):
    return _ZERO, theta0


@thesis_knee_variant("ideal")
def _ideal(gamma, theta0, model, gravity_m_per_s2):
    return _ZERO, knee_theta_star(model, gravity_m_per_s2)
