"""A URDF leg as a plant: M(q)·q̈ + h(q, q̇) = τ − friction, from its generated kernels.

State x = [q, q̇] (2n) [rad, rad/s]; actuation u = [strut forces [N], rotary torques [N·m]]
(``control.strut_allocation``), held over a step while τ = A(q)ᵀ·f + S·τ_rotary (3.13) moves
with the leg. M and h come from the leg's generated C (``GeneratedLeg.mass_and_bias``, for the
true inertial parameters π, payload included), then

    (M + diag(J_rotor))·q̈ = τ − h − b·q̇ − τ_c·sign q̇                      (3.14), generalized

solved by a Cholesky factorization in place (M is symmetric positive definite). The state's size
depends on the leg, so this plant carries its own array RK4 (the same stages as ``rk4``:
step k starts at t = k·dt, u held over the step) instead of ``rk4``'s tuples of a fixed size;
``Plant`` integrates it through ``integrate`` and the fused loop calls ``urdf_rk4_step``, so both
integrate the same to the bit.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.control.strut_allocation import ActuationMap, torques_from_actuation_into


class UrdfLegPlant(NamedTuple):
    """The true leg: its kernels, π and friction, and scratch arrays the steps reuse."""

    mass_and_bias: object  # GeneratedLeg.mass_and_bias
    actuation: ActuationMap  # u -> τ (its own scratch)
    inertial: np.ndarray  # π, 10 per body [kg, kg·m, kg·m²]
    rotor_inertia_kg_m2: np.ndarray  # J_rotor per joint, reflected
    viscous_n_m_s_per_rad: np.ndarray  # b per joint
    coulomb_n_m: np.ndarray  # τ_c per joint
    mass: np.ndarray  # (n, n) scratch
    bias: np.ndarray  # (n,) scratch
    stages: np.ndarray  # (5, 2n) scratch: k1..k4 and the stage's state

    @property
    def state_size(self) -> int:
        return 2 * self.bias.size

    def integrate(self, x: np.ndarray, actuation, first_step: int, dt: float, steps: int):
        """``steps`` RK4 steps in place on ``x`` with u = ``actuation`` held (``Plant``'s
        hook for plants with their own integrator)."""
        urdf_rk4_advance(self, x, np.asarray(actuation, dtype=float), first_step, dt, steps)


def make_urdf_leg_plant(generated, actuation: ActuationMap, inertial, rotor_inertia_kg_m2=None,
                        viscous_n_m_s_per_rad=None, coulomb_n_m=None):  # fmt: skip
    """The plant of the leg whose kernels are ``generated`` with inertial parameters π, driven
    through ``actuation`` (a map of its own: ``strut_allocation.make_actuation_map``)."""
    n = generated.n

    def per_joint(value):
        return np.zeros(n) if value is None else np.array(value, dtype=float).reshape(n)

    return UrdfLegPlant(generated.mass_and_bias, actuation, np.array(inertial, dtype=float),
                        per_joint(rotor_inertia_kg_m2), per_joint(viscous_n_m_s_per_rad),
                        per_joint(coulomb_n_m),
                        np.zeros((n, n)), np.zeros(n), np.zeros((5, 2 * n)))  # fmt: skip


@kernel
def _solve_spd_into(a, b):
    """b ← a⁻¹·b for symmetric positive definite a (Cholesky in place in a's lower triangle)."""
    n = b.size
    for j in range(n):
        d = a[j, j]
        for k in range(j):
            d -= a[j, k] * a[j, k]
        d = math.sqrt(d)
        a[j, j] = d
        for i in range(j + 1, n):
            s = a[i, j]
            for k in range(j):
                s -= a[i, k] * a[j, k]
            a[i, j] = s / d
    for i in range(n):  # L·y = b
        s = b[i]
        for k in range(i):
            s -= a[i, k] * b[k]
        b[i] = s / a[i, i]
    for i in range(n - 1, -1, -1):  # Lᵀ·x = y
        s = b[i]
        for k in range(i + 1, n):
            s -= a[k, i] * b[k]
        b[i] = s / a[i, i]


@kernel
def urdf_leg_derivative_into(plant, x, u, out):
    """ẋ = (q̇, q̈) of the plant at x for the actuation u, into ``out``."""
    n = u.size
    q, dq = x[:n], x[n:]
    tau = plant.actuation.torques
    torques_from_actuation_into(plant.actuation, q, u, tau)
    plant.mass_and_bias(q.ctypes.data, dq.ctypes.data, plant.inertial.ctypes.data,
                        plant.mass.ctypes.data, plant.bias.ctypes.data)  # fmt: skip
    rhs = out[n:]
    for i in range(n):
        friction = plant.viscous_n_m_s_per_rad[i] * dq[i]
        if dq[i] != 0.0:
            friction += plant.coulomb_n_m[i] * (1.0 if dq[i] > 0.0 else -1.0)
        rhs[i] = tau[i] - plant.bias[i] - friction
        plant.mass[i, i] += plant.rotor_inertia_kg_m2[i]
        out[i] = dq[i]
    _solve_spd_into(plant.mass, rhs)  # (M symmetric: CasADi's column-major is the same)


@kernel
def urdf_rk4_step(plant, x, u, dt):
    """One classical RK4 step in place on x with u held (``rk4``'s stages, on arrays)."""
    k = plant.stages
    stage = k[4]
    size = x.size
    h = 0.5 * dt
    urdf_leg_derivative_into(plant, x, u, k[0])
    for i in range(size):
        stage[i] = x[i] + h * k[0, i]
    urdf_leg_derivative_into(plant, stage, u, k[1])
    for i in range(size):
        stage[i] = x[i] + h * k[1, i]
    urdf_leg_derivative_into(plant, stage, u, k[2])
    for i in range(size):
        stage[i] = x[i] + dt * k[2, i]
    urdf_leg_derivative_into(plant, stage, u, k[3])
    for i in range(size):
        x[i] += dt / 6.0 * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])


@kernel
def urdf_rk4_advance(plant, x, u, first_step, dt, steps):
    """RK4 steps ``first_step`` … ``first_step + steps − 1`` (time-invariant: k only counts)."""
    for _ in range(first_step, first_step + steps):
        urdf_rk4_step(plant, x, u, dt)
