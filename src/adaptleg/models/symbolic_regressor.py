"""Automatic reparameterization D·q̇_rv + C·q_rv + G = W·θ of a symbolic chain (3.38), (App. A).

The thesis factored its 2-DOF model by hand into 10 parameters and suggested (chapter 6) that
the factorization be automated for more joints. This does it for any ``PlanarChain``:

1. Expand each torque τ_k = (D·q̇_rv + C·q_rv + G)_k, canonical form, as a polynomial in the
   *inertial* unknowns (m_i, l_cmi, J_i); the link lengths L_i and g are known (CAD, physics).
   Each unknown monomial μ_j (e.g. m2·l_cm2x) gets a column w_j(state; L, g) with τ = Σ_j w_j·μ_j.
2. The columns are linearly dependent (docs/design.md E3). Order the monomials — second moments
   and inertias, then first moments m·l_cm, then masses — and keep the first linearly independent
   ones as the base columns (found by an exact rank test at random rational lengths and g).
3. Each dependent column is a combination of base columns, w_j = Σ_b x_bj·w_b, solved exactly;
   so τ = Σ_b w_b·θ_b with the base parameters θ_b = μ_b + Σ_j x_bj·μ_j.

For the 2-DOF leg this gives 6 base parameters (J1 + m1·|l_cm1|² + m2·L1², J2 + m2·|l_cm2|²,
m1·l_cm1x, m1·l_cm1y + m2·L1, m2·l_cm2x, m2·l_cm2y) where the thesis's hand factorization has 10.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import sympy as sp

from adaptleg.models.symbolic_chain import PlanarChain, derive_planar_chain


@dataclass(frozen=True)
class ChainRegressor:
    """W·θ of a chain: ``regressor`` (N × r, functions of the state, L and g) and ``theta`` (r)."""

    chain: PlanarChain
    regressor: sp.Matrix
    theta: sp.Matrix

    @property
    def size(self) -> int:
        """Number of base parameters r."""
        return self.theta.shape[0]


def _monomial_rank(monomial: sp.Expr, chain: PlanarChain) -> tuple[int, Any]:
    """Sort key: inertias and second moments first, first moments next, masses last."""
    inertias = {link.inertia for link in chain.links}
    coms = {s for link in chain.links for s in (link.com_x, link.com_y)}
    symbols = monomial.free_symbols
    if symbols & inertias:
        group = 0
    else:
        group = 2 - sp.Poly(monomial, *sorted(coms, key=str)).total_degree()
    return group, sp.default_sort_key(monomial)


def _columns(chain: PlanarChain) -> dict[sp.Expr, list[sp.Expr]]:
    """Unknown monomial μ → its column [w_1j, …, w_Nj] of τ = Σ_j w_j·μ_j."""
    unknowns = [s for link in chain.links for s in link.inertial]
    torques = chain.inverse_dynamics()
    columns: dict[sp.Expr, list[sp.Expr]] = {}
    for k in range(chain.n_links):
        for monom, coeff in sp.Poly(torques[k], *unknowns).terms():
            mu = sp.Mul(*(u**e for u, e in zip(unknowns, monom)))
            columns.setdefault(mu, [sp.Integer(0)] * chain.n_links)[k] = sp.expand(coeff)
    return columns


def _coefficient_matrix(chain: PlanarChain, columns: list[list[sp.Expr]]) -> sp.Matrix:
    """Rows (output k, state monomial), one column per unknown monomial; entries in (L, g)."""
    state = (*chain.sin_q, *chain.cos_q, *chain.dq, *chain.qrv, *chain.dqrv)
    rows: dict[tuple[int, tuple[int, ...]], dict[int, sp.Expr]] = {}
    for j, column in enumerate(columns):
        for k, entry in enumerate(column):
            if entry == 0:
                continue
            for monom, coeff in sp.Poly(entry, *state).terms():
                rows.setdefault((k, monom), {})[j] = coeff
    keys = sorted(rows)
    return sp.Matrix(len(keys), len(columns), lambda r, j: rows[keys[r]].get(j, sp.Integer(0)))


def _generic_values(chain: PlanarChain, seed: int) -> dict[sp.Symbol, sp.Expr]:
    """Random rational lengths and g: an exact rank test there gives the generic rank."""
    rng = random.Random(seed)
    known = [link.length for link in chain.links] + [chain.gravity]
    return {s: sp.Rational(rng.randint(200, 900), rng.randint(100, 400)) for s in known}


@lru_cache(maxsize=8)
def symbolic_regressor(n_links: int) -> ChainRegressor:
    """Factor D·q̇_rv + C·q_rv + G of the N-link chain into W·θ with θ its base parameters."""
    chain = derive_planar_chain(n_links)
    by_monomial = _columns(chain)
    monomials = sorted(by_monomial, key=lambda mu: _monomial_rank(mu, chain))
    columns = [by_monomial[mu] for mu in monomials]
    matrix = _coefficient_matrix(chain, columns)
    numeric = matrix.subs(_generic_values(chain, seed=n_links))
    _, pivots = numeric.rref()
    base = list(pivots)
    # Rows on which the base columns are independent: pivots of the transpose.
    _, row_pivots = numeric[:, base].T.rref()
    square = matrix.extract(list(row_pivots), base)
    theta = [monomials[b] for b in base]
    for j in range(len(monomials)):
        if j in base:
            continue
        coeffs = square.LUsolve(matrix.extract(list(row_pivots), [j])).applyfunc(sp.cancel)
        residual = (matrix[:, base] * coeffs - matrix[:, j]).applyfunc(sp.simplify)
        if any(e != 0 for e in residual):  # pragma: no cover - a non-generic random draw
            raise ArithmeticError(f"column {monomials[j]} is not a combination of the base columns")
        for position, x in enumerate(coeffs):
            theta[position] += x * monomials[j]
    regressor = sp.Matrix(n_links, len(base), lambda k, b: columns[base[b]][k])
    return ChainRegressor(
        chain=chain, regressor=regressor, theta=sp.Matrix(theta).applyfunc(sp.expand)
    )
