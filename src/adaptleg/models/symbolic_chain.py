"""Symbolic Lagrangian dynamics of a planar serial chain of revolute links (Appendix A).

The thesis derived its 2-DOF model in Matlab's symbolic toolbox (Appendix A); this is the same
derivation in sympy, for any number of links N:

* link i has length L_i (joint to joint, along its local +y), centre of mass (l_cmix, l_cmiy) in its
  frame, mass m_i and centroidal inertia J_i (docs/design.md E2); the chain starts at the world
  origin, joint angles are relative (θ_i = q_1 + … + q_i), gravity is −g·ŷ;
* K = Σ ½·m_i·|v_cmi|² + ½·J_i·θ̇_i², V = g·Σ m_i·y_cmi;  D = ∂²K/∂q̇² (3.10), C by the
  Christoffel form (3.11), G = ∂V/∂q (3.12).

Every expression is kept in a canonical form: polynomials in s_i = sin q_i, c_i = cos q_i (no c_i²,
which becomes 1 − s_i²), velocities and parameters. Canonical forms make "equal" decidable by
``expand(a − b) == 0``, and let ``symbolic_regressor`` read off W·θ coefficient by coefficient.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from adaptleg.errors import InvalidInputError


@dataclass(frozen=True)
class LinkSymbols:
    """Symbols of one link's geometry and inertia."""

    length: sp.Symbol
    com_x: sp.Symbol
    com_y: sp.Symbol
    mass: sp.Symbol
    inertia: sp.Symbol

    @property
    def inertial(self) -> tuple[sp.Symbol, ...]:
        """The symbols the adaptive controller treats as unknown (mass, centre of mass, J)."""
        return (self.inertia, self.mass, self.com_x, self.com_y)


@dataclass(frozen=True)
class PlanarChain:
    """The symbolic model of an N-link planar chain, canonical form (see module docstring).

    Attributes:
        q, dq, qrv, dqrv: Joint angles, velocities, velocity reference q_rv (3.36) and q̇_rv.
        sin_q, cos_q: The symbols s_i, c_i standing for sin q_i, cos q_i.
        links: Per-link symbols; gravity: g.
        kinetic_energy, potential_energy: K, V.
        mass_matrix, coriolis_matrix, gravity_vector: D, C (3.11), G.
        mass_matrix_rate: Ḋ = Σ_i ∂D/∂q_i·q̇_i.
        tip_position: End of the last link (the hip, for the leg) in the world frame.
    """

    q: tuple[sp.Symbol, ...]
    dq: tuple[sp.Symbol, ...]
    qrv: tuple[sp.Symbol, ...]
    dqrv: tuple[sp.Symbol, ...]
    sin_q: tuple[sp.Symbol, ...]
    cos_q: tuple[sp.Symbol, ...]
    links: tuple[LinkSymbols, ...]
    gravity: sp.Symbol
    kinetic_energy: sp.Expr
    potential_energy: sp.Expr
    mass_matrix: sp.Matrix
    coriolis_matrix: sp.Matrix
    gravity_vector: sp.Matrix
    mass_matrix_rate: sp.Matrix
    tip_position: sp.Matrix

    @property
    def n_links(self) -> int:
        """Number of links (= joints) N."""
        return len(self.q)

    @property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        """All physical parameters, the order numeric functions take them in:
        (L_i, l_cmix, l_cmiy, m_i, J_i for each link i), then g."""
        flat = [
            s
            for link in self.links
            for s in (link.length, link.com_x, link.com_y, link.mass, link.inertia)
        ]
        return (*flat, self.gravity)

    def trig_symbols(self) -> dict[sp.Symbol, sp.Expr]:
        """s_i → sin q_i, c_i → cos q_i, to leave the canonical form."""
        pairs = {s: sp.sin(q) for s, q in zip(self.sin_q, self.q)}
        pairs.update({c: sp.cos(q) for c, q in zip(self.cos_q, self.q)})
        return pairs

    def inverse_dynamics(self) -> sp.Matrix:
        """D(q)·q̇_rv + C(q, q̇)·q_rv + G(q), the right side of (3.38), canonical."""
        expr = self.mass_matrix * sp.Matrix(self.dqrv) + self.coriolis_matrix * sp.Matrix(self.qrv)
        expr += self.gravity_vector
        return expr.applyfunc(lambda e: canonical(e, self.sin_q, self.cos_q))



def _matrix_sum(terms, zero: sp.Matrix) -> sp.Matrix:
    """``zero + t1 + t2 + …`` of sympy matrices (what ``sum(terms, zero)`` does, typed)."""
    total = zero
    for term in terms:
        total = total + term
    return total

def canonical(expr: sp.Expr, sin_q, cos_q) -> sp.Expr:
    """Expand and replace every c_i^k (k ≥ 2) by c_i^(k mod 2)·(1 − s_i²)^(k // 2)."""
    expr = sp.expand(expr)
    for s, c in zip(sin_q, cos_q):
        if not expr.has(c):
            continue
        poly = sp.Poly(expr, c)
        expr = sp.expand(
            sp.Add(*(coeff * c ** (k % 2) * (1 - s**2) ** (k // 2) for (k,), coeff in poly.terms()))
        )
    return expr


def _rotation(s: sp.Expr, c: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[c, -s], [s, c]])


def _absolute_trig(sin_q, cos_q, upto: int) -> tuple[sp.Expr, sp.Expr]:
    """sin and cos of θ = q_1 + … + q_upto, by the angle-sum formulas (canonical form)."""
    s_abs, c_abs = sp.Integer(0), sp.Integer(1)
    for i in range(upto):
        s_abs, c_abs = s_abs * cos_q[i] + c_abs * sin_q[i], c_abs * cos_q[i] - s_abs * sin_q[i]
    return sp.expand(s_abs), sp.expand(c_abs)


def partial_q(expr, sin_q_i: sp.Symbol, cos_q_i: sp.Symbol):
    """∂expr/∂q_i through the canonical trig symbols: ∂s_i/∂q_i = c_i, ∂c_i/∂q_i = −s_i."""
    return sp.diff(expr, sin_q_i) * cos_q_i - sp.diff(expr, cos_q_i) * sin_q_i


def _energies(links, dq, sin_q, cos_q, g):
    """K, V and the chain's end point, link by link as in Appendix A (before canonical form)."""
    joint = sp.zeros(2, 1)
    kinetic = sp.Integer(0)
    potential = sp.Integer(0)
    for i, link in enumerate(links):
        rotation = _rotation(*_absolute_trig(sin_q, cos_q, i + 1))
        com = joint + rotation * sp.Matrix([link.com_x, link.com_y])
        v_com = _matrix_sum(
            (partial_q(com, sin_q[j], cos_q[j]) * dq[j] for j in range(len(links))), sp.zeros(2, 1)
        )
        omega = sum(dq[: i + 1])
        kinetic += sp.Rational(1, 2) * (link.mass * (v_com.T * v_com)[0] + link.inertia * omega**2)
        potential += g * link.mass * com[1]
        joint = joint + rotation * sp.Matrix([0, link.length])
    return kinetic, potential, joint


def _christoffel(d_mass, dq, n: int) -> sp.Matrix:
    """C_kj = Σ_i ½(∂D_kj/∂q_i + ∂D_ki/∂q_j − ∂D_ij/∂q_k)·q̇_i, (3.11); d_mass[i] = ∂D/∂q_i."""
    coriolis = sp.zeros(n, n)
    for k in range(n):
        for j in range(n):
            coriolis[k, j] = sum(
                sp.Rational(1, 2) * (d_mass[i][k, j] + d_mass[j][k, i] - d_mass[k][i, j]) * dq[i]
                for i in range(n)
            )
    return coriolis


@lru_cache(maxsize=8)
def derive_planar_chain(n_links: int) -> PlanarChain:
    """Derive D, C, G, K, V of an N-link planar chain by Lagrange's method (Appendix A).

    Raises:
        InvalidInputError: ``n_links`` is not an integer in [1, 6].
    """
    if not isinstance(n_links, int) or not 1 <= n_links <= 6:
        raise InvalidInputError(f"n_links = {n_links!r}: must be an integer in [1, 6]")
    n = n_links
    q, dq, qrv, dqrv, sin_q, cos_q = (
        sp.symbols(f"{name}1:{n + 1}", real=True) for name in ("q", "dq", "qrv", "dqrv", "s", "c")
    )
    g = sp.Symbol("g", positive=True)
    links = tuple(
        LinkSymbols(*sp.symbols(f"L{i} lcm{i}x lcm{i}y m{i} J{i}", real=True))
        for i in range(1, n + 1)
    )

    def canon(expr):
        return canonical(expr, sin_q, cos_q)

    kinetic, potential, tip = _energies(links, dq, sin_q, cos_q, g)
    kinetic, potential = canon(kinetic), canon(potential)
    mass = sp.hessian(kinetic, dq).applyfunc(canon)  # D = ∂²K/∂q̇², (3.10)
    d_mass = [mass.applyfunc(lambda e, i=i: partial_q(e, sin_q[i], cos_q[i])) for i in range(n)]
    rate = _matrix_sum((d_mass[i] * dq[i] for i in range(n)), sp.zeros(n, n))
    return PlanarChain(
        q=q,
        dq=dq,
        qrv=qrv,
        dqrv=dqrv,
        sin_q=sin_q,
        cos_q=cos_q,
        links=links,
        gravity=g,
        kinetic_energy=kinetic,
        potential_energy=potential,
        mass_matrix=mass,
        coriolis_matrix=_christoffel(d_mass, dq, n).applyfunc(canon),
        gravity_vector=sp.Matrix(
            [canon(partial_q(potential, sin_q[k], cos_q[k])) for k in range(n)]
        ),
        mass_matrix_rate=rate.applyfunc(canon),
        tip_position=tip.applyfunc(sp.expand),
    )
