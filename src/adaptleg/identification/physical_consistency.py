"""Whether identified base parameters can belong to a physical leg.

A physical body has a positive definite pseudo-inertia

    J = [[½·tr(I)·𝟙 − I, h], [hᵀ, m]]                                   (Wensing et al. 2017)

(m > 0, and an inertia about the body's origin I = Σ m·(|r|²𝟙 − r·rᵀ) of some mass
distribution: the triangle inequalities and more); a joint's rotor inertia, viscous and Coulomb
coefficients are ≥ 0. Base parameters fold several bodies together, so they are not checked
directly: ``physical_parameters`` searches the physical legs for the one whose base parameters
are nearest the identified ones, in units of their σ. Each body is written by the Cholesky
factor of its pseudo-inertia, J = L·Lᵀ, so that every candidate is physical (the
parameterization of Rucker and Wensing 2022, without their logarithm), each coefficient is
bounded at 0, and scipy's least squares starts from the CAD; a weak pull towards the CAD
chooses among the many full sets with the same base parameters. The identified parameters are
physically consistent when that leg's base parameters lie within ``CONSISTENT_SIGMAS`` of every
identified one.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.optimize

from adaptleg.models.base_parameters import BaseParameters
from adaptleg.models.identified_file import EXTRA_NAMES
from adaptleg.models.urdf_leg import BODY_PARAMETER_NAMES

PARAMETERS_PER_BODY = len(BODY_PARAMETER_NAMES)
CONSISTENT_SIGMAS = 3.0
PULL_TO_CAD = 1e-3  # the pull's weight, per parameter scale, against one σ of misfit
# The scale of a parameter the pull measures it in, for a body of mass m [kg]: its mass
# m, its first moments m·(0.1 m), its inertias m·(0.1 m)² (a leg's bodies are ~0.1-0.4 m); and
# a joint's rotor inertia 1e-3 kg·m² (a reflected motor), viscous 1 N·m·s/rad, Coulomb 1 N·m.
BODY_LENGTH_M = 0.1
EXTRA_SCALES = (1e-3, 1.0, 1.0)
# Below this fraction of its scale a base parameter is not resolved, whatever its σ says: a
# 1 kHz log's sampling alone biases the noise-free thor_sagittal run's ankle viscous
# coefficient by −8.5e-4 N·m·s/rad.
RESOLUTION = 1e-3


class PhysicalFit(NamedTuple):
    """The physical leg nearest the identified base parameters."""

    full: np.ndarray  # its full parameters
    worst_sigmas: float  # max |its base parameter − identified| / tolerance
    worst: int  # which base parameter that is


def base_map(base: BaseParameters, columns: int) -> np.ndarray:
    """A with π_b = A·π (``BaseParameters.of`` as a matrix)."""
    a = np.zeros((base.count, columns))
    a[np.arange(base.count), base.independent] = 1.0
    a[:, base.dependent] = base.folding
    return a


def parameter_scales(cad: np.ndarray, joints: int) -> np.ndarray:
    """Each full parameter's scale (module constants), from the CAD's masses."""
    bodies = (cad.size - 3 * joints) // PARAMETERS_PER_BODY
    masses = np.maximum(np.abs(cad[: bodies * PARAMETERS_PER_BODY: PARAMETERS_PER_BODY]), 1e-3)
    per_body = np.array([1.0, *[BODY_LENGTH_M] * 3, *[BODY_LENGTH_M**2] * 6])
    return np.concatenate([np.outer(masses, per_body).ravel(), np.tile(EXTRA_SCALES, joints)])


def physical_parameters(base: BaseParameters, identified: np.ndarray, std: np.ndarray,
                        cad: np.ndarray, joints: int) -> PhysicalFit:  # fmt: skip
    """The physical leg whose base parameters are nearest ``identified`` (each within its σ,
    or ``RESOLUTION`` of its scale), started from and pulled towards the ``cad`` (module
    docstring). ``cad`` must be physical."""
    a = base_map(base, cad.size)
    scales = parameter_scales(cad, joints)
    tolerance = np.maximum(std, RESOLUTION * scales[base.independent])
    bodies = (cad.size - 3 * joints) // PARAMETERS_PER_BODY
    lower = np.tril_indices(4)

    def full(x: np.ndarray) -> np.ndarray:
        out = np.empty(cad.size)
        for b in range(bodies):
            factor = np.zeros((4, 4))
            factor[lower] = x[10 * b:10 * b + 10]
            out[10 * b:10 * b + 10] = body_parameters(factor @ factor.T)
        out[10 * bodies:] = x[10 * bodies:]
        return out

    def residuals(x: np.ndarray) -> np.ndarray:
        pi = full(x)
        return np.concatenate([(a @ pi - identified) / tolerance,
                               PULL_TO_CAD * (pi - cad) / scales])  # fmt: skip

    start = np.concatenate([
        *(np.linalg.cholesky(pseudo_inertia(cad[10 * b:10 * b + 10]))[lower]
          for b in range(bodies)), np.maximum(cad[10 * bodies:], 0.0)])  # fmt: skip
    low = np.concatenate([np.full(10 * bodies, -np.inf), np.zeros(3 * joints)])
    found = scipy.optimize.least_squares(residuals, start, bounds=(low, np.inf), x_scale="jac")
    pi = full(found.x)
    misfit = np.abs(a @ pi - identified) / tolerance
    return PhysicalFit(pi, float(np.max(misfit)), int(np.argmax(misfit)))


def body_parameters(j: np.ndarray) -> np.ndarray:
    """One body's 10 parameters from its pseudo-inertia J (``pseudo_inertia``'s inverse)."""
    sigma = j[:3, :3]
    inertia = np.trace(sigma) * np.eye(3) - sigma
    return np.array([j[3, 3], *j[:3, 3], inertia[0, 0], inertia[0, 1], inertia[1, 1],
                     inertia[0, 2], inertia[1, 2], inertia[2, 2]])  # fmt: skip


def pseudo_inertia(body: np.ndarray) -> np.ndarray:
    """J of one body's 10 parameters (m, h, I about its origin, Pinocchio's order)."""
    m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = body
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    out = np.empty((4, 4))
    out[:3, :3] = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    out[:3, 3] = out[3, :3] = (hx, hy, hz)
    out[3, 3] = m
    return out


def violations(full: np.ndarray, joints: tuple[str, ...]) -> list[str]:
    """What in ``full`` no physical leg has, one line each (empty: physically consistent)."""
    n = len(joints)
    bodies = (full.size - 3 * n) // PARAMETERS_PER_BODY
    found = []
    for b in range(bodies):
        body = full[b * PARAMETERS_PER_BODY:(b + 1) * PARAMETERS_PER_BODY]
        smallest = float(np.linalg.eigvalsh(pseudo_inertia(body))[0])
        if body[0] <= 0.0:
            found.append(f"{joints[b]}'s body: mass {body[0]:.4g} kg (allowed: above 0)")
        elif smallest <= 0.0:
            found.append(f"{joints[b]}'s body: pseudo-inertia's smallest eigenvalue "
                         f"{smallest:.3g} kg·m² (allowed: above 0, a mass distribution's)")
    extras = full[bodies * PARAMETERS_PER_BODY:].reshape(n, 3)
    for j in range(n):
        for k, name in enumerate(EXTRA_NAMES):
            if extras[j, k] < 0.0:
                found.append(f"{joints[j]}: {name} {extras[j, k]:.3g} (allowed: at least 0)")
    return found
