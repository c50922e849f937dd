"""Whether identified base parameters can belong to a physical leg.

A physical body has a positive definite pseudo-inertia

    J = [[½·tr(I)·𝟙 − I, h], [hᵀ, m]]                                   (Wensing et al. 2017)

(m > 0, and an inertia about the body's origin I = Σ m·(|r|²𝟙 − r·rᵀ) of some mass
distribution: the triangle inequalities and more); a joint's rotor inertia, viscous and Coulomb
coefficients are ≥ 0. Base parameters fold several bodies together, so they are not checked
directly. J is affine in a body's parameters, so the question "is some physical leg within kσ
of every identified base parameter?" is convex, and ``physical_parameters`` answers it globally
by semidefinite programming:

    t* = min t   s.t.   |A·π − π̂_b| ≤ t·tol,   J_b(π) ⪰ 0 for every body,   extras ≥ 0

Its optimum is the least worst misfit, in units of each base parameter's tolerance (its σ, or
``RESOLUTION`` of its scale), that any physical leg achieves. t* ≤ ``CONSISTENT_SIGMAS`` shows
that one exists; t* above it shows that none does, to the solver's tolerance. (A semidefinite J
admits the limits of physical bodies, such as a point mass.) A second program then takes, among
the legs within t*, the one with the least squared misfits, with a weak pull towards the CAD
that chooses among the many full sets with the same base parameters: the leg the file holds.
Both are solved by Clarabel, an interior-point solver, through cvxpy.

(The first version was a local search from the CAD, over each body's Cholesky factor of J. On
the noise-free 6-joint log it reached the same 14.1σ as the program, more slowly
(benchmarks/README.md), and a local search cannot show that no physical leg exists.)
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from adaptleg.errors import AdaptLegError
from adaptleg.models.base_parameters import BaseParameters
from adaptleg.models.identified_file import EXTRA_NAMES
from adaptleg.models.urdf_leg import BODY_PARAMETER_NAMES

PARAMETERS_PER_BODY = len(BODY_PARAMETER_NAMES)
CONSISTENT_SIGMAS = 3.0
PULL_TO_CAD = 1e-3  # the pull's weight, per parameter scale, against one σ of misfit
# The second program's room above t*: Clarabel's optimum is exact to about 1e-8 relative, so
# asking for t* itself could make the second program infeasible by rounding.
T_SLACK = 1e-6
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
    worst_sigmas: float  # t*: no physical leg misses every base parameter by less
    worst: int  # the base parameter that leg misses most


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


def misfit_tolerance(base: BaseParameters, std: np.ndarray, cad: np.ndarray,
                     joints: int) -> np.ndarray:  # fmt: skip
    """What a base parameter's misfit is measured in: its σ, or ``RESOLUTION`` of its scale
    where that is larger."""
    return np.maximum(std, RESOLUTION * parameter_scales(cad, joints)[base.independent])


def physical_parameters(base: BaseParameters, identified: np.ndarray, std: np.ndarray,
                        cad: np.ndarray, joints: int) -> PhysicalFit:  # fmt: skip
    """The physical leg whose worst misfit to ``identified`` is least (each in its
    ``misfit_tolerance``), and among those the one of least squared misfits, pulled weakly
    towards the ``cad`` (module docstring).

    Raises:
        AdaptLegError: cvxpy is not installed, or the solver failed.
    """
    cp = _cvxpy()
    a = base_map(base, cad.size)
    scales = parameter_scales(cad, joints)
    tolerance = misfit_tolerance(base, std, cad, joints)
    bodies = (cad.size - 3 * joints) // PARAMETERS_PER_BODY
    z = cp.Variable(cad.size)  # π in its scales: the programs' numbers near 1
    pi = cp.multiply(scales, z)
    physical = [_pseudo_inertia_expression(cp, pi[PARAMETERS_PER_BODY * b:
                                                  PARAMETERS_PER_BODY * (b + 1)])
                / scales[PARAMETERS_PER_BODY * b] >> 0 for b in range(bodies)]  # fmt: skip
    physical.append(z[PARAMETERS_PER_BODY * bodies:] >= 0)
    misfit = cp.multiply(1.0 / tolerance, a @ pi - identified)
    t = cp.Variable()
    _solved(cp, cp.Problem(cp.Minimize(t), [*physical, cp.abs(misfit) <= t]))
    worst = float(np.asarray(t.value, dtype=float))
    pull = PULL_TO_CAD * (z - cad / scales)
    _solved(cp, cp.Problem(cp.Minimize(cp.sum_squares(misfit) + cp.sum_squares(pull)),
                           [*physical, cp.abs(misfit) <= worst * (1.0 + T_SLACK) + T_SLACK]))
    full = scales * np.asarray(z.value, dtype=float)
    return PhysicalFit(full, worst, int(np.argmax(np.abs(a @ full - identified) / tolerance)))


def _cvxpy():
    try:
        import cvxpy
    except ImportError:
        raise AdaptLegError("the physical check of an identification needs cvxpy and Clarabel: "
                            "pip install 'adaptleg[urdf]'") from None  # fmt: skip
    return cvxpy


def _solved(cp, problem) -> None:
    problem.solve(solver=cp.CLARABEL)
    if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
        raise AdaptLegError(f"the physical check's semidefinite program ended {problem.status} "
                            "(allowed: solved)")  # fmt: skip


def _pseudo_inertia_expression(cp, body):
    """``pseudo_inertia`` of one body's parameters as an affine cvxpy expression."""
    m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = (body[k] for k in range(PARAMETERS_PER_BODY))
    half = 0.5 * (ixx + iyy + izz)
    return cp.bmat([[half - ixx, -ixy, -ixz, hx],
                    [-ixy, half - iyy, -iyz, hy],
                    [-ixz, -iyz, half - izz, hz],
                    [hx, hy, hz, m]])  # fmt: skip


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
