"""Whether identified base parameters can belong to a physical leg.

Base parameters fold several bodies' parameters together, so they are not checked directly:
``nearest_full_parameters`` finds the full parameters π nearest the CAD's (each in its own
scale) whose base combinations are the identified ones (a weighted minimum-norm correction,
exact for the fold's linear map), and ``violations`` checks them: each body's pseudo-inertia

    J = [[½·tr(I)·𝟙 − I, h], [hᵀ, m]]  positive definite                (Wensing et al. 2017)

(m > 0, and the inertia about the body's origin I = Σ m·(|r|²𝟙 − r·rᵀ) of some mass
distribution: the triangle inequalities and more), and each joint's rotor inertia, viscous and
Coulomb coefficients ≥ 0. Other full parameters give the same base ones: where the nearest is
not physical another may be (a semidefinite program would search them; not done here).
"""

from __future__ import annotations

import numpy as np

from adaptleg.models.base_parameters import BaseParameters
from adaptleg.models.identified_file import EXTRA_NAMES
from adaptleg.models.urdf_leg import BODY_PARAMETER_NAMES

PARAMETERS_PER_BODY = len(BODY_PARAMETER_NAMES)
# The scale of a parameter the correction measures it in, for a body of mass m [kg]: its mass
# m, its first moments m·(0.1 m), its inertias m·(0.1 m)² (a leg's bodies are ~0.1-0.4 m); and
# a joint's rotor inertia 1e-3 kg·m² (a reflected motor), viscous 1 N·m·s/rad, Coulomb 1 N·m.
BODY_LENGTH_M = 0.1
EXTRA_SCALES = (1e-3, 1.0, 1.0)
# Below this fraction of its scale a coefficient is not resolved: a 1 kHz log's sampling alone
# biases the noise-free thor_sagittal run's ankle viscous coefficient by −8.5e-4 N·m·s/rad.
RESOLUTION = 1e-3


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


def nearest_full_parameters(base: BaseParameters, identified: np.ndarray, cad: np.ndarray,
                            joints: int) -> np.ndarray:  # fmt: skip
    """The π nearest ``cad`` (in ``parameter_scales``) with A·π = ``identified``."""
    a = base_map(base, cad.size)
    scales = parameter_scales(cad, joints)
    correction = np.linalg.lstsq(a * scales, identified - a @ cad, rcond=None)[0]
    return cad + scales * correction


def pseudo_inertia(body: np.ndarray) -> np.ndarray:
    """J of one body's 10 parameters (m, h, I about its origin, Pinocchio's order)."""
    m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz = body
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    out = np.empty((4, 4))
    out[:3, :3] = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    out[:3, 3] = out[3, :3] = (hx, hy, hz)
    out[3, 3] = m
    return out


def violations(full: np.ndarray, joints: tuple[str, ...],
               uncertainty: np.ndarray | None = None) -> list[str]:  # fmt: skip
    """What in ``full`` no physical leg has, one line each (empty: physically consistent). A
    rotor inertia or friction coefficient is negative when below both −3·``uncertainty`` (its
    σ where it is a base parameter itself) and −``RESOLUTION`` of its scale."""
    uncertainty = np.zeros(full.size) if uncertainty is None else uncertainty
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
    start = bodies * PARAMETERS_PER_BODY
    extras = full[start:].reshape(n, 3)
    resolution = RESOLUTION * np.array(EXTRA_SCALES)
    allowed = np.maximum(3.0 * uncertainty[start:].reshape(n, 3), resolution)
    for j in range(n):
        for k, name in enumerate(EXTRA_NAMES):
            if extras[j, k] < -allowed[j, k]:
                found.append(f"{joints[j]}: {name} {extras[j, k]:.3g} (allowed: at least 0, "
                             f"or within {allowed[j, k]:.2g} of it: 3σ or the resolution)")
    return found
