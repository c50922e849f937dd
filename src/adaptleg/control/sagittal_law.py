"""The two forms of the sagittal law's W·θ: the thesis's 10 parameters, or a reduced θ = P·θ_p.

Which one a controller runs is a *type*, ``FullLaw`` or ``ReducedLaw``, so numba compiles each
form separately and the thesis's law carries no branch for the variants (a run-time flag cost
the 10 kHz sagittal loop 16 %).

    full:     τ = W·θ − K_s·e − K_d·e_v,          θ̇ = −Γ·Wᵀ·e_v            (3.65), (3.67)
    reduced:  τ = W·P·θ_p − K_s·e − K_d·e_v,      θ̇_p = −Γ_p·Pᵀ·Wᵀ·e_v      (sagittal_variants)
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptleg.compiled import compiled_overload, kernel
from adaptleg.models.regressor import THETA_SIZE


class FullLaw(NamedTuple):
    """The thesis's 10-parameter law."""


class ReducedLaw(NamedTuple):
    """θ = P·θ_p: ``parameter_map`` P has shape (10, n)."""

    parameter_map: np.ndarray


def torques_and_rates_into(law, stiffness, damping, gamma, w, theta, errors, tau, rate):
    """τ (3.65) and the adaptation rate (3.67) into ``tau`` and ``rate`` (compiled form below)."""
    raise NotImplementedError("called from compiled code only")


def theta_into(law, theta, out):
    """The thesis's 10 parameters of θ (θ itself, or P·θ_p) into ``out`` (compiled form below)."""
    raise NotImplementedError("called from compiled code only")


# Not ``inline="always"``: numba's IR-level inlining of this overload into the inlined step
# dropped the step's earlier writes to ``spare.reference`` whenever the spare state came from
# another call (a borrowed view, even a compiled identity function).
# tests/compiled/test_borrowed.py is the regression test.
#
# Sums run in locals, stored once: an array may alias another for all LLVM knows, so
# ``tau[i] +=`` stored and reloaded τ and W at every term.
@compiled_overload(torques_and_rates_into)
def _torques_and_rates(law, stiffness, damping, gamma, w, theta, errors, tau, rate):
    if getattr(law, "instance_class", None) is ReducedLaw:

        def reduced(law, stiffness, damping, gamma, w, theta, errors, tau, rate):
            p = law.parameter_map
            for i in range(2):
                total = -stiffness[i] * errors[i] - damping[i] * errors[2 + i]
                for j in range(THETA_SIZE):
                    mapped = 0.0
                    for k in range(theta.size):
                        mapped += p[j, k] * theta[k]
                    total += w[i, j] * mapped
                tau[i] = total
            for k in range(theta.size):
                total = 0.0
                for j in range(THETA_SIZE):
                    total += p[j, k] * (w[0, j] * errors[2] + w[1, j] * errors[3])
                rate[k] = -gamma[k] * total

        return reduced

    def full(law, stiffness, damping, gamma, w, theta, errors, tau, rate):
        full_torques_and_rates_into(stiffness, damping, gamma, w, theta, errors, tau, rate)

    return full


@kernel(inline="always")
def full_torques_and_rates_into(stiffness, damping, gamma, w, theta, errors, tau, rate):
    """``torques_and_rates_into`` of ``FullLaw``; the sagittal step runs it inline (numba
    compiles the overload as a function of its 8 arrays, and that call was 3 % of the loop)."""
    for i in range(2):
        total = -stiffness[i] * errors[i] - damping[i] * errors[2 + i]  # (3.65)
        for j in range(THETA_SIZE):
            total += w[i, j] * theta[j]
        tau[i] = total
    for j in range(THETA_SIZE):
        rate[j] = -gamma[j] * (w[0, j] * errors[2] + w[1, j] * errors[3])  # (3.67)


def is_full_law(law) -> bool:
    """True for ``FullLaw`` (compiled form below: a constant of the type, which the compiler
    folds into the branch that uses it)."""
    raise NotImplementedError("called from compiled code only")


@compiled_overload(is_full_law)
def _is_full_law(law):
    full = getattr(law, "instance_class", None) is FullLaw
    return lambda law: full


@compiled_overload(theta_into)
def _theta_into(law, theta, out):
    if getattr(law, "instance_class", None) is ReducedLaw:

        def reduced(law, theta, out):
            for j in range(THETA_SIZE):
                total = 0.0
                for k in range(theta.size):
                    total += law.parameter_map[j, k] * theta[k]
                out[j] = total

        return reduced

    def full(law, theta, out):
        for j in range(THETA_SIZE):
            out[j] = theta[j]

    return full


@kernel
def thesis_parameters(law, theta):
    """θ in the thesis's 10 parameters (θ itself, or P·θ_p), a new array (from Python)."""
    out = np.empty(THETA_SIZE)
    theta_into(law, theta, out)
    return out
